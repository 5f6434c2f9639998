//! A whole run as `run-tree` makes it, callable from anywhere: a [`RunPlan`] (what to run and
//! what to keep) over a loaded tree → the episodes in parallel, the demonstration dataset, the
//! tick logs, the plot and the recordings of chosen episodes (each rerun alone, bit for bit),
//! and the report. Trees without a world run on the engine's clock.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::plot::PlotScene;
use super::{Batch, Episode, Keep, Loaded, Report, Setup, isolated};
use crate::bt::export::{XmlFlavor, btcpp_xml};
use crate::bt::{Context, ManualClock, Plan, Registry, Status};
use crate::io::write_atomic;
use crate::learn::PolicyScene;
use crate::task::Scene;

/// Dataset format for recorded demonstrations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DatasetFormat {
    /// A LeRobot v3.0 dataset folder.
    #[default]
    Lerobot,
    /// One `.npz` of the same columns.
    Npz,
}

/// What to run and what to keep.
#[derive(Clone, Debug, Default)]
pub struct RunPlan {
    /// The tree file, as named (for reports and tick-log headers).
    pub tree: PathBuf,
    /// The run's seed.
    pub seed: u64,
    /// Episodes `0..episodes`, unless `episode` picks one.
    pub episodes: usize,
    /// Only shard `K` of `N` (0-based) of those episodes: a contiguous block, each episode with
    /// the seed it has in the whole run; `run::merge` joins the shards' reports.
    pub shard: Option<(usize, usize)>,
    /// Only this episode of the run.
    pub episode: Option<usize>,
    /// Threads for parallel episodes.
    pub threads: usize,
    /// The `--world` overrides (recorded in tick-log headers).
    pub world: Vec<String>,
    /// Ticks after which an engine-only tree is stopped.
    pub max_ticks: u64,
    /// Write the first episode's status changes as JSON lines here.
    pub tick_log: Option<PathBuf>,
    /// … and as a Groot2 `.btlog` here.
    pub btlog: Option<PathBuf>,
    /// Plot the first episode into this folder.
    pub plot: Option<PathBuf>,
    /// MCAP recordings into this folder.
    pub mcap: Option<PathBuf>,
    /// Rerun recordings into this folder.
    pub rrd: Option<PathBuf>,
    /// HTML replays into this folder.
    pub html: Option<PathBuf>,
    /// Serve Groot2's live monitoring on this port (0: any free one) while episodes run, one
    /// at a time.
    pub groot: Option<u16>,
    /// Stream each episode to Foxglove on this port (0: any free one), at wall-clock speed.
    pub live: Option<u16>,
    /// Run each episode at wall-clock speed.
    pub realtime: bool,
    /// Episodes to record (default: the first).
    pub mcap_episodes: Vec<usize>,
    /// Record the failed episodes.
    pub mcap_failed: bool,
    /// Record a demonstration dataset here.
    pub record: Option<PathBuf>,
    /// Its format.
    pub format: DatasetFormat,
    /// Keep failed episodes in the dataset too.
    pub record_all: bool,
    /// Features the dataset records beside the scene's own and those the tree's learned
    /// leaves observe (`--record-feature`: `puck_at_x-0.3`).
    pub record_features: Vec<String>,
    /// DAgger: the tree whose actions label the frames.
    pub expert: Option<Arc<Plan>>,
    /// DAgger's β.
    pub expert_mix: f64,
    /// Set from outside (Ctrl-C, SIGTERM) to stop the run: no episode starts, the running ones
    /// end unfinished, and the report covers those that finished, marked partial.
    pub stop: Option<Arc<std::sync::atomic::AtomicBool>>,
}

/// Why a run stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The plan asks for something the tree cannot give (exit 2).
    #[error("{0}")]
    Input(String),
    /// An episode could not run, or an output could not be written.
    #[error("{0}")]
    Failed(String),
}

/// What a run produced.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// The report.
    pub report: Report,
    /// One line per file written (dataset, plot, recordings), for the user.
    pub notes: Vec<String>,
}

fn failed(e: impl std::fmt::Display) -> RunError {
    RunError::Failed(e.to_string())
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), RunError> {
    write_atomic(path, bytes).map_err(|e| failed(format!("cannot write {}: {e}", path.display())))
}

/// Leaves labelled by their last three path segments: `pick/sequence[1]/descend`.
pub fn leaf_labels(plan: &Plan) -> Vec<String> {
    plan.nodes
        .iter()
        .map(|n| {
            let mut parts: Vec<&str> = n.path.rsplit('/').take(3).collect();
            parts.reverse();
            parts.join("/")
        })
        .collect()
}

