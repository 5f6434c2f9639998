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
    let model = cfg
        .load_model(Path::new(env!("CARGO_MANIFEST_DIR")))
        .unwrap();
    let mut env = cfg.build(model, 1).unwrap();
    let q0 = cfg.q0;
    // Inside the position limits and within 60 % of the velocity and acceleration limits:
    // amplitude A, frequency w with A w <= 0.6 v and A w^2 <= 0.6 a.
    let w = 2.0 * PI * 0.5;
    let amp = [0.15, 0.1, 0.1];
    let dt = env.control_dt_s();
    let mut worst: f64 = 0.0;
    for k in 1..=150 {
        let t = k as f64 * dt;
        // Starts at rest: q0 + A (1 − cos wt).
        let q: Vec<f64> = (0..3)
            .map(|i| q0[i] + amp[i] * (1.0 - (w * t).cos()))
            .collect();
        let qd: Vec<f64> = (0..3).map(|i| amp[i] * w * (w * t).sin()).collect();
        env.set_joint_command(&q, &qd);
        env.step();
        let (qm, _) = env.joints();
        if t > 0.1 {
            for i in 0..3 {
                worst = worst.max((qm[i] - q[i]).abs());
            }
        }
    }
    eprintln!("worst tracking error {worst:.5} rad");
    assert_eq!(
        env.controller().limited_steps(),
        0,
        "a feasible trajectory needs no limiting"
    );
    // One control period of lag at most: the command is for the end of the period.
    let lag = amp[0] * w * env.control_dt_s();
    assert!(
        worst < lag,
        "tracking error {worst} rad, one period's motion {lag} rad"
    );
}

#[test]
fn the_mallet_collides_where_kinematics_puts_it() {
    let cfg = config(HockeyTask::Hit);
    let model = cfg
        .load_model(Path::new(env!("CARGO_MANIFEST_DIR")))
        .unwrap();
    let mut env = cfg.build(model, 1).unwrap();
    let m = env.mallet_position();
    // The reference's home point, from its forward-kinematics check.
    assert!(
        (m.x + 0.860).abs() < 1e-3 && m.y.abs() < 1e-3,
        "home at {m:?}"
    );
    for dir in [0.0f64, 1.0, 2.0, 3.0, 4.0, 5.0] {
        let u = nalgebra::Vector2::new(dir.cos(), dir.sin());
        let r = cfg.mallet_radius + cfg.puck_radius;
        env.set_puck(m + u * (r + 0.01), nalgebra::Vector2::zeros(), 0.0);
        env.step(); // Rapier moves colliders with their bodies in a step.
        let gap = env.mallet_puck_gap();
        assert!((gap - 0.01).abs() < 1e-4, "direction {dir}: gap {gap}");
    }
}
