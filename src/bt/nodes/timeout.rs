//! Timeout: ticks the child; once `seconds` of context time have passed since the decorator
//! started, halts the child and fails. The deadline is checked before the child is ticked, and
//! the tree halts the child of an expired timeout at the start of the tick, before any other
//! node runs, as BehaviorTree.CPP's timer does between ticks.
//!
//! | at this tick | returns |
//! | --- | --- |
//! | now − start ≥ seconds | Failure (child halted) |
//! | otherwise | the child's status |

use super::Kids;
use crate::bt::{NodeState, Status};

#[derive(Clone, Debug)]
pub(crate) struct Timeout {
    limit_s: f64,
    start_s: Option<f64>,
}

impl Timeout {
    pub(crate) fn new(limit_s: f64) -> Timeout {
        Timeout {
            limit_s,
            start_s: None,
        }
    }

    pub(crate) fn tick(&mut self, kids: &mut impl Kids) -> Status {
        let now = kids.now_s();
        let start = *self.start_s.get_or_insert(now);
        if super::reached(now, start + self.limit_s) {
            if kids.state(0) == NodeState::Running {
                kids.halt(0);
            }
            self.start_s = None;
            return Status::Failure;
        }
        let s = kids.tick(0);
        if s.is_done() {
            self.start_s = None;
        }
        s
    }

    /// Whether its time is up at `now_s` (it has started and `seconds` have passed).
    pub(crate) fn expired(&self, now_s: f64) -> bool {
        self.start_s
            .is_some_and(|start| super::reached(now_s, start + self.limit_s))
    }

    pub(crate) fn reset(&mut self) {
        self.start_s = None;
    }
}
