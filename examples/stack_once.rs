//! Runs one stacking episode and prints its trace every few control periods (a debugging aid).
//! Usage: stack_once [TREE] [RUN_SEED] [EPISODE] — the same episode as `run-tree --seed S --episode I`.
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let file = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("trees/stack.yaml");
    let run_seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let index: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0);
    let setup = arbor::run::load_arm(Path::new(file), &[]).unwrap_or_else(|e| panic!("{e}"));
    let plan = &setup.plan;
    let t0 = std::time::Instant::now();
    let e = setup
        .episode(
            index,
            arbor::run::Keep {
                trace: true,
                ..Default::default()
            },
            run_seed,
        )
        .unwrap();
    let tr = e.trace.as_ref().unwrap();
    let every: usize = std::env::var("EVERY")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    for k in (0..tr.t_s.len()).step_by(every) {
        let leaf = e
            .active_leaf
            .get(k)
            .copied()
            .flatten()
            .map(|i| plan.nodes[i].path.rsplit('/').next().unwrap().to_owned())
            .unwrap_or_default();
        println!(
            "t {:5.2} q {:?} mis {:5.1} clear {:?} grip {:7.3} {:7.3} {:7.3} goal {:7.3} {:7.3} {:7.3} gap {:.4} objects {:?} {leaf}",
            tr.t_s[k],
            tr.q[k]
                .iter()
                .map(|x| (x * 100.0).round() / 100.0)
                .collect::<Vec<_>>(),
            tr.misalign_deg[k],
            tr.clearance[k].map(|c| (c * 1000.0).round()),
            tr.grip[k][0],
            tr.grip[k][1],
            tr.grip[k][2],
            tr.goal[k][0],
            tr.goal[k][1],
            tr.goal[k][2],
            tr.gap[k],
            tr.objects
                .iter()
                .map(|h| h[k].map(|x| (x * 1000.0).round() / 1000.0))
                .collect::<Vec<_>>()
        );
    }
    println!(
        "success {} ({}) status {:?} ticks {} sim {:.2}s wall {:.2}s final {:?}",
        e.success,
        e.goal_detail,
        e.status,
        e.ticks,
        e.sim_s,
        t0.elapsed().as_secs_f64(),
        e.final_positions
    );
}
