//! A run's report: success overall and per subtask (leaf), the mean simulated episode, the
//! wall time, refused learned actions and, for air hockey, constraint violations and serves;
//! as the table `run-tree` prints and as the JSON it writes.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use super::{Episode, EpisodeError, episode_seed};
use crate::bt::Plan;
use crate::task::{ServeOutcome, VIOLATION_KINDS};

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

/// The name a report gives a serve's outcome.
pub fn serve_name(o: ServeOutcome) -> &'static str {
    match o {
        ServeOutcome::Scored => "scored",
        ServeOutcome::Conceded => "conceded",
        ServeOutcome::Stopped => "stopped",
        ServeOutcome::Other => "other",
    }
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
pub fn report<T>(
    tree: &Path,
    seed: u64,
    plan: &Plan,
    episodes: &[Episode<T>],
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
    let mean_sim = episodes.iter().map(|e| e.sim_s).sum::<f64>() / episodes.len().max(1) as f64;
    let ticks: u64 = episodes.iter().map(|e| e.ticks).sum();
    let rate = percent(successes, n);
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{}: {successes}/{n} episodes succeeded ({rate} %), seed {seed}",
        tree.display()
    );
    if summary.partial {
        let _ = writeln!(
            text,
            "partial: stopped after {n} of {} episodes; the numbers cover those",
            summary.requested
        );
    }
    if !summary.errors.is_empty() {
        let _ = writeln!(
            text,
            "errors: {} episodes gave no result and count as failed",
            summary.errors.len()
        );
        for (i, e) in summary.errors.iter().take(5) {
            let _ = writeln!(text, "  episode {i} (seed {}): {e}", episode_seed(seed, *i));
        }
    }
    let _ = writeln!(
        text,
        "{:<60} {:>9} {:>10}",
        "subtask (leaf)", "attempts", "successes"
    );
    for (node, [a, s]) in &subtasks {
        let _ = writeln!(text, "{:<60} {a:>9} {s:>10}", plan.nodes[*node].path);
    }
    let _ = writeln!(
        text,
        "mean simulated episode {mean_sim:.2} s; wall {wall_s:.2} s on {threads} threads ({:.2} episodes/s, {:.0} control steps/s)",
        n as f64 / wall_s,
        ticks as f64 / wall_s
    );
    let refused: u64 = episodes.iter().map(|e| e.actions_refused).sum();
    if plan.nodes.iter().any(|n| n.kind == "policy") {
        let _ = writeln!(
            text,
            "learned actions refused by the guard: {refused} (in {} episodes)",
            episodes.iter().filter(|e| e.actions_refused > 0).count()
        );
    }
    // The goal conditions that failed, most common first.
    let mut why: BTreeMap<String, usize> = BTreeMap::new();
    for e in episodes.iter().filter(|e| !e.success) {
        let reason = e.failed.clone().unwrap_or_else(|| "unknown".into());
        // Times into a hold differ episode to episode; group by the condition.
        let key = reason
            .split(" became false")
            .next()
            .unwrap_or(&reason)
            .to_owned();
        *why.entry(key).or_default() += 1;
    }
    if !why.is_empty() {
        let mut v: Vec<_> = why.iter().collect();
        v.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        for (reason, k) in v.iter().take(5) {
            let _ = writeln!(text, "failed: {k} × {reason}");
        }
    }
    let hockey = plan.task.as_deref() == Some("hockey");
    let violations: BTreeMap<&str, usize> = VIOLATION_KINDS
        .iter()
        .map(|k| {
            (
                *k,
                episodes.iter().filter(|e| e.violations.contains(k)).count(),
            )
        })
        .collect();
    let mut serves: BTreeMap<&str, usize> = ["scored", "conceded", "stopped", "other"]
        .into_iter()
        .map(|k| (k, 0))
        .collect();
    for o in episodes.iter().flat_map(|e| &e.serves) {
        *serves.entry(serve_name(*o)).or_default() += 1;
    }
    let join = |m: &BTreeMap<&str, usize>| {
        m.iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if hockey {
        let _ = writeln!(
            text,
            "constraint violations (episodes): {}",
            join(&violations)
        );
        let _ = writeln!(text, "serves: {}", join(&serves));
    }
    let subs: serde_json::Map<String, serde_json::Value> = subtasks
        .iter()
        .map(|(node, [a, s])| {
            (
                plan.nodes[*node].path.clone(),
                serde_json::json!({"attempts": a, "successes": s}),
            )
        })
        .collect();
    let mut json = serde_json::json!({
        "tree": tree.display().to_string(), "episodes": n, "seed": seed, "successes": successes,
        "success_rate": successes as f64 / n.max(1) as f64, "subtasks": subs, "sim_s": mean_sim, "wall_s": wall_s,
        "failed_episodes": episodes.iter().filter(|e| !e.success).map(|e| e.index).collect::<Vec<_>>(),
        "failures": episodes.iter().filter(|e| !e.success).take(50).map(|e| serde_json::json!({
            "episode": e.index, "seed": e.seed, "status": e.status.to_string(), "goal": e.failed, "detail": e.goal_detail,
        })).collect::<Vec<_>>(),
        "actions_refused": refused,
        "partial": summary.partial,
        "episodes_requested": summary.requested,
        "errors": summary.errors.iter().map(|(i, e)| serde_json::json!({
            "episode": i, "seed": episode_seed(seed, *i), "message": e.to_string(),
        })).collect::<Vec<_>>(),
    });
    // Each diagnostic's largest value over the run, the episode it came from, and how many
    // episodes had it above zero.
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
    for (k, (v, i, nonzero)) in &worst {
        let _ = writeln!(
            text,
            "{k}: largest {v:.4} (episode {i}), above zero in {nonzero} episodes"
        );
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
    if hockey {
        json["violations"] = serde_json::json!(violations);
        json["violating_episodes"] = serde_json::json!(
            episodes
                .iter()
                .filter(|e| !e.violations.is_empty())
                .map(|e| serde_json::json!({"episode": e.index, "kinds": e.violations}))
                .collect::<Vec<_>>()
        );
        json["serves"] = serde_json::json!(serves);
    }
    Report {
        text,
        json,
        all_succeeded: successes == n && !summary.partial,
    }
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
