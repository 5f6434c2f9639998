//! Joint-space control in the Air Hockey Challenge's chain: a command is a joint position and
//! velocity for the end of the control period; a cubic joins the previous command to it; a
//! limiter keeps the reference inside position, velocity and acceleration bounds; PD with
//! inverse-dynamics feed-forward tracks it at the physics rate:
//! τ = M q̈_r + bias + Kp (q_r − q) + Kd (q̇_r − q̇), clipped to the torque limits.

use nalgebra::DVector;

use super::ControlError;
use super::safety::SafetyFilter;
use crate::robot::{Model, Poses};

/// PD gains and limits of the joint controller.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PdGains {
    /// Position gains, N m/rad. Default the challenge's [960, 480, 240].
    pub kp: Vec<f64>,
    /// Velocity gains, N m s/rad. Default [60, 20, 4].
    pub kd: Vec<f64>,
    /// Acceleration limits, rad/s² (URDF has none). Default [2π, 2π, 8π/3].
    pub acceleration_limits: Vec<f64>,
    /// The reference stays within this fraction of the position, velocity and acceleration
    /// limits. Default 0.9, inside the challenge's 95 % constraint with room for tracking error.
    pub limit_fraction: f64,
    /// Bandwidth (rad/s) with which the limited reference rejoins the cubic after saturating,
    /// near it; farther off, the rejoin is bounded by braking. Default 60.
    pub rejoin_rad_s: f64,
    /// The weight of each physics step's measured joint velocity in the filtered velocity the D
    /// term and the bias use: q̇_f ← a q̇ + (1 − a) q̇_f. Default 1 (unfiltered); the challenge's
    /// 7-DoF arm uses 0.274, without which its light wrist and the coaxial joints 1 and 3 near
    /// joint 2 = 0 ring at the physics rate under the D gains.
    pub velocity_filter: f64,
}

impl Default for PdGains {
    fn default() -> Self {
        use std::f64::consts::PI;
        PdGains {
            kp: vec![960.0, 480.0, 240.0],
            kd: vec![60.0, 20.0, 4.0],
            acceleration_limits: vec![2.0 * PI, 2.0 * PI, 8.0 * PI / 3.0],
            limit_fraction: 0.9,
            rejoin_rad_s: 60.0,
            velocity_filter: 1.0,
        }
    }
}

impl PdGains {
    /// Checks the gains and limits: gains not negative, limits positive, the fraction in (0, 1].
    pub fn check(&self, c: &mut crate::util::Checker) {
        c.non_negative_all("kp", &self.kp);
        c.non_negative_all("kd", &self.kd);
        c.positive_all("acceleration_limits", &self.acceleration_limits);
        c.fraction("limit_fraction", self.limit_fraction);
        if self.limit_fraction == 0.0 {
            c.fail(
                "limit_fraction",
                "0 leaves the joints no range: give a fraction in (0, 1]",
            );
        }
        c.positive("rejoin_rad_s", self.rejoin_rad_s);
        c.fraction("velocity_filter", self.velocity_filter);
        if self.velocity_filter == 0.0 {
            c.fail(
                "velocity_filter",
                "0 never lets a measured velocity in: give a weight in (0, 1]",
            );
        }
    }
}

/// One joint's bounds as the limiter applies them.
#[derive(Clone, Copy, Debug)]
struct Bounds {
    lower: f64,
    upper: f64,
    velocity: f64,
    acceleration: f64,
    torque: f64,
}

/// A cubic q(t) = a0 + a1 t + a2 t² + a3 t³ per joint over one control period.
#[derive(Clone, Debug)]
struct Cubic {
    a: Vec<[f64; 4]>,
}

impl Cubic {
    fn hermite(q0: &[f64], v0: &[f64], q1: &[f64], v1: &[f64], t: f64) -> Cubic {
        let a = (0..q0.len())
            .map(|i| {
                let (p0, p1, d0, d1) = (q0[i], q1[i], v0[i], v1[i]);
                [
                    p0,
                    d0,
                    (3.0 * (p1 - p0) - (2.0 * d0 + d1) * t) / (t * t),
                    (2.0 * (p0 - p1) + (d0 + d1) * t) / (t * t * t),
                ]
            })
            .collect();
        Cubic { a }
    }

    fn sample(&self, i: usize, t: f64) -> (f64, f64, f64) {
        let [a0, a1, a2, a3] = self.a[i];
        (
            a0 + t * (a1 + t * (a2 + t * a3)),
            a1 + t * (2.0 * a2 + 3.0 * t * a3),
            2.0 * a2 + 6.0 * t * a3,
        )
    }
}

