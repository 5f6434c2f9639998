//! From a tree file to everything a run needs: the world its `task:` names, the registry of
//! that world's leaves, the checked plan, the scene read from its files with `--world`
//! overrides and checked, the goal's blackboard keys resolved, the robot loaded, and the tree
//! built once for that robot (models loaded, every leaf checked). Every failure is a located
//! load error.

use std::path::Path;

use super::kinds::{Kind, SceneKind, kind_for};
use super::loaded::{Loaded, Setup, file_error};
use crate::bt::{LoadErrors, Plan};
use crate::task::{ArmEnv, ArmScene, HockeyConfig, HockeyEnv, Scene};

/// The kinds a tree's `task:` can name, for messages.
pub fn worlds() -> String {
    super::kinds::kind_names()
}

/// Reads only the `task:` of a file, so its world's registry can check the rest.
pub fn task_of(path: &Path) -> Option<String> {
    top_map(path, 4 << 20)?
        .get("task")?
        .as_str()
        .map(str::to_owned)
}

/// The top-level map of a YAML file of at most `max_bytes`. The loader's limits (depth,
/// aliases) are checked first, in time linear in the file: serde_yaml alone takes time
/// quadratic in the nesting depth before it refuses a deep file. A file past them has no map
/// here, and the loader reports why.
pub(crate) fn top_map(path: &Path, max_bytes: usize) -> Option<serde_yaml::Mapping> {
    let src = std::fs::read_to_string(path).ok()?;
    if src.len() > max_bytes {
        return None;
    }
    crate::bt::yaml::positions(&src, &crate::bt::Limits::default()).ok()?;
    match serde_yaml::from_str(&src).ok()? {
        serde_yaml::Value::Mapping(m) => Some(m),
        _ => None,
    }
}

/// Loads and checks a tree file against its world's registry (node kinds, ports, keys); the
/// kind comes back for loading the world, where the tree is built once for its robot
/// ([`load_plan`]).
pub fn plan_tree(file: &Path) -> Result<(Plan, &'static dyn Kind), LoadErrors> {
    let kind = kind_for(task_of(file).as_deref()).map_err(|m| file_error(file, m.to_string()))?;
    Ok((kind.plan(file)?, kind))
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
        registry: ArmKind::registry(&ArmKind::layout(&config, &model)),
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
