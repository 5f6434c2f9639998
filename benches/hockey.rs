//! Speed of the air-hockey scene on one core: a control step (20 physics steps of 1 ms with the
//! cubic, the limiter and the PD with feed-forward at each, and the constraint checks), the same
//! with the puck bouncing and the arm moving, whole scripted hit and defend episodes, and the
//! scripted play's control step with its leaves' planning (timed over whole episodes). The
//! challenge runs 1 kHz physics with 50 Hz control, so real time is 50 control steps a second.

use std::path::Path;

use arbor::bt::Loader;
use arbor::run::{Keep, episode, episode_seed};
use arbor::task::{HockeyConfig, HockeyTask};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;

/// A shipped tree's leaves, checked plan and scene.
fn loaded(
    tree: &str,
) -> (
    arbor::bt::Registry<arbor::task::HockeyEnv>,
    arbor::bt::Plan,
    HockeyConfig,
) {
    let registry = arbor::skills::hockey_registry();
    let plan = Loader::new(&registry)
        .plan(Path::new(tree))
        .expect("tree loads");
    let cfg = arbor::run::load_hockey(Path::new(tree), &[])
        .expect("tree loads")
        .config;
    (registry, plan, cfg)
}

/// Episode `i` of seed 0's run.
fn run_one(
    plan: &arbor::bt::Plan,
    registry: &arbor::bt::Registry<arbor::task::HockeyEnv>,
    cfg: &HockeyConfig,
    model: &std::sync::Arc<arbor::robot::Model>,
    i: usize,
) -> arbor::run::EpisodeOf<arbor::task::HockeyEnv> {
    episode(
        plan,
        registry,
        cfg,
        model.clone(),
        i,
        episode_seed(0, i),
        Keep::default(),
    )
    .expect("episode")
}

fn bench(c: &mut Criterion) {
    let config = HockeyConfig::default();
    let model = config.load_model(Path::new(".")).expect("robot loads");
    let mut g = c.benchmark_group("hockey");
    g.sample_size(20);
    let mut env = config.build(model.clone(), 1).expect("scene");
    let q0 = config.q0;
    let mut k = 0u64;
    g.bench_function("control_step_20_physics_steps", |b| {
        b.iter(|| {
            // A joint sweep (inside the limits) and a puck kept in play.
            k += 1;
            let t = k as f64 * 0.02;
            let w = std::f64::consts::PI;
            let q: Vec<f64> = (0..3)
                .map(|i| q0[i] + 0.1 * (1.0 - (w * t).cos()))
                .collect();
            let qd: Vec<f64> = (0..3).map(|_| 0.1 * w * (w * t).sin()).collect();
            env.set_joint_command(&q, &qd);
            if k.is_multiple_of(100) {
                env.set_puck(Vector2::new(0.0, 0.0), Vector2::new(1.5, 1.1), 0.0);
            }
            env.step();
        })
    });
    g.sample_size(10);
    for (name, tree, task) in [
        ("hit_episode", "trees/hockey_hit.yaml", HockeyTask::Hit),
        (
            "defend_episode",
            "trees/hockey_defend.yaml",
            HockeyTask::Defend,
        ),
    ] {
        let (registry, plan, cfg) = loaded(tree);
        assert_eq!(cfg.task, task);
        let mut i = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                i += 1;
                run_one(&plan, &registry, &cfg, &model, i)
            })
        });
    }
    // The play's control step, with its leaves' planning (the hit's moving-puck plan, the
    // defend's prediction, the IK checks of every path): whole episodes of the scripted play,
    // timed per tick, beside the bare control step above.
    let (registry, plan, cfg) = loaded("trees/hockey_play.yaml");
    let mut i = 0;
    g.bench_function("play_control_step", |b| {
        b.iter_custom(|iters| {
            let (mut ticks, t0) = (0u64, std::time::Instant::now());
            while ticks < iters {
                i += 1;
                let e = run_one(&plan, &registry, &cfg, &model, i);
                ticks += e.ticks.max(1);
            }
            t0.elapsed().mul_f64(iters as f64 / ticks as f64)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
