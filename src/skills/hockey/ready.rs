//! `ready`: the mallet back home (round the puck, or waiting for it to pass), and the
//! conditions on the puck (`puck_in_own_half`, `puck_approaching`, `puck_heading_in`,
//! `puck_slow`).

use super::HockeyContext;
use crate::bt::{Input, Leaf, LeafContext, Status};

use super::path::*;

pub(super) struct Ready {
    pub(super) path: Path,
    /// No move home cleared the puck: holding, and asking again each tick.
    pub(super) waiting: bool,
}

impl Ready {
    /// The move home round the puck, or a hold while the puck is in the way (a move home
    /// through it would strike it: the puck just pushed out of a corner into the own goal).
    fn plan(&mut self, env: &impl crate::task::HockeyView) {
        let home = env.home();
        match move_clear(env, home) {
            Some(path) => (self.path, self.waiting) = (path, false),
            None => (self.path, self.waiting) = (hold(env), true),
        }
    }
}

impl<E: HockeyContext> Leaf<E> for Ready {
    fn on_start(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        self.plan(cx.ctx);
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let env = &mut *cx.ctx;
        if self.waiting {
            self.plan(env);
        }
        follow(env, &self.path);
        let home = env.home();
        if env.now() > self.path.end()
            && (env.mallet_position() - home).norm() < 0.01
            && env.mallet_velocity().norm() < 0.05
        {
            Status::Success
        } else {
            Status::Running
        }
    }
}

pub(super) struct InOwnHalf;
impl<E: HockeyContext> Leaf<E> for InOwnHalf {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        Status::from_bool(cx.ctx.puck_in_play() && cx.ctx.puck_position().x < 0.0)
    }
}

pub(super) struct Approaching(pub(super) Input<f64>);
impl<E: HockeyContext> Leaf<E> for Approaching {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let s = self.0.get(cx.bb).unwrap_or(f64::INFINITY);
        Status::from_bool(cx.ctx.puck_in_play() && cx.ctx.puck_velocity().x < -s)
    }
}

/// How far ahead `puck_heading_in` and `defend` look for the puck entering the own goal, s: a
/// puck drifting at 0.06 m/s from a catch 0.2 m before the mouth takes about 4 s.
pub(super) const HEADING_IN_S: f64 = 5.0;

pub(super) struct HeadingIn;
impl<E: HockeyContext> Leaf<E> for HeadingIn {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let env = &*cx.ctx;
        Status::from_bool(
            env.puck_in_play()
                && env.puck_model().reaches_own_goal(
                    env.puck_position(),
                    env.puck_velocity(),
                    HEADING_IN_S,
                ),
        )
    }
}

pub(super) struct Slow(pub(super) Input<f64>);
impl<E: HockeyContext> Leaf<E> for Slow {
    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let s = self.0.get(cx.bb).unwrap_or(0.0);
        Status::from_bool(cx.ctx.puck_in_play() && cx.ctx.puck_velocity().norm() < s)
    }
}
