//! The air-hockey scene: the joint controller tracks its interpolated trajectory and never
//! passes the limits, the puck slides and bounces as the reference says, and seeded hit and
//! defend episodes succeed without constraint violations.

use std::f64::consts::PI;
use std::path::Path;

use arbor::task::{HockeyConfig, HockeyTask};

use crate::claim::min_successes;

fn config(task: HockeyTask) -> HockeyConfig {
    HockeyConfig {
        task,
        ..HockeyConfig::default()
    }
}

#[test]
fn controller_tracks_a_feasible_joint_trajectory() {
    // The PD chain alone: this path takes the mallet toward the home rim, where the safety
    // filter (tested below) would brake it.
    let mut cfg = config(HockeyTask::Hit);
    cfg.safety.filter = false;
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

fn scene(task: HockeyTask, seed: u64) -> (HockeyConfig, arbor::task::HockeyEnv) {
    let cfg = config(task);
    let model = cfg
        .load_model(Path::new(env!("CARGO_MANIFEST_DIR")))
        .unwrap();
    let env = cfg.build(model, seed).unwrap();
    (cfg, env)
}

/// Runs `seconds` of the scene with the arm holding still at home.
fn coast(env: &mut arbor::task::HockeyEnv, seconds: f64) {
    let steps = (seconds / env.control_dt_s()).round() as usize;
    for _ in 0..steps {
        env.step();
    }
}

use nalgebra::Vector2;

#[test]
fn the_puck_decays_at_the_reference_rates() {
    // The reference's fitted decay: 0.2125 /s along x, 0.2562 /s along y.
    let (_, mut env) = scene(HockeyTask::Hit, 1);
    env.set_puck(Vector2::new(-0.5, 0.0), Vector2::new(1.0, 0.0), 0.0);
    coast(&mut env, 1.0);
    let v = env.puck_velocity();
    let want = (-0.2125f64).exp();
    assert!(
        (v.x - want).abs() < 0.005 * want,
        "vx {} against {want}",
        v.x
    );

    let (_, mut env) = scene(HockeyTask::Hit, 1);
    env.set_puck(Vector2::new(0.0, -0.4), Vector2::new(0.0, 0.5), 0.0);
    coast(&mut env, 1.0);
    let v = env.puck_velocity();
    let want = 0.5 * (-0.2562f64).exp();
    assert!(
        (v.y - want).abs() < 0.005 * want,
        "vy {} against {want}",
        v.y
    );
}

#[test]
fn a_side_rim_returns_079_of_the_normal_speed_and_keeps_the_tangential() {
    let (_, mut env) = scene(HockeyTask::Hit, 1);
    let (vx0, vy0) = (0.3, 1.5);
    env.set_puck(Vector2::new(0.3, 0.3), Vector2::new(vx0, vy0), 0.0);
    coast(&mut env, 0.4);
    let t = env.now();
    let v = env.puck_velocity();
    // Decay and the rim's restitution both scale a component, so they commute.
    let want_y = -0.79 * vy0 * (-0.2562 * t).exp();
    let want_x = vx0 * (-0.2125 * t).exp();
    assert!(
        (v.y - want_y).abs() < 0.02 * want_y.abs(),
        "vy {} against {want_y}",
        v.y
    );
    assert!(
        (v.x - want_x).abs() < 0.01 * want_x,
        "vx {} against {want_x}",
        v.x
    );
}

/// Where the simulated puck is after `seconds`, and where the skills' model predicts it.
fn simulated_and_predicted(
    p: Vector2<f64>,
    v: Vector2<f64>,
    seconds: f64,
) -> (Vector2<f64>, Vector2<f64>) {
    let (_, mut env) = scene(HockeyTask::Hit, 1);
    env.set_puck(p, v, 0.0);
    let predicted = env.puck_model().predict(p, v, 0.001, seconds);
    coast(&mut env, seconds);
    (env.puck_position(), predicted.last().unwrap().p)
}

#[test]
fn the_puck_model_predicts_the_simulated_puck_off_rims_and_goal_posts() {
    // Off the far side rim and the opponent's end rim beside its goal.
    let (sim, pred) = simulated_and_predicted(Vector2::new(0.2, 0.0), Vector2::new(1.5, 1.2), 1.0);
    assert!(
        (sim - pred).norm() < 0.01,
        "side and end rim: simulated {sim:?}, predicted {pred:?}"
    );
    // Onto the edge of the opponent's goal post (centre 0.11 m off the axis, between the
    // mouth's free width 0.093 and the post at 0.125): it bounces off along the line from the
    // post's corner to its centre, back into the table and across the axis, neither into the
    // goal nor straight back as off a flat rim.
    let p0 = Vector2::new(0.5, 0.11);
    let (sim, pred) = simulated_and_predicted(p0, Vector2::new(2.0, 0.0), 0.6);
    assert!(
        sim.x < 0.9 && sim.y < 0.0,
        "the post turns the puck across: {sim:?}"
    );
    assert!(
        (sim - pred).norm() < 0.02,
        "goal post: simulated {sim:?}, predicted {pred:?}"
    );
}

#[test]
fn the_mallet_returns_043_of_a_head_on_puck() {
    // 0.43: the challenge's MuJoCo mallet contact (solref 0.02 0.3), measured there.
    let (_, mut env) = scene(HockeyTask::Hit, 1);
    let home = env.mallet_position();
    env.set_puck(home + Vector2::new(0.4, 0.0), Vector2::new(-1.0, 0.0), 0.0);
    coast(&mut env, 0.8);
    let t = env.now();
    let v = env.puck_velocity();
    let want = 0.43 * (-0.2125 * t).exp();
    assert!((v.x - want).abs() < 0.05, "rebound {} against {want}", v.x);
    assert!(
        v.y.abs() < 1e-3,
        "a head-on rebound stays on the line: vy {}",
        v.y
    );
}

#[test]
fn impossible_commands_never_take_the_arm_past_the_limits() {
    let (_, mut env) = scene(HockeyTask::Hit, 1);
    let model = env.model().clone();
    let dt = env.control_dt_s();
    for k in 0..150 {
        // Far beyond every position limit and 10x every velocity limit, flipping sides.
        let s = if (k / 25) % 2 == 0 { 1.0 } else { -1.0 };
        let q: Vec<f64> = model
            .bodies
            .iter()
            .map(|b| s * 3.0 * b.limits.upper)
            .collect();
        let qd: Vec<f64> = model
            .bodies
            .iter()
            .map(|b| s * 10.0 * b.limits.velocity)
            .collect();
        env.set_joint_command(&q, &qd);
        env.step();
        let (qm, qdm) = env.joints();
        for (i, b) in model.bodies.iter().enumerate() {
            assert!(
                qm[i].abs() <= 0.95 * b.limits.upper,
                "t {:.2}: q{i} {}",
                k as f64 * dt,
                qm[i]
            );
            assert!(
                qdm[i].abs() <= 0.95 * b.limits.velocity,
                "t {:.2}: qd{i} {}",
                k as f64 * dt,
                qdm[i]
            );
        }
    }
    // Joint commands bypass the mallet's workspace, but not the safety filter below them: no
    // kind trips, the mallet included.
    assert_eq!(env.violations(), [false; 4]);
    assert!(env.controller().limited_steps() > 0);
    assert!(env.controller().safety().unwrap().interventions() > 0);
    // A non-finite command is refused and counted, and ends the episode as a fault.
    assert!(!env.set_joint_command(&[f64::NAN, 0.0, 0.0], &[0.0; 3]));
    assert_eq!(env.commands_refused(), 1);
    let why = arbor::task::Scene::fault(&env).unwrap();
    assert!(
        matches!(why, arbor::task::Fault::Command(m) if m.starts_with("non-finite joint command")),
        "{why:?}"
    );
}

#[test]
fn mallet_commands_at_speed_into_a_bound_never_leave_the_table() {
    // A leaf's path running straight through the side and the home end at 1 m/s: the scene
    // brakes the mallet before each bound and slides it along, so the challenge's counter (the
    // mallet centre inside the table) never trips.
    for dir in [
        Vector2::new(0.0, 1.0),
        Vector2::new(0.3, -1.0),
        Vector2::new(-1.0, 0.2),
    ] {
        let (_, mut env) = scene(HockeyTask::Hit, 1);
        let dt = env.control_dt_s();
        let v = dir.normalize();
        let mut p = env.mallet_position();
        for _ in 0..75 {
            p += v * dt;
            env.command_mallet(p, v);
            env.step();
        }
        assert_eq!(env.violations(), [false; 4], "toward {dir:?}");
        // And it got there: on the bound the path ran into, not stopped short.
        let ([x_min, _], y_max) = env.workspace();
        let m = env.mallet_position();
        let on_bound = (m.y.abs() - y_max).abs() < 0.02 || (m.x - x_min).abs() < 0.02;
        assert!(on_bound, "toward {dir:?}: mallet at {m:?}");
    }
}

fn run(tree: &str, seed: u64, n: usize) -> Vec<arbor::run::EpisodeOf<arbor::task::HockeyEnv>> {
    run_in(tree, &[], seed, n)
}

/// `run` with `--world` overrides.
fn run_in(
    tree: &str,
    world: &[&str],
    seed: u64,
    n: usize,
) -> Vec<arbor::run::EpisodeOf<arbor::task::HockeyEnv>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    arbor::run::load_hockey(&root.join(tree), world)
        .unwrap_or_else(|e| panic!("{e}"))
        .episodes(seed, n, 2)
        .unwrap()
}

