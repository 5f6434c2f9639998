//! Every status change is a `tracing` event carrying the node path: seen as a user sees them,
//! in `run-tree`'s own log (`RUST_LOG=arbor::bt=trace`), in a process of its own. In this
//! test binary a scoped subscriber shares the callsites' interest cache with every other
//! test's thread, which could leave these callsites cached as unwanted (the clean-clone CI
//! runs at 3e88cd1 and b0aac5e saw no events).

use std::process::Command;

/// `text` without its ANSI escape sequences (the log's colours).
fn plain(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            // CSI: ESC [ parameters, ended by a letter.
            for d in chars.by_ref() {
                if d.is_ascii_alphabetic() {
                    break;
                }
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// `node=… from="…" to="…"` of each status line of `run-tree`'s trace log.
fn status_changes(log: &str) -> Vec<(String, String, String)> {
    let log = plain(log);
    let field = |line: &str, key: &str| -> Option<String> {
        let rest = &line[line.find(&format!(" {key}="))? + key.len() + 2..];
        let v = rest.split(' ').next()?;
        Some(v.trim_matches('"').to_owned())
    };
    log.lines()
        .filter(|l| l.contains("arbor::bt") && l.contains(" status "))
        .filter_map(|l| Some((field(l, "node")?, field(l, "from")?, field(l, "to")?)))
        .collect()
}

#[test]
fn status_changes_are_trace_events_with_the_node_path() {
    let dir = std::env::temp_dir().join(format!("arbor-tracing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tree = dir.join("t.yaml");
    let src =
        "version: 1\ntree:\n  sequence:\n    - always_success\n    - inverter: always_failure\n";
    std::fs::write(&tree, src).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .arg(&tree)
        .env("RUST_LOG", "arbor::bt=trace")
        .env("NO_COLOR", "1")
        .output()
        .expect("run-tree runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let events = status_changes(&String::from_utf8_lossy(&out.stderr));
    let got: Vec<(&str, &str, &str)> = events
        .iter()
        .map(|(n, f, t)| (n.as_str(), f.as_str(), t.as_str()))
        .collect();
    assert_eq!(
        got,
        [
            // A control node runs before its children change, as in BehaviorTree.CPP.
            ("tree/sequence", "idle", "running"),
            ("tree/sequence[0]/always_success", "idle", "success"),
            ("tree/sequence[1]/inverter", "idle", "running"),
            (
                "tree/sequence[1]/inverter/always_failure",
                "idle",
                "failure"
            ),
            // A finishing node resets its children before its own status is recorded.
            (
                "tree/sequence[1]/inverter/always_failure",
                "failure",
                "idle"
            ),
            ("tree/sequence[1]/inverter", "running", "success"),
            ("tree/sequence[0]/always_success", "success", "idle"),
            ("tree/sequence[1]/inverter", "success", "idle"),
            ("tree/sequence", "running", "success"),
        ]
    );
}
