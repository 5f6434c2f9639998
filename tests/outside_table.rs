//! A hockey tree controlling a table from outside (`run::OutsideRun<ObservedTable>`): arbor's
//! own table plays the outside world in the Air Hockey Challenge's conventions (the 12-value
//! observation in the robot's base frame, the base at (−1.51, 0); the action the desired joint
//! positions then velocities at the end of the period, which arbor's joint PD interpolates with
//! a cubic as the challenge's does). The conversions themselves are checked against frames
//! recorded from the challenge's own env in `python/tests/test_air_hockey.py`.

use std::path::Path;

use arbor::run::{OutsideRun, load_hockey};
use arbor::task::{HockeyEnv, HockeyView, Observation, ObservedTable, Scene};
use nalgebra::Vector2;

const SCENE: &str = "scenes/air_hockey_challenge/3dof.yaml";

/// The scene's puck model is the challenge's (measured in its env); here the world is arbor's
/// own table, so the view predicts with arbor's table's.
fn arbors_puck() -> Vec<String> {
    vec![
        "puck_damping=[0.2125, 0.2562, 0.4]".into(),
        "rim_restitution=0.79".into(),
    ]
}

/// The challenge's observation of arbor's table: puck x y yaw, vx vy ω, q1..q3, dq1..dq3, in
/// the robot's base frame (x + 1.51).
fn observe(env: &HockeyEnv) -> Observation {
    let p = env.true_puck_position();
    let v = env.true_puck_velocity();
    let (q, qd) = env.joints();
    let mut o = vec![p.x + 1.51, p.y, 0.0, v.x, v.y, env.puck_spin()];
    o.extend(q);
    o.extend(qd);
    Observation::from([("obs".to_owned(), o)])
}

/// The world executes the challenge's action: `[q_des; dq_des]` for the end of the period.
fn execute(env: &mut HockeyEnv, a: &[f64]) {
    assert_eq!(a.len(), 6, "the challenge's action is 2 × 3");
    env.set_joint_command(&a[..3], &a[3..]);
    env.step_period();
}