#[test]
fn seeded_hits_score_without_violations() {
    let eps = run("trees/hockey_hit.yaml", 3, 10);
    let scored = eps.iter().filter(|e| e.success).count();
    // The README's 100 %.
    assert!(scored >= min_successes(1.0, 10), "{scored}/10 scored");
    assert!(eps.iter().all(|e| e.outcome.violations.is_empty()));
    // Scored means through the opponent's goal mouth.
    for e in eps.iter().filter(|e| e.success) {
        let [x, y, _] = e.final_positions[0].1;
        assert!(x > 0.974 && y.abs() < 0.125, "scored at ({x}, {y})");
    }
}

#[test]
fn a_sliding_puck_is_struck_where_it_will_be() {
    // Pucks sliding at 0.1-0.3 m/s in any heading. The hit meets each where the puck model
    // predicts it at the contact, along the normal that sends it to the aim with its own
    // velocity added. (Planned on the puck as if at rest, the approach chased it: re-aimed
    // every period, it never struck.) Some pucks slide out of reach before a strike fits.
    let eps = run_in("trees/hockey_hit.yaml", &["hit_speed=[0.1, 0.3]"], 11, 20);
    let scored = eps.iter().filter(|e| e.success).count();
    // docs/hockey.md's rate on sliding starts.
    assert!(
        scored >= min_successes(0.83, 20),
        "{scored}/20 sliding pucks scored"
    );
    assert!(eps.iter().all(|e| e.outcome.violations.is_empty()));
    for e in eps.iter().filter(|e| e.success) {
        let [x, y, _] = e.final_positions[0].1;
        assert!(x > 0.974 && y.abs() < 0.125, "scored at ({x}, {y})");
    }
}

