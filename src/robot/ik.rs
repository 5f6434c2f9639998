//! Inverse kinematics of a frame's position (some of its x, y, z) on the model: Gauss–Newton
//! steps with the pseudo-inverse of the selected Jacobian rows, the redundancy spent pulling
//! the joints toward a rest posture. Iterated to its fixed point, the solution is a smooth
//! function of the target, so finite differences of it give joint velocities consistent with it.

use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

use super::{Frame, Model};

/// A position IK problem: which frame, which world axes, the rest posture and joint bounds.
#[derive(Clone, Debug)]
pub struct PositionIk {
    /// The frame placed.
    pub frame: Frame,
    /// World axes of its position that are set (0 x, 1 y, 2 z).
    pub axes: Vec<usize>,
    /// The posture the redundancy pulls toward.
    pub rest: Vec<f64>,
    /// Joint bounds the solution is kept within.
    pub lower: Vec<f64>,
    /// Upper joint bounds.
    pub upper: Vec<f64>,
}

/// The IK answer: joints and how far the frame stays from the target (m).
#[derive(Clone, Debug)]
pub struct IkSolution {
    /// Joint positions.
    pub q: Vec<f64>,
    /// Distance left on the selected axes, m.
    pub residual: f64,
}

/// Distance left within which a target counts as reached, m: beyond it full steps are taken
/// not to have converged, and a target as out of reach.
pub const REACHED_M: f64 = 1e-4;

/// Gauss–Newton steps at most per descent.
const MAX_STEPS: usize = 60;

impl PositionIk {
    /// Solves from `seed` for the frame at `target` (only the selected axes count): full
    /// Gauss–Newton steps, which converge from a seed near the answer (the last command). From
    /// a seed far from it (a posture a learned leaf left, folded against the bounds) they can
    /// cycle short of a reachable target; then it descends again with halved steps, from the
    /// seed and from the rest posture, and keeps an answer at most half as far (an unreachable
    /// target keeps the full steps' nearest point).
    pub fn solve(
        &self,
        model: &Model,
        base: &Isometry3<f64>,
        target: &Vector3<f64>,
        seed: &[f64],
    ) -> IkSolution {
        let mut best = self.descend(model, base, target, seed, false);
        if best.residual <= REACHED_M {
            return best;
        }
        for from in [seed, &self.rest] {
            let mut s = self.descend(model, base, target, from, true);
            // Full steps from there take it to the posture the redundancy's pull settles on,
            // the one the next solve (seeded with it) converges to: the solutions along a
            // path stay continuous.
            let polished = self.descend(model, base, target, &s.q, false);
            if polished.residual <= s.residual.max(REACHED_M) {
                s = polished;
            }
            if s.residual < 0.5 * best.residual {
                best = s;
            }
            if best.residual <= REACHED_M {
                break;
            }
        }
        best
    }

    /// Up to [`MAX_STEPS`] Gauss–Newton steps from `seed`; with `line_search` each must shrink the
    /// distance (see [`PositionIk::solve`]).
    fn descend(
        &self,
        model: &Model,
        base: &Isometry3<f64>,
        target: &Vector3<f64>,
        seed: &[f64],
        line_search: bool,
    ) -> IkSolution {
        let n = seed.len();
        let mut q = DVector::from_column_slice(seed);
        let rest = DVector::from_column_slice(&self.rest);
        let m = self.axes.len();
        let distance = |poses: &super::Poses| {
            let p = model.frame_pose(poses, &self.frame).translation.vector;
            DVector::from_iterator(m, self.axes.iter().map(|&a| target[a] - p[a]))
        };
        let mut poses = model.forward(base, q.as_slice());
        let mut e = distance(&poses);
        let mut gain: f64 = 1.0;
        let mut prev_pull: Option<DVector<f64>> = None;
        for _ in 0..MAX_STEPS {
            let jf = model.frame_jacobian(&poses, &self.frame);
            let j = DMatrix::from_fn(m, n, |r, c| jf[(self.axes[r], c)]);
            // Damped pseudo-inverse: well defined at full stretch, exact away from it.
            let jjt = &j * j.transpose();
            let Some(inv) = (&jjt + DMatrix::identity(m, m) * 1e-6).try_inverse() else {
                break;
            };
            let pinv = j.transpose() * inv;
            // The projector onto the null space is the exact one where it exists: the damped
            // one leaks the pull into the task, and the fixed point would then depend on the
            // pull's gain (below), so on the descent's history.
            let null = DMatrix::identity(n, n)
                - match jjt.try_inverse() {
                    Some(exact) => j.transpose() * exact * &j,
                    None => &pinv * &j,
                };
            // A full step to the target and, in the null space, to the rest posture: exact for
            // a linear map, a few iterations for the arm.
            let task = &pinv * &e;
            // The pull's full step overshoots where the arm is stretched (its curvature
            // there is not in the linear step): the pull flips back, larger than half, and
            // the iteration cycles between two postures short of either. Halving its gain
            // each time makes it contract to the same fixed point.
            let pull = null * (&rest - &q);
            if prev_pull
                .as_ref()
                .is_some_and(|p: &DVector<f64>| p.dot(&pull) < -0.25 * p.norm_squared())
            {
                gain = (gain * 0.5).max(1.0 / 16.0);
            }
            let dq = &task + &pull * gain;
            prev_pull = Some(pull);
            // The line search: the full step if the distance shrinks, else the step to the
            // target alone, halved until it does; the pull toward rest waits while it would
            // move the frame off the target.
            let err = if line_search { e.norm() } else { f64::INFINITY };
            let mut k = 0;
            let (next, next_poses, next_e) = loop {
                let step = match k {
                    0 => dq.clone(),
                    _ => &task * 0.5f64.powi(k - 1),
                };
                let mut c = &q + &step;
                for i in 0..n {
                    c[i] = c[i].clamp(self.lower[i], self.upper[i]);
                }
                let cp = model.forward(base, c.as_slice());
                let ce = distance(&cp);
                if ce.norm() <= err || k == 12 {
                    break (c, cp, ce);
                }
                k += 1;
            };
            if next_e.norm() > err {
                // No descent along the step: a minimum against the bounds.
                break;
            }
            let stuck = next == q;
            q = next;
            poses = next_poses;
            e = next_e;
            if dq.amax() < 1e-9 || stuck {
                break;
            }
        }
        IkSolution {
            q: q.iter().copied().collect(),
            residual: e.norm(),
        }
    }

    /// Joints and joint velocities that put the frame at `target` moving at `velocity`: the
    /// velocity is the derivative of the solution along the motion (central difference).
    pub fn solve_with_velocity(
        &self,
        model: &Model,
        base: &Isometry3<f64>,
        target: &Vector3<f64>,
        velocity: &Vector3<f64>,
        seed: &[f64],
    ) -> (IkSolution, Vec<f64>) {
        let s = self.solve(model, base, target, seed);
        const H: f64 = 1e-3;
        let a = self.solve(model, base, &(target + velocity * H), &s.q);
        let b = self.solve(model, base, &(target - velocity * H), &s.q);
        let qd =
            a.q.iter()
                .zip(&b.q)
                .map(|(x, y)| (x - y) / (2.0 * H))
                .collect();
        (s, qd)
    }
}
