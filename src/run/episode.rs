//! One episode of any scene: a fresh scene and tree from a seed, ticked at the control rate,
//! then judged by the scene's referee; and what is kept of it beside its outcome ([`Keep`]:
//! the plot trace, the tick log, recordings, dataset frames labelled by the tree or a DAgger
//! expert, live viewers).

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use super::EpisodeError;
use super::label::{Labeller, deepest_running};
use super::plan::Dagger;
use crate::bt::{Context, Tree};
use crate::bt::{NodeClass, OutcomeCounter, Plan, Registry, Status, TickRecorder};
use crate::learn::PolicyScene;
use crate::record::dataset::EpisodeFrames;
use crate::record::{EpisodeRecorder, TickHashes};
use crate::robot::Model;
use crate::task::{Scene, SceneView, Trace};

/// What to keep of an episode beyond its outcome.
#[derive(Clone, Debug, Default)]
pub struct Keep {
    /// The grip point, goal, finger and object trace for plots.
    pub trace: bool,
    /// Every status change of the tree, and each tick's observation and command hashes.
    pub ticks: bool,
    /// The files to record the episode into.
    pub recording: Recording,
    /// Record a dataset frame per tick: the scene's recorded features, the action and the leaf
    /// that acted.
    pub frames: Option<FrameKeep>,
    /// Who watches it while it runs.
    pub watch: Watchers,
    /// Once set (Ctrl-C, SIGTERM), the episode stops at its next control period with
    /// [`EpisodeError::Interrupted`] and writes nothing.
    pub stop: Option<Arc<AtomicBool>>,
}

impl Keep {
    /// Everything either keeps (`other`'s recordings where both name one).
    pub fn union(self, other: Keep) -> Keep {
        Keep {
            trace: self.trace || other.trace,
            ticks: self.ticks || other.ticks,
            recording: Recording {
                mcap: other.recording.mcap.or(self.recording.mcap),
                rrd: other.recording.rrd.or(self.recording.rrd),
                html: other.recording.html.or(self.recording.html),
            },
            frames: other.frames.or(self.frames),
            watch: Watchers {
                groot: other.watch.groot.or(self.watch.groot),
                live: other.watch.live.or(self.watch.live),
                realtime: self.watch.realtime || other.watch.realtime,
            },
            stop: other.stop.or(self.stop),
        }
    }
}

/// The files an episode is recorded into while it runs.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Recording {
    /// A 3-D MCAP recording.
    pub mcap: Option<PathBuf>,
    /// A Rerun `.rrd` recording (feature `rerun`).
    pub rrd: Option<PathBuf>,
    /// The episode's HTML replay.
    pub html: Option<PathBuf>,
}

/// What dataset frames hold beside the scene's own features, and who labels them.
#[derive(Clone, Debug, Default)]
pub struct FrameKeep {
    /// Features the frames hold beside the scene's own (`learn::recorded_features`).
    pub features: Arc<[String]>,
    /// Label frames with this tree instead (DAgger): it is ticked first on the same scene, its
    /// command is recorded, and the episode's own tree then commands the robot, save for the
    /// periods β hands to the expert (drawn from the episode's seed).
    pub expert: Option<Dagger>,
}

/// The live viewers of an episode.
#[derive(Clone, Debug, Default)]
pub struct Watchers {
    /// Serve the tree's statuses and blackboard to Groot2 while the episode runs.
    pub groot: Option<Arc<crate::live::GrootServer>>,
    /// Stream the episode to Foxglove while it runs.
    pub live: Option<Arc<crate::live::FoxgloveLive>>,
    /// Run at wall-clock speed: each control period takes its simulated time.
    pub realtime: bool,
}

