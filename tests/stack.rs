//! The stacking task end to end: scripted trees in the Rapier scene, checked against the
//! geometry a user cares about (the red cube ends on the green one) and for determinism.

use std::path::Path;

use arbor::bt::Loader;
use arbor::run::{Episode, Keep, Setup, arm_setup, load_arm};
use arbor::task::ArmEnv;

use crate::claim::min_successes;

fn load(tree: &str, world: &[&str]) -> Setup<ArmEnv> {
    load_arm(Path::new(tree), world).unwrap_or_else(|e| panic!("{e}"))
}

fn position(e: &Episode, name: &str) -> [f64; 3] {
    e.final_positions.iter().find(|(n, _)| n == name).unwrap().1
}

/// `a`'s centre sits on `b`'s top face: `gap` m above `b`'s centre (the two half heights) and
/// within `b`'s half width horizontally.
fn on(e: &Episode, a: &str, b: &str, gap: f64, half_width: f64) -> bool {
    let (a, b) = (position(e, a), position(e, b));
    ((a[2] - b[2]) - gap).abs() < 0.003
        && ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() < half_width
}

/// cubeA (half size 0.02) on cubeB (0.025).
fn stacked(e: &Episode) -> bool {
    on(e, "cubeA", "cubeB", 0.045, 0.025)
}

#[test]
fn the_scripted_tree_stacks_cube_a_on_cube_b() {
    let s = load("trees/stack.yaml", &[]);
    // The README's 100.0 % asks for all eight, and every reported success must be a stack.
    let eps = s.episodes(7, 8, 2).unwrap();
    let ok: Vec<&Episode> = eps.iter().filter(|e| e.success).collect();
    assert!(
        ok.len() >= min_successes(0.999, 8),
        "only {} of 8 stacked: {:?}",
        ok.len(),
        eps.iter().map(|e| &e.failed).collect::<Vec<_>>()
    );
    for e in ok {
        assert!(
            stacked(e),
            "episode {} reported success but cubeA is at {:?}, cubeB at {:?}",
            e.index,
            position(e, "cubeA"),
            position(e, "cubeB")
        );
    }
}

#[test]
fn the_same_seed_gives_the_same_episode_bit_for_bit_and_episode_i_alone() {
    let s = load("trees/stack.yaml", &[]);
    let run = s.episodes(11, 3, 2).unwrap();
    let alone = s.episode(2, Keep::default(), 11).unwrap();
    let again = s.episode(2, Keep::default(), 11).unwrap();
    let bits = |e: &Episode| {
        e.final_positions
            .iter()
            .flat_map(|(_, p)| p.map(f64::to_bits))
            .collect::<Vec<u64>>()
    };
    assert_eq!(bits(&alone), bits(&again), "same seed twice");
    assert_eq!(
        bits(&run[2]),
        bits(&alone),
        "episode 2 of a parallel run, rerun alone"
    );
    assert_eq!(run[2].ticks, alone.ticks);
}

#[test]
fn placing_from_a_start_with_the_cube_in_hand() {
    let s = load("trees/place.yaml", &[]);
    let eps = s.episodes(3, 3, 2).unwrap();
    let ok = eps.iter().filter(|e| e.success && stacked(e)).count();
    // docs/results.md: 100.0 % from the cube in hand.
    assert!(
        ok >= min_successes(1.0, 3),
        "only {ok} of 3 placed: {:?}",
        eps.iter().map(|e| &e.failed).collect::<Vec<_>>()
    );
}

#[test]
fn picking_lifts_the_cube_off_the_table() {
    let s = load("trees/pick.yaml", &[]);
    let eps = s.episodes(5, 3, 2).unwrap();
    for e in eps.iter().filter(|e| e.success) {
        // Held at least 5 cm above its resting height of 0.82 m.
        assert!(position(e, "cubeA")[2] > 0.87, "{:?}", position(e, "cubeA"));
    }
    // docs/results.md: 99.7 % of picks lift the cube.
    assert!(eps.iter().filter(|e| e.success).count() >= min_successes(0.997, 3));
}

