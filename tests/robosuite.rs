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
    serde_json::from_str(&text).expect("the report is JSON")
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

/// The rates measured over 1,000 episodes (docs/worlds.md has the commands).
/// 1,000 of 1,000 on seed 7001: 99.7 % is the lower end of its 95 % interval.
const PANDA_COMMAND_RATE: f64 = 0.997;
/// 1,000 of 1,000 on seed 7003, likewise.
const PANDA_TORQUE_RATE: f64 = 0.997;
