//! A run's report: success overall and per subtask (leaf), the mean simulated episode, the
//! wall time, refused learned actions and what the scene's kind totals of its outcomes (air
//! hockey: constraint violations and serves);
//! as the table `run-tree` prints and as the JSON it writes.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use super::{Episode, EpisodeError, episode_seed};
use crate::bt::Plan;
use crate::task::Outcome;

/// A run's report.
#[derive(Clone, Debug)]
pub struct Report {
    /// The table, one line each.
    pub text: String,
    /// The same as JSON.
    pub json: serde_json::Value,
    /// Every episode succeeded.
    pub all_succeeded: bool,
}

/// What a run was asked for beyond the episodes it finished.
#[derive(Clone, Copy, Debug)]
pub struct Summary<'a> {
    /// Episodes asked for.
    pub requested: usize,
    /// Episodes that gave no result (index, why): each counts as a failure.
    pub errors: &'a [(usize, EpisodeError)],
    /// The run was stopped early: the report covers the finished episodes only.
    pub partial: bool,
}

/// `k` of `n` as a percentage with one decimal, with as many more as it takes never to show a
/// rate that is not perfect as 100 % (9,998 of 10,000 is 99.98 %), nor one above nothing as 0 %.
pub fn percent(k: usize, n: usize) -> String {
    let p = 100.0 * k as f64 / n.max(1) as f64;
    let mut digits = 1;
    while digits < 9 {
        let s = format!("{p:.digits$}");
        let shown: f64 = s.parse().unwrap_or(p);
        if (k < n && shown >= 100.0) || (k > 0 && shown <= 0.0) {
            digits += 1;
        } else {
            return s;
        }
    }
    format!("{p:.digits$}")
}

/// Reports episodes of `tree` (run with `seed` on `threads` threads in `wall_s` s).
pub fn report<T, O: Outcome>(
    tree: &Path,
    seed: u64,
    plan: &Plan,
    episodes: &[Episode<T, O>],
    summary: &Summary<'_>,
    threads: usize,
    wall_s: f64,
) -> Report {
    // An episode that gave no result is one that failed.
    let n = episodes.len() + summary.errors.len();
    let successes = episodes.iter().filter(|e| e.success).count();
    let mut subtasks: BTreeMap<usize, [u64; 2]> = BTreeMap::new();
    for e in episodes {
        for (node, [s, f, h]) in &e.leaf_outcomes {
            let entry = subtasks.entry(*node).or_default();
            entry[0] += (*s + *f + *h) as u64;
            entry[1] += *s as u64;
        }
    }
    let sim_ns: u64 = episodes.iter().map(|e| sim_ns(e.sim_s)).sum();
    let ticks: u64 = episodes.iter().map(|e| e.ticks).sum();
    let refused: u64 = episodes.iter().map(|e| e.actions_refused).sum();
    // The goal conditions that failed; times into a hold differ episode to episode, so they
    // are grouped by the condition.
    let mut why: BTreeMap<String, usize> = BTreeMap::new();
    for e in episodes.iter().filter(|e| !e.success) {
        let reason = e.failed.clone().unwrap_or_else(|| "unknown".into());
        let key = match reason.split_once(" became false") {
            Some((cond, _)) => format!("{cond} became false during the hold"),
            None => reason,
        };
        *why.entry(key).or_default() += 1;
    }
    let subs: serde_json::Map<String, serde_json::Value> = subtasks
        .iter()
        .map(|(node, [a, s])| {
            (
                plan.nodes[*node].path.clone(),
                serde_json::json!({"node": node, "attempts": a, "successes": s}),
            )
        })
        .collect();
    let mut json = serde_json::json!({
        "tree": tree.display().to_string(), "episodes": n, "seed": seed, "successes": successes,
        "success_rate": successes as f64 / n.max(1) as f64, "subtasks": subs,
        "sim_s": sim_ns as f64 / 1e9 / episodes.len().max(1) as f64,
        "sim_ns_total": sim_ns, "control_steps": ticks, "threads": threads, "wall_s": wall_s,
        "failed_episodes": episodes.iter().filter(|e| !e.success).map(|e| e.index).collect::<Vec<_>>(),
        "failures": episodes.iter().filter(|e| !e.success).take(FAILURES_LISTED).map(|e| serde_json::json!({
            "episode": e.index, "seed": e.seed, "status": e.status.to_string(), "goal": e.failed, "detail": e.goal_detail,
        })).collect::<Vec<_>>(),
        "failure_reasons": why,
        "learned": plan.learned_leaves().next().is_some(),
        "actions_refused": refused,
        "refusing_episodes": episodes.iter().filter(|e| e.actions_refused > 0).count(),
        "partial": summary.partial,
        "episodes_requested": summary.requested,
        "errors": summary.errors.iter().map(|(i, e)| serde_json::json!({
            "episode": i, "seed": episode_seed(seed, *i), "message": e.to_string(),
        })).collect::<Vec<_>>(),
    });
    // Each diagnostic's largest value over the run, the episode it came from (the first, on a
    // tie), and how many episodes had it above zero.
    let mut worst: BTreeMap<&str, (f64, usize, usize)> = BTreeMap::new();
    for e in episodes {
        for (k, v) in &e.diagnostics {
            let w = worst.entry(k).or_insert((f64::NEG_INFINITY, e.index, 0));
            if *v > w.0 {
                (w.0, w.1) = (*v, e.index);
            }
            w.2 += usize::from(*v > 0.0);
        }
    }
    json["diagnostics"] = worst
        .iter()
        .map(|(k, (v, i, nz))| {
            (
                k.to_string(),
                serde_json::json!({"max": v, "episode": i, "episodes_above_zero": nz}),
            )
        })
        .collect::<serde_json::Map<_, _>>()
        .into();
    let outcomes: Vec<(usize, &O)> = episodes.iter().map(|e| (e.index, &e.outcome)).collect();
    json.as_object_mut()
        .expect("the report is an object")
        .extend(O::report(&outcomes));
    from_json(json)
}

