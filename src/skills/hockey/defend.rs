//! `defend`: wait on the catch line and meet the incoming puck head-on at the catching speed
//! (or swing onto its line with a sideways slide), then hold it in the own half.

use super::HockeyContext;
use crate::bt::{Input, Leaf, LeafContext, Status};
use crate::task::{HockeyView, PuckState};

use super::V2;
use super::path::*;

pub(super) struct Defend {
    /// Catch line: the puck is met near this x (m), between `x_min` and `x_max`.
    pub(super) x_catch: Input<f64>,
    /// Plan every period, and rejoin a kept plan from the reference last commanded, so that in
    /// shadow the label is the way on from where the learner took the mallet, not the rest of
    /// a plan the learner left.
    pub(super) reactive: Input<bool>,
    /// Catch a puck moving away from the own goal too (after the end rim).
    pub(super) rebounds: Input<bool>,
    pub(super) path: Path,
    /// The predicted contact time of the catch being executed.
    pub(super) contact: Option<f64>,
    /// The puck velocity and time the plan was made from.
    pub(super) planned_from: (V2, f64),
    /// The puck path the plan was made for, in absolute time.
    pub(super) expected: Vec<PuckState>,
}

/// Where and when the mallet meets the predicted puck, and how it moves then.
pub(super) struct Catch {
    /// Contact time, s.
    pub(super) t: f64,
    /// Mallet centre at contact and its velocity.
    pub(super) at: V2,
    pub(super) vel: V2,
}

/// The catch's timing: the mallet waits at rest on the puck's line, accelerates along it for
/// `accel_s` to the catching velocity, and is `LEAD` s into that velocity at the contact.
pub(super) const LEAD: f64 = 0.03;
/// How long the catching velocity is held after the contact, s.
pub(super) const HOLD: f64 = 0.03;
pub(super) const SLACK: f64 = 0.0;
/// Speeds across the puck's line a swing may have at the contact, m/s, in order of preference.
pub(super) const SLIDES: [f64; 5] = [0.0, 0.3, -0.3, 0.6, -0.6];
/// How long the mallet brakes from the catching velocity after the contact (at 8 m/s²), s.
pub(super) fn brake_s(vel: &V2) -> f64 {
    (vel.norm() / 8.0).max(0.025)
}
pub(super) fn accel_s(vel: &V2) -> f64 {
    (vel.norm() / 8.0).max(0.04)
}
pub(super) fn wait_point(c: &Catch) -> V2 {
    c.at - c.vel * (LEAD + accel_s(&c.vel) / 2.0)
}

/// A swing onto the puck's line: from the reference now, `t_in` before the catch's lead-in.
struct Swing {
    now: f64,
    t_in: f64,
    from: (V2, V2),
}

impl Swing {
    /// The first swing meeting catch `c` (the puck moving along `d`) at a slide across its line
    /// that stays inside the workspace and reach and clear of the puck, and its path.
    fn onto(
        &self,
        env: &impl HockeyView,
        c: &Catch,
        d: V2,
        clear_of_puck: &dyn Fn(&Path) -> bool,
    ) -> Option<(Catch, Path)> {
        let Swing {
            now,
            t_in,
            from: (ref_p, ref_v),
        } = *self;
        let vel = c.vel;
        let across = V2::new(-d.y, d.x);
        for slide in SLIDES {
            let u = vel + across * slide;
            let start = c.at - u * LEAD;
            let stop = c.at + u * (HOLD + 0.5 * brake_s(&u));
            if !inside(env, &start, 0.0) || !inside(env, &stop, 0.0) {
                continue;
            }
            let mut plan = Path::default();
            plan.push(now, now + t_in, ref_p, ref_v, start, u);
            if !within_reach(&plan.segments[0]) || !clear_of_puck(&plan) {
                continue;
            }
            plan.segments.clear();
            let t_end = push_feasible(env, &mut plan, now, t_in, ref_p, ref_v, start, u);
            if t_end > c.t - LEAD + 1e-9 || !clear_of_puck(&plan) {
                continue;
            }
            let t_after = c.t + HOLD;
            let after = c.at + u * HOLD;
            plan.push(c.t - LEAD, t_after, start, u, after, u);
            let ta = brake_s(&u);
            plan.push(
                t_after,
                t_after + ta,
                after,
                u,
                after + u * (0.5 * ta),
                V2::zeros(),
            );
            let c = Catch { vel: u, ..*c };
            return Some((c, plan));
        }
        None
    }
}

/// The puck's centre in a predicted path (absolute times) at time `t`.
fn puck_at(path: &[PuckState], t: f64) -> Option<V2> {
    path.get(path.partition_point(|s| s.t < t)).map(|s| s.p)
}

