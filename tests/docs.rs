//! The examples of docs/scenes.md, run: its tree snippet loads, its goal is the stacking
//! scene's, and its error messages are the ones the loader gives.

use std::path::Path;

fn yaml_blocks(doc: &str) -> Vec<String> {
    doc.split("```yaml\n")
        .skip(1)
        .map(|b| b.split("```").next().unwrap().to_owned())
        .collect()
}

fn load_error(tree: &str, set: &str) -> String {
    match arbor::run::load(Path::new(tree), &[set.to_string()]) {
        Ok(_) => panic!("{tree} --world {set} loaded"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_scene_docs_examples_run() {
    let doc = std::fs::read_to_string("docs/scenes.md").unwrap();
    let blocks = yaml_blocks(&doc);
    // The tree snippet, given a tree, in a file beside trees/ so its `scene:` resolves.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/doc-examples/trees");
    std::fs::create_dir_all(&dir).unwrap();
    let tree = dir.join("named_scene.yaml");
    let stack = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/stack.yaml");
    let src = blocks[0].replace("../scenes/stack.yaml", &stack.display().to_string());
    std::fs::write(&tree, format!("{src}tree:\n  always_success: {{}}\n")).unwrap();
    let s = arbor::run::load_arm(&tree, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.config.placement.range_m, 0.15);
    assert_eq!(s.config.robot.osc.kp, 1500.0);
    assert_eq!(
        s.config.robot.osc.kp_orientation, 150.0,
        "the rest of osc: is the scene's"
    );
    // The goal block is the stacking scene's goal.
    let goal: serde_yaml::Value = serde_yaml::from_str(&blocks[1]).unwrap();
    let scene: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(&stack).unwrap()).unwrap();
    assert_eq!(goal["goal"]["condition"], scene["goal"]["condition"]);
    assert_eq!(goal["goal"]["hold_s"], scene["goal"]["hold_s"]);
    // The error lines, as the loader gives them.
    for (tree, set) in [
        ("trees/stack.yaml", "robot.gripper.max_force_n=-5"),
        ("trees/hockey_defend.yaml", "defend_speed=[3, 1]"),
    ] {
        let e = load_error(tree, set);
        assert!(
            doc.contains(&e),
            "docs/scenes.md lacks the error line:\n{e}"
        );
    }
}

/// The README's tree and scene are the shipped files, as parsed.
#[test]
fn the_readme_shows_the_shipped_files() {
    let readme = std::fs::read_to_string("README.md").unwrap();
    for block in yaml_blocks(&readme) {
        let name = block
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# "))
            .and_then(|l| l.split(':').next())
            .unwrap()
            .to_owned();
        let shown: serde_yaml::Value = serde_yaml::from_str(&block).unwrap();
        let file: serde_yaml::Value =
            serde_yaml::from_str(&std::fs::read_to_string(&name).unwrap()).unwrap();
        assert_eq!(shown, file, "README's {name}");
    }
}

/// docs/trees.md's example over the subtree library loads as written (its `include:` pointed at
/// the library): a remapped clearance and the library's defaults side by side.
#[test]
fn the_library_example_in_the_tree_docs_loads() {
    let doc = std::fs::read_to_string("docs/trees.md").unwrap();
    let block = yaml_blocks(&doc)
        .into_iter()
        .find(|b| b.contains("include: [lib/place.yaml]"))
        .expect("docs/trees.md shows the library");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("target/doc-examples/trees");
    std::fs::create_dir_all(&dir).unwrap();
    let tree = dir.join("library.yaml");
    let head = format!(
        "version: 1\ntask: stack\nworld: {{ scene: {} }}\n",
        root.join("scenes/tower3.yaml").display()
    );
    let body = block.replace(
        "lib/place.yaml",
        &root.join("trees/lib/place.yaml").display().to_string(),
    );
    let body = body.replace(
        "tree:\n",
        "blackboard: { base: cubeB, middle: cubeA, top: cubeC }\ntree:\n",
    );
    std::fs::write(&tree, head + &body).unwrap();
    let plan = arbor::run::plan_tree(&tree)
        .unwrap_or_else(|e| panic!("{e}"))
        .0;
    let calls: Vec<_> = (plan.nodes.iter())
        .filter(|n| n.kind == "subtree" && n.label == "stack_on")
        .collect();
    let clearance = |n: &&arbor::bt::PlanNode| {
        let (_, v) = n.remaps.iter().find(|(k, _)| k == "clearance").unwrap();
        v.to_string()
    };
    assert_eq!(calls.len(), 2);
    assert_eq!(clearance(&calls[0]), "0.03", "the library's default");
    assert_eq!(clearance(&calls[1]), "0.05", "the example's own");
    arbor::run::load_arm(&tree, &[]).unwrap_or_else(|e| panic!("{e}"));
}
