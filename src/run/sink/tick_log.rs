//! The first episode's status changes: as JSON lines whose header replays the episode
//! (`run-tree replay`), and as a Groot2 `.btlog`.

use super::{Reruns, RunScene, Sink, write_file};
use crate::bt::export::{XmlFlavor, btcpp_xml};
use crate::bt::{Plan, Registry, TickRecorder};
use crate::record::TickHashes;
use crate::run::{EpisodeOf, Keep, RunError, RunPlan, Setup, TickLogs};

/// The tick-log sink.
pub(super) struct TickLog(pub(super) TickLogs);

impl<S: RunScene> Sink<S> for TickLog {
    fn reruns(&self, done: &[EpisodeOf<S>]) -> Result<Vec<(usize, Keep)>, RunError> {
        let keep = Keep {
            ticks: true,
            ..Keep::default()
        };
        Ok(done.first().map(|e| (e.index, keep)).into_iter().collect())
    }

    fn write(
        &self,
        setup: &Setup<S>,
        run: &RunPlan,
        done: &mut [EpisodeOf<S>],
        reruns: &Reruns<S>,
    ) -> Result<Vec<String>, RunError> {
        let first = done.first().and_then(|e| reruns.get(&e.index));
        if let Some(e) = first
            && let Some(rec) = &e.tick_log
        {
            write_tick_logs(
                &self.0,
                run,
                &setup.plan,
                &setup.registry,
                rec,
                &e.tick_hashes,
                e.index,
            )?;
        }
        Ok(Vec::new())
    }
}

/// Writes episode `episode`'s status changes `rec` (and its ticks' hashes) where `logs` asks.
pub(in crate::run) fn write_tick_logs<C>(
    logs: &TickLogs,
    run: &RunPlan,
    plan: &Plan,
    registry: &Registry<C>,
    rec: &TickRecorder,
    hashes: &[TickHashes],
    episode: usize,
) -> Result<(), RunError> {
    let paths: Vec<String> = plan.nodes.iter().map(|n| n.path.clone()).collect();
    if let Some(p) = &logs.jsonl {
        let header = crate::record::TickLogHeader {
            arbor_tick_log: crate::record::TICK_LOG_VERSION,
            tree: run.tree.display().to_string(),
            seed: run.seed,
            episode,
            world: run.world.clone(),
        };
        let text = crate::record::tick_log_jsonl(&header, &rec.transitions, hashes, &paths);
        write_file(p, text.as_bytes())?;
    }
    if let Some(p) = &logs.btlog {
        let xml = btcpp_xml(plan, registry, XmlFlavor::LogHeader);
        let start = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_micros() as i64);
        write_file(p, &rec.to_btlog(&xml, start))?;
    }
    Ok(())
}
