//! `prepare`: a puck at rest where no strike at the goal fits (against the own side rim, in an
//! own corner) is pushed to where one does: slowly, so it comes to rest, or crosses the table's
//! long axis, inside the own half within the width a hit starts from (the challenge's
//! 7dof-prepare success). The push is chosen by predicting the puck: of a fan of directions
//! (straight, or banked off a rim) and speeds, the strike that fits the workspace and whose
//! predicted puck ends best inside that region.

use super::HockeyContext;
use super::V2;
use super::hit::{Stroke, plan_strike};
use super::path::*;
use crate::bt::{Leaf, LeafContext, Status};
use crate::task::HockeyView;

/// Puck speeds tried after the contact, m/s: slow enough to stay in the own half.
const PUCK_SPEEDS: [f64; 5] = [0.12, 0.18, 0.25, 0.35, 0.5];
/// Directions tried, one every this many degrees.
const FAN_DEG: usize = 5;
/// Strikes planned at most, best first.
const MAX_TRIED: usize = 24;
/// The longest approach to a push's start, s.
const MAX_APPROACH_S: f64 = 4.0;
/// A push's stroke: started within reach; a slow push needs only a short run-up (a long one
/// takes seconds at its speed) and stops in a short run-on, so a puck in a corner can be pushed
/// out of it.
const PUSH: Stroke = Stroke {
    start_in_reach: true,
    back: &[0.06, 0.04, 0.03],
    follow: &[0.07, 0.05, 0.03, 0.02],
};

pub(super) struct Prepare {
    pub(super) path: Path,
    pub(super) planned_at: V2,
    pub(super) contact_t: f64,
    /// The puck's speed the strike is for, m/s.
    pub(super) puck_speed: f64,
}

/// How well a puck leaving `p` at `v` ends for a prepare: the least distance, m, by which its
/// predicted end (resting, or crossing the long axis, which ends the task) lies inside the goal
/// region; None if it ends outside, crosses into the opponent's half or leaves the table.
pub(super) fn prepare_margin(env: &impl HockeyView, p: V2, v: V2) -> Option<f64> {
    let c = env.config();
    let pr = &c.prepare;
    let states = env.puck_model().predict(p, v, 0.02, 8.0);
    let (lx, ly) = (c.table_size[0] / 2.0, c.table_size[1] / 2.0);
    for (k, s) in states.iter().enumerate() {
        if s.p.x > 0.0 || s.p.x.abs() > lx || s.p.y.abs() > ly {
            return None;
        }
        let last = k + 1 == states.len() || s.v.norm() < 0.02;
        if s.p.y.abs() < 0.01 || last {
            if s.v.x >= 0.1 {
                return None;
            }
            let m = (s.p.x - pr.goal_x[0])
                .min(pr.goal_x[1] - s.p.x)
                .min(pr.goal_y - s.p.y.abs());
            return (m > 0.0).then_some(m);
        }
    }
    None
}

impl Prepare {
    /// Chooses the strike: of every direction of the fan and speed whose predicted puck ends
    /// in the goal region, the first that fits the workspace, taking them by margin (counted up
    /// to 5 cm: beyond it all are as good), then slowest first.
    pub(super) fn plan(&mut self, env: &impl HockeyView) -> Option<()> {
        let p = env.puck_position();
        let c = env.config();
        let e = c.mallet_restitution;
        let now = env.now();
        let mut candidates = Vec::new();
        // A push whose shortest run-up starts off the workspace (the mallet between the puck
        // and the rim it lies against) is no candidate: ranked among them, such pushes (all
        // straight off the rim, the best margins) filled the strikes tried.
        let shortest =
            env.contact_distance() + PUSH.back.iter().copied().fold(f64::INFINITY, f64::min);
        for (j, &speed) in PUCK_SPEEDS.iter().enumerate() {
            for k in 0..360 / FAN_DEG {
                let a = (k * FAN_DEG) as f64 * std::f64::consts::PI / 180.0;
                let u = V2::new(a.cos(), a.sin());
                if !inside(env, &(p - u * shortest), 0.0) {
                    continue;
                }
                if let Some(m) = prepare_margin(env, p, u * speed) {
                    candidates.push((m.min(0.05), j, k, u));
                }
            }
        }
        // Deterministic order: margin down, then speed up, then angle.
        candidates.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        // Planning a strike runs the IK along it: the best few only.
        for (_, j, _, u) in candidates.into_iter().take(MAX_TRIED) {
            let speed = PUCK_SPEEDS[j];
            // A resting puck leaves a much heavier mallet at (1 + e) times its speed.
            let Some(s) = plan_strike(env, p, u, speed / (1.0 + e), &PUSH) else {
                continue;
            };
            // A start the arm only creeps to (at the edge of its reach) is no push.
            if s.contact_t - now > MAX_APPROACH_S {
                continue;
            }
            // The run-up may be too short for the speed asked: judge the speed it reaches.
            if prepare_margin(env, p, u * s.speed * (1.0 + e)).is_none() {
                continue;
            }
            self.path = s.path;
            self.contact_t = s.contact_t;
            self.planned_at = p;
            self.puck_speed = s.speed * (1.0 + e);
            return Some(());
        }
        None
    }
}

impl<E: HockeyContext> Leaf<E> for Prepare {
    fn on_start(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        if self.plan(cx.ctx).is_none() {
            return Status::Failure;
        }
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let env = &mut *cx.ctx;
        let now = env.now();
        let (p, pv) = env.puck_estimate();
        if now < self.contact_t - 0.25
            && (p - self.planned_at).norm() > 0.005
            && self.plan(env).is_none()
        {
            return Status::Failure;
        }
        if now > self.contact_t && pv.norm() > 0.5 * self.puck_speed {
            return Status::Success;
        }
        if now > self.path.end() {
            return Status::Failure;
        }
        follow(env, &self.path);
        Status::Running
    }
}
