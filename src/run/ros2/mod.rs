//! A tree run over ROS 2, both ends: arbor as the controller of a robot it reaches only through
//! ROS 2 topics ([`control`]: `run-tree TREE --ros2 SCENE`), and arbor's own world served as a
//! ROS 2 robot ([`serve`]: `run-tree serve SCENE --ros2`), so the loop closes across two
//! processes as it would with a real driver. Both read the same scene file's `ros2:` section.
//!
//! The wire, per control period k (lockstep in sim time):
//! 1. the robot publishes its state at t_k: `sensor_msgs/JointState` (the encoders),
//!    `tf2_msgs/TFMessage` (each object's pose in the world frame) and `rosgraph_msgs/Clock`;
//! 2. the controller ticks its tree once on it and publishes the tick's status changes
//!    (`std_msgs/String`, JSON) and then its command, stamped t_k (the hockey arm's joint
//!    reference as a `trajectory_msgs/JointTrajectory` of one point);
//! 3. the robot applies the command for one period and steps; back to 1.
//!
//! Episodes are arbor's own protocol on two `std_msgs/String` topics of JSON: the controller
//! asks for a reset (episode index and run seed: the served scene is the one `run-tree` builds
//! for them) and the robot answers each episode's end with its referee's verdict. A peer that
//! only publishes commands (a stock ROS 2 node) drives the served robot all the same.

mod arm;
mod command;
mod control;
mod observe;
mod protocol;
mod serve;
mod table;

pub use control::{Ros2Control, Ros2Failure, Ros2Ran, Ros2Run, run_over_ros2};
pub use protocol::{EpisodeRequest, TickReport, VerdictMsg};
pub use serve::{BuildError, ServeError, ServeSummary, serve};

use std::path::Path;
use std::sync::Arc;

use crate::bt::LoadErrors;
use crate::robot::Model;
use crate::run::kinds::{Kind, SceneKind};
use crate::task::Scene;

/// The scene file `scene` of kind `K`, with `overrides`, as a tree of that kind naming it reads
/// it (its base scenes, checks and robot), for serving alone.
fn read_scene<K: SceneKind>(
    kind: &dyn Kind,
    scene: &Path,
    overrides: &[String],
) -> Result<(<K::Env as Scene>::Config, Arc<Model>), LoadErrors> {
    let path = std::path::absolute(scene).unwrap_or_else(|_| scene.to_path_buf());
    let src = format!(
        "version: 1\ntask: {}\nworld: {{ scene: {:?} }}\ntree:\n  always_success: {{}}\n",
        K::NAME,
        path.display().to_string()
    );
    let plan = kind.plan_str("serve.yaml", &src)?;
    K::read(&plan, None, overrides, true)
}
