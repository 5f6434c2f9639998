//! The goal language beyond stacking: `touching` (two objects in contact, in a goal and as a
//! condition leaf), a region as a place target, and an object that starts on a fixture.

use std::path::Path;

use arbor::run::{Keep, load_arm};

fn episodes(tree: &str, sets: &[&str], n: usize, seed: u64) -> Vec<arbor::run::Episode> {
    let setup = load_arm(Path::new(tree), sets).unwrap_or_else(|e| panic!("{e}"));
    (0..n)
        .map(|i| setup.episode(i, Keep::default(), seed).unwrap())
        .collect()
}

/// Unstacking, written as "cubeA lifted and not touching cubeB": the library's pick lifts it
/// off; a tree that does nothing leaves it touching, and its goal is false.
#[test]
fn cube_a_lifted_and_not_touching_cube_b_is_an_unstack() {
    let eps = episodes("tests/fixtures/goals/unstack.yaml", &[], 12, 5);
    let ok = eps.iter().filter(|e| e.success).count();
    assert!(ok >= 11, "{ok} of 12 unstacked");
    let e = &eps.iter().find(|e| e.success).unwrap();
    assert!(
        e.goal_detail.contains("touching(cubeA, with: cubeB)=false"),
        "{}",
        e.goal_detail
    );
    // Left as it starts (a tree that only checks the contact), cubeA is on cubeB: not lifted.
    let idle = episodes(
        "tests/fixtures/goals/touching.yaml",
        &[
            "objects.cubeA.placement={on: cubeB}",
            "goal.condition.all=[{lifted: {object: cubeA, height: 0.08}}, {not: {touching: {object: cubeA, with: cubeB}}}]",
        ],
        1,
        5,
    );
    assert_eq!(
        idle[0].failed.as_deref(),
        Some("lifted(cubeA, height: 0.08) is false")
    );
}

/// The `touching` leaf sees two cubes in contact when one starts on the other, and apart when
/// they are drawn at least 6.4 cm apart.
#[test]
fn the_touching_leaf_tells_contact_from_apart() {
    let on = episodes(
        "tests/fixtures/goals/touching.yaml",
        &["objects.cubeA.placement={on: cubeB}"],
        3,
        5,
    );
    assert!(on.iter().all(|e| e.status == arbor::bt::Status::Success));
    let apart = episodes("tests/fixtures/goals/touching.yaml", &[], 3, 5);
    assert!(apart.iter().all(|e| e.status == arbor::bt::Status::Failure));
}

/// A region as the place target: the cube is set on the mat's floor, inside it, and released.
#[test]
fn a_cube_is_placed_on_a_region() {
    for e in episodes("trees/place_on_mat.yaml", &[], 8, 30) {
        assert!(e.success, "{:?}", e.failed);
        let (_, at) = e
            .final_positions
            .iter()
            .find(|(n, _)| n == "cubeA")
            .unwrap();
        // The mat: centre (0, 0.22), half 5 cm; the cube's centre 2 cm over the table's top.
        assert!(at[0].abs() < 0.05 && (at[1] - 0.22).abs() < 0.05, "{at:?}");
        assert!((at[2] - 0.82).abs() < 2e-3, "{at:?}");
    }
}

/// A standing can set upright on a coaster by the UR5e's Robotiq 2F-85 (3,000 / 3,000 over
/// seeds 41, 42 and 44): every one of 12 stands within 0.1 rad of the vertical on the coaster,
/// released; and a viewer draws the can, which collides as a 32-sided prism, as the cylinder
/// the scene says.
#[test]
fn a_can_is_set_upright_on_a_coaster() {
    let eps = episodes("trees/can_upright.yaml", &[], 12, 5);
    let ok: Vec<bool> = eps.iter().map(|e| e.success).collect();
    assert!(ok.iter().all(|s| *s), "{ok:?}");
    let setup = load_arm(Path::new("trees/can_upright.yaml"), &[]).unwrap();
    let env = setup.scene(0, 5).unwrap();
    let bodies = arbor::task::SceneView::world(&env).bodies_view();
    let can = bodies.iter().find(|b| b.name == "can").unwrap();
    match &can.shapes[..] {
        [
            (
                _,
                arbor::sim::ShapeView::Cylinder {
                    radius,
                    half_height,
                },
            ),
        ] => {
            assert!((radius - 0.025).abs() < 1e-6 && (half_height - 0.035).abs() < 1e-6)
        }
        other => panic!("the can is drawn as {other:?}"),
    }
    let e = eps.iter().find(|e| e.success).unwrap();
    assert!(
        e.goal_detail
            .contains("upright(can, tolerance_rad: 0.1)=true"),
        "{}",
        e.goal_detail
    );
}
