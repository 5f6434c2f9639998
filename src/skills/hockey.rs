//! Air-hockey leaves: `hit`, `defend`, `ready` and the conditions `puck_in_own_half`,
//! `puck_approaching`, `puck_slow`. Each plans a mallet path on the table from the reference
//! last commanded (so leaves hand over without a jump), re-plans from the observed puck every
//! tick, and commands the point of its path one control period ahead through the scene's IK.
//!
//! | leaf | Success | Failure | Running |
//! | --- | --- | --- | --- |
//! | hit | the puck leaves the strike moving toward the opponent's end | the strike ended and the puck did not | approaching, striking |
//! | defend | the puck is slow (< 0.1 m/s) in the own half | the puck escaped into the opponent's half | waiting, catching |
//! | ready | the mallet is home and still | — | moving |
//! | puck_in_own_half | puck centre x < 0 | otherwise | — |
//! | puck_approaching | puck moving toward the own goal faster than `speed` | otherwise | — |
//! | puck_slow | puck slower than `speed` | otherwise | — |

use std::sync::Arc;

use nalgebra::Vector2;

use crate::bt::{Input, KindSpec, Leaf, LeafContext, Registry, RegistryError, Status};
use crate::task::{HockeyEnv, PuckState};

type V2 = Vector2<f64>;

/// A cubic Hermite segment of the mallet path between two times.
#[derive(Clone, Copy, Debug)]
struct Segment {
    t0: f64,
    t1: f64,
    p0: V2,
    v0: V2,
    p1: V2,
    v1: V2,
}

impl Segment {
    fn sample(&self, t: f64) -> (V2, V2) {
        let h = (self.t1 - self.t0).max(1e-9);
        let s = ((t - self.t0) / h).clamp(0.0, 1.0);
        let (s2, s3) = (s * s, s * s * s);
        let p = self.p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
            + self.v0 * h * (s3 - 2.0 * s2 + s)
            + self.p1 * (-2.0 * s3 + 3.0 * s2)
            + self.v1 * h * (s3 - s2);
        let v = (self.p0 * (6.0 * s2 - 6.0 * s)
            + self.v0 * h * (3.0 * s2 - 4.0 * s + 1.0)
            + self.p1 * (-6.0 * s2 + 6.0 * s)
            + self.v1 * h * (3.0 * s2 - 2.0 * s))
            / h;
        (p, v)
    }
}

/// A mallet path: segments in time order; before the first and after the last it holds.
#[derive(Clone, Debug, Default)]
struct Path {
    segments: Vec<Segment>,
}

impl Path {
    fn sample(&self, t: f64) -> Option<(V2, V2)> {
        let first = self.segments.first()?;
        if t <= first.t0 {
            return Some(first.sample(first.t0));
        }
        for s in &self.segments {
            if t <= s.t1 {
                return Some(s.sample(t));
            }
        }
        let last = self.segments.last()?;
        Some((last.p1, V2::zeros()))
    }

    fn end(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.t1)
    }

    fn push(&mut self, t0: f64, t1: f64, p0: V2, v0: V2, p1: V2, v1: V2) {
        self.segments.push(Segment {
            t0,
            t1,
            p0,
            v0,
            p1,
            v1,
        });
    }
}

/// How many times slower the path between `t0` and `t1` must run for its joint velocities and
/// accelerations (through IK, by finite differences) to stay within `fraction` of the limits.
fn time_scale(env: &HockeyEnv, path: &Path, t0: f64, t1: f64, fraction: f64) -> f64 {
    let (vl, al) = env.joint_rate_limits();
    let dt = 0.01;
    let n = ((t1 - t0) / dt).ceil().max(2.0) as usize;
    let mut qs: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let t = t0 + (t1 - t0) * k as f64 / n as f64;
        let Some((p, _)) = path.sample(t) else {
            return 1.0;
        };
        let q = env.mallet_ik(&p, qs.last().map(Vec::as_slice));
        qs.push(q);
    }
    let h = (t1 - t0) / n as f64;
    let mut k: f64 = 1.0;
    for i in 1..qs.len() {
        for j in 0..vl.len() {
            let v = (qs[i][j] - qs[i - 1][j]) / h;
            k = k.max(v.abs() / (fraction * vl[j]));
            if i + 1 < qs.len() {
                let a = (qs[i + 1][j] - 2.0 * qs[i][j] + qs[i - 1][j]) / (h * h);
                k = k.max((a.abs() / (fraction * al[j])).sqrt());
            }
        }
    }
    k
}