/// Ten seeded defends of `tree`: at least `rate` of them stopped, each where the defend rule
/// says (in the own half, −0.8 < x ≤ −0.2), none breaking a constraint.
fn assert_defends(tree: &str, rate: f64) {
    assert_defends_in(tree, &[], rate);
}

/// `assert_defends` with `--world` overrides.
fn assert_defends_in(tree: &str, world: &[&str], rate: f64) {
    let eps = run_in(tree, world, 3, 10);
    let stopped = eps.iter().filter(|e| e.success).count();
    assert!(
        stopped >= min_successes(rate, 10),
        "{tree}: {stopped}/10 stopped"
    );
    assert!(eps.iter().all(|e| e.outcome.violations.is_empty()));
    for e in eps.iter().filter(|e| e.success) {
        let [x, _, _] = e.final_positions[0].1;
        assert!(-0.8 < x && x <= -0.2, "{tree}: stopped at x {x}");
    }
}

#[test]
fn seeded_defends_stop_the_puck_in_the_own_half_without_violations() {
    // The README's 93.0 %.
    assert_defends("trees/hockey_defend.yaml", 0.93);
}

#[test]
fn defend_meets_a_puck_its_camera_sees_late() {
    // Four periods (80 ms) of latency, the served puck 10 cm or more behind the observation:
    // 90 % on seed 300's 100 (docs/reliability.md; 9 % when the leaf met the puck where it
    // was seen).
    assert_defends_in(
        "trees/hockey_defend.yaml",
        &["faults.latency_periods=4"],
        0.90,
    );
}

#[test]
fn defend_plans_from_the_puck_not_from_a_noisy_camera() {
    // 5 mm of observation noise: the belief rides the observed velocity from period to period.
    // 901 of 1,000 on seed 301 (841 when each noisy observation was planned from).
    assert_defends_in(
        "trees/hockey_defend.yaml",
        &["faults.obs_noise_m=0.005"],
        0.90,
    );
}

