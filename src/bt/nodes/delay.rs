//! Delay: returns Running until `seconds` of context time have passed since it started, then
//! ticks the child and passes its status through.

use super::Kids;
use crate::bt::Status;

#[derive(Clone, Debug)]
pub(crate) struct Delay {
    delay_s: f64,
    start_s: Option<f64>,
}

impl Delay {
    pub(crate) fn new(delay_s: f64) -> Delay {
        Delay {
            delay_s,
            start_s: None,
        }
    }

    pub(crate) fn tick(&mut self, kids: &mut impl Kids) -> Status {
        let now = kids.now_s();
        let start = *self.start_s.get_or_insert(now);
        if !super::reached(now, start + self.delay_s) {
            return Status::Running;
        }
        let s = kids.tick(0);
        if s.is_done() {
            self.start_s = None;
        }
        s
    }

    pub(crate) fn reset(&mut self) {
        self.start_s = None;
    }
}
