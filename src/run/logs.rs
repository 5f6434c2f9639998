//! Checking tree files as a whole (the tree and its world) and working with tick logs: reading
//! one, the first place two part ways, and replaying a logged episode to see whether it comes
//! out the same.

use std::path::{Path, PathBuf};

use super::task::{file_error, model_error, read_arm_scene};
use super::{RunError, RunPlan, execute, load_plan, plan_tree, registry_for};
use crate::bt::LoadErrors;
use crate::record::{Divergence, TickLog};

/// Checks a tree file and its world (the scene files, every value); the node count if sound.
/// A scene file (one without `tree:`) is checked as a scene: every field, its base scenes and
/// its robot; its goal's blackboard keys are left for a tree to give. Its count is 0.
pub fn validate(file: &Path) -> Result<usize, LoadErrors> {
    if let Some(kind) = scene_kind(file) {
        return validate_scene(file, kind).map(|()| 0);
    }
    let (plan, reg) = plan_tree(file)?;
    let n = plan.nodes.len();
    load_plan(plan, reg, &[])?;
    Ok(n)
}

/// A load error as JSON: file, line, column, node path and message.
pub fn load_errors_json(e: &LoadErrors) -> Vec<serde_json::Value> {
    e.iter()
        .map(|e| serde_json::json!({"file": e.location.file.display().to_string(), "line": e.location.line, "column": e.location.col, "node_path": e.node_path, "message": e.message}))
        .collect()
}

/// Reads a tick log.
pub fn read_tick_log(p: &Path) -> Result<TickLog, RunError> {
    let text = std::fs::read_to_string(p)
        .map_err(|e| RunError::Input(format!("cannot read {}: {e}", p.display())))?;
    crate::record::parse_tick_log(&text, &p.display().to_string())
        .map_err(|e| RunError::Input(e.to_string()))
}

/// The first tick, node and quantity where two logs part ways, or `None` if identical.
pub fn diff(a: &Path, b: &Path) -> Result<(TickLog, TickLog, Option<Divergence>), RunError> {
    let (la, lb) = (read_tick_log(a)?, read_tick_log(b)?);
    let d = crate::record::first_divergence(&la, &lb);
    Ok((la, lb, d))
}

/// Runs a tick log's episode again from its header (tree, seed, episode, `--world`) and
/// compares: the recorded log, the replayed one, and where they part ways.
pub fn replay(log: &Path) -> Result<(TickLog, TickLog, Option<Divergence>), RunError> {
    let recorded = read_tick_log(log)?;
    let h = &recorded.header;
    let again = std::env::temp_dir().join(format!(
        "arbor-replay-{}-{}.jsonl",
        std::process::id(),
        h.episode
    ));
    let tree = PathBuf::from(&h.tree);
    let context = |e: String| RunError::Failed(format!("replaying {}: {e}", log.display()));
    let (plan, reg) = plan_tree(&tree).map_err(|e| context(e.to_string()))?;
    let loaded = load_plan(plan, reg, &h.world).map_err(|e| context(e.to_string()))?;
    let run = RunPlan {
        tree,
        seed: h.seed,
        episodes: 1,
        episode: Some(h.episode),
        threads: 1,
        world: h.world.clone(),
        max_ticks: 100_000,
        tick_log: Some(again.clone()),
        ..RunPlan::default()
    };
    execute(&loaded, &run, &|_| {}).map_err(|e| context(e.to_string()))?;
    let replayed = read_tick_log(&again)?;
    let _ = std::fs::remove_file(&again);
    let d = crate::record::first_divergence(&recorded, &replayed);
    Ok((recorded, replayed, d))
}

/// `Some("stack")` or `Some("hockey")` for a scene file (a map without `tree:`), by its keys.
fn scene_kind(file: &Path) -> Option<&'static str> {
    let src = std::fs::read_to_string(file).ok()?;
    if src.len() > 1 << 20 {
        return None;
    }
    let v: serde_yaml::Value = serde_yaml::from_str(&src).ok()?;
    let m = v.as_mapping()?;
    if m.contains_key("tree") || m.contains_key("version") {
        return None;
    }
    let hockey = ["puck_radius", "table_size", "mallet_frame", "serves"];
    Some(if hockey.iter().any(|k| m.contains_key(*k)) {
        "hockey"
    } else {
        "stack"
    })
}

/// Checks a scene file through a tree that names it and does nothing.
fn validate_scene(file: &Path, kind: &str) -> Result<(), LoadErrors> {
    // The check tree has no folder, so the scene's path stays as the user gave it.
    let src = format!(
        "version: 1\ntask: {kind}\nworld: {{ scene: {:?} }}\ntree:\n  always_success: {{}}\n",
        file.display().to_string()
    );
    let reg = registry_for(Some(kind)).map_err(|m| file_error(file, m))?;
    let plan =
        crate::with_reg!(&reg, r => crate::bt::Loader::new(r).plan_str("scene-check.yaml", &src))?;
    match kind {
        "hockey" => {
            let c = super::hockey_scene(&plan, &[])?;
            c.load_model(Path::new(""))
                .map_err(|e| model_error(file, e))?;
        }
        _ => {
            let (_, scene) = read_arm_scene(&plan, None, &[])?;
            scene.load_model().map_err(|e| model_error(file, e))?;
        }
    }
    Ok(())
}
