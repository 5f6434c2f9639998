//! `hit`: approach behind the puck on the line to the goal (or a bank off a side rim), then
//! strike through it.

use super::HockeyContext;
use crate::bt::{Input, Leaf, LeafContext, Status};
use crate::task::HockeyView;

use super::V2;
use super::path::*;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum HitPhase {
    Approach,
    Strike,
}

pub(super) struct Hit {
    pub(super) speed: Input<f64>,
    pub(super) path: Path,
    /// Where the puck was when the strike was planned, and when the strike ends.
    pub(super) planned_at: V2,
    pub(super) contact_t: f64,
    pub(super) phase: HitPhase,
}

impl Hit {
    /// Plans a strike through the puck toward the opponent's goal (directly, or banked off a
    /// side rim when the direct line has no room behind the puck). None: no strike fits.
    pub(super) fn plan(&mut self, env: &impl HockeyView, v_max: f64) -> Option<()> {
        let p = env.puck_position();
        let c = env.config();
        let (lx, ly) = (c.table_size[0] / 2.0, c.table_size[1] / 2.0);
        let bank = 2.0 * (ly - c.puck_radius);
        for aim in [V2::new(lx, 0.0), V2::new(lx, bank), V2::new(lx, -bank)] {
            let u = (aim - p).normalize();
            if let Some(s) = plan_strike(env, p, u, v_max, &HIT_STROKE) {
                self.path = s.path;
                self.planned_at = p;
                self.contact_t = s.contact_t;
                self.phase = HitPhase::Approach;
                return Some(());
            }
        }
        None
    }
}

/// Where a strike may start and how far it may run on after the contact.
pub(super) struct Stroke {
    /// The start behind the puck must be within the arm's reach (not only the workspace's).
    pub(super) start_in_reach: bool,
    /// Run-up distances behind the puck tried, longest first, m.
    pub(super) back: &'static [f64],
    /// Run-on distances after the contact tried, longest first, m.
    pub(super) follow: &'static [f64],
}

/// A hit's stroke: a long run-on, which a fast strike needs to stop in.
pub(super) const HIT_STROKE: Stroke = Stroke {
    start_in_reach: false,
    back: &[0.22, 0.18, 0.14, 0.11, 0.08, 0.05, 0.03],
    follow: &[0.14, 0.10, 0.07, 0.05],
};

/// A planned strike: the mallet's path from its reference to behind the puck, through the
/// puck along the strike line and to rest after it, and when it meets the puck.
pub(super) struct Strike {
    pub(super) path: Path,
    pub(super) contact_t: f64,
    /// The mallet's speed at contact, m/s.
    pub(super) speed: f64,
}

/// Plans a strike through the puck at `p` along `u` at up to `v_max` at contact: from the
/// reference to a start behind the puck (round it if the straight move would brush it), a
/// pause, a run-up accelerating at ≤ 4 m/s², and a stop after the contact within reach and the
/// workspace; the run-up slowed until the joints follow it exactly (the limiter would bend it
/// off the line). None: no start behind the puck or stop after it fits the workspace.
pub(super) fn plan_strike(
    env: &impl HockeyView,
    p: V2,
    u: V2,
    v_max: f64,
    stroke: &Stroke,
) -> Option<Strike> {
    let r = env.contact_distance();
    let now = env.now();
    let (ref_p, ref_v) = env.mallet_reference();
    for &back in stroke.back {
        let s0 = p - u * (r + back);
        if !inside(env, &s0, 0.0) || (stroke.start_in_reach && !env.reaches(&s0)) {
            continue;
        }
        let contact = p - u * r;
        let Some(follow) = stroke.follow.iter().copied().find(|f| {
            let e = contact + u * *f;
            inside(env, &e, 0.0) && env.reaches(&e)
        }) else {
            continue;
        };
        let v = v_max.min((2.0 * 4.0 * back).sqrt());
        let mut path = Path::default();
        let via = s0 - u * 0.12;
        let t_a = if segment_distance(&ref_p, &s0, &p) < r + 0.03 && inside(env, &via, 0.0) {
            let t = move_time((via - ref_p).norm(), ref_v.norm());
            let t1 = push_feasible(env, &mut path, now, t, ref_p, ref_v, via, V2::zeros());
            push_feasible(
                env,
                &mut path,
                t1,
                move_time(0.12, 0.0),
                via,
                V2::zeros(),
                s0,
                V2::zeros(),
            )
        } else {
            let t = move_time((s0 - ref_p).norm(), ref_v.norm());
            push_feasible(env, &mut path, now, t, ref_p, ref_v, s0, V2::zeros())
        };
        let t_s = t_a + 0.08;
        path.push(t_a, t_s, s0, V2::zeros(), s0, V2::zeros());
        let mut v = v;
        for _ in 0..3 {
            let mut strike = Path::default();
            let t_c = t_s + 2.0 * back / v;
            strike.push(t_s, t_c, s0, V2::zeros(), contact, u * v);
            let k = time_scale(env, &strike, t_s, t_c, 0.8);
            if k <= 1.0 {
                break;
            }
            v /= k * 1.02;
        }
        let t_c = t_s + 2.0 * back / v;
        path.push(t_s, t_c, s0, V2::zeros(), contact, u * v);
        let t_e = t_c + 2.0 * follow / v;
        path.push(t_c, t_e, contact, u * v, contact + u * follow, V2::zeros());
        return Some(Strike {
            path,
            contact_t: t_c,
            speed: v,
        });
    }
    None
}

impl<E: HockeyContext> Leaf<E> for Hit {
    fn on_start(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let Ok(v) = self.speed.get(cx.bb) else {
            return Status::Failure;
        };
        if self.plan(cx.ctx, v).is_none() {
            return Status::Failure;
        }
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let env = &mut *cx.ctx;
        let now = env.now();
        // The end of the scene's perception chain: under a noisy camera, its estimate, so
        // that noise neither moves the aim nor counts as the puck moving.
        let (p, pv) = env.puck_estimate();
        if self.phase == HitPhase::Approach {
            if now >= self.contact_t - 0.25 {
                self.phase = HitPhase::Strike;
            } else if (p - self.planned_at).norm() > 0.005 {
                // The puck moved before the strike: aim again from where it is.
                let Ok(v) = self.speed.get(cx.bb) else {
                    return Status::Failure;
                };
                if self.plan(env, v).is_none() {
                    return Status::Failure;
                }
            }
        }
        if self.phase == HitPhase::Strike && now > self.contact_t && pv.x > 0.2 {
            return Status::Success;
        }
        if now > self.path.end() {
            return Status::Failure;
        }
        follow(env, &self.path);
        Status::Running
    }
}
