//! What cannot run is refused at load, naming the file, line and field (issue 35's list), and
//! what happened in an episode is reported as it happened: a tree that failed apart from one
//! still running at the horizon, a goal that became false during the hold, an object that fell
//! off the table.

use std::path::Path;
use std::process::Command;

use arbor::bt::Status;
use arbor::run::{Keep, load, load_arm};

/// The load errors of `tree` with `--world` values `sets`, as printed.
fn refusal(tree: &str, sets: &[&str]) -> String {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match load(Path::new(tree), &sets) {
        Ok(_) => panic!("{tree} with {sets:?} loaded"),
        Err(e) => e.to_string(),
    }
}

fn fixture(name: &str) -> String {
    format!("tests/fixtures/refusals/{name}")
}

#[test]
fn a_leaf_naming_no_object_or_region_of_the_scene_is_refused_at_its_node() {
    let e = refusal(&fixture("leaf_names.yaml"), &[]);
    let want = [
        "tests/fixtures/refusals/leaf_names.yaml:8:7: tree/sequence[0]/prime: `above`: `cubeZ` \
         is not an object, fixture or region of the scene (it has cubeB, cubeA); did you mean \
         `cubeB`?",
        "tests/fixtures/refusals/leaf_names.yaml:9:7: tree/sequence[1]/descend: `onto` (from \
         the blackboard's `other`): `cubeQ` is not an object, fixture or region of the scene \
         (it has cubeB, cubeA); did you mean `cubeB`?",
        "tests/fixtures/refusals/leaf_names.yaml:10:7: tree/sequence[2]/in_region: `region`: \
         `bon` is not a region of the scene (it has none)",
    ];
    assert_eq!(e, want.join("\n"));
    // A bin's floor and walls are things a leaf can see; its inside is a region.
    let bin = refusal(&fixture("leaf_names_bin.yaml"), &[]);
    assert_eq!(bin.lines().count(), 2, "{bin}");
    assert!(
        bin.contains("(it has cubeA, bin, bin_wallx+, bin_wallx-, bin_wally+, bin_wally-)"),
        "{bin}"
    );
    assert!(bin.contains("`bon` is not a region of the scene (it has bin); did you mean `bin`?"));
}

#[test]
fn a_vacuous_goal_and_an_empty_horizon_are_refused() {
    let all = refusal("trees/stack.yaml", &["goal.condition.all=[]"]);
    assert!(
        all.contains("`world.goal.condition.all`: an empty `all` always holds, so a tree that does nothing would succeed"),
        "{all}"
    );
    let any = refusal("trees/stack.yaml", &["goal.condition={all: ~, any: []}"]);
    assert!(
        any.contains("`world.goal.condition.any`: an empty `any` never holds"),
        "{any}"
    );
    let h = refusal("trees/stack.yaml", &["horizon=0", "goal.hold_s=0"]);
    assert!(
        h.contains(
            "`world.horizon`: 0 control periods: an episode runs at least one (set by --world)"
        ),
        "{h}"
    );
    let h = refusal("trees/hockey_hit.yaml", &["horizon=0"]);
    assert!(h.contains("`world.horizon`: 0 control periods"), "{h}");
}

#[test]
fn a_start_off_the_table_or_inside_a_fixture_is_refused() {
    let off = refusal(
        "trees/stack.yaml",
        &["objects.cubeA.placement={region: [[2.0, 2.1], [0, 0.1]]}"],
    );
    assert!(
        off.contains(
            "`world.objects.cubeA.placement.region`: `cubeA` could start off the table: its \
             centre is drawn in x in [2.000, 2.100], y in [0.000, 0.100], and the table `table`, \
             where objects are placed, covers x in [-0.400, 0.400], y in [-0.400, 0.400]"
        ),
        "{off}"
    );
    let at = refusal(
        "trees/stack.yaml",
        &["objects.cubeA.placement={at: [0.0, 0.5]}"],
    );
    assert!(at.contains("its centre is at (0.000, 0.500)"), "{at}");
    // The bin covers y from 0.15 to 0.29; a 4 cm cube reaches 2.8 cm from its centre.
    let inside = refusal(
        "trees/pick_place_bin.yaml",
        &["objects.cubeA.placement={at: [0.0, 0.2]}"],
    );
    assert!(
        inside.contains(
            "`world.objects.cubeA.placement.at`: `cubeA` could start inside the fixture `bin`: \
             its centre is at (0.000, 0.200) and its footprint reaches 0.028 m from it, and \
             `bin` covers x in [-0.070, 0.070], y in [0.150, 0.290] on the table"
        ) && inside.contains("`placement: { on: bin }`"),
        "{inside}"
    );
    // The default region, ±range_m, reaches into the bin: named at `placement.range_m`.
    let wide = refusal("trees/pick_place_bin.yaml", &["placement.range_m=0.15"]);
    assert!(
        wide.contains("`world.placement.range_m`: `cubeA` could start inside the fixture `bin`"),
        "{wide}"
    );
    assert_eq!(wide.lines().count(), 1, "{wide}");
    // 0.12 keeps a 4 cm cube 2 mm clear of the bin's wall.
    assert!(
        load(
            Path::new("trees/pick_place_bin.yaml"),
            &["placement.range_m=0.12".into()]
        )
        .is_ok()
    );
}

