//! What recording costs: the same seeded stacking and hockey episodes run plain, with the tick
//! log (observation and command hashes every tick), and with an MCAP recording written. The
//! same episode each iteration, so the ratios are of identical work.

use std::path::Path;

use arbor::run::{Keep, episode};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("arbor-bench-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let kinds = |name: &str| {
        [
            ("off", Keep::default()),
            (
                "tick_log",
                Keep {
                    ticks: true,
                    ..Keep::default()
                },
            ),
            (
                "mcap",
                Keep {
                    recording: arbor::run::Recording {
                        mcap: Some(dir.join(format!("{name}.mcap"))),
                        ..Default::default()
                    },
                    ..Keep::default()
                },
            ),
        ]
    };

    let s = arbor::run::load_arm(Path::new("trees/stack.yaml"), &[]).expect("stack tree loads");
    let (plan, registry, config, model) = (&s.plan, &s.registry, &s.config, s.model.clone());
    let mut g = c.benchmark_group("record_stack_episode");
    g.sample_size(10);
    for (kind, keep) in kinds("stack") {
        g.bench_function(kind, |b| {
            b.iter(|| {
                episode(plan, registry, config, model.clone(), 0, 5, keep.clone()).expect("episode")
            })
        });
    }
    g.finish();

    let h = arbor::run::load_hockey(Path::new("trees/hockey_hit.yaml"), &[])
        .expect("hockey tree loads");
    let (plan, registry, config, model) = (&h.plan, &h.registry, &h.config, h.model.clone());
    let mut g = c.benchmark_group("record_hockey_hit_episode");
    g.sample_size(20);
    for (kind, keep) in kinds("hockey") {
        g.bench_function(kind, |b| {
            b.iter(|| {
                episode(plan, registry, config, model.clone(), 0, 3, keep.clone()).expect("episode")
            })
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
