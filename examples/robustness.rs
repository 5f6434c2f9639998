//! Robustness curves: success against each fault's level (the scene's `faults:` settings) for
//! the scripted and learned stacking trees and the hockey hit and defend, every point on the
//! same seeded scenes. Writes `docs/robustness.png` and the table `docs/robustness.md`.
//!
//! ```text
//! cargo run --release --example robustness -- [--episodes 100] [--seed 300] [--threads 2]
//! ```

use std::path::Path;

use arbor::run::{Episodes, RunPlan, execute, load};
use plotters::prelude::*;

/// A fault, its levels, and the `--world` settings of each level.
struct Sweep {
    fault: &'static str,
    unit: &'static str,
    levels: &'static [f64],
    world: fn(f64) -> Vec<String>,
    arm: bool,
    hockey: bool,
}

fn one(key: &'static str) -> fn(f64) -> Vec<String> {
    // A closure per key would need a capture; the keys are few, so match them.
    match key {
        "obs_noise_m" => |x| vec![format!("faults.obs_noise_m={x}")],
        "obs_noise_rad" => |x| vec![format!("faults.obs_noise_rad={x}")],
        "joint_noise_rad" => |x| vec![format!("faults.joint_noise_rad={x}")],
        "latency_periods" => |x| vec![format!("faults.latency_periods={}", x as usize)],
        "drop_rate" => |x| vec![format!("faults.drop_rate={x}")],
        "torque_scale" => |x| vec![format!("faults.torque_scale={x}")],
        "puck_speed_noise" => |x| vec![format!("faults.puck_speed_noise={x}")],
        _ => unreachable!("a key of SWEEPS"),
    }
}

fn spread(key: &'static str) -> fn(f64) -> Vec<String> {
    match key {
        "mass_scale" => |k| vec![format!("faults.mass_scale=[{}, {k}]", 1.0 / k)],
        "friction_scale" => |k| vec![format!("faults.friction_scale=[{}, {k}]", 1.0 / k)],
        _ => unreachable!("a key of SWEEPS"),
    }
}

fn sweeps() -> Vec<Sweep> {
    let s = |fault, unit, levels, world, arm, hockey| Sweep {
        fault,
        unit,
        levels,
        world,
        arm,
        hockey,
    };
    vec![
        s(
            "obs_noise_m",
            "m",
            &[0.0, 0.002, 0.005, 0.01],
            one("obs_noise_m"),
            true,
            true,
        ),
        s(
            "obs_noise_rad",
            "rad",
            &[0.0, 0.05, 0.1, 0.2],
            one("obs_noise_rad"),
            true,
            false,
        ),
        s(
            "joint_noise_rad",
            "rad",
            &[0.0, 0.001, 0.003, 0.01],
            one("joint_noise_rad"),
            true,
            true,
        ),
        s(
            "latency_periods",
            "periods",
            &[0.0, 1.0, 2.0, 4.0],
            one("latency_periods"),
            true,
            true,
        ),
        s(
            "drop_rate",
            "fraction",
            &[0.0, 0.1, 0.3, 0.5],
            one("drop_rate"),
            true,
            true,
        ),
        s(
            "torque_scale",
            "×",
            &[1.0, 0.8, 0.6, 0.4],
            one("torque_scale"),
            true,
            true,
        ),
        s(
            "mass_scale",
            "[1/k, k], k",
            &[1.0, 1.5, 2.0, 4.0],
            spread("mass_scale"),
            true,
            true,
        ),
        s(
            "friction_scale",
            "[1/k, k], k",
            &[1.0, 1.5, 2.0, 4.0],
            spread("friction_scale"),
            true,
            false,
        ),
        s(
            "puck_speed_noise",
            "σ",
            &[0.0, 0.05, 0.1, 0.2],
            one("puck_speed_noise"),
            false,
            true,
        ),
    ]
}

const TREES: [(&str, bool); 5] = [
    ("trees/stack.yaml", true),
    ("trees/stack_recover.yaml", true),
    ("trees/stack_learned.yaml", true),
    ("trees/hockey_hit.yaml", false),
    ("trees/hockey_defend.yaml", false),
];

