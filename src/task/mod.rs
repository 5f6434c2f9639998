//! Scenes and their rules, and the environment that joins world, controllers and task and
//! steps one control period. Knows nothing of trees beyond being a [`crate::bt::Context`].

mod arm_env;
mod hockey;
mod puck;
mod stack;

pub use arm_env::Trace;
pub use arm_env::{ArmCommand, ArmEnv};
pub use hockey::{HockeyConfig, HockeyEnv, HockeyTask, HockeyTrace, ServeOutcome, VIOLATION_KINDS};
pub use puck::{PuckModel, PuckState};
pub use stack::{StackConfig, StackGoal, StackStart};

/// Why a scene cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum TaskError {
    /// The robot description.
    #[error(transparent)]
    Urdf(#[from] crate::robot::UrdfError),
    /// The controller.
    #[error(transparent)]
    Control(#[from] crate::control::ControlError),
    /// A scene parameter out of range.
    #[error("scene parameter `{name}`: {message}")]
    Param {
        /// Which.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The robot does not fit the scene.
    #[error("{0}")]
    Config(String),
}
