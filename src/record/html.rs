//! The HTML replay: one self-contained page per episode that any browser plays with no network
//! and no viewer installed — the bodies drawn in 3-D from the scene's collision shapes (a small
//! canvas renderer inlined in the page), a playhead, the tree with each node coloured by its state
//! at that moment, and the tool against its target. `episode_<i>.html#t=2.5` opens paused at
//! 2.5 s. The episode travels inside the page as JSON with base64 float32 arrays.

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;

use super::{RecordError, body_rgba};
use crate::bt::Transition;
use crate::sim::{BodyView, ShapeView};
use crate::task::SceneView;

/// The page, with `__TITLE__` and `__DATA__` to fill.
const TEMPLATE: &str = include_str!("replay.html");

/// One episode's HTML replay in progress.
pub struct HtmlRecorder {
    path: PathBuf,
    title: String,
    bodies: Vec<BodyView>,
    poses: Vec<Isometry3<f64>>,
    times: Vec<f32>,
    /// Per frame, per body: x, y, z, qx, qy, qz, qw.
    frames: Vec<f32>,
    target: Vec<f32>,
    actual: Vec<f32>,
    changes: Vec<(u32, u8, u8, f64)>,
    paths: Vec<String>,
}

fn pose7(p: &Isometry3<f64>) -> [f64; 7] {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    [t.x, t.y, t.z, q.i, q.j, q.k, q.w]
}

fn shape_json(local: &Isometry3<f64>, s: &ShapeView) -> serde_json::Value {
    let pose = pose7(local);
    match *s {
        ShapeView::Box(h) => serde_json::json!({"kind": "box", "half": h, "pose": pose}),
        ShapeView::Ball(r) => serde_json::json!({"kind": "ball", "radius": r, "pose": pose}),
        ShapeView::Cylinder {
            radius,
            half_height,
        } => {
            serde_json::json!({"kind": "cylinder", "radius": radius, "half_height": half_height, "pose": pose})
        }
        ShapeView::Capsule {
            radius,
            half_height,
        } => {
            serde_json::json!({"kind": "capsule", "radius": radius, "half_height": half_height, "pose": pose})
        }
    }
}

/// Standard base64 (RFC 4648, padded) of little-endian float32s, as the page's `atob` reads.
fn base64_f32(values: &[f32]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (i, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if i <= chunk.len() {
                out.push(A[((n >> shift) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn state_code(s: crate::bt::NodeState) -> u8 {
    use crate::bt::NodeState::*;
    match s {
        Idle => 0,
        Running => 1,
        Success => 2,
        Failure => 3,
    }
}

/// Text safe inside an HTML element: the page's title.
fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl HtmlRecorder {
    /// Starts the replay of an episode of `scene`, titled (the tree's file, the episode).
    pub fn create(path: &Path, title: &str, scene: &dyn SceneView) -> HtmlRecorder {
        HtmlRecorder {
            path: path.to_path_buf(),
            title: title.to_string(),
            bodies: scene.world().bodies_view(),
            poses: Vec::new(),
            times: Vec::new(),
            frames: Vec::new(),
            target: Vec::new(),
            actual: Vec::new(),
            changes: Vec::new(),
            paths: Vec::new(),
        }
    }

    /// Records the scene as it is now, at its simulated time.
    pub fn step(&mut self, scene: &dyn SceneView) {
        self.times.push(scene.world().time_s() as f32);
        scene.world().body_poses(&mut self.poses);
        for p in &self.poses {
            self.frames.extend(pose7(p).map(|x| x as f32));
        }
        let (target, actual) = scene.target_and_actual();
        self.target.extend(target.iter().map(|&x| x as f32));
        self.actual.extend(actual.iter().map(|&x| x as f32));
    }

    /// Records the tree's status changes (node paths in `paths`).
    pub fn tree_changes(&mut self, changes: &[Transition], paths: &[String]) {
        self.paths = paths.to_vec();
        self.changes.extend(
            changes
                .iter()
                .map(|c| (c.node, state_code(c.from), state_code(c.to), c.t_s)),
        );
    }

    /// The page as text.
    pub fn page(&self) -> String {
        let bodies: Vec<_> = self
            .bodies
            .iter()
            .map(|b| {
                serde_json::json!({
                    "name": b.name,
                    "colour": body_rgba(b),
                    "shapes": b.shapes.iter().map(|(l, s)| shape_json(l, s)).collect::<Vec<_>>(),
                })
            })
            .collect();
        let changes: Vec<_> = self
            .changes
            .iter()
            .map(|&(n, f, t, ts)| serde_json::json!([n, f, t, ts]))
            .collect();
        let data = serde_json::json!({
            "title": self.title,
            "bodies": bodies,
            "times": base64_f32(&self.times),
            "poses": base64_f32(&self.frames),
            "target": base64_f32(&self.target),
            "actual": base64_f32(&self.actual),
            "nodes": self.paths,
            "changes": changes,
        });
        // `</` cannot end the script element from inside a JSON string.
        let data = data.to_string().replace("</", "<\\/");
        TEMPLATE
            .replace("__TITLE__", &escape_html(&self.title))
            .replacen("__DATA__", &data, 1)
    }

    /// Writes the page whole; returns its path.
    pub fn finish(self) -> Result<PathBuf, RecordError> {
        crate::io::write_atomic_unsynced(&self.path, self.page().as_bytes()).map_err(|e| {
            RecordError::Write {
                path: self.path.clone(),
                message: e.to_string(),
            }
        })?;
        Ok(self.path)
    }
}

#[cfg(test)]
mod tests {
    use super::base64_f32;

    #[test]
    fn base64_matches_rfc_4648() {
        // 1.0f32 is 00 00 80 3f; RFC 4648's alphabet and padding.
        assert_eq!(base64_f32(&[1.0]), "AACAPw==");
        assert_eq!(base64_f32(&[]), "");
        assert_eq!(base64_f32(&[1.0, 1.0, 1.0]), "AACAPwAAgD8AAIA/");
    }
}
