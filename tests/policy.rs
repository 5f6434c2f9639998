//! Learned leaves without torch: ONNX models from both of PyTorch's exporters load with tract
//! and reproduce onnxruntime's outputs (fixtures by arbor.tools.make_onnx_fixtures); bad files are
//! clear load errors naming the file; the contract between model and declared observation is
//! checked at load with the tree file's line; the guard stops garbage actions, the leaf fails,
//! a scripted fallback takes over and the report counts it.

use std::path::Path;
use std::sync::Arc;

use arbor::bt::{Loader, Plan, Registry};
use arbor::learn::{GuardTrip, OnnxPolicy, PolicyError, guard};
use arbor::run::{Keep, arm_setup, load_arm, load_hockey};
use arbor::task::ArmEnv;

use crate::claim::min_successes;

const FIX: &str = "tests/fixtures/onnx";

fn cases(path: &str) -> (Vec<Vec<f32>>, Vec<Vec<f32>>) {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let rows = |k: &str| -> Vec<Vec<f32>> {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap() as f32)
                    .collect()
            })
            .collect()
    };
    (rows("inputs"), rows("outputs"))
}

/// tract and onnxruntime may differ by a few float steps.
fn close(a: f32, b: f32) -> bool {
    (a - b).abs() <= 1e-5 * a.abs().max(b.abs()).max(1.0)
}

fn load(path: &str, inputs: usize) -> Result<OnnxPolicy, PolicyError> {
    OnnxPolicy::load(
        Path::new(path),
        inputs,
        "observation [test]",
        4,
        "action [dx, dy, dz, grip]",
    )
}

fn check_against(policy: OnnxPolicy, fixture: &str) {
    let (xs, ys) = cases(fixture);
    let mut s = Arc::new(policy).session().unwrap();
    for (x, y) in xs.iter().zip(&ys) {
        let a = s.run(x).unwrap();
        for (p, q) in a.iter().zip(y) {
            assert!(
                close(*p, *q),
                "{fixture}: tract {a:?} onnxruntime {y:?} for {x:?}"
            );
        }
    }
}

#[test]
fn both_exporters_load_and_match_onnxruntime() {
    // dynamo: symbolic batch, weights in tiny_dynamo.onnx.data.
    check_against(
        load(&format!("{FIX}/tiny_dynamo.onnx"), 5).unwrap(),
        &format!("{FIX}/tiny.json"),
    );
    check_against(
        load(&format!("{FIX}/tiny_torchscript.onnx"), 5).unwrap(),
        &format!("{FIX}/tiny.json"),
    );
}

#[test]
fn committed_models_match_onnxruntime_with_their_normalisation() {
    for (name, inputs, outputs) in [
        ("pick", 6, 4),
        ("place", 5, 4),
        ("hit", 12, 4),
        ("pick_cloned", 10, 5),
        ("place_cloned", 5, 4),
        ("pick_rl", 10, 5),
        ("place_rl", 5, 4),
        ("defend", 18, 4),
        ("hit_play", 12, 4),
        ("pick_ppo", 6, 4),
        ("pick_sac", 6, 4),
    ] {
        let p = OnnxPolicy::load(
            Path::new(&format!("models/{name}.onnx")),
            inputs,
            "obs",
            outputs,
            "act",
        )
        .unwrap_or_else(|e| panic!("{e}"));
        check_against(p, &format!("tests/fixtures/policy/{name}.json"));
    }
}

fn load_error(file: &str) -> String {
    let e = load(&format!("{FIX}/{file}"), 5)
        .expect_err(file)
        .to_string();
    assert!(
        e.contains(&format!("{FIX}/{file}")),
        "the error names the file: {e}"
    );
    e
}

