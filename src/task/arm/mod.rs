//! The arm kind's world: an arm in a Rapier world under OSC and a gripper, stepped one control
//! period at a time. The command is seed 001's action, (dx, dy, dz) in [−1, 1] scaled to the
//! OSC's maximum step plus a gripper sign, set once a control period; torques are recomputed at
//! every physics step.
//!
//! Two views of it, by who is asking: [`ArmView`] is what the robot observes (its encoders, its
//! camera through the scene's faults and the estimate) and how it is commanded, and is all a
//! leaf or a learned policy reads; [`ArmTruth`] is the world as it is, for the referee, the
//! recorders and the plots.
//!
//! | file | job |
//! | --- | --- |
//! | `config.rs` | the scene file's typed configuration |
//! | `check.rs` | every value of it checked, naming its field |
//! | `places.rs` | where an object may start: on the table, clear of fixtures, or on one |
//! | `build.rs` | one seed's world: fixtures, placement, robot, a start in hand |
//! | `view.rs` | the observed view ([`ArmView`]): what a leaf may read and command |
//! | `sensors.rs` | the view for this world, and the perception chain's step after each period |
//! | `hand.rs` | the hand from the model and the encoders: pads, reach, holding, squaring turns |
//! | `grasp.rs` | arbor's world's hand: turning the fingers square to an object |
//! | `truth.rs` | the true view ([`ArmTruth`]) and the referee (`judge`) |
//! | `predicates.rs` | the geometry both views test the same way |
//! | `step.rs` | one control period: command, OSC, gripper, physics, faults, observation |
//! | `outside.rs` | a world from outside: its observation map, command, and [`ObservedArm`] |
//! | `trace.rs` | what an episode's plots are drawn from |

mod build;
mod check;
mod config;
mod grasp;
mod hand;
mod outside;
mod places;
mod predicates;
mod sensors;
mod step;
pub use step::Drive;
mod trace;
mod truth;
mod view;

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};

use crate::control::{Gripper, Osc};
use crate::robot::Model;
use crate::sim::{ObjectId, RobotId, World};

pub use config::{
    ArmRobot, ArmScene, Beside, Bin, Clutter, Fixture, MAX_HORIZON, MAX_SUBSTEPS, Object,
    Placement, PlacementRules, RegionSpec, Rule, Shape, Start, Table,
};
pub use outside::{
    CommandMap, FingerKeys, GripValues, JointKeys, Level, ObservationMap, ObservedArm, Outside,
    PoseKeys, QuaternionOrder, Slot, ToolKeys,
};
pub use trace::Trace;
pub use truth::ArmTruth;
pub use view::ArmView;

/// One control period's command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmCommand {
    /// Displacement of the grip point, each in [−1, 1] of the maximum step.
    pub delta: [f64; 3],
    /// Gripper sign: positive closes, otherwise opens.
    pub grip: f64,
}

/// An arm scene: world, robot, controllers and named objects.
pub struct ArmEnv {
    world: World,
    model: Arc<Model>,
    robot: RobotId,
    base: Isometry3<f64>,
    osc: Osc,
    gripper: Gripper,
    /// Every named body a leaf may refer to: the movable objects and the fixtures.
    objects: HashMap<String, ObjectId>,
    /// Half extents of each (a shape's bounding box).
    sizes: HashMap<String, [f64; 3]>,
    /// The movable objects, in placement order.
    movable: Vec<String>,
    /// Regions for goals.
    regions: Vec<(String, Region)>,
    /// The hand's geometry.
    hand: Hand,
    /// The fingers' closing axis in the tool frame.
    closing_in_tool: Vector3<f64>,
    /// The object the trace follows.
    focus: String,
    /// What counts as success, its object names resolved.
    goal: crate::task::Goal,
    /// Longest episode, control periods.
    horizon: u64,
    substeps: usize,
    command: ArmCommand,
    /// Control periods stepped.
    ticks: u64,
    /// Consecutive control periods with a closing gripper command.
    closed_for: u64,
    /// Learned actions the policy guard refused.
    actions_refused: u64,
    table_top_z: f64,
    /// Grip-point path and goals, if recording.
    trace: Option<Trace>,
    /// The forward kinematics of the current physics state, computed on first use after a
    /// step: every leaf and observation of a tick reads the same.
    kinematics: std::sync::OnceLock<Kinematics>,
    /// Why the simulation can no longer be trusted (a blow-up, a non-finite command), once it
    /// happened: the world is stepped no further.
    fault: Option<crate::task::Fault>,
    /// The scene's faults, if any is on.
    faults: Option<crate::task::FaultState>,
    /// The object positions a learned leaf observes under a noisy camera.
    estimates: crate::task::estimate::PositionEstimates,
    /// Which movable objects the gripper holds, as its object detection tells (see
    /// `ArmView::holding`), by placement index.
    held: Vec<bool>,
    /// The command the controllers last acted on (what a lost command leaves in place).
    applied: ArmCommand,
    /// Physics steps whose torques from outside were missing or unusable
    /// ([`ArmEnv::step_driven`]).
    torques_refused: u64,
    /// The movable objects that fell off the table, and when: each is out of play, held
    /// where it fell (`step.rs`).
    fallen: Vec<(String, f64)>,
}

