//! Episode recordings for viewers, on the simulated clock: one MCAP file per episode that
//! Foxglove and Lichtblick open (frame transforms of every body, the scene's primitive shapes,
//! joint states, the controller's target against the tool, and the tree's status changes as a
//! log), and the hashes the tick log carries for replay. Reads a scene only through
//! [`crate::task::SceneView`].

pub mod dataset;
mod html;
mod mcap;
#[cfg(feature = "rerun")]
mod rrd;
mod ticklog;

use std::path::{Path, PathBuf};

pub use html::HtmlRecorder;
pub use mcap::{McapRecorder, TOPICS};
pub(crate) use mcap::{Topics, nanos};
#[cfg(feature = "rerun")]
pub use rrd::RrdRecorder;
pub use ticklog::{
    Divergence, TICK_LOG_VERSION, TickEntry, TickHashes, TickLog, TickLogError, TickLogHeader,
    first_divergence, parse as parse_tick_log, to_jsonl as tick_log_jsonl,
};

/// Why a recording could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// Writing the file failed.
    #[error("recording {path}: {message}")]
    Write {
        /// The file being written.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// An `.rrd` was asked of a build without Rerun.
    #[error(
        "recording {0}: this build has no Rerun output; build with `cargo build --release --features rerun`"
    )]
    NoRerun(PathBuf),
}

/// The colour a viewer draws a body in (RGBA, 0–1).
pub(crate) fn body_rgba(b: &crate::sim::BodyView) -> [f64; 4] {
    if let Some(c) = b.colour {
        return c;
    }
    match b.name.as_str() {
        n if b.robot_link && n.contains("finger") => [0.9, 0.6, 0.1, 1.0],
        _ if b.robot_link => [0.55, 0.6, 0.7, 1.0],
        "table" => [0.45, 0.35, 0.25, 1.0],
        "cubeA" => [0.85, 0.15, 0.15, 1.0],
        "cubeB" => [0.15, 0.65, 0.2, 1.0],
        "puck" => [0.1, 0.1, 0.1, 1.0],
        n if n.starts_with("rim") => [0.9, 0.9, 0.95, 0.8],
        _ => [0.3, 0.3, 0.9, 1.0],
    }
}

/// The recordings of one episode being made: MCAP, the HTML replay and, with the `rerun`
/// feature, `.rrd`.
pub struct EpisodeRecorder {
    mcap: Option<McapRecorder>,
    html: Option<HtmlRecorder>,
    #[cfg(feature = "rerun")]
    rrd: Option<RrdRecorder>,
}

impl EpisodeRecorder {
    /// Starts the recordings asked for, or `None` if none is. `title` names the episode in the
    /// HTML replay.
    pub fn create(
        mcap: Option<&Path>,
        rrd: Option<&Path>,
        html: Option<&Path>,
        title: &str,
        scene: &dyn crate::task::SceneView,
    ) -> Result<Option<EpisodeRecorder>, RecordError> {
        if mcap.is_none() && rrd.is_none() && html.is_none() {
            return Ok(None);
        }
        let mcap = mcap.map(|p| McapRecorder::create(p, scene)).transpose()?;
        let html = html.map(|p| HtmlRecorder::create(p, title, scene));
        #[cfg(feature = "rerun")]
        let rrd = rrd.map(|p| RrdRecorder::create(p, scene)).transpose()?;
        #[cfg(not(feature = "rerun"))]
        if let Some(p) = rrd {
            return Err(RecordError::NoRerun(p.to_path_buf()));
        }
        Ok(Some(EpisodeRecorder {
            mcap,
            html,
            #[cfg(feature = "rerun")]
            rrd,
        }))
    }

    /// Records the scene after a control step.
    pub fn step(&mut self, scene: &dyn crate::task::SceneView) {
        if let Some(m) = self.mcap.as_mut() {
            m.step(scene);
        }
        if let Some(h) = self.html.as_mut() {
            h.step(scene);
        }
        #[cfg(feature = "rerun")]
        if let Some(r) = self.rrd.as_mut() {
            r.step(scene);
        }
    }

    /// Records the tree's status changes.
    pub fn tree_changes(&mut self, changes: &[crate::bt::Transition], paths: &[String]) {
        if let Some(m) = self.mcap.as_mut() {
            m.tree_changes(changes, paths);
        }
        if let Some(h) = self.html.as_mut() {
            h.tree_changes(changes, paths);
        }
        #[cfg(feature = "rerun")]
        if let Some(r) = self.rrd.as_mut() {
            r.tree_changes(changes, paths);
        }
    }

    /// Writes every file; returns them.
    pub fn finish(self) -> Result<Vec<PathBuf>, RecordError> {
        let mut out = Vec::new();
        if let Some(m) = self.mcap {
            out.push(m.finish()?);
        }
        if let Some(h) = self.html {
            out.push(h.finish()?);
        }
        #[cfg(feature = "rerun")]
        if let Some(r) = self.rrd {
            out.push(r.finish()?);
        }
        Ok(out)
    }
}

pub use crate::util::hash_f64s;