#[test]
fn bad_files_are_clear_errors_naming_the_file() {
    assert!(load_error("empty.onnx").contains("is empty"));
    assert!(load_error("not_onnx.onnx").contains("not an ONNX model"));
    assert!(load_error("truncated.onnx").contains("truncated"));
    let e = load_error("no_sidecar.onnx");
    assert!(
        e.contains("no_sidecar.onnx.data") && e.contains("missing"),
        "{e}"
    );
    let e = load_error("unsupported.onnx");
    assert!(
        e.contains("`StringNormalizer`") && e.contains("not supported"),
        "{e}"
    );
    let e = load("tests/fixtures/onnx/absent.onnx", 5)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("absent.onnx") && e.contains("cannot read"),
        "{e}"
    );
}

fn plan_tree(registry: &Registry<ArmEnv>, name: &str, src: &str) -> Result<Plan, String> {
    let plan = Loader::new(registry)
        .plan_str(name, src)
        .map_err(|e| e.to_string())?;
    plan.build(registry).map_err(|e| e.to_string())?;
    Ok(plan)
}

#[test]
fn the_tree_loader_checks_the_model_against_the_declared_observation() {
    let registry = arbor::skills::arm_registry();
    // tests/fixtures/onnx/wide.yaml would sit beside the models: paths resolve from the tree.
    let src = "version: 1\ntask: stack\ntree:\n  sequence:\n    - ungrasp: {}\n    - policy:\n        model: tiny_torchscript.onnx\n        observation: ee_to_cubeA, gripper_fingers, grip_height\n";
    let e = plan_tree(&registry, "tests/fixtures/onnx/wide.yaml", src).unwrap_err();
    assert!(
        e.starts_with("tests/fixtures/onnx/wide.yaml:6:"),
        "names the file and line of the leaf: {e}"
    );
    assert!(
        e.contains("takes [batch, 5] floats but observation [ee_to_cubeA, gripper_fingers, grip_height] has 6"),
        "{e}"
    );
    let src = src.replace(
        "ee_to_cubeA, gripper_fingers, grip_height",
        "ee_to_cubeA, fingertips",
    );
    let e = plan_tree(&registry, "tests/fixtures/onnx/wide.yaml", &src).unwrap_err();
    assert!(
        e.contains("unknown observation feature `fingertips`") && e.contains("gripper_fingers"),
        "{e}"
    );
    let src = src
        .replace("tiny_torchscript.onnx", "empty.onnx")
        .replace("fingertips", "gripper_fingers");
    let e = plan_tree(&registry, "tests/fixtures/onnx/wide.yaml", &src).unwrap_err();
    assert!(
        e.contains("tests/fixtures/onnx/empty.onnx: the model file is empty"),
        "{e}"
    );
}

#[test]
fn the_guard_refuses_nan_infinity_and_out_of_range() {
    let b = [(-1.5f32, 1.5f32); 4];
    assert_eq!(guard(&[0.2, -1.0, 1.5, 0.0], &b), Ok(()));
    assert_eq!(
        guard(&[0.2, f32::NAN, 0.0, 0.0], &b),
        Err(GuardTrip::NotFinite { index: 1 })
    );
    assert_eq!(
        guard(&[0.2, 0.0, f32::NEG_INFINITY, 0.0], &b),
        Err(GuardTrip::NotFinite { index: 2 })
    );
    assert_eq!(
        guard(&[0.0, 0.0, 0.0, 1.6], &b),
        Err(GuardTrip::OutOfRange {
            index: 3,
            value: 1.6
        })
    );
}