fn write_tick_logs<C>(
    run: &RunPlan,
    plan: &Plan,
    registry: &Registry<C>,
    rec: &crate::bt::TickRecorder,
    hashes: &[crate::record::TickHashes],
    episode: usize,
) -> Result<(), RunError> {
    let paths: Vec<String> = plan.nodes.iter().map(|n| n.path.clone()).collect();
    if let Some(p) = &run.tick_log {
        let header = crate::record::TickLogHeader {
            arbor_tick_log: crate::record::TICK_LOG_VERSION,
            tree: run.tree.display().to_string(),
            seed: run.seed,
            episode,
            world: run.world.clone(),
        };
        let text = crate::record::tick_log_jsonl(&header, &rec.transitions, hashes, &paths);
        write(p, text.as_bytes())?;
    }
    if let Some(p) = &run.btlog {
        let xml = btcpp_xml(plan, registry, XmlFlavor::LogHeader);
        let start = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_micros() as i64);
        write(p, &rec.to_btlog(&xml, start))?;
    }
    Ok(())
}

/// Runs a loaded tree as `run` asks; `progress` is told each finished episode's success.
pub fn execute(
    loaded: &Loaded,
    run: &RunPlan,
    progress: &(dyn Fn(bool) + Sync),
) -> Result<RunOutcome, RunError> {
    loaded.execute(run, progress)
}

/// An engine-only tree on a clock advancing one control period a tick.
pub(super) fn run_clock(
    plan: &Plan,
    registry: &Registry<ManualClock>,
    run: &RunPlan,
) -> Result<RunOutcome, RunError> {
    if run.record.is_some() || run.expert.is_some() || run.groot.is_some() || run.live.is_some() {
        return Err(RunError::Input(format!(
            "{}: --record, --expert, --groot and --live need a scene to run in; the tree has no `task:`",
            run.tree.display()
        )));
    }
    let mut tree = plan.build(registry).map_err(failed)?;
    if run.tick_log.is_some() || run.btlog.is_some() {
        tree.record_ticks();
    }
    let dt = 1.0 / plan.rate_hz;
    let mut clock = ManualClock::default();
    let mut status = Status::Running;
    while status == Status::Running && tree.ticks() < run.max_ticks {
        status = tree.tick(&mut clock);
        clock.advance(dt);
    }
    if status == Status::Running {
        tree.halt(&mut clock);
    }
    if let Some(rec) = tree.take_recorder() {
        write_tick_logs(run, plan, registry, &rec, &[], 0)?;
    }
    let outcome = if status == Status::Running {
        "running (max ticks reached)".to_owned()
    } else {
        status.to_string()
    };
    let json = serde_json::json!({"tree": run.tree.display().to_string(), "status": outcome, "ticks": tree.ticks(), "sim_s": clock.t_s});
    let text = format!(
        "{}: {outcome} after {} ticks ({:.3} s of context time)\n",
        run.tree.display(),
        tree.ticks(),
        clock.t_s
    );
    Ok(RunOutcome {
        report: Report {
            text,
            json,
            all_succeeded: status == Status::Success,
        },
        notes: Vec::new(),
    })
}

