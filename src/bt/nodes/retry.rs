//! Retry (BehaviorTree.CPP `RetryUntilSuccessful`): restarts a failed child until it succeeds or
//! `n` attempts have failed. A child that fails after running is restarted in the same tick; a
//! child that fails in the tick it started makes the decorator yield Running before the next
//! attempt, as BehaviorTree.CPP's does, so one tick always ends.
//!
//! | child | returns |
//! | --- | --- |
//! | Success | Success |
//! | Failure, attempts left | restarts the child |
//! | Failure, n attempts made | Failure |
//! | Running | Running |

use super::Kids;
use crate::bt::{NodeState, Status};

#[derive(Clone, Debug)]
pub(crate) struct Retry {
    /// Attempts in all, or `None` for forever.
    attempts: Option<u64>,
    failed: u64,
}

impl Retry {
    pub(crate) fn new(n: i64) -> Retry {
        Retry {
            attempts: u64::try_from(n).ok(),
            failed: 0,
        }
    }

    pub(crate) fn tick(&mut self, kids: &mut impl Kids) -> Status {
        if self.attempts == Some(0) {
            return Status::Failure;
        }
        loop {
            let fresh = kids.state(0) != NodeState::Running;
            match kids.tick(0) {
                Status::Running => return Status::Running,
                Status::Success => {
                    self.failed = 0;
                    return Status::Success;
                }
                Status::Failure => {
                    self.failed += 1;
                    kids.halt(0);
                    match self.attempts {
                        Some(n) if self.failed >= n => {
                            self.failed = 0;
                            return Status::Failure;
                        }
                        _ if fresh => return Status::Running,
                        _ => {}
                    }
                }
            }
        }
    }

    pub(crate) fn reset(&mut self) {
        self.failed = 0;
    }
}
