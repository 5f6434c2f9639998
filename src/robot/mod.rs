//! Robot descriptions and their rigid-body maths: a URDF (parsed with urdf-rs) becomes a
//! [`Model`] — moving bodies in topological order, each with one joint, fixed links folded into
//! them — and the model gives forward kinematics, Jacobians, the joint-space mass matrix, gravity
//! and bias torques on nalgebra. Knows nothing of Rapier or trees.

mod dynamics;
mod error;
mod ik;
mod kinematics;
mod model;
mod urdf;

pub use error::UrdfError;
pub use ik::{IkSolution, PositionIk, REACHED_M};
pub use kinematics::Poses;
pub use model::{Body, Frame, JointKind, JointLimits, Model, Shape, ShapeKind};
pub use urdf::{load_urdf, parse_urdf};

/// Standard gravity, m/s², pointing down the world z axis.
pub const GRAVITY: nalgebra::Vector3<f64> = nalgebra::Vector3::new(0.0, 0.0, -9.81);
