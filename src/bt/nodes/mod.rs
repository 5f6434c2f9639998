//! The built-in node kinds: control nodes, decorators and a few generic leaves. Each file holds
//! one kind's memory and tick rule; the engine in `tree.rs` owns ticking, halting and resetting.
//!
//! Every control node and decorator follows one contract, enforced by the engine rather than by
//! each node: when it returns `Success` or `Failure`, every child still `Running` is halted and
//! every child is reset to idle.

mod always;
mod choose;
mod delay;
mod fallback;
mod force;
mod if_then_else;
mod inverter;
mod keep_running;
mod parallel;
mod reactive_fallback;
mod reactive_sequence;
mod repeat;
mod retry;
mod run_once;
mod sequence;
mod timeout;
mod wait;
mod while_do_else;

pub(crate) use choose::Choose;
pub(crate) use delay::Delay;
pub(crate) use fallback::Fallback;
pub(crate) use if_then_else::IfThenElse;
pub(crate) use parallel::Parallel;
pub(crate) use repeat::Repeat;
pub(crate) use retry::Retry;
pub(crate) use run_once::RunOnce;
pub(crate) use sequence::Sequence;
pub(crate) use timeout::Timeout;

use std::sync::Arc;

use super::Context;
use super::kind::{Arity, KindSpec, LeafBuilder};
use super::status::{NodeState, Status};

/// A control node's or decorator's view of its children during its own tick.
pub(crate) trait Kids {
    /// Number of children.
    fn len(&self) -> usize;
    /// Ticks child `k` and returns its status.
    fn tick(&mut self, k: usize) -> Status;
    /// State child `k` was left in.
    fn state(&self, k: usize) -> NodeState;
    /// Halts child `k` if it is running (calling its halt hooks once), and resets it to idle.
    fn halt(&mut self, k: usize);
    /// The context's clock.
    fn now_s(&self) -> f64;
    /// Halts every running child and leaves every child idle: what a finished node does
    /// beneath it (the contract above), and what halting a node does.
    fn halt_all(&mut self) {
        for k in 0..self.len() {
            self.halt(k);
        }
    }
    /// Halts every child other than `keep` and resets the finished ones to idle, as BT.CPP's
    /// reactive nodes do when a child runs: an earlier child that succeeded starts afresh on
    /// the next tick.
    fn halt_except(&mut self, keep: usize) {
        for j in 0..self.len() {
            if j != keep && self.state(j) != NodeState::Idle {
                self.halt(j);
            }
        }
    }
}

/// Context time is a sum of control periods in floating point, so 0.1 s at 20 Hz can come to
/// 0.09999999999999998: a deadline counts as reached within a nanosecond of it, far below any
/// control period, so a duration of n periods takes n ticks as BT.CPP's millisecond timers do.
pub(crate) const TIME_EPS_S: f64 = 1e-9;

/// Whether `now_s` has reached `deadline_s` (within [`TIME_EPS_S`]).
#[inline]
pub(crate) fn reached(now_s: f64, deadline_s: f64) -> bool {
    now_s >= deadline_s - TIME_EPS_S
}

/// The memory and rule of one built-in control node or decorator.
#[derive(Clone, Debug)]
pub(crate) enum Control {
    Sequence(Sequence),
    ReactiveSequence,
    Fallback(Fallback),
    ReactiveFallback,
    Parallel(Parallel),
    IfThenElse(IfThenElse),
    WhileDoElse,
    Inverter,
    ForceSuccess,
    ForceFailure,
    Retry(Retry),
    Repeat(Repeat),
    RunOnce(RunOnce),
    KeepRunningUntilFailure,
    Timeout(Timeout),
    Delay(Delay),
    /// A subtree call: passes its root's status through.
    SubTree,
}

impl Control {
    #[inline]
    pub(crate) fn tick(&mut self, kids: &mut impl Kids) -> Status {
        match self {
            Control::Sequence(s) => s.tick(kids),
            Control::ReactiveSequence => reactive_sequence::tick(kids),
            Control::Fallback(s) => s.tick(kids),
            Control::ReactiveFallback => reactive_fallback::tick(kids),
            Control::Parallel(s) => s.tick(kids),
            Control::IfThenElse(s) => s.tick(kids),
            Control::WhileDoElse => while_do_else::tick(kids),
            Control::Inverter => inverter::tick(kids),
            Control::ForceSuccess => force::tick(kids, Status::Success),
            Control::ForceFailure => force::tick(kids, Status::Failure),
            Control::Retry(s) => s.tick(kids),
            Control::Repeat(s) => s.tick(kids),
            Control::RunOnce(s) => s.tick(kids),
            Control::KeepRunningUntilFailure => keep_running::tick(kids),
            Control::Timeout(s) => s.tick(kids),
            Control::Delay(s) => s.tick(kids),
            Control::SubTree => kids.tick(0),
        }
    }

