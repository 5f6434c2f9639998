//! ROS 2 over DDS, in pure Rust (`ros2-client` on RustDDS, no ROS install): the standard
//! messages arbor speaks ([`msg`]), a scene file's `ros2:` settings ([`Ros2Settings`]) and one
//! node's publishers and subscriptions ([`Node`]). Topic names become ROS 2's DDS topics
//! (`/joint_states` is `rt/joint_states`) and types its DDS type names, so a stock ROS 2 system
//! talks to arbor unchanged. This layer moves messages; what they mean to a robot is the
//! runner's (`run::ros2`): it knows nothing of trees, scenes or control laws.

pub mod msg;
mod node;
mod settings;

pub use msg::RosMessage;
pub use node::{Node, Publisher, Ros2Error, Subscription};
pub use settings::{Reliability, Ros2Qos, Ros2Settings, TopicError};
