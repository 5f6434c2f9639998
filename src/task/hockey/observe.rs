//! What the air-hockey robot observes of the puck and what is: the camera's view through the
//! scene's faults (noise, latency) brought up to now by the puck model, which the leaves and
//! policies read (`puck_position`, `puck_velocity`, `puck_estimate`), and the truth, which the
//! referee, recorders and plots read (`true_puck_position`, `true_puck_velocity`).

use nalgebra::{Isometry3, Vector2};

use super::HockeyEnv;

impl HockeyEnv {
    /// Puck centre on the table as the leaves and policies know it, m: the truth, unless the
    /// scene's faults add noise or latency; then the observation, brought up to now over its
    /// age (`puck_estimate`).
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

    /// The puck's position and velocity now, estimated from the observation by running the
    /// puck model (damping, rim bounces) over the observation's age; the observation itself
    /// when it is fresh. A robot whose camera lags does this rather than meet the puck where it
    /// was; a touch of the mallet's within the age is not foreseen (the next frames show it).
    pub fn puck_estimate(&self) -> (Vector2<f64>, Vector2<f64>) {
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

    /// Hands this period's true puck state to the faults' observer.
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
    }

    /// Puck centre on the table, m, true.
    pub fn true_puck_position(&self) -> Vector2<f64> {
        let p = self.world.object_pose(self.puck).translation.vector;
        Vector2::new(p.x, p.y)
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