#[test]
fn grasp_fails_when_it_closes_on_nothing() {
    let registry = arbor::skills::arm_registry();
    let src = "version: 1\ntask: stack\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  grasp: { object: cubeA }\n";
    let plan = Loader::new(&registry)
        .plan_str("grasp_air.yaml", src)
        .unwrap();
    let s = arm_setup(plan, &[]).unwrap();
    let e = s.episode(0, Keep::default(), 1).unwrap();
    assert_eq!(e.status, arbor::bt::Status::Failure);
    assert!(
        e.ticks < 20,
        "it noticed within a second: {} ticks",
        e.ticks
    );
}

#[test]
fn conditions_read_the_scene() {
    let registry = arbor::skills::arm_registry();
    let src = "version: 1\ntask: stack\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  sequence:\n    - inverter: { holding: { object: cubeA } }\n    - inverter: { on_top: { object: cubeA, on: cubeB } }\n    - inverter: { gripper_closed_for: { ticks: 1 } }\n    - inverter: { lifted: { object: cubeA } }\n    - upright: { object: cubeB }\n    - inverter: { in_region: { object: cubeA, region: far } }\n";
    let plan = Loader::new(&registry).plan_str("conds.yaml", src).unwrap();
    let s = arm_setup(
        plan,
        // `under` is marked on the table beneath the cubes: a mark is drawn, never collided with.
        &["regions={far: {centre: [0.3, 0.3, 0.9], half: [0.05, 0.05, 0.05]}, under: {centre: [0.0, 0.0, 0.8], half: [0.2, 0.2, 0.0], mark: true}}"],
    )
    .unwrap();
    let e = s.episode(0, Keep::default(), 1).unwrap();
    assert_eq!(
        e.status,
        arbor::bt::Status::Success,
        "at the start nothing is held, stacked, closed or lifted, cubeB stands upright and cubeA is not in the far corner"
    );
    // The cubes rest on the table, not on the mark 1 mm above it: cubeA's centre at 0.82 m.
    let a = e
        .final_positions
        .iter()
        .find(|(n, _)| n == "cubeA")
        .unwrap()
        .1;
    assert!((a[2] - 0.82).abs() < 0.0005, "cubeA at {a:?}");
    let env = s.scene(0, 1).unwrap();
    let bodies = arbor::task::SceneView::world(&env).bodies_view();
    assert!(bodies.iter().any(|b| b.name == "under_mark"));
}

/// The reactive expert (trees/stack_reactive.yaml) chooses from the scene, not from how far it
/// has got: started with cubeA already in the hand, it places it, where the sequence of
/// trees/stack_demo.yaml goes back to pick a cube it is holding and fails.
#[test]
fn the_reactive_expert_takes_over_from_any_state() {
    let eps = load("trees/stack_reactive.yaml", &[])
        .episodes(2, 3, 2)
        .unwrap();
    assert!(
        eps.iter().all(|e| e.success && stacked(e)),
        "from the table"
    );
    let in_hand = ["start.in_hand=cubeA"];
    let eps = load("trees/stack_reactive.yaml", &in_hand)
        .episodes(2, 3, 2)
        .unwrap();
    assert!(
        eps.iter().all(|e| e.success && stacked(e)),
        "from the hand: {:?}",
        eps.iter().map(|e| &e.failed).collect::<Vec<_>>()
    );
    let eps = load("trees/stack_demo.yaml", &in_hand)
        .episodes(2, 3, 2)
        .unwrap();
    assert!(eps.iter().all(|e| !e.success), "the sequence cannot");
}

/// A new user's first experiment: the same tree with `source` and `target` swapped stacks
/// cubeB on cubeA, and the goal written with those keys scores it as the other stack.
#[test]
fn swapping_source_and_target_scores_the_other_stack() {
    let s = load("trees/stack_reverse.yaml", &[]);
    let eps = s.episodes(3, 4, 2).unwrap();
    let ok: Vec<&Episode> = eps.iter().filter(|e| e.success).collect();
    // The README's 99.9 %.
    assert!(
        ok.len() >= min_successes(0.999, 4),
        "{:?}",
        eps.iter().map(|e| &e.failed).collect::<Vec<_>>()
    );
    for e in ok {
        assert!(on(e, "cubeB", "cubeA", 0.045, 0.02), "cubeB on cubeA");
    }
}

