//! arbor ticks an engine-only tree as BehaviorTree.CPP 4 ticks its export: the same status
//! changes, in the same order, in the same ticks, and the same `.btlog` as BT.CPP's
//! `FileLogger2`. What BT.CPP did is in `tests/fixtures/btcpp/` (one `.json` and one `.btlog`
//! per tree), written by BT.CPP itself through `tools/btcpp-check/run.sh`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One status change: tick (from 1), node uid, new status.
type Change = (u64, u16, String);

const STATUS: [&str; 5] = ["IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED"];

struct Btlog {
    /// (uid, element name), in pre-order.
    nodes: Vec<(u16, String)>,
    /// (µs since the start, uid, status).
    records: Vec<(u64, u16, String)>,
}

/// A `FileLogger2` file: magic, protocol 1, XML length and XML, start time, 9-byte records.
fn read_btlog(path: &Path) -> Btlog {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&b[..18], b"BTCPP4-FileLogger2", "{}", path.display());
    assert_eq!(b[18], 1);
    let n = i32::from_le_bytes(b[19..23].try_into().unwrap()) as usize;
    let xml = std::str::from_utf8(&b[23..23 + n]).unwrap();
    let doc = roxmltree::Document::parse(xml).unwrap();
    let mut nodes: Vec<(u16, String)> = doc
        .descendants()
        .filter_map(|e| {
            let uid = e.attribute("_uid")?.parse().ok()?;
            Some((uid, e.tag_name().name().to_owned()))
        })
        .collect();
    nodes.sort();
    nodes.dedup();
    let records = b[23 + n + 8..]
        .chunks(9)
        .map(|r| {
            let mut t = [0u8; 8];
            t[..6].copy_from_slice(&r[..6]);
            let uid = u16::from_le_bytes([r[6], r[7]]);
            (u64::from_le_bytes(t), uid, STATUS[r[8] as usize].to_owned())
        })
        .collect();
    Btlog { nodes, records }
}

struct Reference {
    status: String,
    ticks: u64,
    period_ms: u64,
    /// (uid, registration name), in pre-order.
    nodes: Vec<(u16, String)>,
    changes: Vec<(u64, u16, String, String)>,
}

fn read_reference(path: &Path) -> Reference {
    let text = std::fs::read_to_string(path).unwrap();
    let j: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        j["btcpp"],
        "4.10.0",
        "{}: made by BT.CPP 4.10.0",
        path.display()
    );
    Reference {
        status: j["status"].as_str().unwrap().to_owned(),
        ticks: j["ticks"].as_u64().unwrap(),
        period_ms: j["period_ms"].as_u64().unwrap(),
        nodes: j["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| {
                (
                    n["uid"].as_u64().unwrap() as u16,
                    n["id"].as_str().unwrap().to_owned(),
                )
            })
            .collect(),
        changes: j["changes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                (
                    c[0].as_u64().unwrap(),
                    c[1].as_u64().unwrap() as u16,
                    c[2].as_str().unwrap().to_owned(),
                    c[3].as_str().unwrap().to_owned(),
                )
            })
            .collect(),
    }
}

fn fixtures() -> Vec<(PathBuf, PathBuf)> {
    let dir = Path::new("tests/fixtures/btcpp");
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "json") {
            let name = p.file_stem().unwrap().to_str().unwrap().to_owned();
            let tree = [
                PathBuf::from(format!("trees/{name}.yaml")),
                PathBuf::from(format!("tests/btcpp/{name}.yaml")),
            ]
            .into_iter()
            .find(|t| t.exists())
            .unwrap_or_else(|| panic!("{}: no tree of that name", p.display()));
            out.push((tree, p));
        }
    }
    out.sort();
    out
}

/// Every engine-only tree has a BT.CPP reference: a new one gets one by `tools/btcpp-check/run.sh`.
#[test]
fn every_engine_only_tree_has_a_btcpp_reference() {
    let mut trees: Vec<PathBuf> = std::fs::read_dir("tests/btcpp")
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    trees.push("trees/demo.yaml".into());
    trees.sort();
    let mut have: Vec<PathBuf> = fixtures().into_iter().map(|(t, _)| t).collect();
    have.sort();
    assert_eq!(have, trees);
}

