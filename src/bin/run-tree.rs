//! `run-tree`: load behaviour trees from YAML, check, show and export them, and run them in
//! their world: the engine's clock alone, or the Sawyer stacking scene (`task: stack`).
//!
//! Exit codes: 0 success, 1 the task failed, 2 usage or input error.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context as _, Result, bail};
use clap::{Parser, Subcommand, ValueEnum};

use arbor::bt::export::{XmlFlavor, btcpp_xml, dot, show};
use arbor::bt::{Context, Direction, LoadErrors, ManualClock, Plan, Registry, Status};
use arbor::io::write_atomic;
use arbor::learn::PolicyScene;
use arbor::plot::PlotScene;
use arbor::run::{Keep, Loaded, Reg, Setup, plan_tree, registry_for};
use arbor::task::Scene;
use arbor::with_reg;

#[derive(Parser, Debug)]
#[command(
    name = "run-tree",
    version,
    about = "Load, check, show, export and run arbor behaviour trees"
)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
#[command(
    after_help = "Exit codes: 0 success, 1 the task failed, 2 usage or input error.\nLogs: set RUST_LOG (e.g. RUST_LOG=arbor::bt=trace prints every status change)."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(clap::Args, Debug)]
struct RunArgs {
    /// Tree file to run.
    #[arg(required = true)]
    tree: Option<PathBuf>,
    /// Episodes to run (world tasks), in parallel on all cores.
    #[arg(long, default_value_t = 1)]
    episodes: usize,
    /// Seed of the run; episode i uses a seed derived from it and i.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Run only episode i of the run (reproduces it alone).
    #[arg(long, value_name = "I")]
    episode: Option<usize>,
    /// Threads for parallel episodes (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Stop after this many ticks if the root is still running (engine-only trees).
    #[arg(long, default_value_t = 100_000)]
    max_ticks: u64,
    /// Write every status change of the first episode as JSON lines (tick, t_s, node, from, to).
    #[arg(long, value_name = "FILE")]
    tick_log: Option<PathBuf>,
    /// Write every status change of the first episode as a Groot2 .btlog file.
    #[arg(long, value_name = "FILE")]
    btlog: Option<PathBuf>,
    /// Override a `world:` setting of the tree, e.g. `--world placement_range_m=0.15` or
    /// `--world osc.kp=300` (the value is YAML). Repeatable.
    #[arg(long = "world", value_name = "KEY=VALUE")]
    world: Vec<String>,
    /// Write PNG plots of the first episode (or of --episode I) into this folder.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// Write the run's result as JSON to this file ("-" for stdout).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Write a 3-D MCAP recording (Foxglove, Lichtblick) of chosen episodes into this folder,
    /// one `episode_<i>.mcap` each: episode 0 (or --episode I) unless --mcap-episodes or
    /// --mcap-failed choose.
    #[arg(long, value_name = "DIR")]
    mcap: Option<PathBuf>,
    /// Write a Rerun `.rrd` recording of the same episodes into this folder (a build with
    /// `--features rerun`).
    #[arg(long, value_name = "DIR")]
    rrd: Option<PathBuf>,
    /// Episodes to record with --mcap or --rrd, e.g. `0,5`.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    mcap_episodes: Vec<usize>,
    /// Record the failed episodes with --mcap or --rrd.
    #[arg(long)]
    mcap_failed: bool,
    /// Record a demonstration dataset into this folder: per control step the scene's
    /// observation features, the action and the leaf that acted; only successful episodes
    /// unless --record-all.
    #[arg(long, value_name = "DIR")]
    record: Option<PathBuf>,
    /// Dataset format for --record: a LeRobot v3.0 dataset folder, or one .npz file.
    #[arg(long, value_enum, default_value_t = DatasetFormat::Lerobot)]
    format: DatasetFormat,
    /// Keep failed episodes in the --record dataset too.
    #[arg(long)]
    record_all: bool,
    /// DAgger: label --record frames with this (scripted) tree's action, ticked in shadow on
    /// the same scene, while the run's tree commands the robot.
    #[arg(long, value_name = "TREE")]
    expert: Option<PathBuf>,
    /// DAgger's β with --expert: the probability, each control period, that the expert's command
    /// drives the robot instead of the run's tree (drawn from the episode's seed). Frames are
    /// labelled with the expert's action either way.
    #[arg(long, value_name = "BETA", default_value_t = 0.0, value_parser = parse_beta)]
    expert_mix: f64,
    /// Print nothing (replay runs the episode again this way).
    #[arg(skip)]
    quiet: bool,
}

