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
