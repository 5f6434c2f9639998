//! The air-hockey scene of seed 002 (the Air Hockey Challenge's 3-DoF task): the table with its
//! rims and goals, a puck sliding on air, and the planar arm holding a mallet under the
//! challenge's joint control chain. Tasks `hit` (a resting puck into the opponent's goal),
//! `defend` (stop an incoming puck in the own half) and `play` (a server sends pucks from the
//! defend distribution, one after another). Constraint violations are counted as the challenge
//! counts them. Numbers from `shared/reference/air-hockey.md`; world frame = table frame.

use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Vector2, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::TaskError;
use super::puck::PuckModel;
use crate::control::{JointPd, PdGains};
use crate::robot::{Frame, Model, PositionIk};
use crate::sim::{ObjectId, RobotId, SimParams, World};

/// Which air-hockey task an episode is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HockeyTask {
    /// A puck at rest in the own half; success: it ends in the opponent's goal.
    #[default]
    Hit,
    /// A puck coming toward the own goal; success: it ends stopped in the own half.
    Defend,
    /// `serves` pucks from the defend distribution, one after another.
    Play,
}

/// The air-hockey scene's parameters. Defaults are the reference's.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HockeyConfig {
    /// The task. Default `hit`.
    pub task: HockeyTask,
    /// Pucks served in a `play` episode. Default 5.
    pub serves: usize,
    /// Robot description. Default `robots/planar_3dof.urdf`.
    pub robot: String,
    /// Base position, m. Default (−1.51, 0, −0.1).
    pub robot_base: [f64; 3],
    /// Start joints, rad. Default [−1.1557, 1.3002, 1.4428] (the mallet at (−0.86, 0)).
    pub q0: [f64; 3],
    /// The mallet frame. Default `mallet`.
    pub mallet_frame: String,
    /// Mallet radius, m. Default 0.04815.
    pub mallet_radius: f64,
    /// Playing area, m. Default 1.948 × 1.038.
    pub table_size: [f64; 2],
    /// Goal width, m. Default 0.25.
    pub goal_width: f64,
    /// Rim thickness, m. Default 0.045.
    pub rim_thickness: f64,
    /// Puck radius, m. Default 0.03165.
    pub puck_radius: f64,
    /// Puck mass, kg. Default 0.01.
    pub puck_mass: f64,
    /// Decay of the puck's x, y and spin velocity, 1/s. Default [0.2125, 0.2562, 0.4].
    pub puck_damping: [f64; 3],
    /// Rim restitution. Default 0.79.
    pub rim_restitution: f64,
    /// Mallet–puck restitution. Default 0.43 (the challenge's MuJoCo contact, measured).
    pub mallet_restitution: f64,
    /// Control rate, Hz. Default 50.
    pub control_hz: f64,
    /// Longest episode (per serve in `play`), control periods. Default 500.
    pub horizon: u64,
    /// Physics; the step defaults to 1 ms here.
    pub sim: SimParams,
    /// Joint controller.
    pub pd: PdGains,
    /// Hit start: puck x range and largest |y|, m. Default [−0.7, −0.2] and 0.39105.
    pub hit_x: [f64; 2],
    /// Largest |y| of a hit start, m.
    pub hit_y: f64,
    /// Defend start: puck x range, m. Default [0.29, 0.65].
    pub defend_x: [f64; 2],
    /// Largest |y| of a defend start, m. Default 0.4.
    pub defend_y: f64,
    /// Defend start speed range, m/s. Default [1, 3].
    pub defend_speed: [f64; 2],
    /// Largest heading off straight at the own goal, rad. Default 0.5.
    pub defend_heading: f64,
    /// Largest spin, rad/s. Default 10.
    pub defend_spin: f64,
}

impl Default for HockeyConfig {
    fn default() -> Self {
        HockeyConfig {
            task: HockeyTask::Hit,
            serves: 5,
            robot: "robots/planar_3dof.urdf".into(),
            robot_base: [-1.51, 0.0, -0.1],
            q0: [-1.1557, 1.3002, 1.4428],
            mallet_frame: "mallet".into(),
            mallet_radius: 0.04815,
            table_size: [1.948, 1.038],
            goal_width: 0.25,
            rim_thickness: 0.045,
            puck_radius: 0.03165,
            puck_mass: 0.01,
            puck_damping: [0.2125, 0.2562, 0.4],
            rim_restitution: 0.79,
            mallet_restitution: 0.43,
            control_hz: 50.0,
            horizon: 500,
            sim: SimParams {
                dt_s: 0.001,
                ..SimParams::default()
            },
            pd: PdGains::default(),
            hit_x: [-0.7, -0.2],
            hit_y: 0.39105,
            defend_x: [0.29, 0.65],
            defend_y: 0.4,
            defend_speed: [1.0, 3.0],
            defend_heading: 0.5,
            defend_spin: 10.0,
        }
    }
}