fn parse_beta(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(b) if (0.0..=1.0).contains(&b) => Ok(b),
        Ok(b) => Err(format!(
            "{b} is not a probability: give a number from 0 to 1"
        )),
        Err(_) => Err(format!(
            "`{s}` is not a number: give a probability from 0 to 1"
        )),
    }
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum DatasetFormat {
    /// LeRobot v3.0: meta/info.json, data/chunk-000/file-000.parquet, meta/episodes, tasks, stats.
    Lerobot,
    /// One .npz of the same columns (the --record path is the file).
    Npz,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Check tree files; print every error found.
    Validate {
        /// Tree files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print the result as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Print a tree, subtrees expanded, one node a line with its ports.
    Show {
        /// Tree file.
        file: PathBuf,
        /// Print Graphviz dot instead of text.
        #[arg(long)]
        dot: bool,
        /// Write to this file instead of stdout.
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// List every registered node kind with its ports.
    Nodes {
        /// Print the manifest as JSON.
        #[arg(long)]
        json: bool,
        /// The world whose leaves to list (none, stack).
        #[arg(long, default_value = "stack")]
        task: String,
    },
    /// Run a tick log's episode again from its header (tree, seed, episode, --world) and say
    /// whether it is identical, tick by tick; exit 1 if not.
    Replay {
        /// A tick log written by `--tick-log`.
        log: PathBuf,
    },
    /// Report the first tick, node and quantity where two tick logs part ways; exit 1 if they do.
    Diff {
        /// First log.
        a: PathBuf,
        /// Second log.
        b: PathBuf,
    },
    /// Write a tree in another tool's format.
    Export {
        /// Tree file.
        file: PathBuf,
        /// Target format.
        #[arg(long, value_enum)]
        to: ExportFormat,
        /// Write to this file instead of stdout.
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ExportFormat {
    /// BehaviorTree.CPP 4 XML (opens in Groot2).
    Btcpp,
}

/// An input error (exit 2) that has already been printed in full.
#[derive(Debug)]
struct Reported;
impl std::fmt::Display for Reported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("input error")
    }
}
impl std::error::Error for Reported {}

fn print_errors(e: &LoadErrors) {
    for err in e.iter() {
        eprintln!("error: {err}");
    }
}

/// `println!` that ends the program quietly when stdout is closed (`run-tree … | head`) rather
/// than panicking on the broken pipe.
macro_rules! out {
    ($($arg:tt)*) => { emit(format_args!($($arg)*), true) };
}

fn emit(text: std::fmt::Arguments<'_>, newline: bool) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    let written = stdout.write_fmt(text).and_then(|()| {
        if newline {
            stdout.write_all(b"\n")
        } else {
            Ok(())
        }
    });
    if let Err(e) = written {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to stdout: {e}");
        std::process::exit(2);
    }
}

fn output(path: Option<&Path>, text: &str) -> Result<()> {
    match path {
        Some(p) if p != Path::new("-") => write_atomic(p, text.as_bytes())
            .with_context(|| format!("cannot write {}", p.display())),
        _ => {
            emit(format_args!("{text}"), false);
            Ok(())
        }
    }
}

fn plan(file: &Path) -> Result<(Plan, Reg)> {
    plan_tree(file).map_err(|e| {
        print_errors(&e);
        Reported.into()
    })
}

