//! From a tree file to everything a run needs: the world its `task:` names, the registry of
//! that world's leaves, the checked plan (every leaf built once, models loaded), the scene
//! read from its files with `--world` overrides and checked, the goal's blackboard keys
//! resolved, and the robot loaded. Every failure is a located load error.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::world::WorldDoc;
use crate::bt::{LoadError, LoadErrors, Loader, Location, ManualClock, Plan, Registry, Value};
use crate::robot::Model;
use crate::task::{ArmEnv, ArmScene, HockeyConfig, HockeyEnv, Scene};

/// The worlds a tree's `task:` can name.
pub const WORLDS: &str = "none, arm (alias stack), hockey";

/// The scene a tree of `task: stack` runs in when its `world:` names none.
pub fn default_arm_scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/stack.yaml")
}

/// The scene a tree of `task: hockey` runs in when its `world:` names none.
pub fn default_hockey_scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/hockey.yaml")
}

/// The registry of the world a tree names.
pub enum Reg {
    /// No world: the engine's clock alone.
    Clock(Registry<ManualClock>),
    /// An arm scene.
    Arm(Registry<ArmEnv>),
    /// The air-hockey table.
    Hockey(Registry<HockeyEnv>),
}

/// Evaluates `$e` with `$r` bound to whichever registry a [`Reg`] holds.
#[macro_export]
macro_rules! with_reg {
    ($reg:expr, $r:ident => $e:expr) => {
        match $reg {
            $crate::run::Reg::Clock($r) => $e,
            $crate::run::Reg::Arm($r) => $e,
            $crate::run::Reg::Hockey($r) => $e,
        }
    };
}

/// The registry for `task:`, or why there is none.
pub fn registry_for(task: Option<&str>) -> Result<Reg, String> {
    match task {
        None | Some("none") => Ok(Reg::Clock(Registry::new())),
        Some("stack" | "arm") => Ok(Reg::Arm(crate::skills::arm_registry())),
        Some("hockey") => Ok(Reg::Hockey(crate::skills::hockey_registry())),
        Some(t) => Err(format!(
            "task `{t}` has no world in this build (available: {WORLDS})"
        )),
    }
}