/// A failed episode names the goal condition that was false.
#[test]
fn a_failure_names_the_false_goal_condition() {
    // Nothing moves: the tree succeeds at once and cubeA is not on cubeB.
    let registry = arbor::skills::arm_registry();
    let src = "version: 1\ntask: stack\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  always_success: {}\n";
    let plan = Loader::new(&registry).plan_str("idle.yaml", src).unwrap();
    let e = arm_setup(plan, &[])
        .unwrap()
        .episode(0, Keep::default(), 1)
        .unwrap();
    assert!(!e.success);
    assert_eq!(
        e.failed.as_deref(),
        Some("on_top(cubeA, on: cubeB) is false")
    );
}

/// An episode's trace (what `--plot` draws) carries the goal condition's truth each period: false
/// while cubeA sits on the table, true from when it rests on cubeB, released, to the end; the
/// condition's text names both cubes.
#[test]
fn the_trace_shows_the_goal_condition_over_time() {
    let s = load("trees/stack.yaml", &[]);
    let e = s
        .episode(
            0,
            arbor::run::Keep {
                trace: true,
                ..Default::default()
            },
            3,
        )
        .unwrap();
    assert!(e.success);
    let tr = e.trace.as_ref().unwrap();
    assert_eq!(tr.goal_holds.len(), tr.t_s.len());
    assert!(!tr.goal_holds[0], "at the start cubeA is on the table");
    let first = tr
        .goal_holds
        .iter()
        .position(|&h| h)
        .expect("the goal held");
    assert!(
        tr.goal_holds[first..].iter().all(|&h| h),
        "and held to the end"
    );
    // cubeA is on cubeB when the goal first holds: a cube's height (5 cm) above where it rested.
    let a = tr.names.iter().position(|n| n == "cubeA").unwrap();
    let rest = tr.objects[a]
        .iter()
        .map(|p| p[2])
        .fold(f64::INFINITY, f64::min);
    assert!(
        tr.objects[a][first][2] > rest + 0.045,
        "{} vs {rest}",
        tr.objects[a][first][2]
    );
    assert!(
        tr.goal_text.contains("cubeA") && tr.goal_text.contains("cubeB"),
        "{}",
        tr.goal_text
    );
}

/// `prime` squares the fingers to the cube's faces on the way; with `align: false` the wrist
/// holds its start orientation (seed 001's pick: "downwards and parallel to the near edge of
/// the table"), whatever the cube's yaw.
#[test]
fn prime_turns_the_wrist_only_when_asked() {
    let registry = arbor::skills::arm_registry();
    let misalignment_at_end = |align: bool| {
        let src = format!(
            "version: 1\ntask: stack\nblackboard: {{ source: cubeA, target: cubeB }}\ntree:\n  sequence:\n    - prime: {{ above: cubeA, align: {align} }}\n    - wait: {{ seconds: 1.0 }}\n"
        );
        let plan = Loader::new(&registry).plan_str("prime.yaml", &src).unwrap();
        // cubeA turned 30° (the start pose's fingers are some degrees off the table's edge);
        // the pick slot's stiff OSC, so the wrist settles within the wait.
        let s = arm_setup(
            plan,
            &[
                "objects.cubeA.placement.yaw=[0.5236, 0.5236]",
                "robot.osc.kp=1500",
                "robot.osc.kp_orientation=1500",
            ],
        )
        .unwrap();
        let keep = Keep {
            trace: true,
            ..Keep::default()
        };
        let e = s.episode(0, keep, 1).unwrap();
        assert_eq!(e.status, arbor::bt::Status::Success, "align: {align}");
        let t = e.trace.unwrap();
        (t.misalign_deg[0], *t.misalign_deg.last().unwrap())
    };
    // The wait lets the wrist finish its rate-limited turn.
    let (start, aligned) = misalignment_at_end(true);
    assert!(
        start.abs() > 15.0,
        "the cube starts well off square: {start}°"
    );
    assert!(aligned.abs() < 3.0, "aligned: {aligned}° off at the end");
    let (start, held) = misalignment_at_end(false);
    assert!(
        (held - start).abs() < 2.0,
        "the wrist held: {held}° off at the end, {start}° at the start"
    );
}

