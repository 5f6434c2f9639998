//! `run-tree --record`: a LeRobot v3.0 dataset (or `.npz`) opened by an independent reader,
//! python/arbor/training/check_dataset.py (run by its path: it imports nothing of arbor) with
//! pyarrow and numpy, as LeRobot opens it, in the venv of tests/pyenv.

use std::path::{Path, PathBuf};
use std::process::Command;

fn run_tree(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .args(args)
        .output()
        .expect("run-tree runs");
    assert!(
        out.status.code() == Some(0) || out.status.code() == Some(1),
        "run-tree {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

use crate::pyenv::python;

fn check(path: &Path) -> serde_json::Value {
    let out = Command::new(python())
        .arg("python/arbor/training/check_dataset.py")
        .arg(path)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "check_dataset {}: {}",
        path.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("a JSON summary")
}

/// A JSON array of strings.
fn strings(v: &serde_json::Value) -> Vec<&str> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect()
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    let _ = std::fs::remove_file(&d);
    d
}

#[test]
fn a_recording_is_a_lerobot_v3_dataset() {
    let dir = scratch("ds_lerobot");
    let d = dir.to_str().unwrap();
    run_tree(&[
        "trees/stack.yaml",
        "--episodes",
        "3",
        "--seed",
        "2",
        "--record",
        d,
    ]);
    let s = check(&dir);
    assert_eq!(s["episodes"], 3);
    let tasks = strings(&s["tasks"]);
    // Every leaf of the scripted tree acted, each a subtask label.
    for leaf in [
        "pick/sequence[0]/prime",
        "pick/sequence[2]/grasp",
        "place/sequence[2]/ungrasp",
    ] {
        assert!(
            tasks.iter().any(|t| t.ends_with(leaf)),
            "{leaf} in {tasks:?}"
        );
    }
    for f in [
        "observation.ee_to_cubeA",
        "observation.gripper_fingers",
        "observation.grip_height",
        "action",
        "timestamp",
        "task_index",
    ] {
        assert!(
            s["features"].as_array().unwrap().iter().any(|x| x == f),
            "{f}"
        );
    }
    assert!(s["success"].as_array().unwrap().iter().all(|x| x == true));
    // The seeds are the run's episode seeds.
    let want: Vec<String> = (0..3)
        .map(|i| arbor::run::episode_seed(2, i).to_string())
        .collect();
    let got: Vec<String> = s["seed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap().to_owned())
        .collect();
    assert_eq!(got, want);
    // Written by rename: nothing is left beside it.
    let leftovers: Vec<_> = std::fs::read_dir(dir.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".ds_lerobot."))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn failed_episodes_are_left_out_unless_asked_for() {
    // A horizon of 20 control periods (1 s) is too short to stack.
    let dir = scratch("ds_failed");
    let d = dir.to_str().unwrap();
    run_tree(&[
        "trees/stack.yaml",
        "--episodes",
        "2",
        "--world",
        "horizon=20",
        "--record",
        d,
    ]);
    assert_eq!(check(&dir)["episodes"], 0);
    run_tree(&[
        "trees/stack.yaml",
        "--episodes",
        "2",
        "--world",
        "horizon=20",
        "--record",
        d,
        "--record-all",
    ]);
    let s = check(&dir);
    assert_eq!(s["episodes"], 2);
    assert_eq!(
        s["frames"], 40,
        "20 frames per episode, one per control period"
    );
    assert!(s["success"].as_array().unwrap().iter().all(|x| x == false));
}

#[test]
fn npz_holds_the_same_frames() {
    let dir = scratch("ds_same");
    let npz = scratch("ds_same.npz");
    run_tree(&[
        "trees/stack.yaml",
        "--episodes",
        "2",
        "--record",
        dir.to_str().unwrap(),
    ]);
    run_tree(&[
        "trees/stack.yaml",
        "--episodes",
        "2",
        "--record",
        npz.to_str().unwrap(),
        "--format",
        "npz",
    ]);
    let (a, b) = (check(&dir), check(&npz));
    assert_eq!(a["frames"], b["frames"]);
    assert_eq!(a["tasks"], b["tasks"]);
    assert_eq!(a["seed"], b["seed"]);
}

/// DAgger: the learned tree acts, the scripted expert labels; its leaves are the subtasks.
#[test]
fn an_expert_labels_the_learner_s_states() {
    let dir = scratch("ds_dagger");
    run_tree(&[
        "trees/stack_learned.yaml",
        "--episodes",
        "2",
        "--record",
        dir.to_str().unwrap(),
        "--record-all",
        "--expert",
        "trees/stack_demo.yaml",
    ]);
    let s = check(&dir);
    assert_eq!(s["episodes"], 2);
    let tasks = strings(&s["tasks"]);
    assert!(
        tasks
            .iter()
            .all(|t| t.contains("/pick") || t.contains("/place/")),
        "{tasks:?}"
    );
    assert!(
        !tasks.iter().any(|t| t.contains("policy")),
        "labels are the expert's leaves"
    );
}

#[test]
fn recording_a_tree_without_a_scene_is_an_input_error() {
    let dir = scratch("ds_clock");
    let out = Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .args(["trees/demo.yaml", "--record", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("trees/demo.yaml") && err.contains("no `task:`"),
        "{err}"
    );
    assert!(!dir.exists(), "nothing written");
}

/// DAgger's mixture policy: with β = 1 the expert's command drives the robot every period, so a
/// learner that only waits still stacks the cube; with β = 0 it does not.
#[test]
fn the_expert_mix_hands_the_robot_to_the_expert() {
    let dir = scratch("ds_mix");
    std::fs::create_dir_all(&dir).unwrap();
    let learner = dir.join("idle.yaml");
    std::fs::write(
        &learner,
        "version: 1\ntask: stack\nrate_hz: 20\n\
         world:\n  placement: { range_m: 0.08 }\n  robot: { osc: { kp: 1500, kp_orientation: 1500 } }\n  horizon: 200\n\
         blackboard: { source: cubeA, target: cubeB }\n\
         tree:\n  reactive_fallback:\n    - sequence:\n        - on_top: { object: cubeA, on: cubeB }\n\
         \x20       - inverter: { child: { holding: { object: cubeA } } }\n\
         \x20   - wait: { seconds: 30 }\n",
    )
    .unwrap();
    let rate = |beta: &str| {
        let rec = dir.join(format!("rec_{beta}"));
        let json = dir.join(format!("run_{beta}.json"));
        run_tree(&[
            learner.to_str().unwrap(),
            "--episodes",
            "2",
            "--seed",
            "3",
            "--record",
            rec.to_str().unwrap(),
            "--record-all",
            "--expert",
            "trees/stack_demo.yaml",
            "--expert-mix",
            beta,
            "--json",
            json.to_str().unwrap(),
        ]);
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        v["success_rate"].as_f64().unwrap()
    };
    assert_eq!(rate("1"), 1.0, "the expert drove: both stacked");
    assert_eq!(rate("0"), 0.0, "the idle learner drove: nothing stacked");
    let out = Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .args([learner.to_str().unwrap(), "--expert-mix", "1.5"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("1.5 is not a probability"), "{err}");
}

/// A dataset holds what the tree's learned leaves observe and what `--record-feature` asks
/// for, beside the scene's own: the learned defend's `mallet_to_puck_line`, and the crossing
/// of another catch line than the recorded default's −0.6.
#[test]
fn a_dataset_records_the_features_its_learned_leaves_and_the_flag_name() {
    let dir = scratch("ds_features");
    run_tree(&[
        "trees/hockey_defend_learned.yaml",
        "--episodes",
        "1",
        "--record",
        dir.to_str().unwrap(),
        "--record-all",
        "--record-feature",
        "puck_at_x-0.3",
    ]);
    let s = check(&dir);
    let features = strings(&s["features"]);
    for f in [
        "observation.puck_position",
        "observation.puck_at_x-0.6",
        "observation.mallet_to_puck_line",
        "observation.puck_at_x-0.3",
    ] {
        assert!(features.contains(&f), "{f} in {features:?}");
    }

    // A name the scene does not offer is refused before any episode runs, naming the flag.
    let out = Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .args(["trees/hockey_defend.yaml", "--record"])
        .arg(scratch("ds_bad_feature"))
        .args(["--record-feature", "puck_speeed"])
        .output()
        .expect("run-tree runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--record-feature puck_speeed"), "{err}");
}
