//! The air-hockey scene of seed 002 (the Air Hockey Challenge's 3-DoF task): the table with its
//! rims and goals, a puck sliding on air, and the planar arm holding a mallet under the
//! challenge's joint control chain. Tasks `hit` (a resting puck into the opponent's goal),
//! `defend` (stop an incoming puck in the own half) and `play` (a server sends pucks from the
//! defend distribution, one after another). Constraint violations are counted as the challenge
//! counts them. Numbers from `shared/reference/air-hockey.md`; world frame = table frame.

mod config;
mod mallet;

use mallet::MalletControl;
mod observe;
mod outside;
mod referee;
mod settings;
mod step;
mod view;

pub use config::{HockeyConfig, HockeyTask, Spatial};
pub use outside::{Indexed, ObservedTable, TableCommand, TableKeys, TableLevel, TableOutside};
pub use referee::{HockeyOutcome, ServeOutcome, VIOLATION_KINDS};
pub use view::HockeyView;

use std::sync::Arc;

use nalgebra::{Vector2, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::TaskError;
use super::puck::PuckModel;
use crate::control::JointPd;
use crate::robot::Model;
use crate::sim::{ObjectId, RobotId, World};

/// What the plots of an air-hockey episode are drawn from, one entry a control period.
#[derive(Clone, Debug, Default)]
pub struct HockeyTrace {
    /// Simulated time, s.
    pub t_s: Vec<f64>,
    /// Puck centre, table frame.
    pub puck: Vec<[f64; 2]>,
    /// Mallet centre, measured.
    pub mallet: Vec<[f64; 2]>,
    /// Mallet reference the leaf commanded.
    pub mallet_ref: Vec<[f64; 2]>,
    /// Joint positions and velocities, measured.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities, measured.
    pub qd: Vec<Vec<f64>>,
    /// Joint position and velocity limits (the model's).
    pub q_limit: Vec<f64>,
    /// Joint velocity limits.
    pub qd_limit: Vec<f64>,
}

/// A snapshot of the air-hockey control layer's command (see [`HockeyEnv::command_state`]).
#[derive(Clone, Debug)]
pub struct HockeyCommand {
    pd: JointPd,
    mallet_ref: (Vector2<f64>, Vector2<f64>),
    commanded: bool,
}

/// An air-hockey scene.
pub struct HockeyEnv {
    world: World,
    robot: RobotId,
    /// The arm's control layer: its model, IK, joint PD chain and Cartesian reference.
    arm: MalletControl,
    puck: ObjectId,
    /// An arm moving in space: its mallet's disc, a kinematic ball kept under the mallet frame.
    disc: Option<ObjectId>,
    puck_model: PuckModel,
    config: HockeyConfig,
    substeps: usize,
    ticks: u64,
    rng: ChaCha8Rng,
    /// Violated kinds this episode, and control periods in violation per kind.
    violated: [bool; 4],
    violation_steps: [u64; 4],
    /// The current serve: its first control period, whether the puck has crossed into the
    /// opponent's half, and the outcomes of finished serves.
    serve_tick: u64,
    crossed: bool,
    outcomes: Vec<ServeOutcome>,
    /// Control periods left before the next serve (play: 1 s), or `None` while one is in play.
    pause: Option<u64>,
    ended: bool,
    trace: Option<HockeyTrace>,
    commands_refused: u64,
    /// Learned actions the policy guard refused.
    pub(crate) actions_refused: u64,
    /// Why the simulation can no longer be trusted, once it happened (see `Scene::fault`).
    fault: Option<super::Fault>,
    /// The scene's faults, if any is on.
    faults: Option<crate::task::FaultState>,
    /// The puck's estimate under a noisy camera (`observe.rs`).
    puck_estimate: Option<observe::PuckEstimate>,
    /// Largest distance between the measured mallet and the reference's, m: what the safety
    /// filter's margin must cover.
    worst_tracking_m: f64,
}

/// Deceleration the mallet is allowed for stopping before a workspace bound, m/s² (the arm
/// reaches about twice this in its worst direction).
const BOUND_BRAKE: f64 = 6.0;

impl HockeyEnv {
    /// Puts the puck at `p` moving at `v` with spin `w` (tests, custom serves).
    pub fn set_puck(&mut self, p: Vector2<f64>, v: Vector2<f64>, w: f64) {
        self.world.set_object_state(
            self.puck,
            &Vector3::new(p.x, p.y, 0.01),
            &Vector3::new(v.x, v.y, 0.0),
            &Vector3::new(0.0, 0.0, w),
        );
    }

    /// Places the next puck: at rest for `hit` and `prepare`, moving toward the own goal
    /// otherwise.
    fn serve(&mut self) {
        let c = &self.config;
        let (p, v, w) = match c.task {
            HockeyTask::Hit => {
                let x = self.rng.random_range(c.hit_x[0]..=c.hit_x[1]);
                let y = self.rng.random_range(-c.hit_y..=c.hit_y);
                // A sliding start draws its speed and heading after the place; a puck at
                // rest draws nothing more (the seeds' episodes stay as they were).
                let v = if c.hit_speed[1] > 0.0 {
                    let s = self.rng.random_range(c.hit_speed[0]..=c.hit_speed[1]);
                    let a = self
                        .rng
                        .random_range(-std::f64::consts::PI..std::f64::consts::PI);
                    Vector2::new(a.cos(), a.sin()) * s
                } else {
                    Vector2::zeros()
                };
                (Vector2::new(x, y), v, 0.0)
            }
            HockeyTask::Prepare => {
                // The side region or the corner, in proportion to their areas; then the point;
                // then the side of the table (the challenge's order of draws).
                let pr = &c.prepare;
                let area = |x: [f64; 2], y: [f64; 2]| (x[1] - x[0]) * (y[1] - y[0]);
                let side = area(pr.side_x, pr.side_y);
                let corner = area(pr.corner_x, pr.corner_y);
                let (rx, ry) = if self.rng.random::<f64>() < side / (side + corner) {
                    (pr.side_x, pr.side_y)
                } else {
                    (pr.corner_x, pr.corner_y)
                };
                let x = self.rng.random_range(rx[0]..=rx[1]);
                let y = self.rng.random_range(ry[0]..=ry[1]);
                let s = if self.rng.random::<bool>() { 1.0 } else { -1.0 };
                (Vector2::new(x, s * y), Vector2::zeros(), 0.0)
            }
            HockeyTask::Defend | HockeyTask::Play => {
                let x = self.rng.random_range(c.defend_x[0]..=c.defend_x[1]);
                let y = self.rng.random_range(-c.defend_y..=c.defend_y);
                let mut speed = self.rng.random_range(c.defend_speed[0]..=c.defend_speed[1]);
                if let Some(f) = self.faults.as_mut()
                    && f.faults.puck_speed_noise > 0.0
                {
                    speed *= (1.0 + f.faults.puck_speed_noise * f.normal()).max(0.0);
                }
                let a = self.rng.random_range(-c.defend_heading..=c.defend_heading);
                let w = self.rng.random_range(-c.defend_spin..=c.defend_spin);
                (
                    Vector2::new(x, y),
                    Vector2::new(-a.cos() * speed, a.sin() * speed),
                    w,
                )
            }
        };
        self.world.set_object_state(
            self.puck,
            &Vector3::new(p.x, p.y, 0.01),
            &Vector3::new(v.x, v.y, 0.0),
            &Vector3::new(0.0, 0.0, w),
        );
        self.serve_tick = self.ticks;
        self.crossed = false;
        self.pause = None;
    }

    /// The control period, s.
    pub fn control_dt_s(&self) -> f64 {
        self.world.dt_s() * self.substeps as f64
    }

    /// Simulated time, s.
    pub fn now(&self) -> f64 {
        self.world.time_s()
    }

    /// Control periods stepped.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The scene's parameters.
    pub fn config(&self) -> &HockeyConfig {
        &self.config
    }

    /// The puck's motion model (for prediction).
    pub fn puck_model(&self) -> &PuckModel {
        &self.puck_model
    }
}

impl super::SceneView for HockeyEnv {
    fn world(&self) -> &World {
        &self.world
    }

    fn robot(&self) -> RobotId {
        self.robot
    }

    fn target_and_actual(&self) -> (Vector3<f64>, Vector3<f64>) {
        let (r, _) = self.arm.mallet_ref;
        let m = self.mallet_position();
        (Vector3::new(r.x, r.y, 0.0), Vector3::new(m.x, m.y, 0.0))
    }

    fn command_values(&self) -> Vec<f64> {
        let (q, qd) = self.arm.pd.command();
        q.iter().chain(qd).copied().collect()
    }
}

impl super::Scene for HockeyEnv {
    type Config = HockeyConfig;
    type Trace = HockeyTrace;
    type Outcome = HockeyOutcome;

    fn build(config: &HockeyConfig, model: Arc<Model>, seed: u64) -> Result<Self, TaskError> {
        config.build(model, seed)
    }

    fn time_s(&self) -> f64 {
        self.now()
    }

    fn control_ticks(&self) -> u64 {
        self.ticks
    }

    fn control_period_s(&self) -> f64 {
        self.control_dt_s()
    }

    fn step_period(&mut self) {
        self.step();
    }

    fn ended(&self) -> bool {
        self.ended
    }

    fn fault(&self) -> Option<&super::Fault> {
        self.fault.as_ref()
    }

    fn diagnostics(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("tracking_error_max_m", self.worst_tracking_m),
            (
                "safety_interventions",
                self.arm
                    .pd
                    .safety()
                    .map_or(0.0, |f| f.interventions() as f64),
            ),
        ]
    }

    fn plays_on(&self) -> bool {
        true
    }

    fn judge(&mut self, _tree_succeeded: bool, _stepped: &mut dyn FnMut(&Self)) -> super::Verdict {
        let p = self.true_puck_position();
        let v = self.true_puck_velocity();
        let detail = format!(
            "puck=({:.3}, {:.3}) v=({:.2}, {:.2}) serves={:?}",
            p.x, p.y, v.x, v.y, self.outcomes
        );
        let success = self.success();
        let want = match self.config.task {
            HockeyTask::Hit => "the puck in the opponent's goal",
            HockeyTask::Defend => "the puck stopped in the own half",
            HockeyTask::Prepare => "the puck stopped in the own half within a hit's width",
            HockeyTask::Play => "no serve conceded and one scored",
        };
        super::Verdict {
            success,
            failed: (!success).then(|| format!("{want} is false (serves {:?})", self.outcomes)),
            detail,
        }
    }

    fn final_positions(&self) -> Vec<(String, [f64; 3])> {
        let p = self.true_puck_position();
        vec![("puck".into(), [p.x, p.y, 0.0])]
    }

    fn violations(&self) -> Vec<&'static str> {
        VIOLATION_KINDS
            .iter()
            .zip(self.violated)
            .filter(|(_, v)| *v)
            .map(|(k, _)| *k)
            .collect()
    }

    fn outcome(&self) -> HockeyOutcome {
        HockeyOutcome {
            violations: super::Scene::violations(self),
            serves: self.outcomes.clone(),
            counted: self.counted_kinds(),
        }
    }

    fn record_trace(&mut self) {
        HockeyEnv::record_trace(self);
    }

    fn trace(&self) -> Option<&HockeyTrace> {
        HockeyEnv::trace(self)
    }
}
