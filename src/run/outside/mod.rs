//! A tree run against a world arbor does not simulate, episode by episode, and reported as
//! `run-tree` reports its own runs: an arm tree against an arm world ([`ObservedArm`]:
//! robosuite), a hockey tree against a table ([`ObservedTable`]: the Air Hockey Challenge). The
//! tree file is the one arbor's world runs; the scene file given beside it has an `outside:`
//! section (what the world's observations mean, the command it takes back) and names arbor's
//! model of that world as its base scene, so the robot, the hand and the objects' sizes are
//! the ones the tree already knows. The world steps itself: each
//! control period its observation goes into [`OutsideRun::act`], which ticks the tree once and
//! gives back the world's action. The world's own referee judges the episode
//! ([`OutsideRun::close`]); the report (per-leaf table, JSON) and the tick log are `run-tree`'s,
//! so `run-tree merge` and the report tools take them unchanged.

use std::path::{Path, PathBuf};

mod worlds;

use super::label::Labeller;
use super::loaded::file_error;
use super::{Controller, Dagger, DatasetFormat, Episode, Report, Summary};
use crate::bt::{Context, LoadErrors, NodeClass, Plan, Registry, Status, TickRecorder};
use crate::learn::PolicyScene;
use crate::task::{Level, Observation, ObservationError, ObservedArm, Outcome};

/// One scene kind's view of a world from outside, as an outside run drives it.
pub trait OutsideWorld: Context + PolicyScene + Sized + 'static {
    /// What an episode carries of the world's own judgement beyond success.
    type Outcome: Outcome;
    /// The scene kind whose trees it runs.
    const KIND: &'static str;
    /// The view of the world the scene file (already named by `plan`'s `world:`) describes,
    /// and the kind's leaves registered for it.
    fn open(plan: &Plan, overrides: &[String]) -> Result<(Self, Registry<Self>), LoadErrors>;
    /// Starts an episode at the world's first observation.
    fn reset(&mut self, obs: &Observation) -> Result<(), ObservationError>;
    /// Takes in one control period's observation.
    fn observe(&mut self, obs: &Observation) -> Result<(), ObservationError>;
    /// Ends the control period after the tree's tick (`running`: it is still running); the
    /// world's action.
    fn finish_period(&mut self, running: bool) -> Vec<f64>;
    /// Control periods taken in this episode.
    fn ticks(&self) -> u64;
    /// The control period, s.
    fn period_s(&self) -> f64;
    /// The world's name (the scene's `outside.world`).
    fn world_name(&self) -> &str;
    /// The command's level as the scene file writes it.
    fn level_name(&self) -> &'static str;
    /// The observation keys the scene maps.
    fn keys(&self) -> Vec<String>;
    /// The robot's name (a dataset's `robot_type`).
    fn robot_name(&self) -> &str;
    /// Where the objects are, as last observed.
    fn final_positions(&self) -> Vec<(String, [f64; 3])>;
    /// Learned actions the policy guard refused this episode.
    fn refused_actions(&self) -> u64;
    /// `outcome` with the world's serves (by their report names, `scored`); an error names
    /// one the kind has not. A kind without serves refuses any.
    fn with_serves(_outcome: &mut Self::Outcome, serves: &[String]) -> Result<(), OutsideError> {
        match serves.first() {
            None => Ok(()),
            Some(s) => Err(OutsideError::UnknownServe(s.clone())),
        }
    }
    /// The scene file's `ros2:` section, if it has one (a world reached over ROS 2).
    fn ros2(&self) -> Option<&crate::ros2::Ros2Settings> {
        None
    }
    /// Torque level: the arm's joint torques for the observation's joint state, one physics
    /// step of `dt_s` on; `None` for other levels.
    fn joint_torques(
        &mut self,
        _obs: &Observation,
        _dt_s: f64,
    ) -> Option<Result<Vec<f64>, ObservationError>> {
        None
    }
    /// The gripper's command value in `action`, if the world has a gripper.
    fn grip_of(&self, _action: &[f64]) -> Option<f64> {
        None
    }
    /// The world's physics step, s (the control period if arbor knows none).
    fn physics_dt_s(&self) -> f64 {
        self.period_s()
    }
    /// A task-space action as the coming period's displacement (m) and turn (rad), in the
    /// robot's base frame, and the gripper's command value; `None` for other levels.
    fn displacement_of(&self, _action: &[f64]) -> Option<([f64; 3], [f64; 3], f64)> {
        None
    }
    /// The episode's outcome given the constraint kinds the world's own functions found
    /// violated; an error names a kind the scene kind does not have.
    fn outcome(&self, violations: &[String]) -> Result<Self::Outcome, OutsideError>;
}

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
    /// A violated constraint kind the world's scene kind does not have.
    #[error("`{kind}` is not a constraint kind of {world}; its kinds: {known}")]
    UnknownConstraint {
        /// The kind given.
        kind: String,
        /// The scene kind's world ("an arm world", "the table").
        world: &'static str,
        /// Its constraint kinds.
        known: String,
    },
    /// A recorded feature the world's first observation cannot give (an object it does not
    /// report).
    #[error("recording: {0}")]
    Record(#[source] super::label::LabelError),
    /// `write_dataset` of a run that was not recording.
    #[error("the run records no dataset: call record(...) before the first episode")]
    NotRecording,
    /// A dataset that could not be written.
    #[error("cannot write the dataset {path}: {error}")]
    Dataset {
        /// Where.
        path: PathBuf,
        /// Why.
        error: String,
    },
    /// A serve outcome the world's kind has not.
    #[error(
        "`{0}` is not a serve outcome of this world (the table's: scored, conceded, stopped, other)"
    )]
    UnknownServe(String),
    /// `torques` on a world whose command is task-space.
    #[error(
        "the scene's `outside.command.level` is task_space: the world's controller makes the torques"
    )]
    NotTorque,
}

