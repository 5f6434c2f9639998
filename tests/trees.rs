//! Every shipped tree is validated and runs an episode: a file in `trees/` that stopped
//! loading, or whose first episode errs, fails here rather than in a user's hands.

use arbor::run::{RunPlan, execute, load, validate};

#[test]
fn every_tree_validates_and_runs_an_episode() {
    let mut files: Vec<_> = std::fs::read_dir("trees")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 18, "{files:?}");
    for f in &files {
        let nodes = validate(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!(nodes > 0, "{}", f.display());
        let loaded = load(f, &[]).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let plan = RunPlan {
            max_ticks: 10_000,
            ..RunPlan::new(f.clone())
        };
        let r = execute(&loaded, &plan, &|_| {})
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()))
            .report;
        let name = f.display().to_string();
        if r.json.get("episodes").is_some() {
            assert_eq!(r.json["episodes"], 1, "{name}");
            assert_eq!(
                r.json["errors"],
                serde_json::json!([]),
                "{name}: {}",
                r.text
            );
            assert_eq!(r.json["partial"], false, "{name}");
        } else {
            // An engine-only tree on its clock.
            assert_ne!(r.json["status"], "running (max ticks reached)", "{name}");
        }
    }
}

/// A subtree's `ports:` give each port a default: a call that leaves a port out gets it, a call
/// that remaps it gets its own (wait 0.1 s, then 0.2 s: 7 ticks at 20 Hz, where both defaults
/// would take 5 and both remaps 9), and the export writes the default at the call.
#[test]
fn subtree_ports_take_their_defaults_unless_a_call_remaps_them() {
    let f = std::path::PathBuf::from("tests/fixtures/trees/subtree_ports.yaml");
    let loaded = load(&f, &[]).unwrap_or_else(|e| panic!("{e}"));
    let r = execute(&loaded, &RunPlan::new(f.clone()), &|_| {})
        .unwrap()
        .report;
    assert_eq!(r.json["status"], "success", "{}", r.text);
    assert_eq!(r.json["ticks"], 7, "{}", r.json);
    let plan = arbor::run::plan_tree(&f).unwrap().0;
    let calls: Vec<_> = plan.nodes.iter().filter(|n| n.kind == "subtree").collect();
    assert_eq!(calls.len(), 2);
    for (call, want) in calls.iter().zip([0.1, 0.2]) {
        let (k, v) = &call.remaps[0];
        assert_eq!((k.as_str(), v.to_string()), ("seconds", want.to_string()));
    }
}

/// Where cubeA ends after `tree` primes past the tower it stands on (cubeB), and whether the
/// prime arrived.
fn prime_past_the_tower(tree: &std::path::Path) -> (f64, bool) {
    use arbor::task::Scene;
    let setup = arbor::run::load_arm(tree, &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut env = setup.scene(0, 1).unwrap();
    let mut ctl =
        arbor::run::Controller::new(setup.plan.clone(), arbor::skills::arm_registry()).unwrap();
    ctl.reset(&mut env).unwrap();
    let mut status = arbor::bt::Status::Running;
    for _ in 0..200 {
        status = ctl.act(&mut env).unwrap();
        if status != arbor::bt::Status::Running {
            break;
        }
        env.step_period();
    }
    let a = env.truth().position("cubeA").unwrap();
    (a.z, status == arbor::bt::Status::Success)
}

/// `prime` with a clearance passes over a tower between the hand and its target instead of
/// sweeping through it: cubeA still stands on cubeB (its centre 5 cm + 2 cm above the table at
/// 0.8 m), where the same prime without one knocks it to the table.
#[test]
fn a_prime_with_clearance_passes_over_a_tower_in_its_way() {
    let f = std::path::Path::new("tests/fixtures/trees/clear_tower.yaml");
    let (z, arrived) = prime_past_the_tower(f);
    assert!(arrived, "the prime arrived over cubeC");
    assert!((z - 0.87).abs() < 0.003, "cubeA stands on cubeB: z {z}");
    let text = std::fs::read_to_string(f).unwrap();
    let scenes = std::fs::canonicalize("scenes").unwrap();
    let none = text
        .replace("clearance: 0.03,", "clearance: 0.0,")
        .replace("../../../scenes", &scenes.display().to_string());
    let straight = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("clear_tower_none.yaml");
    std::fs::write(&straight, none).unwrap();
    let (z, _) = prime_past_the_tower(&straight);
    assert!(z < 0.83, "straight through, cubeA is knocked off: z {z}");
}

/// The towers over the subtree library stack at the rates measured over 1,000 episodes on
/// other seeds (docs/stacking.md): a short run must reach their binomial floor.
#[test]
fn the_library_towers_of_four_and_five_stack() {
    for (tree, rate, n) in [
        ("trees/tower4.yaml", TOWER4_RATE, 12),
        ("trees/tower5.yaml", TOWER5_RATE, 12),
    ] {
        let f = std::path::PathBuf::from(tree);
        let loaded = load(&f, &[]).unwrap_or_else(|e| panic!("{e}"));
        let plan = RunPlan {
            seed: 4321,
            episodes: arbor::run::Episodes::Run(n),
            threads: 2,
            ..RunPlan::new(f.clone())
        };
        let r = execute(&loaded, &plan, &|_| {}).unwrap().report;
        let wins = r.json["successes"].as_u64().unwrap() as usize;
        let floor = crate::claim::min_successes(rate, n);
        assert!(
            wins >= floor,
            "{tree}: {wins} of {n} (floor {floor})\n{}",
            r.text
        );
    }
}

/// 999 / 1,000 on seed 15: 99.4 % is the lower end of its 95 % interval.
const TOWER4_RATE: f64 = 0.994;
/// 936 / 1,000 on seed 14: 91.9 %, likewise.
const TOWER5_RATE: f64 = 0.919;
