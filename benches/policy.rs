//! Cost of a learned leaf per tick at batch 1, the whole leaf: observation assembly (forward
//! kinematics for the grip point), the tract run, the guard and the command; beside it, the
//! scripted `prime` leaf ticked on the same scene as the baseline; and the model's load
//! (read, check, type, optimise) time.

use std::path::Path;

use arbor::bt::{Loader, Tree};
use arbor::learn::OnnxPolicy;
use arbor::task::ArmEnv;
use criterion::{Criterion, criterion_group, criterion_main};

fn tree(src: &str) -> Tree<ArmEnv> {
    let registry = arbor::skills::arm_registry();
    let plan = Loader::new(&registry)
        .plan_str("trees/bench.yaml", src)
        .expect("bench tree plans");
    plan.build(&registry).expect("bench tree builds")
}

/// An empty plan of the arm scene, to read the default scene through.
fn tree_plan() -> arbor::bt::Plan {
    let registry = arbor::skills::arm_registry();
    Loader::new(&registry)
        .plan_str("trees/bench.yaml", "version: 1\ntask: stack\nblackboard: { source: cubeA, target: cubeB }\ntree:\n  always_success: {}\n")
        .expect("bench tree plans")
}

fn bench(c: &mut Criterion) {
    let config = arbor::run::arm_setup(tree_plan(), &[])
        .expect("scene loads")
        .config;
    let model = config.load_model().expect("robot loads");
    let mut env = config.build(model, 1).expect("scene");
    let mut g = c.benchmark_group("policy");
    let leaves = [
        (
            "place_5_32_4_leaf_tick",
            "policy: { model: ../models/place.onnx, observation: \"ee_to_cubeB, gripper_fingers\" }",
        ),
        (
            "pick_6_32_4_leaf_tick",
            "policy: { model: ../models/pick.onnx, observation: \"ee_to_cubeA, gripper_fingers, grip_height\", align: cubeA }",
        ),
        (
            "scripted_prime_tick",
            "prime: { above: cubeA, height: 0.10 }",
        ),
    ];
    for (name, leaf) in leaves {
        let mut t = tree(&format!("version: 1\ntask: stack\ntree:\n  {leaf}\n"));
        g.bench_function(name, |b| {
            b.iter(|| {
                env.forget_kinematics();
                t.tick(&mut env)
            })
        });
    }
    // The tract run alone, for the split of the leaf's time.
    let policy = std::sync::Arc::new(
        OnnxPolicy::load(Path::new("models/place.onnx"), 5, "obs", 4, "action").expect("loads"),
    );
    let mut session = policy.session().expect("session");
    let obs = [0.01f32, -0.02, 0.1, 0.006, 0.006];
    g.bench_function("place_5_32_4_tract_run", |b| {
        b.iter(|| session.run(std::hint::black_box(&obs)).expect("runs")[0])
    });
    // A plain Linear-ReLU-Linear 5-32-4 (no gripper head) for comparison.
    let plain = std::sync::Arc::new(
        OnnxPolicy::load(
            Path::new("tests/fixtures/onnx/tiny_torchscript.onnx"),
            5,
            "obs",
            4,
            "action",
        )
        .expect("loads"),
    );
    let mut plain_session = plain.session().expect("session");
    g.bench_function("plain_5_32_4_tract_run", |b| {
        b.iter(|| plain_session.run(std::hint::black_box(&obs)).expect("runs")[0])
    });
    g.bench_function("place_5_32_4_load_and_optimise", |b| {
        b.iter(|| {
            OnnxPolicy::load(Path::new("models/place.onnx"), 5, "obs", 4, "action").expect("loads")
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
