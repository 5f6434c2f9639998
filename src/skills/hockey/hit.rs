//! `hit`: approach behind the puck on the line to the goal (or a bank off a side rim), then
//! strike through it. A moving puck is met where the puck model predicts it at the contact,
//! and struck along the normal that sends it to the aim with its own velocity added.

use super::HockeyContext;
use crate::bt::{Input, Leaf, LeafContext, Status};
use crate::task::{HockeyView, PuckState};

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
    /// The puck's path predicted when the strike was planned (one state: at rest), from
    /// `planned_t`; and when the strike meets it.
    pub(super) track: Vec<PuckState>,
    pub(super) planned_t: f64,
    pub(super) contact_t: f64,
    pub(super) phase: HitPhase,
}

/// A puck slower than this is struck where it is, m/s: a resting puck's estimate under a
/// noisy camera moves a little.
const AT_REST_M_S: f64 = 0.02;
/// How far ahead a moving puck's path is predicted, s: beyond any approach to a strike.
const TRACK_S: f64 = 4.0;
/// Its step, s: fine enough that a rim bounce lands within a millimetre or two.
const TRACK_STEP_S: f64 = 0.005;
/// Plans made, at most, to meet a moving puck (each aimed where the last one met it).
const MEET_ITERATIONS: usize = 8;
/// The plan meets the puck when the puck's predicted centre at the contact is this near the
/// point planned for, m.
const MEET_M: f64 = 0.002;

/// The puck's state `t` s after `track[0]` (linear between its states; held after the last).
fn track_at(track: &[PuckState], t: f64) -> (V2, V2) {
    let Some(first) = track.first() else {
        return (V2::zeros(), V2::zeros());
    };
    if track.len() == 1 || t <= 0.0 {
        return (first.p, first.v);
    }
    let dt = track[1].t - first.t;
    let k = (t / dt).floor() as usize;
    if k + 1 >= track.len() {
        let last = &track[track.len() - 1];
        return (last.p, last.v);
    }
    let s = t / dt - k as f64;
    let (a, b) = (&track[k], &track[k + 1]);
    (a.p + (b.p - a.p) * s, a.v + (b.v - a.v) * s)
}

/// The strike direction (the contact normal, the mallet moving along it at `v`) that sends a
/// puck moving at `w` along `d`: the puck keeps its velocity across the normal and leaves a
/// much heavier mallet along it at (1 + e) times their closing speed.
fn strike_normal(d: V2, w: V2, v: f64, e: f64) -> V2 {
    let mut n = d;
    for _ in 0..4 {
        let out = w + n * ((1.0 + e) * (v - w.dot(&n)));
        let turn = d.y.atan2(d.x) - out.y.atan2(out.x);
        let (s, c) = turn.sin_cos();
        n = V2::new(c * n.x - s * n.y, s * n.x + c * n.y);
    }
    n
}

impl Hit {
    /// Plans a strike through the puck toward the opponent's goal (directly, or banked off a
    /// side rim when the direct line has no room behind the puck). A moving puck: planned at
    /// where the puck is predicted at the last plan's contact, until the two agree. None: no
    /// strike fits.
    pub(super) fn plan(&mut self, env: &impl HockeyView, v_max: f64) -> Option<()> {
        let (p0, w0) = (env.puck_position(), env.puck_velocity());
        let now = env.now();
        let c = env.config();
        let e = c.mallet_restitution;
        let moving = w0.norm() >= AT_REST_M_S;
        let track = if moving {
            env.puck_model().predict(p0, w0, TRACK_STEP_S, TRACK_S)
        } else {
            vec![PuckState {
                t: 0.0,
                p: p0,
                v: V2::zeros(),
            }]
        };
        let (lx, ly) = (c.table_size[0] / 2.0, c.table_size[1] / 2.0);
        // The aim that banks a puck off a side rim to the goal's centre: the rim returns
        // `rim_restitution` of the normal speed, so the path after it is flatter than the
        // mirror image, whose aim would be 2 (ly - r).
        let e_rim = c.rim_restitution.max(0.05);
        let bank = (ly - c.puck_radius) * (1.0 + e_rim) / e_rim;
        for aim in [V2::new(lx, 0.0), V2::new(lx, bank), V2::new(lx, -bank)] {
            let (mut p, mut w, mut v) = (p0, w0, v_max);
            for _ in 0..MEET_ITERATIONS {
                let d = (aim - p).normalize();
                let u = if moving { strike_normal(d, w, v, e) } else { d };
                let Some(s) = plan_strike(env, p, u, v_max, &HIT_STROKE) else {
                    break;
                };
                let (q, wq) = track_at(&track, s.contact_t - now);
                if (q - p).norm() < MEET_M {
                    self.path = s.path;
                    self.track = track;
                    self.planned_t = now;
                    self.contact_t = s.contact_t;
                    self.phase = HitPhase::Approach;
                    return Some(());
                }
                (p, w, v) = (q, wq, s.speed);
            }
        }
        None
    }

