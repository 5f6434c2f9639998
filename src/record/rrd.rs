//! Rerun `.rrd` recordings (cargo feature `rerun`): the content of the MCAP recording on a
//! `sim_time` timeline — each body an entity under `world/` with its shapes (logged once) and its
//! pose each control step, joint positions, velocities and torques as scalars, the tool's target
//! and position as points, and the tree's status changes as a text log. Written whole at the end.

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;

use super::RecordError;
use crate::bt::Transition;
use crate::sim::{BodyView, ShapeView};
use crate::task::SceneView;

/// One episode's Rerun recording in progress.
pub struct RrdRecorder {
    path: PathBuf,
    rec: rerun::RecordingStream,
    storage: rerun::sink::MemorySinkStorage,
    bodies: Vec<BodyView>,
    poses: Vec<Isometry3<f64>>,
    joint_names: Vec<String>,
}

fn quat(p: &Isometry3<f64>) -> rerun::Quaternion {
    let q = p.rotation.quaternion();
    rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32])
}

fn point(p: &nalgebra::Vector3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

fn rgba(b: &BodyView) -> rerun::Color {
    let [r, g, bl, a] = super::body_rgba(b);
    rerun::Color::from_unmultiplied_rgba(
        (r * 255.0) as u8,
        (g * 255.0) as u8,
        (bl * 255.0) as u8,
        (a * 255.0) as u8,
    )
}

impl RrdRecorder {
    /// Starts the recording of an episode of `scene` to `path`, with its shapes.
    pub fn create(path: &Path, scene: &dyn SceneView) -> Result<RrdRecorder, RecordError> {
        let err = |message: String| RecordError::Write {
            path: path.to_path_buf(),
            message,
        };
        let (rec, storage) = rerun::RecordingStreamBuilder::new("arbor")
            .memory()
            .map_err(|e| err(e.to_string()))?;
        let world = scene.world();
        let bodies = world.bodies_view();
        let model = world.robot_model(scene.robot());
        let joint_names = model.bodies.iter().map(|b| b.joint.clone()).collect();
        rec.set_duration_secs("sim_time", 0.0);
        for b in &bodies {
            let entity = format!("world/{}", b.name);
            let color = rgba(b);
            for (k, (local, shape)) in b.shapes.iter().enumerate() {
                let at = format!("{entity}/shape{k}");
                let centre = point(&local.translation.vector);
                let r = quat(local);
                let logged = match *shape {
                    ShapeView::Box(h) => rec.log_static(
                        at,
                        &rerun::Boxes3D::from_centers_and_half_sizes(
                            [centre],
                            [[h[0] as f32, h[1] as f32, h[2] as f32]],
                        )
                        .with_quaternions([r])
                        .with_colors([color]),
                    ),
                    ShapeView::Ball(radius) => rec.log_static(
                        at,
                        &rerun::Ellipsoids3D::from_centers_and_radii([centre], [radius as f32])
                            .with_colors([color]),
                    ),
                    ShapeView::Cylinder {
                        radius,
                        half_height,
                    } => rec.log_static(
                        at,
                        &rerun::Cylinders3D::from_lengths_and_radii(
                            [2.0 * half_height as f32],
                            [radius as f32],
                        )
                        .with_centers([centre])
                        .with_quaternions([r])
                        .with_colors([color]),
                    ),
                    ShapeView::Capsule {
                        radius,
                        half_height,
                    } => {
                        // Rerun's capsules run from the origin along +z: start at one end.
                        let start = local * Isometry3::translation(0.0, 0.0, -half_height);
                        rec.log_static(
                            at,
                            &rerun::Capsules3D::from_lengths_and_radii(
                                [2.0 * half_height as f32],
                                [radius as f32],
                            )
                            .with_translations([point(&start.translation.vector)])
                            .with_quaternions([r])
                            .with_colors([color]),
                        )
                    }
                };
                logged.map_err(|e| err(e.to_string()))?;
            }
        }
        Ok(RrdRecorder {
            path: path.to_path_buf(),
            rec,
            storage,
            bodies,
            poses: Vec::new(),
            joint_names,
        })
    }

    /// Records the scene as it is now, at its simulated time.
    pub fn step(&mut self, scene: &dyn SceneView) {
        let world = scene.world();
        self.rec.set_duration_secs("sim_time", world.time_s());
        world.body_poses(&mut self.poses);
        for (b, p) in self.bodies.iter().zip(&self.poses) {
            let _ = self.rec.log(
                format!("world/{}", b.name),
                &rerun::Transform3D::from_translation_rotation(
                    point(&p.translation.vector),
                    quat(p),
                ),
            );
        }
        let robot = scene.robot();
        let s = world.robot_state(robot);
        let tau = world.joint_torques(robot);
        for (i, name) in self.joint_names.iter().enumerate() {
            for (kind, v) in [
                ("position", s.q[i]),
                ("velocity", s.qd[i]),
                ("effort", tau[i]),
            ] {
                let _ = self
                    .rec
                    .log(format!("joints/{kind}/{name}"), &rerun::Scalars::single(v));
            }
        }
        let (target, actual) = scene.target_and_actual();
        for (at, p) in [("tool/target", target), ("tool/actual", actual)] {
            let _ = self
                .rec
                .log(at, &rerun::Points3D::new([point(&p)]).with_radii([0.01]));
        }
    }

    /// Records the tree's status changes (node paths in `paths`), each at its own time.
    pub fn tree_changes(&mut self, changes: &[Transition], paths: &[String]) {
        for c in changes {
            self.rec.set_duration_secs("sim_time", c.t_s);
            let text = format!(
                "{}: {} -> {}",
                paths[c.node as usize],
                c.from.as_str(),
                c.to.as_str()
            );
            let _ = self.rec.log("tree", &rerun::TextLog::new(text));
        }
    }

    /// Closes the recording and writes the file whole.
    pub fn finish(self) -> Result<PathBuf, RecordError> {
        let err = |message: String| RecordError::Write {
            path: self.path.clone(),
            message,
        };
        let bytes = self
            .storage
            .drain_as_bytes()
            .map_err(|e| err(e.to_string()))?;
        crate::io::write_atomic_unsynced(&self.path, &bytes).map_err(|e| err(e.to_string()))?;
        Ok(self.path.clone())
    }
}
