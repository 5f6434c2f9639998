//! A tree controlling a world from outside (`run::OutsideRun`, `task::ObservedArm`): arbor's own
//! Rapier world plays the outside world. Each period the test writes its observation in the
//! conventions the fixture scene states (scalar-last quaternions, robosuite's finger stops) and
//! executes the action that comes back, so what is checked is the map both ways: the leaves'
//! view from the observations is the view arbor's world gives them, the action moves the arm
//! as the command asks, the episodes stack judged by arbor's referee, and a wrong map is refused
//! naming its key.

use std::path::Path;

use arbor::run::{OutsideRun, load_arm};
use arbor::task::{ArmEnv, ArmView, Observation, ObservedArm, Scene};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

const TREE: &str = "trees/stack.yaml";
const SCENE: &str = "tests/fixtures/outside/stack.yaml";

fn xyzw(q: &UnitQuaternion<f64>) -> Vec<f64> {
    vec![q.i, q.j, q.k, q.w]
}

fn pose_into(obs: &mut Observation, p: &str, o: &str, pose: &Isometry3<f64>) {
    let t = pose.translation.vector;
    obs.insert(p.into(), vec![t.x, t.y, t.z]);
    obs.insert(o.into(), xyzw(&pose.rotation));
}

/// The world's observation, as the fixture's map reads it.
fn observe(env: &ArmEnv) -> Observation {
    let mut obs = Observation::new();
    let (q, qd) = env.arm_joints();
    obs.insert("q".into(), q);
    obs.insert("qd".into(), qd);
    // arbor's travel (0 open, positive closing) in robosuite's convention: value = open + travel · closing.
    let f = env.fingers();
    obs.insert("f".into(), vec![0.0115 - f[0], -0.0115 + f[1]]);
    pose_into(&mut obs, "tool_pos", "tool_quat", &env.tool_pose());
    let truth = env.truth();
    for (name, p, o) in [("cubeA", "a_pos", "a_quat"), ("cubeB", "b_pos", "b_quat")] {
        pose_into(&mut obs, p, o, &truth.pose(name).expect("a cube"));
    }
    obs
}

/// The world executes the action `[grip, dx, dy, dz, 0, 0, rz]` as robosuite's OSC_POSE would
/// read it: the displacement at the fixture's 2.5 cm full scale, the turn about world z at
/// 0.5 rad, the gripper's sign.
fn execute(env: &mut ArmEnv, a: &[f64]) {
    assert_eq!(a.len(), 7, "the fixture's action has 7 slots");
    assert_eq!((a[4], a[5]), (0.0, 0.0), "the zero slots stay 0");
    let to_arbor = 0.025 / env.osc_max_step();
    env.set_command(arbor::task::ArmCommand {
        delta: [a[1] * to_arbor, a[2] * to_arbor, a[3] * to_arbor],
        grip: a[0],
    });
    let yaw = env.yaw_goal_now() + a[6] * 0.5;
    env.set_yaw_goal(yaw);
    env.step_period();
}