    /// Where the plan expects the puck at `t`, m.
    fn expected(&self, t: f64) -> V2 {
        track_at(&self.track, t - self.planned_t).0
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
/// off the line). None: no start behind the puck, way round it to the start, or stop after it
/// fits the workspace.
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
        let Some(via) = approach_via(env, ref_p, s0, p, u, r) else {
            continue;
        };
        let mut path = Path::default();
        let t_a = match via {
            Some(via) => {
                let t = move_time((via - ref_p).norm(), ref_v.norm());
                let t1 = push_feasible(env, &mut path, now, t, ref_p, ref_v, via, V2::zeros());
                let t = move_time((s0 - via).norm(), 0.0);
                push_feasible(env, &mut path, t1, t, via, V2::zeros(), s0, V2::zeros())
            }
            None => {
                let t = move_time((s0 - ref_p).norm(), ref_v.norm());
                push_feasible(env, &mut path, now, t, ref_p, ref_v, s0, V2::zeros())
            }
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

/// How near the straight move to a strike's start may pass the puck before it goes round, m
/// beyond contact; and how near a leg round it may pass.
const BRUSH_M: f64 = 0.03;
const ROUND_M: f64 = 0.02;

/// The way from `from` to a strike's start `s0` behind the puck at `p` (struck along `u`, in
/// contact at centre distance `r`): Some(None) straight, if that keeps clear of the puck; else
/// Some(point) to pass through on the way, the shortest of behind the start or beside the puck
/// on either side whose legs both keep clear and which lies in the workspace and in reach.
/// None: no way fits (in a corner, the puck between the mallet and the start with no room
/// round it), and an approach through the puck would strike it before the strike.
fn approach_via(
    env: &impl HockeyView,
    from: V2,
    s0: V2,
    p: V2,
    u: V2,
    r: f64,
) -> Option<Option<V2>> {
    // A mallet already beside the puck (it has just caught it) may leave it: a leg from there
    // need only never come nearer than it starts.
    let start = (from - p).norm();
    if segment_distance(&from, &s0, &p) >= (r + BRUSH_M).min(start) {
        return Some(None);
    }
    let n = V2::new(-u.y, u.x);
    let side = r + ROUND_M + 0.04;
    let candidates = [
        s0 - u * 0.12,
        p + n * side,
        p - n * side,
        p + n * side - u * (s0 - p).norm(),
        p - n * side - u * (s0 - p).norm(),
    ];
    candidates
        .into_iter()
        .filter(|v| {
            inside(env, v, 0.0)
                && env.reaches(v)
                && segment_distance(&from, v, &p) >= (r + ROUND_M).min(start)
                && segment_distance(v, &s0, &p) >= r + ROUND_M
        })
        .map(|v| ((v - from).norm() + (s0 - v).norm(), v))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, v)| Some(v))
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
            } else if (p - self.expected(now)).norm() > 0.005 {
                // The puck left the path planned for before the strike: aim again from where
                // it is.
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