/// How one episode ended; `T` is the scene's plot trace, `O` its kind's outcome.
#[derive(Clone, Debug)]
pub struct Episode<T = Trace, O = ()> {
    /// Index in the run.
    pub index: usize,
    /// The episode's own seed.
    pub seed: u64,
    /// The task's goal was met (for stacking: and still met 0.5 s later).
    pub success: bool,
    /// The tree's last status.
    pub status: Status,
    /// Control periods ticked.
    pub ticks: u64,
    /// Simulated time, s.
    pub sim_s: f64,
    /// Per leaf (pre-order index): successes, failures, halts.
    pub leaf_outcomes: Vec<(usize, [u32; 3])>,
    /// The goal's tests at the end, e.g. `on_top(cubeA, on: cubeB)=true holding(cubeA)=false`.
    pub goal_detail: String,
    /// Why the episode failed, naming the goal condition that was false.
    pub failed: Option<String>,
    /// Final pose (x, y, z) of every object, by name.
    pub final_positions: Vec<(String, [f64; 3])>,
    /// What the scene's kind tells of it beside success (air hockey: serves, violations).
    pub outcome: O,
    /// Trace, if kept.
    pub trace: Option<T>,
    /// Tick log, if kept.
    pub tick_log: Option<TickRecorder>,
    /// Per tick, the observation and command hashes, if the tick log was kept.
    pub tick_hashes: Vec<TickHashes>,
    /// The recordings written (MCAP, `.rrd`), if any were asked for.
    pub recordings: Vec<std::path::PathBuf>,
    /// Which leaf was running at each control period (pre-order index of the deepest running
    /// leaf), if the trace was kept.
    pub active_leaf: Vec<Option<usize>>,
    /// Dataset frames, if kept.
    pub frames: Option<EpisodeFrames>,
    /// Learned actions the guard refused.
    pub actions_refused: u64,
    /// The scene's named measurements (see `Scene::diagnostics`).
    pub diagnostics: Vec<(&'static str, f64)>,
}

/// The episode of scene `S`.
pub type EpisodeOf<S> = Episode<<S as Scene>::Trace, <S as Scene>::Outcome>;

/// Observes the tree for both statistics and, optionally, the full tick log.
struct Watch {
    counter: OutcomeCounter,
    /// Which nodes are leaves (pre-order), and the last leaf to fail: where a failed tree
    /// failed, since its parents reset its state.
    leaf: Vec<bool>,
    last_failed: Option<usize>,
    log: Option<TickRecorder>,
    groot: Option<crate::live::GrootObserver>,
    live: Option<crate::live::FoxgloveObserver>,
}

impl crate::bt::Observer for Watch {
    fn on_change(
        &mut self,
        tick: u64,
        t_s: f64,
        node: usize,
        path: &str,
        from: crate::bt::NodeState,
        to: crate::bt::NodeState,
    ) {
        self.counter.on_change(tick, t_s, node, path, from, to);
        if to == crate::bt::NodeState::Failure && self.leaf[node] {
            self.last_failed = Some(node);
        }
        if let Some(l) = self.log.as_mut() {
            l.on_change(tick, t_s, node, path, from, to);
        }
        if let Some(g) = self.groot.as_mut() {
            g.on_change(tick, t_s, node, path, from, to);
        }
        if let Some(l) = self.live.as_mut() {
            l.on_change(tick, t_s, node, path, from, to);
        }
    }
}

/// A tree being ticked in a scene, with what is kept of it.
struct Ticking<E: PolicyScene> {
    tree: Tree<E>,
    leaves: Vec<usize>,
    active: Vec<Option<usize>>,
    keep: Keep,
    hashes: Vec<TickHashes>,
    recorder: Option<EpisodeRecorder>,
    paths: Vec<String>,
    dataset: Option<Labeller<E>>,
}

impl<E: Context + SceneView + PolicyScene + 'static> Ticking<E> {
    fn new(
        plan: &Plan,
        registry: &Registry<E>,
        keep: Keep,
        env: &E,
        seed: u64,
    ) -> Result<Self, EpisodeError> {
        let failed = |e: &dyn std::fmt::Display| EpisodeError::Failed(e.to_string());
        let mut tree = plan.build(registry).map_err(|e| failed(&e))?;
        let dataset = match &keep.frames {
            Some(fk) => Some(
                Labeller::new(plan, registry, &fk.features, fk.expert.as_ref(), env, seed)
                    .map_err(|e| failed(&e))?,
            ),
            None => None,
        };
        let n = tree.len();
        let title = format!("{}, episode seed {seed}", plan.file.display());
        let recorder = EpisodeRecorder::create(
            keep.recording.mcap.as_deref(),
            keep.recording.rrd.as_deref(),
            keep.recording.html.as_deref(),
            &title,
            env,
        )
        .map_err(|e| EpisodeError::Record(Arc::new(e)))?;
        // `always_failure` is how a tree gives up; the leaf that failed before it is why.
        let leaf = (plan.nodes.iter())
            .map(|p| {
                matches!(p.class, NodeClass::Action | NodeClass::Condition)
                    && p.kind != "always_failure"
            })
            .collect();
        tree.set_observer(Box::new(Watch {
            counter: OutcomeCounter::new(n),
            leaf,
            last_failed: None,
            log: (keep.ticks || recorder.is_some()).then(TickRecorder::default),
            groot: keep.watch.groot.as_ref().map(|g| g.observer()),
            live: keep.watch.live.as_ref().map(|l| {
                l.begin(env);
                l.observer()
            }),
        }));
        let leaves = (0..n)
            .filter(|&i| {
                matches!(
                    plan.nodes[i].class,
                    NodeClass::Action | NodeClass::Condition
                )
            })
            .collect();
        let paths = plan.nodes.iter().map(|n| n.path.clone()).collect();
        Ok(Ticking {
            tree,
            leaves,
            active: Vec::new(),
            keep,
            hashes: Vec::new(),
            recorder,
            paths,
            dataset,
        })
    }

