//! What recording costs, without the drift of a shared machine: one seeded episode of a task
//! (`stack` or `hit`) with recording `off`, `ticks` (the tick log's hashes) or `mcap`, for
//! counting instructions under callgrind, or `compare`: the three interleaved, 15 runs each,
//! wall-clock medians.
//!
//! `valgrind --tool=callgrind target/release/examples/record_cost stack mcap`
//! `target/release/examples/record_cost hit compare`

use std::path::Path;

use arbor::run::{Keep, episode};

fn keep_for(mode: &str) -> Keep {
    match mode {
        "off" => Keep::default(),
        "ticks" => Keep {
            ticks: true,
            ..Keep::default()
        },
        _ => Keep {
            recording: arbor::run::Recording {
                mcap: Some(std::env::temp_dir().join("arbor-record-cost.mcap")),
                ..Default::default()
            },
            ..Keep::default()
        },
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let task = args.next().unwrap_or_else(|| "hit".into());
    let mode = args.next().unwrap_or_else(|| "off".into());
    let episode: Box<dyn Fn(Keep) -> u64> = if task == "stack" {
        let s = arbor::run::load_arm(Path::new("trees/stack.yaml"), &[]).expect("tree loads");
        Box::new(move |keep| {
            episode(&s.plan, &s.registry, &s.config, s.model.clone(), 0, 5, keep)
                .expect("episode")
                .ticks
        })
    } else {
        let s =
            arbor::run::load_hockey(Path::new("trees/hockey_hit.yaml"), &[]).expect("tree loads");
        Box::new(move |keep| {
            episode(&s.plan, &s.registry, &s.config, s.model.clone(), 0, 3, keep)
                .expect("episode")
                .ticks
        })
    };
    if mode == "compare" {
        let kinds = ["off", "ticks", "mcap"];
        let mut t: Vec<Vec<f64>> = vec![Vec::new(); 3];
        for _ in 0..15 {
            for (k, kind) in kinds.iter().enumerate() {
                let t0 = std::time::Instant::now();
                episode(keep_for(kind));
                t[k].push(t0.elapsed().as_secs_f64() * 1e3);
            }
        }
        for (k, kind) in kinds.iter().enumerate() {
            t[k].sort_by(f64::total_cmp);
            println!("{task} {kind}: median {:.1} ms", t[k][t[k].len() / 2]);
        }
        return;
    }
    println!("{task} {mode}: {} ticks", episode(keep_for(&mode)));
}
