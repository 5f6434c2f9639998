//! Tick logs: an observer the engine tells of every status change, and the two files it can be
//! written as: JSON lines (tick, time, node path, status) and a Groot2 `.btlog`.

use std::any::Any;
use std::fmt::Write as _;

use super::status::NodeState;

/// Told of every status change of every node, in tick order.
pub trait Observer: Any + Send {
    /// Node `node` (pre-order index, path `path`) went from `from` to `to` during tick `tick`,
    /// at context time `t_s`.
    fn on_change(
        &mut self,
        tick: u64,
        t_s: f64,
        node: usize,
        path: &str,
        from: NodeState,
        to: NodeState,
    );
}

/// One status change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// Tick number, from 1.
    pub tick: u64,
    /// Context time in seconds.
    pub t_s: f64,
    /// Pre-order index of the node.
    pub node: u32,
    /// Previous state.
    pub from: NodeState,
    /// New state.
    pub to: NodeState,
}

/// Records every status change in memory, to be written out after the run.
#[derive(Clone, Debug, Default)]
pub struct TickRecorder {
    /// The changes, in order.
    pub transitions: Vec<Transition>,
}

impl Observer for TickRecorder {
    fn on_change(
        &mut self,
        tick: u64,
        t_s: f64,
        node: usize,
        _path: &str,
        from: NodeState,
        to: NodeState,
    ) {
        self.transitions.push(Transition {
            tick,
            t_s,
            node: node as u32,
            from,
            to,
        });
    }
}

impl Transition {
    /// Appends this change as one JSON line, the tick log's format:
    /// `{"tick":1,"t_s":0.0,"node":"tree/sequence","from":"idle","to":"running"}`.
    pub fn write_jsonl(&self, path: &str, out: &mut String) {
        let _ = writeln!(
            out,
            r#"{{"tick":{},"t_s":{},"node":{},"from":"{}","to":"{}"}}"#,
            self.tick,
            serde_json::Value::from(self.t_s),
            serde_json::Value::from(path),
            self.from.as_str(),
            self.to.as_str()
        );
    }
}

impl TickRecorder {
    /// A Groot2 / BehaviorTree.CPP `FileLogger2` file: the magic `BTCPP4-FileLogger2`, a
    /// protocol byte 1, the tree XML's length (int32 LE) and the XML (with a `_uid` per node:
    /// pre-order index + 1), the start time (int64 LE, µs since the Unix epoch), then 9 bytes a
    /// change: 48-bit µs offset of context time, u16 node uid, u8 status (0 idle, 1 running,
    /// 2 success, 3 failure).
    ///
    /// The changes are written in BT.CPP's order ([`btcpp_order`]), so Groot2 replays the file
    /// as it replays one of BT.CPP's own.
    pub fn to_btlog(&self, xml: &str, start_unix_us: i64) -> Vec<u8> {
        const MAGIC: &[u8] = b"BTCPP4-FileLogger2";
        let mut out = Vec::with_capacity(MAGIC.len() + 13 + xml.len() + self.transitions.len() * 9);
        out.extend_from_slice(MAGIC);
        out.push(1);
        out.extend_from_slice(&(xml.len() as i32).to_le_bytes());
        out.extend_from_slice(xml.as_bytes());
        out.extend_from_slice(&start_unix_us.to_le_bytes());
        for t in &btcpp_order(&self.transitions) {
            let us = (t.t_s.max(0.0) * 1e6).round() as u64;
            out.extend_from_slice(&us.to_le_bytes()[..6]);
            out.extend_from_slice(&((t.node + 1) as u16).to_le_bytes());
            out.push(t.to as u8);
        }
        out
    }
}

/// The status changes as BehaviorTree.CPP's `FileLogger2` records them: the engine already
/// reports them in BT.CPP's order (a control node's start before its children's changes), and
/// BT.CPP then resets the root to idle once the tree has finished.
pub fn btcpp_order(transitions: &[Transition]) -> Vec<Transition> {
    let mut out = transitions.to_vec();
    if let Some(last) = transitions.iter().rev().find(|t| t.node == 0)
        && matches!(last.to, NodeState::Success | NodeState::Failure)
    {
        out.push(Transition {
            from: last.to,
            to: NodeState::Idle,
            ..*last
        });
    }
    out
}

/// Counts, per node, how its activations ended: `[successes, failures, halts]`.
#[derive(Clone, Debug, Default)]
pub struct OutcomeCounter {
    /// Per node, in pre-order.
    pub counts: Vec<[u32; 3]>,
}

impl OutcomeCounter {
    /// A counter for a tree of `n` nodes.
    pub fn new(n: usize) -> Self {
        OutcomeCounter {
            counts: vec![[0; 3]; n],
        }
    }
}

impl Observer for OutcomeCounter {
    fn on_change(
        &mut self,
        _tick: u64,
        _t_s: f64,
        node: usize,
        _path: &str,
        from: NodeState,
        to: NodeState,
    ) {
        let slot = match (from, to) {
            (_, NodeState::Success) => 0,
            (_, NodeState::Failure) => 1,
            (NodeState::Running, NodeState::Idle) => 2,
            _ => return,
        };
        self.counts[node][slot] += 1;
    }
}
