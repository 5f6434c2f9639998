//! Recordings of chosen episodes (those named, the failed ones, or the first), each run again
//! alone writing its MCAP, Rerun and HTML files, `episode_<i>.<ext>` in each folder.

use super::{Reruns, RunScene, Sink};
use crate::run::{EpisodeOf, Keep, Recording, Recordings, RunError, RunPlan, Setup};

/// The recording sink.
pub(super) struct Recorded(pub(super) Recordings);

impl Recorded {
    fn chosen<S: RunScene>(&self, done: &[EpisodeOf<S>]) -> Vec<usize> {
        let r = &self.0;
        let mut chosen = r.episodes.clone();
        if r.failed {
            chosen.extend(done.iter().filter(|e| !e.success).map(|e| e.index));
        }
        if chosen.is_empty()
            && !r.failed
            && let Some(e) = done.first()
        {
            chosen.push(e.index);
        }
        chosen.sort_unstable();
        chosen.dedup();
        chosen
    }
}

impl<S: RunScene> Sink<S> for Recorded {
    fn reruns(&self, done: &[EpisodeOf<S>]) -> Result<Vec<(usize, Keep)>, RunError> {
        let r = &self.0;
        for dir in [&r.mcap, &r.rrd, &r.html].into_iter().flatten() {
            std::fs::create_dir_all(dir)
                .map_err(|e| RunError::failed(format!("cannot create {}: {e}", dir.display())))?;
        }
        let file = |dir: &Option<std::path::PathBuf>, i: usize, ext: &str| {
            dir.as_ref().map(|d| d.join(format!("episode_{i}.{ext}")))
        };
        Ok(self
            .chosen::<S>(done)
            .into_iter()
            .map(|i| {
                let recording = Recording {
                    mcap: file(&r.mcap, i, "mcap"),
                    rrd: file(&r.rrd, i, "rrd"),
                    html: file(&r.html, i, "html"),
                };
                (
                    i,
                    Keep {
                        recording,
                        ..Keep::default()
                    },
                )
            })
            .collect())
    }

    fn write(
        &self,
        _setup: &Setup<S>,
        _run: &RunPlan,
        _done: &mut [EpisodeOf<S>],
        reruns: &Reruns<S>,
    ) -> Result<Vec<String>, RunError> {
        // Only this sink's reruns record: the files are those of the episodes it chose.
        Ok(reruns
            .values()
            .flat_map(|e| e.recordings.iter())
            .map(|p| format!("recording: {}", p.display()))
            .collect())
    }
}