/// The joint controller of an arm whose every joint is driven (no gripper).
#[derive(Clone, Debug)]
pub struct JointPd {
    gains: PdGains,
    bounds: Vec<Bounds>,
    period_s: f64,
    /// The command the current cubic ends at (where the next one starts).
    command_q: Vec<f64>,
    command_qd: Vec<f64>,
    cubic: Cubic,
    t_s: f64,
    /// The limited reference the PD tracks.
    ref_q: Vec<f64>,
    ref_qd: Vec<f64>,
    ref_qdd: Vec<f64>,
    /// Physics steps in which the limiter changed the cubic, per joint.
    limited_steps: u64,
    /// Keeps the reference viable (see [`SafetyFilter`]), if the arm has one.
    safety: Option<SafetyFilter>,
    /// The limiter's candidate reference for the coming step.
    next: [Vec<f64>; 3],
    /// The filtered joint velocity (see [`PdGains::velocity_filter`]).
    qd_filtered: Vec<f64>,
}

impl JointPd {
    /// A controller holding `q0` for a model whose joints are all driven, with control period
    /// `period_s`.
    pub fn new(
        model: &Model,
        gains: PdGains,
        q0: &[f64],
        period_s: f64,
    ) -> Result<JointPd, ControlError> {
        let n = model.dof();
        for (what, v) in [
            ("kp", &gains.kp),
            ("kd", &gains.kd),
            ("acceleration_limits", &gains.acceleration_limits),
        ] {
            if v.len() != n {
                return Err(ControlError::Length {
                    what,
                    expected: n,
                    found: v.len(),
                });
            }
        }
        let f = gains.limit_fraction;
        let bounds = model
            .bodies
            .iter()
            .zip(&gains.acceleration_limits)
            .map(|(b, &a)| {
                let (lo, hi) = (b.limits.lower, b.limits.upper);
                let mid = 0.5 * (lo + hi);
                Bounds {
                    lower: mid + f * (lo - mid),
                    upper: mid + f * (hi - mid),
                    velocity: f * b.limits.velocity,
                    acceleration: f * a,
                    torque: b.limits.effort,
                }
            })
            .collect();
        let zeros = vec![0.0; n];
        Ok(JointPd {
            cubic: Cubic::hermite(q0, &zeros, q0, &zeros, period_s),
            gains,
            bounds,
            period_s,
            command_q: q0.to_vec(),
            command_qd: zeros.clone(),
            t_s: 0.0,
            ref_q: q0.to_vec(),
            ref_qd: zeros.clone(),
            ref_qdd: zeros.clone(),
            limited_steps: 0,
            safety: None,
            next: [zeros.clone(), zeros.clone(), zeros.clone()],
            qd_filtered: zeros,
        })
    }

    /// Puts a safety filter between the limiter and the PD.
    pub fn with_safety(mut self, mut filter: SafetyFilter) -> JointPd {
        // It brakes as hard as, and no further than, the limiter allows.
        filter.acc = self.bounds.iter().map(|b| b.acceleration).collect();
        filter.lower = self.bounds.iter().map(|b| b.lower).collect();
        filter.upper = self.bounds.iter().map(|b| b.upper).collect();
        self.safety = Some(filter);
        self
    }

    /// The safety filter, if any (its intervention count).
    pub fn safety(&self) -> Option<&SafetyFilter> {
        self.safety.as_ref()
    }

    /// Sets the joint positions and velocities to reach at the end of the coming control
    /// period. A non-finite command is refused (false) and the previous one is held.
    pub fn set_command(&mut self, q: &[f64], qd: &[f64]) -> bool {
        if q.len() != self.command_q.len()
            || qd.len() != self.command_q.len()
            || !q.iter().chain(qd).all(|x| x.is_finite())
        {
            self.stop();
            return false;
        }
        self.cubic = Cubic::hermite(&self.command_q, &self.command_qd, q, qd, self.period_s);
        self.command_q.copy_from_slice(q);
        self.command_qd.copy_from_slice(qd);
        self.t_s = 0.0;
        true
    }

    /// Brings the arm to rest: the next cubic ends where the last command's velocity, braking
    /// evenly over one period, takes it, at zero velocity (the limiter keeps the braking within
    /// bounds). For periods in which nobody commands the arm.
    pub fn stop(&mut self) {
        let t = self.period_s;
        let q: Vec<f64> = self
            .command_q
            .iter()
            .zip(&self.command_qd)
            .map(|(q, v)| q + 0.5 * v * t)
            .collect();
        let zeros = vec![0.0; q.len()];
        self.cubic = Cubic::hermite(&self.command_q, &self.command_qd, &q, &zeros, t);
        self.command_q = q;
        self.command_qd.fill(0.0);
        self.t_s = 0.0;
    }

