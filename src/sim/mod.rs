//! The Rapier world: bodies, colliders, robots as reduced-coordinate multibodies, stepping at a
//! fixed dt, exact joint torques, and state read back. Rapier speaks glam (f32); everything here
//! converts at its edge, so nalgebra f64 types and our own handles are all that leave it.

mod convert;
mod robot;
mod view;
mod world;
mod world_robot;

pub use robot::RobotState;
pub use view::{BodyView, ShapeView};
pub use world::{BLOW_UP, BlowUp, BodyShape, ObjectId, RobotId, SimParams, Unsound, World};
