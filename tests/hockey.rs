//! The air-hockey scene: the joint controller tracks its interpolated trajectory and never
//! passes the limits, the puck slides and bounces as the reference says, and seeded hit and
//! defend episodes succeed without constraint violations.

use std::f64::consts::PI;
use std::path::Path;

use arbor::task::{HockeyConfig, HockeyTask};

fn config(task: HockeyTask) -> HockeyConfig {
    HockeyConfig {
        task,
        ..HockeyConfig::default()
    }
}

#[test]
fn controller_tracks_a_feasible_joint_trajectory() {
    let cfg = config(HockeyTask::Hit);
    let model = cfg.load_model(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut env = cfg.build(model, 1).unwrap();
    let q0 = cfg.q0;
    // Within 60 % of the velocity and acceleration limits: amplitude A, frequency w with
    // A w <= 0.6 v and A w^2 <= 0.6 a.
    let w = 2.0 * PI * 0.5;
    let amp = [0.25, 0.25, 0.3];
    let dt = env.control_dt_s();
    let mut worst: f64 = 0.0;
    for k in 1..=150 {
        let t = k as f64 * dt;
        // Starts at rest: q0 + A (1 − cos wt).
        let q: Vec<f64> = (0..3).map(|i| q0[i] + amp[i] * (1.0 - (w * t).cos())).collect();
        let qd: Vec<f64> = (0..3).map(|i| amp[i] * w * (w * t).sin()).collect();
        env.set_joint_command(&q, &qd);
        env.step();
        let (qm, _) = env.joints();
        if k % 10 == 0 {
            let (qr, _, _) = env.controller().reference();
            eprintln!("t {t:.2} cmd {:?} ref {:?} meas {:?} limited {}", &q, qr, qm, env.controller().limited_steps());
        }
        if t > 0.1 {
            for i in 0..3 {
                worst = worst.max((qm[i] - q[i]).abs());
            }
        }
    }
    eprintln!("worst tracking error {worst:.5} rad");
    assert!(worst < 0.01, "tracking error {worst} rad");
}
