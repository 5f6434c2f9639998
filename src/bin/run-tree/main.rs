//! `run-tree`: load behaviour trees from YAML, check, show and export them, and run them in
//! their world (an arm scene, the air-hockey table, or the engine's clock alone). Arguments
//! become a run plan and one library call (`arbor::run::execute`); no control logic lives here.
//!
//! Exit codes: 0 success, 1 the task failed (or an episode gave no result), 2 usage or input
//! error, 130 stopped by Ctrl-C or SIGTERM (the partial report is still written).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context as _, Result};
use clap::Parser;

mod args;
use args::{Cli, Command, ExportFormat, RunArgs};

use arbor::bt::export::{XmlFlavor, dot, manifest_json, manifest_text, show};
use arbor::bt::{LoadErrors, Plan};
use arbor::io::write_atomic;
use arbor::run::{Kind, kind_for, plan_tree};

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

fn plan(file: &Path) -> Result<(Plan, &'static dyn Kind)> {
    plan_tree(file).map_err(|e| {
        print_errors(&e);
        Reported.into()
    })
}

fn validate(files: &[PathBuf], json: bool) -> Result<bool> {
    let mut report = Vec::new();
    for f in files {
        let result = arbor::run::validate(f);
        match &result {
            Ok(0) if !json => out!("ok: {} (scene)", f.display()),
            Ok(n) if !json => out!("ok: {} ({n} nodes)", f.display()),
            Err(e) if !json => print_errors(e),
            _ => {}
        }
        let errors = result
            .as_ref()
            .err()
            .map(arbor::run::load_errors_json)
            .unwrap_or_default();
        report.push(serde_json::json!({"file": f.display().to_string(), "ok": result.is_ok(), "errors": errors}));
    }
    if json {
        out!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({"files": report}))?
        );
    }
    if report.iter().all(|r| r["ok"] == true) {
        Ok(true)
    } else {
        Err(Reported.into())
    }
}

fn nodes(json: bool, task: &str) -> Result<()> {
    let kinds = kind_for(Some(task)).map_err(anyhow::Error::msg)?.manifest();
    if json {
        out!("{}", serde_json::to_string_pretty(&manifest_json(&kinds))?);
    } else {
        emit(format_args!("{}", manifest_text(&kinds)), false);
    }
    Ok(())
}

fn print_divergence(d: &Option<arbor::record::Divergence>, a: &Path, b: &Path) -> bool {
    match d {
        None => out!("identical: {} and {}", a.display(), b.display()),
        Some(d) => out!(
            "part ways at tick {} (t = {:.3} s): {}   [a = {}, b = {}]",
            d.tick,
            d.t_s,
            d.what,
            a.display(),
            b.display()
        ),
    }
    d.is_none()
}

/// `run-tree diff A B`.
fn diff(a: &Path, b: &Path) -> Result<bool> {
    let (la, lb, d) = arbor::run::diff(a, b)?;
    if la.header != lb.header {
        out!("note: different runs: a {:?}, b {:?}", la.header, lb.header);
    }
    Ok(print_divergence(&d, a, b))
}