#[test]
fn an_object_starts_on_a_fixture_inside_its_bin() {
    let setup = load_arm(Path::new(&fixture("on_bin.yaml")), &[]).unwrap_or_else(|e| panic!("{e}"));
    let ep = setup
        .episode(0, Keep::default(), 4)
        .unwrap_or_else(|e| panic!("{e}"));
    // The bin's floor top is the table's 0.80 m plus its 1 cm floor; the cube's centre rests
    // its 2 cm half above it, and the goal (cubeA inside the bin, not held) holds.
    let (_, at) = ep
        .final_positions
        .iter()
        .find(|(n, _)| n == "cubeA")
        .unwrap();
    assert!(
        (at[2] - 0.83).abs() < 2e-3 && at[1].abs() - 0.22 < 1e-2,
        "{at:?}"
    );
    assert!(ep.success, "{:?}", ep.failed);
    let e = refusal(
        &fixture("on_bin.yaml"),
        &["objects.cubeA.placement.on=shelf"],
    );
    assert!(
        e.contains("`world.objects.cubeA.placement.on`: `shelf` is not an object placed before `cubeA`, nor a fixture"),
        "{e}"
    );
    let wide = refusal(
        &fixture("on_bin.yaml"),
        &["objects.cubeA.shape.box=[0.07, 0.02, 0.02]"],
    );
    assert!(wide.contains("does not fit on `bin`"), "{wide}");
}

#[test]
fn a_hand_and_gripper_that_cannot_start_are_refused() {
    let wide = refusal(
        "trees/place.yaml",
        &["objects.cubeA.shape.box=[0.02, 0.04, 0.02]"],
    );
    assert!(
        wide.contains(
            "trees/place.yaml:8:48: `world.start.in_hand`: `cubeA` is 0.0800 m wide across the fingers (twice its half size \
             along y), and the open hand's pads are 0.0596 m apart (robot.hand.open_gap_m)"
        ),
        "{wide}"
    );
    let squeeze = refusal("trees/stack.yaml", &["robot.gripper.squeeze_n=30"]);
    assert!(
        squeeze.contains(
            "`world.robot.gripper.squeeze_n`: 30 N is more than the fingers' force limit, \
             max_force_n (20 N)"
        ),
        "{squeeze}"
    );
}

#[test]
fn names_that_would_shadow_each_other_are_refused() {
    let region = refusal(
        "trees/pick_place_bin.yaml",
        &["regions={bin: {centre: [0, 0, 0.9], half: [0.1, 0.1, 0.1]}}"],
    );
    assert!(
        region.contains("`world.regions.bin`: the bin `bin` gives a region of this name already"),
        "{region}"
    );
    let table = refusal(
        "trees/stack.yaml",
        &["objects.table={shape: {box: [0.02, 0.02, 0.02]}, mass_kg: 0.1}"],
    );
    assert!(
        table.contains("`world.objects.table`: a table has the same name"),
        "{table}"
    );
}

#[test]
fn a_rate_the_scene_does_not_tick_at_is_refused() {
    let e = refusal(&fixture("rate.yaml"), &[]);
    assert!(
        e.starts_with(
            "tests/fixtures/refusals/rate.yaml:4:10: `rate_hz`: the tree says 50 Hz, and its \
             scene ticks it once a control period, at 20 Hz (`control_hz`, "
        ) && e.contains("scenes/stack.yaml:61:1); remove `rate_hz`, or set the scene's rate: `world: { control_hz: 50 }`"),
        "{e}"
    );
    assert!(load(Path::new(&fixture("rate.yaml")), &["control_hz=50".into()]).is_ok());
    // 30 Hz on 5 ms steps would be 6.67 steps a period, run as 7: 28.6 Hz.
    let hz = refusal("trees/stack.yaml", &["control_hz=30"]);
    assert!(
        hz.contains("`world.control_hz`: 30 Hz is 6.667 physics steps of 0.005 s a period, and a period is a whole number of them: give 33.3333 Hz (6 steps) or 28.5714 Hz (7 steps)"),
        "{hz}"
    );
    let hz = refusal("trees/hockey_hit.yaml", &["control_hz=30"]);
    assert!(
        hz.contains("`world.control_hz`: 30 Hz is 33.333 physics steps"),
        "{hz}"
    );
}

