//! Speed of the stacking scene on one core: a control step (the scene's physics steps, the OSC
//! and the gripper recomputed at each) and a whole scripted episode, for the scene's physics
//! (5 ms steps of 2 substeps) and, in the same run as the baseline, the 2 ms × 4 substeps it
//! replaced. Compare with robosuite 1.5's Stack (`python/examples/bench_env.py`).

use std::path::Path;

use arbor::run::Keep;
use arbor::task::{ArmCommand, ArmView};
use criterion::{Criterion, criterion_group, criterion_main};

/// The physics the stacking scene ran before, as `--world` overrides.
const OLD_PHYSICS: [&str; 2] = ["sim.dt_s=0.002", "sim.solver_iterations=4"];

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("stack");
    for (name, overrides) in [("scene", &[][..]), ("2ms_x4", &OLD_PHYSICS[..])] {
        let setup = arbor::run::load_arm(Path::new("trees/stack.yaml"), overrides)
            .expect("stack tree loads");
        g.sample_size(20);
        let mut env = setup.config.build(setup.model.clone(), 1).expect("scene");
        env.set_command(ArmCommand {
            delta: [0.2, -0.1, -0.2],
            grip: -1.0,
        });
        g.bench_function(format!("control_step_{name}"), |b| {
            b.iter(|| {
                env.step();
                if env.ticks().is_multiple_of(40) {
                    let d = env.command().delta;
                    env.set_command(ArmCommand {
                        delta: [-d[0], -d[1], -d[2]],
                        grip: -1.0,
                    });
                }
            })
        });
        g.sample_size(10);
        g.bench_function(format!("scripted_episode_{name}"), |b| {
            let mut i = 0;
            b.iter(|| {
                i += 1;
                setup.episode(i, Keep::default(), 0).expect("episode")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
