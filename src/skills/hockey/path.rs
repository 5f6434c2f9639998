//! Mallet paths on the table: cubic Hermite segments in time, their feasibility under the
//! arm's reach, moves from the last commanded reference, and following a path one control
//! period ahead through the scene's IK.

use crate::task::HockeyView;

use super::V2;

/// A cubic Hermite segment of the mallet path between two times.
#[derive(Clone, Copy, Debug)]
pub(super) struct Segment {
    pub(super) t0: f64,
    pub(super) t1: f64,
    pub(super) p0: V2,
    pub(super) v0: V2,
    pub(super) p1: V2,
    pub(super) v1: V2,
}

impl Segment {
    pub(super) fn sample(&self, t: f64) -> (V2, V2) {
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
pub(super) struct Path {
    pub(super) segments: Vec<Segment>,
}

impl Path {
    pub(super) fn sample(&self, t: f64) -> Option<(V2, V2)> {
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

    pub(super) fn end(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.t1)
    }

    pub(super) fn push(&mut self, t0: f64, t1: f64, p0: V2, v0: V2, p1: V2, v1: V2) {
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
pub(super) fn time_scale(
    env: &impl HockeyView,
    path: &Path,
    t0: f64,
    t1: f64,
    fraction: f64,
) -> f64 {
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
pub(super) const CRUISE: f64 = 2.0;
pub(super) const ACCEL: f64 = 8.0;
pub(super) fn move_time(d: f64, v0: f64) -> f64 {
    (1.5 * d / CRUISE)
        .max((6.0 * d / ACCEL).sqrt())
        .max(2.4 * v0 / ACCEL)
        .max(0.15)
}

/// Adds a segment from (p0, v0) at `t0` to (p1, v1), lasting at least `t`, stretched until the
/// joints can follow it within 85 % of their limits. Returns its end time.
#[allow(clippy::too_many_arguments)]
pub(super) fn push_feasible(
    env: &impl HockeyView,
    path: &mut Path,
    t0: f64,
    t: f64,
    p0: V2,
    v0: V2,
    p1: V2,
    v1: V2,
) -> f64 {
    let mut t = t;
    for i in 0..3 {
        let mut one = Path::default();
        one.push(t0, t0 + t, p0, v0, p1, v1);
        let k = time_scale(env, &one, t0, t0 + t, 0.85);
        // A stretch by k scales a smooth path's joint speeds and accelerations to within the
        // limits; still twice over them, they are jumps between IK answers (a path past the
        // reach), which no stretch removes: leave it to the limiter.
        if k <= 1.0 || (i > 0 && k > 2.0) {
            break;
        }
        t *= k * 1.05;
    }
    path.push(t0, t0 + t, p0, v0, p1, v1);
    t0 + t
}

/// A move from the current reference to `to` at rest, starting now.
pub(super) fn move_to(env: &impl HockeyView, to: V2) -> Path {
    let (p, v) = env.mallet_reference();
    let now = env.now();
    let mut path = Path::default();
    let t = move_time((to - p).norm(), v.norm());
    let mut direct = Path::default();
    direct.push(now, now + t, p, v, to, V2::zeros());
    let on_table = |q: &V2| inside(env, q, 0.0) && env.reaches(q);
    if (0..=20).all(|k| {
        direct
            .sample(now + t * k as f64 / 20.0)
            .is_some_and(|(q, _)| on_table(&q))
    }) {
        push_feasible(env, &mut path, now, t, p, v, to, V2::zeros());
        return path;
    }
    // From a reference left moving fast or at full stretch (a learned leaf's last command)
    // the direct cubic bulges off the table or out of reach, where no time stretch makes it
    // feasible: brake along the motion first (constant deceleration at ACCEL, the stop kept
    // on the table and in reach), then go at rest, a straight line however long it takes.
    let tb = (v.norm() / ACCEL).max(0.05);
    let ([x_min, x_max], y_max) = env.workspace();
    let stop = p + v * (0.5 * tb);
    let stop = V2::new(stop.x.clamp(x_min, x_max), stop.y.clamp(-y_max, y_max));
    let (stop, _) = env.mallet_reach(&stop);
    path.push(now, now + tb, p, v, stop, V2::zeros());
    let t = move_time((to - stop).norm(), 0.0);
    push_feasible(
        env,
        &mut path,
        now + tb,
        t,
        stop,
        V2::zeros(),
        to,
        V2::zeros(),
    );
    path
}

/// How near a repositioning move may close on the puck, m beyond contact.
pub(super) const CLEAR_M: f64 = 0.01;

/// Whether the mallet following `path` from now keeps clear of the puck as the puck model
/// predicts it: it never closes on the puck nearer than contact plus `margin` (moving apart,
/// as from a puck just struck, it may be nearer).
pub(super) fn clears_puck(env: &impl HockeyView, path: &Path, margin: f64) -> bool {
    if !env.puck_in_play() {
        return true;
    }
    let now = env.now();
    let (p, v) = (env.puck_position(), env.puck_velocity());
    let horizon = (path.end() - now).max(0.0) + 0.02;
    let near = env.contact_distance() + margin;
    env.puck_model()
        .predict(p, v, 0.02, horizon)
        .iter()
        .all(|s| match path.sample(now + s.t) {
            Some((m, mv)) => {
                let d = m - s.p;
                d.norm() >= near || d.dot(&(mv - s.v)) >= 0.0
            }
            None => true,
        })
}

/// A move to `to` at rest that keeps clear of the puck ([`clears_puck`]): the direct move, or
/// through a point beside the puck on either side of the line, the shorter first. None: none
/// clears now (a puck sliding across the way); the caller waits and asks again.
pub(super) fn move_clear(env: &impl HockeyView, to: V2) -> Option<Path> {
    let direct = move_to(env, to);
    if clears_puck(env, &direct, CLEAR_M) {
        return Some(direct);
    }
    let (from, from_v) = env.mallet_reference();
    let q = env.puck_position();
    let line = to - from;
    let n = V2::new(-line.y, line.x) / line.norm().max(1e-9);
    let side = env.contact_distance() + 0.06;
    let mut vias: Vec<V2> = [1.0, -1.0]
        .iter()
        .map(|s| q + n * (s * side))
        .filter(|v| inside(env, v, 0.0) && env.reaches(v))
        .collect();
    vias.sort_by(|a, b| {
        let l = |v: &V2| (v - from).norm() + (to - v).norm();
        l(a).total_cmp(&l(b))
    });
    let now = env.now();
    vias.into_iter().find_map(|via| {
        let mut path = Path::default();
        let t = move_time((via - from).norm(), from_v.norm());
        let t1 = push_feasible(env, &mut path, now, t, from, from_v, via, V2::zeros());
        let t = move_time((to - via).norm(), 0.0);
        push_feasible(env, &mut path, t1, t, via, V2::zeros(), to, V2::zeros());
        clears_puck(env, &path, CLEAR_M).then_some(path)
    })
}

/// The mallet brought to rest where it is going (a stop at `ACCEL` along its motion).
pub(super) fn hold(env: &impl HockeyView) -> Path {
    let (p, v) = env.mallet_reference();
    let ([x_min, x_max], y_max) = env.workspace();
    let stop = p + v * (v.norm() / (2.0 * ACCEL));
    let stop = V2::new(stop.x.clamp(x_min, x_max), stop.y.clamp(-y_max, y_max));
    move_to(env, stop)
}

/// Commands the path's point one control period ahead.
pub(super) fn follow(env: &mut impl HockeyView, path: &Path) {
    let t = env.now() + env.control_dt_s();
    if let Some((p, v)) = path.sample(t) {
        env.command_mallet(p, v);
    }
}

/// The shortest a rejoin takes to reach the path it returns to, s: three control periods at
/// 50 Hz.
pub(super) const REJOIN_S: f64 = 0.06;

/// `path` entered from (p, v) at `now`: a cubic onto the path's state some time later, then the
/// path. The cubic is as long as it must be to start at no more than `ACCEL` relative to the
/// path (at least `REJOIN_S`), so a rejoin from far off is a move the arm can follow, not a
/// jump. From a point of the path itself it is the path again (to within a segment boundary).
pub(super) fn rejoin(path: &Path, now: f64, p: V2, v: V2) -> Path {
    let Some((q, u)) = path.sample(now) else {
        return path.clone();
    };
    // A Hermite cubic that removes the offsets (e_p, e_v) in time T starts at
    // (6 e_p + 4 e_v T) / T², so T solves ACCEL T² − 4 |e_v| T − 6 |e_p| = 0.
    let (ep, ev) = ((p - q).norm(), (v - u).norm());
    let tau =
        ((4.0 * ev + (16.0 * ev * ev + 24.0 * ACCEL * ep).sqrt()) / (2.0 * ACCEL)).max(REJOIN_S);
    let t1 = now + tau;
    let Some((p1, v1)) = path.sample(t1) else {
        return path.clone();
    };
    let mut out = Path::default();
    out.push(now, t1, p, v, p1, v1);
    for s in path.segments.iter().filter(|s| s.t1 > t1) {
        let (q0, u0) = s.sample(s.t0.max(t1));
        out.push(s.t0.max(t1), s.t1, q0, u0, s.p1, s.v1);
    }
    out
}

pub(super) fn inside(env: &impl HockeyView, p: &V2, margin: f64) -> bool {
    let ([x_min, x_max], y_max) = env.workspace();
    p.x >= x_min + margin && p.x <= x_max - margin && p.y.abs() <= y_max - margin
}

/// Largest mallet acceleration and speed worth a feasibility check, m/s² and m/s: well above
/// what the arm reaches anywhere on the table (about 8 m/s² and 2 m/s), so nothing feasible is
/// ruled out.
pub(super) const REACH_ACCEL: f64 = 25.0;
pub(super) const REACH_SPEED: f64 = 3.0;

/// A cheap necessary test for a segment: its end accelerations and mid-point speed in reach.
pub(super) fn within_reach(s: &Segment) -> bool {
    let h = (s.t1 - s.t0).max(1e-9);
    let dp = s.p1 - s.p0;
    let a0 = (dp * 6.0 - s.v0 * (4.0 * h) - s.v1 * (2.0 * h)) / (h * h);
    let a1 = (-dp * 6.0 + s.v0 * (2.0 * h) + s.v1 * (4.0 * h)) / (h * h);
    let (_, v_mid) = s.sample(0.5 * (s.t0 + s.t1));
    a0.norm() <= REACH_ACCEL && a1.norm() <= REACH_ACCEL && v_mid.norm() <= REACH_SPEED
}

/// Distance from `c` to the segment a–b.
pub(super) fn segment_distance(a: &V2, b: &V2, c: &V2) -> f64 {
    let ab = b - a;
    let s = ((c - a).dot(&ab) / ab.norm_squared().max(1e-12)).clamp(0.0, 1.0);
    (a + ab * s - c).norm()
}