fn arg(name: &str, default: u64) -> u64 {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Successes of `episodes` episodes of `tree` under `world`.
fn successes(tree: &str, world: Vec<String>, episodes: usize, seed: u64, threads: usize) -> usize {
    let loaded = load(Path::new(tree), &world).unwrap_or_else(|e| panic!("{tree}: {e}"));
    let plan = RunPlan {
        seed,
        episodes: Episodes::Run(episodes),
        threads,
        ..RunPlan::new(tree)
    };
    let r = execute(&loaded, &plan, &|_| {}).unwrap_or_else(|e| panic!("{tree}: {e}"));
    r.report.json["successes"].as_u64().unwrap_or(0) as usize
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let episodes = arg("--episodes", 100) as usize;
    let seed = arg("--seed", 300);
    let threads = arg("--threads", 2) as usize;
    let sweeps = sweeps();
    // rates[sweep][tree][level], in %; None where the fault does not apply.
    let mut rates: Vec<Vec<Option<Vec<f64>>>> = Vec::new();
    let mut clean: Vec<f64> = Vec::new();
    for (tree, _) in TREES {
        let k = successes(tree, Vec::new(), episodes, seed, threads);
        clean.push(100.0 * k as f64 / episodes as f64);
        eprintln!("{tree}: no fault {k}/{episodes}");
    }
    for s in &sweeps {
        let mut per_tree = Vec::new();
        for (t, (tree, arm)) in TREES.iter().enumerate() {
            if !(if *arm { s.arm } else { s.hockey }) {
                per_tree.push(None);
                continue;
            }
            let mut v = vec![clean[t]];
            for &x in &s.levels[1..] {
                let k = successes(tree, (s.world)(x), episodes, seed, threads);
                eprintln!("{tree}: {} = {x}: {k}/{episodes}", s.fault);
                v.push(100.0 * k as f64 / episodes as f64);
            }
            per_tree.push(Some(v));
        }
        rates.push(per_tree);
    }
    // The aim: 5 mm of observation noise and one period of latency together.
    let both = vec![
        "faults.obs_noise_m=0.005".to_string(),
        "faults.latency_periods=1".to_string(),
    ];
    let mut combined = Vec::new();
    for (tree, arm) in TREES {
        if arm {
            let k = successes(tree, both.clone(), episodes, seed, threads);
            combined.push((tree, k));
        }
    }
    write_table(&sweeps, &rates, &combined, episodes, seed)?;
    plot(&sweeps, &rates)?;
    Ok(())
}

fn write_table(
    sweeps: &[Sweep],
    rates: &[Vec<Option<Vec<f64>>>],
    combined: &[(&str, usize)],
    episodes: usize,
    seed: u64,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut t = String::new();
    t.push_str(&format!(
        "<!-- Written by `cargo run --release --example robustness -- --episodes {episodes} --seed {seed}`; do not edit. -->\n\n"
    ));
    t.push_str(&format!(
        "Success (%) over {episodes} episodes a cell, seed {seed} (the same scenes in every cell), against each fault's level (the scene's `faults:` settings, docs/scenes.md).\n\n"
    ));
    t.push_str(
        "| fault | level | stack | stack_recover | stack_learned | hockey_hit | hockey_defend |\n",
    );
    t.push_str("| --- | --- | --- | --- | --- | --- | --- |\n");
    for (s, per_tree) in sweeps.iter().zip(rates) {
        for (l, x) in s.levels.iter().enumerate() {
            let cells: Vec<String> = per_tree
                .iter()
                .map(|r| r.as_ref().map_or("–".into(), |v| format!("{:.0}", v[l])))
                .collect();
            t.push_str(&format!(
                "| {} | {x} {} | {} |\n",
                s.fault,
                s.unit,
                cells.join(" | ")
            ));
        }
    }
    t.push_str("\nTogether, 5 mm of observation noise and one period of latency:\n\n");
    for (tree, k) in combined {
        t.push_str(&format!(
            "- `{tree}`: {k}/{episodes} ({} %)\n",
            arbor::run::percent(*k, episodes)
        ));
    }
    arbor::io::write_atomic(Path::new("docs/robustness.md"), t.as_bytes())?;
    print!("{t}");
    Ok(())
}

fn plot(
    sweeps: &[Sweep],
    rates: &[Vec<Option<Vec<f64>>>],
) -> Result<(), Box<dyn std::error::Error>> {
    let text = arbor::run::plot::register_font();
    let (w, h) = (1500u32, 1200u32);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let panels = root.split_evenly((3, 3));
        let colours = [RED, BLUE, MAGENTA, GREEN, BLACK];
        for ((s, per_tree), area) in sweeps.iter().zip(rates).zip(panels.iter()) {
            let (lo, hi) = s
                .levels
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
            let mut c = ChartBuilder::on(area);
            c.margin(10)
                .x_label_area_size(if text { 30 } else { 0 })
                .y_label_area_size(if text { 40 } else { 0 });
            if text {
                c.caption(format!("{} ({})", s.fault, s.unit), ("sans-serif", 18));
            }
            let mut ch = c.build_cartesian_2d(lo..hi, 0.0..101.0)?;
            if text {
                ch.configure_mesh().y_desc("success, %").draw()?;
            }
            for (t, r) in per_tree.iter().enumerate() {
                let Some(v) = r else { continue };
                let name = Path::new(TREES[t].0)
                    .file_stem()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let pts: Vec<(f64, f64)> =
                    s.levels.iter().copied().zip(v.iter().copied()).collect();
                let col = colours[t];
                let series = ch.draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))?;
                if text {
                    series.label(name).legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 18, y)], col.stroke_width(2))
                    });
                }
                ch.draw_series(pts.iter().map(|p| Circle::new(*p, 3, col.filled())))?;
            }
            if text {
                ch.configure_series_labels()
                    .position(SeriesLabelPosition::LowerLeft)
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 13))
                    .draw()?;
            }
        }
        root.present()?;
    }
    let mut png_bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut png_bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.write_header()?.write_image_data(&buf)?;
    }
    arbor::io::write_atomic(Path::new("docs/robustness.png"), &png_bytes)?;
    eprintln!("wrote docs/robustness.png and docs/robustness.md");
    Ok(())
}