/// Failed episodes a report describes one by one (all are listed by index).
pub const FAILURES_LISTED: usize = 50;

/// An episode's simulated time in whole nanoseconds: sums of these are exact, so a run's mean
/// does not depend on the order its episodes are added in (shards merged give the whole run's).
fn sim_ns(sim_s: f64) -> u64 {
    (sim_s * 1e9).round() as u64
}

/// The report of a run's JSON: the table is drawn from it alone, so a merged report reads as
/// the whole run's.
pub fn from_json(json: serde_json::Value) -> Report {
    let text = render(&json);
    let n = json["episodes"].as_u64().unwrap_or(0);
    let all_succeeded = json["successes"].as_u64() == Some(n) && json["partial"] != true;
    Report {
        text,
        json,
        all_succeeded,
    }
}

/// The table `run-tree` prints, from a report's JSON.
fn render(json: &serde_json::Value) -> String {
    let u = |k: &str| json[k].as_u64().unwrap_or(0);
    let n = u("episodes") as usize;
    let successes = u("successes") as usize;
    let wall_s = json["wall_s"].as_f64().unwrap_or(0.0);
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{}: {successes}/{n} episodes succeeded ({} %), seed {}",
        json["tree"].as_str().unwrap_or(""),
        percent(successes, n),
        u("seed")
    );
    if let Some(s) = json.get("shard") {
        let _ = writeln!(
            text,
            "shard {} of {}: episodes {} to {}",
            s["index"].as_u64().unwrap_or(0) + 1,
            s["of"],
            s["first"],
            s["end"].as_u64().unwrap_or(0).saturating_sub(1)
        );
    }
    if json["partial"] == true {
        let _ = writeln!(
            text,
            "partial: stopped after {n} of {} episodes; the numbers cover those",
            u("episodes_requested")
        );
    }
    render_errors(json, &mut text);
    render_subtasks(json, &mut text);
    let _ = writeln!(
        text,
        "mean simulated episode {:.2} s; wall {wall_s:.2} s on {} threads ({:.2} episodes/s, {:.0} control steps/s)",
        json["sim_s"].as_f64().unwrap_or(0.0),
        u("threads"),
        n as f64 / wall_s,
        u("control_steps") as f64 / wall_s
    );
    if json["learned"] == true {
        let _ = writeln!(
            text,
            "learned actions refused by the guard: {} (in {} episodes)",
            u("actions_refused"),
            u("refusing_episodes")
        );
    }
    render_failures(json, &mut text);
    text
}

