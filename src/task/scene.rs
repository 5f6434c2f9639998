//! The scene contract: what every scene (the arm scenes, the air-hockey table) offers the
//! runners, recorders, plots and the Python environments, so that none of them knows which
//! scene it drives. Built from a config and a seed; stepped one control period at a time (the
//! controllers run at the physics rate underneath); a clock; a referee that gives the goal's
//! state; a trace for plots; a [`SceneView`] for recordings. Observation features by name are
//! the same contract's learning side, `learn::PolicyScene`, which lives with the features.

use std::sync::Arc;

use super::{SceneView, TaskError};
use crate::robot::Model;

/// Why an episode cannot go on: past it nothing is physics, so the runner ends the episode as a
/// failure with this reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Fault {
    /// A leaf or policy commanded a value that is not finite.
    #[error("{0}")]
    Command(String),
    /// The simulation stopped being numbers, or a body left the bounds of a sound one
    /// ([`crate::sim::BLOW_UP`]).
    #[error("{0}")]
    BlowUp(String),
}

/// The referee's reason when the goal was not judged because the tree did not succeed; the
/// runner, which knows how the tree ended, says which way (failed, or running at the horizon)
/// and in which leaf.
pub const TREE_UNSUCCESSFUL: &str = "the tree did not succeed";

/// The referee's verdict on an episode.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Verdict {
    /// The task succeeded.
    pub success: bool,
    /// The goal's tests and their values at the end, e.g. `on_top(cubeA, on: cubeB)=true`.
    pub detail: String,
    /// Why it failed, naming the goal condition that was false (empty on success).
    pub failed: Option<String>,
}

/// What a scene kind's episodes tell beside success and the goal's tests, and how a run's
/// report totals it; a kind with nothing more to tell uses `()`.
pub trait Outcome: Clone + std::fmt::Debug + Send + 'static {
    /// The report's fields for a run's episodes, each with its index (e.g. how many episodes
    /// violated each constraint, and how the serves ended).
    fn report(episodes: &[(usize, &Self)]) -> serde_json::Map<String, serde_json::Value>;

    /// The constraint kinds the episode violated (none by default).
    fn violations(&self) -> &[&'static str] {
        &[]
    }
}

impl Outcome for () {
    fn report(_: &[(usize, &Self)]) -> serde_json::Map<String, serde_json::Value> {
        serde_json::Map::new()
    }
}

/// A scene an episode runs in.
pub trait Scene: SceneView + Sized + Send + 'static {
    /// Its parameters, as its file gives them (checked).
    type Config: Send + Sync;
    /// What its plots are drawn from.
    type Trace: Clone + Send;
    /// What its episodes tell beside success (air hockey: its serves and violations), and
    /// how a run's report totals it.
    type Outcome: Outcome;

    /// The scene of `seed`: the same seed gives the same scene, bit for bit.
    fn build(config: &Self::Config, model: Arc<Model>, seed: u64) -> Result<Self, TaskError>;

    /// Simulated time, s.
    fn time_s(&self) -> f64;

    /// Control periods stepped.
    fn control_ticks(&self) -> u64;

    /// The control period, s.
    fn control_period_s(&self) -> f64;

    /// Advances one control period under the leaves' latest command.
    fn step_period(&mut self);

    /// The episode is over whatever the tree does: the horizon, an absorbing state.
    fn ended(&self) -> bool;

    /// Why the episode cannot go on (a numerical blow-up: a state or command not finite, a
    /// body beyond [`crate::sim::BLOW_UP`]), once it happened; the runner ends the episode as a
    /// failure with this reason, and the scene steps no further.
    fn fault(&self) -> Option<&Fault>;

    /// The scene plays on after the tree has finished, the arm holding its last command, until
    /// [`Scene::ended`] (air hockey: every serve is played); else the episode ends with the tree.
    fn plays_on(&self) -> bool {
        false
    }

    /// The referee, once the episode is over: `tree_succeeded` says how the tree ended. It may
    /// step the scene further (a goal's hold), calling `stepped` after each period.
    fn judge(&mut self, tree_succeeded: bool, stepped: &mut dyn FnMut(&Self)) -> Verdict;

    /// Every movable object's final centre, by name.
    fn final_positions(&self) -> Vec<(String, [f64; 3])>;

    /// Constraint kinds violated so far (none by default).
    fn violations(&self) -> Vec<&'static str> {
        Vec::new()
    }

    /// Named measurements of the episode for the report (each reported as its largest over a
    /// run), e.g. the worst tracking error; none by default.
    fn diagnostics(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }

    /// The episode's outcome so far, as its kind tells it.
    fn outcome(&self) -> Self::Outcome;

    /// Starts keeping a trace for plots.
    fn record_trace(&mut self);

    /// The trace kept so far.
    fn trace(&self) -> Option<&Self::Trace>;
}
