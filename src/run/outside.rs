//! An arm tree run against a world arbor does not simulate, episode by episode, and reported as
//! `run-tree` reports its own runs. The tree file is the one arbor's world runs; the scene file
//! given beside it has an `outside:` section (what the world's observations mean, the command it
//! takes back) and names arbor's model of that world as its base scene, so the robot, the hand
//! and the objects' sizes are the ones the tree already knows. The world steps itself: each
//! control period its observation goes into [`OutsideRun::act`], which ticks the tree once and
//! gives back the world's action. The world's own referee judges the episode
//! ([`OutsideRun::close`]); the report (per-leaf table, JSON) and the tick log are `run-tree`'s,
//! so `run-tree merge` and the report tools take them unchanged.

use std::path::{Path, PathBuf};

use super::kinds::{ArmKind, SceneKind};
use super::loaded::file_error;
use super::{Controller, Episode, Report, Summary};
use crate::bt::{LoadErrors, NodeClass, Plan, Registry, Status, TickRecorder};
use crate::task::{ArmView, Level, Observation, ObservationError, ObservedArm};

/// Why a step of an outside run failed.
#[derive(Debug, thiserror::Error)]
pub enum OutsideError {
    /// An observation arbor cannot use.
    #[error("observation at control period {tick}: {error}")]
    Observation {
        /// The control period.
        tick: u64,
        /// What was wrong.
        error: ObservationError,
    },
    /// The controller refused (no episode started, a tree that no longer builds).
    #[error(transparent)]
    Control(#[from] super::ControlError),
    /// `torques` on a world whose command is task-space.
    #[error(
        "the scene's `outside.command.level` is task_space: the world's controller makes the torques"
    )]
    NotTorque,
}

/// A tree controlling an outside world, and the episodes it has finished.
pub struct OutsideRun {
    tree: PathBuf,
    scene: PathBuf,
    controller: Controller<ObservedArm>,
    arm: ObservedArm,
    episodes: Vec<Episode>,
    /// The episode under way: its index in the run and its seed, as the world gives them.
    current: Option<(usize, u64)>,
    /// Each finished episode's tick log, if kept.
    tick_logs: Vec<TickRecorder>,
    started: std::time::Instant,
}

impl OutsideRun {
    /// The tree at `tree` against the world `scene` describes (a scene file with `outside:`),
    /// with `overrides` (`--world KEY=VALUE`) on top. The tree's own `world:` settings apply
    /// over the scene; its `scene:` is replaced by `scene`.
    pub fn open(tree: &Path, scene: &Path, overrides: &[String]) -> Result<OutsideRun, LoadErrors> {
        let (mut plan, kind) = super::plan_tree(tree)?;
        if kind.name() != ArmKind::NAME {
            return Err(file_error(
                tree,
                format!(
                    "a world from outside runs arm trees; this tree's task is of kind `{}`",
                    kind.name()
                ),
            ));
        }
        let scene_path = std::path::absolute(scene).unwrap_or_else(|_| scene.to_path_buf());
        point_at(&mut plan, &scene_path);
        let (config, model) =
            ArmKind::read(&plan, Some(&ArmKind::default_scene()), overrides, false)?;
        if config.outside.is_none() {
            return Err(file_error(
                scene,
                "the scene has no `outside:` section: say what the world's observations mean \
                 and what command it takes (docs/worlds.md)"
                    .into(),
            ));
        }
        let mut registry = Registry::new();
        crate::skills::register_arm(&mut registry, &ArmKind::layout(&config, &model))
            .expect("arm leaves have distinct names");
        let controller = Controller::new(plan, registry).map_err(|e| match e {
            super::ControlError::Build(e) => e,
            other => file_error(tree, other.to_string()),
        })?;
        let arm = ObservedArm::new(&config, model).map_err(|e| file_error(scene, e.to_string()))?;
        Ok(OutsideRun {
            tree: tree.to_path_buf(),
            scene: scene.to_path_buf(),
            controller,
            arm,
            episodes: Vec::new(),
            current: None,
            tick_logs: Vec::new(),
            started: std::time::Instant::now(),
        })
    }

    /// The tree.
    pub fn plan(&self) -> &Plan {
        self.controller.plan()
    }

    /// The world's view as arbor sees it now (its tool, objects, command).
    pub fn view(&self) -> &ObservedArm {
        &self.arm
    }

    /// Keeps each episode's tick log from the next reset on ([`OutsideRun::tick_log_jsonl`]).
    pub fn keep_tick_log(&mut self, keep: bool) {
        self.controller.keep_tick_log(keep);
    }

    /// Starts episode `episode` of the run (its index in the report; a shard's first is the
    /// shard's first) at the world's first observation. `seed` is the world's own seed of it.
    /// An episode still open is closed first, unjudged: it counts as failed.
    pub fn reset(
        &mut self,
        obs: &Observation,
        episode: usize,
        seed: u64,
    ) -> Result<(), OutsideError> {
        if self.current.is_some() {
            self.close(false, "reset before the world judged it");
        }
        self.arm
            .reset(obs)
            .map_err(|error| OutsideError::Observation { tick: 0, error })?;
        self.controller.reset(&mut self.arm)?;
        self.current = Some((episode, seed));
        Ok(())
    }

