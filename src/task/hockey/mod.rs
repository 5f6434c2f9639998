//! The air-hockey scene of seed 002 (the Air Hockey Challenge's 3-DoF task): the table with its
//! rims and goals, a puck sliding on air, and the planar arm holding a mallet under the
//! challenge's joint control chain. Tasks `hit` (a resting puck into the opponent's goal),
//! `defend` (stop an incoming puck in the own half) and `play` (a server sends pucks from the
//! defend distribution, one after another). Constraint violations are counted as the challenge
//! counts them. Numbers from `shared/reference/air-hockey.md`; world frame = table frame.

mod config;
mod referee;

pub use config::{HockeyConfig, HockeyTask};
pub use referee::{ServeOutcome, VIOLATION_KINDS};

use std::sync::Arc;

use nalgebra::{Isometry3, Vector2, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::TaskError;
use super::puck::PuckModel;
use crate::control::JointPd;
use crate::robot::{Frame, Model, PositionIk, REACHED_M};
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
    pub q: Vec<[f64; 3]>,
    /// Joint velocities, measured.
    pub qd: Vec<[f64; 3]>,
    /// Joint position and velocity limits (the model's).
    pub q_limit: [f64; 3],
    /// Joint velocity limits.
    pub qd_limit: [f64; 3],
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
    model: Arc<Model>,
    robot: RobotId,
    base: Isometry3<f64>,
    pd: JointPd,
    ik: PositionIk,
    mallet: Frame,
    puck: ObjectId,
    puck_model: PuckModel,
    config: HockeyConfig,
    substeps: usize,
    ticks: u64,
    rng: ChaCha8Rng,
    /// Violated kinds this episode, and control periods in violation per kind.
    violated: [bool; 3],
    violation_steps: [u64; 3],
    /// The Cartesian reference last commanded (position, velocity).
    mallet_ref: (Vector2<f64>, Vector2<f64>),
    home: Vector2<f64>,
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
    /// A command was set since the last step.
    commanded: bool,
    /// Why the simulation can no longer be trusted, once it happened (see `Scene::fault`).
    fault: Option<super::Fault>,
    /// The scene's faults, if any is on.
    faults: Option<crate::task::FaultState>,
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

    /// Places the next puck: at rest for `hit`, moving toward the own goal otherwise.
    fn serve(&mut self) {
        let c = &self.config;
        let (p, v, w) = match c.task {
            HockeyTask::Hit => {
                let x = self.rng.random_range(c.hit_x[0]..=c.hit_x[1]);
                let y = self.rng.random_range(-c.hit_y..=c.hit_y);
                (Vector2::new(x, y), Vector2::zeros(), 0.0)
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

    /// Puck centre on the table as the leaves and policies know it, m: the truth, unless the
    /// scene's faults add noise or latency; then the observation, brought up to now over its
    /// age (`puck_estimate`).
    pub fn puck_position(&self) -> Vector2<f64> {
        self.puck_estimate().0
    }

    /// Puck velocity as the leaves and policies know it, m/s (`puck_position`'s estimate; the
    /// noise is on the position only).
    pub fn puck_velocity(&self) -> Vector2<f64> {
        self.puck_estimate().1
    }

    /// The standard deviation of the observed puck position, m (the sensor's specification:
    /// the scene's `faults.obs_noise_m`, 0 for an exact one).
    pub fn observation_noise_m(&self) -> f64 {
        self.faults.as_ref().map_or(0.0, |f| f.faults.obs_noise_m)
    }

    /// How old the puck observation is, s (the sensor's specification: the scene's
    /// `faults.latency_periods` control periods, 0 for a fresh one).
    pub fn observation_age_s(&self) -> f64 {
        let periods = self.faults.as_ref().map_or(0, |f| f.faults.latency_periods);
        periods as f64 * self.control_dt_s()
    }

    /// The puck's position and velocity as the sensor reports them: the truth, unless the
    /// scene's faults add noise or latency.
    pub fn puck_observation(&self) -> (Vector2<f64>, Vector2<f64>) {
        match self.observed_puck() {
            Some(o) => (
                Vector2::new(o[0].translation.x, o[0].translation.y),
                Vector2::new(o[1].translation.x, o[1].translation.y),
            ),
            None => (self.true_puck_position(), self.true_puck_velocity()),
        }
    }

    /// The puck's position and velocity now, estimated from the observation by running the
    /// puck model (damping, rim bounces) over the observation's age; the observation itself
    /// when it is fresh. A robot whose camera lags does this rather than meet the puck where it
    /// was; a touch of the mallet's within the age is not foreseen (the next frames show it).
    pub fn puck_estimate(&self) -> (Vector2<f64>, Vector2<f64>) {
        let (p, v) = self.puck_observation();
        let age = self.observation_age_s();
        if age == 0.0 {
            return (p, v);
        }
        let dt = age / (age / 0.002).ceil();
        // Half a step short of the age, so rounding cannot add a step past it.
        self.puck_model
            .predict(p, v, dt, age - dt / 2.0)
            .last()
            .map_or((p, v), |s| (s.p, s.v))
    }

    fn observed_puck(&self) -> Option<&[Isometry3<f64>]> {
        let f = self.faults.as_ref()?;
        (f.faults.perturbs_observations() && f.observed.len() == 2).then_some(&f.observed[..])
    }

    /// Hands this period's true puck state to the faults' observer.
    fn observe(&mut self) {
        let (p, v) = (self.true_puck_position(), self.true_puck_velocity());
        if let Some(f) = self.faults.as_mut() {
            // The velocity rides in a pose's translation so it is delayed with the position.
            let truth = vec![
                Isometry3::translation(p.x, p.y, 0.01),
                Isometry3::translation(v.x, v.y, 0.0),
            ];
            f.observe(truth, 1);
        }
    }

    /// Puck centre on the table, m, true.
    pub fn true_puck_position(&self) -> Vector2<f64> {
        let p = self.world.object_pose(self.puck).translation.vector;
        Vector2::new(p.x, p.y)
    }

    /// Puck velocity, m/s, true.
    pub fn true_puck_velocity(&self) -> Vector2<f64> {
        let (v, _) = self.world.object_velocity(self.puck);
        Vector2::new(v.x, v.y)
    }

    /// Puck spin, rad/s.
    pub fn puck_spin(&self) -> f64 {
        self.world.object_velocity(self.puck).1.z
    }

    fn mallet_pose(&self, q: &[f64]) -> Vector3<f64> {
        self.model
            .frame_pose(&self.model.forward(&self.base, q), &self.mallet)
            .translation
            .vector
    }

    /// Mallet centre, measured, m.
    pub fn mallet_position(&self) -> Vector2<f64> {
        let p = self.mallet_pose(&self.world.robot_state(self.robot).q);
        Vector2::new(p.x, p.y)
    }

    /// Mallet velocity, measured, m/s.
    pub fn mallet_velocity(&self) -> Vector2<f64> {
        let s = self.world.robot_state(self.robot);
        let poses = self.model.forward(&self.base, &s.q);
        let j = self.model.frame_jacobian(&poses, &self.mallet);
        let v = j * nalgebra::DVector::from_column_slice(&s.qd);
        Vector2::new(v[0], v[1])
    }

    /// The mallet's home (its start point), m.
    pub fn home(&self) -> Vector2<f64> {
        self.home
    }

    /// The Cartesian reference last commanded: position and velocity.
    pub fn mallet_reference(&self) -> (Vector2<f64>, Vector2<f64>) {
        self.mallet_ref
    }

    /// Gap between the mallet's and the puck's collision shapes, m (0 in contact).
    pub fn mallet_puck_gap(&self) -> f64 {
        let last = self.model.dof() - 1;
        self.world.link_distance(self.robot, last, self.puck)
    }

    /// Mallet radius plus puck radius: centre distance at contact, m.
    pub fn contact_distance(&self) -> f64 {
        self.config.mallet_radius + self.config.puck_radius
    }

    /// Where the mallet centre may be commanded: the challenge's table constraint (x above
    /// −0.926, |y| below 0.471) shrunk by 2 cm for tracking error (1 cm was overshot once in
    /// 1,000 defends).
    pub fn workspace(&self) -> ([f64; 2], f64) {
        let lx = self.config.table_size[0] / 2.0;
        // The challenge's bound: the mallet centre 0.04815 m inside the home end's rim.
        let x_min = -lx + self.config.mallet_radius + 0.02;
        let y_max = self.config.table_size[1] / 2.0 - self.config.mallet_radius - 0.02;
        ([x_min, -0.05], y_max)
    }

    /// Commands the mallet to be at `p` moving at `v` at the end of the coming control period,
    /// through inverse kinematics; the point is first kept inside [`HockeyEnv::workspace`].
    /// Returns the distance (m) by which the target was out of reach.
    ///
    /// The box's far corners are past the arm's reach: there the reference (what
    /// [`HockeyEnv::mallet_reference`] returns) is the nearest point the arm reaches.
    pub fn command_mallet(&mut self, p: Vector2<f64>, v: Vector2<f64>) -> f64 {
        let ([x_min, x_max], y_max) = self.workspace();
        let (pc, v) = self.brake_before_bounds(p, v, [x_min, -y_max], [x_max, y_max]);
        let seed = self.pd.command().0.to_vec();
        let (sol, qd) = self.ik.solve_with_velocity(
            &self.model,
            &self.base,
            &Vector3::new(pc.x, pc.y, 0.0),
            &Vector3::new(v.x, v.y, 0.0),
            &seed,
        );
        self.set_joint_command(&sol.q, &qd);
        // Out of reach (a corner of the box past the arm's stretch, where a learned leaf may
        // send it), the reference is where the solution puts the mallet: paths planned from
        // it then start where the arm can follow, not at a point no posture reaches.
        let at = if sol.residual > REACHED_M {
            let m = self.mallet_pose(&sol.q);
            Vector2::new(m.x, m.y)
        } else {
            pc
        };
        self.mallet_ref = (at, v);
        sol.residual + (pc - p).norm()
    }

    /// Keeps a mallet command inside the box [lo, hi]: toward each side it may not move faster
    /// than a stop at [`BOUND_BRAKE`] allows before the side, and on a side it slides along it.
    /// Leaves' paths may bulge toward a bound; without this a mallet arriving at speed would
    /// overshoot it by more than the margin.
    fn brake_before_bounds(
        &self,
        p: Vector2<f64>,
        v: Vector2<f64>,
        lo: [f64; 2],
        hi: [f64; 2],
    ) -> (Vector2<f64>, Vector2<f64>) {
        let prev = self.mallet_ref.0;
        let dt = 1.0 / self.config.control_hz;
        let (mut p, mut v) = (p, v);
        for k in 0..2 {
            for (bound, s) in [(hi[k], 1.0), (lo[k], -1.0)] {
                // The point advances toward the side no faster than it could still stop, and
                // arrives with the velocity it can stop from in the room left.
                let room = ((bound - prev[k]) * s).max(0.0);
                let step_max = (dt * (2.0 * BOUND_BRAKE * room).sqrt()).min(room);
                if (p[k] - prev[k]) * s > step_max {
                    p[k] = prev[k] + s * step_max;
                }
                let left = ((bound - p[k]) * s).max(0.0);
                let allowed = (2.0 * BOUND_BRAKE * left).sqrt();
                if v[k] * s > allowed {
                    v[k] = s * allowed;
                }
            }
            if p[k] <= lo[k] || p[k] >= hi[k] {
                p[k] = p[k].clamp(lo[k], hi[k]);
                v[k] = 0.0;
            }
        }
        (p, v)
    }

    /// The control layer's command state: the joint controller, the Cartesian reference and
    /// whether a command was set this period.
    pub fn command_state(&self) -> HockeyCommand {
        HockeyCommand {
            pd: self.pd.clone(),
            mallet_ref: self.mallet_ref,
            commanded: self.commanded,
        }
    }

    /// Puts back a command state taken by [`HockeyEnv::command_state`].
    pub fn restore_command(&mut self, c: &HockeyCommand) {
        self.pd = c.pd.clone();
        self.mallet_ref = c.mallet_ref;
        self.commanded = c.commanded;
    }

    /// Commands joint positions and velocities for the end of the coming control period. A
    /// non-finite command is refused and counted; the last one is held.
    pub fn set_joint_command(&mut self, q: &[f64], qd: &[f64]) -> bool {
        self.commanded = true;
        if self.faults.as_ref().is_some_and(|f| f.drop_now) {
            // Lost on the way: the controller keeps the last command.
            return true;
        }
        let ok = self.pd.set_command(q, qd);
        if !ok {
            self.commands_refused += 1;
            if self.fault.is_none() && !q.iter().chain(qd).all(|x| x.is_finite()) {
                self.fault = Some(super::Fault::Command(format!(
                    "non-finite joint command q={q:?} q̇={qd:?} at t = {:.3} s",
                    self.now()
                )));
            }
        }
        ok
    }

    /// The point nearest `p` the arm reaches (from the last command's joints), and how far
    /// that is from `p`, m.
    pub fn mallet_reach(&self, p: &Vector2<f64>) -> (Vector2<f64>, f64) {
        let sol = self.ik.solve(
            &self.model,
            &self.base,
            &Vector3::new(p.x, p.y, 0.0),
            self.pd.command().0,
        );
        let m = self.mallet_pose(&sol.q);
        (Vector2::new(m.x, m.y), sol.residual)
    }

    /// Whether the arm reaches `p` (from the last command's joints).
    pub fn reaches(&self, p: &Vector2<f64>) -> bool {
        self.mallet_reach(p).1 < REACHED_M
    }

    /// The joints that put the mallet at `p` (from the last command's joints).
    pub fn mallet_ik(&self, p: &Vector2<f64>, seed: Option<&[f64]>) -> Vec<f64> {
        let seed = seed.unwrap_or(self.pd.command().0);
        self.ik
            .solve(&self.model, &self.base, &Vector3::new(p.x, p.y, 0.0), seed)
            .q
    }

    /// Joint velocity and acceleration limits (the model's and the controller's).
    pub fn joint_rate_limits(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.model
                .bodies
                .iter()
                .map(|b| b.limits.velocity)
                .collect(),
            self.config.pd.acceleration_limits.clone(),
        )
    }

    /// Joint positions and velocities, measured.
    pub fn joints(&self) -> (Vec<f64>, Vec<f64>) {
        let s = self.world.robot_state(self.robot);
        (s.q, s.qd)
    }

    /// The joint controller (its reference, limiter counts).
    pub fn controller(&self) -> &JointPd {
        &self.pd
    }

    /// The robot model.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// Advances one control period.
    pub fn step(&mut self) {
        if self.fault.is_some() {
            return;
        }
        if !std::mem::take(&mut self.commanded) {
            // Nobody commanded this period (the tree has finished): come to rest.
            self.pd.stop();
            self.mallet_ref.1 = Vector2::zeros();
        }
        let dt = self.world.dt_s();
        for _ in 0..self.substeps {
            let mut s = match self.world.sound_robot_state(self.robot) {
                Ok(s) => s,
                Err(why) => {
                    self.fault = Some(super::Fault::BlowUp(why.0));
                    return;
                }
            };
            let poses = self.model.forward(&self.base, &s.q);
            let measured = self
                .model
                .frame_pose(&poses, &self.mallet)
                .translation
                .vector;
            let reference = self.mallet_pose(self.pd.reference().0);
            self.worst_tracking_m = self
                .worst_tracking_m
                .max((measured - reference).xy().norm());
            let poses = match self.faults.as_mut() {
                Some(f) if f.faults.joint_noise_rad > 0.0 => {
                    f.add_joint_noise(&mut s.q);
                    self.model.forward(&self.base, &s.q)
                }
                _ => poses,
            };
            let bias = self
                .model
                .bias_torques(&poses, &s.qd, &crate::robot::GRAVITY);
            let mut tau = self.pd.torques(&self.model, &poses, &s.q, &s.qd, &bias, dt);
            if let Some(f) = &self.faults {
                tau *= f.faults.torque_scale;
            }
            self.world.set_joint_torques(self.robot, tau.as_slice());
            self.world.step();
        }
        self.ticks += 1;
        self.fault = self.world.blow_up().map(super::Fault::BlowUp);
        if self.fault.is_some() {
            return;
        }
        if self.faults.is_some() {
            self.observe();
        }
        self.check_constraints();
        self.referee();
        if self.trace.is_some() {
            self.record();
        }
    }

    /// Starts recording a trace for plots.
    pub fn record_trace(&mut self) {
        let q_limit = [0, 1, 2].map(|i| self.model.bodies[i].limits.upper);
        let qd_limit = [0, 1, 2].map(|i| self.model.bodies[i].limits.velocity);
        self.trace = Some(HockeyTrace {
            q_limit,
            qd_limit,
            ..HockeyTrace::default()
        });
        self.record();
    }

    /// The trace recorded so far.
    pub fn trace(&self) -> Option<&HockeyTrace> {
        self.trace.as_ref()
    }

    fn record(&mut self) {
        let t = self.world.time_s();
        let p = self.true_puck_position();
        let m = self.mallet_position();
        let r = self.mallet_ref.0;
        let s = self.world.robot_state(self.robot);
        if let Some(tr) = self.trace.as_mut() {
            tr.t_s.push(t);
            tr.puck.push([p.x, p.y]);
            tr.mallet.push([m.x, m.y]);
            tr.mallet_ref.push([r.x, r.y]);
            tr.q.push([s.q[0], s.q[1], s.q[2]]);
            tr.qd.push([s.qd[0], s.qd[1], s.qd[2]]);
        }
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
        let (r, _) = self.mallet_ref;
        let m = self.mallet_position();
        (Vector3::new(r.x, r.y, 0.0), Vector3::new(m.x, m.y, 0.0))
    }

    fn command_values(&self) -> Vec<f64> {
        let (q, qd) = self.pd.command();
        q.iter().chain(qd).copied().collect()
    }
}

impl super::Scene for HockeyEnv {
    type Config = HockeyConfig;
    type Trace = HockeyTrace;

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
                self.pd.safety().map_or(0.0, |f| f.interventions() as f64),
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

    fn serves(&self) -> Vec<ServeOutcome> {
        self.outcomes.clone()
    }

    fn record_trace(&mut self) {
        HockeyEnv::record_trace(self);
    }

    fn trace(&self) -> Option<&HockeyTrace> {
        HockeyEnv::trace(self)
    }
}
