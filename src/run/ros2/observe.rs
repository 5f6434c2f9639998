//! The controller's observation of a robot reached over ROS 2: its `JointState` (the joints in
//! the scene's order, the fingers apart) and the poses of the frames the tree's observation maps,
//! tracked from `/tf` (a pose's velocity is the difference of its last two).

use std::collections::HashMap;
use std::time::{Duration, Instant};

use crate::ros2::msg::{JointState, TfMessage};
use crate::ros2::{Ros2Error, Ros2Settings, Subscription};
use crate::task::Observation;

/// Why the robot's observation could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ObserveError {
    /// The ROS 2 side failed.
    #[error(transparent)]
    Ros2(#[from] Ros2Error),
    /// The robot's joint state lacks a joint the scene names.
    #[error(
        "the joint state on `{topic}` has no joint `{joint}`, which `{field}` names (it has: \
         {has}); name the robot's joints there, in the model's order"
    )]
    MissingJoint {
        /// The joint state topic.
        topic: String,
        /// The joint.
        joint: String,
        /// The scene's field that names it.
        field: String,
        /// The joints the state has.
        has: String,
    },
}

#[derive(Clone, Copy, Debug)]
struct Pose {
    t: f64,
    p: [f64; 3],
    q: [f64; 4],
    /// The velocity from the frame's last two poses, m/s (zero for the first).
    v: [f64; 3],
}

/// The robot's `/tf`, and the latest pose of each frame on it.
pub(super) struct Observer {
    tf: Subscription<TfMessage>,
    /// The tf child frames the observation maps (`tf.<frame>.position`).
    frames: Vec<String>,
    /// Each frame's latest pose.
    poses: HashMap<String, Pose>,
}

impl Observer {
    /// Tracks `/tf` for the frames that observation keys `keys` name (`tf.<frame>.<field>`).
    pub fn new(tf: Subscription<TfMessage>, keys: &[String]) -> Self {
        let mut frames: Vec<String> = (keys.iter())
            .filter_map(|k| Some(k.strip_prefix("tf.")?.rsplit_once('.')?.0.to_owned()))
            .collect();
        frames.sort();
        frames.dedup();
        Observer {
            tf,
            frames,
            poses: HashMap::new(),
        }
    }

    /// Forgets the poses seen (a new episode).
    pub fn clear(&mut self) {
        self.poses.clear();
    }

    /// The observation of joint state `js` and the poses seen on `/tf` up to its stamp: keys
    /// `joint_states.position`, `joint_states.velocity`, `fingers.*` when the scene names
    /// fingers, and for each frame `tf.<frame>.position`, `.orientation` (x y z w) and
    /// `.velocity`. With `current` it waits (up to the settings' timeout) for a pose of the
    /// state's time, as a lockstep robot sends them together.
    pub fn observe(
        &mut self,
        js: &JointState,
        settings: &Ros2Settings,
        current: bool,
    ) -> Result<Observation, ObserveError> {
        let t = js.header.stamp.secs();
        let deadline = Instant::now() + Duration::from_secs_f64(settings.timeout_s);
        loop {
            while let Some(m) = self.tf.take()? {
                self.take(&m, &settings.world_frame);
            }
            // A live robot's camera keeps its own clock: its latest poses are the observation.
            // Every mapped frame must have been seen once (its first pose may come after the
            // first joint state: another writer, matched in its own time).
            let seen = self.frames.iter().all(|f| self.poses.contains_key(f));
            let now = self.poses.values().any(|p| p.t >= t);
            let live = !settings.handshake;
            if seen && (!current || now || live) || Instant::now() > deadline {
                break;
            }
            if let Some(m) = self.tf.wait(Duration::from_millis(2))? {
                self.take(&m, &settings.world_frame);
            }
        }
        let order = (settings.joints.clone()).unwrap_or_else(|| js.name.clone());
        missing(js, &order, "ros2.joints", &settings.joint_states)?;
        missing(
            js,
            &settings.fingers,
            "ros2.fingers",
            &settings.joint_states,
        )?;
        let (position, velocity) = joints_of(js, &order);
        let mut obs = Observation::new();
        obs.insert("joint_states.position".into(), position);
        obs.insert("joint_states.velocity".into(), velocity);
        if !settings.fingers.is_empty() {
            let (p, v) = joints_of(js, &settings.fingers);
            obs.insert("fingers.position".into(), p);
            obs.insert("fingers.velocity".into(), v);
        }
        for (frame, p) in &self.poses {
            obs.insert(format!("tf.{frame}.position"), p.p.to_vec());
            obs.insert(format!("tf.{frame}.orientation"), p.q.to_vec());
            obs.insert(format!("tf.{frame}.velocity"), p.v.to_vec());
        }
        Ok(obs)
    }

    fn take(&mut self, m: &TfMessage, world: &str) {
        for tr in m.transforms.iter().filter(|tr| tr.header.frame_id == world) {
            let t = tr.header.stamp.secs();
            let a = tr.transform.translation;
            let r = tr.transform.rotation;
            let p = [a.x, a.y, a.z];
            let v = match self.poses.get(&tr.child_frame_id) {
                Some(old) if t > old.t => {
                    let dt = t - old.t;
                    [
                        (p[0] - old.p[0]) / dt,
                        (p[1] - old.p[1]) / dt,
                        (p[2] - old.p[2]) / dt,
                    ]
                }
                Some(old) if t == old.t => old.v,
                Some(_) => continue, // older than what was seen
                None => [0.0; 3],
            };
            let q = [r.x, r.y, r.z, r.w];
            (self.poses).insert(tr.child_frame_id.clone(), Pose { t, p, q, v });
        }
    }
}

/// Refuses joint state `js` (on `topic`) if it lacks one of the joints `names` (from the
/// scene's `field`): a driver naming its joints otherwise, which every state will repeat.
fn missing(
    js: &JointState,
    names: &[String],
    field: &str,
    topic: &str,
) -> Result<(), ObserveError> {
    match names.iter().find(|n| !js.name.contains(n)) {
        Some(joint) => Err(ObserveError::MissingJoint {
            topic: topic.to_owned(),
            joint: joint.clone(),
            field: field.to_owned(),
            has: js.name.join(", "),
        }),
        None => Ok(()),
    }
}

/// The positions and velocities of the joints `names` in joint state `js`, NaN for a joint
/// without a value (which the observation's check then refuses, naming the key).
fn joints_of(js: &JointState, names: &[String]) -> (Vec<f64>, Vec<f64>) {
    names
        .iter()
        .map(|name| {
            let i = js.name.iter().position(|n| n == name);
            let at = |v: &[f64]| i.and_then(|i| v.get(i)).copied().unwrap_or(f64::NAN);
            (at(&js.position), at(&js.velocity))
        })
        .unzip()
}