#[test]
fn arbor_ticks_every_engine_only_tree_as_behaviortree_cpp_does() {
    let dir = std::env::temp_dir().join(format!("arbor-btcpp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut failures = Vec::new();
    for (tree, json) in fixtures() {
        let reference = read_reference(&json);
        let theirs_log = read_btlog(&json.with_extension("btlog"));
        let ours_path = dir.join(format!(
            "{}.btlog",
            json.file_stem().unwrap().to_str().unwrap()
        ));
        let o = Command::new(env!("CARGO_BIN_EXE_run-tree"))
            .arg(&tree)
            .arg("--btlog")
            .arg(&ours_path)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
        let ours = read_btlog(&ours_path);

        // The export adds `Sequence[Script, …]` to set the blackboard; nothing else differs.
        let mut theirs_nodes = reference.nodes.clone();
        if theirs_nodes.len() == ours.nodes.len() + 2 {
            assert_eq!(
                (theirs_nodes[0].1.as_str(), theirs_nodes[1].1.as_str()),
                ("Sequence", "Script"),
                "{}",
                tree.display()
            );
            theirs_nodes.drain(..2);
        }
        let ids = |v: &[(u16, String)]| v.iter().map(|n| n.1.clone()).collect::<Vec<_>>();
        assert_eq!(
            ids(&theirs_nodes),
            ids(&ours.nodes),
            "{}: the same nodes in pre-order",
            tree.display()
        );
        let to_ours: HashMap<u16, u16> = theirs_nodes
            .iter()
            .zip(&ours.nodes)
            .map(|(t, o)| (t.0, o.0))
            .collect();
        let name = |uid: u16| {
            let i = ours.nodes.iter().position(|n| n.0 == uid).unwrap();
            format!("#{uid} {}", ours.nodes[i].1)
        };

        // BT.CPP's changes, per tick, on arbor's uids.
        let theirs: Vec<Change> = reference
            .changes
            .iter()
            .filter_map(|(tick, uid, _, to)| Some((*tick, *to_ours.get(uid)?, to.clone())))
            .collect();
        // FileLogger2 wrote the same changes in the same order.
        let logged: Vec<(u16, String)> = theirs_log
            .records
            .iter()
            .filter_map(|(_, uid, to)| Some((*to_ours.get(uid)?, to.clone())))
            .collect();
        assert_eq!(
            logged,
            theirs
                .iter()
                .map(|c| (c.1, c.2.clone()))
                .collect::<Vec<_>>(),
            "{}: the fixture's two records of BT.CPP's run agree",
            json.display()
        );
        // arbor's `.btlog` stamps each change with its tick's context time.
        let period_us = reference.period_ms * 1000;
        let mine: Vec<Change> = ours
            .records
            .iter()
            .map(|(us, uid, to)| ((us + period_us / 2) / period_us + 1, *uid, to.clone()))
            .collect();
        if mine != theirs {
            let k = mine
                .iter()
                .zip(&theirs)
                .position(|(a, b)| a != b)
                .unwrap_or(mine.len().min(theirs.len()));
            let show = |v: &[Change]| {
                v.iter()
                    .skip(k.saturating_sub(2))
                    .take(6)
                    .map(|c| format!("tick {} {} -> {}", c.0, name(c.1), c.2))
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            failures.push(format!(
                "{}: change {k} differs\n  arbor:  {}\n  BT.CPP: {}",
                tree.display(),
                show(&mine),
                show(&theirs)
            ));
            continue;
        }
        let expect = format!(
            "{} after {} ticks",
            reference.status.to_lowercase(),
            reference.ticks
        );
        if !stdout.contains(&expect) {
            failures.push(format!(
                "{}: BT.CPP: {expect}; arbor: {stdout}",
                tree.display()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
