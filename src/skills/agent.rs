//! The `agent` leaf: the slot an outside agent fills (a Python policy being trained through
//! `arbor.make_env`). It declares its observation features as `policy` does and commands the
//! scene's action through the same guard; each tick it hands its observation to the agent
//! attached to the registry ([`super::attach`]) and acts on the action that comes back. With no agent
//! attached (`run-tree`), the leaf runs its `model` as a `policy` leaf would, so the policy
//! trained in the slot runs in the same tree once exported.
//!
//! | leaf | Success | Failure | Running |
//! | --- | --- | --- | --- |
//! | agent | — | the agent went away, the guard refused its action, the observation cannot be made, or no agent and no `model` | otherwise: it acts until a condition or decorator above it ends it |

use std::sync::Arc;

use crate::bt::{
    KindSpec, Leaf, LeafArgs, LeafBuilder, LeafContext, LeafError, Registry, RegistryError, Status,
};
use crate::learn::{PolicyScene, observe_all, parse_features};

/// An agent that acts in `agent` leaves: given the scene and the leaf's observation, the action
/// to command, or `None` when it has gone away (the leaf then fails).
pub trait Agent<S>: Send + Sync {
    /// The action for the observation `obs` the leaf at `path` made in `scene`.
    fn act(&self, scene: &S, path: &str, obs: &[f32]) -> Option<Vec<f32>>;
}

struct Slot<S: PolicyScene> {
    features: Vec<S::Feature>,
    obs: Vec<f32>,
    agent: Arc<dyn Agent<S>>,
    path: String,
}

impl<S: PolicyScene> Leaf<S> for Slot<S>
where
    S::Feature: Send,
{
    fn on_running(&mut self, cx: &mut LeafContext<'_, S>) -> Status {
        if let Err(e) = observe_all(cx.ctx, &self.features, &mut self.obs) {
            tracing::warn!(leaf = %self.path, "agent: {e}");
            return Status::Failure;
        }
        let Some(a) = self.agent.act(cx.ctx, &self.path, &self.obs) else {
            return Status::Failure;
        };
        super::policy::command(cx.ctx, &a, &self.path, "agent")
    }
}

/// A leaf that has no agent and no model to act: it fails on its first tick, saying so.
struct Unfilled(String);

impl<S> Leaf<S> for Unfilled {
    fn on_running(&mut self, _cx: &mut LeafContext<'_, S>) -> Status {
        tracing::error!(leaf = %self.0, "agent: no agent is attached and the leaf names no `model`");
        Status::Failure
    }
}

fn spec<S: PolicyScene>() -> KindSpec {
    let spec = KindSpec::action(
        "agent",
        "the slot an outside agent fills (arbor.make_env); without one, its `model` acts as `policy`",
    )
    .learned(crate::bt::Learned::Slot)
    .input::<String>(
        "observation",
        "feature names, comma-separated, in the order the agent takes them",
    )
    .input_or::<String>(
        "model",
        String::new(),
        "ONNX file run in the slot when no agent is attached (run-tree), relative to this tree file",
    );
    super::policy::action_port::<S>(spec)
}

/// The observation features an `agent` leaf's arguments declare in a world of `layout`, with
/// their component names.
pub fn declared<S: PolicyScene>(
    a: &LeafArgs<'_>,
    layout: &S::Layout,
) -> Result<(Vec<S::Feature>, Vec<String>), LeafError> {
    let observation = a.literal_str("observation")?.unwrap_or_default();
    super::policy::declared_action::<S>(a)?;
    parse_features::<S>(&observation, layout).map_err(|e| LeafError::Port {
        port: "observation".into(),
        source: Box::new(e),
    })
}

/// Registers `agent` for scene `S` in worlds of `layout`, filled by its model (or by nothing)
/// until [`attach`].
pub(crate) fn register<S: PolicyScene>(
    r: &mut Registry<S>,
    layout: &S::Layout,
) -> Result<(), RegistryError>
where
    S::Feature: Send,
{
    let policy = super::policy::builder::<S>(false, layout.clone());
    let layout = layout.clone();
    let build: LeafBuilder<S> = Arc::new(move |a: &LeafArgs<'_>| {
        declared::<S>(a, &layout)?;
        match a.literal_str("model")?.filter(|m| !m.is_empty()) {
            Some(_) => policy(a),
            None => Ok(Box::new(Unfilled(a.path().to_owned())) as Box<dyn Leaf<S>>),
        }
    });
    r.register(spec::<S>(), build)
}

/// Makes `agent` leaves of trees built from `r` (for worlds of `layout`) act through `agent`
/// instead of their model ([`super::attach`] attaches `choose` nodes too).
pub(crate) fn attach<S: PolicyScene>(
    r: &mut Registry<S>,
    agent: Arc<dyn Agent<S>>,
    layout: S::Layout,
) where
    S::Feature: Send,
{
    let build: LeafBuilder<S> = Arc::new(move |a: &LeafArgs<'_>| {
        let (features, names) = declared::<S>(a, &layout)?;
        Ok(Box::new(Slot::<S> {
            features,
            obs: Vec::with_capacity(names.len()),
            agent: agent.clone(),
            path: a.path().to_owned(),
        }) as Box<dyn Leaf<S>>)
    });
    r.rebind("agent", build)
        .expect("every scene registry registers `agent`");
}
