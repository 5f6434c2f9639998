//! The MCAP writer: Foxglove's well-known schemas (protobuf) through the `foxglove` crate, a
//! private logging context per file so parallel episodes never share a sink, and the file
//! written whole at the end (in memory, then a rename).

use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, Log, Pose,
    PoseInFrame, Quaternion, SceneEntity, SceneUpdate, SpherePrimitive, Timestamp, Vector3,
};
use foxglove::{Channel, Context, McapWriter, McapWriterHandle, RawChannel, Schema};
use nalgebra::Isometry3;

use super::{RecordError, body_rgba};
use crate::bt::{NodeState, Transition};
use crate::sim::{BodyView, ShapeView};
use crate::task::SceneView;

/// Every topic a recording has, with what it carries.
pub const TOPICS: [(&str, &str); 6] = [
    (
        "/tf",
        "foxglove.FrameTransforms: every body's pose in `world`, each control step",
    ),
    (
        "/scene",
        "foxglove.SceneUpdate: the bodies' primitive shapes, locked to their frames",
    ),
    (
        "/joint_states",
        "JSON: joint names, positions (rad), velocities (rad/s), torques (N m)",
    ),
    (
        "/tool/target",
        "foxglove.PoseInFrame: where the controller drives the tool",
    ),
    ("/tool/actual", "foxglove.PoseInFrame: where the tool is"),
    (
        "/tree",
        "foxglove.Log: each node's status change, `path: from -> to`",
    ),
];

const JOINT_STATE_SCHEMA: &str = r#"{"title":"JointState","type":"object","properties":{
"name":{"type":"array","items":{"type":"string"}},
"position":{"type":"array","items":{"type":"number"}},
"velocity":{"type":"array","items":{"type":"number"}},
"effort":{"type":"array","items":{"type":"number"}}}}"#;

/// The topics of a recording, as channels on a logging context: what an MCAP file holds and
/// what the live Foxglove stream serves.
pub(crate) struct Topics {
    tf: Channel<FrameTransforms>,
    scene: Channel<SceneUpdate>,
    joints: Arc<RawChannel>,
    target: Channel<PoseInFrame>,
    actual: Channel<PoseInFrame>,
    tree: Channel<Log>,
    bodies: Vec<BodyView>,
    poses: Vec<Isometry3<f64>>,
    joint_names: Vec<String>,
}

impl Topics {
    /// Every topic of [`TOPICS`] on `context`, for the bodies of `scene`.
    pub(crate) fn new(
        context: &Arc<Context>,
        scene: &dyn SceneView,
    ) -> Result<Topics, foxglove::FoxgloveError> {
        let joints = context
            .channel_builder("/joint_states")
            .message_encoding("json")
            .schema(Schema::new(
                "JointState",
                "jsonschema",
                JOINT_STATE_SCHEMA.as_bytes(),
            ))
            .build_raw()?;
        let world = scene.world();
        let model = world.robot_model(scene.robot());
        Ok(Topics {
            tf: context.channel_builder("/tf").build(),
            scene: context.channel_builder("/scene").build(),
            joints,
            target: context.channel_builder("/tool/target").build(),
            actual: context.channel_builder("/tool/actual").build(),
            tree: context.channel_builder("/tree").build(),
            bodies: world.bodies_view(),
            poses: Vec::new(),
            joint_names: model.bodies.iter().map(|b| b.joint.clone()).collect(),
        })
    }

    /// The bodies' shapes, stamped `ns`.
    pub(crate) fn log_shapes(&self, ns: u64) {
        let update = SceneUpdate {
            deletions: Vec::new(),
            entities: self.bodies.iter().map(entity).collect(),
        };
        self.scene.log_with_time(&update, ns);
    }

    /// The scene as it is now, stamped `ns`.
    pub(crate) fn log_step(&mut self, scene: &dyn SceneView, ns: u64) {
        let world = scene.world();
        let t = ns as f64 * 1e-9;
        world.body_poses(&mut self.poses);
        let transforms = self
            .bodies
            .iter()
            .zip(&self.poses)
            .map(|(b, p)| FrameTransform {
                timestamp: stamp(t),
                parent_frame_id: "world".into(),
                child_frame_id: b.name.clone(),
                translation: v3(&p.translation.vector),
                rotation: quat(p),
            })
            .collect();
        self.tf.log_with_time(&FrameTransforms { transforms }, ns);
        let robot = scene.robot();
        let s = world.robot_state(robot);
        let js = serde_json::json!({
            "name": self.joint_names,
            "position": s.q,
            "velocity": s.qd,
            "effort": world.joint_torques(robot),
        });
        self.joints.log_with_meta(
            js.to_string().as_bytes(),
            foxglove::PartialMetadata::with_log_time(ns),
        );
        let (target, actual) = scene.target_and_actual();
        for (ch, p) in [(&self.target, target), (&self.actual, actual)] {
            ch.log_with_time(
                &PoseInFrame {
                    timestamp: stamp(t),
                    frame_id: "world".into(),
                    pose: pose(&Isometry3::translation(p.x, p.y, p.z)),
                },
                ns,
            );
        }
    }