fn validate(files: &[PathBuf], json: bool) -> Result<bool> {
    let mut all_ok = true;
    let mut report = Vec::new();
    for f in files {
        let result = plan_tree(f).and_then(|(p, reg)| {
            let n = p.nodes.len();
            arbor::run::load_plan(p, reg, &[]).map(|_| n)
        });
        let errors: Vec<serde_json::Value> = match &result {
            Ok(_) => Vec::new(),
            Err(e) => e
                .iter()
                .map(|e| serde_json::json!({"file": e.location.file.display().to_string(), "line": e.location.line, "column": e.location.col, "node_path": e.node_path, "message": e.message}))
                .collect(),
        };
        match &result {
            Ok(n) if !json => out!("ok: {} ({n} nodes)", f.display()),
            Err(e) if !json => print_errors(e),
            _ => {}
        }
        all_ok &= result.is_ok();
        report.push(serde_json::json!({"file": f.display().to_string(), "ok": result.is_ok(), "errors": errors}));
    }
    if json {
        out!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({"files": report}))?
        );
    }
    if all_ok {
        Ok(true)
    } else {
        Err(Reported.into())
    }
}

fn nodes(json: bool, task: &str) -> Result<()> {
    let reg = registry_for(Some(task)).map_err(anyhow::Error::msg)?;
    let kinds: Vec<arbor::bt::KindSpec> = with_reg!(&reg, r => r.kinds().cloned().collect());
    if json {
        let kinds: Vec<serde_json::Value> = kinds
            .iter()
            .map(|k| {
                let ports: Vec<serde_json::Value> = k
                    .ports
                    .iter()
                    .map(|p| serde_json::json!({"name": p.name, "type": p.ty.name(), "direction": p.direction, "required": p.required(), "default": p.default.as_ref().map(|d| d.to_string()), "description": p.description}))
                    .collect();
                serde_json::json!({"name": k.name, "class": k.class, "children": k.arity.describe(), "description": k.description, "ports": ports})
            })
            .collect();
        out!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({"nodes": kinds}))?
        );
        return Ok(());
    }
    for k in &kinds {
        out!(
            "{}  [{}, {}]  {}",
            k.name,
            k.class.as_str(),
            k.arity.describe(),
            k.description
        );
        for p in &k.ports {
            let dir = if p.direction == Direction::In {
                "in "
            } else {
                "out"
            };
            let req = match &p.default {
                Some(d) => format!("default {d}"),
                None => "required".into(),
            };
            out!(
                "    {dir} {:<10} {:<7} {:<14} {}",
                p.name,
                p.ty.name(),
                req,
                p.description
            );
        }
    }
    out!(
        "subtree  [subtree call]  `subtree: NAME` with `key: value` remaps and optional `_autoremap: true`"
    );
    Ok(())
}