/// Runs `tree` from outside against arbor's table for `n` episodes from `seed`; whether each
/// succeeded by arbor's own referee, and the largest gap between the outside view's mallet and
/// the world's.
fn from_outside(tree: &str, seed: u64, n: usize) -> (Vec<bool>, f64) {
    let setup = load_hockey(Path::new(tree), &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut run =
        OutsideRun::<ObservedTable>::open(Path::new(tree), Path::new(SCENE), &arbors_puck())
            .unwrap_or_else(|e| panic!("{e}"));
    let mut wins = Vec::new();
    let mut gap: f64 = 0.0;
    for k in 0..n {
        let s = arbor::run::episode_seed(seed, k);
        let mut env = setup.scene(k, s).unwrap();
        run.reset(&observe(&env), k, s).unwrap();
        for _ in 0..500 {
            let a = run.act(&observe(&env)).unwrap();
            gap = gap.max((run.view().mallet_position() - env.mallet_position()).norm());
            assert!(
                (run.view().puck_position() - env.true_puck_position()).norm() < 1e-12,
                "the puck is the world's, in the table frame"
            );
            execute(&mut env, &a);
            if env.ended() {
                break;
            }
        }
        let verdict = env.judge(false, &mut |_| {});
        run.close_judged(verdict.success, &verdict.detail, &[])
            .unwrap();
        wins.push(verdict.success);
    }
    (wins, gap)
}

#[test]
fn the_hit_scores_through_the_challenges_action_alone() {
    let (wins, gap) = from_outside("trees/hockey_hit.yaml", 4100, 6);
    // arbor's own hit scores 100 % (README); through the action it must still score.
    let scored = wins.iter().filter(|w| **w).count();
    assert!(scored >= 5, "{scored}/6 scored: {wins:?}");
    // The view's mallet is forward kinematics of the observed joints: the world's own.
    assert!(gap < 1e-9, "mallet off by {gap} m");
}

#[test]
fn the_defend_stops_as_many_pucks_through_the_challenges_action_as_in_arbors_world() {
    // The same scenes (the same episode seeds) run by run-tree in arbor's world and from
    // outside through the action alone: the action carries the control layer's reference, so
    // the world's own cubic and PD follow the path arbor's own do.
    let tree = "trees/hockey_defend.yaml";
    let n = 12;
    let (wins, _) = from_outside(tree, 4200, n);
    let native = load_hockey(Path::new(tree), &[])
        .unwrap()
        .episodes(4200, n, 2)
        .unwrap();
    let at_home = native.iter().filter(|e| e.success).count();
    let outside = wins.iter().filter(|w| **w).count();
    assert!(
        at_home >= 9,
        "arbor's defend is 92.9 % at home: {at_home}/{n}"
    );
    assert!(
        outside + 1 >= at_home,
        "{outside}/{n} from outside, {at_home}/{n} in arbor's world"
    );
}

#[test]
fn the_action_is_the_control_layers_reference_at_the_period_end() {
    // A tree commanding nothing new holds the arm where it stands: the action is the observed
    // joints at rest, and the interpolated cubic the world would run is that point.
    let tree = "trees/hockey_hit.yaml";
    let setup = load_hockey(Path::new(tree), &[]).unwrap();
    let env = setup.scene(0, 1).unwrap();
    let mut run =
        OutsideRun::<ObservedTable>::open(Path::new(tree), Path::new(SCENE), &[]).unwrap();
    let obs = observe(&env);
    run.reset(&obs, 0, 1).unwrap();
    let a = run.act(&obs).unwrap();
    let (q, _) = env.joints();
    // The first period of a hit moves toward the puck: the reference stays within what the
    // limiter allows in 20 ms from rest (½·a·t², a ≤ 0.9 · 8π/3 rad/s²).
    for i in 0..3 {
        assert!(
            (a[i] - q[i]).abs() <= 0.5 * 0.9 * 8.38 * 0.02f64.powi(2) + 1e-9,
            "joint {i}: {a:?}"
        );
        assert!(
            a[3 + i].abs() <= 0.9 * 8.38 * 0.02 + 1e-9,
            "joint {i} velocity: {a:?}"
        );
    }
    assert!(
        a[..3].iter().zip(&q).any(|(a, q)| a != q),
        "the hit starts moving"
    );
}

#[test]
fn a_wrong_frame_or_map_is_refused_naming_the_key() {
    let tree = "trees/hockey_defend.yaml";
    let setup = load_hockey(Path::new(tree), &[]).unwrap();
    let env = setup.scene(0, 2).unwrap();
    // The defend's puck starts at x ∈ [0.29, 0.65]: read in the table's frame instead of the
    // robot's, it is 1.8 m or more from the centre, off the table.
    let mut run = OutsideRun::<ObservedTable>::open(
        Path::new(tree),
        Path::new(SCENE),
        &["outside.frame_origin=[0.0, 0.0]".into()],
    )
    .unwrap();
    let e = run.reset(&observe(&env), 0, 2).unwrap_err().to_string();
    assert!(
        e.contains("`obs`") && e.contains("outside the table") && e.contains("frame_origin"),
        "{e}"
    );

    let mut short = observe(&env);
    short.get_mut("obs").unwrap().truncate(9);
    let mut run =
        OutsideRun::<ObservedTable>::open(Path::new(tree), Path::new(SCENE), &[]).unwrap();
    let e = run.reset(&short, 0, 2).unwrap_err().to_string();
    assert!(
        e.contains("`obs`") && e.contains("joint velocities") && e.contains("9 values"),
        "{e}"
    );

    let e = OutsideRun::<ObservedTable>::open(
        Path::new(tree),
        Path::new(SCENE),
        &["outside.observation.joint_positions.index=[6, 7]".into()],
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        e.contains("outside.observation.joint_positions.index") && e.contains("expected 3"),
        "{e}"
    );

    // An arm tree does not run on a table.
    let e = OutsideRun::<ObservedTable>::open(Path::new("trees/stack.yaml"), Path::new(SCENE), &[])
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("hockey trees") && e.contains("`arm`"), "{e}");

    // The challenge's constraint kinds are the table's: an unknown one is refused.
    let mut run =
        OutsideRun::<ObservedTable>::open(Path::new(tree), Path::new(SCENE), &[]).unwrap();
    run.reset(&observe(&env), 0, 2).unwrap();
    let e = run
        .close_judged(false, "x", &["ee_constr".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("ee_position"), "{e}");
    run.close_judged(false, "x", &["ee_position".into()])
        .unwrap();
    let r = run.report(2);
    assert_eq!(r.json["violations"]["ee_position"], 1, "{}", r.json);
    assert_eq!(r.json["world"]["level"], "joint_reference");
}

#[test]
fn the_puck_is_moved_into_the_table_frame() {
    let tree = "trees/hockey_hit.yaml";
    let setup = load_hockey(Path::new(tree), &[]).unwrap();
    let env = setup.scene(0, 3).unwrap();
    let mut obs = observe(&env);
    // The puck 0.5 m into the own half and 0.2 m to the left, in the robot's frame.
    obs.get_mut("obs").unwrap()[..5].copy_from_slice(&[1.01, 0.2, 0.0, 0.3, -0.1]);
    let mut run =
        OutsideRun::<ObservedTable>::open(Path::new(tree), Path::new(SCENE), &[]).unwrap();
    run.reset(&obs, 0, 3).unwrap();
    let v = run.view();
    assert!((v.puck_position() - Vector2::new(-0.5, 0.2)).norm() < 1e-12);
    assert!((v.puck_velocity() - Vector2::new(0.3, -0.1)).norm() < 1e-12);
    assert!((v.mallet_position() - env.mallet_position()).norm() < 1e-12);
}