/// A box-shaped region of the world: centre and half extents, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region {
    /// Centre, world frame.
    pub centre: Vector3<f64>,
    /// Half extents.
    pub half: Vector3<f64>,
}

/// The geometry of a parallel gripper that leaves and plots need beyond the URDF's joints.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hand {
    /// Gap between the pads with the fingers open (finger joints at 0), m; each finger joint
    /// closes it by its own travel.
    pub open_gap_m: f64,
    /// The frame whose `closing_axis` the fingers close along (empty: the tool frame).
    pub closing_frame: String,
    /// The closing axis in that frame.
    pub closing_axis: [f64; 3],
    /// Distances from the grip point along the closing axis at which the open fingers are
    /// sampled when checking their clearance from other objects, m.
    pub finger_samples_m: Vec<f64>,
    /// Half the width of a finger across the closing axis, m.
    pub finger_half_width_m: f64,
}

impl Hand {
    /// Checks the geometry.
    pub fn check(&self, c: &mut crate::util::Checker) {
        c.positive("open_gap_m", self.open_gap_m);
        if c.finite_all("closing_axis", &self.closing_axis)
            && Vector3::from(self.closing_axis).norm() < 1e-9
        {
            c.fail("closing_axis", "the zero vector is not an axis");
        }
        c.non_negative_all("finger_samples_m", &self.finger_samples_m);
        c.non_negative("finger_half_width_m", self.finger_half_width_m);
    }
}

/// The arm's joints, body poses, tool pose and finger joints for one physics state.
#[derive(Debug)]
struct Kinematics {
    q: Vec<f64>,
    poses: crate::robot::Poses,
    tool: Isometry3<f64>,
    fingers: Vec<f64>,
}

impl ArmEnv {
    /// The control period, s.
    pub fn control_dt_s(&self) -> f64 {
        self.world.dt_s() * self.substeps as f64
    }

    /// Control periods stepped so far.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Forgets the cached grip point and fingers, as a physics step does (benches tick leaves
    /// without stepping, and must pay the forward kinematics every tick as a real tick does).
    #[doc(hidden)]
    pub fn forget_kinematics(&mut self) {
        self.kinematics = std::sync::OnceLock::new();
    }

    fn kinematics(&self) -> &Kinematics {
        self.kinematics.get_or_init(|| {
            let q = self.world.robot_state(self.robot).q;
            let poses = self.model.forward(&self.base, &q);
            let tool = self.model.frame_pose(&poses, self.osc.tool());
            let fingers = self.gripper.fingers().iter().map(|&i| q[i]).collect();
            Kinematics {
                q,
                poses,
                tool,
                fingers,
            }
        })
    }

    /// The OSC's position goal.
    pub fn goal(&self) -> Vector3<f64> {
        self.osc.goal()
    }
}

impl crate::task::SceneView for ArmEnv {
    fn world(&self) -> &World {
        &self.world
    }

    fn robot(&self) -> RobotId {
        self.robot
    }

    fn target_and_actual(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.osc.goal(), self.grip_position())
    }

    fn command_values(&self) -> Vec<f64> {
        let g = self.osc.goal();
        let mut v = self.command.delta.to_vec();
        v.extend([self.command.grip, g.x, g.y, g.z]);
        v
    }
}

impl crate::task::Scene for ArmEnv {
    type Config = crate::task::ArmScene;
    type Trace = Trace;
    type Outcome = ();

    fn build(
        config: &crate::task::ArmScene,
        model: Arc<Model>,
        seed: u64,
    ) -> Result<Self, crate::task::TaskError> {
        config.build(model, seed)
    }

    fn time_s(&self) -> f64 {
        self.world.time_s()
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

    fn diagnostics(&self) -> Vec<(&'static str, f64)> {
        // Only a scene with `robot.osc.position_limits` has the bound to report.
        match self.osc.gains().position_limits {
            Some(_) => vec![("workspace_clamps", self.osc.position_clamps() as f64)],
            None => Vec::new(),
        }
    }

    fn ended(&self) -> bool {
        self.ticks >= self.horizon
    }

    fn fault(&self) -> Option<&crate::task::Fault> {
        self.fault.as_ref()
    }

    fn judge(
        &mut self,
        tree_succeeded: bool,
        stepped: &mut dyn FnMut(&Self),
    ) -> crate::task::Verdict {
        self.judge_goal(tree_succeeded, stepped)
    }

    fn final_positions(&self) -> Vec<(String, [f64; 3])> {
        self.object_names()
            .into_iter()
            .filter_map(|name| {
                let p = self.truth().position(&name)?;
                Some((name, [p.x, p.y, p.z]))
            })
            .collect()
    }

    fn record_trace(&mut self) {
        ArmEnv::record_trace(self);
    }

    fn trace(&self) -> Option<&Trace> {
        ArmEnv::trace(self)
    }

    fn outcome(&self) {}
}
