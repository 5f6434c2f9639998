//! Running a tree in its world: reading the world (scene files, `world:`, overrides) into a
//! checked scene (`world`, `task`); one generic episode over the scene contract (`episode`: a
//! fresh scene and tree from a seed, ticked, then judged) or many in parallel on every core
//! (here), with per-subtask statistics; a whole run from a typed [`RunPlan`] (`plan`,
//! `session`) whose outputs beside the report are sinks (`sink/`); reports, plots, validate,
//! replay and diff. The command line is a thin layer over this.

pub mod controller;
pub mod env;
mod env_spec;
mod episode;
pub mod kinds;
mod label;
mod loaded;
mod logs;
pub mod outside;
mod plan;
pub mod plot;
mod report;
pub mod ros2;
mod session;
mod sink;
mod task;
pub mod world;

pub use controller::{ControlError, Controller};
pub use env::{AgentEnv, Ending, EnvError, EnvSpec, EpisodeEnd, StepOut};
pub use episode::{
    Episode, EpisodeOf, FrameKeep, Keep, Recording, Watchers, episode, episode_ending,
};
pub use kinds::{
    ArmKind, HockeyKind, KINDS, Kind, KindOf, SceneKind, UnknownKind, kind_for, kind_names,
};
pub use label::LabelError;
pub use loaded::{Loaded, Setup};
pub use logs::{diff, load_errors_json, read_tick_log, replay, validate};
pub use outside::{OutsideError, OutsideRun, OutsideWorld};
pub use plan::{
    Dagger, DatasetFormat, DatasetPlan, Episodes, NoSuchShard, Outputs, Recordings, RunPlan, Shard,
    TickLogs, Watch,
};
pub use report::{
    FAILURES_LISTED, MergeError, Report, Summary, from_json, merge, percent, report, shard_range,
};
pub use session::{RunError, RunOutcome, execute, leaf_labels, run_scene};
pub use task::{
    arm_scene, arm_setup, hockey_scene, load, load_arm, load_hockey, load_plan, plan_tree, task_of,
    worlds,
};

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

pub use crate::record::TickHashes;

/// The seed of episode `i` of a run with seed `seed` (SplitMix64 of both), so episode `i` can
/// be rerun alone.
pub fn episode_seed(seed: u64, i: usize) -> u64 {
    let mut z = seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Why an episode gave no result.
#[derive(Clone, Debug, thiserror::Error)]
pub enum EpisodeError {
    /// Its scene did not build for its seed (a placement no draw met, a robot the scene cannot
    /// drive): the scene's error. Shared, so an episode's error can be reported twice.
    #[error(transparent)]
    Build(Arc<crate::task::TaskError>),
    /// A recording of it could not be started or written.
    #[error(transparent)]
    Record(Arc<crate::record::RecordError>),
    /// It could not run: its tree did not build, a feature it records does not exist.
    #[error("{0}")]
    Failed(String),
    /// Something inside it (a leaf, the physics, a recorder) panicked; the message and where.
    #[error("panicked: {0}")]
    Panicked(String),
    /// The run was asked to stop before it finished.
    #[error("interrupted")]
    Interrupted,
}

thread_local! {
    /// Set while this thread runs an episode under [`isolated`]: its panics are caught and
    /// reported, so the hook keeps them off stderr and records where they happened.
    static ISOLATED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static PANIC_AT: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

/// Runs `f`, turning a panic inside it into [`EpisodeError::Panicked`] with the panic's message
/// and location, so one episode never takes the others down.
pub fn isolated<T>(f: impl FnOnce() -> Result<T, EpisodeError>) -> Result<T, EpisodeError> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if ISOLATED.with(|c| c.get()) {
                let at = info
                    .location()
                    .map(|l| format!(" at {}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                PANIC_AT.with(|p| *p.borrow_mut() = Some(at));
            } else {
                previous(info);
            }
        }));
    });
    let was = ISOLATED.with(|c| c.replace(true));
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    ISOLATED.with(|c| c.set(was));
    r.unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".into());
        let at = PANIC_AT.with(|p| p.borrow_mut().take()).unwrap_or_default();
        Err(EpisodeError::Panicked(format!("{message}{at}")))
    })
}

/// What a batch of episodes gave.
#[derive(Debug)]
pub struct Batch<T> {
    /// The episodes that finished, in index order.
    pub done: Vec<T>,
    /// The episodes that gave no result (index, why), in index order; interrupted ones are left
    /// out.
    pub errors: Vec<(usize, EpisodeError)>,
    /// The batch was stopped before every episode had run.
    pub partial: bool,
}

/// Runs `run(i)` for episodes `0..episodes` on `threads` threads, each [`isolated`] from the
/// others; `progress` is called after each (`None` for one that gave no result). Once `stop`
/// is set no episode starts. Results come back in index order and do not depend on the thread
/// count.
pub fn in_parallel<T: Send>(
    episodes: usize,
    threads: usize,
    run: &(dyn Fn(usize) -> Result<T, EpisodeError> + Sync),
    progress: &(dyn Fn(Option<&T>) + Sync),
    stop: Option<&AtomicBool>,
) -> Batch<T> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, Result<T, EpisodeError>)>> =
        Mutex::new(Vec::with_capacity(episodes));
    let stopped = || stop.is_some_and(|s| s.load(Ordering::Relaxed));
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= episodes || stopped() {
                        break;
                    }
                    let r = isolated(|| run(i));
                    progress(r.as_ref().ok());
                    // A panic was caught above: the lock is never poisoned.
                    let mut all = results.lock().unwrap_or_else(|p| p.into_inner());
                    all.push((i, r));
                }
            });
        }
    });
    let mut all = results.into_inner().unwrap_or_else(|p| p.into_inner());
    all.sort_by_key(|(i, _)| *i);
    Batch::sorted(all, episodes)
}

impl<T> Batch<T> {
    /// The batch of `requested` episodes from the results of those that ran, in index order.
    pub fn sorted(all: Vec<(usize, Result<T, EpisodeError>)>, requested: usize) -> Batch<T> {
        let mut batch = Batch {
            done: Vec::with_capacity(all.len()),
            errors: Vec::new(),
            partial: false,
        };
        for (i, r) in all {
            match r {
                Ok(t) => batch.done.push(t),
                Err(EpisodeError::Interrupted) => batch.partial = true,
                Err(e) => batch.errors.push((i, e)),
            }
        }
        batch.partial |= batch.done.len() + batch.errors.len() < requested;
        batch
    }
}
