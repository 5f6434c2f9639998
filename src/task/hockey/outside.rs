//! An air-hockey table arbor does not simulate: the Air Hockey Challenge's MuJoCo env, another
//! simulator, or a real table's state stream. The scene file's `outside:` section says where
//! each of the world's observations is (a key and the indices into its array: the puck's
//! position and velocity, the arm's joint positions and velocities), where the observation's
//! frame is on the table, and what the world takes back. [`ObservedTable`] is the
//! [`HockeyView`] of such a world: each control period it takes in one observation, the tree's
//! leaves read it exactly as they read arbor's own table, and their mallet command goes through
//! the same control layer (IK, the interpolator, the limiter, the safety filter), whose limited
//! joint reference at the period's end is the world's action: desired joint positions then
//! joint velocities (the challenge's `[q; dq]`, its cubic interpolating toward them).
//!
//! Frames and units: the observation's positions are in a frame translated from the table's
//! (centre of the playing area, x toward the opponent) to `frame_origin`, without rotation (the
//! challenge's robot frame: its base at (−1.51, 0)); m, m/s, rad, rad/s. Every observed puck
//! must lie on the table, so a wrong origin or index is refused on the first observation.

use std::sync::Arc;

use nalgebra::Vector2;
use serde::Deserialize;

use super::mallet::MalletControl;
use super::{HockeyCommand, HockeyConfig, HockeyView};
use crate::robot::{Model, REACHED_M};
use crate::task::observed::{Observation, ObservationError, pick};
use crate::task::{PuckModel, TaskError};
use crate::util::Checker;

/// How far past an end rim a puck in the goal mouth is observed, m.
const GOAL_DEPTH_M: f64 = 0.1;

/// The `outside:` section of a hockey scene file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableOutside {
    /// The world's name, for reports ("Air Hockey Challenge 3dof-hit").
    pub world: String,
    /// Where the observation frame's origin is in the table frame, m (the challenge's robot
    /// base: [−1.51, 0]).
    pub frame_origin: [f64; 2],
    /// Where each observed quantity is.
    pub observation: TableKeys,
    /// What the world takes back.
    pub command: TableCommand,
}

/// Where each observed quantity is in the observation.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableKeys {
    /// The puck's centre (x, y), m.
    pub puck_position: Indexed,
    /// The puck's velocity (x, y), m/s.
    pub puck_velocity: Indexed,
    /// The arm's joint positions, rad, in the robot model's joint order.
    pub joint_positions: Indexed,
    /// The arm's joint velocities, rad/s.
    pub joint_velocities: Indexed,
}

/// Values `index` of the observation's array `key`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Indexed {
    /// The observation key.
    pub key: String,
    /// Indices into its array, from 0.
    pub index: Vec<usize>,
}

/// The world's command.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableCommand {
    /// The command's level.
    pub level: TableLevel,
}

/// The level a hockey command leaves arbor at.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TableLevel {
    /// The joint reference at the end of the control period: the desired joint positions,
    /// then the desired joint velocities, which the world's own joint controller tracks.
    JointReference,
}

impl TableLevel {
    /// The level as the scene file writes it.
    pub fn name(self) -> &'static str {
        match self {
            TableLevel::JointReference => "joint_reference",
        }
    }
}

impl TableOutside {
    /// Every observation key the section maps, sorted, each once.
    pub fn keys(&self) -> Vec<String> {
        let o = &self.observation;
        let mut k: Vec<String> = [
            &o.puck_position,
            &o.puck_velocity,
            &o.joint_positions,
            &o.joint_velocities,
        ]
        .iter()
        .map(|i| i.key.clone())
        .collect();
        k.sort();
        k.dedup();
        k
    }

    /// Checks the section: the origin is finite, each quantity has as many indices as it has
    /// components (two for the puck, one a joint for the arm).
    pub(super) fn check(&self, c: &mut Checker, joints: usize) {
        c.finite_all("frame_origin", &self.frame_origin);
        c.under("observation", |c| {
            let o = &self.observation;
            for (field, i, n) in [
                ("puck_position", &o.puck_position, 2),
                ("puck_velocity", &o.puck_velocity, 2),
                ("joint_positions", &o.joint_positions, joints),
                ("joint_velocities", &o.joint_velocities, joints),
            ] {
                if i.index.len() != n {
                    c.fail(
                        &format!("{field}.index"),
                        format!("{} indices; expected {n}", i.index.len()),
                    );
                }
                if i.key.is_empty() {
                    c.fail(&format!("{field}.key"), "an observation key, not empty");
                }
            }
        });
    }
}