#[test]
fn the_reactive_defend_stops_the_puck_as_the_plain_one_does() {
    // DAgger's expert plans every period; it must still be the expert it stands for: 92.0 % on
    // seed 0's 1,000 (docs/learned.md), the plain tree's 93 %.
    assert_defends("trees/hockey_defend_reactive.yaml", 0.92);
}

#[test]
fn the_same_seed_gives_the_same_hockey_episode() {
    let a = run("trees/hockey_defend.yaml", 9, 2);
    let b = run("trees/hockey_defend.yaml", 9, 2);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.ticks, y.ticks);
        assert_eq!(
            x.final_positions[0].1.map(f64::to_bits),
            y.final_positions[0].1.map(f64::to_bits)
        );
    }
}

/// The safety filter's argument (docs/safety.md) needs the feed-forward of any reference the
/// limiter and the filter allow — every acceleration within its bound, every velocity within
/// 90 % of its limit, anywhere in the joint box — to fit inside the torque limits with room
/// for the PD's correction. Checked on a grid over the box, velocities at their corners.
#[test]
fn every_allowed_reference_leaves_torque_for_tracking() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = arbor::robot::Model::from_urdf(&root.join("robots/planar_3dof.urdf")).unwrap();
    let c = HockeyConfig::default();
    let f = c.pd.limit_fraction;
    let acc: Vec<f64> = c.pd.acceleration_limits.iter().map(|a| f * a).collect();
    let base = nalgebra::Isometry3::translation(c.robot_base[0], c.robot_base[1], c.robot_base[2]);
    let mut worst = [0.0f64; 3];
    let steps = 12;
    let at = |lo: f64, hi: f64, k: usize| lo + (hi - lo) * k as f64 / steps as f64;
    for i in 0..=steps {
        for j in 0..=steps {
            for k in 0..=steps {
                let b = &model.bodies;
                let q = [
                    f * at(b[0].limits.lower, b[0].limits.upper, i),
                    f * at(b[1].limits.lower, b[1].limits.upper, j),
                    f * at(b[2].limits.lower, b[2].limits.upper, k),
                ];
                let poses = model.forward(&base, &q);
                let m = model.mass_matrix(&poses);
                for corner in 0..8 {
                    let qd: Vec<f64> = (0..3)
                        .map(|n| {
                            let s = if corner >> n & 1 == 1 { 1.0 } else { -1.0 };
                            s * f * b[n].limits.velocity
                        })
                        .collect();
                    let bias = model.bias_torques(&poses, &qd, &arbor::robot::GRAVITY);
                    for r in 0..3 {
                        let inertial: f64 = (0..3).map(|s| m[(r, s)].abs() * acc[s]).sum();
                        worst[r] = worst[r].max(inertial + bias[r].abs());
                    }
                }
            }
        }
    }
    for (r, worst) in worst.iter().enumerate() {
        let limit = model.bodies[r].limits.effort;
        // At most half the limit: the other half is the PD's.
        assert!(
            *worst < 0.5 * limit,
            "joint {r}: feed-forward up to {worst:.1} N m of {limit}"
        );
        eprintln!("joint {r}: feed-forward at most {worst:.1} N m of {limit} N m");
    }
}

#[test]
fn the_mallet_goes_home_round_a_puck_in_its_way_never_through_it() {
    // The mallet off to one side, a puck at rest on the straight line home: `ready` goes round
    // it. (It went straight, and after a push out of a corner carried the puck into the goal.)
    let (_, mut env) = scene(HockeyTask::Hit, 1);
    let home = env.home();
    let away = home + Vector2::new(0.3, -0.3);
    let steps = 50;
    for k in 1..=steps {
        // A rest-to-rest cubic there in a second.
        let s = k as f64 / steps as f64;
        let p = home + (away - home) * (3.0 * s * s - 2.0 * s * s * s);
        let v = (away - home) * (6.0 * s - 6.0 * s * s);
        env.command_mallet(p, v);
        env.step();
    }
    coast(&mut env, 0.5);
    let puck = (env.mallet_position() + home) * 0.5;
    env.set_puck(puck, Vector2::zeros(), 0.0);
    let registry = arbor::skills::hockey_registry();
    let plan = arbor::bt::Loader::new(&registry)
        .plan_str(
            "ready.yaml",
            "version: 1\ntask: hockey\ntree:\n  ready: {}\n",
        )
        .unwrap();
    let mut tree = plan.build(&registry).unwrap();
    let mut status = arbor::bt::Status::Running;
    for _ in 0..150 {
        status = tree.tick(&mut env);
        env.step();
        assert!(
            env.mallet_puck_gap() > 0.0,
            "the mallet touched the puck at t = {:.2} s",
            env.now()
        );
        if status != arbor::bt::Status::Running {
            break;
        }
    }
    assert_eq!(status, arbor::bt::Status::Success);
    assert!((env.mallet_position() - home).norm() < 0.01);
    assert!((env.puck_position() - puck).norm() < 1e-3, "the puck moved");
}

