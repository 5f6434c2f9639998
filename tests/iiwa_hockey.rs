//! The 7-DoF air-hockey scene (the Air Hockey Challenge's KUKA iiwa14): the arm starts where the
//! challenge starts it, its mallet's disc meets the puck where the kinematics put the universal
//! joint, the safety filter keeps every constraint the challenge counts for this arm (the
//! mallet's height, the elbow and wrist above the table) whatever is commanded, and seeded hit,
//! defend and prepare episodes succeed without a violation.

use std::path::Path;

use arbor::task::HockeyEnv;
use nalgebra::Vector2;

use crate::claim::min_successes;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn setup(tree: &str, world: &[&str]) -> arbor::run::Setup<HockeyEnv> {
    arbor::run::load_hockey(&root().join(tree), world).unwrap_or_else(|e| panic!("{e}"))
}

fn scene(world: &[&str], seed: u64) -> HockeyEnv {
    let s = setup("trees/iiwa_hit.yaml", world);
    s.config.build(s.model.clone(), seed).unwrap()
}

#[test]
fn the_iiwa_starts_where_the_challenge_starts_it_and_its_disc_meets_the_puck_there() {
    let mut env = scene(&[], 1);
    // The challenge's start: the universal joint at (0.65, 0, 0.1645) in the robot frame.
    let m = env.mallet_position();
    assert!(
        (m.x + 0.86).abs() < 1e-6 && m.y.abs() < 1e-6,
        "home at {m:?}"
    );
    let r = env.config().mallet_radius + env.config().puck_radius;
    for dir in [0.0f64, 1.0, 2.0, 3.0, 4.0, 5.0] {
        let u = Vector2::new(dir.cos(), dir.sin());
        env.set_puck(m + u * (r + 0.01), Vector2::zeros(), 0.0);
        env.step();
        let gap = env.mallet_puck_gap();
        assert!((gap - 0.01).abs() < 2e-4, "direction {dir}: gap {gap}");
    }
    // Holding still, nothing is violated and the mallet stays at its height.
    for _ in 0..50 {
        env.step();
    }
    assert_eq!(env.violations(), [false; 4]);
}

#[test]
fn the_iiwa_ik_follows_a_line_to_full_stretch_without_jumping_between_postures() {
    // From home to beside the far side rim, 1.44 m from the base (a push's start there), in
    // 1 mm steps, each solution seeded with the last, as a path is followed. Each puts the
    // mallet on its point, is a fixed point (solved again from itself it stays), and moves no
    // joint more than it may move in the 10 ms a mallet at 0.1 m/s takes for the millimetre:
    // the arm can follow the line. (The rest pull's full step cycled there between two
    // postures, and the fallback landed on another each time: 0.1-0.25 rad per 7 mm.)
    let s = setup("trees/iiwa_prepare.yaml", &[]);
    let env = s.config.build(s.model.clone(), 1).unwrap();
    let model = env.model().clone();
    let frame = model.frame(&s.config.mallet_frame).unwrap().clone();
    let [bx, by, bz] = s.config.robot_base;
    let base = nalgebra::Isometry3::translation(bx, by, bz);
    let mallet_at = |q: &[f64]| {
        let p = model
            .frame_pose(&model.forward(&base, q), &frame)
            .translation
            .vector;
        Vector2::new(p.x, p.y)
    };
    let (a, b) = (env.home(), Vector2::new(-0.143, 0.444));
    let n = ((b - a).norm() / 0.001).ceil() as usize;
    let limits: Vec<f64> = model.bodies.iter().map(|b| b.limits.velocity).collect();
    let mut last: Option<Vec<f64>> = None;
    for k in 0..=n {
        let p = a + (b - a) * (k as f64 / n as f64);
        let q = env.mallet_ik(&p, last.as_deref());
        let miss = (mallet_at(&q) - p).norm();
        assert!(miss < 1e-4, "at {p:?}: {miss} m off");
        let again = env.mallet_ik(&p, Some(&q));
        let drift = q
            .iter()
            .zip(&again)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        // To 10 µrad (10 µm at the mallet): the descent stops on steps below 1 nrad.
        assert!(drift < 1e-5, "at {p:?}: solved again it moves {drift} rad");
        if let Some(l) = &last {
            for j in 0..q.len() {
                let step = (q[j] - l[j]).abs();
                assert!(
                    step <= limits[j] * 0.01,
                    "at {p:?}: joint {} moves {step:.4} rad in 1 mm",
                    j + 1
                );
            }
        }
        last = Some(q);
    }
}

