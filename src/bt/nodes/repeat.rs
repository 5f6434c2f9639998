//! Repeat: restarts a succeeded child until it has succeeded `n` times; the first failure fails
//! it. A child that succeeds after running is restarted in the same tick; a child that succeeds
//! in the tick it started makes the decorator yield Running before the next cycle, as
//! BehaviorTree.CPP's `Repeat` does, so a loop of instant children still lets the tree be
//! interrupted between cycles.
//!
//! | child | returns |
//! | --- | --- |
//! | Success, fewer than n | restarts the child |
//! | Success, the n-th | Success |
//! | Failure | Failure |
//! | Running | Running |

use super::Kids;
use crate::bt::{NodeState, Status};

#[derive(Clone, Debug)]
pub(crate) struct Repeat {
    /// Successes required, or `None` for forever.
    cycles: Option<u64>,
    done: u64,
}

impl Repeat {
    pub(crate) fn new(n: i64) -> Repeat {
        Repeat {
            cycles: u64::try_from(n).ok(),
            done: 0,
        }
    }

    pub(crate) fn tick(&mut self, kids: &mut impl Kids) -> Status {
        if self.cycles == Some(0) {
            return Status::Success;
        }
        loop {
            let fresh = kids.state(0) != NodeState::Running;
            match kids.tick(0) {
                Status::Running => return Status::Running,
                Status::Failure => {
                    self.done = 0;
                    return Status::Failure;
                }
                Status::Success => {
                    self.done += 1;
                    kids.halt(0);
                    match self.cycles {
                        Some(n) if self.done >= n => {
                            self.done = 0;
                            return Status::Success;
                        }
                        _ if fresh => return Status::Running,
                        _ => {}
                    }
                }
            }
        }
    }

    pub(crate) fn reset(&mut self) {
        self.done = 0;
    }
}