/// A garbage policy behind a fallback: the guard fails the leaf on its first action, the
/// scripted pick lifts the cube, and the refusal is counted.
#[test]
fn a_refused_action_hands_over_to_the_scripted_fallback() {
    let registry = arbor::skills::arm_registry();
    for garbage in ["nan.onnx", "huge.onnx"] {
        let src = format!(
            "version: 1\ntask: stack\ninclude: [../../../trees/pick.yaml]\ntree:\n  fallback:\n    - policy: {{ model: {garbage}, observation: \"ee_to_cubeA, gripper_fingers\" }}\n    - subtree: pick\n      object: cubeA\n"
        );
        let plan = plan_tree(&registry, "tests/fixtures/onnx/guarded.yaml", &src).unwrap();
        let lift = "goal={condition: {all: [{holding: {object: cubeA}}, {lifted: {object: cubeA}}]}, hold_s: 0}";
        let s = arm_setup(
            plan.clone(),
            &[lift, "robot.osc={kp: 1500, kp_orientation: 1500}"],
        )
        .unwrap();
        let e = s.episode(0, Keep::default(), 0).unwrap();
        assert_eq!(
            e.actions_refused, 1,
            "{garbage}: one refusal, then the scripted pick"
        );
        let policy = e
            .leaf_outcomes
            .iter()
            .find(|(i, _)| plan.nodes[*i].kind == "policy")
            .unwrap();
        assert_eq!(
            policy.1,
            [0, 1, 0],
            "{garbage}: the policy leaf failed once"
        );
        assert!(
            e.success,
            "{garbage}: the scripted pick lifted the cube: {}",
            e.goal_detail
        );
    }
}

/// The committed pick and place policies stack cubeA on cubeB: the leaf runs the model at the control rate
/// against the physics (a smoke test of the whole path; the success rate is measured by
/// `run-tree trees/stack_learned.yaml --episodes 1000`).
#[test]
fn the_committed_policies_stack_the_cube() {
    let s = load_arm(Path::new("trees/stack_learned.yaml"), &["horizon=300"]).unwrap();
    let mut lifted = 0;
    for i in 0..4 {
        let e = s.episode(i, Keep::default(), 5).unwrap();
        assert_eq!(e.actions_refused, 0);
        lifted += usize::from(e.success);
    }
    // The README's 99.3 %.
    assert!(lifted >= min_successes(0.993, 4), "{lifted}/4 stacked");
}

/// The learned hit leaf runs in the air-hockey scene through the PD chain: it strikes the puck
/// into the goal in most episodes (its rate over 1,000 is in the README) and the guard never
/// has to step in.
#[test]
fn the_committed_hit_policy_scores() {
    let s = load_hockey(Path::new("trees/hockey_hit_learned.yaml"), &[]).unwrap();
    let mut scored = 0;
    for i in 0..6 {
        let e = s.episode(i, Keep::default(), 3).unwrap();
        assert_eq!(e.actions_refused, 0);
        scored += usize::from(e.success);
    }
    // The README's 81.0 %.
    assert!(scored >= min_successes(0.81, 6), "{scored}/6 scored");
}

#[test]
fn an_observation_of_the_wrong_width_is_an_error_not_a_panic() {
    let policy = load(&format!("{FIX}/tiny_torchscript.onnx"), 5).unwrap();
    let mut s = Arc::new(policy).session().unwrap();
    let e = s.run(&[0.0; 3]).unwrap_err().to_string();
    assert!(e.contains("3 values") && e.contains("takes 5"), "{e}");
    // The session still runs a right-sized observation after the refusal.
    assert!(s.run(&[0.0; 5]).is_ok());
}

#[test]
fn the_action_port_declares_the_wrist_turn_or_says_what_fits() {
    let registry = arbor::skills::arm_registry();
    let tree = |extra: &str| {
        format!(
            "version: 1\ntask: stack\ntree:\n  policy:\n    model: tiny_torchscript.onnx\n    observation: ee_to_cubeA, gripper_fingers\n{extra}"
        )
    };
    let e = plan_tree(
        &registry,
        "tests/fixtures/onnx/act.yaml",
        &tree("    action: dx, dy\n"),
    )
    .unwrap_err();
    assert!(e.starts_with("tests/fixtures/onnx/act.yaml:4:"), "{e}");
    assert!(
        e.contains("`action` [dx, dy] is not an action of this scene: give [dx, dy, dz, grip] or [dx, dy, dz, grip, dyaw]"),
        "{e}"
    );
    let e = plan_tree(
        &registry,
        "tests/fixtures/onnx/act.yaml",
        &tree("    action: dx, dy, dz, grip, dyaw\n    align: cubeA\n"),
    )
    .unwrap_err();
    assert!(
        e.contains("`align: cubeA` and the action's [dyaw] both turn the wrist"),
        "{e}"
    );
    // The 4-wide fixture is not a 5-wide action: the model's contract is checked as before.
    let e = plan_tree(
        &registry,
        "tests/fixtures/onnx/act.yaml",
        &tree("    action: dx, dy, dz, grip, dyaw\n"),
    )
    .unwrap_err();
    assert!(e.contains("action [dx, dy, dz, grip, dyaw]"), "{e}");
}