/// A tree controlling an outside world, and the episodes it has finished.
pub struct OutsideRun<W: OutsideWorld = ObservedArm> {
    tree: PathBuf,
    scene: PathBuf,
    controller: Controller<W>,
    world: W,
    episodes: Vec<Episode<(), W::Outcome>>,
    /// The episode under way: its index in the run and its seed, as the world gives them.
    current: Option<(usize, u64)>,
    /// Each finished episode's tick log, if kept.
    tick_logs: Vec<TickRecorder>,
    /// What dataset frames record, if the run records them ([`OutsideRun::record`]).
    recording: Option<Recording>,
    /// The episode's frames being recorded.
    labeller: Option<Labeller<W>>,
    /// The tree's action and condition leaves, pre-order (who acted, for a frame's label).
    leaves: Vec<usize>,
    /// The episodes that gave no result (index, why): the report counts them as failed.
    errors: Vec<(usize, super::EpisodeError)>,
    started: std::time::Instant,
}

/// What an outside run's dataset records: the features beyond the scene's own and those the
/// tree's learned leaves observe, and the DAgger expert that labels the frames, if any.
struct Recording {
    features: Vec<String>,
    expert: Option<Dagger>,
}

impl<W: OutsideWorld> OutsideRun<W> {
    /// The tree at `tree` against the world `scene` describes (a scene file with `outside:`),
    /// with `overrides` (`--world KEY=VALUE`) on top. The tree's own `world:` settings apply
    /// over the scene; its `scene:` is replaced by `scene`.
    pub fn open(tree: &Path, scene: &Path, overrides: &[String]) -> Result<Self, LoadErrors> {
        let (mut plan, kind) = super::plan_tree(tree)?;
        if kind.name() != W::KIND {
            return Err(file_error(
                tree,
                format!(
                    "this world from outside runs {} trees; this tree's task is of kind `{}`",
                    W::KIND,
                    kind.name()
                ),
            ));
        }
        let scene_path = std::path::absolute(scene).unwrap_or_else(|_| scene.to_path_buf());
        point_at(&mut plan, &scene_path);
        let (world, registry) = W::open(&plan, overrides)?;
        let controller = Controller::new(plan, registry).map_err(|e| match e {
            super::ControlError::Build(e) => e,
            other => file_error(tree, other.to_string()),
        })?;
        let plan = controller.plan();
        let leaves = (0..plan.nodes.len())
            .filter(|&i| {
                matches!(
                    plan.nodes[i].class,
                    NodeClass::Action | NodeClass::Condition
                )
            })
            .collect();
        Ok(OutsideRun {
            tree: tree.to_path_buf(),
            scene: scene.to_path_buf(),
            controller,
            world,
            episodes: Vec::new(),
            current: None,
            tick_logs: Vec::new(),
            recording: None,
            labeller: None,
            leaves,
            errors: Vec::new(),
            started: std::time::Instant::now(),
        })
    }