fn write_tick_logs(
    args: &RunArgs,
    plan: &Plan,
    reg: &Reg,
    rec: &arbor::bt::TickRecorder,
    hashes: &[arbor::record::TickHashes],
    episode: usize,
) -> Result<()> {
    let paths: Vec<String> = plan.nodes.iter().map(|n| n.path.clone()).collect();
    if let Some(p) = &args.tick_log {
        let header = arbor::record::TickLogHeader {
            arbor_tick_log: arbor::record::TICK_LOG_VERSION,
            tree: args
                .tree
                .as_deref()
                .map_or(String::new(), |t| t.display().to_string()),
            seed: args.seed,
            episode,
            world: args.world.clone(),
        };
        let text = arbor::record::tick_log_jsonl(&header, &rec.transitions, hashes, &paths);
        write_atomic(p, text.as_bytes())
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    if let Some(p) = &args.btlog {
        let xml = with_reg!(reg, r => btcpp_xml(plan, r, XmlFlavor::LogHeader));
        let start = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_micros() as i64);
        write_atomic(p, &rec.to_btlog(&xml, start))
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    Ok(())
}

fn read_tick_log(p: &Path) -> Result<arbor::record::TickLog> {
    let text =
        std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
    Ok(arbor::record::parse_tick_log(
        &text,
        &p.display().to_string(),
    )?)
}

fn print_divergence(d: &Option<arbor::record::Divergence>, a: &Path, b: &Path) -> bool {
    match d {
        None => {
            out!("identical: {} and {}", a.display(), b.display());
            true
        }
        Some(d) => {
            out!(
                "part ways at tick {} (t = {:.3} s): {}   [a = {}, b = {}]",
                d.tick,
                d.t_s,
                d.what,
                a.display(),
                b.display()
            );
            false
        }
    }
}

/// `run-tree diff A B`.
fn diff(a: &Path, b: &Path) -> Result<bool> {
    let (la, lb) = (read_tick_log(a)?, read_tick_log(b)?);
    if la.header != lb.header {
        out!("note: different runs: a {:?}, b {:?}", la.header, lb.header);
    }
    Ok(print_divergence(
        &arbor::record::first_divergence(&la, &lb),
        a,
        b,
    ))
}

/// `run-tree replay LOG`: the same run again, its log compared with the recorded one.
fn replay(log: &Path) -> Result<bool> {
    let recorded = read_tick_log(log)?;
    let h = &recorded.header;
    let again = std::env::temp_dir().join(format!(
        "arbor-replay-{}-{}.jsonl",
        std::process::id(),
        h.episode
    ));
    let args = RunArgs {
        tree: Some(PathBuf::from(&h.tree)),
        episodes: 1,
        seed: h.seed,
        episode: Some(h.episode),
        threads: Some(1),
        max_ticks: 100_000,
        tick_log: Some(again.clone()),
        btlog: None,
        world: h.world.clone(),
        plot: None,
        json: None,
        mcap: None,
        rrd: None,
        mcap_episodes: Vec::new(),
        mcap_failed: false,
        quiet: true,
        record: None,
        format: DatasetFormat::Lerobot,
        record_all: false,
        expert: None,
        expert_mix: 0.0,
    };
    run(&args).with_context(|| format!("replaying {}", log.display()))?;
    let replayed = read_tick_log(&again)?;
    let _ = std::fs::remove_file(&again);
    out!(
        "replayed {} (tree {}, seed {}, episode {}, {} ticks)",
        log.display(),
        h.tree,
        h.seed,
        h.episode,
        replayed.ticks.len()
    );
    Ok(print_divergence(
        &arbor::record::first_divergence(&recorded, &replayed),
        log,
        Path::new("replay"),
    ))
}

/// Runs an engine-only tree on a clock advancing one control period a tick.
fn run_clock(
    args: &RunArgs,
    file: &Path,
    plan: &Plan,
    reg: &Reg,
    registry: &Registry<ManualClock>,
) -> Result<bool> {
    if args.record.is_some() || args.expert.is_some() {
        bail!(
            "{}: --record and --expert need a scene to observe; the tree has no `task:`",
            file.display()
        );
    }
    let mut tree = plan.build(registry).map_err(|e| {
        print_errors(&e);
        anyhow::Error::from(Reported)
    })?;
    if args.tick_log.is_some() || args.btlog.is_some() {
        tree.record_ticks();
    }
    let dt = 1.0 / plan.rate_hz;
    let mut clock = ManualClock::default();
    let mut status = Status::Running;
    while status == Status::Running && tree.ticks() < args.max_ticks {
        status = tree.tick(&mut clock);
        clock.advance(dt);
    }
    if status == Status::Running {
        tree.halt(&mut clock);
    }
    if let Some(rec) = tree.take_recorder() {
        write_tick_logs(args, plan, reg, &rec, &[], 0)?;
    }
    let outcome = if status == Status::Running {
        "running (max ticks reached)".to_owned()
    } else {
        status.to_string()
    };
    let report = serde_json::json!({"tree": file.display().to_string(), "status": outcome, "ticks": tree.ticks(), "sim_s": clock.t_s});
    match &args.json {
        Some(p) => output(Some(p), &format!("{report}\n"))?,
        None if args.quiet => {}
        None => out!(
            "{}: {outcome} after {} ticks ({:.3} s of context time)",
            file.display(),
            tree.ticks(),
            clock.t_s
        ),
    }
    Ok(status == Status::Success)
}

/// Runs `--episodes` seeded episodes (or `--episode I` alone) with a progress bar, reruns the
/// first one keeping its trace and tick log when `--plot`, `--tick-log` or `--btlog` ask (same
/// seed, same episode, bit for bit), and reports.
fn run_scene<S>(args: &RunArgs, file: &Path, reg: &Reg, setup: &Setup<S>) -> Result<bool>
where
    S: Scene + Context + PolicyScene + PlotScene,
    S::Trace: Send,
{
    let plan = &setup.plan;
    let episode = |i: usize, _seed: u64, keep: Keep| setup.episode(i, keep, args.seed);
    let spec = || -> Result<arbor::record::dataset::DatasetSpec, String> {
        let env = setup.scene(0, args.seed)?;
        arbor::learn::dataset_spec(&env, 1.0 / env.control_period_s(), &setup.model.name)
    };
    let plot = |e: &arbor::run::Episode<S::Trace>, dir: &Path| {
        S::plot(e, &setup.config, &leaf_labels(plan), dir)
    };
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let t0 = std::time::Instant::now();
    let keep_ticks = args.tick_log.is_some() || args.btlog.is_some();
    let expert = match &args.expert {
        Some(x) => {
            let (xp, _) = self::plan(x)?;
            if xp.task != plan.task {
                bail!(
                    "--expert {}: its task {:?} is not the run's {:?}",
                    x.display(),
                    xp.task,
                    plan.task
                );
            }
            Some(std::sync::Arc::new(xp))
        }
        None => None,
    };
    if expert.is_some() && args.record.is_none() {
        bail!("--expert labels a dataset: give --record DIR too");
    }
    if args.expert_mix > 0.0 && expert.is_none() {
        bail!("--expert-mix mixes in the expert's command: give --expert TREE too");
    }
    let main_keep = Keep {
        frames: args.record.is_some(),
        expert,
        expert_mix: args.expert_mix,
        ..Keep::default()
    };
    let mut episodes = match args.episode {
        Some(i) => vec![
            episode(i, 0, main_keep.clone())
                .map_err(anyhow::Error::msg)?,
        ],
        None => {
            let bar = progress_bar(args.episodes);
            let ok = std::sync::atomic::AtomicUsize::new(0);
            let eps = arbor::run::in_parallel(
                args.episodes,
                threads,
                &|i| episode(i, 0, main_keep.clone()),
                &|e| tick_bar(&bar, &ok, e.success),
            )
            .map_err(anyhow::Error::msg)?;
            bar.finish_and_clear();
            eps
        }
    };
    let wall_s = t0.elapsed().as_secs_f64();
    if let Some(dir) = &args.record {
        let spec = spec().map_err(anyhow::Error::msg)?;
        let kept: Vec<_> = episodes
            .iter_mut()
            .filter(|e| e.success || args.record_all)
            .filter_map(|e| e.frames.take())
            .collect();
        let frames: usize = kept.iter().map(|e| e.len()).sum();
        match args.format {
            DatasetFormat::Lerobot => arbor::record::dataset::write_lerobot(dir, &spec, &kept),
            DatasetFormat::Npz => arbor::record::dataset::write_npz(dir, &spec, &kept),
        }
        .with_context(|| format!("cannot write the dataset {}", dir.display()))?;
        if !args.quiet {
            out!(
                "dataset: {} ({} episodes, {frames} frames)",
                dir.display(),
                kept.len()
            );
        }
    }
    let first = episodes.first().map_or(0, |e| e.index);
    if keep_ticks || args.plot.is_some() {
        let keep = Keep {
            trace: args.plot.is_some(),
            ticks: keep_ticks,
            ..Keep::default()
        };
        let e = episode(first, 0, keep).map_err(anyhow::Error::msg)?;
        if let Some(rec) = &e.tick_log {
            write_tick_logs(args, plan, reg, rec, &e.tick_hashes, e.index)?;
        }
        if let Some(dir) = &args.plot {
            let path = plot(&e, dir)
                .map_err(|err| anyhow::anyhow!("cannot plot into {}: {err}", dir.display()))?;
            out!("plot: {}", path.display());
        }
    }
    if args.mcap.is_some() || args.rrd.is_some() {
        // Episodes are deterministic: each chosen one runs again, recording.
        let mut chosen: Vec<usize> = args.mcap_episodes.clone();
        if args.mcap_failed {
            chosen.extend(episodes.iter().filter(|e| !e.success).map(|e| e.index));
        }
        if chosen.is_empty() && !args.mcap_failed {
            chosen.push(first);
        }
        chosen.sort_unstable();
        chosen.dedup();
        for dir in [&args.mcap, &args.rrd].into_iter().flatten() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        }
        for i in chosen {
            let keep = Keep {
                mcap: args
                    .mcap
                    .as_ref()
                    .map(|d| d.join(format!("episode_{i}.mcap"))),
                rrd: args
                    .rrd
                    .as_ref()
                    .map(|d| d.join(format!("episode_{i}.rrd"))),
                ..Keep::default()
            };
            let e = episode(i, 0, keep).map_err(anyhow::Error::msg)?;
            for p in e.recordings.iter().filter(|_| !args.quiet) {
                out!("recording: {}", p.display());
            }
        }
    }
    let r = arbor::run::report(file, args.seed, plan, &episodes, threads, wall_s);
    if !args.quiet {
        emit(format_args!("{}", r.text), false);
    }
    if let Some(p) = &args.json {
        output(
            Some(p),
            &format!("{}\n", serde_json::to_string_pretty(&r.json)?),
        )?;
    }
    Ok(r.all_succeeded)
}