    /// One status change of the tree, stamped `ns`.
    pub(crate) fn log_change(&self, path: &str, from: NodeState, to: NodeState, ns: u64) {
        let msg = Log {
            timestamp: stamp(ns as f64 * 1e-9),
            level: foxglove::messages::log::Level::Info as i32,
            message: format!("{path}: {} -> {}", from.as_str(), to.as_str()),
            name: "tree".into(),
            file: String::new(),
            line: 0,
        };
        self.tree.log_with_time(&msg, ns);
    }
}

/// One episode's MCAP recording in progress.
pub struct McapRecorder {
    path: PathBuf,
    _context: Arc<Context>,
    handle: Option<McapWriterHandle<Cursor<Vec<u8>>>>,
    topics: Topics,
    steps: u64,
}

/// Nanoseconds of a time in seconds (negative: 0).
pub(crate) fn nanos(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9).round() as u64
}

fn stamp(t_s: f64) -> Option<Timestamp> {
    let ns = nanos(t_s);
    Some(Timestamp::new(
        (ns / 1_000_000_000) as u32,
        (ns % 1_000_000_000) as u32,
    ))
}

fn v3(v: &nalgebra::Vector3<f64>) -> Option<Vector3> {
    Some(Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    })
}

fn quat(p: &Isometry3<f64>) -> Option<Quaternion> {
    let q = p.rotation.quaternion();
    Some(Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    })
}

fn pose(p: &Isometry3<f64>) -> Option<Pose> {
    Some(Pose {
        position: v3(&p.translation.vector),
        orientation: quat(p),
    })
}

fn color(b: &BodyView) -> Option<Color> {
    let [r, g, b, a] = body_rgba(b);
    Some(Color { r, g, b, a })
}

fn cylinder(
    local: &Isometry3<f64>,
    radius: f64,
    half_height: f64,
    color: Option<Color>,
) -> CylinderPrimitive {
    CylinderPrimitive {
        pose: pose(local),
        size: v3(&nalgebra::Vector3::new(
            2.0 * radius,
            2.0 * radius,
            2.0 * half_height,
        )),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color,
    }
}

fn entity(b: &BodyView) -> SceneEntity {
    let mut e = SceneEntity {
        timestamp: stamp(0.0),
        frame_id: b.name.clone(),
        id: b.name.clone(),
        frame_locked: true,
        ..Default::default()
    };
    for (local, shape) in &b.shapes {
        match *shape {
            ShapeView::Box(h) => e.cubes.push(CubePrimitive {
                pose: pose(local),
                size: v3(&nalgebra::Vector3::new(2.0 * h[0], 2.0 * h[1], 2.0 * h[2])),
                color: color(b),
            }),
            ShapeView::Ball(r) => e.spheres.push(SpherePrimitive {
                pose: pose(local),
                size: v3(&nalgebra::Vector3::repeat(2.0 * r)),
                color: color(b),
            }),
            ShapeView::Cylinder {
                radius,
                half_height,
            } => e
                .cylinders
                .push(cylinder(local, radius, half_height, color(b))),
            ShapeView::Capsule {
                radius,
                half_height,
            } => {
                // No capsule primitive: a cylinder and a ball at each end.
                e.cylinders
                    .push(cylinder(local, radius, half_height, color(b)));
                for s in [-1.0, 1.0] {
                    let end = local * Isometry3::translation(0.0, 0.0, s * half_height);
                    e.spheres.push(SpherePrimitive {
                        pose: pose(&end),
                        size: v3(&nalgebra::Vector3::repeat(2.0 * radius)),
                        color: color(b),
                    });
                }
            }
        }
    }
    e
}

impl McapRecorder {
    /// Starts the recording of an episode of `scene` to `path`, with its shapes at time 0.
    pub fn create(path: &Path, scene: &dyn SceneView) -> Result<McapRecorder, RecordError> {
        let err = |e: foxglove::FoxgloveError| RecordError::Write {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let context = Context::new();
        let handle = McapWriter::new()
            .context(&context)
            .create(Cursor::new(Vec::new()))
            .map_err(err)?;
        let topics = Topics::new(&context, scene).map_err(err)?;
        topics.log_shapes(0);
        Ok(McapRecorder {
            path: path.to_path_buf(),
            _context: context,
            handle: Some(handle),
            topics,
            steps: 0,
        })
    }

    /// Records the scene as it is now, at its simulated time.
    pub fn step(&mut self, scene: &dyn SceneView) {
        let ns = nanos(scene.world().time_s());
        self.topics.log_step(scene, ns);
        self.steps += 1;
    }

    /// Records the tree's status changes (node paths in `paths`), each at its own time.
    pub fn tree_changes(&mut self, changes: &[Transition], paths: &[String]) {
        for c in changes {
            self.topics
                .log_change(&paths[c.node as usize], c.from, c.to, nanos(c.t_s));
        }
    }

    /// Control steps recorded so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Closes the recording and writes the file whole.
    pub fn finish(mut self) -> Result<PathBuf, RecordError> {
        let err = |message: String| RecordError::Write {
            path: self.path.clone(),
            message,
        };
        let handle = self.handle.take().expect("finished once");
        let bytes = handle.close().map_err(|e| err(e.to_string()))?.into_inner();
        crate::io::write_atomic_unsynced(&self.path, &bytes).map_err(|e| err(e.to_string()))?;
        Ok(self.path.clone())
    }
}