/// One served puck at `p` moving at `v`, defended by `tree` until the serve ends (3 s at most):
/// where and how the puck was moving when the mallet first touched it, and the outcome.
fn defend_one(
    tree: &str,
    p: Vector2<f64>,
    v: Vector2<f64>,
) -> (
    Option<(Vector2<f64>, Vector2<f64>)>,
    Option<arbor::task::ServeOutcome>,
) {
    defend_one_in(HockeyTask::Defend, tree, p, v, 150)
}

/// `defend_one` in a scene of `task`, for at most `ticks` control periods: the first serve's
/// outcome.
fn defend_one_in(
    task: HockeyTask,
    tree: &str,
    p: Vector2<f64>,
    v: Vector2<f64>,
    ticks: usize,
) -> (
    Option<(Vector2<f64>, Vector2<f64>)>,
    Option<arbor::task::ServeOutcome>,
) {
    let (_, mut env) = scene(task, 1);
    env.set_puck(p, v, 0.0);
    let registry = arbor::skills::hockey_registry();
    let plan = arbor::bt::Loader::new(&registry)
        .plan_str("defend.yaml", tree)
        .unwrap();
    let mut tree = plan.build(&registry).unwrap();
    let mut touch = None;
    // The puck as it moved before the step that brought the touch.
    let mut before = (env.puck_position(), env.puck_velocity());
    for _ in 0..ticks {
        tree.tick(&mut env);
        env.step();
        // Within 5 mm at the period's end: the contact's impulse parts them within the period.
        if touch.is_none() && env.mallet_puck_gap() <= 0.005 {
            touch = Some(before);
        }
        before = (env.puck_position(), env.puck_velocity());
        if !env.outcomes().is_empty() {
            break;
        }
    }
    (touch, env.outcomes().first().copied())
}

#[test]
fn a_fast_shot_at_the_goal_is_caught_on_its_way_in() {
    // 2.2 m/s at the goal mouth's edge (seed 601's play, episode 28): the catch planned at the
    // serve was dropped 0.2 s before it, when a re-plan could no longer fit it (a move takes
    // 0.15 s at least) and took one after the post instead; the puck came off the post into
    // the mallet and then into the goal.
    let tree = "version: 1\ntask: hockey\ntree:\n  defend: { x_catch: -0.3 }\n";
    let (touch, outcome) = defend_one(tree, Vector2::new(0.551, 0.104), Vector2::new(-2.15, -0.31));
    let (p, v) = touch.expect("the mallet never met the puck");
    assert!(
        v.x < -1.0 && p.x > -0.85,
        "first met at {p:?} moving {v:?}: not on its way in"
    );
    assert_ne!(outcome, Some(arbor::task::ServeOutcome::Conceded));
}

#[test]
fn a_play_s_defend_lets_a_puck_go_that_comes_back_off_the_end_rim() {
    // 2.8 m/s into the corner beside the goal (seed 601's play, episode 73): the only catch
    // left is of the puck coming back off the end rim, moving away from the goal. The
    // defend task's leaf takes it (to stop the puck in the own half); braked a little too
    // hard, the puck goes back at the goal with the mallet now on its far side. With
    // `rebounds: false` (the plays) the mallet never meets a puck moving away from the goal.
    let (p0, v0) = (Vector2::new(0.531, -0.344), Vector2::new(-2.683, 0.904));
    let play = "version: 1\ntask: hockey\ntree:\n  defend: { x_catch: -0.3, rebounds: false }\n";
    let (touch, outcome) = defend_one(play, p0, v0);
    if let Some((p, v)) = touch {
        assert!(v.x < 0.0, "met at {p:?} moving {v:?}, away from the goal");
    }
    assert_ne!(outcome, Some(arbor::task::ServeOutcome::Conceded));
    let task = "version: 1\ntask: hockey\ntree:\n  defend: { x_catch: -0.3 }\n";
    let (touch, _) = defend_one(task, p0, v0);
    let (p, v) = touch.expect("the defend task's leaf never met the puck");
    assert!(v.x > 0.0, "met at {p:?} moving {v:?}: not on its way out");
}

