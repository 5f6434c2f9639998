//! Operational-space control (Khatib) of a tool frame: position toward a goal, orientation held,
//! a null-space posture, gravity and Coriolis compensation, torque limits. The law is robosuite's
//! OSC_POSITION with the full task-space inertia: a = [kp e − kd v; kp_o e_o − kd_o ω],
//! τ = Jᵀ Λ a + (C q̇ + g) + Nᵀ M (kₙ (q₀ − q) − dₙ q̇), Λ = (J M⁻¹ Jᵀ)⁻¹.

use nalgebra::{DMatrix, DVector, Isometry3, UnitQuaternion, Vector3};

use super::ControlError;
use crate::robot::{Frame, Model, Poses};

/// OSC gains and limits.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OscGains {
    /// Position stiffness, 1/s². Default 150 (robosuite's).
    pub kp: f64,
    /// Damping ratio of position and orientation; kd = 2 ζ √kp. Default 1.
    pub damping_ratio: f64,
    /// Orientation stiffness, 1/s². Default 150.
    pub kp_orientation: f64,
    /// Null-space posture stiffness, 1/s². Default 10.
    pub kp_null: f64,
    /// The displacement a full-scale command asks for, m. Default 0.05.
    pub max_step_m: f64,
    /// Torque limit of each arm joint, N m. Default empty: the robot description's effort
    /// limits (the Sawyer's are [80, 80, 40, 40, 9, 9, 9]).
    pub torque_limits: Vec<f64>,
    /// Damping ε of the task-space inertia's inverse near singularities, in units of
    /// (J M⁻¹ Jᵀ) eigenvalues (1/kg or 1/(kg m²)); well below the smallest of a healthy pose (~0.2). Default 0 (a plain inverse; 0.02 measured no better on stacking).
    pub singularity_damping: f64,
    /// Fastest turn of the orientation goal toward a new yaw, rad/s. Default 1.5: a goal
    /// turned 40° at once saturated the 9 N m wrist joints and let the forearm roll the wrist
    /// into its singularity.
    pub max_yaw_rate: f64,
    /// The box the position goal is kept in, `[[x_min, y_min, z_min], [x_max, y_max, z_max]]`,
    /// world frame, m (robosuite's OSC `position_limits`). Default none. A learned leaf that
    /// drives away from the task then stops at the box instead of metres off the table.
    pub position_limits: Option<[[f64; 3]; 2]>,
}

impl Default for OscGains {
    fn default() -> Self {
        OscGains {
            kp: 150.0,
            damping_ratio: 1.0,
            kp_orientation: 150.0,
            kp_null: 10.0,
            max_step_m: 0.05,
            torque_limits: Vec::new(),
            singularity_damping: 0.0,
            max_yaw_rate: 1.5,
            position_limits: None,
        }
    }
}

impl OscGains {
    /// Checks every gain and limit: stiffnesses and the step positive, damping and limits not
    /// negative.
    pub fn check(&self, c: &mut crate::util::Checker) {
        c.positive("kp", self.kp);
        c.non_negative("damping_ratio", self.damping_ratio);
        c.positive("kp_orientation", self.kp_orientation);
        c.non_negative("kp_null", self.kp_null);
        c.positive("max_step_m", self.max_step_m);
        c.positive_all("torque_limits", &self.torque_limits);
        c.non_negative("singularity_damping", self.singularity_damping);
        c.positive("max_yaw_rate", self.max_yaw_rate);
        if let Some([lo, hi]) = self.position_limits {
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                c.range(&format!("position_limits.{axis}"), [lo[k], hi[k]]);
            }
        }
    }
}

/// The inverse of a symmetric positive semi-definite matrix with its small eigenvalues damped:
/// each 1/σ becomes σ/(σ² + ε²), so near a singularity Λ stays bounded instead of asking the
/// joints for huge motions along the lost direction.
fn damped_inverse(a: DMatrix<f64>, eps: f64) -> DMatrix<f64> {
    let e = a.symmetric_eigen();
    let inv = e.eigenvalues.map(|s| {
        if s > 1e-12 {
            s / (s * s + eps * eps)
        } else {
            0.0
        }
    });
    &e.eigenvectors * DMatrix::from_diagonal(&inv) * e.eigenvectors.transpose()
}