/// The constraint kinds the challenge counts, in report order.
pub const VIOLATION_KINDS: [&str; 3] = ["joint_position", "joint_velocity", "ee_position"];

/// How a served puck ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ServeOutcome {
    /// In the opponent's goal.
    Scored,
    /// In the own goal.
    Conceded,
    /// Stopped in the own half by the defend rule.
    Stopped,
    /// Anything else (out, stuck, time).
    Other,
}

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
}

/// Deceleration the mallet is allowed for stopping before a workspace bound, m/s² (the arm
/// reaches about twice this in its worst direction).
const BOUND_BRAKE: f64 = 6.0;

impl HockeyConfig {
    /// Checks every value; each failure names its field's path.
    pub fn check(&self) -> Result<(), Vec<crate::util::FieldError>> {
        let mut c = crate::util::Checker::new("");
        if self.task == HockeyTask::Play && (self.serves == 0 || self.serves > 10_000) {
            c.fail("serves", format!("{} serves: give 1 to 10000", self.serves));
        }
        c.finite_all("robot_base", &self.robot_base);
        c.finite_all("q0", &self.q0);
        c.positive("mallet_radius", self.mallet_radius);
        c.positive_all("table_size", &self.table_size);
        c.positive("goal_width", self.goal_width);
        if self.goal_width.is_finite() && self.goal_width >= self.table_size[1] {
            c.fail(
                "goal_width",
                format!("{} m is not narrower than the table", self.goal_width),
            );
        }
        c.positive("rim_thickness", self.rim_thickness);
        c.positive("puck_radius", self.puck_radius);
        c.positive("puck_mass", self.puck_mass);
        c.non_negative_all("puck_damping", &self.puck_damping);
        c.fraction("rim_restitution", self.rim_restitution);
        c.fraction("mallet_restitution", self.mallet_restitution);
        c.positive("control_hz", self.control_hz);
        c.under("sim", |c| self.sim.check(c));
        if self.control_hz > 0.0 && self.control_hz.is_finite() && self.sim.dt_s > 0.0 {
            let n = (1.0 / (self.control_hz * self.sim.dt_s)).round();
            if n > super::arm_scene::MAX_SUBSTEPS {
                c.fail(
                    "control_hz",
                    format!(
                        "{} Hz takes {n} physics steps a period: at most {}",
                        self.control_hz,
                        super::arm_scene::MAX_SUBSTEPS
                    ),
                );
            }
        }
        c.under("pd", |c| self.pd.check(c));
        c.range("hit_x", self.hit_x);
        c.non_negative("hit_y", self.hit_y);
        c.range("defend_x", self.defend_x);
        c.non_negative("defend_y", self.defend_y);
        if c.range("defend_speed", self.defend_speed) && self.defend_speed[0] < 0.0 {
            c.fail("defend_speed", "a speed is not negative");
        }
        c.non_negative("defend_heading", self.defend_heading);
        c.non_negative("defend_spin", self.defend_spin);
        c.finish()
    }

    /// Loads the robot model, resolving its path against `root`.
    pub fn load_model(&self, root: &Path) -> Result<Arc<Model>, TaskError> {
        Ok(Arc::new(Model::from_urdf(&root.join(&self.robot))?))
    }

    fn puck_model(&self) -> PuckModel {
        PuckModel {
            damping: [self.puck_damping[0], self.puck_damping[1]],
            restitution: self.rim_restitution,
            bound: [
                self.table_size[0] / 2.0 - self.puck_radius,
                self.table_size[1] / 2.0 - self.puck_radius,
            ],
            goal_half: self.goal_width / 2.0,
            radius: self.puck_radius,
        }
    }

