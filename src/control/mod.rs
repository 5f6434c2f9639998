//! Control laws: a command plus the robot's measured joint state in, joint torques out.
//! Operational-space control of a tool point and a force-limited parallel gripper; the joint
//! PD chain with its safety filter below every leaf (`safety`). Knows
//! nothing of Rapier or of trees: state comes as joint vectors, the model gives the maths.

mod gripper;
mod osc;
mod pd;
mod safety;

pub use gripper::{Gripper, GripperGains};
pub use osc::{Osc, OscGains};
pub use pd::{JointPd, PdGains};
pub use safety::{SafetyBox, SafetyFilter, SafetyHeight};

/// Why a controller cannot be built for a model.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// A joint or frame the controller needs is not in the model.
    #[error("robot `{robot}` has no {what} `{name}`")]
    Missing {
        /// Robot name.
        robot: String,
        /// `joint` or `frame`.
        what: &'static str,
        /// The missing name.
        name: String,
    },
    /// Gains or limits of the wrong length.
    #[error("{what}: expected {expected} values, found {found}")]
    Length {
        /// Which parameter.
        what: &'static str,
        /// Expected count.
        expected: usize,
        /// Given count.
        found: usize,
    },
}
