//! Checking tree files as a whole (the tree and its world) and working with tick logs: reading
//! one, the first place two part ways, and replaying a logged episode to see whether it comes
//! out the same.

use std::path::{Path, PathBuf};

use super::{RunError, RunPlan, execute, load_plan, plan_tree, registry_for};
use crate::bt::LoadErrors;
use crate::record::{Divergence, TickLog};

/// Checks a tree file and its world (the scene files, every value); the node count if sound.
pub fn validate(file: &Path) -> Result<usize, LoadErrors> {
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
    let header_reg = registry_for(plan.task.as_deref()).map_err(context)?;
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
    execute(&loaded, &header_reg, &run, &|_| {}).map_err(|e| context(e.to_string()))?;
    let replayed = read_tick_log(&again)?;
    let _ = std::fs::remove_file(&again);
    let d = crate::record::first_divergence(&recorded, &replayed);
    Ok((recorded, replayed, d))
}