    /// One control period: takes in the observation, ticks the tree once (while it runs) and
    /// gives back the world's action. After the tree has finished, the action holds the hand
    /// still, as the tree's last command left it.
    pub fn act(&mut self, obs: &Observation) -> Result<Vec<f64>, OutsideError> {
        let tick = self.arm.ticks();
        self.arm
            .observe(obs)
            .map_err(|error| OutsideError::Observation { tick, error })?;
        let status = self.controller.act(&mut self.arm)?;
        if status != Status::Running {
            // A finished tree commands nothing more: the hand holds where it is.
            let c = self.arm.command();
            self.arm.set_command(crate::task::ArmCommand {
                delta: [0.0; 3],
                ..c
            });
        }
        self.arm.advance();
        Ok(self.arm.action())
    }

    /// Torque level: the arm's joint torques for the observation's joint state, one physics
    /// step of `dt_s` on.
    pub fn torques(&mut self, obs: &Observation, dt_s: f64) -> Result<Vec<f64>, OutsideError> {
        if self.arm.outside().command.level != Level::Torque {
            return Err(OutsideError::NotTorque);
        }
        let tick = self.arm.ticks();
        self.arm
            .torques(obs, dt_s)
            .map_err(|error| OutsideError::Observation { tick, error })
    }

    /// The tree's status now (`None` before the first reset).
    pub fn status(&self) -> Option<Status> {
        self.current?;
        self.controller.status()
    }

    /// Ends the episode as the world's referee judged it (`success`, and `detail`: what it
    /// checked): a tree still running is halted, once. Nothing happens without an episode.
    pub fn close(&mut self, success: bool, detail: &str) {
        let Some((index, seed)) = self.current.take() else {
            return;
        };
        let status = self
            .controller
            .close(&mut self.arm)
            .unwrap_or(Status::Failure);
        let counts = self.controller.outcomes();
        let plan = self.controller.plan();
        let leaf_outcomes = (0..plan.nodes.len())
            .filter(|&i| {
                matches!(
                    plan.nodes[i].class,
                    NodeClass::Action | NodeClass::Condition
                )
            })
            .map(|i| (i, counts.get(i).copied().unwrap_or_default()))
            .collect();
        if let Some(log) = self.controller.tick_log() {
            self.tick_logs.push(log);
        }
        let final_positions = (self.arm.object_names().into_iter())
            .filter_map(|n| self.arm.object_position(&n).map(|p| (n, [p.x, p.y, p.z])))
            .collect();
        let ticks = self.arm.ticks();
        self.episodes.push(Episode {
            index,
            seed,
            success,
            status,
            ticks,
            sim_s: ticks as f64 * self.arm.control_dt_s(),
            leaf_outcomes,
            goal_detail: format!("{}: {detail}", self.arm.outside().world),
            failed: (!success).then(|| format!("the world's own check ({detail}) was false")),
            final_positions,
            outcome: (),
            trace: None,
            tick_log: None,
            tick_hashes: Vec::new(),
            recordings: Vec::new(),
            active_leaf: Vec::new(),
            frames: None,
            actions_refused: self.arm.refused_actions(),
            diagnostics: Vec::new(),
        });
    }

    /// The index the next episode takes by default: one past the last finished.
    pub fn next_episode(&self) -> usize {
        self.episodes.last().map_or(0, |e| e.index + 1)
    }

    /// Episodes finished so far.
    pub fn episodes(&self) -> &[Episode] {
        &self.episodes
    }

    /// The report of the episodes finished so far, as `run-tree` writes it; `seed` is the
    /// run's (the world's) seed. The JSON also names the world and the scene file.
    pub fn report(&self, seed: u64) -> Report {
        let summary = Summary {
            requested: self.episodes.len(),
            errors: &[],
            partial: false,
        };
        let wall = self.started.elapsed().as_secs_f64();
        let mut r = super::report(
            &self.tree,
            seed,
            self.controller.plan(),
            &self.episodes,
            &summary,
            1,
            wall,
        );
        r.json["world"] = serde_json::json!({
            "outside": self.arm.outside().world,
            "scene": self.scene.display().to_string(),
            "level": self.arm.outside().command.level.name(),
        });
        r
    }

    /// The `k`-th finished episode's tick log as JSON lines (the header names the tree, the
    /// seed and the episode), if tick logs were kept.
    pub fn tick_log_jsonl(&self, k: usize) -> Option<String> {
        let rec = self.tick_logs.get(k)?;
        let e = self.episodes.get(k)?;
        let header = crate::record::TickLogHeader {
            arbor_tick_log: crate::record::TICK_LOG_VERSION,
            tree: self.tree.display().to_string(),
            seed: e.seed,
            episode: e.index,
            world: vec![format!("{OUTSIDE_MARK}{}", self.scene.display())],
        };
        let paths: Vec<String> = self.plan().nodes.iter().map(|n| n.path.clone()).collect();
        Some(crate::record::tick_log_jsonl(
            &header,
            &rec.transitions,
            &[],
            &paths,
        ))
    }
}

/// How an outside run's tick log names its world in the header's `world` list: `outside=` and
/// the scene file.
pub(crate) const OUTSIDE_MARK: &str = "outside=";

/// Points the tree's `world:` at `scene` (an absolute path, so the tree's folder leaves it as
/// it is).
fn point_at(plan: &mut Plan, scene: &Path) {
    use serde_yaml::{Mapping, Value};
    let mut world = plan
        .world
        .take()
        .unwrap_or_else(|| Value::Mapping(Mapping::new()));
    if let Some(m) = world.as_mapping_mut() {
        m.insert("scene".into(), Value::String(scene.display().to_string()));
    }
    plan.world = Some(world);
}
