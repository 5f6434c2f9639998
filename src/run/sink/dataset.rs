//! The demonstration dataset: every episode of the run keeps its frames (the recorded
//! features, the action and the leaf that acted, or DAgger's expert's action and leaf), and
//! the successful ones (or all) are written as a LeRobot v3.0 folder or one `.npz`.

use std::sync::Arc;

use super::{Reruns, RunScene, Sink};
use crate::bt::Plan;
use crate::learn::PolicyScene;
use crate::run::{
    DatasetFormat, DatasetPlan, EpisodeOf, FrameKeep, Keep, RunError, RunPlan, Setup,
};

/// The dataset sink: the plan, and the features its frames record.
pub(super) struct Dataset {
    plan: DatasetPlan,
    features: Arc<[String]>,
}

impl Dataset {
    /// The dataset `plan` asks of a run of `tree`: the features the tree's learned leaves
    /// observe and those asked for, each a feature of scene `S`.
    pub(super) fn new<S: PolicyScene>(tree: &Plan, plan: &DatasetPlan) -> Result<Self, RunError> {
        if let Some(x) = &plan.expert
            && x.plan.task != tree.task
        {
            return Err(RunError::Input(format!(
                "--expert {}: its task {:?} is not the run's {:?}",
                x.plan.file.display(),
                x.plan.task,
                tree.task
            )));
        }
        let mut features = crate::skills::observed_features(tree);
        for name in &plan.features {
            // A name the scene has not, refused before the run; widths are the world's.
            S::feature(name, &Default::default())
                .map_err(|e| RunError::Input(format!("--record-feature {name}: {e}")))?;
            if !features.contains(name) {
                features.push(name.clone());
            }
        }
        Ok(Dataset {
            plan: plan.clone(),
            features: features.into(),
        })
    }
}

impl<S: RunScene> Sink<S> for Dataset {
    fn keep(&self, all: &mut Keep) {
        all.frames = Some(FrameKeep {
            features: self.features.clone(),
            expert: self.plan.expert.clone(),
        });
    }

    fn write(
        &self,
        setup: &Setup<S>,
        run: &RunPlan,
        done: &mut [EpisodeOf<S>],
        _reruns: &Reruns<S>,
    ) -> Result<Vec<String>, RunError> {
        let env = setup.scene(0, run.seed).map_err(RunError::failed)?;
        let spec = crate::learn::dataset_spec(
            &env,
            &self.features,
            1.0 / env.control_period_s(),
            &setup.model.name,
        )
        .map_err(RunError::failed)?;
        let kept: Vec<_> = done
            .iter_mut()
            .filter(|e| e.success || self.plan.all)
            .filter_map(|e| e.frames.take())
            .collect();
        let frames: usize = kept.iter().map(|e| e.len()).sum();
        let path = &self.plan.path;
        match self.plan.format {
            DatasetFormat::Lerobot => crate::record::dataset::write_lerobot(path, &spec, &kept),
            DatasetFormat::Npz => crate::record::dataset::write_npz(path, &spec, &kept),
        }
        .map_err(|e| {
            RunError::failed(format!("cannot write the dataset {}: {e}", path.display()))
        })?;
        Ok(vec![format!(
            "dataset: {} ({} episodes, {frames} frames)",
            path.display(),
            kept.len()
        )])
    }
}