/// Cruise speed of repositioning moves, m/s, and the time a move of `d` metres from `v0` takes.
/// (A rest-to-rest cubic over `d` in time T peaks at 1.5 d/T and accelerates at 6 d/T².)
const CRUISE: f64 = 2.0;
const ACCEL: f64 = 8.0;
fn move_time(d: f64, v0: f64) -> f64 {
    (1.5 * d / CRUISE)
        .max((6.0 * d / ACCEL).sqrt())
        .max(2.4 * v0 / ACCEL)
        .max(0.15)
}

/// Adds a segment from (p0, v0) at `t0` to (p1, v1), lasting at least `t`, stretched until the
/// joints can follow it within 85 % of their limits. Returns its end time.
#[allow(clippy::too_many_arguments)]
fn push_feasible(
    env: &HockeyEnv,
    path: &mut Path,
    t0: f64,
    t: f64,
    p0: V2,
    v0: V2,
    p1: V2,
    v1: V2,
) -> f64 {
    let mut t = t;
    for _ in 0..3 {
        let mut one = Path::default();
        one.push(t0, t0 + t, p0, v0, p1, v1);
        let k = time_scale(env, &one, t0, t0 + t, 0.85);
        if k <= 1.0 {
            break;
        }
        t *= k * 1.05;
    }
    path.push(t0, t0 + t, p0, v0, p1, v1);
    t0 + t
}

/// A move from the current reference to `to` at rest, starting now.
fn move_to(env: &HockeyEnv, to: V2) -> Path {
    let (p, v) = env.mallet_reference();
    let now = env.now();
    let mut path = Path::default();
    let t = move_time((to - p).norm(), v.norm());
    push_feasible(env, &mut path, now, t, p, v, to, V2::zeros());
    path
}

/// Commands the path's point one control period ahead.
fn follow(env: &mut HockeyEnv, path: &Path) {
    let t = env.now() + env.control_dt_s();
    if let Some((p, v)) = path.sample(t) {
        env.command_mallet(p, v);
    }
}

fn inside(env: &HockeyEnv, p: &V2, margin: f64) -> bool {
    let ([x_min, x_max], y_max) = env.workspace();
    p.x >= x_min + margin && p.x <= x_max - margin && p.y.abs() <= y_max - margin
}

/// Largest mallet acceleration and speed worth a feasibility check, m/s² and m/s: well above
/// what the arm reaches anywhere on the table (about 8 m/s² and 2 m/s), so nothing feasible is
/// ruled out.
const REACH_ACCEL: f64 = 25.0;
const REACH_SPEED: f64 = 3.0;

/// A cheap necessary test for a segment: its end accelerations and mid-point speed in reach.
fn within_reach(s: &Segment) -> bool {
    let h = (s.t1 - s.t0).max(1e-9);
    let dp = s.p1 - s.p0;
    let a0 = (dp * 6.0 - s.v0 * (4.0 * h) - s.v1 * (2.0 * h)) / (h * h);
    let a1 = (-dp * 6.0 + s.v0 * (2.0 * h) + s.v1 * (4.0 * h)) / (h * h);
    let (_, v_mid) = s.sample(0.5 * (s.t0 + s.t1));
    a0.norm() <= REACH_ACCEL && a1.norm() <= REACH_ACCEL && v_mid.norm() <= REACH_SPEED
}

/// Distance from `c` to the segment a–b.
fn segment_distance(a: &V2, b: &V2, c: &V2) -> f64 {
    let ab = b - a;
    let s = ((c - a).dot(&ab) / ab.norm_squared().max(1e-12)).clamp(0.0, 1.0);
    (a + ab * s - c).norm()
}

// ---------------------------------------------------------------- hit

#[derive(Clone, Copy, Debug, PartialEq)]
enum HitPhase {
    Approach,
    Strike,
}

struct Hit {
    speed: Input<f64>,
    path: Path,
    /// Where the puck was when the strike was planned, and when the strike ends.
    planned_at: V2,
    contact_t: f64,
    phase: HitPhase,
}