impl Defend {
    /// Picks the first predicted puck state, from the catch line back toward the own goal,
    /// where the mallet can be waiting on the puck's line in time, everything inside the
    /// workspace.
    pub(super) fn choose(
        &self,
        env: &impl HockeyView,
        x_catch: f64,
        rebounds: bool,
        (p, v): (V2, V2),
    ) -> (Vec<PuckState>, Option<(Catch, Path)>) {
        let now = env.now();
        let path = env.puck_model().predict(p, v, 0.002, 3.0);
        let r = env.contact_distance();
        let e = env.config().mallet_restitution;
        let (ref_p, ref_v) = env.mallet_reference();
        // Up to the puck's return into the opponent's half, where the task ends.
        let until = path
            .iter()
            .position(|s| s.p.x > 0.0 && s.v.x > 0.0)
            .unwrap_or(path.len());
        for s in path[..until]
            .iter()
            .step_by(10)
            .filter(|s| s.p.x <= x_catch && s.p.x >= -0.8 && (rebounds || s.v.x < 0.0))
        {
            let speed = s.v.norm();
            if speed < 0.05 {
                break;
            }
            let d = s.v / speed;
            // Moving with the puck at e/(1+e) of its speed stops it: (1+e)·u_m − e·u_p = 0.
            let vel = d * (speed * e / (1.0 + e));
            let mut c = Catch {
                t: now + s.t,
                at: s.p + d * r,
                vel,
            };
            // A puck running along a side rim is met as squarely as the workspace allows: the
            // glancing part of its speed is caught again afterwards, slower.
            let (_, y_max) = env.workspace();
            let y_c = c.at.y.clamp(-y_max, y_max);
            if (y_c - c.at.y).abs() < 0.02 {
                c.at.y = y_c;
            }
            let w = wait_point(&c);
            let stop = c.at + vel * (HOLD + 0.5 * brake_s(&vel));
            if !inside(env, &c.at, 0.0) || !inside(env, &w, 0.0) || !inside(env, &stop, 0.0) {
                continue;
            }
            let t_go = c.t - LEAD - accel_s(&vel);
            let need = move_time((w - ref_p).norm(), ref_v.norm());
            // A plan must keep clear of the predicted puck until its catch begins.
            let clear_of_puck = |plan: &Path| {
                path.iter()
                    .step_by(5)
                    .take_while(|q| now + q.t < c.t - LEAD)
                    .all(|q| {
                        plan.sample(now + q.t)
                            .is_none_or(|(m, _)| (m - q.p).norm() > r + 0.015)
                    })
            };
            // Straight moves that would cross the puck are ruled out before the costly
            // feasibility stretch (inverse kinematics along the path).
            let mut quick = Path::default();
            quick.push(now, now + need, ref_p, ref_v, w, V2::zeros());
            if now + need + SLACK <= t_go
                && clear_of_puck(&quick)
                && let Some(plan) = Self::plan(env, &c).filter(|p| clear_of_puck(p))
            {
                return (path, Some((c, plan)));
            }
            // No time to wait on the line: swing onto it. The contact is frictionless, so only
            // the mallet's speed along the puck's line must match; it may also slide across the
            // line, which lets it come in from the side.
            let t_in = c.t - LEAD - now;
            if t_in <= 0.1 {
                continue;
            }
            let swing = Swing {
                now,
                t_in,
                from: (ref_p, ref_v),
            };
            if let Some(found) = swing.onto(env, &c, d, &clear_of_puck) {
                return (path, Some(found));
            }
        }
        (path, None)
    }

    /// True if the observed puck velocity at `now` is not the one the plan expected.
    pub(super) fn departed(&self, now: f64, v: &V2) -> bool {
        let i = self.expected.partition_point(|s| s.t < now);
        self.expected
            .get(i)
            .or(self.expected.last())
            .is_some_and(|s| (s.v - v).norm() > 0.15)
    }

    /// The mallet path of a catch, if the mallet can be waiting in time.
    pub(super) fn plan(env: &impl HockeyView, c: &Catch) -> Option<Path> {
        let now = env.now();
        let (ref_p, ref_v) = env.mallet_reference();
        let ta = accel_s(&c.vel);
        let w = wait_point(c);
        let t_go = c.t - LEAD - ta;
        let mut path = Path::default();
        let t = move_time((w - ref_p).norm(), ref_v.norm());
        let t_w = push_feasible(env, &mut path, now, t, ref_p, ref_v, w, V2::zeros());
        if t_w + SLACK > t_go {
            return None;
        }
        path.push(t_w, t_go, w, V2::zeros(), w, V2::zeros());
        let start = c.at - c.vel * LEAD;
        path.push(t_go, c.t - LEAD, w, V2::zeros(), start, c.vel);
        // Through the contact at the catching velocity, then to rest.
        let t_after = c.t + HOLD;
        let after = c.at + c.vel * HOLD;
        path.push(c.t - LEAD, t_after, start, c.vel, after, c.vel);
        // Braking after the contact may be harder: the aim no longer matters.
        let tb = brake_s(&c.vel);
        let stop = after + c.vel * (0.5 * tb);
        path.push(t_after, t_after + tb, after, c.vel, stop, V2::zeros());
        Some(path)
    }
}

