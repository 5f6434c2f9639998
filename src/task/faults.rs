//! Faults as world settings: a scene's `faults:` section (each off by default) and the seeded
//! stream that draws them, apart from the scene's own randomness so that a fault never moves
//! where the objects start. What leaves and policies observe of the objects gets noise and
//! latency; the controllers' measured joints get encoder noise; commands are lost at a rate;
//! the actuators weaken; masses and frictions are drawn per episode; a served puck's speed
//! varies. The referee, recorders and plots always see the truth.

use std::collections::VecDeque;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The `faults:` section of a scene.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Faults {
    /// Gaussian noise (standard deviation, m, per axis) on the object positions leaves and
    /// policies observe, drawn every control period. Default 0.
    pub obs_noise_m: f64,
    /// Gaussian noise (rad, about each axis) on the object orientations they observe. Default 0.
    pub obs_noise_rad: f64,
    /// Gaussian noise (rad) on every joint position the controllers measure, at every physics
    /// step (encoder noise). Default 0.
    pub joint_noise_rad: f64,
    /// Observations of the objects are this many control periods old. Default 0.
    pub latency_periods: usize,
    /// Fraction of control periods whose command is lost; the controller keeps the last one.
    /// Default 0.
    pub drop_rate: f64,
    /// Every joint torque is multiplied by this (a weaker actuator below 1). Default 1.
    pub torque_scale: f64,
    /// Each object's mass is multiplied by a factor drawn uniformly from this range per
    /// episode. Default [1, 1].
    pub mass_scale: [f64; 2],
    /// Each object's friction is multiplied by a factor drawn uniformly from this range per
    /// episode (arm scenes). Default [1, 1].
    pub friction_scale: [f64; 2],
    /// A served puck's speed is multiplied by 1 + this × a standard normal draw (air hockey).
    /// Default 0.
    pub puck_speed_noise: f64,
    /// The faults' own stream is seeded from the episode's seed and this. Default 0.
    pub seed: u64,
}

impl Default for Faults {
    fn default() -> Self {
        Faults {
            obs_noise_m: 0.0,
            obs_noise_rad: 0.0,
            joint_noise_rad: 0.0,
            latency_periods: 0,
            drop_rate: 0.0,
            torque_scale: 1.0,
            mass_scale: [1.0, 1.0],
            friction_scale: [1.0, 1.0],
            puck_speed_noise: 0.0,
            seed: 0,
        }
    }
}

impl Faults {
    /// Checks every value under `faults.`.
    pub fn check(&self, c: &mut crate::util::Checker) {
        c.non_negative("faults.obs_noise_m", self.obs_noise_m);
        c.non_negative("faults.obs_noise_rad", self.obs_noise_rad);
        c.non_negative("faults.joint_noise_rad", self.joint_noise_rad);
        if self.latency_periods > 1000 {
            c.fail(
                "faults.latency_periods",
                format!("{}: give at most 1000", self.latency_periods),
            );
        }
        c.fraction("faults.drop_rate", self.drop_rate);
        c.positive("faults.torque_scale", self.torque_scale);
        c.non_negative("faults.puck_speed_noise", self.puck_speed_noise);
        for (field, r) in [
            ("faults.mass_scale", self.mass_scale),
            ("faults.friction_scale", self.friction_scale),
        ] {
            c.positive_all(field, &r);
            if r[0] > r[1] {
                c.fail(field, format!("[{}, {}]: give [low, high]", r[0], r[1]));
            }
        }
    }

    /// True if any fault is on.
    pub fn any(&self) -> bool {
        let off = Faults {
            seed: self.seed,
            ..Faults::default()
        };
        *self != off
    }

    /// Observations are perturbed or delayed.
    pub fn perturbs_observations(&self) -> bool {
        self.obs_noise_m > 0.0 || self.obs_noise_rad > 0.0 || self.latency_periods > 0
    }
}

/// The faults of one episode: its stream and the delayed observations.
#[derive(Clone, Debug)]
pub struct FaultState {
    pub(crate) faults: Faults,
    rng: ChaCha8Rng,
    /// Past true poses (newest last), `latency_periods + 1` of them.
    history: VecDeque<Vec<Isometry3<f64>>>,
    /// What is observed this period, one pose per tracked body.
    pub(crate) observed: Vec<Isometry3<f64>>,
    /// This period's command is lost.
    pub(crate) drop_now: bool,
}

impl FaultState {
    /// The faults of the episode seeded `seed`.
    pub fn new(faults: &Faults, seed: u64) -> FaultState {
        FaultState {
            faults: faults.clone(),
            rng: ChaCha8Rng::seed_from_u64(seed ^ faults.seed ^ 0xFA17_5EED_0BAD_CAFE),
            history: VecDeque::new(),
            observed: Vec::new(),
            drop_now: false,
        }
    }

    /// A standard normal draw (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u: f64 = self.rng.random::<f64>().max(f64::MIN_POSITIVE);
        let v: f64 = self.rng.random();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    /// A factor drawn uniformly from `range`.
    pub fn scale(&mut self, range: [f64; 2]) -> f64 {
        if range[0] == range[1] {
            range[0]
        } else {
            self.rng.random_range(range[0]..=range[1])
        }
    }

    /// Noise for a joint vector measured at one physics step.
    pub fn add_joint_noise(&mut self, q: &mut [f64]) {
        let s = self.faults.joint_noise_rad;
        if s > 0.0 {
            for x in q {
                *x += s * self.normal();
            }
        }
    }

    /// Takes this period's true poses and sets what is observed: the poses `latency_periods`
    /// ago, the first `noisy` of them with noise; and draws whether the coming period's command
    /// is lost.
    pub fn observe(&mut self, truth: Vec<Isometry3<f64>>, noisy: usize) {
        let f = &self.faults;
        let keep = f.latency_periods + 1;
        if self.history.is_empty() {
            // Before the first period the past is the present.
            for _ in 1..keep {
                self.history.push_back(truth.clone());
            }
        }
        self.history.push_back(truth);
        while self.history.len() > keep {
            self.history.pop_front();
        }
        let (sm, sr) = (f.obs_noise_m, f.obs_noise_rad);
        let old = self.history.front().cloned().unwrap_or_default();
        self.observed = old
            .into_iter()
            .enumerate()
            .map(|(k, p)| {
                if k >= noisy || (sm == 0.0 && sr == 0.0) {
                    return p;
                }
                let dp = Vector3::new(self.normal(), self.normal(), self.normal()) * sm;
                let dr = Vector3::new(self.normal(), self.normal(), self.normal()) * sr;
                Isometry3::from_parts(
                    Translation3::from(p.translation.vector + dp),
                    UnitQuaternion::from_scaled_axis(dr) * p.rotation,
                )
            })
            .collect();
        let rate = self.faults.drop_rate;
        self.drop_now = rate > 0.0 && self.rng.random::<f64>() < rate;
    }
}