    /// Records a dataset frame each control period from the next episode on, as `run-tree
    /// --record` does in arbor's world: the scene's recorded features, those the tree's learned
    /// leaves observe and `features`, then the action and the leaf that acted. With `expert`
    /// (a tree file and β) the frames are labelled with that tree's action, ticked in shadow
    /// on the same observation (DAgger), and with probability β each period its command is
    /// the one the world gets. Refused: a feature the scene kind has not, an expert of another
    /// task or whose leaves do not build here.
    pub fn record(
        &mut self,
        features: &[String],
        expert: Option<(&Path, f64)>,
    ) -> Result<(), LoadErrors> {
        let mut names = crate::skills::observed_features(self.controller.plan());
        for name in features {
            // Parsed here; read once at the first observation (an object the world does not
            // report is refused there, not recorded as NaN).
            W::feature(name, &self.world.layout())
                .map_err(|e| file_error(&self.tree, format!("recorded feature `{name}`: {e}")))?;
            if !names.contains(name) {
                names.push(name.clone());
            }
        }
        let expert = match expert {
            Some((path, mix)) => {
                let (mut plan, _) = super::plan_tree(path)?;
                if plan.task != self.controller.plan().task {
                    return Err(file_error(
                        path,
                        format!(
                            "the expert's task {:?} is not the run's {:?}",
                            plan.task,
                            self.controller.plan().task
                        ),
                    ));
                }
                if !(0.0..=1.0).contains(&mix) {
                    return Err(file_error(
                        path,
                        format!("the expert's mix β = {mix} is not a probability in [0, 1]"),
                    ));
                }
                plan.world = self.controller.plan().world.clone();
                plan.build(self.controller.registry())?;
                Some(Dagger {
                    plan: std::sync::Arc::new(plan),
                    mix,
                })
            }
            None => None,
        };
        self.recording = Some(Recording {
            features: names,
            expert,
        });
        Ok(())
    }

    /// Writes the recorded episodes' frames (the successful ones, or `all`) as a LeRobot v3.0
    /// folder or one `.npz` at `path`, whole or not at all; what it wrote, in a line.
    pub fn write_dataset(
        &mut self,
        path: &Path,
        format: DatasetFormat,
        all: bool,
    ) -> Result<String, OutsideError> {
        let rec = self.recording.as_ref().ok_or(OutsideError::NotRecording)?;
        let fail = |error: String| OutsideError::Dataset {
            path: path.to_path_buf(),
            error,
        };
        let spec = crate::learn::dataset_spec(
            &self.world,
            &rec.features,
            1.0 / self.world.period_s(),
            self.world.robot_name(),
        )
        .map_err(|e| fail(e.to_string()))?;
        let kept: Vec<_> = (self.episodes.iter())
            .filter(|e| e.success || all)
            .filter_map(|e| e.frames.clone())
            .collect();
        let frames: usize = kept.iter().map(|e| e.len()).sum();
        match format {
            DatasetFormat::Lerobot => crate::record::dataset::write_lerobot(path, &spec, &kept),
            DatasetFormat::Npz => crate::record::dataset::write_npz(path, &spec, &kept),
        }
        .map_err(|e| fail(e.to_string()))?;
        Ok(format!(
            "dataset: {} ({} episodes, {frames} frames)",
            path.display(),
            kept.len()
        ))
    }

    /// The tree.
    pub fn plan(&self) -> &Plan {
        self.controller.plan()
    }

    /// The world's view as arbor sees it now (an arm's tool, objects and command; a table's
    /// puck and mallet).
    pub fn view(&self) -> &W {
        &self.world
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
        self.world
            .reset(obs)
            .map_err(|error| OutsideError::Observation { tick: 0, error })?;
        self.controller.reset(&mut self.world)?;
        self.labeller = match &self.recording {
            Some(r) => Some(
                Labeller::new(
                    self.controller.plan(),
                    self.controller.registry(),
                    &r.features,
                    r.expert.as_ref(),
                    &self.world,
                    seed,
                )
                .map_err(OutsideError::Record)?,
            ),
            None => None,
        };
        self.current = Some((episode, seed));
        Ok(())
    }

    /// One control period: takes in the observation, ticks the tree once (while it runs) and
    /// gives back the world's action. After the tree has finished, the action holds the arm
    /// still, as the tree's last command left it.
    pub fn act(&mut self, obs: &Observation) -> Result<Vec<f64>, OutsideError> {
        let tick = self.world.ticks();
        OutsideWorld::observe(&mut self.world, obs)
            .map_err(|error| OutsideError::Observation { tick, error })?;
        let ticks = self.controller.status() == Some(Status::Running) && self.current.is_some();
        let label = self.labeller.as_mut().filter(|_| ticks);
        let t_s = (tick as f64 * self.world.period_s()) as f32;
        let status = match label {
            Some(l) => {
                l.before(&mut self.world);
                let s = self.controller.act(&mut self.world)?;
                let running = self.controller.deepest_running(&self.leaves);
                l.after(&mut self.world, running, t_s);
                s
            }
            None => self.controller.act(&mut self.world)?,
        };
        Ok(self.world.finish_period(status == Status::Running))
    }

    /// The status changes of the episode from the `from`-th on (kept with
    /// [`OutsideRun::keep_tick_log`]): node path, from, to.
    pub fn changes_since(&mut self, from: usize) -> Vec<(String, String, String)> {
        let changes = self.controller.changes_since(from);
        let plan = self.controller.plan();
        changes
            .iter()
            .map(|t| {
                (
                    plan.nodes[t.node as usize].path.clone(),
                    format!("{:?}", t.from).to_uppercase(),
                    format!("{:?}", t.to).to_uppercase(),
                )
            })
            .collect()
    }