/// Seeded episodes of a scene (or one alone) in parallel; then the first one again keeping
/// its trace and tick log when a plot or tick log is asked for (same seed, same episode, bit
/// for bit), the dataset, the recordings of the chosen episodes, and the report.
pub fn run_scene<S>(
    setup: &Setup<S>,
    run: &RunPlan,
    progress: &(dyn Fn(bool) + Sync),
) -> Result<RunOutcome, RunError>
where
    S: Scene + Context + PolicyScene + PlotScene,
    S::Trace: Send,
{
    let plan = &setup.plan;
    check_run(plan, run)?;
    let features: Arc<[String]> = run_features::<S>(plan, run)?.into();
    // Reruns of chosen episodes (plot, tick log, recordings): the same episode again, so an
    // error now is an output's (or the run was stopped), and ends the run.
    let episode = |i: usize, keep: Keep| {
        let keep = Keep {
            stop: run.stop.clone(),
            ..keep
        };
        isolated(|| setup.episode(i, keep, run.seed)).map_err(failed)
    };
    let (groot, live) = watchers(setup, run)?;
    // One episode at a time is what a person can watch.
    let watched = groot.is_some() || live.is_some();
    let threads = if watched { 1 } else { run.threads.max(1) };
    let t0 = std::time::Instant::now();
    let keep_ticks = run.tick_log.is_some() || run.btlog.is_some();
    let main_keep = Keep {
        groot,
        realtime: run.realtime || live.is_some(),
        live,
        frames: run.record.is_some(),
        features: features.clone(),
        expert: run.expert.clone(),
        expert_mix: run.expert_mix,
        stop: run.stop.clone(),
        ..Keep::default()
    };
    let range = match run.shard {
        Some((k, n)) => super::shard_range(k, n, run.episodes),
        None => 0..run.episodes,
    };
    let (requested, batch) = match run.episode {
        Some(i) => {
            let r = isolated(|| setup.episode(i, main_keep.clone(), run.seed));
            progress(r.as_ref().is_ok_and(|e| e.success));
            (1, Batch::sorted(vec![(i, r)], 1))
        }
        None => {
            let start = range.start;
            let mut batch = super::in_parallel(
                range.len(),
                threads,
                &|j| setup.episode(start + j, main_keep.clone(), run.seed),
                &|e| progress(e.is_some_and(|e| e.success)),
                run.stop.as_deref(),
            );
            for (i, _) in &mut batch.errors {
                *i += start;
            }
            (range.len(), batch)
        }
    };
    let wall_s = t0.elapsed().as_secs_f64();
    let mut notes = Vec::new();
    let Batch {
        done: mut episodes,
        errors,
        partial,
    } = batch;
    let report = |episodes: &[Episode<S::Trace>]| {
        let summary = super::report::Summary {
            requested,
            errors: &errors,
            partial,
        };
        let r = super::report(
            &run.tree, run.seed, plan, episodes, &summary, threads, wall_s,
        );
        match run.shard {
            Some((k, n)) if run.episode.is_none() => {
                let mut json = r.json;
                json["shard"] = serde_json::json!({"index": k, "of": n, "first": range.start,
                    "end": range.end, "episodes_total": run.episodes});
                super::from_json(json)
            }
            _ => r,
        }
    };
    if partial {
        // Stopped: report what finished; write nothing that would stand for the whole run.
        notes.push(format!(
            "interrupted: {} of {requested} episodes finished; no dataset, plot or recording written",
            episodes.len()
        ));
        return Ok(RunOutcome {
            report: report(&episodes),
            notes,
        });
    }
    if let Some(dir) = &run.record {
        notes.push(write_dataset(setup, run, dir, &features, &mut episodes)?);
    }
    let first = episodes.first().map_or(0, |e| e.index);
    if (keep_ticks || run.plot.is_some()) && !episodes.is_empty() {
        let keep = Keep {
            trace: run.plot.is_some(),
            ticks: keep_ticks,
            ..Keep::default()
        };
        let e = episode(first, keep)?;
        if let Some(rec) = &e.tick_log {
            write_tick_logs(run, plan, &setup.registry, rec, &e.tick_hashes, e.index)?;
        }
        if let Some(dir) = &run.plot {
            let path = S::plot(&e, &setup.config, &leaf_labels(plan), dir)
                .map_err(|err| failed(format!("cannot plot into {}: {err}", dir.display())))?;
            notes.push(format!("plot: {}", path.display()));
        }
    }
    if run.mcap.is_some() || run.rrd.is_some() || run.html.is_some() {
        notes.extend(record_chosen(run, &episodes, first, &episode)?);
    }
    Ok(RunOutcome {
        report: report(&episodes),
        notes,
    })
}

/// The plan's flags that only make sense together.
fn check_run(plan: &Plan, run: &RunPlan) -> Result<(), RunError> {
    if let Some(n) = plan
        .agent_slots()
        .map(|i| &plan.nodes[i])
        .find(|n| n.literal_str("model").is_none_or(str::is_empty))
    {
        return Err(RunError::Input(format!(
            "{}: the `agent` leaf {} has no agent here: it is filled from Python (arbor.make_env); give it `model:` to run an exported policy in its place",
            n.location, n.path
        )));
    }
    if let Some(x) = &run.expert
        && x.task != plan.task
    {
        return Err(RunError::Input(format!(
            "--expert {}: its task {:?} is not the run's {:?}",
            x.file.display(),
            x.task,
            plan.task
        )));
    }
    if run.expert.is_some() && run.record.is_none() {
        return Err(RunError::Input(
            "--expert labels a dataset: give --record DIR too".into(),
        ));
    }
    if run.expert_mix > 0.0 && run.expert.is_none() {
        return Err(RunError::Input(
            "--expert-mix mixes in the expert's command: give --expert TREE too".into(),
        ));
    }
    if !run.record_features.is_empty() && run.record.is_none() {
        return Err(RunError::Input(
            "--record-feature adds to a dataset: give --record DIR too".into(),
        ));
    }
    Ok(())
}