/// The table's view of a world from outside, one observation at a time.
pub struct ObservedTable {
    config: HockeyConfig,
    outside: TableOutside,
    model: Arc<Model>,
    /// The control layer, made afresh from each episode's first observation, so its reference
    /// starts where the world's arm stands.
    arm: MalletControl,
    puck_model: PuckModel,
    q: Vec<f64>,
    qd: Vec<f64>,
    puck: (Vector2<f64>, Vector2<f64>),
    ticks: u64,
    substeps: usize,
    /// Learned actions the policy guard refused.
    pub(crate) actions_refused: u64,
    commands_refused: u64,
}

impl ObservedTable {
    /// The view of the world `config` (a hockey scene with `outside:`) describes, arbor's
    /// `model` of its arm.
    pub fn new(config: &HockeyConfig, model: Arc<Model>) -> Result<ObservedTable, TaskError> {
        let outside = config.outside.clone().ok_or_else(|| {
            TaskError::Config("the scene has no `outside:` section (docs/worlds.md)".into())
        })?;
        let (base, mallet) = config.base_and_mallet(&model)?;
        let arm = MalletControl::new(config, model.clone(), base, mallet)?;
        let substeps = (1.0 / (config.control_hz * config.sim.dt_s))
            .round()
            .max(1.0) as usize;
        Ok(ObservedTable {
            config: config.clone(),
            outside,
            model,
            arm,
            puck_model: config.puck_model(),
            q: config.q0.to_vec(),
            qd: vec![0.0; config.q0.len()],
            puck: (Vector2::zeros(), Vector2::zeros()),
            ticks: 0,
            substeps,
            actions_refused: 0,
            commands_refused: 0,
        })
    }

    /// The robot's name in arbor's model of it (a dataset's `robot_type`).
    pub fn robot_name(&self) -> &str {
        &self.model.name
    }

    /// The scene file's `ros2:` section, if it has one.
    pub fn ros2(&self) -> Option<&crate::ros2::Ros2Settings> {
        self.config.ros2.as_ref()
    }

    /// The scene file's `outside:` section.
    pub fn outside(&self) -> &TableOutside {
        &self.outside
    }

    /// Starts an episode at the world's first observation: the control layer holds the arm
    /// where it stands.
    pub fn reset(&mut self, obs: &Observation) -> Result<(), ObservationError> {
        self.read(obs)?;
        let mut start = self.config.clone();
        start.q0 = self.q.clone();
        let (base, mallet) = start
            .base_and_mallet(&self.model)
            .expect("the model was checked when the view was made");
        self.arm = MalletControl::new(&start, self.model.clone(), base, mallet)
            .expect("the control layer was made from this scene before");
        self.ticks = 0;
        self.actions_refused = 0;
        self.commands_refused = 0;
        Ok(())
    }

    /// Takes in one control period's observation.
    pub fn observe(&mut self, obs: &Observation) -> Result<(), ObservationError> {
        self.read(obs)
    }

    fn read(&mut self, obs: &Observation) -> Result<(), ObservationError> {
        let o = &self.outside.observation;
        let get = |i: &Indexed, what: &str| pick(obs, &i.key, &i.index, what);
        let p = get(&o.puck_position, "the puck's position")?;
        let v = get(&o.puck_velocity, "the puck's velocity")?;
        let q = get(&o.joint_positions, "the arm's joint positions")?;
        let qd = get(&o.joint_velocities, "the arm's joint velocities")?;
        let origin = Vector2::new(self.outside.frame_origin[0], self.outside.frame_origin[1]);
        let p = Vector2::new(p[0], p[1]) + origin;
        // A puck off the table means the frame or the indices are wrong: it may be in a goal
        // mouth (up to 10 cm past the end rims), or pressed a centimetre into a rim.
        let hx = self.config.table_size[0] / 2.0 + GOAL_DEPTH_M;
        let hy = self.config.table_size[1] / 2.0 + 0.01;
        if p.x.abs() > hx || p.y.abs() > hy {
            return Err(ObservationError::OffTable {
                key: o.puck_position.key.clone(),
                what: "the puck's position".into(),
                x: p.x,
                y: p.y,
                bound: format!("the table's |x| ≤ {hx:.3}, |y| ≤ {hy:.3}"),
            });
        }
        self.puck = (p, Vector2::new(v[0], v[1]));
        self.q = q;
        self.qd = qd;
        Ok(())
    }

