//! Scenes and their rules: a scene file's contents as typed, checked configuration, the
//! environment that joins world, controllers and task and steps one control period, and the
//! referees (the goal condition from the file, constraint accounting), and faults as settings.
//! Knows nothing of trees,
//! leaves, recorders or runners.

mod arm;
mod estimate;
mod faults;
mod goal;
mod hockey;
mod named;
mod observed;
mod puck;
mod scene;

pub use arm::{
    ArmCommand, ArmEnv, ArmRobot, ArmScene, ArmTruth, ArmView, Beside, Bin, Clutter, Drive,
    Fixture, Hand, Object, Placement, PlacementRules, Region, RegionSpec, Rule, Shape, Start,
    Table, Trace,
};
pub use arm::{
    CommandMap, FingerKeys, GripValues, JointKeys, Level, ObservationMap, ObservedArm, Outside,
    PoseKeys, QuaternionOrder, Slot, ToolKeys,
};
pub use faults::{FaultState, Faults};
pub use goal::{Condition, Goal, Unresolved};
pub use hockey::{
    HockeyCommand, HockeyConfig, HockeyEnv, HockeyOutcome, HockeyTask, HockeyTrace, HockeyView,
    Indexed, ObservedTable, ServeOutcome, Spatial, TableCommand, TableKeys, TableLevel,
    TableOutside, VIOLATION_KINDS,
};
pub use named::{Named, OneOf};
pub use observed::{Observation, ObservationError};
pub use puck::{PuckModel, PuckState};
pub use scene::{Fault, Outcome, Scene, TREE_UNSUCCESSFUL, Verdict};

/// What recordings and tick logs read of a scene, whatever its task: the world, the robot, the
/// tool's target, and hashes of what the leaves observe and of what they command.
pub trait SceneView {
    /// The physics world.
    fn world(&self) -> &crate::sim::World;
    /// The robot.
    fn robot(&self) -> crate::sim::RobotId;
    /// Where the control layer is driving the tool, and where the tool is (world frame, m).
    fn target_and_actual(&self) -> (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>);
    /// The last command the leaves gave the control layer, as numbers.
    fn command_values(&self) -> Vec<f64>;

    /// Per observed quantity, a hash of its value now: `joints` (positions and velocities),
    /// then every moving object by name (pose and velocity).
    fn observation_hashes(&self) -> Vec<(String, u64)> {
        let w = self.world();
        let s = w.robot_state(self.robot());
        let mut out = vec![(
            "joints".to_string(),
            crate::util::hash_f64s(s.q.iter().chain(&s.qd).copied()),
        )];
        for (name, values) in w.moving_objects() {
            out.push((name, crate::util::hash_f64s(values)));
        }
        out
    }

    /// A hash of [`SceneView::command_values`].
    fn command_hash(&self) -> u64 {
        crate::util::hash_f64s(self.command_values())
    }
}

/// Why a scene cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum TaskError {
    /// The robot description.
    #[error(transparent)]
    Urdf(#[from] crate::robot::UrdfError),
    /// The controller.
    #[error(transparent)]
    Control(#[from] crate::control::ControlError),
    /// The robot does not fit the scene.
    #[error("{0}")]
    Config(String),
    /// Values of the scene's config out of range, each naming its field.
    #[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
    Fields(Vec<crate::util::FieldError>),
}
