//! ReactiveSequence: every tick re-ticks the children from the first, so a condition that turns
//! to Failure interrupts the running action after it. A child that runs halts any other running
//! child. BehaviorTree.CPP `ReactiveSequence`, py_trees `Sequence(memory=False)`.
//!
//! | children this tick | returns |
//! | --- | --- |
//! | all succeed | Success |
//! | child k fails | Failure (the running later child is halted once, by the engine) |
//! | child k runs | Running (every other child halted, the finished ones reset to idle) |

use super::Kids;
use crate::bt::Status;

pub(crate) fn tick(kids: &mut impl Kids) -> Status {
    for k in 0..kids.len() {
        match kids.tick(k) {
            Status::Success => {}
            Status::Failure => return Status::Failure,
            Status::Running => {
                kids.halt_except(k);
                return Status::Running;
            }
        }
    }
    Status::Success
}
