//! robosuite's own Stack controlled by arbor's trees (`python -m arbor.robosuite`), in a venv of
//! its own (tests/pyenv: robosuite 1.5.2, MuJoCo 3.3.7, numpy < 2, this build's wheel). A short
//! run at each command level, judged by robosuite's own `_check_success()`, must reach the
//! binomial floor of the rate measured over 1,000 episodes on another seed (docs/worlds.md):
//! the task-space level through robosuite's OSC_POSE at its default gains, and the torque level,
//! where arbor's OSC and robot model drive MuJoCo's joints every physics step.

use std::path::Path;
use std::process::Command;

use crate::claim::min_successes;
use crate::pyenv;

/// Runs `python -m arbor.robosuite` with `args`; its JSON report.
fn robosuite_run(args: &[&str], name: &str) -> serde_json::Value {
    robosuite_output(args, name).0
}

/// Runs `python -m arbor.robosuite` with `args`; its JSON report and what it printed.
fn robosuite_output(args: &[&str], name: &str) -> (serde_json::Value, String) {
    let py = pyenv::robosuite_python();
    let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let json = out_dir.join(format!("robosuite-{name}.json"));
    let out = Command::new(py)
        .args(["-m", "arbor.robosuite"])
        .args(args)
        .args(["--quiet", "--json"])
        .arg(&json)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "python -m arbor.robosuite {args:?}:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&json).expect("the report is written");
    let report = serde_json::from_str(&text).expect("the report is JSON");
    (report, String::from_utf8_lossy(&out.stdout).into_owned())
}

fn successes(report: &serde_json::Value) -> usize {
    report["successes"].as_u64().expect("successes") as usize
}

/// The Panda stacks through robosuite's OSC_POSE: 20 episodes at robosuite's ±0.08 m.
#[test]
fn the_panda_stacks_in_robosuite_through_its_own_controller() {
    let r = robosuite_run(
        &[
            "trees/stack_panda.yaml",
            "--robot",
            "Panda",
            "--episodes",
            "20",
            "--seed",
            "4242",
        ],
        "panda-command",
    );
    assert_eq!(r["episodes"], 20);
    assert_eq!(r["world"]["level"], "task_space", "{r}");
    let floor = min_successes(PANDA_COMMAND_RATE, 20);
    assert!(
        successes(&r) >= floor,
        "{} of 20 stacked (floor {floor}): {r}",
        successes(&r)
    );
    // The report is run-tree's: every leaf of the pick counted, episode by episode.
    let prime = &r["subtasks"]["tree/sequence[0]/pick/sequence[0]/prime"];
    assert_eq!(prime["attempts"], 20, "{r}");
    assert!(r["cost"]["ratio"].as_f64().expect("a cost") > 0.0);
}

/// The whole arbor stack on MuJoCo's physics: arbor's OSC drives the Panda's joints.
#[test]
fn arbors_osc_drives_robosuites_panda_at_the_torque_level() {
    let r = robosuite_run(
        &[
            "trees/stack_panda.yaml",
            "--robot",
            "Panda",
            "--level",
            "torque",
            "--episodes",
            "5",
            "--seed",
            "4243",
        ],
        "panda-torque",
    );
    assert_eq!(r["world"]["level"], "torque", "{r}");
    let floor = min_successes(PANDA_TORQUE_RATE, 5);
    assert!(
        successes(&r) >= floor,
        "{} of 5 stacked (floor {floor}): {r}",
        successes(&r)
    );
}

/// The cloned stack adapted in robosuite by DAgger (`trees/stack_cloned_robosuite.yaml`,
/// nothing scripted in its pick or place) stacks at seed 001's ±0.15 m through robosuite's
/// OSC_POSE at its default gains.
#[test]
fn the_cloned_stack_adapted_by_dagger_stacks_in_robosuite() {
    let r = robosuite_run(
        &[
            "trees/stack_cloned_robosuite.yaml",
            "--range",
            "0.15",
            "--free-base",
            "--episodes",
            "12",
            "--seed",
            "4244",
        ],
        "cloned-dagger",
    );
    let floor = min_successes(CLONED_DAGGER_RATE, 12);
    assert!(
        successes(&r) >= floor,
        "{} of 12 stacked (floor {floor}): {r}",
        successes(&r)
    );
    assert_eq!(r["actions_refused"], 0, "{r}");
}

/// DAgger's frames from robosuite: every period of a recorded episode is a frame labelled by
/// the expert ticked in shadow, its leaves named, written as run-tree's dataset.
#[test]
fn robosuite_frames_are_labelled_by_the_expert_in_shadow() {
    let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let npz = out_dir.join("robosuite-dagger-frames.npz");
    let npz_arg = npz.display().to_string();
    let (r, printed) = robosuite_output(
        &[
            "trees/stack_cloned.yaml",
            "--range",
            "0.15",
            "--free-base",
            "--episodes",
            "2",
            "--seed",
            "4245",
            "--record",
            &npz_arg,
            "--record-all",
            "--expert",
            "trees/stack_labeller.yaml",
            "--max-steps",
            "40",
        ],
        "dagger-frames",
    );
    assert_eq!(r["episodes"], 2, "{r}");
    assert_eq!(
        r["conditions"]["recorded"]["expert"],
        "trees/stack_labeller.yaml"
    );
    // 40 periods each, none stacked that early: every period a frame.
    assert!(printed.contains("(2 episodes, 80 frames)"), "{printed}");
    // Read back with numpy: the first frame of each episode is the expert's prime, and the
    // action is the arm's five components.
    let script = "import sys, numpy as np\n\
        d = np.load(sys.argv[1])\n\
        first = np.searchsorted(d['index'], [0, 40])\n\
        print(d['action'].shape, [str(d['tasks'][d['task_index'][k]]) for k in first])";
    let out = Command::new(pyenv::robosuite_python())
        .args(["-c", script])
        .arg(&npz)
        .output()
        .expect("python runs");
    let seen = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{seen}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(seen.starts_with("(80, 5)"), "{seen}");
    assert_eq!(
        seen.matches("/pick/reactive_fallback[4]/keep_running_until_failure/prime")
            .count(),
        2,
        "{seen}"
    );
}

/// The rates measured over 1,000 episodes (docs/worlds.md has the commands).
/// 1,000 of 1,000 on seed 7001: 99.7 % is the lower end of its 95 % interval.
const PANDA_COMMAND_RATE: f64 = 0.997;
/// 1,000 of 1,000 on seed 7003, likewise.
const PANDA_TORQUE_RATE: f64 = 0.997;
/// The cloned stack after DAgger in robosuite: 988 of 1,000 on seed 7030; 97.9 % is the lower
/// end of its 95 % interval.
const CLONED_DAGGER_RATE: f64 = 0.979;
