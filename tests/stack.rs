//! The stacking task end to end: scripted trees in the Rapier scene, checked against the
//! geometry a user cares about (the red cube ends on the green one) and for determinism.

use std::path::Path;
use std::sync::Arc;

use arbor::bt::{Loader, Plan, Registry};
use arbor::robot::Model;
use arbor::run::{Episode, Keep, episode_seed, stack_episode, stack_episodes};
use arbor::task::{ArmEnv, StackConfig};

fn load(tree: &str) -> (Plan, Registry<ArmEnv>, StackConfig, Arc<Model>) {
    let registry = arbor::skills::arm_registry();
    let plan = Loader::new(&registry)
        .plan(Path::new(tree))
        .unwrap_or_else(|e| panic!("{e}"));
    let config: StackConfig = plan
        .world
        .clone()
        .map(|w| serde_yaml::from_value(w).unwrap())
        .unwrap_or_default();
    let model = config.load_model(Path::new(".")).unwrap();
    (plan, registry, config, model)
}

fn position(e: &Episode, name: &str) -> [f64; 3] {
    e.final_positions.iter().find(|(n, _)| n == name).unwrap().1
}

/// cubeA's centre sits on cubeB's top face: 0.045 m above cubeB's centre (half sizes 0.02 and
/// 0.025) and within cubeB's half width horizontally.
fn stacked(e: &Episode) -> bool {
    let (a, b) = (position(e, "cubeA"), position(e, "cubeB"));
    ((a[2] - b[2]) - 0.045).abs() < 0.003
        && ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() < 0.025
}

#[test]
fn the_scripted_tree_stacks_cube_a_on_cube_b() {
    let (plan, registry, config, model) = load("trees/stack.yaml");
    // The scripted tree stacks about four scenes in five (the note has the measured rate);
    // eight seeded scenes must give at least five, and every reported success must be a stack.
    let eps = stack_episodes(&plan, &registry, &config, model, 7, 8, 2, &|_| {}).unwrap();
    let ok: Vec<&Episode> = eps.iter().filter(|e| e.success).collect();
    assert!(
        ok.len() >= 5,
        "only {} of 8 stacked: {:?}",
        ok.len(),
        eps.iter().map(|e| &e.goal_detail).collect::<Vec<_>>()
    );
    for e in ok {
        assert!(
            stacked(e),
            "episode {} reported success but cubeA is at {:?}, cubeB at {:?}",
            e.index,
            position(e, "cubeA"),
            position(e, "cubeB")
        );
    }
}

#[test]
fn the_same_seed_gives_the_same_episode_bit_for_bit_and_episode_i_alone() {
    let (plan, registry, config, model) = load("trees/stack.yaml");
    let run = stack_episodes(&plan, &registry, &config, model.clone(), 11, 3, 2, &|_| {}).unwrap();
    let alone = stack_episode(
        &plan,
        &registry,
        &config,
        model.clone(),
        2,
        episode_seed(11, 2),
        Keep::default(),
    )
    .unwrap();
    let again = stack_episode(
        &plan,
        &registry,
        &config,
        model,
        2,
        episode_seed(11, 2),
        Keep::default(),
    )
    .unwrap();
    let bits = |e: &Episode| {
        e.final_positions
            .iter()
            .flat_map(|(_, p)| p.map(f64::to_bits))
            .collect::<Vec<u64>>()
    };
    assert_eq!(bits(&alone), bits(&again), "same seed twice");
    assert_eq!(
        bits(&run[2]),
        bits(&alone),
        "episode 2 of a parallel run, rerun alone"
    );
    assert_eq!(run[2].ticks, alone.ticks);
}

#[test]
fn placing_from_a_start_with_the_cube_in_hand() {
    let (plan, registry, config, model) = load("trees/place.yaml");
    let eps = stack_episodes(&plan, &registry, &config, model, 3, 3, 2, &|_| {}).unwrap();
    let ok = eps.iter().filter(|e| e.success && stacked(e)).count();
    assert!(
        ok >= 2,
        "only {ok} of 3 placed: {:?}",
        eps.iter().map(|e| &e.goal_detail).collect::<Vec<_>>()
    );
}

#[test]
fn picking_lifts_the_cube_off_the_table() {
    let (plan, registry, config, model) = load("trees/pick.yaml");
    let eps = stack_episodes(&plan, &registry, &config, model, 5, 3, 2, &|_| {}).unwrap();
    for e in eps.iter().filter(|e| e.success) {
        // Held at least 5 cm above its resting height of 0.82 m.
        assert!(position(e, "cubeA")[2] > 0.87, "{:?}", position(e, "cubeA"));
    }
    assert!(eps.iter().filter(|e| e.success).count() >= 2);
}

#[test]
fn grasp_fails_when_it_closes_on_nothing() {
    let registry = arbor::skills::arm_registry();
    let src = "version: 1\ntask: stack\ntree:\n  grasp: { object: cubeA }\n";
    let plan = Loader::new(&registry)
        .plan_str("grasp_air.yaml", src)
        .unwrap();
    let config = StackConfig::default();
    let model = config.load_model(Path::new(".")).unwrap();
    let e = stack_episode(&plan, &registry, &config, model, 0, 1, Keep::default()).unwrap();
    assert_eq!(e.status, arbor::bt::Status::Failure);
    assert!(
        e.ticks < 20,
        "it noticed within a second: {} ticks",
        e.ticks
    );
}

#[test]
fn conditions_read_the_scene() {
    let registry = arbor::skills::arm_registry();
    let src = "version: 1\ntask: stack\ntree:\n  sequence:\n    - inverter: { holding: { object: cubeA } }\n    - inverter: { on_top: { object: cubeA, on: cubeB } }\n    - inverter: { gripper_closed_for: { ticks: 1 } }\n";
    let plan = Loader::new(&registry).plan_str("conds.yaml", src).unwrap();
    let config = StackConfig::default();
    let model = config.load_model(Path::new(".")).unwrap();
    let e = stack_episode(&plan, &registry, &config, model, 0, 1, Keep::default()).unwrap();
    assert_eq!(
        e.status,
        arbor::bt::Status::Success,
        "at the start nothing is held, stacked or closed"
    );
}

/// The reactive expert (trees/stack_reactive.yaml) chooses from the scene, not from how far it
/// has got: started with cubeA already in the hand, it places it, where the sequence of
/// trees/stack_demo.yaml goes back to pick a cube it is holding and fails.
#[test]
fn the_reactive_expert_takes_over_from_any_state() {
    let (plan, registry, mut config, model) = load("trees/stack_reactive.yaml");
    let eps = stack_episodes(&plan, &registry, &config, model.clone(), 2, 3, 2, &|_| {}).unwrap();
    assert!(
        eps.iter().all(|e| e.success && stacked(e)),
        "from the table"
    );
    config.start = arbor::task::StackStart::InHand;
    let eps = stack_episodes(&plan, &registry, &config, model.clone(), 2, 3, 2, &|_| {}).unwrap();
    assert!(
        eps.iter().all(|e| e.success && stacked(e)),
        "from the hand: {:?}",
        eps.iter().map(|e| &e.goal_detail).collect::<Vec<_>>()
    );
    let (plan, registry, mut config, model) = load("trees/stack_demo.yaml");
    config.start = arbor::task::StackStart::InHand;
    let eps = stack_episodes(&plan, &registry, &config, model, 2, 3, 2, &|_| {}).unwrap();
    assert!(eps.iter().all(|e| !e.success), "the sequence cannot");
}
