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
        let r = env.contact_distance();
        let now = env.now();
        let (ref_p, ref_v) = env.mallet_reference();
        for aim in [V2::new(lx, 0.0), V2::new(lx, bank), V2::new(lx, -bank)] {
            let u = (aim - p).normalize();
            for back in [0.22, 0.18, 0.14, 0.11, 0.08, 0.05, 0.03] {
                let s0 = p - u * (r + back);
                if !inside(env, &s0, 0.0) {
                    continue;
                }
                // Stop after the contact within reach and the workspace.
                let contact = p - u * r;
                let Some(follow) = [0.14, 0.10, 0.07, 0.05].into_iter().find(|f| {
                    let e = contact + u * *f;
                    inside(env, &e, 0.0) && env.reaches(&e)
                }) else {
                    continue;
                };
                // Constant acceleration over `back` to the strike speed, ≤ 4 m/s².
                let v = v_max.min((2.0 * 4.0 * back).sqrt());
                let mut path = Path::default();
                // Go round behind the puck if the straight move would brush it.
                let via = s0 - u * 0.12;
                let t_a = if segment_distance(&ref_p, &s0, &p) < r + 0.03 && inside(env, &via, 0.0)
                {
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
                // The strike, slowed until the joints can follow it exactly (the limiter would
                // bend it off the aim line).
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
                self.path = path;
                self.planned_at = p;
                self.contact_t = t_c;
                self.phase = HitPhase::Approach;
                return Some(());
            }
        }
        None
    }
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
