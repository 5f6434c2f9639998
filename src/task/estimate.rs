//! The arm's estimate of where the movable objects are under a noisy camera: each position
//! smoothed over the control periods in the frame it holds still in (the world's for an object
//! at rest, the hand's for one the fingers hold), and started again from the observation when
//! that jumps away from it (an object pushed, dropped or let go). The end of the arm's one
//! perception chain: scripted and learned leaves alike read it.

use nalgebra::{Isometry3, Vector3};

/// Time constant of the smoothing, s.
pub(crate) const SMOOTHING_S: f64 = 0.2;
/// An observation this many noise standard deviations from the estimate starts it again: a
/// 3-D Gaussian's length passes 5 σ about once in 10⁵ draws.
const GATE_SIGMAS: f64 = 5.0;

/// One object's estimate.
#[derive(Clone, Copy, Debug)]
struct Estimate {
    /// Held by the fingers: `local` is in the hand's frame, else in the world's.
    held: bool,
    local: Vector3<f64>,
    /// The estimate in the world frame, this period.
    world: Vector3<f64>,
}

/// The estimates of the movable objects, by their index.
#[derive(Clone, Debug, Default)]
pub(crate) struct PositionEstimates(Vec<Option<Estimate>>);

impl PositionEstimates {
    /// Takes in object `k`'s observed position this period; `hand` is the grip frame's pose
    /// when the fingers hold it. `alpha` is the smoothing's weight on the observation and
    /// `noise_m` the sensor's standard deviation per axis.
    pub(crate) fn update(
        &mut self,
        k: usize,
        seen: Vector3<f64>,
        hand: Option<&Isometry3<f64>>,
        alpha: f64,
        noise_m: f64,
    ) {
        if self.0.len() <= k {
            self.0.resize(k + 1, None);
        }
        let local_seen = match hand {
            Some(h) => h.inverse_transform_point(&seen.into()).coords,
            None => seen,
        };
        let local = match self.0[k] {
            Some(e) => {
                // Carried into the frame it is held still in now.
                let before = match (e.held, hand) {
                    (true, Some(_)) | (false, None) => e.local,
                    (false, Some(h)) => h.inverse_transform_point(&e.world.into()).coords,
                    (true, None) => e.world,
                };
                if (local_seen - before).norm() > GATE_SIGMAS * noise_m {
                    local_seen
                } else {
                    before + (local_seen - before) * alpha
                }
            }
            None => local_seen,
        };
        let world = match hand {
            Some(h) => h.transform_point(&local.into()).coords,
            None => local,
        };
        self.0[k] = Some(Estimate {
            held: hand.is_some(),
            local,
            world,
        });
    }

    /// Object `k`'s estimated position, world frame, if it has been observed.
    pub(crate) fn get(&self, k: usize) -> Option<Vector3<f64>> {
        self.0.get(k).copied().flatten().map(|e| e.world)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A standard normal draw (Box–Muller).
    fn normal(rng: &mut impl Rng) -> f64 {
        let (u, v): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    fn rms_error(hand_moves: bool) -> (f64, f64) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let sigma = 0.01;
        let alpha = 0.05 / (SMOOTHING_S + 0.05);
        let mut est = PositionEstimates::default();
        let (mut raw, mut smoothed) = (0.0, 0.0);
        let n = 2000;
        for t in 0..n {
            // A cube at rest, or carried 5 cm under a hand that moves 2 cm a period.
            let hand = Isometry3::translation(0.02 * t as f64, 0.0, 1.0);
            let truth = if hand_moves {
                hand.transform_point(&Vector3::new(0.0, 0.0, -0.05).into())
                    .coords
            } else {
                Vector3::new(0.1, 0.2, 0.8)
            };
            let noise = Vector3::from_fn(|_, _| normal(&mut rng)) * sigma;
            est.update(0, truth + noise, hand_moves.then_some(&hand), alpha, sigma);
            if t > 50 {
                raw += noise.norm_squared();
                smoothed += (est.get(0).unwrap() - truth).norm_squared();
            }
        }
        (raw.sqrt(), smoothed.sqrt())
    }

    /// Smoothing at weight α leaves α / (2 − α) of the noise's variance: a third of its
    /// standard deviation at the default, for a cube at rest and for one carried by a moving
    /// hand (which smoothing in the world frame would trail by 8 cm).
    #[test]
    fn the_estimate_keeps_a_third_of_the_noise_at_rest_and_in_the_hand() {
        let alpha: f64 = 0.05 / (SMOOTHING_S + 0.05);
        let want = (alpha / (2.0 - alpha)).sqrt();
        for moving in [false, true] {
            let (raw, smoothed) = rms_error(moving);
            let ratio = smoothed / raw;
            assert!(
                (ratio - want).abs() < 0.05,
                "hand moving {moving}: {ratio:.3} of the noise, want {want:.3}"
            );
        }
    }

    /// An object that jumps (pushed, dropped) is seen where it is at once, not after the lag.
    #[test]
    fn a_jump_starts_the_estimate_again() {
        let mut est = PositionEstimates::default();
        est.update(0, Vector3::new(0.0, 0.0, 0.8), None, 0.2, 0.005);
        est.update(0, Vector3::new(0.1, 0.0, 0.8), None, 0.2, 0.005);
        assert_eq!(est.get(0), Some(Vector3::new(0.1, 0.0, 0.8)));
        est.update(0, Vector3::new(0.101, 0.0, 0.8), None, 0.2, 0.005);
        let x = est.get(0).unwrap().x;
        assert!((x - 0.1002).abs() < 1e-9, "{x}");
    }
}
