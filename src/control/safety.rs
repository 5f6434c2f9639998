//! The safety filter of the joint control chain, below every leaf: it keeps the reference the
//! PD tracks inside the joint position bounds and one frame (the air-hockey mallet) inside a
//! planar box — for an arm moving in space also inside a height band, with chosen frames (the
//! elbow, the wrist) above a least height — by construction rather than by tuning.
//!
//! The invariant is that the reference is *viable*: braking every joint at once, each at its
//! acceleration bound, the frame stays inside the box and every joint inside its bounds until
//! the arm stands still. The arm starts viable (at rest inside). Each physics step the
//! limiter's candidate is taken if it is viable; else the reference brakes instead. A braking
//! step's state is viable because its own braking path is the rest of the path just checked
//! (constant deceleration per joint is time-consistent, and the reference integrates it exactly).
//! So the reference never leaves the box; the measured frame stays within the PD's tracking error
//! of it, which the margin covers. `docs/safety.md` states the argument with its numbers.

use nalgebra::Isometry3;

use crate::robot::{Frame, JointKind, Model};

/// Where the frame may be, in the world's x–y plane, and how finely a braking path is checked.
#[derive(Clone, Debug)]
pub struct SafetyBox {
    /// The frame kept inside.
    pub frame: Frame,
    /// Lower x and y corner of the allowed region, m (−∞ for no bound).
    pub lo: [f64; 2],
    /// Upper corner, m (+∞ for no bound).
    pub hi: [f64; 2],
    /// How far inside the region the reference stays: the tracking error it allows, m.
    pub margin_m: f64,
    /// For an arm moving in space: the frame's height band and frames kept above a height.
    pub height: Option<SafetyHeight>,
}

/// The heights an arm moving in space keeps (the 7-DoF air-hockey arm's constraints).
#[derive(Clone, Debug)]
pub struct SafetyHeight {
    /// The frame's world z stays in [band[0], band[1]] (less the margin), m.
    pub band: [f64; 2],
    /// Frames whose world z stays above `link_min` (plus the margin).
    pub links: Vec<Frame>,
    /// Their least height, m.
    pub link_min: f64,
}

/// The filter: the box shrunk by its margin, and each joint's reach (a bound on how fast the
/// frame moves per unit of that joint's motion).
#[derive(Clone, Debug)]
pub struct SafetyFilter {
    base: Isometry3<f64>,
    frame: Frame,
    lo: [f64; 2],
    hi: [f64; 2],
    reach: Vec<f64>,
    /// The height band (shrunk by the margin) and the frames kept above `link_min` (raised by it).
    height: Option<SafetyHeight>,
    /// Each joint's braking deceleration and position bounds (the limiter's).
    pub(crate) acc: Vec<f64>,
    pub(crate) lower: Vec<f64>,
    pub(crate) upper: Vec<f64>,
    /// Physics steps in which the filter braked instead of taking the candidate.
    pub(crate) interventions: u64,
}

/// Spacing of the checked points along a braking path, bounded by this Cartesian distance, m.
const RESOLUTION_M: f64 = 0.001;
/// At most this many points a path: a longer path is checked with a coarser, still rigorous
/// allowance.
const MAX_SAMPLES: usize = 200;

impl SafetyFilter {
    /// A filter keeping `b.frame` of `model` (base pose `base`) inside `b`'s box less its margin.
    pub fn new(model: &Model, base: Isometry3<f64>, b: &SafetyBox) -> SafetyFilter {
        // |∂p/∂q_i| ≤ the summed lengths from joint i out to the frame (triangle inequality).
        let mut reach = vec![0.0; model.dof()];
        let mut out = b.frame.offset.translation.vector.norm();
        let mut at = b.frame.body;
        while let Some(i) = at {
            reach[i] = match model.bodies[i].kind {
                JointKind::Revolute => out,
                JointKind::Prismatic => 1.0,
            };
            out += model.bodies[i].origin.translation.vector.norm();
            at = model.bodies[i].parent;
        }
        SafetyFilter {
            base,
            frame: b.frame.clone(),
            lo: [b.lo[0] + b.margin_m, b.lo[1] + b.margin_m],
            hi: [b.hi[0] - b.margin_m, b.hi[1] - b.margin_m],
            reach,
            height: b.height.clone().map(|h| SafetyHeight {
                band: [h.band[0] + b.margin_m, h.band[1] - b.margin_m],
                link_min: h.link_min + b.margin_m,
                ..h
            }),
            acc: vec![f64::INFINITY; model.dof()],
            lower: vec![f64::NEG_INFINITY; model.dof()],
            upper: vec![f64::INFINITY; model.dof()],
            interventions: 0,
        }
    }