/// Commands far beyond every joint limit, flipping sides every half second, for 3 s.
fn hostile(env: &mut HockeyEnv) {
    let model = env.model().clone();
    for k in 0..150 {
        let s = if (k / 25) % 2 == 0 { 1.0 } else { -1.0 };
        let q: Vec<f64> = model
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| if i % 2 == 0 { s } else { -s } * 3.0 * b.limits.upper)
            .collect();
        let qd: Vec<f64> = model
            .bodies
            .iter()
            .map(|b| s * 10.0 * b.limits.velocity)
            .collect();
        env.set_joint_command(&q, &qd);
        env.step();
    }
}

#[test]
fn the_safety_filter_keeps_the_mallet_height_and_the_elbow_and_wrist_up_whatever_is_commanded() {
    // Without the filter the same commands break the constraints the 7-DoF arm adds: so the
    // filter, not the commands, keeps them.
    let mut off = scene(&["safety.filter=false"], 1);
    hostile(&mut off);
    let v = off.violations();
    assert!(v[2] || v[3], "unfiltered: {v:?}");
    let mut env = scene(&[], 1);
    hostile(&mut env);
    assert_eq!(env.violations(), [false; 4]);
    assert!(env.controller().safety().unwrap().interventions() > 0);
}

/// Ten seeded episodes of `tree`: at least the share `rate` succeed, none violates a
/// constraint.
fn assert_tree(tree: &str, rate: f64) {
    assert_tree_in(tree, &[], rate);
}

/// [`assert_tree`] with `--world` overrides.
fn assert_tree_in(tree: &str, world: &[&str], rate: f64) {
    let eps = setup(tree, world).episodes(5, 10, 2).unwrap();
    let ok = eps.iter().filter(|e| e.success).count();
    assert!(ok >= min_successes(rate, 10), "{tree} {world:?}: {ok}/10");
    for e in &eps {
        assert!(e.outcome.violations.is_empty(), "{tree}: {:?}", e.outcome);
        assert_eq!(
            e.outcome.counted.len(),
            4,
            "the 7-DoF arm counts the link kind"
        );
    }
}

/// The scripted prepare's measured success rate: 995 / 1,000 on seed 111 (docs/hockey.md).
const PREPARE_RATE: f64 = 0.995;

#[test]
fn seeded_iiwa_hits_score_without_violations() {
    assert_tree("trees/iiwa_hit.yaml", 0.99);
}

#[test]
fn seeded_iiwa_defends_stop_the_puck_without_violations() {
    assert_tree("trees/iiwa_defend.yaml", 0.95);
}

#[test]
fn seeded_iiwa_prepares_leave_the_puck_hittable_without_violations() {
    // The issue asks 90 %.
    assert_tree("trees/iiwa_prepare.yaml", PREPARE_RATE);
}

#[test]
fn seeded_iiwa_prepares_push_the_challenge_s_puck_too() {
    // The challenge's env slows its puck 2.4 times as fast and its rims return less
    // (scenes/air_hockey_challenge/7dof.yaml). There the best-ranked pushes were all straight
    // off the rim the puck lies against, where the mallet cannot stand, and 17 of 40 starts found
    // no push. docs/hockey.md's rate, 1,000 episodes on seed 113.
    assert_tree_in(
        "trees/iiwa_prepare.yaml",
        &["puck_damping=[0.5, 0.5, 0.4]", "rim_restitution=0.74"],
        PREPARE_RATE_CHALLENGE_PUCK,
    );
}

/// The scripted prepare on the challenge's puck: 968 / 1,000 on seed 113 (docs/hockey.md).
const PREPARE_RATE_CHALLENGE_PUCK: f64 = 0.968;

#[test]
fn seeded_learned_iiwa_hits_score_without_violations() {
    // models/iiwa_hit.onnx: 910 / 1,000 on seed 7100 (docs/learned.md).
    assert_tree("trees/iiwa_hit_learned.yaml", 0.91);
}

#[test]
fn seeded_learned_iiwa_defends_stop_the_puck_without_violations() {
    // models/defend.onnx through the iiwa's control layer: 870 / 1,000 on seed 7200.
    assert_tree("trees/iiwa_defend_learned.yaml", 0.87);
}

#[test]
fn the_iiwa_plays_serves_by_its_scripted_and_its_learned_choice_without_violations() {
    // The planar arm's learned choice (models/play_choice.onnx) on the iiwa, beside its
    // scripted counterpart: two episodes of two serves each, every serve played out, none
    // breaking a constraint the challenge counts for this arm (docs/hockey.md has 100 each).
    for tree in ["trees/iiwa_play.yaml", "trees/iiwa_play_choose.yaml"] {
        let eps = setup(tree, &["serves=2"]).episodes(9, 2, 2).unwrap();
        for e in &eps {
            assert!(e.outcome.violations.is_empty(), "{tree}: {:?}", e.outcome);
            assert_eq!(e.outcome.counted.len(), 4);
            assert_eq!(e.outcome.serves.len(), 2, "{tree}: {:?}", e.outcome.serves);
        }
    }
}
