//! ReactiveFallback: every tick re-ticks the children from the first, so a higher-priority child
//! that starts succeeding (or running) pre-empts the running one after it. BehaviorTree.CPP
//! `ReactiveFallback`, py_trees `Selector(memory=False)`.
//!
//! | children this tick | returns |
//! | --- | --- |
//! | child k succeeds | Success (running children halted by the engine) |
//! | all fail | Failure |
//! | child k runs | Running (every other child halted, the finished ones reset to idle) |

use super::Kids;
use crate::bt::Status;

pub(crate) fn tick(kids: &mut impl Kids) -> Status {
    for k in 0..kids.len() {
        match kids.tick(k) {
            Status::Failure => {}
            Status::Success => return Status::Success,
            Status::Running => {
                kids.halt_except(k);
                return Status::Running;
            }
        }
    }
    Status::Failure
}