    /// Whether a tick makes it running while it ticks its children: every node but a RunOnce
    /// that has its result already (BT.CPP's `RunOnce` answers at once).
    #[inline]
    pub(crate) fn runs_when_ticked(&self) -> bool {
        !matches!(self, Control::RunOnce(s) if s.finished())
    }

    /// Forgets the memory of the current activation (on completion or halt).
    #[inline]
    pub(crate) fn reset(&mut self) {
        match self {
            Control::Sequence(s) => s.reset(),
            Control::Fallback(s) => s.reset(),
            Control::Parallel(s) => s.reset(),
            Control::IfThenElse(s) => s.reset(),
            Control::Retry(s) => s.reset(),
            Control::Repeat(s) => s.reset(),
            Control::Timeout(s) => s.reset(),
            Control::Delay(s) => s.reset(),
            // RunOnce remembers its result for the life of the tree.
            Control::RunOnce(_)
            | Control::ReactiveSequence
            | Control::ReactiveFallback
            | Control::WhileDoElse
            | Control::Inverter
            | Control::ForceSuccess
            | Control::ForceFailure
            | Control::KeepRunningUntilFailure
            | Control::SubTree => {}
        }
    }
}

/// The declarations of the built-in control nodes and decorators.
pub(crate) fn builtin_kinds() -> Vec<KindSpec> {
    use Arity::*;
    vec![
        KindSpec::control("sequence", "Sequence", "ticks children in order; resumes the running child; fails at the first failure", AtLeast(1)),
        KindSpec::control("reactive_sequence", "ReactiveSequence", "re-ticks every child from the first on each tick; halts a running child when an earlier one fails", AtLeast(1)),
        KindSpec::control("fallback", "Fallback", "ticks children in order until one succeeds; resumes the running child", AtLeast(1)),
        KindSpec::control("reactive_fallback", "ReactiveFallback", "re-ticks every child from the first on each tick; halts a running child when an earlier one succeeds", AtLeast(1)),
        KindSpec::control("parallel", "Parallel", "ticks every unfinished child each tick; decides on success and failure thresholds, then halts the rest", AtLeast(1))
            .input_or::<i64>("success", -1, "children that must succeed; negative counts from the end (-1: all)")
            .input_or::<i64>("failure", 1, "children whose failure fails the node; negative counts from the end (-1: all)"),
        KindSpec::control("if_then_else", "IfThenElse", "ticks the condition (child 1) once, then the then-branch (2) or the else-branch (3, optional) to completion", Between(2, 3)),
        KindSpec::control("while_do_else", "WhileDoElse", "re-ticks the condition (child 1) every tick; runs the do-branch (2) while it succeeds, else the else-branch (3, optional), halting the other", Between(2, 3)),
        KindSpec::decorator("inverter", "Inverter", "swaps Success and Failure"),
        KindSpec::decorator("force_success", "ForceSuccess", "returns Success when the child finishes"),
        KindSpec::decorator("force_failure", "ForceFailure", "returns Failure when the child finishes"),
        KindSpec::decorator("retry", "RetryUntilSuccessful", "restarts a failed child, up to n attempts in all")
            .input::<i64>("n", "attempts in all; -1 retries forever (yielding Running between attempts)"),
        KindSpec::decorator("repeat", "Repeat", "restarts a succeeded child until it has succeeded n times; fails at its first failure")
            .input::<i64>("n", "successes required; -1 repeats forever"),
        KindSpec::decorator("run_once", "RunOnce", "ticks the child until it finishes once, then returns that result for the life of the tree"),
        KindSpec::decorator("keep_running_until_failure", "KeepRunningUntilFailure", "restarts a succeeded child and returns Running; returns Failure when it fails"),
        KindSpec::decorator("timeout", "Timeout", "fails and halts the child once it has run for `seconds` of context time")
            .input::<f64>("seconds", "time limit in seconds of context time"),
        KindSpec::decorator("delay", "Delay", "returns Running for `seconds` of context time, then ticks the child")
            .input::<f64>("seconds", "delay in seconds of context time"),
    ]
}

/// The generic leaves every registry has.
pub(crate) fn builtin_leaves<C: Context + 'static>() -> Vec<(KindSpec, LeafBuilder<C>)> {
    vec![
        (
            KindSpec::action("always_success", "returns Success"),
            Arc::new(|_| Ok(Box::new(always::Always(Status::Success)))),
        ),
        (
            KindSpec::action("always_failure", "returns Failure"),
            Arc::new(|_| Ok(Box::new(always::Always(Status::Failure)))),
        ),
        (
            KindSpec::action("wait", "returns Running until `seconds` of context time have passed since it started, then Success")
                .input::<f64>("seconds", "how long to wait, seconds of context time"),
            Arc::new(|args| Ok(Box::new(wait::Wait::new(args.input("seconds")?)))),
        ),
    ]
}
