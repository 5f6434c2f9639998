//! Every numeric field of the shipped scenes, set to NaN, ±inf, 0 and a negative value through
//! `--world`: a non-finite value is always a load error naming the field, and no value panics
//! or hangs — a scene that loads builds and steps three control periods.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use arbor::run::world::WorldDoc;
use arbor::task::Scene;
use serde_yaml::Value;

/// Every numeric leaf as (override key, its YAML value with the leaf replaced by `bad`): map
/// entries by their dotted key, list elements as the whole list with one element replaced.
fn numeric_overrides(v: &Value, key: &str, bad: &str, out: &mut Vec<(String, String)>) {
    match v {
        Value::Mapping(m) => {
            for (k, x) in m {
                let k = k.as_str().unwrap();
                let key = if key.is_empty() {
                    k.to_owned()
                } else {
                    format!("{key}.{k}")
                };
                numeric_overrides(x, &key, bad, out);
            }
        }
        Value::Sequence(s) => {
            for (i, x) in s.iter().enumerate() {
                if x.is_number() {
                    let items: Vec<String> = s
                        .iter()
                        .enumerate()
                        .map(|(j, y)| {
                            if i == j {
                                bad.to_owned()
                            } else {
                                serde_yaml::to_string(y).unwrap().trim().to_owned()
                            }
                        })
                        .collect();
                    out.push((
                        format!("{key}[{i}]"),
                        format!("{key}=[{}]", items.join(", ")),
                    ));
                } else {
                    // Lists of maps or lists (a region's two ranges).
                    let mut inner = Vec::new();
                    numeric_overrides(x, "", bad, &mut inner);
                    for (field, set) in inner {
                        let (_, value) = set.split_once('=').unwrap();
                        let items: Vec<String> = s
                            .iter()
                            .enumerate()
                            .map(|(j, y)| {
                                if i == j {
                                    value.to_owned()
                                } else {
                                    serde_yaml::to_string(y).unwrap().trim().replace('\n', " ")
                                }
                            })
                            .collect();
                        out.push((
                            format!("{key}[{i}].{field}"),
                            format!("{key}=[{}]", items.join(", ")),
                        ));
                    }
                }
            }
        }
        Value::Number(_) => out.push((key.to_owned(), format!("{key}={bad}"))),
        _ => {}
    }
}