    /// Ends the control period: an arm the tree left uncommanded comes to rest, and the
    /// control layer's reference is advanced over the period at the world's physics step.
    /// The world's action: the reference's joint positions then velocities at the period's
    /// end.
    pub fn advance(&mut self) -> Vec<f64> {
        self.arm.begin_period();
        for _ in 0..self.substeps {
            self.arm.pd.advance(&self.model, self.config.sim.dt_s);
        }
        self.ticks += 1;
        let (q, qd, _) = self.arm.pd.reference();
        q.iter().chain(qd).copied().collect()
    }

    /// Control periods taken in so far this episode.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The puck's centre, table frame, as last observed.
    pub fn observed_puck(&self) -> Vector2<f64> {
        self.puck.0
    }

    /// Mallet commands refused (non-finite), this episode.
    pub fn commands_refused(&self) -> u64 {
        self.commands_refused
    }

    /// The control layer's command state.
    pub fn command_state(&self) -> HockeyCommand {
        self.arm.command_state()
    }

    /// Puts back a command state taken by [`ObservedTable::command_state`].
    pub fn restore_command(&mut self, c: &HockeyCommand) {
        self.arm.restore_command(c);
    }
}

impl HockeyView for ObservedTable {
    fn now(&self) -> f64 {
        self.ticks as f64 * self.control_dt_s()
    }
    fn control_dt_s(&self) -> f64 {
        self.config.sim.dt_s * self.substeps as f64
    }
    fn config(&self) -> &HockeyConfig {
        &self.config
    }
    fn puck_model(&self) -> &PuckModel {
        &self.puck_model
    }
    fn puck_in_play(&self) -> bool {
        true
    }
    fn puck_position(&self) -> Vector2<f64> {
        self.puck.0
    }
    fn puck_velocity(&self) -> Vector2<f64> {
        self.puck.1
    }
    fn puck_estimate(&self) -> (Vector2<f64>, Vector2<f64>) {
        self.puck
    }
    fn home(&self) -> Vector2<f64> {
        self.arm.home
    }
    fn mallet_position(&self) -> Vector2<f64> {
        self.arm.mallet_pose(&self.q).xy()
    }
    fn mallet_velocity(&self) -> Vector2<f64> {
        self.arm.mallet_velocity(&self.q, &self.qd)
    }
    fn joints(&self) -> (Vec<f64>, Vec<f64>) {
        (self.q.clone(), self.qd.clone())
    }
    fn mallet_reference(&self) -> (Vector2<f64>, Vector2<f64>) {
        self.arm.mallet_ref
    }
    fn contact_distance(&self) -> f64 {
        self.config.mallet_radius + self.config.puck_radius
    }
    fn workspace(&self) -> ([f64; 2], f64) {
        self.arm.workspace()
    }
    fn reaches(&self, p: &Vector2<f64>) -> bool {
        self.arm.mallet_reach(p).1 < REACHED_M
    }
    fn mallet_reach(&self, p: &Vector2<f64>) -> (Vector2<f64>, f64) {
        self.arm.mallet_reach(p)
    }
    fn mallet_ik(&self, p: &Vector2<f64>, seed: Option<&[f64]>) -> Vec<f64> {
        self.arm.mallet_ik(p, seed)
    }
    fn joint_rate_limits(&self) -> (Vec<f64>, Vec<f64>) {
        self.arm.joint_rate_limits()
    }
    fn command_mallet(&mut self, p: Vector2<f64>, v: Vector2<f64>) -> f64 {
        let (q, qd, off) = self.arm.solve_mallet(p, v);
        self.arm.commanded = true;
        if !self.arm.pd.set_command(&q, &qd) {
            self.commands_refused += 1;
        }
        off
    }
}