/// An OSC controller for a set of arm joints and a tool frame.
#[derive(Clone, Debug)]
pub struct Osc {
    gains: OscGains,
    /// Model joint index of each controlled joint.
    joints: Vec<usize>,
    tool: Frame,
    goal_position: Vector3<f64>,
    /// The tool orientation at start; the goal is this turned about world z by `yaw`.
    start_rotation: UnitQuaternion<f64>,
    /// Yaw asked for, and the yaw the goal has turned to so far (at `max_yaw_rate`).
    yaw: f64,
    yaw_now: f64,
    goal_rotation: UnitQuaternion<f64>,
    /// The orientation goal on its way to `goal_rotation`.
    rotation_now: UnitQuaternion<f64>,
    posture: Vec<f64>,
    /// Control periods whose goal `position_limits` moved.
    clamps: u64,
}

impl Osc {
    /// A controller of `joints` (by name) moving frame `tool`, holding the tool's orientation and
    /// the posture of `q0` (full joint vector) as it is now.
    pub fn new(
        model: &Model,
        joints: &[&str],
        tool: &str,
        mut gains: OscGains,
        base: &Isometry3<f64>,
        q0: &[f64],
    ) -> Result<Osc, ControlError> {
        let missing = |what, name: &str| ControlError::Missing {
            robot: model.name.clone(),
            what,
            name: name.to_owned(),
        };
        let idx = joints
            .iter()
            .map(|j| model.joint_index(j).ok_or_else(|| missing("joint", j)))
            .collect::<Result<Vec<_>, _>>()?;
        let frame = model
            .frame(tool)
            .ok_or_else(|| missing("frame", tool))?
            .clone();
        if gains.torque_limits.is_empty() {
            gains.torque_limits = idx.iter().map(|&i| model.bodies[i].limits.effort).collect();
        }
        if gains.torque_limits.len() != idx.len() {
            return Err(ControlError::Length {
                what: "torque_limits",
                expected: idx.len(),
                found: gains.torque_limits.len(),
            });
        }
        let pose = model.frame_pose(&model.forward(base, q0), &frame);
        Ok(Osc {
            posture: idx.iter().map(|&i| q0[i]).collect(),
            joints: idx,
            tool: frame,
            goal_position: pose.translation.vector,
            start_rotation: pose.rotation,
            yaw: 0.0,
            yaw_now: 0.0,
            goal_rotation: pose.rotation,
            rotation_now: pose.rotation,
            gains,
            clamps: 0,
        })
    }

    /// The gains.
    pub fn gains(&self) -> &OscGains {
        &self.gains
    }

    /// Model indices of the joints it drives, base to tool.
    pub fn joints(&self) -> &[usize] {
        &self.joints
    }

    /// The tool frame.
    pub fn tool(&self) -> &Frame {
        &self.tool
    }

    /// The position goal, world frame.
    pub fn goal(&self) -> Vector3<f64> {
        self.goal_position
    }

    /// Sets the goal to `from` plus a command in [−1, 1]³ scaled by `max_step_m` (seed 001's and
    /// robosuite's delta action). Non-finite components count as 0.
    pub fn set_delta(&mut self, from: &Vector3<f64>, command: &[f64; 3]) {
        let c = command.map(|x| {
            if x.is_finite() {
                x.clamp(-1.0, 1.0)
            } else {
                0.0
            }
        });
        self.set_goal(from + Vector3::from(c) * self.gains.max_step_m);
    }

    /// Turns the orientation goal toward the start orientation rotated by `yaw` (rad) about
    /// world z, at most `max_yaw_rate` as [`Osc::advance`] is called.
    pub fn set_yaw(&mut self, yaw: f64) {
        if yaw.is_finite() {
            self.yaw = yaw;
            self.goal_rotation =
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * self.start_rotation;
        }
    }

