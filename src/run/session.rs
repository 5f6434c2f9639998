//! A whole run as `run-tree` makes it, callable from anywhere: a [`RunPlan`] over a loaded tree
//! → the episodes in parallel, keeping what the sinks ask of each → the sinks' reruns of chosen
//! episodes (each alone, bit for bit) → their outputs → the report. Trees without a world run
//! on the engine's clock.

use std::sync::Arc;

use super::sink::RunScene;
use super::{Batch, EpisodeOf, Episodes, Keep, Loaded, Report, RunPlan, Setup, Watchers, isolated};
use crate::bt::export::{XmlFlavor, btcpp_xml};
use crate::bt::{Context, ManualClock, Plan, Registry, Status};
use crate::task::Scene;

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

impl RunError {
    /// An output or episode's failure, as its error says it.
    pub(super) fn failed(e: impl std::fmt::Display) -> RunError {
        RunError::Failed(e.to_string())
    }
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
    let o = &run.outputs;
    if o.dataset.is_some() || run.watch.groot.is_some() || run.watch.live.is_some() {
        return Err(RunError::Input(format!(
            "{}: --record, --expert, --groot and --live need a scene to run in; the tree has no `task:`",
            run.tree.display()
        )));
    }
    let mut tree = plan.build(registry).map_err(RunError::failed)?;
    if o.tick_log.any() {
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
        super::sink::write_tick_logs(&o.tick_log, run, plan, registry, &rec, &[], 0)?;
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

/// Seeded episodes of a scene (or one alone) in parallel; then the sinks' reruns of chosen
/// episodes (same seed, same episode, bit for bit) and their outputs (dataset, tick logs, plot,
/// recordings), and the report.
pub fn run_scene<S: RunScene>(
    setup: &Setup<S>,
    run: &RunPlan,
    progress: &(dyn Fn(bool) + Sync),
) -> Result<RunOutcome, RunError> {
    let plan = &setup.plan;
    check_run(plan)?;
    let sinks = super::sink::sinks::<S>(plan, &run.outputs)?;
    let watch = watchers(setup, run)?;
    // One episode at a time is what a person can watch.
    let watched = watch.groot.is_some() || watch.live.is_some();
    let threads = if watched { 1 } else { run.threads.max(1) };
    let t0 = std::time::Instant::now();
    let base = Keep {
        watch,
        stop: run.stop.clone(),
        ..Keep::default()
    };
    let all = super::sink::keep_all(&sinks, base);
    let (requested, batch) = run_batch(setup, run, &all, threads, progress);
    let wall_s = t0.elapsed().as_secs_f64();
    let Batch {
        done: mut episodes,
        errors,
        partial,
    } = batch;
    let report = |episodes: &[EpisodeOf<S>]| {
        let summary = super::report::Summary {
            requested,
            errors: &errors,
            partial,
        };
        let r = super::report(
            &run.tree, run.seed, plan, episodes, &summary, threads, wall_s,
        );
        match run.episodes {
            Episodes::Shard(s) => {
                let mut json = r.json;
                let range = s.range();
                json["shard"] = serde_json::json!({"index": s.index(), "of": s.of(),
                    "first": range.start, "end": range.end, "episodes_total": s.total()});
                super::from_json(json)
            }
            _ => r,
        }
    };
    if partial {
        // Stopped: report what finished; write nothing that would stand for the whole run.
        let note = format!(
            "interrupted: {} of {requested} episodes finished; no dataset, plot or recording written",
            episodes.len()
        );
        return Ok(RunOutcome {
            report: report(&episodes),
            notes: vec![note],
        });
    }
    // The sinks' reruns: the same episodes again, so an error now is an output's (or the run
    // was stopped), and ends the run.
    let mut reruns = super::sink::Reruns::<S>::new();
    for (i, keep) in super::sink::reruns(&sinks, &episodes)? {
        let keep = Keep {
            stop: run.stop.clone(),
            ..keep
        };
        let e = isolated(|| setup.episode(i, keep, run.seed)).map_err(RunError::failed)?;
        reruns.insert(i, e);
    }
    let mut notes = Vec::new();
    for sink in &sinks {
        notes.extend(sink.write(setup, run, &mut episodes, &reruns)?);
    }
    Ok(RunOutcome {
        report: report(&episodes),
        notes,
    })
}

/// The run's episodes (all, a shard, or one) on `threads` threads, each keeping `all`: how many
/// were asked for, and the batch.
fn run_batch<S: RunScene>(
    setup: &Setup<S>,
    run: &RunPlan,
    all: &Keep,
    threads: usize,
    progress: &(dyn Fn(bool) + Sync),
) -> (usize, Batch<EpisodeOf<S>>) {
    match run.episodes {
        Episodes::One(i) => {
            let r = isolated(|| setup.episode(i, all.clone(), run.seed));
            progress(r.as_ref().is_ok_and(|e| e.success));
            (1, Batch::sorted(vec![(i, r)], 1))
        }
        Episodes::Run(_) | Episodes::Shard(_) => {
            let range = match run.episodes {
                Episodes::Shard(s) => s.range(),
                _ => 0..run.episodes.len(),
            };
            let start = range.start;
            let mut batch = super::in_parallel(
                range.len(),
                threads,
                &|j| setup.episode(start + j, all.clone(), run.seed),
                &|e| progress(e.is_some_and(|e| e.success)),
                run.stop.as_deref(),
            );
            for (i, _) in &mut batch.errors {
                *i += start;
            }
            (range.len(), batch)
        }
    }
}

/// The tree's learned leaves can run here.
fn check_run(plan: &Plan) -> Result<(), RunError> {
    if let Some(n) = plan
        .agent_slots()
        .map(|i| &plan.nodes[i])
        .find(|n| n.literal_str("model").is_none_or(str::is_empty))
    {
        return Err(RunError::Input(format!(
            "{}: the `{}` {} {} has no agent here: it is filled from Python (arbor.make_env); give it `model:` to run an exported policy in its place",
            n.location,
            n.kind,
            if n.kind == crate::skills::choose::CHOOSE {
                "node"
            } else {
                "leaf"
            },
            n.path
        )));
    }
    Ok(())
}

/// The live viewers asked for (Groot2, Foxglove), started.
fn watchers<S: Scene + Context>(setup: &Setup<S>, run: &RunPlan) -> Result<Watchers, RunError> {
    let plan = &setup.plan;
    let groot = match run.watch.groot {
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
    let live = match run.watch.live {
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
    Ok(Watchers {
        realtime: run.watch.realtime || live.is_some(),
        groot,
        live,
    })
}