    fn tick(&mut self, env: &mut E) -> Status {
        let seen = self
            .keep
            .ticks
            .then(|| (env.now_s(), env.observation_hashes()));
        let s = match self.dataset.as_mut() {
            Some(d) => {
                let t_s = env.now_s() as f32;
                d.before(env);
                let s = self.tree.tick(env);
                d.after(env, deepest_running(&self.tree, &self.leaves), t_s);
                s
            }
            None => self.tree.tick(env),
        };
        if let Some((t_s, obs)) = seen {
            self.hashes.push(TickHashes {
                tick: self.tree.ticks(),
                t_s,
                obs,
                cmd: env.command_hash(),
            });
        }
        if self.keep.trace {
            self.active.push(deepest_running(&self.tree, &self.leaves));
        }
        if let Some(g) = &self.keep.watch.groot {
            g.publish_blackboard(self.tree.blackboard());
        }
        s
    }

    /// Records the scene after a control period's physics, if recording.
    fn stepped(&mut self, env: &E) {
        if let Some(r) = self.recorder.as_mut() {
            r.step(env);
        }
        if let Some(l) = &self.keep.watch.live {
            l.step(env);
        }
    }

    /// A control period with no leaf running.
    fn idle(&mut self) {
        if self.keep.trace {
            self.active.push(None);
        }
    }

    /// Halts a still running tree and returns per-leaf outcomes, the tick log and the active
    /// leaf of each control period.
    fn finish(mut self, env: &mut E, status: Status) -> Result<Finished, EpisodeError> {
        if status == Status::Running {
            self.tree.halt(env);
        }
        let watch: Box<dyn std::any::Any> = self.tree.take_observer().expect("observer set above");
        let watch = watch.downcast::<Watch>().expect("the observer is a Watch");
        let outcomes = self
            .leaves
            .iter()
            .map(|&i| (i, watch.counter.counts[i]))
            .collect();
        let recordings = match self.recorder.take() {
            Some(mut r) => {
                if let Some(log) = &watch.log {
                    r.tree_changes(&log.transitions, &self.paths);
                }
                r.finish().map_err(|e| EpisodeError::Record(Arc::new(e)))?
            }
            None => Vec::new(),
        };
        let tick_log = if self.keep.ticks { watch.log } else { None };
        Ok(Finished {
            leaf_outcomes: outcomes,
            last_failed: watch.last_failed,
            tick_log,
            active_leaf: self.active,
            tick_hashes: self.hashes,
            recordings,
            // Stamped with the episode once it is judged.
            dataset: self.dataset.map(|d| d.finish(0, 0, false)),
        })
    }
}

/// How a tree that did not succeed ended, for the report: failed (naming the last leaf to
/// fail), or still running after `periods` control periods (naming the deepest running leaf).
fn unsuccessful(status: Status, periods: u64, leaf: Option<&str>) -> String {
    match (status, leaf) {
        (Status::Running, Some(l)) => {
            format!(
                "the tree was still running at the horizon ({periods} control periods), in `{l}`"
            )
        }
        (Status::Running, None) => {
            format!("the tree was still running at the horizon ({periods} control periods)")
        }
        (_, Some(l)) => format!("the tree failed (the last leaf to fail: `{l}`)"),
        (_, None) => "the tree failed".to_owned(),
    }
}

/// What is left of a tree once its episode is over.
struct Finished {
    leaf_outcomes: Vec<(usize, [u32; 3])>,
    last_failed: Option<usize>,
    tick_log: Option<TickRecorder>,
    active_leaf: Vec<Option<usize>>,
    tick_hashes: Vec<TickHashes>,
    recordings: Vec<std::path::PathBuf>,
    dataset: Option<EpisodeFrames>,
}