    /// Moves the turning orientation goal `dt_s` seconds on toward the yaw asked for.
    pub fn advance(&mut self, dt_s: f64) {
        let step = self.gains.max_yaw_rate * dt_s;
        self.yaw_now += (self.yaw - self.yaw_now).clamp(-step, step);
        self.rotation_now =
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.yaw_now) * self.start_rotation;
    }

    /// The orientation the yaw is counted from (the tool's at the start).
    pub fn start_rotation(&self) -> UnitQuaternion<f64> {
        self.start_rotation
    }

    /// The yaw asked for, from the start orientation, rad.
    pub fn yaw(&self) -> f64 {
        self.yaw
    }

    /// The yaw the goal has turned to so far, rad.
    pub fn yaw_now(&self) -> f64 {
        self.yaw_now
    }

    /// The orientation asked for (the goal turns toward it at `max_yaw_rate`).
    pub fn goal_rotation(&self) -> UnitQuaternion<f64> {
        self.goal_rotation
    }

    /// The orientation goal as it has turned so far (toward [`Osc::goal_rotation`]).
    pub fn rotation_now(&self) -> UnitQuaternion<f64> {
        self.rotation_now
    }

    /// Sets the goal position, kept inside `position_limits`.
    pub fn set_goal(&mut self, p: Vector3<f64>) {
        self.goal_position = match self.gains.position_limits {
            Some([lo, hi]) => {
                let kept = Vector3::from_fn(|k, _| p[k].clamp(lo[k], hi[k]));
                self.clamps += u64::from(kept != p);
                kept
            }
            None => p,
        };
    }

    /// Goals `position_limits` has moved so far (one a control period at most).
    pub fn position_clamps(&self) -> u64 {
        self.clamps
    }

    /// Joint torques for the measured state; entries of joints it does not control are zero.
    /// `poses` must be `model.forward(base, q)` and `bias` the model's C q̇ + g there
    /// ([`Model::bias_torques`]), which the caller computes once for every controller.
    pub fn torques(
        &self,
        model: &Model,
        poses: &Poses,
        q: &[f64],
        qd: &[f64],
        bias: &DVector<f64>,
    ) -> Vec<f64> {
        let n = self.joints.len();
        let g = &self.gains;
        let jac = model.frame_jacobian(poses, &self.tool);
        let j = DMatrix::from_fn(6, n, |r, c| jac[(r, self.joints[c])]);
        let mfull = model.mass_matrix(poses);
        let m = DMatrix::from_fn(n, n, |r, c| mfull[(self.joints[r], self.joints[c])]);
        let qd_arm = DVector::from_iterator(n, self.joints.iter().map(|&i| qd[i]));
        let q_arm = DVector::from_iterator(n, self.joints.iter().map(|&i| q[i]));

        let minv = m
            .clone()
            .try_inverse()
            .unwrap_or_else(|| DMatrix::identity(n, n));
        let jv = j.rows(0, 3).into_owned();
        let jw = j.rows(3, 3).into_owned();

        let pose = model.frame_pose(poses, &self.tool);
        let x = pose.translation.vector;
        let v = &jv * &qd_arm;
        let w = &jw * &qd_arm;
        let kd = 2.0 * g.kp.sqrt() * g.damping_ratio;
        let kd_w = 2.0 * g.kp_orientation.sqrt() * g.damping_ratio;
        let e = self.goal_position - x;
        let e_rot = (self.rotation_now * pose.rotation.inverse()).scaled_axis();
        let acc_v = e * g.kp - Vector3::new(v[0], v[1], v[2]) * kd;
        let acc_w = e_rot * g.kp_orientation - Vector3::new(w[0], w[1], w[2]) * kd_w;
        // The full 6 × 6 task-space inertia: robosuite inverts the position and orientation
        // blocks apart, which leaves their coupling in, and the grip point then swings sideways
        // on fast vertical moves.
        let lambda = damped_inverse(&j * &minv * j.transpose(), g.singularity_damping);
        let acc = DVector::from_iterator(6, acc_v.iter().chain(acc_w.iter()).copied());
        let mut tau = j.transpose() * (&lambda * acc);

        // Null space of the task: posture torques that do not disturb the tool.
        let jbar = &minv * j.transpose() * lambda;
        let null = DMatrix::identity(n, n) - j.transpose() * jbar.transpose();
        let kd_null = 2.0 * g.kp_null.sqrt();
        let posture = DVector::from_column_slice(&self.posture);
        let tau0 = &m * ((posture - &q_arm) * g.kp_null - &qd_arm * kd_null);
        tau += null * tau0;

        let mut out = vec![0.0; q.len()];
        for (k, &i) in self.joints.iter().enumerate() {
            let lim = g.torque_limits[k];
            let t = tau[k] + bias[i];
            out[i] = if t.is_finite() {
                t.clamp(-lim, lim)
            } else {
                0.0
            };
        }
        out
    }
}
