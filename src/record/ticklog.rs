//! The JSON-lines tick log: a header naming the run (tree, seed, episode, `--world`
//! overrides), then per tick a line with the hashes of what the leaves observed and commanded,
//! followed by that tick's status changes. Parsed back, two logs are compared tick by tick to
//! name where they part ways.

use std::fmt::Write as _;

use crate::bt::Transition;

/// Format version written in the header.
pub const TICK_LOG_VERSION: u64 = 1;

/// One tick: hashes of what the leaves observed before it (per quantity) and of the command
/// they left the control layer with.
#[derive(Clone, Debug, PartialEq)]
pub struct TickHashes {
    /// Tick number, from 1.
    pub tick: u64,
    /// Simulated time at the tick, s.
    pub t_s: f64,
    /// Per observed quantity (`joints`, then each moving object), its hash.
    pub obs: Vec<(String, u64)>,
    /// Hash of the command.
    pub cmd: u64,
}

/// What run a log is of: enough to run it again.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TickLogHeader {
    /// Format version.
    pub arbor_tick_log: u64,
    /// Tree file, as given on the command line.
    pub tree: String,
    /// Seed of the run.
    pub seed: u64,
    /// Episode index within the run.
    pub episode: usize,
    /// `--world KEY=VALUE` overrides, in order.
    pub world: Vec<String>,
}

/// One tick read back.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TickEntry {
    /// Tick number.
    pub tick: u64,
    /// Time, s.
    pub t_s: f64,
    /// Observation hashes by quantity (hex).
    pub obs: Vec<(String, String)>,
    /// Command hash (hex), for world runs.
    pub cmd: Option<String>,
    /// Status changes: node path, from, to.
    pub changes: Vec<(String, String, String)>,
}

/// A tick log read back.
#[derive(Clone, Debug, PartialEq)]
pub struct TickLog {
    /// The run.
    pub header: TickLogHeader,
    /// Ticks in order.
    pub ticks: Vec<TickEntry>,
}

/// Why a tick log cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct TickLogError {
    /// The file.
    pub file: String,
    /// Line, from 1.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Where two logs part ways.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence {
    /// The first tick that differs.
    pub tick: u64,
    /// Its time, s.
    pub t_s: f64,
    /// What differs there, e.g. ``observation `cubeA` `` or `node tree/sequence[0]/pick: a
    /// running, b success`.
    pub what: String,
}

/// Writes the log: the header, then each tick's hash line followed by its status changes.
/// Engine-only runs have no hashes; their changes are grouped by tick all the same.
pub fn to_jsonl(
    header: &TickLogHeader,
    changes: &[Transition],
    hashes: &[TickHashes],
    paths: &[String],
) -> String {
    let mut out = String::with_capacity(128 * (hashes.len() + changes.len() + 1));
    let _ = writeln!(
        out,
        "{}",
        serde_json::to_string(header).expect("plain data")
    );
    let mut c = 0;
    let change_line =
        |out: &mut String, t: &Transition| t.write_jsonl(&paths[t.node as usize], out);
    for h in hashes {
        while c < changes.len() && changes[c].tick < h.tick {
            change_line(&mut out, &changes[c]);
            c += 1;
        }
        let obs: serde_json::Map<String, serde_json::Value> = h
            .obs
            .iter()
            .map(|(k, v)| (k.clone(), format!("{v:016x}").into()))
            .collect();
        let _ = writeln!(
            out,
            r#"{{"tick":{},"t_s":{},"obs":{},"cmd":"{:016x}"}}"#,
            h.tick,
            serde_json::Value::from(h.t_s),
            serde_json::Value::Object(obs),
            h.cmd
        );
        while c < changes.len() && changes[c].tick == h.tick {
            change_line(&mut out, &changes[c]);
            c += 1;
        }
    }
    for t in &changes[c..] {
        change_line(&mut out, t);
    }
    out
}