#[test]
fn a_slow_puck_drifting_into_the_goal_is_blocked_not_left() {
    // A catch that left the puck at 0.08 m/s, 0.2 m before the mouth and sliding toward it
    // (seed 601's play, episode 360): slower than 0.1 m/s, the defend took it as stopped and
    // the mallet went home, where the puck passed it 1.4 cm clear, into the goal. The play's
    // `puck_heading_in` sees it (the puck model, 5 s ahead) and the defend blocks it.
    let (p0, v0) = (Vector2::new(-0.77, -0.15), Vector2::new(-0.08, 0.05));
    let (_, mut env) = scene(HockeyTask::Play, 1);
    env.set_puck(p0, v0, 0.0);
    let registry = arbor::skills::hockey_registry();
    let condition = |env: &mut arbor::task::HockeyEnv| {
        let plan = arbor::bt::Loader::new(&registry)
            .plan_str(
                "in.yaml",
                "version: 1\ntask: hockey\ntree:\n  puck_heading_in: {}\n",
            )
            .unwrap();
        plan.build(&registry).unwrap().tick(env)
    };
    assert_eq!(condition(&mut env), arbor::bt::Status::Success);
    env.set_puck(Vector2::new(-0.5, 0.3), Vector2::new(-0.08, 0.05), 0.0);
    assert_eq!(condition(&mut env), arbor::bt::Status::Failure);
    let tree = "version: 1\ntask: hockey\ntree:\n  defend: { x_catch: -0.3, rebounds: false }\n";
    let (touch, outcome) = defend_one_in(HockeyTask::Play, tree, p0, v0, 400);
    assert!(touch.is_some(), "the mallet never met the puck");
    assert_ne!(outcome, Some(arbor::task::ServeOutcome::Conceded));
}

#[test]
fn mallet_ik_reaches_the_workspace_from_any_posture() {
    // Seeds from the home posture and the corners of the joint box (where a learned leaf may
    // leave the command); targets wherever in the commanded workspace a posture inside the
    // bounds puts the mallet, so each is reachable. Each solution puts the mallet on its
    // target by the model's forward kinematics (checked against Pinocchio elsewhere).
    let (cfg, env) = scene(HockeyTask::Hit, 1);
    let model = env.model().clone();
    let frame = model.frame(&cfg.mallet_frame).unwrap().clone();
    let base =
        nalgebra::Isometry3::translation(cfg.robot_base[0], cfg.robot_base[1], cfg.robot_base[2]);
    let mallet_at = |q: &[f64]| {
        let p = model
            .frame_pose(&model.forward(&base, q), &frame)
            .translation
            .vector;
        nalgebra::Vector2::new(p.x, p.y)
    };
    let f = cfg.pd.limit_fraction;
    let bound = |i: usize, s: f64| {
        let b = &model.bodies[i].limits;
        f * (b.lower + (b.upper - b.lower) * s)
    };
    let mut seeds: Vec<Vec<f64>> = vec![cfg.q0.to_vec()];
    for corner in 0..8 {
        seeds.push((0..3).map(|i| bound(i, (corner >> i & 1) as f64)).collect());
    }
    let ([x_min, x_max], y_max) = env.workspace();
    let mut targets = Vec::new();
    for k in 0..9usize.pow(3) {
        let q: Vec<f64> = (0..3)
            .map(|i| {
                bound(
                    i,
                    0.05 + 0.9 * ((k / 9usize.pow(i as u32)) % 9) as f64 / 8.0,
                )
            })
            .collect();
        let p = mallet_at(&q);
        if p.x >= x_min && p.x <= x_max && p.y.abs() <= y_max {
            targets.push(p);
        }
    }
    assert!(targets.len() > 50, "{} targets", targets.len());
    let mut worst: f64 = 0.0;
    for seed in &seeds {
        for p in &targets {
            let q = env.mallet_ik(p, Some(seed));
            let miss = (mallet_at(&q) - p).norm();
            // A millimetre: at full stretch (the singular posture) the descent is slow.
            assert!(miss < 1e-3, "from {seed:?} to {p:?}: {miss} m off");
            worst = worst.max(miss);
        }
    }
    eprintln!("worst IK miss {worst:.2e} m");
}

