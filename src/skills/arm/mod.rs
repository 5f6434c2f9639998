//! The arm kind's leaves: seed 001's scripted primitives (prime, descend, grasp, ascend,
//! ungrasp), the conditions a goal is written from, the features a learned leaf observes and
//! the rewards it is trained on.

mod conditions;
mod features;
mod gripper;
mod motion;
mod reward;

pub use features::{ArmFeature, ArmLayout};

use crate::bt::{Context, Registry, RegistryError};
use crate::task::{ArmEnv, ArmView};

/// What an arm leaf runs against: the robot's observed view (`task::ArmView`) and the engine's
/// clock. The scripted leaves and conditions are written over it, not over the Rapier world,
/// so they read only what the robot observes, and any world that supplies the view runs them.
pub trait ArmContext: ArmView + Context + 'static {}

impl<T: ArmView + Context + 'static> ArmContext for T {}

// Where the scene meets its leaves: the engine reads only its clock.
impl Context for ArmEnv {
    fn now_s(&self) -> f64 {
        ArmView::now(self)
    }
}

impl Context for crate::task::ObservedArm {
    fn now_s(&self) -> f64 {
        ArmView::now(self)
    }
}

/// Registers every arm leaf for arms of `layout` (the learned leaves' feature widths), in any
/// world that gives the robot's view: arbor's Rapier scene, or one it does not simulate.
pub fn register_arm<E: ArmContext>(
    r: &mut Registry<E>,
    layout: &ArmLayout,
) -> Result<(), RegistryError> {
    motion::register(r)?;
    gripper::register(r)?;
    conditions::register(r)?;
    super::policy::register(r, true, layout)?;
    super::agent::register(r, layout)?;
    super::choose::register(r, layout)?;
    Ok(())
}

/// A registry with the built-in nodes and every arm leaf, for the seeds' 7-joint arms.
pub fn arm_registry() -> Registry<ArmEnv> {
    arm_registry_for(&ArmLayout::default())
}

/// [`arm_registry`] for arms of `layout`.
pub fn arm_registry_for(layout: &ArmLayout) -> Registry<ArmEnv> {
    let mut r = Registry::new();
    register_arm(&mut r, layout).expect("arm leaves have distinct names");
    r
}