/// The wrist's turn as an action: dyaw is the share of the most the OSC turns its yaw goal in a
/// control period (1.5 rad/s × 50 ms = 0.075 rad), so six periods at +1 turn the last wrist
/// joint (vertical when the gripper points down) by about 0.45 rad, six at −1 turn it back, and
/// six at 0.5 turn it half as far; the gripper holds the cube all the while. The stacking
/// trees' OSC gains (the scene's defaults follow a turn more slowly).
#[test]
fn dyaw_turns_the_wrist_at_the_osc_yaw_rate() {
    use arbor::learn::Reward;
    use arbor::run::AgentEnv;
    let dir = std::env::temp_dir().join(format!("arbor-dyaw-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("turn.yaml");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/stack.yaml");
    std::fs::write(
        &file,
        format!(
            "version: 1\ntask: stack\nworld: {{ scene: {}, start: {{ in_hand: cubeA }}, horizon: 60, robot: {{ osc: {{ kp: 1500, kp_orientation: 1500 }} }} }}\nblackboard: {{ source: cubeA, target: cubeB }}\ntree:\n  agent: {{ observation: joint_positions, action: \"dx, dy, dz, grip, dyaw\" }}\n",
            scene.display()
        ),
    )
    .unwrap();
    let mut env = AgentEnv::open(&file, &[], Reward::Goal).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(env.spec().action, ["dx", "dy", "dz", "grip", "dyaw"]);
    let mut out = env.reset(0, 0).unwrap();
    let q6 = |obs: &[f32]| f64::from(obs[6]);
    let start = q6(&out.obs);
    let mut turn = |dyaw: f32, out: &mut arbor::run::StepOut| {
        let before = q6(&out.obs);
        for _ in 0..6 {
            *out = env.step(&[0.0, 0.0, 0.0, 1.0, dyaw]).unwrap();
        }
        // Still periods let the joint settle on its goal.
        for _ in 0..6 {
            *out = env.step(&[0.0, 0.0, 0.0, 1.0, 0.0]).unwrap();
        }
        q6(&out.obs) - before
    };
    let full = turn(1.0, &mut out);
    assert!(
        (full.abs() - 0.45).abs() < 0.05,
        "+1 for 6 periods turned {full} rad"
    );
    let back = turn(-1.0, &mut out);
    assert!((back + full).abs() < 0.05, "-1 turned {back} after {full}");
    assert!((q6(&out.obs) - start).abs() < 0.05);
    let half = turn(0.5, &mut out);
    assert!(
        (half / full - 0.5).abs() < 0.1,
        "0.5 turned {half}, 1 turned {full}"
    );
    assert!(out.end.is_none(), "the cube is still held: {:?}", out.end);
    std::fs::remove_dir_all(&dir).ok();
}

/// A committed model says nothing of the machine or script that trained it: no exporter stack
/// traces, no file paths, no module hierarchy (arbor.training.train_bc strips them at export).
#[test]
fn committed_models_carry_no_trace_of_the_training_machine() {
    let mut seen = 0;
    for entry in std::fs::read_dir("models").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "onnx") {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        for trace in [
            "stack_trace",
            "site-packages",
            ".py\"",
            "/home/",
            "/root/",
            "/work/",
            "__main__",
            "torch.nn.modules",
        ] {
            assert!(!text.contains(trace), "{} holds `{trace}`", path.display());
        }
        seen += 1;
    }
    assert!(seen >= 3, "{seen} models");
}