fn progress_bar(n: usize) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(n as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} episodes, {msg} [{elapsed_precise} < {eta}]",
        )
        .expect("template"),
    );
    bar
}

fn tick_bar(bar: &indicatif::ProgressBar, ok: &std::sync::atomic::AtomicUsize, success: bool) {
    if success {
        ok.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
    bar.set_message(format!(
        "{} succeeded",
        ok.load(std::sync::atomic::Ordering::Relaxed)
    ));
    bar.inc(1);
}

/// Leaves labelled by their last three path segments: `pick/sequence[1]/descend`.
fn leaf_labels(plan: &Plan) -> Vec<String> {
    plan.nodes
        .iter()
        .map(|n| {
            n.path
                .rsplit('/')
                .take(3)
                .collect::<Vec<_>>()
                .into_iter()
                .rev()
                .collect::<Vec<_>>()
                .join("/")
        })
        .collect()
}

fn run(args: &RunArgs) -> Result<bool> {
    let file = args.tree.as_deref().expect("clap requires a tree");
    let (plan, reg) = plan(file)?;
    // The registry again for exports in tick logs; the loaded one moves into the setup.
    let export_reg = registry_for(plan.task.as_deref()).map_err(anyhow::Error::msg)?;
    let loaded = arbor::run::load_plan(plan, reg, &args.world).map_err(|e| {
        print_errors(&e);
        anyhow::Error::from(Reported)
    })?;
    match &loaded {
        Loaded::Clock(plan, r) => run_clock(args, file, plan, &export_reg, r),
        Loaded::Arm(setup) => run_scene(args, file, &export_reg, setup),
        Loaded::Hockey(setup) => run_scene(args, file, &export_reg, setup),
    }
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                // tract warns of every opset above 18, which PyTorch exports by default and tract runs.
                .unwrap_or_else(|_| "warn,tract_onnx=error".into()),
        )
        .with_writer(std::io::stderr)
        .init();
    let cli = Cli::parse();
    let result = match &cli.command {
        Some(Command::Validate { files, json }) => validate(files, *json),
        Some(Command::Show {
            file,
            dot: as_dot,
            output: out,
        }) => plan(file)
            .and_then(|(p, _)| output(out.as_deref(), &if *as_dot { dot(&p) } else { show(&p) }))
            .map(|_| true),
        Some(Command::Nodes { json, task }) => nodes(*json, task).map(|_| true),
        Some(Command::Replay { log }) => replay(log),
        Some(Command::Diff { a, b }) => diff(a, b),
        Some(Command::Export {
            file,
            to: ExportFormat::Btcpp,
            output: out,
        }) => plan(file)
            .and_then(|(p, reg)| {
                output(
                    out.as_deref(),
                    &with_reg!(&reg, r => btcpp_xml(&p, r, XmlFlavor::Export)),
                )
            })
            .map(|_| true),
        None => run(&cli.run),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            if e.downcast_ref::<Reported>().is_none() {
                eprintln!("error: {e:#}");
            }
            ExitCode::from(2)
        }
    }
}
