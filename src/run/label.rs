//! Dataset frames of a tree being ticked, and who labels them: each control period the
//! recorded features (the scene's own, and those the learned leaves observe), then the action
//! and the leaf that acted — the tree's own, or a DAgger expert's, ticked in shadow on the same
//! world just before. Used by arbor's own episodes (`episode.rs`) and by outside runs
//! (`outside.rs`) alike, so a dataset recorded in a world arbor does not simulate has the same
//! columns and labels as one recorded in arbor's.

use std::sync::Arc;

use super::plan::Dagger;
use crate::bt::{Context, NodeClass, NodeState, Plan, Registry, Status, Tree};
use crate::learn::PolicyScene;
use crate::record::dataset::EpisodeFrames;

/// Why an episode's frames cannot be recorded.
#[derive(Debug, thiserror::Error)]
pub enum LabelError {
    /// A recorded feature this world cannot give (an object it does not have).
    #[error("recorded feature `{name}`: {source}")]
    Feature {
        /// The feature.
        name: String,
        /// Why.
        #[source]
        source: crate::learn::FeatureError,
    },
    /// The expert's tree does not build here.
    #[error("the expert tree: {0}")]
    Expert(#[source] crate::bt::LoadErrors),
}

/// One episode's frames being recorded, with the expert that labels them, if any.
pub(crate) struct Labeller<E: PolicyScene> {
    /// The recorded features and their widths.
    features: Vec<(E::Feature, usize)>,
    frames: EpisodeFrames,
    expert: Option<Expert<E>>,
    /// The labelled tree's leaf paths as shared labels, by pre-order index.
    labels: Vec<Arc<str>>,
    last: Option<usize>,
    obs: Vec<f32>,
    /// The expert's action and leaf this period, between `before` and `after`.
    pending: Option<(Vec<f32>, Option<Arc<str>>)>,
}

/// The tree that labels frames in shadow (DAgger).
struct Expert<E: PolicyScene> {
    tree: Tree<E>,
    leaves: Vec<usize>,
    labels: Vec<Arc<str>>,
    /// Its own last command, put back before it ticks.
    command: Option<E::Command>,
    /// The leaf that acted last.
    last: Option<usize>,
    /// β, and the draws that decide who commands each period.
    mix: f64,
    rng: rand_chacha::ChaCha8Rng,
}

/// The action leaves of `plan`, pre-order.
pub(crate) fn action_leaves(plan: &Plan) -> Vec<usize> {
    (0..plan.nodes.len())
        .filter(|&i| plan.nodes[i].class == NodeClass::Action)
        .collect()
}

/// The deepest of `leaves` running in `tree`.
pub(crate) fn deepest_running<E>(tree: &Tree<E>, leaves: &[usize]) -> Option<usize> {
    leaves
        .iter()
        .rev()
        .copied()
        .find(|&i| tree.state(i) == NodeState::Running)
}

fn labels(p: &Plan) -> Vec<Arc<str>> {
    p.nodes.iter().map(|n| Arc::from(n.path.as_str())).collect()
}

impl<E: Context + PolicyScene + 'static> Labeller<E> {
    /// Frames of `plan`'s tree in `env`, holding `features` (beyond the scene's own), labelled
    /// by `expert` if given (its tree built from `registry`); `seed` is the episode's, from
    /// which β's draws come on a stream of their own.
    pub(crate) fn new(
        plan: &Plan,
        registry: &Registry<E>,
        features: &[String],
        expert: Option<&Dagger>,
        env: &E,
        seed: u64,
    ) -> Result<Self, LabelError> {
        let mut widths = Vec::new();
        for name in crate::learn::recorded_features(env, features) {
            let refuse = |source| LabelError::Feature {
                name: name.clone(),
                source,
            };
            let (f, comps) = E::feature(&name, &env.layout()).map_err(refuse)?;
            if features.contains(&name) {
                // Asked for by name: one the world cannot give is refused, not recorded as NaN.
                env.observe(&f, &mut Vec::new()).map_err(refuse)?;
            }
            widths.push((f, comps.len()));
        }
        let expert = match expert {
            Some(x) => Some(Expert {
                tree: x.plan.build(registry).map_err(LabelError::Expert)?,
                leaves: action_leaves(&x.plan),
                labels: labels(&x.plan),
                command: None,
                last: None,
                mix: x.mix,
                // Its own stream: mixing draws must not shift the scene's randomness.
                rng: rand::SeedableRng::seed_from_u64(seed ^ 0xDA66_E12B_E7A0_0001),
            }),
            None => None,
        };
        Ok(Labeller {
            features: widths,
            frames: EpisodeFrames::default(),
            expert,
            labels: labels(plan),
            last: None,
            obs: Vec::new(),
            pending: None,
        })
    }

    /// Before the tree's tick: observes the features and, with an expert, ticks it in shadow
    /// from its own last command, keeping its action, then puts the tree's command back.
    pub(crate) fn before(&mut self, env: &mut E) {
        self.obs.clear();
        for (f, width) in &self.features {
            let at = self.obs.len();
            if let Err(e) = env.observe(f, &mut self.obs) {
                // Keep every frame the same width: NaN marks what was not observed.
                tracing::warn!("recording: {e}");
                self.obs.truncate(at);
                self.obs.resize(at + width, f32::NAN);
            }
        }
        self.pending = self.expert.as_mut().map(|x| {
            // The expert acts on its own last command, the learner on its.
            let learner = env.command_state();
            if let Some(c) = x.command.as_ref() {
                let c = env.shadow_command(c);
                env.restore_command(&c);
            }
            let st = x.tree.tick(env);
            let a = env.action();
            x.command = Some(env.command_state());
            env.restore_command(&learner);
            // Between a finish and the restart no leaf runs: the last one labels the frame, so
            // frames stay one control period apart.
            let now = deepest_running(&x.tree, &x.leaves).or(x.last);
            x.last = now;
            if st != Status::Running {
                // Done or failed: it starts over on the next tick, from wherever the learner
                // has taken the world.
                x.tree.halt(env);
            }
            (a, now.map(|i| x.labels[i].clone()))
        });
    }

    /// After the tree's tick (`running`: its deepest running action leaf): β's draw may hand
    /// this period's command to the expert; the frame is recorded at `t_s` with the expert's
    /// action, or the tree's, and the leaf that acted. A period no leaf has acted in yet is
    /// not recorded.
    pub(crate) fn after(&mut self, env: &mut E, running: Option<usize>, t_s: f32) {
        if let Some(x) = self.expert.as_mut()
            && x.mix > 0.0
            && rand::Rng::random::<f64>(&mut x.rng) < x.mix
            && let Some(c) = x.command.as_ref()
        {
            env.restore_command(c);
        }
        let frame = match self.pending.take() {
            Some((a, label)) => label.map(|l| (a, l)),
            None => {
                let now = running.or(self.last);
                self.last = now;
                now.map(|i| (env.action(), self.labels[i].clone()))
            }
        };
        if let Some((a, label)) = frame {
            self.frames.t_s.push(t_s);
            self.frames.obs.extend_from_slice(&self.obs);
            self.frames.action.extend(a);
            self.frames.subtask.push(label);
        }
    }

    /// The frames recorded, stamped with their episode.
    pub(crate) fn finish(self, index: usize, seed: u64, success: bool) -> EpisodeFrames {
        EpisodeFrames {
            index,
            seed,
            success,
            ..self.frames
        }
    }
}
