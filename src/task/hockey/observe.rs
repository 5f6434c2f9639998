//! What the air-hockey robot observes of the puck and what is. The one perception chain:
//! the truth → the camera's noise and latency (the scene's faults) → the observation brought up
//! to now by the puck model → under a noisy camera, a Kalman estimate carried along the model's
//! path each period and corrected by the observation. Scripted leaves, conditions and learned
//! policies all read its end (`puck_position`, `puck_velocity`, `puck_estimate`); the truth is
//! the referee's, the recorders' and the plots' (`true_puck_position`, `true_puck_velocity`).

use nalgebra::{Isometry3, Vector2};

use super::HockeyEnv;

/// How far the puck model's path is from the puck's over a period, beside the camera's noise
/// (the Kalman filter's process noise): a speed it does not know of (a nudge, the table's air),
/// m/s, and a share of the distance travelled (damping and rim bounces as modelled, not as
/// they are). With them a resting puck seen at 5 mm is smoothed as with a 0.2 s time constant
/// and one crossing at 2 m/s as with 0.1 s; a noisier camera is smoothed more.
const MODEL_SPEED_ERROR_MPS: f64 = 0.025;
const MODEL_ERROR_PER_M: f64 = 0.02;
/// A change of the observed velocity this large between periods (a touch of the mallet's, a
/// rim the model did not foresee, a new serve) starts the estimate again from the observation,
/// m/s.
const VELOCITY_JUMP_MPS: f64 = 0.15;
/// So does an observation this many standard deviations of the innovation from the carried
/// estimate (a 2-D Gaussian's length passes 5 σ about once in 3·10⁵ draws), as the arm's
/// estimate does.
const GATE_SIGMAS: f64 = 5.0;

/// The puck's estimate under a noisy camera: its position, the velocity it was carried with,
/// and the position's variance per axis, m².
#[derive(Clone, Copy, Debug)]
pub(super) struct PuckEstimate {
    p: Vector2<f64>,
    v: Vector2<f64>,
    var: f64,
}

impl HockeyEnv {
    /// Puck centre on the table as the leaves and policies know it, m: the truth, unless the
    /// scene's faults add noise or latency; then the end of the perception chain
    /// (`puck_estimate`).
    pub fn puck_position(&self) -> Vector2<f64> {
        self.puck_estimate().0
    }

    /// Puck velocity as the leaves and policies know it, m/s (`puck_position`'s estimate; the
    /// noise is on the position only).
    pub fn puck_velocity(&self) -> Vector2<f64> {
        self.puck_estimate().1
    }

    /// The standard deviation of the observed puck position, m (the sensor's specification:
    /// the scene's `faults.obs_noise_m`, 0 for an exact one).
    pub fn observation_noise_m(&self) -> f64 {
        self.faults.as_ref().map_or(0.0, |f| f.faults.obs_noise_m)
    }

    /// How old the puck observation is, s (the sensor's specification: the scene's
    /// `faults.latency_periods` control periods, 0 for a fresh one).
    pub fn observation_age_s(&self) -> f64 {
        let periods = self.faults.as_ref().map_or(0, |f| f.faults.latency_periods);
        periods as f64 * self.control_dt_s()
    }

    /// The puck's position and velocity as the sensor reports them: the truth, unless the
    /// scene's faults add noise or latency.
    pub fn puck_observation(&self) -> (Vector2<f64>, Vector2<f64>) {
        match self.observed_puck() {
            Some(o) => (
                Vector2::new(o[0].translation.x, o[0].translation.y),
                Vector2::new(o[1].translation.x, o[1].translation.y),
            ),
            None => (self.true_puck_position(), self.true_puck_velocity()),
        }
    }

    /// The puck's position and velocity now, at the end of the perception chain: under a noisy
    /// camera the Kalman estimate (with the observed velocity), else the observation brought
    /// up to now ([`HockeyEnv::puck_forwarded`]).
    pub fn puck_estimate(&self) -> (Vector2<f64>, Vector2<f64>) {
        match self.puck_estimate {
            Some(e) => (e.p, e.v),
            None => self.puck_forwarded(),
        }
    }

    /// The puck's position and velocity now, from the observation by running the puck model
    /// (damping, rim bounces) over the observation's age; the observation itself when it is
    /// fresh. A robot whose camera lags does this rather than meet the puck where it was; a
    /// touch of the mallet's within the age is not foreseen (the next frames show it).
    pub fn puck_forwarded(&self) -> (Vector2<f64>, Vector2<f64>) {
        let (p, v) = self.puck_observation();
        let age = self.observation_age_s();
        if age == 0.0 {
            return (p, v);
        }
        let dt = age / (age / 0.002).ceil();
        // Half a step short of the age, so rounding cannot add a step past it.
        self.puck_model
            .predict(p, v, dt, age - dt / 2.0)
            .last()
            .map_or((p, v), |s| (s.p, s.v))
    }

    fn observed_puck(&self) -> Option<&[Isometry3<f64>]> {
        let f = self.faults.as_ref()?;
        (f.faults.perturbs_observations() && f.observed.len() == 2).then_some(&f.observed[..])
    }

    /// Hands this period's true puck state to the faults' observer, and takes the observation
    /// into the estimate under a noisy camera.
    pub(super) fn observe(&mut self) {
        let (p, v) = (self.true_puck_position(), self.true_puck_velocity());
        if let Some(f) = self.faults.as_mut() {
            // The velocity rides in a pose's translation so it is delayed with the position.
            let truth = vec![
                Isometry3::translation(p.x, p.y, 0.01),
                Isometry3::translation(v.x, v.y, 0.0),
            ];
            f.observe(truth, 1);
        }
        let noise = self.observation_noise_m();
        if noise == 0.0 {
            return;
        }
        let (seen, v) = self.puck_forwarded();
        let dt = self.control_dt_s();
        // The velocity is observed without noise: the position alone is filtered, one
        // variance for both axes (the noise is isotropic).
        let r = noise * noise;
        let (p, var) = match self.puck_estimate {
            Some(e) if (v - e.v).norm() < VELOCITY_JUMP_MPS => {
                let path = self.puck_model.predict(e.p, e.v, dt / 10.0, dt - dt / 20.0);
                let carried = path.last().map_or(e.p, |s| s.p);
                let q = (MODEL_SPEED_ERROR_MPS * dt).powi(2)
                    + (MODEL_ERROR_PER_M * e.v.norm() * dt).powi(2);
                let prior = e.var + q;
                if (seen - carried).norm() > GATE_SIGMAS * (prior + r).sqrt() {
                    (seen, r)
                } else {
                    let gain = prior / (prior + r);
                    (carried + (seen - carried) * gain, (1.0 - gain) * prior)
                }
            }
            _ => (seen, r),
        };
        self.puck_estimate = Some(PuckEstimate { p, v, var });
    }

    /// Puck centre on the table, m, true.
    pub fn true_puck_position(&self) -> Vector2<f64> {
        let p = self.world.object_pose(self.puck).translation.vector;
        Vector2::new(p.x, p.y)
    }

    /// Puck pose in the world, true (what a served table publishes on `/tf`).
    pub fn true_puck_pose(&self) -> nalgebra::Isometry3<f64> {
        self.world.object_pose(self.puck)
    }

    /// Puck velocity, m/s, true.
    pub fn true_puck_velocity(&self) -> Vector2<f64> {
        let (v, _) = self.world.object_velocity(self.puck);
        Vector2::new(v.x, v.y)
    }

    /// Puck spin, rad/s.
    pub fn puck_spin(&self) -> f64 {
        self.world.object_velocity(self.puck).1.z
    }
}
