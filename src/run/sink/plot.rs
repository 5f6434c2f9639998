//! The first episode's PNG plot, drawn by its scene kind (`run/plot/`).

use std::path::PathBuf;

use super::{Reruns, RunScene, Sink};
use crate::run::{EpisodeOf, Keep, RunError, RunPlan, Setup, leaf_labels};

/// The plot sink: the folder the plot goes into.
pub(super) struct Plot(pub(super) PathBuf);

impl<S: RunScene> Sink<S> for Plot {
    fn reruns(&self, done: &[EpisodeOf<S>]) -> Result<Vec<(usize, Keep)>, RunError> {
        let keep = Keep {
            trace: true,
            ..Keep::default()
        };
        Ok(done.first().map(|e| (e.index, keep)).into_iter().collect())
    }

    fn write(
        &self,
        setup: &Setup<S>,
        _run: &RunPlan,
        done: &mut [EpisodeOf<S>],
        reruns: &Reruns<S>,
    ) -> Result<Vec<String>, RunError> {
        let Some(e) = done.first().and_then(|e| reruns.get(&e.index)) else {
            return Ok(Vec::new());
        };
        let dir = &self.0;
        let path = S::plot(e, &setup.config, &leaf_labels(&setup.plan), dir).map_err(|err| {
            RunError::failed(format!("cannot plot into {}: {err}", dir.display()))
        })?;
        Ok(vec![format!("plot: {}", path.display())])
    }
}
