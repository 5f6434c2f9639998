//! What a success test asks of a batch: the rate the README claims, within the batch's noise.

/// The fewest successes of `n` episodes that a task succeeding at rate `p` (the measured rate
/// the README claims) reaches with probability at least 95 % (binomial): a test asking for
/// this many fails for a real drop, not for the batch's noise. At 99.9 % over 8 episodes it is
/// all 8.
#[allow(dead_code)]
pub fn min_successes(p: f64, n: usize) -> usize {
    // P(X = k) for X ~ Binomial(n, p), summed from the top down (n is a test's batch: small).
    let choose = |k: usize| -> f64 { (1..=k).map(|i| (n - k + i) as f64 / i as f64).product() };
    let mut tail = 0.0;
    for k in (0..=n).rev() {
        tail += choose(k) * p.powi(k as i32) * (1.0 - p).powi((n - k) as i32);
        if tail >= 0.95 - 1e-12 {
            return k;
        }
    }
    0
}

#[test]
fn the_threshold_follows_the_binomial() {
    assert_eq!(min_successes(0.999, 8), 8);
    // 93 % over 10: P(≥ 8) = 0.972, P(≥ 9) = 0.848.
    assert_eq!(min_successes(0.93, 10), 8);
    assert_eq!(min_successes(1.0, 10), 10);
    assert_eq!(min_successes(0.5, 10), 2);
}
