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

impl PositionIk {
    fn error(
        &self,
        model: &Model,
        base: &Isometry3<f64>,
        q: &[f64],
        target: &Vector3<f64>,
    ) -> DVector<f64> {
        let p = model
            .frame_pose(&model.forward(base, q), &self.frame)
            .translation
            .vector;
        DVector::from_iterator(self.axes.len(), self.axes.iter().map(|&a| target[a] - p[a]))
    }

    /// Solves from `seed` for the frame at `target` (only the selected axes count).
    pub fn solve(
        &self,
        model: &Model,
        base: &Isometry3<f64>,
        target: &Vector3<f64>,
        seed: &[f64],
    ) -> IkSolution {
        let n = seed.len();
        let mut q = DVector::from_column_slice(seed);
        let rest = DVector::from_column_slice(&self.rest);
        let m = self.axes.len();
        for _ in 0..40 {
            let poses = model.forward(base, q.as_slice());
            let p = model.frame_pose(&poses, &self.frame).translation.vector;
            let e = DVector::from_iterator(m, self.axes.iter().map(|&a| target[a] - p[a]));
            let jf = model.frame_jacobian(&poses, &self.frame);
            let j = DMatrix::from_fn(m, n, |r, c| jf[(self.axes[r], c)]);
            // Damped pseudo-inverse: well defined at full stretch, exact away from it.
            let jjt = &j * j.transpose() + DMatrix::identity(m, m) * 1e-6;
            let Some(inv) = jjt.try_inverse() else { break };
            let pinv = j.transpose() * inv;
            let null = DMatrix::identity(n, n) - &pinv * &j;
            // A full step to the target and, in the null space, to the rest posture: exact for
            // a linear map, a few iterations for the arm.
            let dq = &pinv * &e + null * (&rest - &q);
            q += &dq;
            for i in 0..n {
                q[i] = q[i].clamp(self.lower[i], self.upper[i]);
            }
            if dq.amax() < 1e-9 {
                break;
            }
        }
        let residual = self.error(model, base, q.as_slice(), target).norm();
        IkSolution {
            q: q.iter().copied().collect(),
            residual,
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