/// The episodes that gave no result, the first five with their message.
fn render_errors(json: &serde_json::Value, text: &mut String) {
    let errors = json["errors"].as_array().map(Vec::as_slice).unwrap_or(&[]);
    if !errors.is_empty() {
        let _ = writeln!(
            text,
            "errors: {} episodes gave no result and count as failed",
            errors.len()
        );
        for e in errors.iter().take(5) {
            let _ = writeln!(
                text,
                "  episode {} (seed {}): {}",
                e["episode"],
                e["seed"],
                e["message"].as_str().unwrap_or("")
            );
        }
    }
}

/// The per-leaf table, in tree order.
fn render_subtasks(json: &serde_json::Value, text: &mut String) {
    let _ = writeln!(
        text,
        "{:<60} {:>9} {:>10}",
        "subtask (leaf)", "attempts", "successes"
    );
    let mut subs: Vec<(&String, &serde_json::Value)> = json["subtasks"]
        .as_object()
        .map(|m| m.iter().collect())
        .unwrap_or_default();
    subs.sort_by_key(|(_, v)| v["node"].as_u64());
    for (path, v) in subs {
        let _ = writeln!(
            text,
            "{path:<60} {:>9} {:>10}",
            v["attempts"], v["successes"]
        );
    }
}

/// Why episodes failed (the five commonest), what the scene's kind totals, the diagnostics.
fn render_failures(json: &serde_json::Value, text: &mut String) {
    let mut why: Vec<(&String, u64)> = json["failure_reasons"]
        .as_object()
        .map(|m| {
            m.iter()
                .map(|(k, v)| (k, v.as_u64().unwrap_or(0)))
                .collect()
        })
        .unwrap_or_default();
    why.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    for (reason, k) in why.iter().take(5) {
        let _ = writeln!(text, "failed: {k} × {reason}");
    }
    let counts = |k: &str| {
        json[k]
            .as_object()
            .map(|m| {
                m.iter()
                    .map(|(k, n)| format!("{k} {n}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default()
    };
    if json.get("violations").is_some() {
        let _ = writeln!(
            text,
            "constraint violations (episodes): {}",
            counts("violations")
        );
        let _ = writeln!(text, "serves: {}", counts("serves"));
    }
    if let Some(d) = json["diagnostics"].as_object() {
        for (k, v) in d {
            let _ = writeln!(
                text,
                "{k}: largest {:.4} (episode {}), above zero in {} episodes",
                v["max"].as_f64().unwrap_or(0.0),
                v["episode"],
                v["episodes_above_zero"]
            );
        }
    }
}

/// The episodes `first..end` that shard `index` of `of` runs out of `episodes`: contiguous
/// blocks, their sizes differing by at most one.
pub fn shard_range(index: usize, of: usize, episodes: usize) -> std::ops::Range<usize> {
    let of = of.max(1);
    (index * episodes / of)..((index + 1) * episodes / of)
}

/// Why shard reports cannot be merged into their run's.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// Nothing to merge.
    #[error("no reports to merge")]
    Empty,
    /// Report `0` (counting from 1) has no `shard`.
    #[error("report {0} is not a shard's (it has no `shard`: run with --shard K/N)")]
    NotAShard(usize),
    /// A report of another tree, seed or episode count.
    #[error("report {report} is of another run: its {what} is {its}, report 1's is {first}")]
    OtherRun {
        /// The report.
        report: usize,
        /// What differs.
        what: &'static str,
        /// Its value.
        its: String,
        /// Report 1's.
        first: String,
    },
    /// A shard of a run split another way.
    #[error("report {report} is shard {shard}/{n}, report 1 is of {of} shards")]
    OtherCount {
        /// The report.
        report: usize,
        /// Its shard, from 1.
        shard: u64,
        /// Its shard count.
        n: u64,
        /// Report 1's.
        of: u64,
    },
    /// A shard given twice.
    #[error("report {report} repeats shard {shard}/{of}")]
    Repeated {
        /// The report.
        report: usize,
        /// The shard, from 1.
        shard: u64,
        /// The count.
        of: u64,
    },
    /// A shard not given.
    #[error("shard {shard}/{of} is missing")]
    Missing {
        /// The shard, from 1.
        shard: usize,
        /// The count.
        of: u64,
    },
}

/// Joins the reports of every shard of one run (`run-tree --shard K/N`) into the report that
/// run gives whole: the same successes, subtasks, failed episodes, failures, errors,
/// diagnostics, violations and serves, and the same mean simulated time (summed exactly). The
/// wall time is the longest shard's (shards run side by side) and the threads are summed.
pub fn merge(shards: &[serde_json::Value]) -> Result<Report, MergeError> {
    use serde_json::{Value, json};
    let first = shards.first().ok_or(MergeError::Empty)?;
    let of = first["shard"]["of"]
        .as_u64()
        .ok_or(MergeError::NotAShard(1))?;
    check_shards(shards, first, of)?;
    let sum = |key: &str| -> u64 { shards.iter().map(|s| s[key].as_u64().unwrap_or(0)).sum() };
    let by_episode = |key: &str| -> Vec<Value> {
        let mut all: Vec<Value> = shards
            .iter()
            .flat_map(|s| s[key].as_array().cloned().unwrap_or_default())
            .collect();
        all.sort_by_key(|v| v.get("episode").unwrap_or(v).as_u64());
        all
    };
    let counts = |key: &str| -> Option<Value> {
        let mut m: BTreeMap<String, u64> = BTreeMap::new();
        let mut any = false;
        for s in shards {
            if let Some(o) = s[key].as_object() {
                any = true;
                for (k, v) in o {
                    *m.entry(k.clone()).or_default() += v.as_u64().unwrap_or(0);
                }
            }
        }
        any.then(|| json!(m))
    };
    let n = sum("episodes");
    let successes = sum("successes");
    let errors = by_episode("errors");
    let finished = n - errors.len() as u64;
    let sim_ns = sum("sim_ns_total");
    let subtasks = merge_subtasks(shards);
    let diagnostics = merge_diagnostics(shards);
    let mut failed: Vec<u64> = shards
        .iter()
        .flat_map(|s| s["failed_episodes"].as_array().cloned().unwrap_or_default())
        .filter_map(|v| v.as_u64())
        .collect();
    failed.sort_unstable();
    let mut failures = by_episode("failures");
    failures.truncate(FAILURES_LISTED);
    let wall_s = shards
        .iter()
        .filter_map(|s| s["wall_s"].as_f64())
        .fold(0.0, f64::max);
    let mut json = json!({
        "tree": first["tree"], "episodes": n, "seed": first["seed"], "successes": successes,
        "success_rate": successes as f64 / n.max(1) as f64, "subtasks": subtasks,
        "sim_s": sim_ns as f64 / 1e9 / finished.max(1) as f64,
        "sim_ns_total": sim_ns, "control_steps": sum("control_steps"), "threads": sum("threads"), "wall_s": wall_s,
        "failed_episodes": failed,
        "failures": failures,
        "failure_reasons": counts("failure_reasons").unwrap_or(json!({})),
        "learned": shards.iter().any(|s| s["learned"] == true),
        "actions_refused": sum("actions_refused"),
        "refusing_episodes": sum("refusing_episodes"),
        "partial": shards.iter().any(|s| s["partial"] == true),
        "episodes_requested": sum("episodes_requested"),
        "errors": errors,
        "diagnostics": diagnostics,
    });
    // What the scene's kind adds (`task::Outcome::report`): maps of counts are summed, lists
    // of episodes joined in episode order.
    let core: Vec<String> = json
        .as_object()
        .map_or(Vec::new(), |o| o.keys().cloned().collect());
    for (key, v) in first.as_object().into_iter().flatten() {
        if core.contains(key) || key == "shard" {
            continue;
        }
        let all_counts = shards.iter().all(|s| {
            s[key]
                .as_object()
                .is_none_or(|o| o.values().all(Value::is_u64))
        });
        if v.is_object() && all_counts {
            json[key.as_str()] = counts(key).unwrap_or(json!({}));
        } else if v.is_object() {
            // Settings beside the counts (a world's conditions): kept where every shard has
            // the same, else each shard's in order.
            json[key.as_str()] = if shards.iter().all(|s| &s[key] == v) {
                v.clone()
            } else {
                json!({ "shards": shards.iter().map(|s| s[key].clone()).collect::<Vec<_>>() })
            };
        } else if v.is_array() {
            json[key.as_str()] = json!(by_episode(key));
        }
    }
    Ok(from_json(json))
}

/// The shards are of one run, each once, none missing.
fn check_shards(
    shards: &[serde_json::Value],
    first: &serde_json::Value,
    of: u64,
) -> Result<(), MergeError> {
    let mut seen = vec![false; of as usize];
    for (i, s) in shards.iter().enumerate() {
        let sh = &s["shard"];
        let (Some(k), Some(n)) = (sh["index"].as_u64(), sh["of"].as_u64()) else {
            return Err(MergeError::NotAShard(i + 1));
        };
        let same = [
            ("tree", &s["tree"], &first["tree"]),
            ("seed", &s["seed"], &first["seed"]),
            (
                "episode count",
                &sh["episodes_total"],
                &first["shard"]["episodes_total"],
            ),
        ];
        for (what, a, b) in same {
            if a != b {
                return Err(MergeError::OtherRun {
                    report: i + 1,
                    what,
                    its: a.to_string(),
                    first: b.to_string(),
                });
            }
        }
        if n != of {
            return Err(MergeError::OtherCount {
                report: i + 1,
                shard: k + 1,
                n,
                of,
            });
        }
        if k >= of || std::mem::replace(&mut seen[k as usize], true) {
            return Err(MergeError::Repeated {
                report: i + 1,
                shard: k + 1,
                of,
            });
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(MergeError::Missing { shard: k + 1, of });
    }
    Ok(())
}

/// Each subtask's attempts and successes, summed over the shards.
fn merge_subtasks(shards: &[serde_json::Value]) -> serde_json::Map<String, serde_json::Value> {
    use serde_json::{Map, json};
    let mut subtasks = Map::new();
    for s in shards {
        for (path, v) in s["subtasks"].as_object().into_iter().flatten() {
            let e = subtasks
                .entry(path.clone())
                .or_insert_with(|| json!({"node": v["node"], "attempts": 0, "successes": 0}));
            for k in ["attempts", "successes"] {
                e[k] = json!(e[k].as_u64().unwrap_or(0) + v[k].as_u64().unwrap_or(0));
            }
        }
    }
    subtasks
}

/// Each diagnostic's largest value over the shards (the first episode with it), and the
/// episodes above zero summed.
fn merge_diagnostics(shards: &[serde_json::Value]) -> serde_json::Map<String, serde_json::Value> {
    use serde_json::{Map, json};
    let mut diagnostics = Map::new();
    for s in shards {
        for (k, v) in s["diagnostics"].as_object().into_iter().flatten() {
            let Some(e) = diagnostics.get_mut(k) else {
                diagnostics.insert(k.clone(), v.clone());
                continue;
            };
            let (max, ep) = (v["max"].as_f64(), v["episode"].as_u64());
            let (emax, eep) = (e["max"].as_f64(), e["episode"].as_u64());
            let above = e["episodes_above_zero"].as_u64().unwrap_or(0)
                + v["episodes_above_zero"].as_u64().unwrap_or(0);
            // The whole run keeps the first episode with the largest value.
            if max > emax || (max == emax && ep < eep) {
                e["max"] = v["max"].clone();
                e["episode"] = v["episode"].clone();
            }
            e["episodes_above_zero"] = json!(above);
        }
    }
    diagnostics
}

#[cfg(test)]
mod tests {
    use super::percent;

    #[test]
    fn a_rate_short_of_perfect_never_shows_as_perfect() {
        assert_eq!(percent(9_998, 10_000), "99.98");
        assert_eq!(percent(999_999, 1_000_000), "99.9999");
        assert_eq!(percent(10_000, 10_000), "100.0");
        assert_eq!(percent(1, 10_000), "0.01");
        assert_eq!(percent(0, 8), "0.0");
        assert_eq!(percent(7, 8), "87.5");
        assert_eq!(percent(0, 0), "0.0");
    }
}