    /// Torque level, any world: the arm's joint torques for the observation's joint state,
    /// one physics step of `dt_s` on.
    pub fn torques_of(&mut self, obs: &Observation, dt_s: f64) -> Result<Vec<f64>, OutsideError> {
        let tick = self.world.ticks();
        match self.world.joint_torques(obs, dt_s) {
            None => Err(OutsideError::NotTorque),
            Some(r) => r.map_err(|error| OutsideError::Observation { tick, error }),
        }
    }

    /// The tree's status now (`None` before the first reset).
    pub fn status(&self) -> Option<Status> {
        self.current?;
        self.controller.status()
    }

    /// Ends the episode as the world's referee judged it (`success`, and `detail`: what it
    /// checked): a tree still running is halted, once. Nothing happens without an episode.
    pub fn close(&mut self, success: bool, detail: &str) {
        self.close_judged(success, detail, &[])
            .expect("no constraint kinds given");
    }

    /// Records episode `index` as giving no result, for `why` (its setup failed, the world
    /// refused it, its tree or observation failed midway); an episode under way is dropped
    /// unjudged. The report lists it and counts it as failed; the run may go on.
    pub fn give_up(&mut self, index: usize, why: String) {
        if self.current.take().is_some() {
            // Its tree is halted now, its leaves told once; nothing of it is recorded.
            let _ = self.controller.close(&mut self.world);
            self.labeller = None;
        }
        self.errors.push((index, super::EpisodeError::Failed(why)));
    }

    /// [`OutsideRun::close`], with the constraint kinds the world's own functions found
    /// violated in the episode (the table's `joint_position`, `joint_velocity`,
    /// `ee_position`); an unknown kind is refused and the episode stays open.
    pub fn close_judged(
        &mut self,
        success: bool,
        detail: &str,
        violations: &[String],
    ) -> Result<(), OutsideError> {
        self.close_served(success, detail, violations, &[])
    }

    /// [`OutsideRun::close_judged`], with how each serve ended as the world's referee saw it
    /// (`scored`, `conceded`, …), for the report's serve counts.
    pub fn close_served(
        &mut self,
        success: bool,
        detail: &str,
        violations: &[String],
        serves: &[String],
    ) -> Result<(), OutsideError> {
        let mut outcome = self.world.outcome(violations)?;
        W::with_serves(&mut outcome, serves)?;
        let Some((index, seed)) = self.current.take() else {
            return Ok(());
        };
        let status = self
            .controller
            .close(&mut self.world)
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
        let ticks = self.world.ticks();
        let frames = self.labeller.take().map(|l| l.finish(index, seed, success));
        self.episodes.push(Episode {
            index,
            seed,
            success,
            status,
            ticks,
            sim_s: ticks as f64 * self.world.period_s(),
            leaf_outcomes,
            goal_detail: format!("{}: {detail}", self.world.world_name()),
            failed: (!success).then(|| format!("the world's own check ({detail}) was false")),
            final_positions: self.world.final_positions(),
            outcome,
            trace: None,
            tick_log: None,
            tick_hashes: Vec::new(),
            recordings: Vec::new(),
            active_leaf: Vec::new(),
            frames,
            actions_refused: self.world.refused_actions(),
            diagnostics: Vec::new(),
        });
        Ok(())
    }

    /// The index the next episode takes by default: one past the last finished.
    pub fn next_episode(&self) -> usize {
        self.episodes.last().map_or(0, |e| e.index + 1)
    }

    /// Episodes finished so far.
    pub fn episodes(&self) -> &[Episode<(), W::Outcome>] {
        &self.episodes
    }

    /// The report of the episodes finished so far, as `run-tree` writes it; `seed` is the
    /// run's (the world's) seed. The JSON also names the world and the scene file.
    pub fn report(&self, seed: u64) -> Report {
        let summary = Summary {
            requested: self.episodes.len() + self.errors.len(),
            errors: &self.errors,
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
            "outside": self.world.world_name(),
            "scene": self.scene.display().to_string(),
            "level": self.world.level_name(),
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

impl OutsideRun<ObservedArm> {
    /// Torque level: the arm's joint torques for the observation's joint state, one physics
    /// step of `dt_s` on.
    pub fn torques(&mut self, obs: &Observation, dt_s: f64) -> Result<Vec<f64>, OutsideError> {
        if self.world.outside().command.level != Level::Torque {
            return Err(OutsideError::NotTorque);
        }
        let tick = self.world.ticks();
        self.world
            .torques(obs, dt_s)
            .map_err(|error| OutsideError::Observation { tick, error })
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