/// The leaves' view from the observations is the view arbor's world gives them, period by
/// period through a whole stack (arbor's own tree commanding its world): the tool, each pad and
/// the fingers' reach from the encoders through the model, the cubes, which cube the hand grips
/// and holds, and how far the fingers are from square to each cube.
#[test]
fn the_view_from_observations_is_the_worlds_own() {
    let setup = load_arm(Path::new(TREE), &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut run = OutsideRun::<ObservedArm>::open(Path::new(TREE), Path::new(SCENE), &[])
        .unwrap_or_else(|e| panic!("{e}"));
    let mut env = setup.scene(0, 3).unwrap();
    let mut ctl =
        arbor::run::Controller::new(setup.plan.clone(), arbor::skills::arm_registry()).unwrap();
    ctl.reset(&mut env).unwrap();
    run.reset(&observe(&env), 0, 3).unwrap();
    let mut held = 0;
    for tick in 0..200 {
        ctl.act(&mut env).unwrap();
        env.step_period();
        run.act(&observe(&env)).unwrap();
        let v = run.view();
        let near = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() < 1e-9;
        assert!(
            near(v.grip_position(), env.grip_position()),
            "tick {tick}: grip point"
        );
        assert!(
            v.tool_pose().rotation.angle_to(&env.tool_pose().rotation) < 1e-9,
            "tick {tick}"
        );
        let (pv, pe) = (v.pad_positions(), env.pad_positions());
        assert!(
            (pv[0] - pe[0]).abs() < 1e-12 && (pv[1] - pe[1]).abs() < 1e-12,
            "tick {tick}: pads {pv:?} {pe:?}"
        );
        assert_eq!(v.fingers_z(), env.fingers_z(), "tick {tick}");
        for cube in ["cubeA", "cubeB"] {
            assert!(
                near(
                    v.object_position(cube).unwrap(),
                    env.object_position(cube).unwrap()
                ),
                "tick {tick}: {cube}"
            );
            assert_eq!(v.grips(cube), env.grips(cube), "tick {tick}: grips {cube}");
            let (mv, me) = (v.finger_misalignment(cube), env.finger_misalignment(cube));
            assert!(
                (mv - me).abs() < 1e-9,
                "tick {tick}: {cube} misalignment {mv} {me}"
            );
        }
        held += usize::from(env.grips("cubeA"));
    }
    assert!(
        held > 20,
        "the stack got as far as gripping cubeA ({held} periods)"
    );
}

/// arbor's tree commands the outside world through the action alone, and the episodes stack:
/// cubeA on cubeB, released, by arbor's own referee (the world's, here). The run's report is
/// run-tree's, with every leaf's attempts counted, and the tick log replays as run-tree's does.
#[test]
fn a_tree_stacks_in_a_world_it_only_observes() {
    let setup = load_arm(Path::new(TREE), &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut run = OutsideRun::<ObservedArm>::open(Path::new(TREE), Path::new(SCENE), &[])
        .unwrap_or_else(|e| panic!("{e}"));
    run.keep_tick_log(true);
    let episodes = 6;
    let mut stacked = 0;
    for i in 0..episodes {
        let mut env = setup.scene(i, 11).unwrap();
        run.reset(&observe(&env), i, i as u64).unwrap();
        let mut done = false;
        for _ in 0..400 {
            let a = run.act(&observe(&env)).unwrap();
            execute(&mut env, &a);
            let truth = env.truth();
            done = truth.position("cubeA").unwrap().z > 0.86
                && !env.grips("cubeA")
                && run.status() != Some(arbor::bt::Status::Running);
            if done || env.ended() {
                break;
            }
        }
        let verdict = env.judge(done, &mut |_| {});
        stacked += usize::from(verdict.success);
        run.close(verdict.success, "arbor's referee");
        run.close(true, "a second close records nothing");
    }
    assert!(stacked >= episodes - 1, "{stacked} of {episodes} stacked");
    let report = run.report(11);
    assert_eq!(report.json["episodes"], episodes);
    assert_eq!(report.json["successes"], stacked);
    let prime = &report.json["subtasks"]["tree/sequence[0]/pick/sequence[0]/prime"];
    assert_eq!(prime["attempts"], episodes, "{}", report.text);
    let log = run.tick_log_jsonl(0).expect("kept");
    assert!(log.lines().count() > 10 && log.contains("descend"), "{log}");
}

/// A wrong map is refused at once, naming what to fix: a quaternion order that is not the
/// world's disagrees with the forward kinematics by the tool's own turn; a key the world does
/// not give is named with the keys it does give; a scene without `outside:` and an object the
/// scene lacks are refused at load with the file and field.
#[test]
fn a_wrong_map_is_refused_naming_its_key() {
    let setup = load_arm(Path::new(TREE), &[]).unwrap_or_else(|e| panic!("{e}"));
    let env = setup.scene(0, 3).unwrap();
    let wxyz = ["outside.quaternion=wxyz".to_string()];
    let mut run =
        OutsideRun::<ObservedArm>::open(Path::new(TREE), Path::new(SCENE), &wxyz).unwrap();
    let e = run.reset(&observe(&env), 0, 0).unwrap_err().to_string();
    assert!(
        e.contains("tool_quat") && e.contains("outside.quaternion"),
        "{e}"
    );

    let mut run = OutsideRun::<ObservedArm>::open(Path::new(TREE), Path::new(SCENE), &[]).unwrap();
    let mut obs = observe(&env);
    obs.remove("a_pos");
    let e = run.reset(&obs, 0, 0).unwrap_err().to_string();
    assert!(
        e.contains("`a_pos`") && e.contains("cubeA") && e.contains("b_pos"),
        "{e}"
    );
    obs = observe(&env);
    obs.insert("q".into(), vec![0.0; 6]);
    let e = run.reset(&obs, 0, 0).unwrap_err().to_string();
    assert!(
        e.contains("`q`") && e.contains("6 values; expected 7"),
        "{e}"
    );

    let e = OutsideRun::<ObservedArm>::open(Path::new(TREE), Path::new("scenes/stack.yaml"), &[])
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("scenes/stack.yaml") && e.contains("outside:"),
        "{e}"
    );
    let e = OutsideRun::<ObservedArm>::open(
        Path::new(TREE),
        Path::new(SCENE),
        &["outside.observation.objects.cubeC={position: c, orientation: cq}".into()],
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        e.contains("outside.observation.objects.cubeC") && e.contains("no movable object"),
        "{e}"
    );
    let e = OutsideRun::<ObservedArm>::open(
        Path::new(TREE),
        Path::new(SCENE),
        &["outside.command.level=torque".into()],
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        e.contains("outside.command.action") && e.contains("torque"),
        "{e}"
    );
}

/// Shards of an outside run merge as `run-tree`'s do: episodes keep their run-wide indices, the
/// counts add up, and the world's settings, the same in every shard, are kept as they are.
#[test]
fn shards_of_an_outside_run_merge_as_run_trees_do() {
    let setup = load_arm(Path::new(TREE), &[]).unwrap_or_else(|e| panic!("{e}"));
    let shard = |k: usize| -> serde_json::Value {
        let mut run =
            OutsideRun::<ObservedArm>::open(Path::new(TREE), Path::new(SCENE), &[]).unwrap();
        for i in 3 * k..3 * k + 3 {
            let mut env = setup.scene(i, 5).unwrap();
            run.reset(&observe(&env), i, i as u64).unwrap();
            for _ in 0..5 {
                let a = run.act(&observe(&env)).unwrap();
                execute(&mut env, &a);
            }
            // The world's referee, made up: even episodes succeed.
            run.close(i % 2 == 0, "a made-up check");
        }
        let mut json = run.report(5).json;
        json["shard"] = serde_json::json!({"index": k, "of": 2, "first": 3 * k, "end": 3 * k + 3, "episodes_total": 6});
        json
    };
    let merged = arbor::run::merge(&[shard(1), shard(0)]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(merged.json["episodes"], 6);
    assert_eq!(merged.json["successes"], 3);
    assert_eq!(merged.json["failed_episodes"], serde_json::json!([1, 3, 5]));
    assert_eq!(
        merged.json["world"]["level"], "task_space",
        "{}",
        merged.json
    );
    let prime = &merged.json["subtasks"]["tree/sequence[0]/pick/sequence[0]/prime"];
    assert_eq!(prime["attempts"], 6);
}

/// A tick log recorded in an outside world is refused by `run-tree replay` (which reruns
/// arbor's own world), naming the world; `run-tree diff` still compares it.
#[test]
fn an_outside_tick_log_is_not_replayed_in_arbors_world() {
    let setup = load_arm(Path::new(TREE), &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut run = OutsideRun::<ObservedArm>::open(Path::new(TREE), Path::new(SCENE), &[]).unwrap();
    run.keep_tick_log(true);
    let mut env = setup.scene(0, 2).unwrap();
    run.reset(&observe(&env), 0, 2).unwrap();
    for _ in 0..20 {
        let a = run.act(&observe(&env)).unwrap();
        execute(&mut env, &a);
    }
    run.close(false, "stopped early");
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let log = dir.join("outside-tick-log.jsonl");
    std::fs::write(&log, run.tick_log_jsonl(0).unwrap()).unwrap();
    let e = arbor::run::replay(&log).expect_err("refused").to_string();
    assert!(e.contains("does not simulate") && e.contains(SCENE), "{e}");
    let (_, _, divergence) = arbor::run::diff(&log, &log).unwrap_or_else(|e| panic!("{e}"));
    assert!(divergence.is_none(), "a log equals itself");
}

/// The OSC's workspace box holds in a world from outside too: the action asks for the
/// displacement to the OSC's goal, which `robot.osc.position_limits` keeps inside the box, so
/// a leaf that asks to rise past its ceiling is sent down to it instead.
#[test]
fn the_workspace_box_holds_in_a_world_from_outside() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let tree = dir.join("outside-rise.yaml");
    let scene = std::fs::canonicalize("scenes/stack.yaml").unwrap();
    std::fs::write(
        &tree,
        format!(
            "version: 1\ntask: stack\nrate_hz: 20\nblackboard: {{ source: cubeA, target: cubeB }}\nworld:\n  scene: {}\n  robot: {{ osc: {{ position_limits: [[-0.5, -0.5, 0.7], [0.5, 0.5, 1.015]] }} }}\n\
             tree:\n  ascend: {{ height: 0.5 }}\n",
            scene.display()
        ),
    )
    .unwrap();
    let setup = load_arm(Path::new(TREE), &[]).unwrap_or_else(|e| panic!("{e}"));
    let env = setup.scene(0, 3).unwrap();
    let start_z = env.grip_position().z;
    assert!(
        start_z > 1.01,
        "the Sawyer starts above the ceiling ({start_z} m)"
    );
    let mut run = OutsideRun::<ObservedArm>::open(&tree, Path::new(SCENE), &[])
        .unwrap_or_else(|e| panic!("{e}"));
    run.reset(&observe(&env), 0, 3).unwrap();
    let a = run.act(&observe(&env)).unwrap();
    // The fixture's action is [grip, dx, dy, dz, 0, 0, rz] at a 2.5 cm full scale.
    let expected = ((1.015 - start_z) / 0.025).max(-1.0);
    assert!(
        (a[3] - expected).abs() < 1e-9,
        "dz {} (to the ceiling: {expected})",
        a[3]
    );
}

/// One episode of `tree` in arbor's world seen from outside, recording frames labelled by the
/// reactive stacking expert at β = `mix`: the world's actions, and whether cubeA ended on cubeB.
fn shadowed_episode(tree: &str, mix: f64) -> (OutsideRun<ObservedArm>, Vec<Vec<f64>>, bool) {
    let setup = load_arm(Path::new(TREE), &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut run = OutsideRun::<ObservedArm>::open(Path::new(tree), Path::new(SCENE), &[])
        .unwrap_or_else(|e| panic!("{e}"));
    run.record(&[], Some((Path::new("trees/stack_reactive.yaml"), mix)))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut env = setup.scene(0, 21).unwrap();
    run.reset(&observe(&env), 0, 21).unwrap();
    let mut actions = Vec::new();
    let mut truths = Vec::new();
    // The world's referee, after every period as robosuite's is: cubeA on cubeB, released.
    let stacked = |env: &ArmEnv| {
        let a = env.truth().position("cubeA").unwrap();
        let b = env.truth().position("cubeB").unwrap();
        (a.xy() - b.xy()).norm() < 0.02 && a.z > b.z + 0.03 && !env.grips("cubeA")
    };
    for _ in 0..300 {
        let seen = observe(&env);
        truths.push(env.object_position("cubeA").unwrap() - env.grip_position());
        let a = run.act(&seen).unwrap();
        execute(&mut env, &a);
        actions.push(a);
        if stacked(&env) || env.ended() {
            break;
        }
    }
    let stacked = stacked(&env);
    run.close(stacked, "cubeA over cubeB, released");
    // The observed grip-to-cube offset a frame holds is the world's at that period.
    let frames = run.episodes()[0].frames.as_ref().expect("recorded");
    let width = frames.obs.len() / frames.len();
    for (k, truth) in truths.iter().enumerate().take(frames.len()) {
        let seen = &frames.obs[k * width..k * width + 3];
        for i in 0..3 {
            assert!(
                (f64::from(seen[i]) - truth[i]).abs() < 1e-5,
                "frame {k}: ee_to_cubeA {seen:?} against the world's {truth:?}"
            );
        }
    }
    (run, actions, stacked)
}

/// DAgger from outside: frames recorded in a world arbor only observes carry the expert's
/// command, ticked in shadow on the same observation. With β = 1 the expert's command is the
/// one the world gets, so a learner that never moves still stacks, and each frame's label is
/// the action the world executed (the same grip, the displacement in the same direction);
/// with β = 0 the world gets the learner's (nothing moves) while the frames still say what the
/// expert would have done (prime toward cubeA). The dataset is written as run-tree's, and what
/// cannot be recorded is refused.
#[test]
fn dagger_labels_frames_from_outside_with_the_experts_command() {
    let wait = "tests/fixtures/outside/wait.yaml";
    let (mut run, actions, stacked) = shadowed_episode(wait, 1.0);
    assert!(stacked, "the expert drove the stack at β = 1");
    let frames = run.episodes()[0].frames.clone().expect("recorded");
    assert_eq!(
        frames.len(),
        actions.len(),
        "a frame every period the tree ran"
    );
    let n = frames.action.len() / frames.len();
    assert_eq!(n, 5, "the arm's action: dx, dy, dz, grip, dyaw");
    let mut compared = 0;
    for (k, world) in actions.iter().enumerate() {
        let label = &frames.action[k * n..(k + 1) * n];
        assert_eq!(
            label[3] > 0.0,
            world[0] > 0.0,
            "period {k}: grip {label:?} {world:?}"
        );
        // The world's slots hold the displacement to the OSC's goal, which the command's
        // saturated delta moves: the same sign on every axis that moves.
        for i in 0..3 {
            if label[i].abs() > 0.05 {
                assert_eq!(
                    label[i] > 0.0,
                    world[1 + i] > 0.0,
                    "period {k}: {label:?} moved {world:?}"
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 50, "{compared} moving axes compared");
    let labels: Vec<&str> = frames.subtask.iter().map(|s| s.as_ref()).collect();
    for leaf in ["prime", "descend", "grasp", "ascend", "ungrasp"] {
        assert!(
            labels
                .iter()
                .any(|l| l.starts_with("tree/") && l.ends_with(leaf)),
            "the expert's {leaf} labels a frame"
        );
    }
    let dir = std::env::temp_dir().join(format!("arbor-outside-dagger-{}", std::process::id()));
    let npz = dir.join("frames.npz");
    std::fs::create_dir_all(&dir).unwrap();
    let line = run
        .write_dataset(&npz, arbor::run::DatasetFormat::Npz, false)
        .unwrap();
    assert!(line.contains("(1 episodes, "), "{line}");
    assert!(npz.metadata().unwrap().len() > 1000);
    std::fs::remove_dir_all(&dir).ok();

    let (run, actions, stacked) = shadowed_episode(wait, 0.0);
    assert!(!stacked, "at β = 0 the learner, which waits, drives");
    assert!(
        actions.iter().all(|a| a[1..4].iter().all(|x| *x == 0.0)),
        "nothing moved"
    );
    let frames = run.episodes()[0].frames.as_ref().unwrap();
    assert!(
        frames.subtask.iter().all(|l| l.ends_with("prime")),
        "only prime, from where it stands"
    );
    let dx = Vector3::new(frames.action[0], frames.action[1], frames.action[2]);
    assert!(
        dx.norm() > 0.1,
        "the expert's first label moves toward cubeA: {dx:?}"
    );

    let mut run = OutsideRun::<ObservedArm>::open(Path::new(wait), Path::new(SCENE), &[]).unwrap();
    let e = run
        .write_dataset(
            Path::new("/nonexistent/x.npz"),
            arbor::run::DatasetFormat::Npz,
            false,
        )
        .unwrap_err();
    assert!(e.to_string().contains("records no dataset"), "{e}");
    let e = run
        .record(&["cubeB_speed".into()], None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("wait.yaml") && e.contains("cubeB_speed"), "{e}");
    // An object the world does not report is refused at its first observation.
    run.record(&["ee_to_cubeZ".into()], None).unwrap();
    let env = load_arm(Path::new(TREE), &[]).unwrap().scene(0, 1).unwrap();
    let e = run.reset(&observe(&env), 0, 1).unwrap_err().to_string();
    assert!(e.contains("ee_to_cubeZ") && e.contains("no object"), "{e}");
    let e = run
        .record(&[], Some((Path::new("trees/hockey_hit.yaml"), 0.0)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("hockey_hit.yaml") && e.contains("task"), "{e}");
    let e = run
        .record(&[], Some((Path::new("trees/stack_reactive.yaml"), 1.5)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("not a probability"), "{e}");
}