/// `run-tree replay LOG`: the same run again, its log compared with the recorded one.
fn replay(log: &Path) -> Result<bool> {
    let (recorded, replayed, d) = arbor::run::replay(log)?;
    let h = &recorded.header;
    out!(
        "replayed {} (tree {}, seed {}, episode {}, {} ticks)",
        log.display(),
        h.tree,
        h.seed,
        h.episode,
        replayed.ticks.len()
    );
    Ok(print_divergence(&d, log, Path::new("replay")))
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

/// Writes a report as a run does: its table on stdout (unless `--json -`), its JSON.
fn print_report(report: &arbor::run::Report, json: Option<&Path>) -> Result<()> {
    if json != Some(Path::new("-")) {
        emit(format_args!("{}", report.text), false);
    }
    if let Some(p) = json {
        let pretty = serde_json::to_string_pretty(&report.json)?;
        output(Some(p), &format!("{pretty}\n"))?;
    }
    Ok(())
}

/// `run-tree TREE --ros2 SCENE`: the tree controls a robot over ROS 2.
fn run_ros2(args: &RunArgs, file: &Path, scene: &Path) -> Result<bool> {
    let (first, count) = match args.episode {
        Some(i) => (i, 1),
        None => (0, args.episodes),
    };
    let bar = progress_bar(count);
    let ok = std::sync::atomic::AtomicUsize::new(0);
    let report = arbor::run::ros2::run_over_ros2(
        file,
        scene,
        &args.world,
        (first, count, args.seed),
        args.stop_robot,
        &|s| tick_bar(&bar, &ok, s),
    );
    bar.finish_and_clear();
    let ran = match report {
        Ok(r) => r,
        Err(arbor::run::ros2::Ros2Failure::Load(e)) => {
            print_errors(&e);
            return Err(Reported.into());
        }
        Err(e) => return Err(e.into()),
    };
    let report = ran.report;
    print_report(&report, args.json.as_deref())?;
    if let Some(path) = &args.tick_log {
        let Some(log) = &ran.tick_log else {
            anyhow::bail!("--tick-log {}: no episode finished", path.display());
        };
        output(Some(path), log)?;
    }
    Ok(report.all_succeeded)
}

/// `run-tree serve SCENE --ros2`.
fn serve(scene: &Path, episodes: Option<usize>, idle_s: f64, world: &[String]) -> Result<bool> {
    if !(idle_s.is_finite() && idle_s > 0.0) {
        anyhow::bail!("--idle-s {idle_s}: expected a time above 0 s");
    }
    let idle = std::time::Duration::from_secs_f64(idle_s);
    match arbor::run::ros2::serve(scene, world, episodes, idle) {
        Ok(s) => {
            let ok = s.verdicts.iter().filter(|v| v.success).count();
            eprintln!(
                "served {} episodes ({ok} succeeded), {} left unjudged, {} refused",
                s.verdicts.len(),
                s.abandoned,
                s.refused.len()
            );
            Ok(true)
        }
        Err(arbor::run::ros2::ServeError::Load(e)) => {
            print_errors(&e);
            Err(Reported.into())
        }
        Err(e) => Err(e.into()),
    }
}

/// Arguments → a run plan → one library call → the report → an exit code.
fn run(args: &RunArgs) -> Result<bool> {
    let file = args.tree.as_deref().expect("clap requires a tree");
    if let Some(scene) = &args.ros2 {
        return run_ros2(args, file, scene);
    }
    let mut run = args.run_plan(file)?;
    let (plan, reg) = plan(file)?;
    let loaded = arbor::run::load_plan(plan, reg, &args.world).map_err(|e| {
        print_errors(&e);
        anyhow::Error::from(Reported)
    })?;
    if let Some(x) = &args.expert {
        run = args::with_expert(run, args, std::sync::Arc::new(self::plan(x)?.0));
    }
    run.stop = Some(stop_on_signal());
    let bar = progress_bar(run.episodes.len());
    let ok = std::sync::atomic::AtomicUsize::new(0);
    let outcome = arbor::run::execute(&loaded, &run, &|s| tick_bar(&bar, &ok, s))?;
    bar.finish_and_clear();
    // `--json -` makes stdout the JSON's alone.
    if args.json.as_deref() != Some(Path::new("-")) {
        for n in &outcome.notes {
            out!("{n}");
        }
        emit(format_args!("{}", outcome.report.text), false);
    }
    if let Some(p) = &args.json {
        let pretty = serde_json::to_string_pretty(&outcome.report.json)?;
        output(Some(p), &format!("{pretty}\n"))?;
    }
    if outcome.report.json["partial"] == true {
        return Err(Stopped.into());
    }
    Ok(outcome.report.all_succeeded)
}

/// `run-tree merge`: the shards' reports joined into the whole run's.
fn merge(reports: &[PathBuf], out: Option<&Path>) -> Result<bool> {
    let mut all = Vec::with_capacity(reports.len());
    for p in reports {
        let text = arbor::io::read_text_limited(p, 256 << 20)
            .with_context(|| format!("cannot read {}", p.display()))?;
        let v: serde_json::Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a run-tree --json report", p.display()))?;
        all.push(v);
    }
    let report = arbor::run::merge(&all).map_err(|e| anyhow::anyhow!("merge: {e}"))?;
    if out != Some(Path::new("-")) {
        emit(format_args!("{}", report.text), false);
    }
    if let Some(p) = out {
        let pretty = serde_json::to_string_pretty(&report.json)?;
        output(Some(p), &format!("{pretty}\n"))?;
    }
    Ok(report.all_succeeded)
}

/// A run stopped by a signal (exit 130), its partial report written.
#[derive(Debug)]
struct Stopped;
impl std::fmt::Display for Stopped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("stopped by a signal; the report covers the episodes that finished")
    }
}
impl std::error::Error for Stopped {}

/// A flag the first Ctrl-C or SIGTERM sets (the run winds down and reports); a second one
/// ends the program at once.
fn stop_on_signal() -> std::sync::Arc<std::sync::atomic::AtomicBool> {
    use std::sync::atomic::{AtomicBool, Ordering};
    let stop = std::sync::Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let installed = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!("stopping: finishing the report of the episodes done so far (again to quit now)");
    });
    if let Err(e) = installed {
        tracing::warn!("no Ctrl-C handling: {e}");
    }
    stop
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                // tract warns of every opset above 18, which PyTorch exports by default and tract runs.
                // The live servers say where they listen. RustDDS logs its own teardown as
                // errors (readers and writers removed after the participant) and ros2-client
                // warns of an unset ROS_DISTRO, which a ROS-less machine has.
                .unwrap_or_else(|_| {
                    "warn,tract_onnx=error,arbor::live=info,rustdds=off,ros2_client=error".into()
                }),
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
        Some(Command::Merge { reports, output }) => merge(reports, output.as_deref()),
        Some(Command::Serve {
            scene,
            ros2: _,
            episodes,
            idle_s,
            world,
        }) => serve(scene, *episodes, *idle_s, world),
        Some(Command::Export {
            file,
            to: ExportFormat::Btcpp,
            output: out,
        }) => plan(file)
            .and_then(|(p, kind)| output(out.as_deref(), &kind.btcpp_xml(&p, XmlFlavor::Export)))
            .map(|_| true),
        None => run(&cli.run),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) if e.downcast_ref::<Stopped>().is_some() => {
            eprintln!("{e}");
            ExitCode::from(130)
        }
        Err(e) => {
            if e.downcast_ref::<Reported>().is_none() {
                eprintln!("error: {e:#}");
            }
            ExitCode::from(2)
        }
    }
}