/// Dataset frames stamped with the episode they belong to.
fn stamped(
    frames: Option<EpisodeFrames>,
    index: usize,
    seed: u64,
    success: bool,
) -> Option<EpisodeFrames> {
    frames.map(|fr| EpisodeFrames {
        index,
        seed,
        success,
        ..fr
    })
}

/// Runs one episode of any scene: the scene of `seed`, a fresh tree, ticked at the control
/// rate until the root finishes (or, for a scene that plays on, until the scene ends) or the
/// horizon; then the scene's referee judges it, holding the goal if the scene's file asks.
pub fn episode<S>(
    plan: &Plan,
    registry: &Registry<S>,
    config: &S::Config,
    model: Arc<Model>,
    index: usize,
    seed: u64,
    keep: Keep,
) -> Result<EpisodeOf<S>, EpisodeError>
where
    S: Scene + Context + PolicyScene,
{
    episode_ending(
        plan,
        registry,
        config,
        model,
        index,
        seed,
        keep,
        &mut |_| {},
    )
}

/// [`episode`], showing `end` the scene once it has been judged (what an environment reads its
/// last reward and observation from).
#[allow(clippy::too_many_arguments)]
pub fn episode_ending<S>(
    plan: &Plan,
    registry: &Registry<S>,
    config: &S::Config,
    model: Arc<Model>,
    index: usize,
    seed: u64,
    keep: Keep,
    end: &mut dyn FnMut(&S),
) -> Result<EpisodeOf<S>, EpisodeError>
where
    S: Scene + Context + PolicyScene,
{
    let mut env = S::build(config, model, seed).map_err(|e| EpisodeError::Build(Arc::new(e)))?;
    if keep.trace {
        env.record_trace();
    }
    let stop = keep.stop.clone();
    let realtime = keep.watch.realtime.then(std::time::Instant::now);
    let mut ticking = Ticking::new(plan, registry, keep, &env, seed)?;
    ticking.stepped(&env);
    let mut status = Status::Running;
    while !env.ended() && env.fault().is_none() {
        if stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed)) {
            return Err(EpisodeError::Interrupted);
        }
        if status == Status::Running {
            status = ticking.tick(&mut env);
        } else if env.plays_on() {
            ticking.idle();
        } else {
            break;
        }
        env.step_period();
        ticking.stepped(&env);
        if let Some(t0) = realtime {
            // Simulated time, kept in step with the wall clock: a person watches it happen.
            let due = t0 + std::time::Duration::from_secs_f64(env.time_s().max(0.0));
            std::thread::sleep(due.saturating_duration_since(std::time::Instant::now()));
        }
    }
    let running = deepest_running(&ticking.tree, &ticking.leaves);
    let mut verdict = match env.fault() {
        // Nothing after a blow-up is physics: no hold, no referee.
        Some(why) => crate::task::Verdict {
            success: false,
            detail: why.to_string(),
            failed: Some(why.to_string()),
        },
        None => env.judge(status == Status::Success, &mut |env| {
            ticking.stepped(env);
            ticking.idle();
        }),
    };
    end(&env);
    let paths = ticking.paths.clone();
    let f = ticking.finish(&mut env, status)?;
    // The referee's reason, perhaps with what it noticed after it (an object fallen).
    if let Some(rest) = (verdict.failed.as_deref())
        .and_then(|f| f.strip_prefix(crate::task::TREE_UNSUCCESSFUL))
        .map(str::to_owned)
    {
        let leaf = if status == Status::Running {
            running
        } else {
            f.last_failed
        };
        let how = unsuccessful(status, env.control_ticks(), leaf.map(|i| paths[i].as_str()));
        verdict.failed = Some(how + &rest);
    }
    let success = verdict.success;
    Ok(Episode {
        index,
        seed,
        success,
        status,
        ticks: env.control_ticks(),
        sim_s: env.time_s(),
        leaf_outcomes: f.leaf_outcomes,
        goal_detail: verdict.detail,
        failed: verdict.failed,
        final_positions: env.final_positions(),
        outcome: env.outcome(),
        trace: env.trace().cloned(),
        tick_log: f.tick_log,
        tick_hashes: f.tick_hashes,
        recordings: f.recordings,
        active_leaf: f.active_leaf,
        frames: stamped(f.dataset, index, seed, success),
        actions_refused: env.actions_refused(),
        diagnostics: env.diagnostics(),
    })
}
