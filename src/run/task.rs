//! From a tree file to everything a run needs: the world its `task:` names, the registry of
//! that world's leaves, the checked plan (every leaf built once, models loaded), the scene
//! read from its files with `--world` overrides and checked, the goal's blackboard keys
//! resolved, and the robot loaded. Every failure is a located load error.

use std::any::Any;
use std::path::Path;
use std::sync::Arc;

use super::kinds::{Kind, SceneKind, kind_for};
use crate::bt::{LoadError, LoadErrors, Location, ManualClock, Plan, Registry};
use crate::learn::{PolicyScene, RewardScene};
use crate::robot::Model;
use crate::task::{ArmEnv, ArmScene, HockeyConfig, HockeyEnv, Scene};

/// The kinds a tree's `task:` can name, for messages.
pub fn worlds() -> String {
    super::kinds::kind_names()
}

/// Reads only the `task:` of a file, so its world's registry can check the rest.
pub fn task_of(path: &Path) -> Option<String> {
    let src = std::fs::read_to_string(path).ok()?;
    if src.len() > 4 << 20 {
        return None;
    }
    // The limits first (depth, aliases), in time linear in the file: serde_yaml alone takes
    // time quadratic in the nesting depth before it refuses a deep file. A file past them has
    // no task here, and the loader reports why.
    crate::bt::yaml::positions(&src, &crate::bt::Limits::default()).ok()?;
    let v: serde_yaml::Value = serde_yaml::from_str(&src).ok()?;
    v.get("task")?.as_str().map(str::to_owned)
}

pub(super) fn file_error(file: &Path, message: String) -> LoadErrors {
    LoadErrors(vec![LoadError {
        location: Location::file(Arc::new(file.to_path_buf())),
        node_path: None,
        message,
    }])
}

/// Loads and checks a tree file against its world's registry; building one tree loads its
/// models and checks every leaf before any episode runs. The kind comes back for loading the
/// world.
pub fn plan_tree(file: &Path) -> Result<(Plan, &'static dyn Kind), LoadErrors> {
    let kind = kind_for(task_of(file).as_deref()).map_err(|m| file_error(file, m.to_string()))?;
    Ok((kind.plan(file)?, kind))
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
            Inner::Clock(plan, _) => Err(super::env::usage(
                &plan,
                "the tree has no `task:`, so no scene for an agent to act in".into(),
            )),
            Inner::Scene(s) => s.agent_env(reward),
        }
    }
}

/// Reads an arm scene for `plan`: the scene files, the overrides, the checks, the goal's keys.
pub fn arm_scene(plan: &Plan, overrides: &[String]) -> Result<ArmScene, LoadErrors> {
    let kind = super::kinds::ArmKind::default_scene();
    Ok(super::kinds::ArmKind::read(plan, Some(&kind), overrides, false)?.0)
}

/// Reads the air-hockey scene for `plan`.
pub fn hockey_scene(plan: &Plan, overrides: &[String]) -> Result<HockeyConfig, LoadErrors> {
    let kind = super::kinds::HockeyKind::default_scene();
    Ok(super::kinds::HockeyKind::read(plan, Some(&kind), overrides, false)?.0)
}

/// Loads a tree of scene `S` and its scene; an error if the tree is of another world.
fn load_as<S: Scene>(file: &Path, overrides: &[&str], what: &str) -> Result<Setup<S>, LoadErrors> {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load(file, &o)?
        .into_setup()
        .ok_or_else(|| file_error(file, format!("not a tree of {what}")))
}

/// Loads an arm tree (`task: stack`) and its scene; an error if the tree is of another world.
pub fn load_arm(file: &Path, overrides: &[&str]) -> Result<Setup<ArmEnv>, LoadErrors> {
    load_as(file, overrides, "an arm scene (`task: stack`)")
}

/// Loads an air-hockey tree (`task: hockey`) and its scene.
pub fn load_hockey(file: &Path, overrides: &[&str]) -> Result<Setup<HockeyEnv>, LoadErrors> {
    load_as(file, overrides, "the air-hockey scene (`task: hockey`)")
}

/// An arm scene for a plan made from a string (tests, embedding): the scene its `world:`
/// names, or the default one, with the robot.
pub fn arm_setup(plan: Plan, overrides: &[&str]) -> Result<Setup<ArmEnv>, LoadErrors> {
    use super::kinds::ArmKind;
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let (config, model) = ArmKind::read(&plan, Some(&ArmKind::default_scene()), &o, false)?;
    Ok(Setup {
        plan,
        registry: ArmKind::registry(),
        config,
        model,
    })
}

/// Loads a tree and its world: the plan, the registry, the scene and the robot.
pub fn load(file: &Path, overrides: &[String]) -> Result<Loaded, LoadErrors> {
    let (plan, kind) = plan_tree(file)?;
    load_plan(plan, kind, overrides)
}

/// [`load`] for a plan already checked, of `kind`.
pub fn load_plan(
    plan: Plan,
    kind: &'static dyn Kind,
    overrides: &[String],
) -> Result<Loaded, LoadErrors> {
    kind.load(plan, overrides)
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
    ) -> Result<super::Episode<S::Trace>, super::EpisodeError> {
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
    ) -> Result<Vec<super::Episode<S::Trace>>, (usize, super::EpisodeError)>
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