#[test]
fn a_reference_past_the_reach_is_the_nearest_point_the_arm_reaches() {
    // The workspace box's far corner is past the arm's stretch (by about 10 cm). A command
    // there leaves a reference the arm can follow: the point its IK answer puts the mallet,
    // from which every later move is planned.
    let (_, mut env) = scene(HockeyTask::Hit, 1);
    let ([_, x_max], y_max) = env.workspace();
    let corner = nalgebra::Vector2::new(x_max, -y_max);
    let (reach, miss) = env.mallet_reach(&corner);
    assert!(miss > 0.05, "the corner is {miss} m out of reach");
    for _ in 0..100 {
        env.command_mallet(corner, nalgebra::Vector2::zeros());
        env.step();
    }
    let (r, _) = env.mallet_reference();
    let off = (corner - r).norm();
    assert!(
        off < miss + 0.005,
        "reference {r:?} {off} m from the corner, the nearest reach {reach:?} {miss} m"
    );
    assert!(
        env.mallet_reach(&r).1 < 1e-4,
        "reference {r:?} out of reach"
    );
    // And the arm is there.
    assert!((env.mallet_position() - r).norm() < 0.01);
}

#[test]
fn an_expert_in_shadow_plans_from_the_learner_s_reference() {
    // DAgger: the scripted hockey leaves plan from the reference last commanded, so the
    // expert's tick must start from the learner's, not from where its own last command went.
    use arbor::learn::PolicyScene;
    let (_, mut env) = scene(HockeyTask::Defend, 1);
    let home = env.home();
    env.command_mallet(
        home + nalgebra::Vector2::new(0.1, 0.1),
        nalgebra::Vector2::zeros(),
    );
    let expert_own = PolicyScene::command_state(&env);
    env.command_mallet(
        home + nalgebra::Vector2::new(0.1, -0.1),
        nalgebra::Vector2::zeros(),
    );
    let learner = env.mallet_reference();
    let start = PolicyScene::shadow_command(&env, &expert_own);
    PolicyScene::restore_command(&mut env, &start);
    assert_eq!(env.mallet_reference(), learner);
}

#[test]
fn puck_at_x_is_where_and_when_the_simulated_puck_crosses_the_line_after_a_rim() {
    use arbor::learn::PolicyScene;
    let (f, comps) = arbor::task::HockeyEnv::feature("puck_at_x-0.6", &Default::default()).unwrap();
    assert_eq!(
        comps,
        [
            "puck_at_x-0.6.y",
            "puck_at_x-0.6.vx",
            "puck_at_x-0.6.vy",
            "puck_at_x-0.6.t"
        ]
    );
    // Toward the own end and off the side rim on the way (y reaches the rim near x = 0).
    let (_, mut env) = scene(HockeyTask::Defend, 1);
    env.set_puck(Vector2::new(0.6, 0.1), Vector2::new(-2.2, 1.4), 0.0);
    let mut seen = Vec::new();
    PolicyScene::observe(&env, &f, &mut seen).unwrap();
    let t0 = env.now();
    let mut crossed = None;
    while env.now() - t0 < 2.0 {
        env.step();
        if env.puck_position().x <= -0.6 {
            crossed = Some((env.now() - t0, env.puck_position(), env.puck_velocity()));
            break;
        }
    }
    let (t, p, v) = crossed.expect("the puck crosses x = -0.6 within 2 s");
    assert!(v.y < 0.0, "it bounced off the rim on the way: {v:?}");
    let dt = env.control_dt_s();
    // The simulation is seen once a period, so it crosses within the period before `t`.
    assert!(
        f64::from(seen[3]) > t - dt - 0.005 && f64::from(seen[3]) <= t + 0.005,
        "predicted at {} s, simulated within ({}, {t}] s",
        seen[3],
        t - dt
    );
    // Within the period the puck moves about 6 cm along the line, 2.5 cm across it.
    assert!(
        (f64::from(seen[0]) - p.y).abs() < v.y.abs() * dt + 0.01,
        "y {} against {}",
        seen[0],
        p.y
    );
    let pv = Vector2::new(f64::from(seen[1]), f64::from(seen[2]));
    assert!(
        (pv - v).norm() < 0.03 * v.norm(),
        "velocity {pv:?} against {v:?}"
    );

    // Leaving for the opponent's end: no crossing, the puck's state now and t = 3 s.
    let (_, mut env) = scene(HockeyTask::Defend, 1);
    env.set_puck(Vector2::new(-0.2, 0.15), Vector2::new(1.0, 0.3), 0.0);
    let mut seen = Vec::new();
    PolicyScene::observe(&env, &f, &mut seen).unwrap();
    assert_eq!(seen[3], 3.0);
    assert!((f64::from(seen[0]) - 0.15).abs() < 1e-6 && (f64::from(seen[1]) - 1.0).abs() < 1e-6);

    let err = arbor::task::HockeyEnv::feature("puck_at_xabc", &Default::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("puck_at_x-0.6"), "{err}");
}

