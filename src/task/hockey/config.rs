//! The air-hockey scene's parameters, as `scenes/hockey.yaml` writes them, their checks, and
//! building the scene of a seed: the table with its rims and goal mouths, the puck, the arm.

use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::super::TaskError;
use super::super::puck::PuckModel;
use crate::control::{JointPd, PdGains, SafetyBox, SafetyFilter};
use crate::robot::{Frame, Model, PositionIk};
use crate::sim::{SimParams, World};

use super::HockeyEnv;
pub use super::settings::{PrepareTask, Spatial};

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
    /// A puck at rest against the own side rim or in an own corner, where no strike fits;
    /// success: it ends slow in the own half within the width a hit starts from (the
    /// challenge's 7dof-prepare).
    Prepare,
}

/// The safety filter of the arm's joint control chain (`control::SafetyFilter`): the mallet's
/// reference stays inside the challenge's table bound less `margin_m`, and the joints inside the
/// limiter's bounds, whatever the leaves command.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Safety {
    /// On (default) or off (to measure what it changes).
    pub filter: bool,
    /// The tracking error allowed between the reference and the measured mallet, m. Default
    /// 0.01 (the worst measured is under half of it, docs/safety.md).
    pub margin_m: f64,
}

impl Default for Safety {
    fn default() -> Self {
        Safety {
            filter: true,
            margin_m: 0.01,
        }
    }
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
    pub q0: Vec<f64>,
    /// The mallet frame. Default `mallet`.
    pub mallet_frame: String,
    /// An arm moving in space (see [`Spatial`]); none for a planar arm (the default).
    pub spatial: Option<Spatial>,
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
    /// The safety filter between the limiter and the PD.
    pub safety: Safety,
    /// Faults, each off by default.
    pub faults: crate::task::Faults,
    /// Hit start: puck x range and largest |y|, m. Default [−0.7, −0.2] and 0.39105.
    pub hit_x: [f64; 2],
    /// Largest |y| of a hit start, m.
    pub hit_y: f64,
    /// Hit start speed range, m/s, in a uniformly drawn heading. Default [0, 0]: at rest.
    pub hit_speed: [f64; 2],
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
    /// The prepare task's start regions and goal.
    pub prepare: PrepareTask,
    /// A table arbor does not simulate: what its observations mean and what it takes back
    /// (`outside.rs`, docs/worlds.md). None for arbor's own.
    pub outside: Option<super::outside::TableOutside>,
    /// The table over ROS 2: topics, frames, QoS (`run-tree --ros2`, docs/ros2.md).
    pub ros2: Option<crate::ros2::Ros2Settings>,
}

impl Default for HockeyConfig {
    fn default() -> Self {
        HockeyConfig {
            task: HockeyTask::Hit,
            serves: 5,
            robot: "robots/planar_3dof.urdf".into(),
            robot_base: [-1.51, 0.0, -0.1],
            q0: vec![-1.1557, 1.3002, 1.4428],
            mallet_frame: "mallet".into(),
            spatial: None,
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
            safety: Safety::default(),
            faults: crate::task::Faults::default(),
            hit_x: [-0.7, -0.2],
            hit_y: 0.39105,
            hit_speed: [0.0, 0.0],
            defend_x: [0.29, 0.65],
            defend_y: 0.4,
            defend_speed: [1.0, 3.0],
            defend_heading: 0.5,
            defend_spin: 10.0,
            prepare: PrepareTask::default(),
            outside: None,
            ros2: None,
        }
    }
}