    /// Builds the scene of `seed`.
    pub fn build(&self, model: Arc<Model>, seed: u64) -> Result<HockeyEnv, TaskError> {
        if let Err(e) = self.check() {
            return Err(TaskError::Config(
                e.iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join("; "),
            ));
        }
        if model.dof() != 3 {
            return Err(TaskError::Config(format!(
                "air hockey needs a 3-joint planar arm; `{}` has {} joints",
                self.robot,
                model.dof()
            )));
        }
        let mallet = model
            .frame(&self.mallet_frame)
            .ok_or_else(|| {
                TaskError::Config(format!(
                    "robot `{}` has no frame `{}`",
                    self.robot, self.mallet_frame
                ))
            })?
            .clone();
        let substeps = (1.0 / (self.control_hz * self.sim.dt_s)).round().max(1.0) as usize;
        let mut world = World::new(&self.sim);
        let (lx, ly) = (self.table_size[0] / 2.0, self.table_size[1] / 2.0);
        let t = self.rim_thickness;
        let h = 0.02;
        let rim = |w: &mut World, x: f64, y: f64, hx: f64, hy: f64| {
            let id = w.add_rim(
                &Isometry3::translation(x, y, h),
                [hx, hy, h],
                self.rim_restitution,
            );
            w.name_object(id, &format!("rim{}", id.0));
        };
        // Long sides, then each end in two pieces around its goal mouth.
        rim(&mut world, 0.0, ly + t / 2.0, lx + t, t / 2.0);
        rim(&mut world, 0.0, -ly - t / 2.0, lx + t, t / 2.0);
        let g = self.goal_width / 2.0;
        let piece = (ly - g) / 2.0;
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                rim(
                    &mut world,
                    sx * (lx + t / 2.0),
                    sy * (g + piece),
                    t / 2.0,
                    piece,
                );
            }
        }
        let puck = world.add_puck(
            &Vector3::new(0.0, 0.0, 0.01),
            self.puck_radius,
            self.puck_mass,
            0.0,
            self.puck_damping,
        );
        world.name_object(puck, "puck");
        let base =
            Isometry3::translation(self.robot_base[0], self.robot_base[1], self.robot_base[2]);
        let robot = world.add_robot(model.clone(), &base, &self.q0, 0.0);
        world.set_robot_restitution(robot, self.mallet_restitution);
        let pd = JointPd::new(&model, self.pd.clone(), &self.q0, 1.0 / self.control_hz)?;
        let f = self.pd.limit_fraction;
        let ik = PositionIk {
            frame: mallet.clone(),
            axes: vec![0, 1],
            rest: self.q0.to_vec(),
            lower: model.bodies.iter().map(|b| f * b.limits.lower).collect(),
            upper: model.bodies.iter().map(|b| f * b.limits.upper).collect(),
        };
        let home3 = model
            .frame_pose(&model.forward(&base, &self.q0), &mallet)
            .translation
            .vector;
        let home = Vector2::new(home3.x, home3.y);
        let mut env = HockeyEnv {
            world,
            model,
            robot,
            base,
            pd,
            ik,
            mallet,
            puck,
            puck_model: self.puck_model(),
            config: self.clone(),
            substeps,
            ticks: 0,
            rng: ChaCha8Rng::seed_from_u64(seed),
            violated: [false; 3],
            violation_steps: [0; 3],
            mallet_ref: (home, Vector2::zeros()),
            home,
            serve_tick: 0,
            crossed: false,
            outcomes: Vec::new(),
            pause: None,
            ended: false,
            trace: None,
            commands_refused: 0,
            actions_refused: 0,
            commanded: false,
        };
        env.serve();
        Ok(env)
    }
}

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
                let speed = self.rng.random_range(c.defend_speed[0]..=c.defend_speed[1]);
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

    /// Puck centre on the table, m.
    pub fn puck_position(&self) -> Vector2<f64> {
        let p = self.world.object_pose(self.puck).translation.vector;
        Vector2::new(p.x, p.y)
    }

    /// Puck velocity, m/s.
    pub fn puck_velocity(&self) -> Vector2<f64> {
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
        self.mallet_ref = (pc, v);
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
        let ok = self.pd.set_command(q, qd);
        self.commanded = true;
        if !ok {
            self.commands_refused += 1;
        }
        ok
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
        if !std::mem::take(&mut self.commanded) {
            // Nobody commanded this period (the tree has finished): come to rest.
            self.pd.stop();
            self.mallet_ref.1 = Vector2::zeros();
        }
        let dt = self.world.dt_s();
        for _ in 0..self.substeps {
            let s = self.world.robot_state(self.robot);
            let poses = self.model.forward(&self.base, &s.q);
            let bias = self
                .model
                .bias_torques(&poses, &s.qd, &crate::robot::GRAVITY);
            let tau = self.pd.torques(&self.model, &poses, &s.q, &s.qd, &bias, dt);
            self.world.set_joint_torques(self.robot, tau.as_slice());
            self.world.step();
        }
        self.ticks += 1;
        self.check_constraints();
        self.referee();
        if self.trace.is_some() {
            self.record();
        }
    }

    fn check_constraints(&mut self) {
        let s = self.world.robot_state(self.robot);
        let mut now = [false; 3];
        for (i, b) in self.model.bodies.iter().enumerate() {
            let mid = 0.5 * (b.limits.lower + b.limits.upper);
            let half = 0.5 * (b.limits.upper - b.limits.lower);
            now[0] |= (s.q[i] - mid).abs() > 0.95 * half;
            now[1] |= s.qd[i].abs() > 0.95 * b.limits.velocity;
        }
        let m = self.mallet_pose(&s.q);
        let lx = self.config.table_size[0] / 2.0;
        let x_min = -lx + self.config.mallet_radius;
        let y_max = self.config.table_size[1] / 2.0 - self.config.mallet_radius;
        now[2] = m.x < x_min || m.y.abs() > y_max || m.z.abs() > 0.02;
        for k in 0..3 {
            if now[k] {
                self.violated[k] = true;
                self.violation_steps[k] += 1;
            }
        }
    }

    /// Decides whether the current serve is over (the challenge's absorbing states) and, in
    /// `play`, serves the next puck after a pause.
    fn referee(&mut self) {
        if self.ended {
            return;
        }
        if let Some(left) = self.pause {
            if left == 0 {
                self.serve();
            } else {
                self.pause = Some(left - 1);
            }
            return;
        }
        let p = self.puck_position();
        let v = self.puck_velocity();
        let (lx, ly) = (
            self.config.table_size[0] / 2.0,
            self.config.table_size[1] / 2.0,
        );
        let goal = self.config.goal_width / 2.0;
        let out = p.x.abs() > lx || p.y.abs() > ly;
        if p.x > 0.0 {
            self.crossed = true;
        }
        let elapsed = self.ticks - self.serve_tick;
        let slow = v.norm() < 0.1;
        let over = out
            || elapsed >= self.config.horizon
            || match self.config.task {
                // Back on the robot's side after crossing: the hit has failed.
                HockeyTask::Hit => p.x > 0.0 && v.x < 0.0,
                HockeyTask::Defend => (p.x > 0.0 && v.x > 0.0) || slow,
                // A stopped puck stays in play (the tree hits it) unless out of reach.
                HockeyTask::Play => p.x > 0.0 && slow,
            };
        let outcome = over.then(|| {
            if out && p.x > lx && p.y.abs() < goal {
                ServeOutcome::Scored
            } else if out && p.x < -lx && p.y.abs() < goal {
                ServeOutcome::Conceded
            } else if self.config.task == HockeyTask::Defend && self.stopped_in_own_half() {
                ServeOutcome::Stopped
            } else {
                ServeOutcome::Other
            }
        });
        if let Some(o) = outcome {
            self.outcomes.push(o);
            let more =
                self.config.task == HockeyTask::Play && self.outcomes.len() < self.config.serves;
            if more {
                // Park the puck out of play (beyond the opponent's end) during the pause.
                self.world.set_object_state(
                    self.puck,
                    &Vector3::new(lx + 1.0, 0.0, 0.01),
                    &Vector3::zeros(),
                    &Vector3::zeros(),
                );
                self.pause = Some(self.config.control_hz as u64);
            } else {
                self.ended = true;
            }
        }
    }

    fn stopped_in_own_half(&self) -> bool {
        let p = self.puck_position();
        let v = self.puck_velocity();
        -0.8 < p.x && p.x <= -0.2 && v.x < 0.1
    }

    /// True once the episode is over (every serve finished).
    pub fn ended(&self) -> bool {
        self.ended
    }

    /// True while a puck is in play (not between serves).
    pub fn puck_in_play(&self) -> bool {
        self.pause.is_none() && !self.ended
    }

    /// The outcome of every finished serve.
    pub fn outcomes(&self) -> &[ServeOutcome] {
        &self.outcomes
    }

    /// Whether each constraint kind was violated this episode ([`VIOLATION_KINDS`] order).
    pub fn violations(&self) -> [bool; 3] {
        self.violated
    }

    /// Control periods spent violating each kind.
    pub fn violation_steps(&self) -> [u64; 3] {
        self.violation_steps
    }

    /// Non-finite commands refused.
    pub fn commands_refused(&self) -> u64 {
        self.commands_refused
    }

    /// The task's success: hit — the (last) puck is in the opponent's goal; defend — it ended
    /// stopped in the own half; play — no serve conceded and at least one scored.
    pub fn success(&self) -> bool {
        match self.config.task {
            HockeyTask::Hit => self.outcomes.last() == Some(&ServeOutcome::Scored),
            HockeyTask::Defend => self.outcomes.last() == Some(&ServeOutcome::Stopped),
            HockeyTask::Play => {
                !self.outcomes.contains(&ServeOutcome::Conceded)
                    && self.outcomes.contains(&ServeOutcome::Scored)
            }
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
        let p = self.puck_position();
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

    fn plays_on(&self) -> bool {
        true
    }

    fn judge(&mut self, _tree_succeeded: bool, _stepped: &mut dyn FnMut(&Self)) -> super::Verdict {
        let p = self.puck_position();
        let v = self.puck_velocity();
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
        let p = self.puck_position();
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