#[test]
fn mallet_to_puck_line_is_the_mallet_s_place_in_the_frame_of_the_puck_s_motion() {
    use arbor::learn::PolicyScene;
    let (f, comps) =
        arbor::task::HockeyEnv::feature("mallet_to_puck_line", &Default::default()).unwrap();
    assert_eq!(
        comps,
        ["mallet_to_puck_line.along", "mallet_to_puck_line.across"]
    );
    let (_, mut env) = scene(HockeyTask::Defend, 1);
    let (m, _) = env.mallet_reference();
    // Moving toward the own end 2 cm to the mallet's right as the puck sees it (+y is the
    // puck's right when it heads along -x), 50 cm away; then the same line at 45°.
    for (dir, right) in [
        (Vector2::new(-1.0, 0.0), Vector2::new(0.0, 1.0)),
        (
            Vector2::new(-1.0, -1.0).normalize(),
            Vector2::new(-1.0, 1.0).normalize(),
        ),
    ] {
        let p = m - dir * 0.5 + right * 0.02;
        env.set_puck(p, dir * 2.0, 0.0);
        let mut seen = Vec::new();
        PolicyScene::observe(&env, &f, &mut seen).unwrap();
        assert!((f64::from(seen[0]) - 0.5).abs() < 1e-5, "along {}", seen[0]);
        // The mallet is on the puck's left by the 2 cm the puck is to its right.
        assert!(
            (f64::from(seen[1]) - 0.02).abs() < 1e-5,
            "across {}",
            seen[1]
        );
    }
    // A resting puck has no line.
    env.set_puck(m + Vector2::new(0.3, 0.4), Vector2::zeros(), 0.0);
    let mut seen = Vec::new();
    PolicyScene::observe(&env, &f, &mut seen).unwrap();
    assert!(
        (f64::from(seen[0]) - 0.5).abs() < 1e-5 && seen[1] == 0.0,
        "{seen:?}"
    );
}

#[test]
fn a_late_camera_s_puck_is_estimated_where_the_puck_is_now() {
    // Three periods (60 ms) of latency: the observation is where the puck was; the estimate,
    // the puck model run over the observation's age, must be where the simulated puck is,
    // side-rim bounces of the served pucks included.
    let mut cfg = config(HockeyTask::Defend);
    cfg.faults.latency_periods = 3;
    let model = cfg
        .load_model(Path::new(env!("CARGO_MANIFEST_DIR")))
        .unwrap();
    let (mut worst_seen, mut worst_estimate): (f64, f64) = (0.0, 0.0);
    let mut bounces = 0;
    for seed in 0..8 {
        let mut env = cfg.build(model.clone(), seed).unwrap();
        assert!((env.observation_age_s() - 3.0 * env.control_dt_s()).abs() < 1e-12);
        coast(&mut env, 0.2);
        while env.true_puck_position().x > -0.6 && env.now() < 3.0 {
            let vy = env.true_puck_velocity().y;
            env.step();
            let (truth, truth_v) = (env.true_puck_position(), env.true_puck_velocity());
            bounces += usize::from(vy * truth_v.y < 0.0);
            let (p, v) = env.puck_estimate();
            worst_seen = worst_seen.max((env.puck_observation().0 - truth).norm());
            worst_estimate = worst_estimate.max((p - truth).norm());
            assert!(
                (v - truth_v).norm() < 0.05 * truth_v.norm() + 0.01,
                "seed {seed}: velocity {v:?} against {truth_v:?} at t = {:.2} s",
                env.now()
            );
        }
    }
    eprintln!(
        "observation {worst_seen} m behind, estimate {worst_estimate} m off, {bounces} bounces"
    );
    assert!(bounces > 0, "no served puck met a rim");
    // The served puck runs at over 1 m/s, so the observation lags by 6 cm or more.
    assert!(
        worst_seen > 0.05,
        "the observation lagged by {worst_seen} m"
    );
    assert!(
        worst_estimate < 0.005,
        "the estimate was {worst_estimate} m off (the observation {worst_seen} m)"
    );
}