impl HockeyConfig {
    /// The constraint kinds counted: a planar arm's three, or all four for an arm in space.
    pub fn counted_kinds(&self) -> &'static [&'static str] {
        match self.spatial {
            None => &super::VIOLATION_KINDS[..3],
            Some(_) => &super::VIOLATION_KINDS,
        }
    }

    /// Checks every value; each failure names its field's path.
    pub fn check(&self) -> Result<(), Vec<crate::util::FieldError>> {
        let mut c = crate::util::Checker::new("");
        if self.task == HockeyTask::Play && (self.serves == 0 || self.serves > 10_000) {
            c.fail("serves", format!("{} serves: give 1 to 10000", self.serves));
        }
        c.finite_all("robot_base", &self.robot_base);
        c.finite_all("q0", &self.q0);
        if let Some(sp) = &self.spatial {
            c.under("spatial", |c| {
                c.positive("height_m", sp.height_m);
                c.positive("height_tolerance_m", sp.height_tolerance_m);
                c.non_negative("link_height_m", sp.link_height_m);
                if sp.height_m.is_finite()
                    && sp.height_tolerance_m.is_finite()
                    && self.safety.margin_m >= sp.height_tolerance_m
                {
                    c.fail(
                        "height_tolerance_m",
                        format!(
                            "{} m leaves the safety filter's {} m margin no room: give more than the margin",
                            sp.height_tolerance_m, self.safety.margin_m
                        ),
                    );
                }
            });
        }
        c.positive("mallet_radius", self.mallet_radius);
        c.non_negative("safety.margin_m", self.safety.margin_m);
        self.faults.check(&mut c);
        if self.safety.margin_m.is_finite()
            && self.safety.margin_m >= self.table_size[1] / 2.0 - self.mallet_radius
        {
            c.fail(
                "safety.margin_m",
                "leaves the mallet no room: give less than half the table's width less the mallet's radius",
            );
        }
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
        let width = self.table_size[0].min(self.table_size[1]);
        for (field, r) in [
            ("puck_radius", self.puck_radius),
            ("mallet_radius", self.mallet_radius),
        ] {
            if r.is_finite() && width.is_finite() && 2.0 * r >= width {
                c.fail(
                    field,
                    format!(
                        "{r} m: a disc {} m across does not fit the {width} m table",
                        2.0 * r
                    ),
                );
            }
        }
        if self.puck_radius.is_finite()
            && self.goal_width.is_finite()
            && 2.0 * self.puck_radius >= self.goal_width
        {
            c.fail(
                "puck_radius",
                format!(
                    "{} m: the puck is no narrower than the {} m goal, so no shot can score",
                    self.puck_radius, self.goal_width
                ),
            );
        }
        c.positive("puck_mass", self.puck_mass);
        c.non_negative_all("puck_damping", &self.puck_damping);
        c.fraction("rim_restitution", self.rim_restitution);
        c.fraction("mallet_restitution", self.mallet_restitution);
        c.positive("control_hz", self.control_hz);
        if self.horizon == 0 {
            c.fail("horizon", "0 control periods: an episode runs at least one");
        } else if self.horizon > super::super::arm::MAX_HORIZON {
            c.fail(
                "horizon",
                format!(
                    "{} control periods: at most {}",
                    self.horizon,
                    super::super::arm::MAX_HORIZON
                ),
            );
        }
        c.under("sim", |c| self.sim.check(c));
        if self.control_hz > 0.0 && self.control_hz.is_finite() && self.sim.dt_s > 0.0 {
            let n = (1.0 / (self.control_hz * self.sim.dt_s)).round();
            if n > super::super::arm::MAX_SUBSTEPS {
                c.fail(
                    "control_hz",
                    format!(
                        "{} Hz takes {n} physics steps a period: at most {}",
                        self.control_hz,
                        super::super::arm::MAX_SUBSTEPS
                    ),
                );
            } else if let Some(why) = crate::util::substeps_unwhole(self.control_hz, self.sim.dt_s)
            {
                c.fail("control_hz", why);
            }
        }
        c.under("pd", |c| self.pd.check(c));
        c.range("hit_x", self.hit_x);
        c.non_negative("hit_y", self.hit_y);
        if c.range("hit_speed", self.hit_speed) && self.hit_speed[0] < 0.0 {
            c.fail("hit_speed", "a speed is not negative");
        }
        c.range("defend_x", self.defend_x);
        c.non_negative("defend_y", self.defend_y);
        if c.range("defend_speed", self.defend_speed) && self.defend_speed[0] < 0.0 {
            c.fail("defend_speed", "a speed is not negative");
        }
        c.non_negative("defend_heading", self.defend_heading);
        c.non_negative("defend_spin", self.defend_spin);
        c.under("prepare", |c| {
            let pr = &self.prepare;
            for (f, r) in [
                ("side_x", pr.side_x),
                ("side_y", pr.side_y),
                ("corner_x", pr.corner_x),
                ("corner_y", pr.corner_y),
                ("goal_x", pr.goal_x),
            ] {
                c.range(f, r);
            }
            c.non_negative("goal_y", pr.goal_y);
        });
        if let Some(o) = &self.outside {
            c.under("outside", |c| o.check(c, self.q0.len()));
        }
        if let Some(r) = &self.ros2 {
            c.under("ros2", |c| r.check(c));
        }
        c.finish()
    }

    /// Checks the fields that name parts of `model`: a planar arm of three joints with the
    /// mallet frame, so a wrong robot or a misspelt frame is refused at load.
    pub fn check_robot(&self, model: &Model) -> Result<(), Vec<crate::util::FieldError>> {
        let mut c = crate::util::Checker::new("");
        match &self.spatial {
            None if model.dof() != 3 => c.fail(
                "robot",
                format!(
                    "air hockey needs a 3-joint planar arm, or `spatial:` for an arm moving in space; `{}` has {} joints",
                    self.robot,
                    model.dof()
                ),
            ),
            Some(_) if model.dof() < 3 => c.fail(
                "robot",
                format!(
                    "`{}` has {} joints: the mallet's x, y and height take at least 3",
                    self.robot,
                    model.dof()
                ),
            ),
            _ => {}
        }
        if self.q0.len() != model.dof() {
            c.fail(
                "q0",
                format!(
                    "{} values for the {} joints of `{}`",
                    self.q0.len(),
                    model.dof(),
                    self.robot
                ),
            );
        }
        if let Some(sp) = &self.spatial {
            for (i, l) in sp.links.iter().enumerate() {
                if model.frame(l).is_none() {
                    c.fail(
                        &format!("spatial.links[{i}]"),
                        format!("robot `{}` has no frame `{l}`", self.robot),
                    );
                }
            }
        }
        if model.frame(&self.mallet_frame).is_none() {
            let names: Vec<&str> = model.frames.iter().map(|f| f.name.as_str()).collect();
            c.fail(
                "mallet_frame",
                format!(
                    "robot `{}` has no frame `{}`; it has {}",
                    self.robot,
                    self.mallet_frame,
                    names.join(", ")
                ),
            );
        }
        c.finish()
    }

    /// Loads the robot model, resolving its path against `root`.
    pub fn load_model(&self, root: &Path) -> Result<Arc<Model>, TaskError> {
        Ok(Arc::new(Model::from_urdf(&root.join(&self.robot))?))
    }

    pub(super) fn puck_model(&self) -> PuckModel {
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

    /// The rims: the long sides, then each end in two pieces around its goal mouth.
    fn add_rims(&self, world: &mut World) {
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
        rim(world, 0.0, ly + t / 2.0, lx + t, t / 2.0);
        rim(world, 0.0, -ly - t / 2.0, lx + t, t / 2.0);
        let g = self.goal_width / 2.0;
        let piece = (ly - g) / 2.0;
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                rim(world, sx * (lx + t / 2.0), sy * (g + piece), t / 2.0, piece);
            }
        }
    }

    /// The joint PD chain (with the safety filter keeping the mallet inside the rims, if on)
    /// and the mallet's position IK within the PD's share of the joint limits.
    pub(super) fn controllers(
        &self,
        model: &Arc<Model>,
        base: &Isometry3<f64>,
        mallet: &Frame,
    ) -> Result<(JointPd, PositionIk), TaskError> {
        let mut pd = JointPd::new(model, self.pd.clone(), &self.q0, 1.0 / self.control_hz)?;
        if self.safety.filter {
            // The challenge's end-effector bound: the mallet centre inside the rims.
            let lx = self.table_size[0] / 2.0;
            let y = self.table_size[1] / 2.0 - self.mallet_radius;
            let b = SafetyBox {
                frame: mallet.clone(),
                lo: [-lx + self.mallet_radius, -y],
                hi: [f64::INFINITY, y],
                margin_m: self.safety.margin_m,
                height: self.spatial.as_ref().map(|sp| {
                    let links = sp
                        .links
                        .iter()
                        .filter_map(|l| model.frame(l).cloned())
                        .collect();
                    crate::control::SafetyHeight {
                        band: [
                            sp.height_m - sp.height_tolerance_m,
                            sp.height_m + sp.height_tolerance_m,
                        ],
                        links,
                        link_min: sp.link_height_m,
                    }
                }),
            };
            pd = pd.with_safety(SafetyFilter::new(model, *base, &b));
        }
        let f = self.pd.limit_fraction;
        let ik = PositionIk {
            frame: mallet.clone(),
            axes: match self.spatial {
                None => vec![0, 1],
                Some(_) => vec![0, 1, 2],
            },
            rest: self.q0.to_vec(),
            lower: model.bodies.iter().map(|b| f * b.limits.lower).collect(),
            upper: model.bodies.iter().map(|b| f * b.limits.upper).collect(),
        };
        Ok((pd, ik))
    }

    /// The arm's base pose and its mallet frame.
    pub(super) fn base_and_mallet(
        &self,
        model: &Model,
    ) -> Result<(Isometry3<f64>, Frame), TaskError> {
        let mallet = model
            .frame(&self.mallet_frame)
            .ok_or_else(|| {
                TaskError::Config(format!(
                    "robot `{}` has no frame `{}`",
                    self.robot, self.mallet_frame
                ))
            })?
            .clone();
        let base =
            Isometry3::translation(self.robot_base[0], self.robot_base[1], self.robot_base[2]);
        Ok((base, mallet))
    }

    /// Builds the scene of `seed`.
    pub fn build(&self, model: Arc<Model>, seed: u64) -> Result<HockeyEnv, TaskError> {
        self.check().map_err(TaskError::Fields)?;
        self.check_robot(&model).map_err(TaskError::Fields)?;
        let (base, mallet) = self.base_and_mallet(&model)?;
        let substeps = (1.0 / (self.control_hz * self.sim.dt_s)).round().max(1.0) as usize;
        let mut world = World::new(&self.sim);
        self.add_rims(&mut world);
        let mut faults = crate::task::FaultState::new(&self.faults, seed);
        let puck = world.add_puck(
            &Vector3::new(0.0, 0.0, 0.01),
            self.puck_radius,
            self.puck_mass * faults.scale(self.faults.mass_scale),
            0.0,
            self.puck_damping,
        );
        world.name_object(puck, "puck");
        let robot = world.add_robot(model.clone(), &base, &self.q0, 0.0);
        world.set_robot_restitution(robot, self.mallet_restitution);
        let arm = super::mallet::MalletControl::new(self, model, base, mallet)?;
        // An arm in space: the mallet's disc, kept vertical under the frame, at the puck's height.
        let disc = self.spatial.as_ref().map(|_| {
            let m = arm.mallet_pose(&self.q0);
            let id = world.add_kinematic_ball(
                &Vector3::new(m.x, m.y, 0.01),
                self.mallet_radius,
                self.mallet_restitution,
            );
            world.name_object(id, "mallet");
            id
        });
        let mut env = HockeyEnv {
            world,
            robot,
            arm,
            puck,
            puck_model: self.puck_model(),
            config: self.clone(),
            substeps,
            ticks: 0,
            rng: ChaCha8Rng::seed_from_u64(seed),
            disc,
            violated: [false; 4],
            violation_steps: [0; 4],
            serve_tick: 0,
            crossed: false,
            outcomes: Vec::new(),
            pause: None,
            ended: false,
            trace: None,
            commands_refused: 0,
            actions_refused: 0,
            fault: None,
            worst_tracking_m: 0.0,
            faults: self.faults.any().then_some(faults),
            puck_estimate: None,
        };
        env.serve();
        env.observe();
        Ok(env)
    }
}
