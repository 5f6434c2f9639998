//! The `choose` node of every scene: a learned choice among subtrees. Its chooser reads the
//! declared observation features, as `policy` does, and picks a child: from its ONNX `model`
//! (one output per child, the largest wins), or under `arbor.make_env` from the outside agent,
//! whose discrete action is the child's index ([`super::attach`]). The engine keeps the
//! choice (`rechoose`) and halts the child a new choice leaves (`bt/nodes/choose.rs`).
//!
//! | node | Success / Failure | Running |
//! | --- | --- | --- |
//! | choose | the chosen child's; Failure when the model fails, the agent went away, its action names no child, or there is neither agent nor `model` | the chosen child runs |

use std::sync::Arc;

use super::agent::Agent;
use super::policy::{Cache, load_cached, resolve};
use crate::bt::{
    Chooser, ChooserBuilder, KindSpec, LeafArgs, LeafError, Learned, Registry, RegistryError,
};
use crate::learn::{PolicyScene, PolicySession, list_items, observe_all, parse_features};

/// The kind's name: a tree writes `choose: { observation: ..., model: ..., children: [...] }`.
pub const CHOOSE: &str = "choose";

fn spec() -> KindSpec {
    KindSpec::chooser(
        CHOOSE,
        "Choose",
        "runs the child a learned policy picks from its observation (an outside agent's discrete action under arbor.make_env)",
    )
    .learned(Learned::Slot)
    .input::<String>(
        "observation",
        "feature names, comma-separated, in the order the model (or agent) takes them",
    )
    .input_or::<String>(
        "model",
        String::new(),
        "ONNX file with one output per child (the largest is chosen), relative to this tree file; without one an outside agent chooses",
    )
}

/// The observation features a `choose` node declares, with their component names.
pub fn declared<S: PolicyScene>(
    a: &LeafArgs<'_>,
    layout: &S::Layout,
) -> Result<(Vec<S::Feature>, Vec<String>), LeafError> {
    let observation = a.literal_str("observation")?.unwrap_or_default();
    parse_features::<S>(&observation, layout).map_err(|e| LeafError::Port {
        port: "observation".into(),
        source: Box::new(e),
    })
}

/// The node's observation of `scene` into `obs`, or `false` (said) when it cannot be made.
fn observe<S: PolicyScene>(
    scene: &S,
    features: &[S::Feature],
    obs: &mut Vec<f32>,
    node: &str,
) -> bool {
    match observe_all(scene, features, obs) {
        Ok(()) => true,
        Err(e) => {
            tracing::warn!(node, "choose: {e}");
            false
        }
    }
}

struct ModelChoice<S: PolicyScene> {
    features: Vec<S::Feature>,
    session: PolicySession,
    obs: Vec<f32>,
    path: String,
}

impl<S: PolicyScene> Chooser<S> for ModelChoice<S>
where
    S::Feature: Send,
{
    fn choose(&mut self, scene: &S, children: usize) -> Option<usize> {
        if !observe(scene, &self.features, &mut self.obs, &self.path) {
            return None;
        }
        let scores = match self.session.run(&self.obs) {
            Ok(s) => s,
            Err(e) => {
                tracing::warn!(node = %self.path, "choose: {e}");
                return None;
            }
        };
        if scores.len() != children || scores.iter().any(|s| !s.is_finite()) {
            tracing::warn!(node = %self.path, ?scores, "choose: the model's scores are not one finite number per child");
            return None;
        }
        // The first of equal scores, so a tie is decided the same way every time.
        let mut best = 0;
        for (k, s) in scores.iter().enumerate() {
            if *s > scores[best] {
                best = k;
            }
        }
        Some(best)
    }
}

/// The child index an agent's discrete action names, if it names one of `children`.
pub fn child_of(action: &[f32], children: usize) -> Option<usize> {
    let a = *action.first()?;
    (a.is_finite() && a >= 0.0 && a.fract() == 0.0 && (a as usize) < children).then_some(a as usize)
}