/// The features a dataset records: those the tree's learned leaves observe and those asked for.
fn run_features<S: PolicyScene>(plan: &Plan, run: &RunPlan) -> Result<Vec<String>, RunError> {
    let mut features = crate::skills::observed_features(plan);
    for name in &run.record_features {
        S::feature(name).map_err(|e| RunError::Input(format!("--record-feature {name}: {e}")))?;
        if !features.contains(name) {
            features.push(name.clone());
        }
    }
    Ok(features)
}

type Watchers = (
    Option<Arc<crate::live::GrootServer>>,
    Option<Arc<crate::live::FoxgloveLive>>,
);

/// The live viewers asked for (Groot2, Foxglove), started.
fn watchers<S: Scene + Context>(setup: &Setup<S>, run: &RunPlan) -> Result<Watchers, RunError> {
    let plan = &setup.plan;
    let groot = match run.groot {
        Some(port) => {
            let xml = btcpp_xml(plan, &setup.registry, XmlFlavor::LogHeader);
            let server = crate::live::GrootServer::start(port, xml, plan.nodes.len())
                .map_err(|e| RunError::Input(format!("--groot: {e}")))?;
            tracing::info!(
                target: "arbor::live",
                "Groot2: {} on port {}",
                run.tree.display(),
                server.port()
            );
            Some(Arc::new(server))
        }
        None => None,
    };
    let live = match run.live {
        Some(port) => {
            let name = format!("arbor: {}", run.tree.display());
            let server = crate::live::FoxgloveLive::start(port, &name)
                .map_err(|e| RunError::Input(format!("--live: {e}")))?;
            tracing::info!(
                target: "arbor::live",
                "Foxglove: {} on ws://0.0.0.0:{}",
                run.tree.display(),
                server.port()
            );
            Some(Arc::new(server))
        }
        None => None,
    };
    Ok((groot, live))
}

/// Writes the run's dataset into `dir` (the successful episodes, or all with `record_all`);
/// the note says what was written.
fn write_dataset<S: Scene + Context + PolicyScene>(
    setup: &Setup<S>,
    run: &RunPlan,
    dir: &std::path::Path,
    features: &[String],
    episodes: &mut [Episode<S::Trace>],
) -> Result<String, RunError> {
    let env = setup.scene(0, run.seed).map_err(failed)?;
    let spec = crate::learn::dataset_spec(
        &env,
        features,
        1.0 / env.control_period_s(),
        &setup.model.name,
    )
    .map_err(failed)?;
    let kept: Vec<_> = episodes
        .iter_mut()
        .filter(|e| e.success || run.record_all)
        .filter_map(|e| e.frames.take())
        .collect();
    let frames: usize = kept.iter().map(|e| e.len()).sum();
    match run.format {
        DatasetFormat::Lerobot => crate::record::dataset::write_lerobot(dir, &spec, &kept),
        DatasetFormat::Npz => crate::record::dataset::write_npz(dir, &spec, &kept),
    }
    .map_err(|e| failed(format!("cannot write the dataset {}: {e}", dir.display())))?;
    Ok(format!(
        "dataset: {} ({} episodes, {frames} frames)",
        dir.display(),
        kept.len()
    ))
}

/// Runs the chosen episodes again (those asked for, the failed ones, or the first) writing
/// their MCAP, rrd and HTML recordings; the notes name the files.
fn record_chosen<T>(
    run: &RunPlan,
    episodes: &[Episode<T>],
    first: usize,
    episode: &dyn Fn(usize, Keep) -> Result<Episode<T>, RunError>,
) -> Result<Vec<String>, RunError> {
    let mut notes = Vec::new();
    // Episodes are deterministic: each chosen one runs again, recording.
    let mut chosen: Vec<usize> = run.mcap_episodes.clone();
    if run.mcap_failed {
        chosen.extend(episodes.iter().filter(|e| !e.success).map(|e| e.index));
    }
    if chosen.is_empty() && !run.mcap_failed && !episodes.is_empty() {
        chosen.push(first);
    }
    chosen.sort_unstable();
    chosen.dedup();
    for dir in [&run.mcap, &run.rrd, &run.html].into_iter().flatten() {
        std::fs::create_dir_all(dir)
            .map_err(|e| failed(format!("cannot create {}: {e}", dir.display())))?;
    }
    for i in chosen {
        let keep = Keep {
            mcap: run
                .mcap
                .as_ref()
                .map(|d| d.join(format!("episode_{i}.mcap"))),
            rrd: run.rrd.as_ref().map(|d| d.join(format!("episode_{i}.rrd"))),
            html: run
                .html
                .as_ref()
                .map(|d| d.join(format!("episode_{i}.html"))),
            ..Keep::default()
        };
        let e = episode(i, keep)?;
        notes.extend(
            e.recordings
                .iter()
                .map(|p| format!("recording: {}", p.display())),
        );
    }
    Ok(notes)
}