/// Reads only the `task:` of a file, so its world's registry can check the rest.
pub fn task_of(path: &Path) -> Option<String> {
    let src = std::fs::read_to_string(path).ok()?;
    if src.len() > 4 << 20 {
        return None;
    }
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
/// models and checks every leaf before any episode runs.
pub fn plan_tree(file: &Path) -> Result<(Plan, Reg), LoadErrors> {
    let reg = registry_for(task_of(file).as_deref()).map_err(|m| file_error(file, m))?;
    let plan = with_reg!(&reg, r => Loader::new(r).plan(file).and_then(|p| p.build(r).map(|_| p)))?;
    Ok((plan, reg))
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

/// A tree ready to run in its world.
// One a run, moved once: boxing the large variants would buy nothing.
#[allow(clippy::large_enum_variant)]
pub enum Loaded {
    /// No world.
    Clock(Plan, Registry<ManualClock>),
    /// An arm scene.
    Arm(Setup<ArmEnv>),
    /// The air-hockey table.
    Hockey(Setup<HockeyEnv>),
}

/// The string value a root blackboard key starts with.
fn blackboard_string(plan: &Plan, key: &str) -> Option<String> {
    plan.slots
        .iter()
        .find(|s| s.name == key)
        .and_then(|s| match &s.init {
            Some(Value::Str(v)) => Some(v.clone()),
            _ => None,
        })
}

/// Reads and checks the arm scene `plan`'s world names (or `default`), with the overrides; the
/// goal's blackboard keys are left unresolved. The document comes back for locating errors.
pub(super) fn read_arm_scene(
    plan: &Plan,
    default: Option<&Path>,
    overrides: &[String],
) -> Result<(WorldDoc, ArmScene), LoadErrors> {
    let mut doc = WorldDoc::read(plan, default, overrides)?;
    doc.resolve_path("robot/urdf");
    let scene: ArmScene = doc.parse()?;
    scene.check().map_err(|e| doc.field_errors(e))?;
    Ok((doc, scene))
}

/// Reads an arm scene for `plan`: the scene files, the overrides, the checks, the goal's keys.
pub fn arm_scene(plan: &Plan, overrides: &[String]) -> Result<ArmScene, LoadErrors> {
    let (doc, mut scene) = read_arm_scene(plan, Some(&default_arm_scene()), overrides)?;
    if let Some(c) = &scene.goal.condition {
        let resolved = c
            .resolve(&|k| blackboard_string(plan, k))
            .map_err(|m| LoadErrors(vec![doc.error("goal.condition", &m)]))?;
        let mut check = crate::util::Checker::new("");
        scene.check_goal_names(&resolved, &mut check);
        check.finish().map_err(|e| doc.field_errors(e))?;
        scene.goal.condition = Some(resolved);
    }
    Ok(scene)
}

/// Reads the air-hockey scene for `plan`.
pub fn hockey_scene(plan: &Plan, overrides: &[String]) -> Result<HockeyConfig, LoadErrors> {
    let mut doc = WorldDoc::read(plan, Some(&default_hockey_scene()), overrides)?;
    doc.resolve_path("robot");
    let config: HockeyConfig = doc.parse()?;
    config.check().map_err(|e| doc.field_errors(e))?;
    Ok(config)
}

pub(super) fn model_error(file: &Path, e: impl std::fmt::Display) -> LoadErrors {
    file_error(file, format!("loading the robot: {e}"))
}

/// Loads an arm tree (`task: stack`) and its scene; an error if the tree is of another world.
pub fn load_arm(file: &Path, overrides: &[&str]) -> Result<Setup<ArmEnv>, LoadErrors> {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match load(file, &o)? {
        Loaded::Arm(s) => Ok(s),
        _ => Err(file_error(
            file,
            "not a tree of an arm scene (`task: stack`)".into(),
        )),
    }
}

/// Loads an air-hockey tree (`task: hockey`) and its scene.
pub fn load_hockey(file: &Path, overrides: &[&str]) -> Result<Setup<HockeyEnv>, LoadErrors> {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match load(file, &o)? {
        Loaded::Hockey(s) => Ok(s),
        _ => Err(file_error(
            file,
            "not a tree of the air-hockey scene (`task: hockey`)".into(),
        )),
    }
}

/// An arm scene for a plan made from a string (tests, embedding): the scene its `world:`
/// names, or the default one, with the robot.
pub fn arm_setup(plan: Plan, overrides: &[&str]) -> Result<Setup<ArmEnv>, LoadErrors> {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let config = arm_scene(&plan, &o)?;
    let model = config
        .load_model()
        .map_err(|e| model_error(&plan.file, e))?;
    Ok(Setup {
        plan,
        registry: crate::skills::arm_registry(),
        config,
        model,
    })
}

/// Loads a tree and its world: the plan, the registry, the scene and the robot.
pub fn load(file: &Path, overrides: &[String]) -> Result<Loaded, LoadErrors> {
    let (plan, reg) = plan_tree(file)?;
    load_plan(plan, reg, overrides)
}

/// [`load`] for a plan already checked.
pub fn load_plan(plan: Plan, reg: Reg, overrides: &[String]) -> Result<Loaded, LoadErrors> {
    Ok(match reg {
        Reg::Clock(r) => {
            if !overrides.is_empty() {
                return Err(file_error(
                    &plan.file,
                    "--world sets a scene's parameters; the tree has no `task:`".into(),
                ));
            }
            Loaded::Clock(plan, r)
        }
        Reg::Arm(registry) => {
            let config = arm_scene(&plan, overrides)?;
            let model = config
                .load_model()
                .map_err(|e| model_error(&plan.file, e))?;
            Loaded::Arm(Setup {
                plan,
                registry,
                config,
                model,
            })
        }
        Reg::Hockey(registry) => {
            let config = hockey_scene(&plan, overrides)?;
            let model = config
                .load_model(Path::new(""))
                .map_err(|e| model_error(&plan.file, e))?;
            Loaded::Hockey(Setup {
                plan,
                registry,
                config,
                model,
            })
        }
    })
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
    /// episode gave no result (the first one's, with its index).
    pub fn episodes(
        &self,
        seed: u64,
        n: usize,
        threads: usize,
    ) -> Result<Vec<super::Episode<S::Trace>>, String>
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
            Some((i, e)) => Err(format!("episode {i}: {e}")),
            None => Ok(batch.done),
        }
    }

    /// Builds the scene of episode `index` of a run seeded `seed`, without a tree.
    pub fn scene(&self, index: usize, seed: u64) -> Result<S, String> {
        S::build(
            &self.config,
            self.model.clone(),
            super::episode_seed(seed, index),
        )
        .map_err(|e| e.to_string())
    }
}
