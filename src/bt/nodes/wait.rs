//! `wait`: Running until `seconds` of context time have passed since it started, then Success.
//! Fails if `seconds` cannot be read.

use crate::bt::{Context, Input, Leaf, LeafContext, Status};

pub(crate) struct Wait {
    seconds: Input<f64>,
    until_s: f64,
}

impl Wait {
    pub(crate) fn new(seconds: Input<f64>) -> Wait {
        Wait {
            seconds,
            until_s: 0.0,
        }
    }
}

impl<C: Context> Leaf<C> for Wait {
    fn on_start(&mut self, cx: &mut LeafContext<'_, C>) -> Status {
        match self.seconds.get(cx.bb) {
            Ok(s) => {
                self.until_s = cx.ctx.now_s() + s;
                self.on_running(cx)
            }
            Err(e) => {
                tracing::warn!(error = %e, "wait: cannot read `seconds`");
                Status::Failure
            }
        }
    }

    fn on_running(&mut self, cx: &mut LeafContext<'_, C>) -> Status {
        if super::reached(cx.ctx.now_s(), self.until_s) {
            Status::Success
        } else {
            Status::Running
        }
    }
}
