//! A tree ready to run: its checked plan with its scene read and its robot loaded
//! ([`Setup`]), and the same with the scene's type erased ([`Loaded`]), which the runner,
//! the agent environment and the log tools drive without knowing the kind.

use std::any::Any;
use std::path::Path;
use std::sync::Arc;

use crate::bt::{LoadError, LoadErrors, Location, ManualClock, Plan, Registry};
use crate::learn::{PolicyScene, RewardScene};
use crate::robot::Model;
use crate::task::Scene;

/// A load error at a file as a whole.
pub(crate) fn file_error(file: &Path, message: String) -> LoadErrors {
    LoadErrors(vec![LoadError {
        location: Location::file(Arc::new(file.to_path_buf())),
        node_path: None,
        message,
    }])
}

/// Everything an episode of a scene needs.
pub struct Setup<S: Scene> {
    /// The checked tree.
    pub plan: Plan,
    /// The leaves of its world.
    pub registry: Registry<S>,
    /// The scene, read and checked.
    pub config: S::Config,
    /// The robot.
    pub model: Arc<Model>,
}

/// A tree ready to run in its world, whatever its kind.
pub struct Loaded(Inner);

enum Inner {
    /// No world: the engine's clock alone.
    Clock(Plan, Registry<ManualClock>),
    /// A scene of some kind.
    Scene(Box<dyn LoadedScene>),
}

/// What a runner does with a loaded scene, its type erased.
pub(crate) trait LoadedScene: Send + Sync {
    fn plan(&self) -> &Plan;
    fn execute(
        &self,
        run: &super::RunPlan,
        progress: &(dyn Fn(bool) + Sync),
    ) -> Result<super::RunOutcome, super::RunError>;
    fn agent_env(
        self: Box<Self>,
        reward: crate::learn::Reward,
    ) -> Result<super::AgentEnv, super::EnvError>;
    fn into_any(self: Box<Self>) -> Box<dyn Any>;
}

impl<S> LoadedScene for Setup<S>
where
    S: Scene + crate::bt::Context + PolicyScene + RewardScene + super::plot::PlotScene,
    S::Trace: Send,
    S::Feature: Send,
    S::Config: 'static,
{
    fn plan(&self) -> &Plan {
        &self.plan
    }

    fn execute(
        &self,
        run: &super::RunPlan,
        progress: &(dyn Fn(bool) + Sync),
    ) -> Result<super::RunOutcome, super::RunError> {
        super::run_scene(self, run, progress)
    }

    fn agent_env(
        self: Box<Self>,
        reward: crate::learn::Reward,
    ) -> Result<super::AgentEnv, super::EnvError> {
        super::AgentEnv::start(*self, reward)
    }

    fn into_any(self: Box<Self>) -> Box<dyn Any> {
        self
    }
}

impl Loaded {
    /// A scene's tree, loaded.
    pub fn new<S>(setup: Setup<S>) -> Loaded
    where
        S: Scene + crate::bt::Context + PolicyScene + RewardScene + super::plot::PlotScene,
        S::Trace: Send,
        S::Feature: Send,
        S::Config: 'static,
    {
        Loaded(Inner::Scene(Box::new(setup)))
    }

    /// An engine-only tree.
    pub fn clock(plan: Plan, registry: Registry<ManualClock>) -> Loaded {
        Loaded(Inner::Clock(plan, registry))
    }

    /// The checked tree.
    pub fn plan(&self) -> &Plan {
        match &self.0 {
            Inner::Clock(p, _) => p,
            Inner::Scene(s) => s.plan(),
        }
    }

    /// The setup of scene `S`, if the tree is of that scene.
    pub fn into_setup<S: Scene>(self) -> Option<Setup<S>> {
        match self.0 {
            Inner::Clock(..) => None,
            Inner::Scene(s) => s.into_any().downcast::<Setup<S>>().ok().map(|b| *b),
        }
    }

    /// Runs it as `run` asks; `progress` is told each finished episode's success.
    pub(super) fn execute(
        &self,
        run: &super::RunPlan,
        progress: &(dyn Fn(bool) + Sync),
    ) -> Result<super::RunOutcome, super::RunError> {
        match &self.0 {
            Inner::Clock(plan, r) => super::session::run_clock(plan, r, run),
            Inner::Scene(s) => s.execute(run, progress),
        }
    }

    /// The agent environment of it, rewarded by `reward`.
    pub(super) fn agent_env(
        self,
        reward: crate::learn::Reward,
    ) -> Result<super::AgentEnv, super::EnvError> {
        match self.0 {
            Inner::Clock(plan, _) => Err(super::env_spec::usage(
                &plan,
                "the tree has no `task:`, so no scene for an agent to act in".into(),
            )),
            Inner::Scene(s) => s.agent_env(reward),
        }
    }
}

impl<S> Setup<S>
where
    S: Scene + crate::bt::Context + crate::learn::PolicyScene,
{
    /// Runs episode `index` of a run seeded `seed`, keeping what `keep` asks.
    pub fn episode(
        &self,
        index: usize,
        keep: super::Keep,
        seed: u64,
    ) -> Result<super::EpisodeOf<S>, super::EpisodeError> {
        super::episode(
            &self.plan,
            &self.registry,
            &self.config,
            self.model.clone(),
            index,
            super::episode_seed(seed, index),
            keep,
        )
    }

    /// Runs episodes `0..n` of a run seeded `seed` on `threads` threads; an error if any
    /// episode gave no result (the first one's index and error).
    pub fn episodes(
        &self,
        seed: u64,
        n: usize,
        threads: usize,
    ) -> Result<Vec<super::EpisodeOf<S>>, (usize, super::EpisodeError)>
    where
        S::Trace: Send,
    {
        let batch = super::in_parallel(
            n,
            threads,
            &|i| self.episode(i, super::Keep::default(), seed),
            &|_| {},
            None,
        );
        match batch.errors.first() {
            Some((i, e)) => Err((*i, e.clone())),
            None => Ok(batch.done),
        }
    }

    /// Builds the scene of episode `index` of a run seeded `seed`, without a tree.
    pub fn scene(&self, index: usize, seed: u64) -> Result<S, crate::task::TaskError> {
        S::build(
            &self.config,
            self.model.clone(),
            super::episode_seed(seed, index),
        )
    }
}
