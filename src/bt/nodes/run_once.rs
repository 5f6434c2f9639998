//! RunOnce: ticks the child until it finishes once, then returns that result, without ticking
//! the child again, for the life of the tree.

use super::Kids;
use crate::bt::Status;

#[derive(Clone, Debug, Default)]
pub(crate) struct RunOnce {
    result: Option<Status>,
}

impl RunOnce {
    /// Whether it has a result to give without ticking its child (and without running).
    pub(crate) fn finished(&self) -> bool {
        self.result.is_some()
    }

    pub(crate) fn tick(&mut self, kids: &mut impl Kids) -> Status {
        if let Some(s) = self.result {
            return s;
        }
        let s = kids.tick(0);
        if s.is_done() {
            self.result = Some(s);
        }
        s
    }
}