/// Reads a log written by [`to_jsonl`]; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<TickLog, TickLogError> {
    let err = |line: usize, message: String| TickLogError {
        file: file.to_string(),
        line,
        message,
    };
    let mut lines = text.lines().enumerate();
    let (_, first) = lines
        .next()
        .ok_or_else(|| err(1, "empty file; expected an arbor tick log".into()))?;
    let header: TickLogHeader = serde_json::from_str(first).map_err(|e| {
        err(
            1,
            format!("not an arbor tick log header ({e}); logs written before the header existed cannot be replayed"),
        )
    })?;
    let mut ticks: Vec<TickEntry> = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let v: serde_json::Value =
            serde_json::from_str(line).map_err(|e| err(i + 1, format!("not JSON: {e}")))?;
        let tick = v["tick"]
            .as_u64()
            .ok_or_else(|| err(i + 1, "missing `tick`".into()))?;
        let t_s = v["t_s"].as_f64().unwrap_or(0.0);
        if ticks.last().is_none_or(|t| t.tick != tick) {
            ticks.push(TickEntry {
                tick,
                t_s,
                ..Default::default()
            });
        }
        let entry = ticks.last_mut().expect("pushed above");
        if let Some(obs) = v["obs"].as_object() {
            entry.obs = obs
                .iter()
                .map(|(k, h)| (k.clone(), h.as_str().unwrap_or("").to_string()))
                .collect();
            entry.cmd = v["cmd"].as_str().map(str::to_string);
        } else {
            let field = |k: &str| {
                v[k].as_str()
                    .map(str::to_string)
                    .ok_or_else(|| err(i + 1, format!("missing `{k}`")))
            };
            entry
                .changes
                .push((field("node")?, field("from")?, field("to")?));
        }
    }
    Ok(TickLog { header, ticks })
}

/// The first tick, and the first quantity in it (observations, then status changes, then the
/// command, the order they happen in), where `a` and `b` differ; `None` if they are identical.
pub fn first_divergence(a: &TickLog, b: &TickLog) -> Option<Divergence> {
    for (x, y) in a.ticks.iter().zip(&b.ticks) {
        let at = |what: String| {
            Some(Divergence {
                tick: x.tick,
                t_s: x.t_s,
                what,
            })
        };
        if x.tick != y.tick {
            return at(format!("tick numbers: a {}, b {}", x.tick, y.tick));
        }
        if x.t_s.to_bits() != y.t_s.to_bits() {
            return at(format!("time: a {} s, b {} s", x.t_s, y.t_s));
        }
        for (i, (k, h)) in x.obs.iter().enumerate() {
            match y.obs.get(i) {
                Some((k2, h2)) if k2 == k && h2 == h => {}
                Some((k2, _)) if k2 != k => {
                    return at(format!("observed quantities: a `{k}`, b `{k2}`"));
                }
                _ => return at(format!("observation `{k}`")),
            }
        }
        if x.obs.len() != y.obs.len() {
            return at("observed quantities: a different count".into());
        }
        for (i, (node, from, to)) in x.changes.iter().enumerate() {
            match y.changes.get(i) {
                Some(c) if c == &(node.clone(), from.clone(), to.clone()) => {}
                Some((n2, _, to2)) if n2 == node => {
                    return at(format!("node {node}: a {from} -> {to}, b -> {to2}"));
                }
                Some((n2, f2, to2)) => {
                    return at(format!(
                        "status changes: a {node} {from} -> {to}, b {n2} {f2} -> {to2}"
                    ));
                }
                None => return at(format!("node {node}: a {from} -> {to}, b no change")),
            }
        }
        if let Some((n2, f2, to2)) = y.changes.get(x.changes.len()) {
            return at(format!("node {n2}: a no change, b {f2} -> {to2}"));
        }
        if x.cmd != y.cmd {
            return at("command".into());
        }
    }
    let (na, nb) = (a.ticks.len(), b.ticks.len());
    if na != nb {
        let last = a.ticks.len().min(b.ticks.len());
        let t = a
            .ticks
            .get(last)
            .or(b.ticks.get(last))
            .expect("the longer log has it");
        return Some(Divergence {
            tick: t.tick,
            t_s: t.t_s,
            what: format!("length: a ends after {na} ticks, b after {nb}"),
        });
    }
    None
}