    /// The last command (position, velocity).
    pub fn command(&self) -> (&[f64], &[f64]) {
        (&self.command_q, &self.command_qd)
    }

    /// The limited reference (position, velocity, acceleration) the PD tracks now.
    pub fn reference(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.ref_q, &self.ref_qd, &self.ref_qdd)
    }

    /// Physics steps in which the limiter had to change the interpolated trajectory.
    pub fn limited_steps(&self) -> u64 {
        self.limited_steps
    }

    /// The gains and limits it was made with.
    pub fn gains(&self) -> &PdGains {
        &self.gains
    }

    /// Takes one physics step's measured joint velocity into the filter and returns the filtered
    /// velocity, which the D term and the bias torques use (the measured one when unfiltered).
    pub fn filter_velocity(&mut self, qd: &[f64]) -> Vec<f64> {
        let a = self.gains.velocity_filter;
        if a == 1.0 {
            return qd.to_vec();
        }
        for (f, v) in self.qd_filtered.iter_mut().zip(qd) {
            *f = a * v + (1.0 - a) * *f;
        }
        self.qd_filtered.clone()
    }

    /// The filtered joint velocity as of the last physics step.
    pub fn filtered_velocity(&self) -> &[f64] {
        &self.qd_filtered
    }

    /// Advances the reference by one physics step `dt_s` and returns the joint torques for the
    /// state (q, q̇) with model poses `poses` and bias torques `bias` (Coriolis and gravity).
    pub fn torques(
        &mut self,
        model: &Model,
        poses: &Poses,
        q: &[f64],
        qd: &[f64],
        bias: &DVector<f64>,
        dt_s: f64,
    ) -> DVector<f64> {
        self.advance(model, dt_s);
        let m = model.mass_matrix(poses);
        let qdd = DVector::from_column_slice(&self.ref_qdd);
        let mut tau = &m * qdd + bias;
        for (i, b) in self.bounds.iter().enumerate() {
            tau[i] += self.gains.kp[i] * (self.ref_q[i] - q[i])
                + self.gains.kd[i] * (self.ref_qd[i] - qd[i]);
            tau[i] = tau[i].clamp(-b.torque, b.torque);
        }
        tau
    }

    /// Advances the limited reference by one physics step `dt_s` (the interpolator, the
    /// limiter and the safety filter) without computing torques: for a world whose own
    /// controller tracks the reference (the Air Hockey Challenge's PD).
    pub fn advance(&mut self, model: &Model, dt_s: f64) {
        self.t_s = (self.t_s + dt_s).min(self.period_s);
        let w = self.gains.rejoin_rad_s;
        let mut limited = false;
        for (i, b) in self.bounds.iter().enumerate() {
            let (qc, vc, ac) = self.cubic.sample(i, self.t_s);
            let (qr, vr) = (self.ref_q[i], self.ref_qd[i]);
            // Follow the cubic exactly when it is feasible. Once it was not, rejoin it at the
            // velocity from which half the acceleration bound still stops on it: a linear
            // (critically damped) rejoin saturates and overshoots by as much as it lagged.
            let e = qc - qr;
            let closing = (w * e.abs()).min((b.acceleration * e.abs()).sqrt());
            let want = ac + (vc + e.signum() * closing - vr) / dt_s;
            let a = want.clamp(-b.acceleration, b.acceleration);
            // Never faster than a stop at full deceleration before a position limit allows.
            let v_hi = b
                .velocity
                .min((2.0 * b.acceleration * (b.upper - qr).max(0.0)).sqrt());
            let v_lo = (-b.velocity).max(-(2.0 * b.acceleration * (qr - b.lower).max(0.0)).sqrt());
            let v = (vr + a * dt_s).clamp(v_lo.min(v_hi), v_hi.max(v_lo));
            let a = (v - vr) / dt_s;
            let qn = (qr + 0.5 * (vr + v) * dt_s).clamp(b.lower, b.upper);
            limited |= (a - want).abs() > 1e-6 * (1.0 + want.abs());
            self.next[0][i] = qn;
            self.next[1][i] = v;
            self.next[2][i] = a;
        }
        if limited {
            self.limited_steps += 1;
        }
        let take = match self.safety.as_mut() {
            None => true,
            Some(f) => {
                let ok = f.viable(model, &self.next[0], &self.next[1]);
                if !ok {
                    f.interventions += 1;
                    f.brake(&mut self.ref_q, &mut self.ref_qd, &mut self.ref_qdd, dt_s);
                }
                ok
            }
        };
        if take {
            self.ref_q.copy_from_slice(&self.next[0]);
            self.ref_qd.copy_from_slice(&self.next[1]);
            self.ref_qdd.copy_from_slice(&self.next[2]);
        }
    }
}
