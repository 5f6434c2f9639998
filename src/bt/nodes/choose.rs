//! Choose: runs the child a chooser picks (a learned policy's output, or an outside agent's
//! action), asking it again each tick (`rechoose: tick`) or only when the chosen child has
//! finished (`rechoose: end`, the default). Leaving a running child halts it, once; the node's
//! result is the chosen child's. Its chooser comes from the registry ([`crate::bt::Chooser`]):
//! the engine only keeps the choice and halts what the choice leaves.
//!
//! | children | returns |
//! | --- | --- |
//! | the chosen one succeeds / fails | Success / Failure |
//! | the chosen one runs | Running |
//! | the chooser has no answer, or names no child | Failure |

use super::Kids;
use crate::bt::Status;

#[derive(Clone, Debug)]
pub(crate) struct Choose {
    each_tick: bool,
    current: Option<usize>,
}

impl Choose {
    pub(crate) fn new(each_tick: bool) -> Choose {
        Choose {
            each_tick,
            current: None,
        }
    }

    /// Whether the chooser is asked this tick.
    pub(crate) fn asks(&self) -> bool {
        self.each_tick || self.current.is_none()
    }

    /// Ticks the child `choice` names (the one chosen before when the chooser was not asked),
    /// halting the child it replaces.
    pub(crate) fn tick(&mut self, kids: &mut impl Kids, choice: Option<usize>) -> Status {
        let pick = if self.asks() { choice } else { self.current };
        let Some(k) = pick.filter(|&k| k < kids.len()) else {
            return Status::Failure;
        };
        if let Some(prev) = self.current
            && prev != k
        {
            kids.halt(prev);
        }
        self.current = Some(k);
        kids.tick(k)
    }

    pub(crate) fn reset(&mut self) {
        self.current = None;
    }
}
