//! The leaves, over the scenes: on an arm scene seed 001's scripted primitives (prime, descend,
//! grasp, ascend, ungrasp) and the conditions (holding, gripper_closed_for, on_top, over,
//! descended, in_region, lifted, upright — the same tests a scene's goal is written from); on the
//! air-hockey scene hit, defend, ready and the puck conditions; the learned `policy` leaf on both.
//! Each primitive is a closed-loop feedback policy on the current observation, so it can act from
//! any state a learned policy leaves behind, and fails when its goal becomes impossible. This is
//! where the engine's `Context` is implemented for the scenes. A kind's leaves, its observation
//! features and its rewards live in its folder (`arm/`, `hockey/`); `policy`, `agent` and the
//! learned choice among subtrees, `choose`, serve every kind.

pub mod agent;
pub mod arm;
pub mod choose;
pub mod hockey;
mod policy;

pub use arm::{ArmFeature, ArmLayout, arm_registry, arm_registry_for, register_arm};
pub use hockey::{
    HockeyFeature, HockeyLayout, hockey_registry, hockey_registry_for, register_hockey,
};

use crate::learn::list_items;

/// Makes the outside `agent` act in trees built from `r` (for worlds of `layout`): `agent`
/// leaves act through it instead of their model, and `choose` nodes choose by its discrete
/// action.
pub fn attach<S: crate::learn::PolicyScene>(
    r: &mut crate::bt::Registry<S>,
    agent: std::sync::Arc<dyn agent::Agent<S>>,
    layout: S::Layout,
) where
    S::Feature: Send,
{
    choose::attach(r, agent.clone(), layout.clone());
    agent::attach(r, agent, layout);
}

/// The features the learned leaves (`policy`, `agent`) of `plan` observe, in tree order, each
/// once: what a dataset recorded from the tree must hold to train them again.
pub fn observed_features(plan: &crate::bt::Plan) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for n in plan.learned_leaves() {
        for name in list_items(n.literal_str("observation").unwrap_or_default()) {
            if !names.iter().any(|m| m == name) {
                names.push(name.to_owned());
            }
        }
    }
    names
}

/// Reads a string port, logging and returning `None` if it cannot be read.
pub(crate) fn read_str(
    p: &crate::bt::Input<String>,
    bb: &crate::bt::Blackboard,
    what: impl std::fmt::Display,
) -> Option<String> {
    match p.get(bb) {
        Ok(s) => Some(s.to_owned()),
        Err(e) => {
            tracing::warn!(error = %e, "{what}");
            None
        }
    }
}
