//! `run-tree` run as a binary: exit codes, output files, and what each subcommand prints.

use std::path::PathBuf;
use std::process::{Command, Output};

fn run_tree(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .args(args)
        .output()
        .expect("run-tree runs")
}

/// The run ended as a run does (0: every episode succeeded, 1: one failed), not with an error.
fn ran(o: &Output) {
    assert!(
        matches!(o.status.code(), Some(0) | Some(1)),
        "{}",
        text(&o.stderr)
    );
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("arbor-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn validate_accepts_good_trees_and_reports_every_bad_one_with_exit_2() {
    let o = run_tree(&["validate", "trees/demo.yaml"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(text(&o.stdout), "ok: trees/demo.yaml (13 nodes)\n");

    let o = run_tree(&[
        "validate",
        "trees/demo.yaml",
        "tests/bad/unknown_param.yaml",
        "tests/bad/wrong_children.yaml",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains(
            "error: tests/bad/unknown_param.yaml:4:5: tree/wait: unknown parameter `secnds`"
        ),
        "{err}"
    );
    assert!(err.contains("error: tests/bad/wrong_children.yaml:3:3: tree/if_then_else: `if_then_else` takes 2 or 3 children; found 1"), "{err}");
}

#[test]
fn validate_json_lists_located_errors() {
    let o = run_tree(&["validate", "--json", "tests/bad/missing_param.yaml"]);
    assert_eq!(o.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let e = &v["files"][0]["errors"][0];
    assert_eq!(v["files"][0]["ok"], false);
    assert_eq!(
        (e["line"].as_u64(), e["column"].as_u64()),
        (Some(4), Some(7))
    );
    assert_eq!(e["node_path"], "tree/sequence[0]/wait");
}

#[test]
fn a_missing_file_and_a_bad_flag_are_input_errors() {
    let o = run_tree(&["validate", "trees/nope.yaml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("trees/nope.yaml: cannot read tree file"),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(
        run_tree(&["validate", "--bogus", "trees/demo.yaml"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(run_tree(&["trees/nope.yaml"]).status.code(), Some(2));
}

#[test]
fn every_subcommand_has_help() {
    for sub in [
        vec!["--help"],
        vec!["validate", "--help"],
        vec!["show", "--help"],
        vec!["nodes", "--help"],
        vec!["export", "--help"],
    ] {
        let o = run_tree(&sub);
        assert_eq!(o.status.code(), Some(0));
        assert!(text(&o.stdout).contains("Usage:"), "{sub:?}");
    }
}

#[test]
fn show_prints_the_expanded_tree_and_dot() {
    let o = run_tree(&["show", "trees/demo.yaml"]);
    assert_eq!(o.status.code(), Some(0));
    let s = text(&o.stdout);
    assert!(s.contains("  subtree warm_up  pause={settle_s}    [subtree]\n    sequence    [control]\n      wait  seconds={pause}    [action]\n"), "{s}");
    let o = run_tree(&["show", "--dot", "trees/demo.yaml"]);
    let d = text(&o.stdout);
    assert!(d.starts_with("digraph tree {") && d.trim_end().ends_with('}'));
    assert_eq!(d.matches(" -> ").count(), 12, "13 nodes, 12 edges");
}

#[test]
fn nodes_lists_every_kind_with_ports_as_json() {
    let o = run_tree(&["nodes", "--json"]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let nodes = v["nodes"].as_array().unwrap();
    for k in [
        "sequence",
        "reactive_sequence",
        "fallback",
        "reactive_fallback",
        "parallel",
        "if_then_else",
        "while_do_else",
        "inverter",
        "force_success",
        "force_failure",
        "retry",
        "repeat",
        "run_once",
        "keep_running_until_failure",
        "timeout",
        "delay",
        "always_success",
        "always_failure",
        "wait",
    ] {
        assert!(nodes.iter().any(|n| n["name"] == k), "{k} missing");
    }
    let retry = nodes.iter().find(|n| n["name"] == "retry").unwrap();
    assert_eq!(retry["ports"][0]["name"], "n");
    assert_eq!(retry["ports"][0]["type"], "int");
    assert_eq!(retry["ports"][0]["required"], true);
}

#[test]
fn export_writes_btcpp_xml() {
    let out = tmp("demo.xml");
    let o = run_tree(&[
        "export",
        "trees/demo.yaml",
        "--to",
        "btcpp",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let xml = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "root");
    assert_eq!(root.attribute("BTCPP_format"), Some("4"));
    let trees: Vec<&str> = root
        .children()
        .filter(|n| n.has_tag_name("BehaviorTree"))
        .filter_map(|n| n.attribute("ID"))
        .collect();
    assert_eq!(trees, ["MainTree", "warm_up"]);
    let timeout = doc
        .descendants()
        .find(|n| n.has_tag_name("Timeout"))
        .unwrap();
    assert_eq!(timeout.attribute("msec"), Some("1000"));
    let retry = doc
        .descendants()
        .find(|n| n.has_tag_name("RetryUntilSuccessful"))
        .unwrap();
    assert_eq!(retry.attribute("num_attempts"), Some("3"));
    assert!(
        doc.descendants()
            .any(|n| n.has_tag_name("SubTree") && n.attribute("pause") == Some("{settle_s}"))
    );
}

#[test]
fn running_writes_a_jsonl_tick_log_and_a_groot2_btlog() {
    let jl = tmp("demo.jsonl");
    let bl = tmp("demo.btlog");
    let o = run_tree(&[
        "trees/demo.yaml",
        "--tick-log",
        jl.to_str().unwrap(),
        "--btlog",
        bl.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let all: Vec<serde_json::Value> = std::fs::read_to_string(&jl)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // A header naming the run, so it can be replayed.
    assert_eq!(all[0]["arbor_tick_log"], 1);
    assert_eq!(all[0]["tree"], "trees/demo.yaml");
    let lines: Vec<&serde_json::Value> = all.iter().filter(|l| l.get("node").is_some()).collect();
    // The first tick starts the root, then each node down to the warm-up wait, in that order
    // (BehaviorTree.CPP's: a control node runs before its children do); the last change is
    // the root's success.
    let starts: Vec<(&str, &str, &str, u64)> = lines[..4]
        .iter()
        .map(|l| {
            (
                l["node"].as_str().unwrap(),
                l["from"].as_str().unwrap(),
                l["to"].as_str().unwrap(),
                l["tick"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        starts,
        [
            ("tree/sequence", "idle", "running", 1),
            ("tree/sequence[0]/warm_up", "idle", "running", 1),
            ("tree/sequence[0]/warm_up/sequence", "idle", "running", 1),
            (
                "tree/sequence[0]/warm_up/sequence[0]/wait",
                "idle",
                "running",
                1
            ),
        ]
    );
    let last = lines.last().unwrap();
    assert_eq!(
        (last["node"].as_str(), last["to"].as_str()),
        (Some("tree/sequence"), Some("success"))
    );

    let b = std::fs::read(&bl).unwrap();
    assert_eq!(&b[..18], b"BTCPP4-FileLogger2");
    assert_eq!(b[18], 1);
    let n = i32::from_le_bytes(b[19..23].try_into().unwrap()) as usize;
    let xml = std::str::from_utf8(&b[23..23 + n]).unwrap();
    let doc = roxmltree::Document::parse(xml).unwrap();
    let uids: Vec<u16> = doc
        .descendants()
        .filter_map(|e| e.attribute("_uid"))
        .map(|u| u.parse().unwrap())
        .collect();
    let mut sorted = uids.clone();
    sorted.sort_unstable();
    assert_eq!(
        sorted,
        (1..=13).collect::<Vec<u16>>(),
        "one uid per node instance"
    );
    let path_of: std::collections::HashMap<u16, String> = doc
        .descendants()
        .filter_map(|e| {
            Some((
                e.attribute("_uid")?.parse().ok()?,
                e.attribute("_fullpath")?.to_string(),
            ))
        })
        .collect();
    let records: Vec<(u64, String, &str)> = b[23 + n + 8..]
        .chunks(9)
        .map(|r| {
            let mut t = [0u8; 8];
            t[..6].copy_from_slice(&r[..6]);
            let uid = u16::from_le_bytes([r[6], r[7]]);
            let status = ["idle", "running", "success", "failure"][r[8] as usize];
            (u64::from_le_bytes(t), path_of[&uid].clone(), status)
        })
        .collect();
    assert!(
        records.windows(2).all(|w| w[0].0 <= w[1].0),
        "records in time order"
    );
    let below = |parent: &str, p: &str| {
        p.len() > parent.len()
            && p.starts_with(parent)
            && matches!(&p[parent.len()..parent.len() + 1], "/" | "[")
    };
    let is_control = |p: &str| path_of.values().any(|q| below(p, q));
    // BehaviorTree.CPP's order: a control node is running before its children change in that
    // tick, and never jumps from idle to done; each record changes its node's status.
    let mut state: std::collections::HashMap<&str, &str> = std::collections::HashMap::new();
    for (i, (us, p, to)) in records.iter().enumerate() {
        let from = state.insert(p.as_str(), to).unwrap_or("idle");
        assert_ne!(from, *to, "record {i}: {p} to {to} twice");
        if is_control(p) {
            assert!(
                !(from == "idle" && (*to == "success" || *to == "failure")),
                "record {i}: {p} {from} -> {to}"
            );
        }
        if from == "idle" && *to == "running" {
            let earlier_child = records[..i].iter().any(|(u, q, _)| u == us && below(p, q));
            assert!(
                !earlier_child,
                "record {i}: {p} starts after one of its children in its tick"
            );
        }
    }
    // The root succeeds, then returns to idle, as BT.CPP's tree does when it finishes.
    let n_rec = records.len();
    let root = path_of[&1].as_str();
    assert_eq!(
        (records[n_rec - 1].1.as_str(), records[n_rec - 1].2),
        (root, "idle")
    );
    assert_eq!(records[n_rec - 2].2, "success");
    // Every change of the tick log is in the file, at its time, in its order.
    let mut logged: Vec<(u64, String, String)> = lines
        .iter()
        .map(|l| {
            let us = (l["t_s"].as_f64().unwrap() * 1e6).round() as u64;
            (
                us,
                l["node"].as_str().unwrap().to_string(),
                l["to"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let mut got: Vec<(u64, String, String)> = records
        .iter()
        .map(|(u, p, t)| (*u, p.clone(), t.to_string()))
        .collect();
    let added: Vec<_> = {
        let mut rest = got.clone();
        for l in &logged {
            let k = rest
                .iter()
                .position(|g| g == l)
                .unwrap_or_else(|| panic!("{l:?} is not in the .btlog"));
            rest.remove(k);
        }
        rest
    };
    assert_eq!(
        added,
        [(records[n_rec - 1].0, root.to_string(), "idle".to_string())],
        "the .btlog is the tick log and the root's return to idle"
    );
    logged.sort();
    got.sort();
    assert_eq!(got.len(), logged.len() + added.len());
}

#[test]
fn a_tree_that_fails_exits_1() {
    let f = tmp("fails.yaml");
    std::fs::write(
        &f,
        "version: 1\ntree:\n  sequence: [always_success, always_failure]\n",
    )
    .unwrap();
    let o = run_tree(&[f.to_str().unwrap(), "--json", "-"]);
    assert_eq!(o.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "failure");
    assert_eq!(v["ticks"], 1);
}

#[test]
fn the_docs_document_every_registered_node_kind() {
    let mut readme = std::fs::read_to_string("README.md").unwrap();
    for f in std::fs::read_dir("docs").unwrap() {
        let p = f.unwrap().path();
        if p.extension().is_some_and(|e| e == "md") {
            readme.push_str(&std::fs::read_to_string(p).unwrap());
        }
    }
    for task in ["stack", "hockey"] {
        let o = run_tree(&["nodes", "--json", "--task", task]);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        for n in v["nodes"].as_array().unwrap() {
            let name = n["name"].as_str().unwrap();
            assert!(
                readme.contains(&format!("| `{name}` (")),
                "the node reference (docs/) lacks `{name}` ({task})"
            );
        }
    }
}

#[test]
fn run_tree_runs_hockey_episodes_and_reports_violations() {
    let out = tmp("hockey.json");
    let o = run_tree(&[
        "trees/hockey_hit.yaml",
        "--episodes",
        "3",
        "--seed",
        "5",
        "--json",
        out.to_str().unwrap(),
    ]);
    ran(&o);
    assert!(text(&o.stdout).contains("constraint violations (episodes)"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["episodes"], 3);
    for kind in ["joint_position", "joint_velocity", "ee_position"] {
        assert!(v["violations"][kind].is_u64(), "violations.{kind} in {v}");
    }
    let served: u64 = ["scored", "conceded", "stopped", "other"]
        .iter()
        .map(|k| v["serves"][k].as_u64().unwrap())
        .sum();
    assert_eq!(served, 3, "one puck served an episode");
}

#[test]
fn run_tree_runs_stacking_episodes_and_writes_json() {
    let out = tmp("stack.json");
    let o = run_tree(&[
        "trees/stack.yaml",
        "--episodes",
        "2",
        "--seed",
        "3",
        "--json",
        out.to_str().unwrap(),
    ]);
    ran(&o);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    for key in [
        "tree",
        "episodes",
        "seed",
        "successes",
        "success_rate",
        "subtasks",
        "sim_s",
        "wall_s",
    ] {
        assert!(v.get(key).is_some(), "missing `{key}`");
    }
    assert_eq!(v["episodes"], 2);
    assert_eq!(o.status.code() == Some(0), v["successes"] == 2);
    let prime = &v["subtasks"]["tree/sequence[0]/pick/sequence[0]/prime"];
    assert_eq!(prime["attempts"], 2);
    assert!(text(&o.stdout).contains("subtask (leaf)"));
}

#[test]
fn plot_writes_a_png_of_the_episode() {
    let dir = tmp("plots");
    let o = run_tree(&["trees/stack.yaml", "--plot", dir.to_str().unwrap()]);
    ran(&o);
    let png = std::fs::read(dir.join("episode_0.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR: width and height, big-endian, after the 8-byte signature and the chunk header.
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 1400);
    assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 1000);
}

#[test]
fn world_overrides_reach_the_scene_and_bad_ones_are_named() {
    let o = run_tree(&["trees/hockey_hit.yaml", "--world", "horizon=nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("horizon"), "{}", text(&o.stderr));
    let o = run_tree(&["trees/hockey_hit.yaml", "--world", "bogus_key=1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("bogus_key"), "{}", text(&o.stderr));
    let o = run_tree(&["trees/hockey_hit.yaml", "--world", "no-equals-sign"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("KEY=VALUE"), "{}", text(&o.stderr));
    // A served puck already in the goal mouth with zero horizon ends at once, as a score.
    let o = run_tree(&[
        "trees/hockey_hit.yaml",
        "--world",
        "hit_x=[0.99, 0.99]",
        "--world",
        "hit_y=0.0",
    ]);
    assert!(text(&o.stdout).contains("scored 1"), "{}", text(&o.stdout));
}

/// The tick lines (observation and command hashes) of a tick log, by tick.
fn hash_lines(path: &std::path::Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .filter(|l| l.get("obs").is_some())
        .collect()
}

#[test]
fn replay_reruns_a_tick_log_and_diff_names_where_a_changed_gain_parts_ways() {
    let a = tmp("replay_a.jsonl");
    let b = tmp("replay_b.jsonl");
    let o = run_tree(&[
        "trees/stack.yaml",
        "--seed",
        "4",
        "--tick-log",
        a.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let ticks = hash_lines(&a);
    assert!(ticks.len() > 40, "one hash line per tick: {}", ticks.len());
    assert!(ticks[0]["obs"]["joints"].is_string() && ticks[0]["obs"]["cubeA"].is_string());

    let o = run_tree(&["replay", a.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    assert!(text(&o.stdout).contains("identical"), "{}", text(&o.stdout));

    // The same seed with a softer OSC: the leaves see the same scene at tick 1 and command the
    // same, so the logs part ways where the arm first moved differently.
    let o = run_tree(&[
        "trees/stack.yaml",
        "--seed",
        "4",
        "--world",
        "robot.osc.kp=300",
        "--tick-log",
        b.to_str().unwrap(),
    ]);
    assert!(o.status.code().is_some(), "{}", text(&o.stderr));
    let other = hash_lines(&b);
    let first = ticks
        .iter()
        .zip(&other)
        .find(|(x, y)| x != y)
        .map(|(x, _)| x["tick"].as_u64().unwrap())
        .unwrap();
    assert!(first > 1);
    let o = run_tree(&["diff", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains(&format!("tick {first} ")), "{out}");
    assert!(out.contains("observation `joints`"), "{out}");

    // A log of the same run compared with itself is identical; a damaged one is named by line.
    let o = run_tree(&["diff", a.to_str().unwrap(), a.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    let bad = tmp("replay_bad.jsonl");
    let mut t = std::fs::read_to_string(&a).unwrap();
    t.insert_str(t.find('\n').unwrap() + 1, "{not json\n");
    std::fs::write(&bad, t).unwrap();
    let o = run_tree(&["replay", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("replay_bad.jsonl:2:"), "{err}");
}

/// `run-tree nodes | head -1`: a reader that closes early ends the program quietly, exit 0, no
/// panic on the broken pipe.
#[test]
fn a_closed_stdout_is_not_a_panic() {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .arg("nodes")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Close the read end before the child has written anything.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// A bad `world:` field is an input error at its line and column, for a run and for validate.
#[test]
fn a_bad_world_field_names_its_line_and_column() {
    let f = tmp("bad_world.yaml");
    std::fs::write(
        &f,
        "version: 1\ntask: stack\nworld:\n  placement: { range_m: 0.08 }\n  robot: { osc: { kp: fast } }\n  horizon: 10\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  wait: { seconds: 1 }\n",
    )
    .unwrap();
    let name = f.to_str().unwrap();
    let o = run_tree(&[name]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains(&format!(
            "{name}:5:19: `world.robot.osc.kp`: invalid type: string \"fast\""
        )),
        "{err}"
    );
    let o = run_tree(&["validate", name]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains(&format!("{name}:5:19: `world.robot.osc.kp`")),
        "{}",
        text(&o.stderr)
    );
    // A value out of range is checked after parsing, and still points at its line.
    std::fs::write(
        &f,
        "version: 1\ntask: stack\nworld:\n  horizon: 10\n  placement: { range_m: -3 }\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  wait: { seconds: 1 }\n",
    )
    .unwrap();
    let err = text(&run_tree(&[name]).stderr);
    assert!(
        err.contains(&format!(
            "{name}:5:16: `world.placement.range_m`: -3 must not be negative"
        )),
        "{err}"
    );
}

/// A bad value given by `--world` is said to come from the flag, not from a line of the file.
#[test]
fn a_bad_world_override_is_blamed_on_the_flag() {
    let o = run_tree(&["trees/stack.yaml", "--world", "robot.osc.kp=fast"]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("trees/stack.yaml: `world.robot.osc.kp`: invalid type: string \"fast\"")
            && err.contains("(set by --world)"),
        "{err}"
    );
}

/// A report without what a merge cannot reproduce (the wall time; the threads are summed).
fn comparable(mut v: serde_json::Value) -> serde_json::Value {
    let m = v.as_object_mut().unwrap();
    m.remove("wall_s");
    m.remove("threads");
    v
}

fn json_of(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn shards_merge_into_exactly_the_whole_runs_report() {
    // Stacking with clutter fails now and then: the failures, their reasons and the subtask
    // counts must come out of the merge as the whole run has them.
    let tree = "trees/stack_reverse.yaml";
    let whole = tmp("whole.json");
    let o = run_tree(&[
        tree,
        "--episodes",
        "9",
        "--seed",
        "4",
        "--json",
        whole.to_str().unwrap(),
    ]);
    ran(&o);
    let mut parts = Vec::new();
    for k in ["3/3", "1/3", "2/3"] {
        let p = tmp(&format!("shard{}.json", &k[..1]));
        let o = run_tree(&[
            tree,
            "--episodes",
            "9",
            "--seed",
            "4",
            "--shard",
            k,
            "--threads",
            "1",
            "--json",
            p.to_str().unwrap(),
        ]);
        ran(&o);
        assert!(text(&o.stdout).contains(&format!("shard {} of 3", &k[..1])));
        parts.push(p);
    }
    let shard = json_of(&parts[1]);
    assert_eq!(shard["episodes"], 3);
    assert_eq!(
        (
            shard["shard"]["first"].as_u64(),
            shard["shard"]["end"].as_u64()
        ),
        (Some(0), Some(3))
    );
    let merged = tmp("merged.json");
    let mut args = vec!["merge"];
    args.extend(parts.iter().map(|p| p.to_str().unwrap()));
    args.extend(["-o", merged.to_str().unwrap()]);
    let o = run_tree(&args);
    let w = json_of(&whole);
    assert_eq!(
        o.status.code(),
        Some(if w["successes"] == w["episodes"] {
            0
        } else {
            1
        }),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(comparable(json_of(&merged)), comparable(w));
    // The table reads as the whole run's.
    assert!(text(&o.stdout).starts_with(&format!("{tree}: ")));

    // A shard missing, or a report of another run, is refused saying which.
    let o = run_tree(&[
        "merge",
        parts[0].to_str().unwrap(),
        parts[1].to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("shard 2/3 is missing"),
        "{}",
        text(&o.stderr)
    );
    let o = run_tree(&["merge", whole.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("not a shard's"),
        "{}",
        text(&o.stderr)
    );
    let o = run_tree(&[tree, "--episodes", "9", "--shard", "4/3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("is not a shard"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn an_agent_leaf_without_a_model_is_refused_with_its_place() {
    let tree = tmp("agent.yaml");
    std::fs::write(
        &tree,
        "version: 1\ntask: stack\nrate_hz: 20\nworld: { start: { in_hand: cubeA } }\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  agent:\n    observation: ee_to_cubeB\n",
    )
    .unwrap();
    let o = run_tree(&["validate", tree.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "a slot for Python is a valid tree: {}",
        text(&o.stderr)
    );
    let o = run_tree(&[tree.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains(&format!("{}:7:3", tree.display())), "{e}");
    assert!(e.contains("arbor.make_env"), "{e}");
}

#[test]
fn a_choose_node_without_a_model_is_refused_with_its_place() {
    let tree = tmp("choose.yaml");
    std::fs::write(
        &tree,
        "version: 1\ntask: hockey\nrate_hz: 50\nworld: { task: play }\ntree:\n  choose:\n    observation: puck_position\n    children: [ { hit: {} }, { ready: {} } ]\n",
    )
    .unwrap();
    let o = run_tree(&["validate", tree.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "a slot for Python is a valid tree: {}",
        text(&o.stderr)
    );
    let o = run_tree(&[tree.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains(&format!("{}:6:3", tree.display()))
            && e.contains("the `choose` node")
            && e.contains("arbor.make_env"),
        "{e}"
    );
}

/// A flag that needs another is refused before the tree loads or anything runs, saying which
/// flag to add; nothing is written.
#[test]
fn a_flag_without_the_one_it_needs_is_refused_naming_it() {
    for (args, needs) in [
        (
            &["--expert", "trees/stack.yaml"][..],
            "give --record DIR too",
        ),
        (&["--record-feature", "ee_pos"][..], "give --record DIR too"),
        (&["--record-all"][..], "give --record DIR too"),
        (
            &["--mcap-episodes", "3"][..],
            "give --mcap, --rrd or --html DIR too",
        ),
        (
            &["--mcap-failed"][..],
            "give --mcap, --rrd or --html DIR too",
        ),
    ] {
        let mut all = vec!["trees/stack.yaml"];
        all.extend_from_slice(args);
        let o = run_tree(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = text(&o.stderr);
        assert!(
            err.contains(args[0]) && err.contains(needs),
            "{args:?}: {err}"
        );
        assert!(o.stdout.is_empty(), "{args:?} ran: {}", text(&o.stdout));
    }
    let o = run_tree(&["trees/stack.yaml", "--expert-mix", "0.5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("give --expert TREE too"),
        "{}",
        text(&o.stderr)
    );
}

/// Every output of one run at once: the tick log, the plot and the recordings of the first
/// episode come from one rerun of it, the same episode as in the run (its tick log replays).
#[test]
fn the_outputs_of_one_run_are_written_together() {
    let dir = tmp("sinks");
    let log = dir.join("ticks.jsonl");
    let o = run_tree(&[
        "trees/stack.yaml",
        "--episodes",
        "2",
        "--seed",
        "4",
        "--tick-log",
        log.to_str().unwrap(),
        "--plot",
        dir.join("plot").to_str().unwrap(),
        "--mcap",
        dir.join("mcap").to_str().unwrap(),
        "--html",
        dir.join("html").to_str().unwrap(),
        "--mcap-episodes",
        "1",
    ]);
    ran(&o);
    let out = text(&o.stdout);
    for note in ["plot:", "episode_1.mcap", "episode_1.html"] {
        assert!(out.contains(note), "no `{note}` in {out}");
    }
    assert!(dir.join("plot/episode_0.png").exists());
    assert!(
        !dir.join("mcap/episode_0.mcap").exists(),
        "only the episode asked for"
    );
    let r = run_tree(&["replay", log.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0), "{}", text(&r.stdout));
}
