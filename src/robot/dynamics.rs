//! Joint-space dynamics: the mass matrix (from body Jacobians), gravity torques and recursive
//! Newton–Euler inverse dynamics, all in the world frame. Torques follow
//! τ = M(q) q̈ + C(q, q̇) q̇ + g(q).

use nalgebra::{DMatrix, DVector, Matrix3, Point3, Vector3};

use super::kinematics::Poses;
use super::model::{JointKind, Model};

impl Model {
    fn com_world(&self, poses: &Poses, i: usize) -> Vector3<f64> {
        (poses.bodies[i] * Point3::from(self.bodies[i].com)).coords
    }

    fn inertia_world(&self, poses: &Poses, i: usize) -> Matrix3<f64> {
        let r = poses.bodies[i].rotation.to_rotation_matrix();
        r.matrix() * self.bodies[i].inertia * r.matrix().transpose()
    }

    /// The joint-space mass matrix M(q), dof × dof, symmetric positive definite:
    /// M = Σ_b J_v,bᵀ m_b J_v,b + J_ω,bᵀ I_b J_ω,b with each body's Jacobian at its centre of mass,
    /// plus each joint's armature on the diagonal.
    pub fn mass_matrix(&self, poses: &Poses) -> DMatrix<f64> {
        let n = self.dof();
        let mut m = DMatrix::zeros(n, n);
        for (i, b) in self.bodies.iter().enumerate() {
            if b.mass <= 0.0 {
                continue;
            }
            let j = self.point_jacobian(poses, Some(i), &Point3::from(self.com_world(poses, i)));
            let jv = j.fixed_rows::<3>(0);
            let jw = j.fixed_rows::<3>(3);
            m += jv.transpose() * jv * b.mass + jw.transpose() * self.inertia_world(poses, i) * jw;
        }
        for (i, b) in self.bodies.iter().enumerate() {
            if b.armature != 0.0 {
                m[(i, i)] += b.armature;
            }
        }
        m
    }

    /// Gravity torques g(q): the joint torques that hold the robot still against `gravity`
    /// (m/s², world frame, e.g. [`super::GRAVITY`]).
    pub fn gravity_torques(&self, poses: &Poses, gravity: &Vector3<f64>) -> DVector<f64> {
        let mut tau = DVector::zeros(self.dof());
        for (i, b) in self.bodies.iter().enumerate() {
            if b.mass <= 0.0 {
                continue;
            }
            let j = self.point_jacobian(poses, Some(i), &Point3::from(self.com_world(poses, i)));
            tau -= j.fixed_rows::<3>(0).transpose() * (gravity * b.mass);
        }
        tau
    }

    /// Inverse dynamics by recursive Newton–Euler: the joint torques (N m or N) that give joint
    /// accelerations `qdd` at velocities `qd` under `gravity`, i.e. M q̈ + C q̇ + g.
    pub fn inverse_dynamics(
        &self,
        poses: &Poses,
        qd: &[f64],
        qdd: &[f64],
        gravity: &Vector3<f64>,
    ) -> DVector<f64> {
        let n = self.dof();
        assert!(qd.len() == n && qdd.len() == n, "joint vector length");
        let mut w = vec![Vector3::zeros(); n];
        let mut dw = vec![Vector3::zeros(); n];
        // Linear acceleration of each body's origin; gravity enters as the base accelerating up.
        let mut a = vec![Vector3::zeros(); n];
        let mut f = vec![Vector3::zeros(); n];
        let mut t = vec![Vector3::zeros(); n];
        let base_o = poses.base.translation.vector;
        for (i, b) in self.bodies.iter().enumerate() {
            let (z, o) = self.joint_axis(poses, i);
            let (wp, dwp, ap, op) = match b.parent {
                Some(p) => (w[p], dw[p], a[p], poses.bodies[p].translation.vector),
                None => (Vector3::zeros(), Vector3::zeros(), -gravity, base_o),
            };
            let r = o - op;
            let ao = ap + dwp.cross(&r) + wp.cross(&wp.cross(&r));
            match b.kind {
                JointKind::Revolute => {
                    w[i] = wp + z * qd[i];
                    dw[i] = dwp + z * qdd[i] + wp.cross(&(z * qd[i]));
                    a[i] = ao;
                }
                JointKind::Prismatic => {
                    w[i] = wp;
                    dw[i] = dwp;
                    a[i] = ao + z * qdd[i] + 2.0 * wp.cross(&(z * qd[i]));
                }
            }
            let c = self.com_world(poses, i) - o;
            let ac = a[i] + dw[i].cross(&c) + w[i].cross(&w[i].cross(&c));
            let iw = self.inertia_world(poses, i);
            f[i] = ac * b.mass;
            t[i] = iw * dw[i] + w[i].cross(&(iw * w[i])) + c.cross(&f[i]);
        }
        let mut tau = DVector::zeros(n);
        for i in (0..n).rev() {
            let (z, o) = self.joint_axis(poses, i);
            tau[i] = match self.bodies[i].kind {
                JointKind::Revolute => z.dot(&t[i]),
                JointKind::Prismatic => z.dot(&f[i]),
            };
            if let Some(p) = self.bodies[i].parent {
                let op = poses.bodies[p].translation.vector;
                let (fi, ti) = (f[i], t[i]);
                f[p] += fi;
                t[p] += ti + (o - op).cross(&fi);
            }
        }
        tau
    }

    /// Coriolis, centrifugal and gravity torques C(q, q̇) q̇ + g(q).
    pub fn bias_torques(&self, poses: &Poses, qd: &[f64], gravity: &Vector3<f64>) -> DVector<f64> {
        self.inverse_dynamics(poses, qd, &vec![0.0; self.dof()], gravity)
    }
}
