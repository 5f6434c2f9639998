//! What a run is asked to do, as types that admit only runs that make sense: which episodes
//! (all, a shard, one), who watches them live, and what is written beside the report (tick
//! logs, a plot, recordings, a dataset with its DAgger expert). A caller (the command line,
//! Python) validates its own flags into a [`RunPlan`]; the runner checks only what needs the
//! tree (its learned leaves, its task) or the scene (a feature's name).

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use crate::bt::Plan;

/// What to run and what to keep.
#[derive(Clone, Debug)]
pub struct RunPlan {
    /// The tree file, as named (for reports and tick-log headers).
    pub tree: PathBuf,
    /// The run's seed.
    pub seed: u64,
    /// Which of the run's episodes run here.
    pub episodes: Episodes,
    /// Threads for parallel episodes.
    pub threads: usize,
    /// The `--world` overrides (recorded in tick-log headers).
    pub world: Vec<String>,
    /// Ticks after which an engine-only tree is stopped.
    pub max_ticks: u64,
    /// Who watches the episodes while they run.
    pub watch: Watch,
    /// What is written beside the report.
    pub outputs: Outputs,
    /// Set from outside (Ctrl-C, SIGTERM) to stop the run: no episode starts, the running ones
    /// end unfinished, and the report covers those that finished, marked partial.
    pub stop: Option<Arc<AtomicBool>>,
}

impl RunPlan {
    /// One episode of `tree` with seed 0 on one thread, nothing kept beyond the report.
    pub fn new(tree: impl Into<PathBuf>) -> RunPlan {
        RunPlan {
            tree: tree.into(),
            seed: 0,
            episodes: Episodes::Run(1),
            threads: 1,
            world: Vec::new(),
            max_ticks: 100_000,
            watch: Watch::default(),
            outputs: Outputs::default(),
            stop: None,
        }
    }
}

/// Which of a run's episodes run: each episode keeps the seed it has in the whole run
/// ([`super::episode_seed`]), so any of them can be rerun alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Episodes {
    /// Episodes `0..n`.
    Run(usize),
    /// One shard of them.
    Shard(Shard),
    /// Only this episode of the run.
    One(usize),
}

impl Episodes {
    /// How many episodes run here.
    pub fn len(&self) -> usize {
        match self {
            Episodes::Run(n) => *n,
            Episodes::Shard(s) => s.range().len(),
            Episodes::One(_) => 1,
        }
    }

    /// No episode runs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Shard `index` of `of` (0-based) of a run of `total` episodes: a contiguous block;
/// `run::merge` joins the shards' reports into the whole run's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    of: usize,
    total: usize,
}

/// A shard that does not exist.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("shard {index} of {of} is not a shard: give 0 ≤ index < of")]
pub struct NoSuchShard {
    /// The index asked for (0-based).
    pub index: usize,
    /// The count asked for.
    pub of: usize,
}

impl Shard {
    /// Shard `index` (0-based) of `of` of a run of `total` episodes.
    pub fn new(index: usize, of: usize, total: usize) -> Result<Shard, NoSuchShard> {
        if index >= of {
            return Err(NoSuchShard { index, of });
        }
        Ok(Shard { index, of, total })
    }

    /// Its index, 0-based.
    pub fn index(&self) -> usize {
        self.index
    }

    /// How many shards the run has.
    pub fn of(&self) -> usize {
        self.of
    }

    /// The whole run's episodes.
    pub fn total(&self) -> usize {
        self.total
    }

    /// Its episodes.
    pub fn range(&self) -> std::ops::Range<usize> {
        super::shard_range(self.index, self.of, self.total)
    }
}

/// Who watches the episodes while they run; either viewer runs them one at a time at
/// wall-clock speed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Watch {
    /// Serve Groot2's live monitoring on this port (0: any free one).
    pub groot: Option<u16>,
    /// Stream each episode to Foxglove on this port (0: any free one).
    pub live: Option<u16>,
    /// Run each episode at wall-clock speed.
    pub realtime: bool,
}

/// What a run writes beside its report; each is a sink (`run/sink/`).
#[derive(Clone, Debug, Default)]
pub struct Outputs {
    /// The first episode's status changes, as JSON lines and as a Groot2 `.btlog`.
    pub tick_log: TickLogs,
    /// Plot the first episode into this folder.
    pub plot: Option<PathBuf>,
    /// Record chosen episodes (MCAP, Rerun, HTML).
    pub recordings: Option<Recordings>,
    /// Record a demonstration dataset.
    pub dataset: Option<DatasetPlan>,
}

/// Where the first episode's status changes are written.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TickLogs {
    /// As JSON lines with a header that replays the episode (`run-tree replay`).
    pub jsonl: Option<PathBuf>,
    /// As a Groot2 `.btlog`.
    pub btlog: Option<PathBuf>,
}

impl TickLogs {
    /// Any is asked for.
    pub fn any(&self) -> bool {
        self.jsonl.is_some() || self.btlog.is_some()
    }
}

/// Recordings of chosen episodes, each run again alone (the same episode, bit for bit), one
/// `episode_<i>.<ext>` a folder.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Recordings {
    /// 3-D MCAP recordings (Foxglove, Lichtblick) into this folder.
    pub mcap: Option<PathBuf>,
    /// Rerun `.rrd` recordings into this folder (feature `rerun`).
    pub rrd: Option<PathBuf>,
    /// Self-contained HTML replays into this folder.
    pub html: Option<PathBuf>,
    /// The episodes to record; with `failed` false and none named, the first.
    pub episodes: Vec<usize>,
    /// Record the failed episodes too.
    pub failed: bool,
}

/// A demonstration dataset: per control period the recorded features, the action and the
/// leaf that acted.
#[derive(Clone, Debug)]
pub struct DatasetPlan {
    /// The dataset's folder (LeRobot) or file (`.npz`).
    pub path: PathBuf,
    /// Its format.
    pub format: DatasetFormat,
    /// Keep failed episodes too.
    pub all: bool,
    /// Features recorded beside the scene's own and those the tree's learned leaves observe
    /// (`puck_at_x-0.3`).
    pub features: Vec<String>,
    /// DAgger: the tree whose actions label the frames.
    pub expert: Option<Dagger>,
}

/// DAgger's expert: a tree ticked in shadow on the same scene whose actions label the frames,
/// and β, the probability each control period that its command drives the robot instead of the
/// run's tree (the mixture policy β·expert + (1 − β)·learner).
#[derive(Clone, Debug)]
pub struct Dagger {
    /// The expert tree.
    pub plan: Arc<Plan>,
    /// β, from 0 (the learner drives throughout) to 1.
    pub mix: f64,
}

/// Dataset format for recorded demonstrations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DatasetFormat {
    /// A LeRobot v3.0 dataset folder.
    #[default]
    Lerobot,
    /// One `.npz` of the same columns.
    Npz,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_the_run_once_and_a_missing_one_is_refused() {
        let shards: Vec<_> = (0..3)
            .map(|k| Shard::new(k, 3, 10).unwrap().range())
            .collect();
        assert_eq!(shards, [0..3, 3..6, 6..10]);
        assert_eq!(Episodes::Shard(Shard::new(2, 3, 10).unwrap()).len(), 4);
        assert_eq!(Shard::new(3, 3, 10), Err(NoSuchShard { index: 3, of: 3 }));
        assert!(Shard::new(0, 0, 10).is_err());
    }
}