/// The value of `x` with a nested list flattened into YAML flow style.
fn tries(tree: &str) -> (arbor::bt::Plan, Vec<(String, String, &'static str)>) {
    let (plan, _) = arbor::run::plan_tree(Path::new(tree)).unwrap_or_else(|e| panic!("{e}"));
    let default = if plan.task.as_deref() == Some("hockey") {
        <arbor::run::HockeyKind as arbor::run::SceneKind>::default_scene()
    } else {
        <arbor::run::ArmKind as arbor::run::SceneKind>::default_scene()
    };
    let doc = WorldDoc::read(&plan, Some(&default), &[]).unwrap();
    let mut all = Vec::new();
    for bad in [".nan", ".inf", "-.inf", "0", "-1.5"] {
        let mut o = Vec::new();
        numeric_overrides(&doc.value, "", bad, &mut o);
        all.extend(o.into_iter().map(|(f, s)| (f, s, bad)));
    }
    (plan, all)
}

/// Reads a scene's config and robot from a tree plan and `--world` overrides.
type LoadScene<S> =
    dyn Fn(
        &arbor::bt::Plan,
        &[String],
    ) -> Result<(<S as Scene>::Config, std::sync::Arc<arbor::robot::Model>), String>;

fn check<S: Scene>(tree: &str, load: &LoadScene<S>) {
    let (plan, all) = tries(tree);
    assert!(all.len() > 100, "{tree}: only {} tries", all.len());
    let mut problems = Vec::new();
    for (field, set, bad) in &all {
        let r = catch_unwind(AssertUnwindSafe(|| {
            match load(&plan, std::slice::from_ref(set)) {
                Err(e) => Err(e),
                Ok((config, model)) => {
                    let mut env = S::build(&config, model, 1).map_err(|e| e.to_string())?;
                    for _ in 0..3 {
                        env.step_period();
                    }
                    Ok(())
                }
            }
        }));
        let root = field.split(['.', '[']).next().unwrap_or_default();
        match r {
            Err(_) => problems.push(format!("{set}: panicked")),
            Ok(Ok(())) if bad.contains("nan") || bad.contains("inf") => {
                problems.push(format!("{set}: a non-finite value was accepted"))
            }
            Ok(Err(e)) if (bad.contains("nan") || bad.contains("inf")) && !e.contains(root) => {
                problems.push(format!("{set}: the error does not name `{root}`: {e}"))
            }
            _ => {}
        }
    }
    assert!(problems.is_empty(), "{tree}:\n{}", problems.join("\n"));
    eprintln!("{tree}: {} values tried", all.len());
}

#[test]
fn no_value_of_an_arm_scene_field_panics_and_none_non_finite_is_accepted() {
    for tree in [
        "trees/stack.yaml",
        "trees/pick_place_bin.yaml",
        "trees/place.yaml",
        "trees/stack_clutter.yaml",
        "trees/stack_panda.yaml",
    ] {
        check::<arbor::task::ArmEnv>(tree, &|plan, o| {
            let c = arbor::run::arm_scene(plan, o).map_err(|e| e.to_string())?;
            let m = c.load_model().map_err(|e| e.to_string())?;
            Ok((c, m))
        });
    }
}

#[test]
fn no_value_of_a_hockey_scene_field_panics_and_none_non_finite_is_accepted() {
    check::<arbor::task::HockeyEnv>("trees/hockey_play.yaml", &|plan, o| {
        let c = arbor::run::hockey_scene(plan, o).map_err(|e| e.to_string())?;
        let m = c.load_model(Path::new("")).map_err(|e| e.to_string())?;
        Ok((c, m))
    });
}

/// The values the issue found panicking in a worker thread or hanging are load errors.
#[test]
fn the_values_that_used_to_panic_or_hang_are_load_errors() {
    let cases = [
        (
            "trees/stack.yaml",
            "robot.gripper.max_force_n=-5",
            "world.robot.gripper.max_force_n",
        ),
        ("trees/stack.yaml", "sim.dt_s=0", "world.sim.dt_s"),
        (
            "trees/hockey_hit.yaml",
            "pd.limit_fraction=-1",
            "world.pd.limit_fraction",
        ),
        (
            "trees/hockey_defend.yaml",
            "defend_speed=[3, 1]",
            "reversed",
        ),
    ];
    for (tree, set, want) in cases {
        let e = match arbor::run::load(Path::new(tree), &[set.to_string()]) {
            Ok(_) => panic!("{tree} --world {set} loaded"),
            Err(e) => e.to_string(),
        };
        assert!(
            e.contains(want) && e.contains("(set by --world)"),
            "{set}: {e}"
        );
    }
}

/// A scene file's own mistakes are reported in the scene file, at the line, with a suggestion.
#[test]
fn a_scene_file_error_names_the_scene_file_line_and_a_suggestion() {
    let dir = std::env::temp_dir().join(format!("arbor-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("s.yaml");
    let stack = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/stack.yaml");
    std::fs::write(
        &scene,
        format!(
            "scene: {}\nobjects:\n  cubeA:\n    mass_kgg: 0.1\n",
            stack.display()
        ),
    )
    .unwrap();
    let tree = dir.join("t.yaml");
    std::fs::write(
        &tree,
        "version: 1\ntask: stack\nworld: { scene: s.yaml }\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  always_success: {}\n",
    )
    .unwrap();
    let e = match arbor::run::load(&tree, &[]) {
        Ok(_) => panic!("loaded"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains(&format!(
            "{}:4:5: `objects.cubeA.mass_kgg`: unknown field `mass_kgg`",
            scene.display()
        )) && e.ends_with("did you mean `mass_kg`?"),
        "{e}"
    );
}

/// A dotted key (`placement.range_m: 0.1`) written in a tree's `world:` or in a scene file is
/// reported at its own line in the file that wrote it, not at its parent map in the scene the
/// tree names, and the message says how to write it nested.
#[test]
fn a_dotted_key_is_reported_where_it_is_written() {
    let dir = std::env::temp_dir().join(format!("arbor-dotted-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stack = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/stack.yaml");
    let (tree, scene) = (dir.join("t.yaml"), dir.join("s.yaml"));
    std::fs::write(
        &scene,
        format!("scene: {}\nrobot:\n  osc.kp: 300\n", stack.display()),
    )
    .unwrap();
    // The tree's world, the file and line:column of the key, its field, its nested form.
    let cases = [
        (
            format!("  scene: {}\n  placement.range_m: 0.1", stack.display()),
            &tree,
            "5:3: `world.placement.range_m`",
            "`placement: { range_m: … }`",
            "--world placement.range_m=",
        ),
        (
            "  scene: s.yaml".to_owned(),
            &scene,
            "3:3: `robot.osc.kp`",
            "`osc: { kp: … }`",
            "--world robot.osc.kp=",
        ),
    ];
    for (world, file, at, nested, flag) in cases {
        std::fs::write(
            &tree,
            format!("version: 1\ntask: stack\nworld:\n{world}\ntree:\n  always_success: {{}}\n"),
        )
        .unwrap();
        let e = arbor::run::load(&tree, &[])
            .err()
            .expect("loaded")
            .to_string();
        assert!(
            e.contains(&format!("{}:{at}", file.display()))
                && e.contains(nested)
                && e.contains(flag),
            "{e}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `run-tree validate` checks a scene file on its own, every field, at its line.
#[test]
fn a_scene_file_validates_on_its_own() {
    for s in [
        "scenes/stack.yaml",
        "scenes/hockey.yaml",
        "scenes/tower3.yaml",
        "scenes/bin.yaml",
    ] {
        assert_eq!(
            arbor::run::validate(Path::new(s)).map_err(|e| e.to_string()),
            Ok(0),
            "{s}"
        );
    }
    let dir = std::env::temp_dir().join(format!("arbor-scene-only-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.yaml");
    let stack = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/stack.yaml");
    std::fs::write(
        &bad,
        format!(
            "scene: {}\nobjects:\n  cubeA:\n    mass_kg: -1\n",
            stack.display()
        ),
    )
    .unwrap();
    let e = arbor::run::validate(&bad).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}:4:5: `objects.cubeA.mass_kg`: -1 must be greater than 0",
            bad.display()
        )
    );
}

/// Values each in range on their own that no episode could run with are refused at load,
/// naming the field and why, rather than failing (or silently bending) every episode.
#[test]
fn values_no_episode_can_run_with_are_refused_at_load() {
    let cases = [
        // 50 s of horizon (1000 periods at 20 Hz) cannot hold a goal for 60 s.
        (
            "trees/stack.yaml",
            "goal.hold_s=60",
            "world.goal.hold_s",
            "horizon",
        ),
        // Two cubes drawn within ±0.08 m are never 5 m apart.
        (
            "trees/stack.yaml",
            "placement.min_separation_m=5",
            "world.placement.min_separation_m",
            "cannot be met",
        ),
        (
            "trees/stack.yaml",
            "robot.tool_frame=grip_pont",
            "world.robot.tool_frame",
            "did you mean `grip_point`",
        ),
        (
            "trees/stack.yaml",
            "robot.hand.closing_frame=nowhere",
            "world.robot.hand.closing_frame",
            "has no frame `nowhere`",
        ),
        // A puck 0.3 m across cannot pass a 0.25 m goal.
        (
            "trees/hockey_hit.yaml",
            "puck_radius=0.15",
            "world.puck_radius",
            "goal",
        ),
        (
            "trees/hockey_hit.yaml",
            "mallet_radius=0.6",
            "world.mallet_radius",
            "does not fit",
        ),
        (
            "trees/hockey_hit.yaml",
            "mallet_frame=malet",
            "world.mallet_frame",
            "has no frame",
        ),
    ];
    for (tree, set, field, why) in cases {
        let e = match arbor::run::load(Path::new(tree), &[set.to_string()]) {
            Ok(_) => panic!("{tree} --world {set} loaded"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(field) && e.contains(why), "{set}: {e}");
    }
}

/// An arm driving fewer joints than the scene's torque limits name is refused at load naming
/// both counts, not at the first episode's build; without limits it takes the URDF's.
#[test]
fn torque_limits_must_match_the_arm_joints() {
    let five = [
        "robot.arm_joints=[right_j0, right_j1, right_j2, right_j3, right_j4]".to_string(),
        "robot.q0=[0, -1.18, 0, 2.18, 0]".to_string(),
    ];
    let e = match arbor::run::load(Path::new("trees/stack.yaml"), &five) {
        Ok(_) => panic!("five arm joints with seven torque limits loaded"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("scenes/stack.yaml:27:5: `robot.osc.torque_limits`")
            && e.contains("7 values for 5 arm joints"),
        "{e}"
    );
    let mut none = five.to_vec();
    none.push("robot.osc.torque_limits=[]".to_string());
    let setup = arbor::run::load_arm(
        Path::new("trees/stack.yaml"),
        &none.iter().map(String::as_str).collect::<Vec<_>>(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut env = setup.scene(0, 1).unwrap_or_else(|e| panic!("{e}"));
    env.step_period();
    assert!(env.fault().is_none());
}

/// A `--world` value merged beside the key it meant to replace (a box given a sphere) gets an
/// error that says how to remove the other one.
#[test]
fn two_shapes_given_says_how_to_remove_one() {
    let e = match arbor::run::load(
        Path::new("trees/stack.yaml"),
        &["objects.cubeA.shape.sphere=0.02".to_string()],
    ) {
        Ok(_) => panic!("a cube with a box and a sphere loaded"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("objects.cubeA.shape")
            && e.contains("found `box` (")
            && e.contains("and `sphere` (set by --world)")
            && e.contains("`--world objects.cubeA.shape.box=~`"),
        "{e}"
    );
}
