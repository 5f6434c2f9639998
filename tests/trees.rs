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