impl<E: HockeyContext> Leaf<E> for Defend {
    fn on_start(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        self.contact = None;
        self.path = Path::default();
        self.planned_from = (V2::zeros(), f64::NEG_INFINITY);
        self.expected.clear();
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut LeafContext<'_, E>) -> Status {
        let (Ok(x_catch), Ok(reactive), Ok(rebounds)) = (
            self.x_catch.get(cx.bb),
            self.reactive.get(cx.bb),
            self.rebounds.get(cx.bb),
        ) else {
            return Status::Failure;
        };
        let env = &mut *cx.ctx;
        let now = env.now();
        // The end of the scene's perception chain: under a noisy camera, the estimate carried
        // along the puck model's path and smoothed, so the catch is planned from the puck and
        // not from the noise.
        let (p, v) = env.puck_estimate();
        // The puck model's next 5 s (a slow puck drifts in), predicted once a tick if needed.
        let ahead = std::cell::OnceCell::new();
        let ahead_of = |env: &E| {
            ahead.get_or_init(|| (env.puck_model()).predict(p, v, 0.01, super::ready::HEADING_IN_S))
        };
        let heading_in =
            |env: &E| (ahead_of(env).last()).is_some_and(|s| env.puck_model().through_own_goal(s));
        // Slow is not stopped while the puck drifts into the goal (a catch that left it
        // sliding at 0.08 m/s toward the mouth, the mallet gone home beside its path).
        if v.norm() < 0.1 && p.x < 0.0 && !heading_in(env) {
            return Status::Success;
        }
        if p.x > 0.0 && v.x > 0.0 {
            return Status::Failure;
        }
        // Re-plan until the catch begins (0.14 s before the contact), not during it, unless
        // the puck has left the path the catch was planned for (an unforeseen bounce).
        let off_course = self
            .contact
            .is_some_and(|t| now < t - 0.02 && self.departed(now, &v));
        let committed = !off_course
            && self
                .contact
                .is_some_and(|t| now >= t - 0.14 && now <= t + 0.3);
        // A new plan when the puck's motion changed (a bounce, a touch) or every 0.1 s.
        let changed =
            reactive || (v - self.planned_from.0).norm() > 0.03 || now - self.planned_from.1 > 0.1;
        let mut planned_now = false;
        if !committed && changed {
            self.planned_from = (v, now);
            let (predicted, choice) = self.choose(env, x_catch, rebounds, (p, v));
            let was = self.contact.and_then(|t| puck_at(&self.expected, t));
            self.expected = predicted
                .into_iter()
                .map(|s| PuckState { t: now + s.t, ..s })
                .collect();
            // A catch still ahead is kept against a later one or none while the new prediction
            // puts the puck where the catch expects it (5 mm): within 0.15 s of its wait no
            // re-plan fits it again (a move takes at least that), and the first catch found
            // then is one after the puck has passed. A prediction that moved (a late camera's
            // estimate settling) takes the new catch.
            let keep = !reactive
                && !off_course
                && self.contact.zip(was).is_some_and(|(t, at)| {
                    now < t - LEAD
                        && puck_at(&self.expected, t).is_some_and(|q| (q - at).norm() < 0.005)
                        && choice.as_ref().is_none_or(|(c, _)| c.t > t + 0.02)
                });
            match choice {
                _ if keep => {}
                Some((c, path)) => {
                    self.path = path;
                    self.contact = Some(c.t);
                    planned_now = true;
                }
                None if self.contact.is_none()
                    || self.path.segments.is_empty()
                    || now > self.path.end()
                    || off_course =>
                {
                    // Nothing catchable. Catching rebounds, the mallet stands where the puck
                    // will first cross the mouth's line (beside the post for a puck into the
                    // corner: in place for the catch of what comes off the rim). Otherwise a
                    // puck the model sends into the own goal (5 s ahead: a slow one drifts in)
                    // is blocked where it crosses onto the mouth's line while that is still
                    // ahead of it, and any other is left to come off the end rim, the mallet
                    // at home out of its way: stood beside the mouth, it was hit from behind
                    // by the puck coming off the rim by the post, into the goal.
                    // On the mouth's line where the puck crosses it (else across from it).
                    let stand = |env: &mut E, cross: Option<&PuckState>| {
                        let y = cross.map_or(p.y, |s| s.p.y).clamp(-0.12, 0.12);
                        move_to(env, V2::new(-0.85, y))
                    };
                    self.path = if rebounds {
                        let first = (ahead_of(env).iter()).find(|s| s.p.x <= -0.85 && s.v.x < 0.0);
                        stand(env, first)
                    } else if p.x > -0.85 && heading_in(env) {
                        let onto = (ahead_of(env).iter().rev())
                            .take_while(|s| s.p.x <= -0.85)
                            .last();
                        stand(env, onto)
                    } else {
                        let home = env.home();
                        move_clear(env, home).unwrap_or_else(|| hold(env))
                    };
                    self.contact = None;
                    planned_now = true;
                }
                None => {}
            }
        }
        if reactive && !planned_now {
            let (ref_p, ref_v) = env.mallet_reference();
            follow(env, &rejoin(&self.path, now, ref_p, ref_v));
        } else {
            follow(env, &self.path);
        }
        Status::Running
    }
}
