//! A scene file's `ros2:` section: the domain, the topics and frames both sides of a ROS 2 run
//! agree on (arbor as the controller and arbor's world served as a robot read the same file),
//! their QoS, and how long the controller waits for a joint state before it calls the
//! connection lost.

use std::collections::BTreeMap;

use serde::Deserialize;

use ros2_client::Name;

use crate::util::Checker;

/// The `ros2:` section.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Ros2Settings {
    /// The DDS domain (ROS_DOMAIN_ID); unset: the environment's ROS_DOMAIN_ID, else 0.
    #[serde(default)]
    pub domain_id: Option<u16>,
    /// The robot's joint states (`sensor_msgs/JointState`).
    #[serde(default = "d_joint_states")]
    pub joint_states: String,
    /// The objects' poses (`tf2_msgs/TFMessage`).
    #[serde(default = "d_tf")]
    pub tf: String,
    /// Sim time (`rosgraph_msgs/Clock`).
    #[serde(default = "d_clock")]
    pub clock: String,
    /// The arm's command: a `trajectory_msgs/JointTrajectory` (a joint reference) or a
    /// `geometry_msgs/TwistStamped` (task space), by the scene's command level.
    #[serde(default = "d_command")]
    pub command: String,
    /// The gripper's command (`std_msgs/Float64MultiArray`: +1 closes, −1 opens).
    #[serde(default = "d_gripper")]
    pub gripper: String,
    /// Episode requests, controller to robot (`std_msgs/String`, JSON).
    #[serde(default = "d_episode")]
    pub episode: String,
    /// The robot side's verdict of an episode (`std_msgs/String`, JSON).
    #[serde(default = "d_verdict")]
    pub verdict: String,
    /// The tree's status changes each tick (`std_msgs/String`, JSON lines as the tick log's).
    #[serde(default = "d_tree_state")]
    pub tree_state: String,
    /// The frame the poses are in.
    #[serde(default = "d_world_frame")]
    pub world_frame: String,
    /// Each object's tf child frame, by its scene name (default: the same name).
    #[serde(default)]
    pub frames: BTreeMap<String, String>,
    /// The arm's joint names in the robot model's order (default: the model's).
    #[serde(default)]
    pub joints: Option<Vec<String>>,
    /// The gripper's finger joints, if it has any: published after the arm's joints, observed
    /// under `fingers.position` and `fingers.velocity`.
    #[serde(default)]
    pub fingers: Vec<String>,
    /// QoS of every topic.
    #[serde(default)]
    pub qos: Ros2Qos,
    /// The robot speaks arbor's episode protocol (arbor's served world, default): each
    /// episode is asked for and judged by its referee. False: a live robot (a real driver):
    /// the episode starts at its next joint state, whatever the stamp, and ends when the tree
    /// finishes, judged by the tree's status.
    #[serde(default = "d_handshake")]
    pub handshake: bool,
    /// Tick on the robot's `/clock` (sim time, `use_sim_time`): once a control period of it,
    /// on the latest joint state. False (default): on the joint states' stamps.
    #[serde(default)]
    pub follow_clock: bool,
    /// No joint state for this long fails the episode and commands a hold, s.
    #[serde(default = "d_timeout")]
    pub timeout_s: f64,
}

impl Default for Ros2Settings {
    fn default() -> Self {
        serde_yaml::from_str("{}").expect("every field has a default")
    }
}

/// Topic QoS.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Ros2Qos {
    /// Reliable (ROS's default) or best effort (a sensor stream's).
    #[serde(default)]
    pub reliability: Reliability,
    /// Keep-last history depth.
    #[serde(default = "d_depth")]
    pub depth: u32,
}

impl Default for Ros2Qos {
    fn default() -> Self {
        Ros2Qos {
            reliability: Reliability::Reliable,
            depth: d_depth(),
        }
    }
}

/// DDS reliability.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Reliability {
    /// Lost samples are sent again.
    #[default]
    Reliable,
    /// Lost samples stay lost.
    BestEffort,
}

fn d_joint_states() -> String {
    "/joint_states".into()
}
fn d_tf() -> String {
    "/tf".into()
}
fn d_clock() -> String {
    "/clock".into()
}
fn d_command() -> String {
    "/arbor/command".into()
}
fn d_gripper() -> String {
    "/arbor/gripper".into()
}
fn d_episode() -> String {
    "/arbor/episode".into()
}
fn d_verdict() -> String {
    "/arbor/verdict".into()
}
fn d_tree_state() -> String {
    "/arbor/tree_state".into()
}
fn d_world_frame() -> String {
    "world".into()
}
fn d_depth() -> u32 {
    10
}
fn d_handshake() -> bool {
    true
}
fn d_timeout() -> f64 {
    1.0
}

impl Ros2Settings {
    /// Checks the section; errors at the field.
    pub fn check(&self, c: &mut Checker) {
        let topics = [
            ("joint_states", &self.joint_states),
            ("tf", &self.tf),
            ("clock", &self.clock),
            ("command", &self.command),
            ("gripper", &self.gripper),
            ("episode", &self.episode),
            ("verdict", &self.verdict),
            ("tree_state", &self.tree_state),
        ];
        for (field, topic) in topics {
            if let Err(e) = split_topic(topic) {
                c.fail(field, e.to_string());
            }
        }
        c.positive("timeout_s", self.timeout_s);
        if self.qos.depth == 0 {
            c.under("qos", |c| c.fail("depth", "expected a depth of at least 1"));
        }
    }

    /// The domain: the file's, else ROS_DOMAIN_ID's, else 0.
    pub fn domain(&self) -> u16 {
        self.domain_id
            .or_else(|| std::env::var("ROS_DOMAIN_ID").ok()?.parse().ok())
            .unwrap_or(0)
    }

    /// The tf child frame of object `name`.
    pub fn frame_of<'a>(&'a self, name: &'a str) -> &'a str {
        self.frames.get(name).map_or(name, String::as_str)
    }
}

/// A topic name ROS 2 does not take.
#[derive(Debug, thiserror::Error)]
pub enum TopicError {
    /// A relative name: arbor's nodes have no namespace to resolve it in.
    #[error("`{0}` is not absolute: expected a name starting with `/`")]
    Relative(String),
    /// A name ROS 2's rules refuse (an empty part, a character it does not allow).
    #[error("`{topic}` is not a ROS 2 topic name: {rule}")]
    Invalid {
        /// The name.
        topic: String,
        /// The rule it breaks.
        rule: ros2_client::names::NameError,
    },
}

/// A topic name split into its namespace and base name (`/arbor/episode`: `/arbor`,
/// `episode`); a relative or empty name is refused.
pub(crate) fn split_topic(topic: &str) -> Result<(String, String), TopicError> {
    let Some(rest) = topic.strip_prefix('/') else {
        return Err(TopicError::Relative(topic.to_owned()));
    };
    let (ns, base) = match rest.rfind('/') {
        Some(i) => (format!("/{}", &rest[..i]), &rest[i + 1..]),
        None => ("/".to_owned(), rest),
    };
    Name::new(&ns, base).map_err(|rule| TopicError::Invalid {
        topic: topic.to_owned(),
        rule,
    })?;
    Ok((ns, base.to_owned()))
}