#[test]
fn a_key_merged_beside_its_bases_says_which_file_gave_each() {
    let e = refusal(&fixture("any_over_all.yaml"), &[]);
    assert!(
        e.starts_with("tests/fixtures/refusals/any_over_all.yaml:6:")
            && e.contains("found `all` (tests/fixtures/refusals/../../../scenes/stack.yaml:57:5) and `any` (tests/fixtures/refusals/any_over_all.yaml:6:")
            && e.ends_with("Maps merge key by key, so `any` was added beside the base's `all` instead of replacing it: remove that with `all: ~` beside `any`"),
        "{e}"
    );
    let flag = refusal("trees/stack.yaml", &["objects.cubeA.shape.sphere=0.02"]);
    assert!(
        flag.contains("found `box` (")
            && flag.contains("and `sphere` (set by --world)")
            && flag.contains("`--world objects.cubeA.shape.box=~`"),
        "{flag}"
    );
    assert!(
        load(
            Path::new(&fixture("any_over_all.yaml")),
            &["goal.condition.all=~".into()]
        )
        .is_ok()
    );
}

#[test]
fn validate_and_a_run_exit_2_on_a_refusal() {
    for args in [
        vec!["validate", "tests/fixtures/refusals/leaf_names.yaml"],
        vec!["tests/fixtures/refusals/rate.yaml", "--episodes", "1"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_run-tree"))
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("tests/fixtures/refusals/"), "{err}");
    }
}

#[test]
fn a_tree_still_running_at_the_horizon_is_told_from_one_that_failed() {
    let setup = load_arm(Path::new("trees/stack.yaml"), &["horizon=40"]).unwrap();
    let ep = setup.episode(0, Keep::default(), 3).unwrap();
    assert_eq!(ep.status, Status::Running);
    let why = ep.failed.unwrap();
    assert!(
        why.starts_with(
            "the tree was still running at the horizon (40 control periods), in `tree/sequence["
        ),
        "{why}"
    );
    // Closed where the hand starts, 14 cm above cubeA's top, the grasp closes on nothing;
    // the retry tries twice, then the tree fails.
    let setup = load_arm(Path::new(&fixture("grasp_nothing.yaml")), &[]).unwrap();
    let ep = setup.episode(0, Keep::default(), 3).unwrap();
    assert_eq!(ep.status, Status::Failure);
    assert_eq!(
        ep.failed.as_deref(),
        Some("the tree failed (the last leaf to fail: `tree/retry/sequence[1]/grasp`)")
    );
}

#[test]
fn a_goal_that_became_false_during_the_hold_is_reported_so() {
    let setup = load_arm(Path::new(&fixture("let_go.yaml")), &[]).unwrap_or_else(|e| panic!("{e}"));
    let ep = setup.episode(0, Keep::default(), 0).unwrap();
    let why = ep.failed.unwrap();
    assert!(
        why.starts_with("holding(cubeA) became false ") && why.ends_with(" s into the 0.5 s hold"),
        "{why}"
    );
    let o = Command::new(env!("CARGO_BIN_EXE_run-tree"))
        .args([&fixture("let_go.yaml"), "--episodes", "2"])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("failed: 2 × holding(cubeA) became false during the hold"),
        "{out}"
    );
}

#[test]
fn an_object_that_falls_off_the_table_is_reported_so_not_as_a_blow_up() {
    let setup =
        load_arm(Path::new(&fixture("dropped.yaml")), &[]).unwrap_or_else(|e| panic!("{e}"));
    let ep = setup.episode(0, Keep::default(), 0).unwrap();
    // Released about 1 m up, 0.3 m beyond the table's edge: it passes 10 cm below the top in
    // well under a second, and the 30 s wait (long past the 10 s a free fall takes to reach
    // 100 m/s) ends without a fault.
    let why = ep.failed.unwrap();
    assert!(
        why.starts_with("on_top(cubeA, on: cubeB) is false; `cubeA` fell off the table at t = 0."),
        "{why}"
    );
    assert!(ep.sim_s > 30.0, "{}", ep.sim_s);
    assert!(!why.contains("blow-up"));
}