impl Hit {
    /// Plans a strike through the puck toward the opponent's goal (directly, or banked off a
    /// side rim when the direct line has no room behind the puck). None: no strike fits.
    fn plan(&mut self, env: &HockeyEnv, v_max: f64) -> Option<()> {
        let p = env.puck_position();
        let c = env.config();
        let (lx, ly) = (c.table_size[0] / 2.0, c.table_size[1] / 2.0);
        let bank = 2.0 * (ly - c.puck_radius);
        let r = env.contact_distance();
        let base = V2::new(c.robot_base[0], c.robot_base[1]);
        let reach = 1.36;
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
                    inside(env, &e, 0.0) && (e - base).norm() < reach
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

impl Leaf<HockeyEnv> for Hit {
    fn on_start(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        let Ok(v) = self.speed.get(cx.bb) else {
            return Status::Failure;
        };
        if self.plan(cx.ctx, v).is_none() {
            return Status::Failure;
        }
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        let env = &mut *cx.ctx;
        let now = env.now();
        let p = env.puck_position();
        let pv = env.puck_velocity();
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

// ---------------------------------------------------------------- defend

struct Defend {
    /// Catch line: the puck is met near this x (m), between `x_min` and `x_max`.
    x_catch: Input<f64>,
    path: Path,
    /// The predicted contact time of the catch being executed.
    contact: Option<f64>,
    /// The puck velocity and time the plan was made from.
    planned_from: (V2, f64),
    /// The puck path the plan was made for, in absolute time.
    expected: Vec<PuckState>,
}

/// Where and when the mallet meets the predicted puck, and how it moves then.
struct Catch {
    /// Contact time, s.
    t: f64,
    /// Mallet centre at contact and its velocity.
    at: V2,
    vel: V2,
}

/// The catch's timing: the mallet waits at rest on the puck's line, accelerates along it for
/// `accel_s` to the catching velocity, and is `LEAD` s into that velocity at the contact.
const LEAD: f64 = 0.03;
/// How long the catching velocity is held after the contact, s.
const HOLD: f64 = 0.03;
const SLACK: f64 = 0.0;
/// Speeds across the puck's line a swing may have at the contact, m/s, in order of preference.
const SLIDES: [f64; 5] = [0.0, 0.3, -0.3, 0.6, -0.6];
/// How long the mallet brakes from the catching velocity after the contact (at 8 m/s²), s.
fn brake_s(vel: &V2) -> f64 {
    (vel.norm() / 8.0).max(0.025)
}
fn accel_s(vel: &V2) -> f64 {
    (vel.norm() / 8.0).max(0.04)
}
fn wait_point(c: &Catch) -> V2 {
    c.at - c.vel * (LEAD + accel_s(&c.vel) / 2.0)
}

impl Defend {
    /// Picks the first predicted puck state, from the catch line back toward the own goal,
    /// where the mallet can be waiting on the puck's line in time, everything inside the
    /// workspace.
    fn choose(&self, env: &HockeyEnv, x_catch: f64) -> (Vec<PuckState>, Option<(Catch, Path)>) {
        let now = env.now();
        let p = env.puck_position();
        let v = env.puck_velocity();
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
            .filter(|s| s.p.x <= x_catch && s.p.x >= -0.8)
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
            if now + need + SLACK <= t_go && clear_of_puck(&quick) {
                if let Some(plan) = Self::plan(env, &c).filter(|p| clear_of_puck(p)) {
                    return (path, Some((c, plan)));
                }
            }
            // No time to wait on the line: swing onto it. The contact is frictionless, so only
            // the mallet's speed along the puck's line must match; it may also slide across the
            // line, which lets it come in from the side.
            let t_in = c.t - LEAD - now;
            if t_in <= 0.1 {
                continue;
            }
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
                let c = Catch { vel: u, ..c };
                return (path, Some((c, plan)));
            }
        }
        (path, None)
    }

    /// True if the observed puck velocity at `now` is not the one the plan expected.
    fn departed(&self, now: f64, v: &V2) -> bool {
        let i = self.expected.partition_point(|s| s.t < now);
        self.expected
            .get(i)
            .or(self.expected.last())
            .is_some_and(|s| (s.v - v).norm() > 0.15)
    }

    /// The mallet path of a catch, if the mallet can be waiting in time.
    fn plan(env: &HockeyEnv, c: &Catch) -> Option<Path> {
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

impl Leaf<HockeyEnv> for Defend {
    fn on_start(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        self.contact = None;
        self.path = Path::default();
        self.planned_from = (V2::zeros(), f64::NEG_INFINITY);
        self.expected.clear();
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        let Ok(x_catch) = self.x_catch.get(cx.bb) else {
            return Status::Failure;
        };
        let env = &mut *cx.ctx;
        let now = env.now();
        let p = env.puck_position();
        let v = env.puck_velocity();
        if v.norm() < 0.1 && p.x < 0.0 {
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
        let changed = (v - self.planned_from.0).norm() > 0.03 || now - self.planned_from.1 > 0.1;
        if !committed && changed {
            self.planned_from = (v, now);
            let (predicted, choice) = self.choose(env, x_catch);
            self.expected = predicted
                .into_iter()
                .map(|s| PuckState { t: now + s.t, ..s })
                .collect();
            match choice {
                Some((c, path)) => {
                    self.path = path;
                    self.contact = Some(c.t);
                }
                None if self.path.segments.is_empty() || now > self.path.end() || off_course => {
                    // Nothing catchable: stand where the puck will cross the goal mouth.
                    let cross = self
                        .expected
                        .iter()
                        .find(|s| s.p.x <= -0.85 && s.v.x < 0.0)
                        .map_or(p.y, |s| s.p.y);
                    let y = cross.clamp(-0.12, 0.12);
                    self.path = move_to(env, V2::new(-0.85, y));
                    self.contact = None;
                }
                None => {}
            }
        }
        follow(env, &self.path);
        Status::Running
    }
}

// ---------------------------------------------------------------- ready

struct Ready {
    path: Path,
}

impl Leaf<HockeyEnv> for Ready {
    fn on_start(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        let home = cx.ctx.home();
        self.path = move_to(cx.ctx, home);
        self.on_running(cx)
    }

    fn on_running(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        let env = &mut *cx.ctx;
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

// ---------------------------------------------------------------- conditions

struct InOwnHalf;
impl Leaf<HockeyEnv> for InOwnHalf {
    fn on_running(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        Status::from_bool(cx.ctx.puck_in_play() && cx.ctx.puck_position().x < 0.0)
    }
}

struct Approaching(Input<f64>);
impl Leaf<HockeyEnv> for Approaching {
    fn on_running(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        let s = self.0.get(cx.bb).unwrap_or(f64::INFINITY);
        Status::from_bool(cx.ctx.puck_in_play() && cx.ctx.puck_velocity().x < -s)
    }
}

struct Slow(Input<f64>);
impl Leaf<HockeyEnv> for Slow {
    fn on_running(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        let s = self.0.get(cx.bb).unwrap_or(0.0);
        Status::from_bool(cx.ctx.puck_in_play() && cx.ctx.puck_velocity().norm() < s)
    }
}

/// Registers the air-hockey leaves.
pub fn register_hockey(r: &mut Registry<HockeyEnv>) -> Result<(), RegistryError> {
    r.register(
        KindSpec::action("hit", "strikes the puck into the opponent's goal, banking off a side rim if the direct line has no room")
            .input_or::<f64>("speed", 1.2, "largest mallet speed at contact, m/s"),
        Arc::new(|a| {
            Ok(Box::new(Hit {
                speed: a.input("speed")?,
                path: Path::default(),
                planned_at: V2::zeros(),
                contact_t: 0.0,
                phase: HitPhase::Approach,
            }))
        }),
    )?;
    r.register(
        KindSpec::action(
            "defend",
            "meets the incoming puck on its predicted path and moves with it to take its speed out",
        )
        .input_or::<f64>("x_catch", -0.3, "the puck is met at or behind this x, m"),
        Arc::new(|a| {
            Ok(Box::new(Defend {
                expected: Vec::new(),
                x_catch: a.input("x_catch")?,
                path: Path::default(),
                contact: None,
                planned_from: (V2::zeros(), f64::NEG_INFINITY),
            }))
        }),
    )?;
    r.register(
        KindSpec::action(
            "ready",
            "returns the mallet to its home point and waits there",
        ),
        Arc::new(|_| {
            Ok(Box::new(Ready {
                path: Path::default(),
            }))
        }),
    )?;
    r.register(
        KindSpec::condition(
            "puck_in_own_half",
            "succeeds while a puck in play is in the robot's half",
        ),
        Arc::new(|_| Ok(Box::new(InOwnHalf))),
    )?;
    r.register(
        KindSpec::condition(
            "puck_approaching",
            "succeeds while the puck moves toward the robot's goal faster than `speed`",
        )
        .input_or::<f64>("speed", 0.1, "m/s"),
        Arc::new(|a| Ok(Box::new(Approaching(a.input("speed")?)))),
    )?;
    r.register(
        KindSpec::condition(
            "puck_slow",
            "succeeds while the puck is slower than `speed`",
        )
        .input_or::<f64>("speed", 0.3, "m/s"),
        Arc::new(|a| Ok(Box::new(Slow(a.input("speed")?)))),
    )?;
    super::policy::register(r, false)?;
    Ok(())
}

/// A registry with the built-in nodes and every air-hockey leaf.
pub fn hockey_registry() -> Registry<HockeyEnv> {
    let mut r = Registry::new();
    register_hockey(&mut r).expect("hockey leaves have distinct names");
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_meets_its_ends() {
        let s = Segment {
            t0: 1.0,
            t1: 1.5,
            p0: V2::new(0.0, 0.0),
            v0: V2::new(1.0, 0.0),
            p1: V2::new(0.3, 0.2),
            v1: V2::new(0.0, -1.0),
        };
        let (p, v) = s.sample(1.0);
        assert!((p - s.p0).norm() < 1e-12 && (v - s.v0).norm() < 1e-12);
        let (p, v) = s.sample(1.5);
        assert!((p - s.p1).norm() < 1e-12 && (v - s.v1).norm() < 1e-12);
    }
}
