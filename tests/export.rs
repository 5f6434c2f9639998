//! BehaviorTree.CPP XML from a tree with custom leaves: models with ports, subtrees once, remaps.

use crate::common;
use arbor::bt::export::{XmlFlavor, btcpp_xml};

#[test]
fn models_declare_every_custom_leaf_with_its_ports() {
    let src = "blackboard: {x: 1.0}\ntree:\n  sequence:\n    - subtree: s\n      a: \"{x}\"\n    - subtree: s\n      a: 2.0\n    - flag: {id: f, key: true}\nsubtrees:\n  s:\n    copy: {from: \"{a}\", to: \"{b}\"}\n";
    let (plan, _) = common::tree(src);
    let xml = btcpp_xml(&plan, &common::registry(), XmlFlavor::Export);
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let trees: Vec<&str> = doc
        .root_element()
        .children()
        .filter(|n| n.has_tag_name("BehaviorTree"))
        .filter_map(|n| n.attribute("ID"))
        .collect();
    assert_eq!(
        trees,
        ["MainTree", "s"],
        "a subtree called twice is defined once"
    );
    let calls: Vec<Option<&str>> = doc
        .descendants()
        .filter(|n| {
            n.has_tag_name("SubTree")
                && n.attribute("ID") == Some("s")
                && n.ancestors().any(|a| a.has_tag_name("BehaviorTree"))
        })
        .map(|n| n.attribute("a"))
        .collect();
    assert_eq!(calls, [Some("{x}"), Some("2.0")]);
    let model = doc
        .descendants()
        .find(|n| n.has_tag_name("Action") && n.attribute("ID") == Some("Copy"))
        .unwrap();
    let ports: Vec<(&str, Option<&str>, Option<&str>)> = model
        .children()
        .filter(|c| c.is_element())
        .map(|c| {
            (
                c.tag_name().name(),
                c.attribute("name"),
                c.attribute("type"),
            )
        })
        .collect();
    assert_eq!(
        ports,
        [
            ("input_port", Some("from"), Some("double")),
            ("output_port", Some("to"), Some("double"))
        ]
    );
    assert!(
        doc.descendants()
            .any(|n| n.has_tag_name("Condition") && n.attribute("ID") == Some("Flag"))
    );

    let log_xml = btcpp_xml(&plan, &common::registry(), XmlFlavor::LogHeader);
    let doc = roxmltree::Document::parse(&log_xml).unwrap();
    let instances: Vec<&str> = doc
        .root_element()
        .children()
        .filter(|n| n.has_tag_name("BehaviorTree"))
        .filter_map(|n| n.attribute("_fullpath"))
        .collect();
    assert_eq!(
        instances,
        ["", "tree/sequence[0]/s", "tree/sequence[1]/s"],
        "each instance has its own tree in a log header"
    );
}

#[test]
fn a_constant_duration_and_the_initial_blackboard_reach_btcpp() {
    // `pause` is 0.25 s from the blackboard in one call, a literal 0.5 s in the other call of a
    // second subtree; `kept` is written by a node, so it is not a constant.
    let src = "blackboard: {settle_s: 0.25, name: cubeA}\ntree:\n  sequence:\n    - subtree: w\n      pause: \"{settle_s}\"\n    - subtree: twice\n      p: 0.5\n    - subtree: twice\n      p: 1.5\nsubtrees:\n  w:\n    wait: { seconds: \"{pause}\" }\n  twice:\n    wait: { seconds: \"{p}\" }\n";
    let (plan, _) = common::tree(src);
    let xml = btcpp_xml(&plan, &common::registry(), XmlFlavor::Export);
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let sleep_in = |tree: &str| {
        doc.descendants()
            .find(|n| n.has_tag_name("BehaviorTree") && n.attribute("ID") == Some(tree))
            .and_then(|t| t.descendants().find(|n| n.has_tag_name("Sleep")))
            .and_then(|s| s.attribute("msec"))
            .map(str::to_owned)
    };
    // 0.25 s is 250 ms, as BT.CPP's Sleep reads it.
    assert_eq!(sleep_in("w").as_deref(), Some("250"));
    // A definition shared by calls with different values keeps the key.
    assert_eq!(sleep_in("twice").as_deref(), Some("{p}"));
    // The initial blackboard is set by a Script before the tree, in BT.CPP's script syntax.
    let main = doc
        .descendants()
        .find(|n| n.has_tag_name("BehaviorTree") && n.attribute("ID") == Some("MainTree"))
        .unwrap();
    let first = main.first_element_child().unwrap();
    assert!(first.has_tag_name("Sequence"));
    let script = first.first_element_child().unwrap();
    assert!(script.has_tag_name("Script"));
    assert_eq!(
        script.attribute("code"),
        Some("settle_s:=0.25; name:='cubeA'")
    );
    // The log header keeps arbor's nodes one for one (its _uids are their indices): no Script.
    let log = btcpp_xml(&plan, &common::registry(), XmlFlavor::LogHeader);
    assert!(!log.contains("<Script"));
}

#[test]
fn a_chooser_exports_as_a_custom_control_node_with_its_ports() {
    let src = "tree:\n  choose_by:\n    rechoose: tick\n    children:\n      - flag: {id: f, key: true}\n      - always_success\n";
    let (plan, _) = common::tree(src);
    let xml = btcpp_xml(&plan, &common::registry(), XmlFlavor::Export);
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let node = doc
        .descendants()
        .find(|n| {
            n.has_tag_name("ChooseBy") && n.ancestors().any(|a| a.has_tag_name("BehaviorTree"))
        })
        .expect("the node is written under its BT.CPP ID");
    assert_eq!(node.attribute("rechoose"), Some("tick"));
    assert_eq!(
        node.children().filter(|c| c.is_element()).count(),
        2,
        "with its children"
    );
    let model = doc
        .descendants()
        .find(|n| n.has_tag_name("Control") && n.attribute("ID") == Some("ChooseBy"))
        .expect("TreeNodesModel declares the chooser as a Control");
    let ports: Vec<(&str, Option<&str>)> = model
        .children()
        .filter(|c| c.has_tag_name("input_port"))
        .map(|c| (c.attribute("name").unwrap(), c.attribute("default")))
        .collect();
    assert_eq!(ports, [("rechoose", Some("end"))]);
}