/// `n` episodes of `seed` of an arm tree whose learned leaves the README claims succeed at
/// `rate`: they succeed in most of the batch (`min_successes`), and never through the guard.
fn succeeds_at_its_rate(tree: &str, seed: u64, n: usize, rate: f64, done: &str) {
    succeeds_at_its_rate_in(tree, &[], seed, n, rate, done);
}

/// [`succeeds_at_its_rate`] with `--world` overrides.
fn succeeds_at_its_rate_in(tree: &str, world: &[&str], seed: u64, n: usize, rate: f64, done: &str) {
    let s = load_arm(Path::new(tree), world).unwrap();
    let eps = s.episodes(seed, n, 2).unwrap();
    let ok = eps.iter().filter(|e| e.success).count();
    assert!(ok >= min_successes(rate, n), "{tree}: {ok}/{n} {done}");
    assert!(eps.iter().all(|e| e.actions_refused == 0), "{tree}");
}

/// The cloned leaves alone, like for like with seed 001 (±0.15 m, the wrist's turn learned):
/// the README's 96.6 % (seed 1).
#[test]
fn the_cloned_policies_stack_at_seed_001s_range() {
    succeeds_at_its_rate("trees/stack_cloned.yaml", 11, 6, 0.966, "stacked");
}

/// The cloned leaves under a camera with 1 cm of noise per axis, which they never trained on:
/// they observe the scene's estimate, smoothed where each cube holds still (on the table, in the
/// hand), and stack at the README's 94.8 % (seed 1; 58.3 % when they saw each noisy frame).
#[test]
fn the_cloned_policies_stack_through_a_noisy_camera() {
    succeeds_at_its_rate_in(
        "trees/stack_cloned.yaml",
        &["faults.obs_noise_m=0.01"],
        12,
        20,
        0.948,
        "stacked",
    );
}

/// SAC's pick, learned from scratch in its slot (seed 001's test of a subtask: from 10 cm above
/// the cube, the wrist held, ±0.15 m): the README's 92.1 % (seed 6000).
#[test]
fn the_sac_pick_learned_from_scratch_lifts_the_cube() {
    succeeds_at_its_rate("trees/pick_agent_above.yaml", 21, 8, 0.921, "lifted");
}

/// A learned leaf's joint features are as wide as the scene's arm: a 5-input model observing
/// `joint_positions` loads for an arm driving five joints and is refused, at load and naming
/// both widths, for the scene's seven.
#[test]
fn joint_features_are_as_wide_as_the_scenes_arm() {
    let dir = std::env::temp_dir().join(format!("arbor-layout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        format!("{FIX}/tiny_torchscript.onnx"),
        dir.join("tiny_torchscript.onnx"),
    )
    .unwrap();
    let tree = dir.join("joints.yaml");
    std::fs::write(
        &tree,
        "version: 1\ntask: stack\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  policy:\n    model: tiny_torchscript.onnx\n    observation: joint_positions\n    action: dx, dy, dz, grip\n",
    )
    .unwrap();
    let five = [
        "robot.arm_joints=[right_j0, right_j1, right_j2, right_j3, right_j4]".to_string(),
        "robot.q0=[0, -1.18, 0, 2.18, 0]".to_string(),
        "robot.osc.torque_limits=[]".to_string(),
    ];
    if let Err(e) = arbor::run::load(&tree, &five) {
        panic!("five joints, five inputs: {e}");
    }
    let e = arbor::run::load(&tree, &[])
        .err()
        .expect("seven joints, five inputs");
    let m = e.to_string();
    assert!(
        m.contains("joints.yaml:5:3") && m.contains("takes [batch, 5]") && m.contains("has 7"),
        "{m}"
    );
}
