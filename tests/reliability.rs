//! Failure handling as a property of the runner: a panicking episode is caught and listed while
//! the others finish; a numerical blow-up or a non-finite command ends its episode as a failure
//! that says why; a run stopped by SIGTERM still writes its report, marked partial.

use std::path::Path;
use std::sync::Arc;

use arbor::bt::{KindSpec, Leaf, LeafContext, Loader, Status};
use arbor::run::{Episodes, Loaded, RunPlan, Setup, execute, load_arm, load_hockey};
use arbor::task::{ArmCommand, ArmEnv, ArmView, HockeyEnv};
use nalgebra::Vector2;

/// Panics on its first tick when cubeA starts on the +y side of the table (about half the
/// scenes); succeeds otherwise.
struct Boom;
impl Leaf<ArmEnv> for Boom {
    fn on_running(&mut self, cx: &mut LeafContext<'_, ArmEnv>) -> Status {
        let y = cx.ctx.object_position("cubeA").expect("cubeA").y;
        if y > 0.0 {
            panic!("boom: cubeA at y = {y:.3}");
        }
        Status::Success
    }
}

/// Commands a motion that is not a number.
struct NanCommand;
impl Leaf<ArmEnv> for NanCommand {
    fn on_running(&mut self, cx: &mut LeafContext<'_, ArmEnv>) -> Status {
        cx.ctx.set_command(ArmCommand {
            delta: [f64::NAN, 0.0, 0.0],
            grip: -1.0,
        });
        Status::Running
    }
}

/// Gives the puck an absurd velocity (10 km/s), as a physics blow-up would.
struct NanPuck;
impl Leaf<HockeyEnv> for NanPuck {
    fn on_running(&mut self, cx: &mut LeafContext<'_, HockeyEnv>) -> Status {
        if cx.ctx.now() > 0.1 {
            cx.ctx
                .set_puck(Vector2::new(0.0, 0.0), Vector2::new(-1.0e4, 0.0), 0.0);
        }
        Status::Running
    }
}

fn arm_with(kind: &str, leaf: fn() -> Box<dyn Leaf<ArmEnv>>) -> Setup<ArmEnv> {
    let mut s = load_arm(Path::new("trees/stack.yaml"), &[]).unwrap();
    s.registry
        .register(
            KindSpec::action(kind, "a test leaf"),
            Arc::new(move |_| Ok(leaf())),
        )
        .unwrap();
    let src = format!(
        "version: 1\ntask: stack\nblackboard: {{source: cubeA, target: cubeB}}\ntree:\n  {kind}: {{}}\n"
    );
    s.plan = Loader::new(&s.registry)
        .plan_str("test.yaml", &src)
        .unwrap();
    s
}

fn run(loaded: &Loaded, episodes: usize) -> arbor::run::Report {
    let plan = RunPlan {
        seed: 3,
        episodes: Episodes::Run(episodes),
        threads: 2,
        max_ticks: 1000,
        ..RunPlan::new("test.yaml")
    };
    execute(loaded, &plan, &|_| {}).unwrap().report
}

#[test]
fn a_panicking_episode_is_listed_and_the_others_finish() {
    let loaded = Loaded::new(arm_with("boom", || Box::new(Boom)));
    let r = run(&loaded, 8);
    let errors = r.json["errors"].as_array().unwrap();
    let failed = r.json["failed_episodes"].as_array().unwrap();
    // Every episode either finished (and the tree succeeded, so only the goal can fail it) or
    // is listed as an error with its seed and the panic's message and place.
    assert!(
        !errors.is_empty(),
        "no scene put cubeA at y > 0: {}",
        r.text
    );
    assert!(errors.len() < 8, "every episode panicked: {}", r.text);
    assert_eq!(r.json["episodes"], 8);
    for e in errors {
        let i = e["episode"].as_u64().unwrap() as usize;
        assert_eq!(e["seed"], arbor::run::episode_seed(3, i));
        let m = e["message"].as_str().unwrap();
        assert!(m.starts_with("panicked: boom: cubeA at y = "), "{m}");
        assert!(m.contains("tests/reliability.rs:"), "no location: {m}");
        assert!(!failed.iter().any(|f| f.as_u64() == Some(i as u64)));
    }
    assert!(!r.all_succeeded);
    assert!(
        r.text
            .contains(&format!("errors: {} episodes gave no result", errors.len())),
        "{}",
        r.text
    );
    assert_eq!(r.json["partial"], false);
}

#[test]
fn a_non_finite_command_ends_the_episode_as_a_failure_saying_why() {
    let loaded = Loaded::new(arm_with("nan_command", || Box::new(NanCommand)));
    let r = run(&loaded, 2);
    assert_eq!(r.json["successes"], 0);
    assert_eq!(r.json["errors"].as_array().unwrap().len(), 0);
    for f in r.json["failures"].as_array().unwrap() {
        let why = f["goal"].as_str().unwrap();
        assert!(why.starts_with("non-finite command"), "{why}");
        // It ended at once: the first period's command was refused, the world not stepped on.
        assert!(why.contains("t = 0.000 s"), "{why}");
    }
}

#[test]
fn a_body_that_blows_up_ends_the_episode_naming_the_body() {
    let mut s = load_hockey(Path::new("trees/hockey_defend.yaml"), &[]).unwrap();
    s.registry
        .register(
            KindSpec::action("nan_puck", "a test leaf"),
            Arc::new(|_| Ok(Box::new(NanPuck))),
        )
        .unwrap();
    s.plan = Loader::new(&s.registry)
        .plan_str(
            "test.yaml",
            "version: 1\ntask: hockey\ntree:\n  nan_puck: {}\n",
        )
        .unwrap();
    let r = run(&Loaded::new(s), 2);
    assert_eq!(r.json["successes"], 0);
    for f in r.json["failures"].as_array().unwrap() {
        let why = f["goal"].as_str().unwrap();
        assert!(why.starts_with("numerical blow-up: body puck "), "{why}");
    }
}

#[test]
fn sigterm_stops_a_run_with_its_partial_report_and_no_half_written_file() {
    let dir = std::env::temp_dir().join(format!("arbor-sigterm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("report.json");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .args([
            "trees/stack.yaml",
            "--episodes",
            "500",
            "--threads",
            "2",
            "--json",
        ])
        .arg(&json)
        .arg("--mcap")
        .arg(dir.join("mcap"))
        .arg("--plot")
        .arg(dir.join("plot"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Let a few episodes finish (one takes about 0.15 s a core), then ask it to stop.
    std::thread::sleep(std::time::Duration::from_millis(2500));
    let killed = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["partial"], true);
    assert_eq!(report["episodes_requested"], 500);
    let n = report["episodes"].as_u64().unwrap();
    assert!(n < 500, "{n} episodes: the run was not stopped");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("partial: stopped after"), "{stdout}");
    // Nothing that stands for the whole run was written, and no file is half there.
    for sub in ["mcap", "plot"] {
        assert!(!dir.join(sub).exists(), "{sub} written by a stopped run");
    }
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, ["report.json"], "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