    /// How far inside the shrunk box the arm at joint positions `q` is (and inside the height
    /// band, and its link frames above their height): the least distance to a side, m (negative
    /// outside).
    fn room(&self, model: &Model, q: &[f64]) -> f64 {
        let poses = model.forward(&self.base, q);
        let p = model.frame_pose(&poses, &self.frame).translation.vector;
        let mut room = (0..2)
            .map(|k| (p[k] - self.lo[k]).min(self.hi[k] - p[k]))
            .fold(f64::INFINITY, f64::min);
        if let Some(h) = &self.height {
            room = room.min(p.z - h.band[0]).min(h.band[1] - p.z);
            // A link frame is nearer the base than the mallet along the chain, so it moves no
            // faster than the mallet's bound: the same allowance covers it.
            for f in &h.links {
                room = room.min(model.frame_pose(&poses, f).translation.vector.z - h.link_min);
            }
        }
        room
    }

    /// Whether braking from (q, v), each joint at its deceleration bound, keeps the frame in the
    /// box and every joint inside its bounds until the arm stands still.
    pub fn viable(&self, model: &Model, q: &[f64], v: &[f64]) -> bool {
        let (lower, upper) = (&self.lower, &self.upper);
        let n = q.len();
        let (decel, stop) = self.braking(v);
        let t_end = stop.iter().copied().fold(0.0, f64::max);
        for i in 0..n {
            let end = q[i] + 0.5 * v[i] * stop[i];
            if q[i] < lower[i] || q[i] > upper[i] || end < lower[i] || end > upper[i] {
                return false;
            }
        }
        // The frame moves no faster than L = Σ reach_i |v_i| (speeds only fall while braking),
        // so every point of the path lies within L·t_end of the start, and within L·h/2 of the
        // nearer of two points checked h apart.
        let speed: f64 = (0..n).map(|i| self.reach[i] * v[i].abs()).sum();
        let length = speed * t_end;
        let room = self.room(model, q);
        if room < 0.0 {
            return false;
        }
        if room >= length {
            return true;
        }
        let samples = ((length / (2.0 * RESOLUTION_M)).ceil() as usize).clamp(1, MAX_SAMPLES);
        let h = t_end / samples as f64;
        let slack = 0.5 * speed * h;
        let mut qk = vec![0.0; n];
        for k in 0..=samples {
            let t = k as f64 * h;
            for i in 0..n {
                let s = t.min(stop[i]);
                qk[i] = q[i] + v[i] * s - 0.5 * v[i].signum() * decel[i] * s * s;
            }
            if self.room(model, &qk) < slack {
                return false;
            }
        }
        true
    }

    /// Each joint's deceleration and time to rest braking from velocities `v`. A planar arm
    /// brakes every joint at its bound, each stopping when it can. An arm in space brakes them
    /// together, all stopping at once (each at the share of its bound that takes): the joints
    /// then retrace the line they were moving along, to first order the surface the IK holds
    /// the mallet on, so the brake leaves the mallet's height by the path's curvature only
    /// (joints braking alone turn the path off it at once). Either way a braking step's state
    /// brakes along the rest of the same path (uniform deceleration is time-consistent).
    fn braking(&self, v: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let acc = &self.acc;
        let n = v.len();
        if self.height.is_none() {
            let stop = (0..n).map(|i| v[i].abs() / acc[i]).collect();
            return (acc.clone(), stop);
        }
        let t = (0..n).map(|i| v[i].abs() / acc[i]).fold(0.0, f64::max);
        if t == 0.0 {
            return (vec![0.0; n], vec![0.0; n]);
        }
        let decel = (0..n).map(|i| v[i].abs() / t).collect();
        let stop = (0..n).map(|i| if v[i] == 0.0 { 0.0 } else { t }).collect();
        (decel, stop)
    }

    /// Advances (q, v) one step `dt` braking every joint as [`SafetyFilter::viable`] assumes,
    /// writing the acceleration to `a`; a joint that stops within the step is put exactly at its
    /// stop.
    pub fn brake(&self, q: &mut [f64], v: &mut [f64], a: &mut [f64], dt: f64) {
        let (decel, stops) = self.braking(v);
        for i in 0..q.len() {
            let stop = stops[i];
            if stop <= dt {
                q[i] += 0.5 * v[i] * stop;
                a[i] = -v[i] / dt;
                v[i] = 0.0;
            } else {
                a[i] = -v[i].signum() * decel[i];
                let vn = v[i] + a[i] * dt;
                q[i] += 0.5 * (v[i] + vn) * dt;
                v[i] = vn;
            }
        }
    }

    /// Physics steps in which the filter braked.
    pub fn interventions(&self) -> u64 {
        self.interventions
    }
}