#[test]
fn the_position_limits_keep_the_grip_point_in_their_box() {
    // Asked to rise 60 cm above the table (z 1.4 m), with the goal's box topped at z 1.1 m.
    let registry = arbor::skills::arm_registry();
    let src = "version: 1\ntask: stack\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  timeout:\n    seconds: 3.0\n    child: { ascend: { height: 0.6 } }\n";
    let highest = |world: &[&str]| {
        let plan = Loader::new(&registry).plan_str("rise.yaml", src).unwrap();
        let keep = Keep {
            trace: true,
            ..Keep::default()
        };
        let e = arm_setup(plan, world).unwrap().episode(0, keep, 1).unwrap();
        let t = e.trace.unwrap();
        let top = |v: &[[f64; 3]]| v.iter().map(|p| p[2]).fold(f64::MIN, f64::max);
        (top(&t.grip), top(&t.goal), e.diagnostics)
    };
    let (free, _, diagnostics) = highest(&["robot.osc.position_limits=~"]);
    assert!(free > 1.2, "unbounded, the grip point rises to {free} m");
    assert!(diagnostics.is_empty(), "no bound, nothing to report");
    let (grip, goal, diagnostics) =
        highest(&["robot.osc.position_limits=[[-0.5, -0.5, 0.7], [0.5, 0.5, 1.1]]"]);
    assert!(goal <= 1.1, "the goal left the box: {goal} m");
    assert!(grip < 1.11, "the grip point rose to {grip} m");
    assert!(grip > 1.08, "and got to the box's top: {grip} m");
    let clamps = diagnostics
        .iter()
        .find(|(k, _)| *k == "workspace_clamps")
        .map(|d| d.1);
    assert!(clamps.is_some_and(|n| n > 0.0), "counted: {clamps:?}");
}

#[test]
fn reversed_position_limits_are_refused_naming_the_axis() {
    let registry = arbor::skills::arm_registry();
    let src = "version: 1\ntask: stack\nblackboard: { source: cubeA, target: cubeB }\ntree: { ascend: { height: 0.1 } }\n";
    let plan = Loader::new(&registry).plan_str("rise.yaml", src).unwrap();
    let err = match arm_setup(
        plan,
        &["robot.osc.position_limits=[[-0.5, 0.5, 0.7], [0.5, -0.5, 1.1]]"],
    ) {
        Ok(_) => panic!("reversed limits accepted"),
        Err(e) => e.to_string(),
    };
    assert!(err.contains("position_limits.y"), "{err}");
    assert!(!err.contains("position_limits.x"), "{err}");
}

/// Eight seeded stacks of `trees/stack.yaml` under the scene faults `world`: at least the
/// fewest a tree stacking at `rate` reaches, and every reported success a stack.
fn assert_stacks_under(world: &[&str], rate: f64) {
    let s = load("trees/stack.yaml", world);
    let eps = s.episodes(7, 8, 2).unwrap();
    let ok: Vec<&Episode> = eps.iter().filter(|e| e.success).collect();
    assert!(
        ok.len() >= min_successes(rate, 8),
        "{world:?}: only {} of 8 stacked: {:?}",
        ok.len(),
        eps.iter().map(|e| &e.failed).collect::<Vec<_>>()
    );
    assert!(
        ok.iter().all(|e| stacked(e)),
        "{world:?}: a success off the cube"
    );
}

#[test]
fn the_stack_survives_a_noisy_camera_a_period_late() {
    // Reliability's aim: 5 mm of observation noise and one period of latency together, 100 of
    // 100 on seed 300 (docs/reliability.md).
    assert_stacks_under(
        &["faults.obs_noise_m=0.005", "faults.latency_periods=1"],
        0.99,
    );
}

#[test]
fn a_carried_cube_is_placed_with_the_camera_four_periods_late() {
    // 200 ms of latency: the cube in the hand is where the hand has taken it since it was
    // seen. 99 of 100 on seed 300 at 4 periods (and at 8); 0 of 100 when its place in the hand
    // paired the old frame with the grip point now.
    assert_stacks_under(&["faults.latency_periods=4"], 0.99);
}