struct AgentChoice<S: PolicyScene> {
    features: Vec<S::Feature>,
    obs: Vec<f32>,
    agent: Arc<dyn Agent<S>>,
    path: String,
}

impl<S: PolicyScene> Chooser<S> for AgentChoice<S>
where
    S::Feature: Send,
{
    fn choose(&mut self, scene: &S, children: usize) -> Option<usize> {
        if !observe(scene, &self.features, &mut self.obs, &self.path) {
            return None;
        }
        let a = self.agent.act(scene, &self.path, &self.obs)?;
        let k = child_of(&a, children);
        if k.is_none() {
            tracing::warn!(node = %self.path, ?a, children, "choose: the agent's action names no child");
        }
        k
    }
}

/// A `choose` node with no agent and no model: it fails when first asked, saying so.
struct Unfilled(String);

impl<S> Chooser<S> for Unfilled {
    fn choose(&mut self, _: &S, _: usize) -> Option<usize> {
        tracing::error!(node = %self.0, "choose: no agent is attached and the node names no `model`");
        None
    }
}

/// Registers `choose` for scene `S` in worlds of `layout`, choosing by its model (or failing)
/// until an agent is attached.
pub(crate) fn register<S: PolicyScene>(
    r: &mut Registry<S>,
    layout: &S::Layout,
) -> Result<(), RegistryError>
where
    S::Feature: Send,
{
    let cache: Cache = Arc::default();
    let layout = layout.clone();
    let build: ChooserBuilder<S> = Arc::new(move |a: &LeafArgs<'_>| {
        let (features, names) = declared::<S>(a, &layout)?;
        let Some(model) = a.literal_str("model")?.filter(|m| !m.is_empty()) else {
            return Ok(Box::new(Unfilled(a.path().to_owned())) as Box<dyn Chooser<S>>);
        };
        let observation = a.literal_str("observation")?.unwrap_or_default();
        let listed: Vec<&str> = list_items(&observation).collect();
        let policy = load_cached(
            &cache,
            &resolve(a.file(), &model),
            (names.len(), &format!("observation [{}]", listed.join(", "))),
            (
                a.children(),
                &format!("a score for each of the {} children", a.children()),
            ),
        )?;
        Ok(Box::new(ModelChoice::<S> {
            features,
            session: policy
                .session()
                .map_err(|e| LeafError::Model(Box::new(e)))?,
            obs: Vec::with_capacity(names.len()),
            path: a.path().to_owned(),
        }) as Box<dyn Chooser<S>>)
    });
    r.register_chooser(spec(), build)
}

/// Makes `choose` nodes of trees built from `r` choose by `agent`'s discrete action.
pub(crate) fn attach<S: PolicyScene>(
    r: &mut Registry<S>,
    agent: Arc<dyn Agent<S>>,
    layout: S::Layout,
) where
    S::Feature: Send,
{
    let build: ChooserBuilder<S> = Arc::new(move |a: &LeafArgs<'_>| {
        let (features, names) = declared::<S>(a, &layout)?;
        Ok(Box::new(AgentChoice::<S> {
            features,
            obs: Vec::with_capacity(names.len()),
            agent: agent.clone(),
            path: a.path().to_owned(),
        }) as Box<dyn Chooser<S>>)
    });
    r.rebind_chooser(CHOOSE, build)
        .expect("every scene registry registers `choose`");
}

#[cfg(test)]
mod tests {
    use super::child_of;

    #[test]
    fn an_agents_action_names_a_child_only_as_a_whole_index_in_range() {
        assert_eq!(child_of(&[2.0], 3), Some(2));
        assert_eq!(child_of(&[0.0], 3), Some(0));
        assert_eq!(child_of(&[3.0], 3), None);
        assert_eq!(child_of(&[-1.0], 3), None);
        assert_eq!(child_of(&[1.5], 3), None);
        assert_eq!(child_of(&[f32::NAN], 3), None);
        assert_eq!(child_of(&[], 3), None);
    }
}
