//! Checking tree files as a whole (the tree and its world) and working with tick logs: reading
//! one, the first place two part ways, and replaying a logged episode to see whether it comes
//! out the same.

use std::path::{Path, PathBuf};

use super::kinds::{Kind, kind_for, kind_names};
use super::loaded::file_error;
use super::{RunError, RunPlan, execute, load_plan, plan_tree};
use crate::bt::LoadErrors;
use crate::record::{Divergence, TickLog};

/// Checks a tree file and its world (the scene files, every value); the node count if sound.
/// A scene file (one without `tree:`) is checked as a scene: every field, its base scenes and
/// its robot; its goal's blackboard keys are left for a tree to give. Its count is 0.
pub fn validate(file: &Path) -> Result<usize, LoadErrors> {
    if let Some(kind) = scene_kind(file)? {
        return kind.check_scene(file).map(|()| 0);
    }
    let (plan, kind) = plan_tree(file)?;
    let n = plan.nodes.len();
    load_plan(plan, kind, &[])?;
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
    if let Some(scene) = h
        .world
        .iter()
        .find_map(|w| w.strip_prefix(super::outside::OUTSIDE_MARK))
    {
        return Err(context(format!(
            "it was recorded in a world arbor does not simulate ({scene}); replay reruns arbor's \
             own world, so compare two such logs with `run-tree diff` instead"
        )));
    }
    let (plan, reg) = plan_tree(&tree).map_err(|e| context(e.to_string()))?;
    let loaded = load_plan(plan, reg, &h.world).map_err(|e| context(e.to_string()))?;
    let mut run = RunPlan::new(tree);
    run.seed = h.seed;
    run.episodes = super::Episodes::One(h.episode);
    run.world = h.world.clone();
    run.outputs.tick_log.jsonl = Some(again.clone());
    execute(&loaded, &run, &|_| {}).map_err(|e| context(e.to_string()))?;
    let replayed = read_tick_log(&again)?;
    let _ = std::fs::remove_file(&again);
    let d = crate::record::first_divergence(&recorded, &replayed);
    Ok((recorded, replayed, d))
}

/// The kind a scene file says it is (`kind: arm`, or its base scene's through `scene:`), for a
/// file that is a scene (a map without `tree:` or `version:`); `None` for a tree file.
fn scene_kind(file: &Path) -> Result<Option<&'static dyn Kind>, LoadErrors> {
    let Some(m) = scene_map(file) else {
        return Ok(None);
    };
    let mut m = m;
    let mut at = file.to_path_buf();
    // A chain of bases longer than this is a loop; the scene reader reports it.
    for _ in 0..16 {
        if let Some(k) = m.get("kind") {
            let k = k.as_str().unwrap_or_default();
            return kind_for(Some(k))
                .map(Some)
                .map_err(|e| file_error(&at, e.to_string()));
        }
        let Some(base) = m.get("scene").and_then(|b| b.as_str()) else {
            break;
        };
        at = at.parent().unwrap_or(Path::new("")).join(base);
        match scene_map(&at) {
            Some(b) => m = b,
            None => break,
        }
    }
    Err(file_error(
        file,
        format!(
            "a scene file says its kind (`kind: arm`; the kinds: {}), or names a base scene              that does (`scene: stack.yaml`); this one does neither, and it is not a tree file              (`version:`, `tree:`)",
            kind_names()
        ),
    ))
}

/// The top-level map of a file that is a scene: a map without `tree:` or `version:`.
fn scene_map(file: &Path) -> Option<serde_yaml::Mapping> {
    let m = super::task::top_map(file, 1 << 20)?;
    (!m.contains_key("tree") && !m.contains_key("version")).then_some(m)
}
