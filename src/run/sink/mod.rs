//! What a run writes beside its report, each output a sink in its own file: the dataset with
//! its DAgger labels (`dataset`), the first episode's tick logs (`tick_log`) and plot (`plot`),
//! and the recordings of chosen episodes (`recording`). A sink says what it keeps of every
//! episode of the run and which episodes it runs again alone keeping more (an episode is
//! deterministic: the rerun is the same episode, bit for bit); then it writes from them. Adding
//! an output is a file here and a line in [`sinks`].

mod dataset;
mod plot;
mod recording;
mod tick_log;

use std::collections::BTreeMap;
use std::path::Path;

pub(super) use tick_log::write_tick_logs;

use super::plot::PlotScene;
use super::{EpisodeOf, Keep, Outputs, RunError, RunPlan, Setup};
use crate::bt::{Context, Plan};
use crate::learn::PolicyScene;
use crate::task::Scene;

/// A scene a whole run is made in: a scene, the tree's context, named features, plots.
pub trait RunScene: Scene + Context + PolicyScene + PlotScene {}
impl<S: Scene + Context + PolicyScene + PlotScene> RunScene for S {}

/// The episodes run again for the sinks, by index.
pub(super) type Reruns<S> = BTreeMap<usize, EpisodeOf<S>>;

/// One output of a run beside its report.
pub(super) trait Sink<S: RunScene> {
    /// What it keeps of every episode of the run.
    fn keep(&self, _all: &mut Keep) {}

    /// The episodes it runs again alone, given the run's finished ones, each with what it keeps
    /// of it; it may make the folders they are written into.
    fn reruns(&self, _done: &[EpisodeOf<S>]) -> Result<Vec<(usize, Keep)>, RunError> {
        Ok(Vec::new())
    }

    /// Writes its output from the run's finished episodes and the reruns (those it asked for
    /// among them); the notes name what was written.
    fn write(
        &self,
        setup: &Setup<S>,
        run: &RunPlan,
        done: &mut [EpisodeOf<S>],
        reruns: &Reruns<S>,
    ) -> Result<Vec<String>, RunError>;
}

/// The sinks `outputs` asks for, in the order their notes are given.
pub(super) fn sinks<S: RunScene>(
    plan: &Plan,
    outputs: &Outputs,
) -> Result<Vec<Box<dyn Sink<S>>>, RunError> {
    let mut sinks: Vec<Box<dyn Sink<S>>> = Vec::new();
    if let Some(d) = &outputs.dataset {
        sinks.push(Box::new(dataset::Dataset::new::<S>(plan, d)?));
    }
    if outputs.tick_log.any() {
        sinks.push(Box::new(tick_log::TickLog(outputs.tick_log.clone())));
    }
    if let Some(dir) = &outputs.plot {
        sinks.push(Box::new(plot::Plot(dir.clone())));
    }
    if let Some(r) = &outputs.recordings {
        sinks.push(Box::new(recording::Recorded(r.clone())));
    }
    Ok(sinks)
}

/// What every episode of the run keeps for `sinks`, beside `base`.
pub(super) fn keep_all<S: RunScene>(sinks: &[Box<dyn Sink<S>>], mut base: Keep) -> Keep {
    for s in sinks {
        s.keep(&mut base);
    }
    base
}

/// The reruns `sinks` ask for, one per episode, keeping what all that asked for it keep.
pub(super) fn reruns<S: RunScene>(
    sinks: &[Box<dyn Sink<S>>],
    done: &[EpisodeOf<S>],
) -> Result<BTreeMap<usize, Keep>, RunError> {
    let mut all: BTreeMap<usize, Keep> = BTreeMap::new();
    for s in sinks {
        for (i, keep) in s.reruns(done)? {
            let merged = match all.remove(&i) {
                Some(k) => k.union(keep),
                None => keep,
            };
            all.insert(i, merged);
        }
    }
    Ok(all)
}

/// Writes `bytes` to `path` whole or not at all.
fn write_file(path: &Path, bytes: &[u8]) -> Result<(), RunError> {
    crate::io::write_atomic(path, bytes)
        .map_err(|e| RunError::failed(format!("cannot write {}: {e}", path.display())))
}
