//! Speed of the stacking scene on one core: a control step (25 physics steps of 2 ms, the OSC
//! and the gripper recomputed at each) and a whole scripted episode. Compare with robosuite 1.5's Stack `env.step` (90–134 per second of CPU time
//! on this machine, measured by python/bench_robosuite.py).

use std::path::Path;

use arbor::run::Keep;
use arbor::task::ArmCommand;
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let setup = arbor::run::load_arm(Path::new("trees/stack.yaml"), &[]).expect("stack tree loads");

    let mut g = c.benchmark_group("stack");
    g.sample_size(20);
    let mut env = setup.config.build(setup.model.clone(), 1).expect("scene");
    env.set_command(ArmCommand {
        delta: [0.2, -0.1, -0.2],
        grip: -1.0,
    });
    g.bench_function("control_step_25_physics_steps", |b| {
        b.iter(|| {
            env.step();
            if env.ticks() % 40 == 0 {
                let d = env.command().delta;
                env.set_command(ArmCommand {
                    delta: [-d[0], -d[1], -d[2]],
                    grip: -1.0,
                });
            }
        })
    });
    g.sample_size(10);
    g.bench_function("scripted_episode", |b| {
        let mut i = 0;
        b.iter(|| {
            i += 1;
            setup.episode(i, Keep::default(), 0).expect("episode")
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
