//! What the arm's robot observes and how it is commanded: the one view a leaf, a condition or a
//! learned policy reads ([`ArmView`]). Its proprioception is the encoders' (joint positions
//! through the robot model's forward kinematics, the fingers' travel); its knowledge of the
//! scene is the file's (each object's size, the regions, the table); its camera is the scene's
//! perception chain: truth → noise → latency (`task::faults`) → estimate (`task::estimate`).
//! A world arbor does not simulate supplies the same view from its own observations.

use nalgebra::{Isometry3, Vector3};

use super::{ArmCommand, Region, predicates};

/// How far the fingers must have closed from their open stops before they can hold anything,
/// m: the pads open wide around a turned cube as wide as the open gap touch nothing.
const OFF_THE_STOPS_M: f64 = 0.001;

/// What an arm's leaves see of their world, and how they command it. Everything here is
/// answerable from the robot's own sensors and the scene file; nothing reads a contact or a
/// pose the robot could not observe.
pub trait ArmView {
    /// Simulated (or wall-clock) time, s.
    fn now(&self) -> f64;
    /// The control period, s.
    fn control_dt_s(&self) -> f64;

    /// The grip point's pose (the tool frame), world frame, from the joint encoders.
    fn tool_pose(&self) -> Isometry3<f64>;
    /// The fingers' closing axis in the tool frame, unit.
    fn closing_axis(&self) -> Vector3<f64>;
    /// Finger joint positions, m (0 open).
    fn fingers(&self) -> Vec<f64>;
    /// Finger speeds, m/s (positive closing).
    fn finger_speeds(&self) -> Vec<f64>;
    /// Gap between the pads with the fingers open, m (the hand's `open_gap_m`).
    fn open_gap(&self) -> f64;
    /// Where each pad is along the closing axis from the grip point, m, from the fingers'
    /// travel (each finger closes on its own until it meets what it grips).
    fn pad_positions(&self) -> [f64; 2];
    /// Half the width of a pad across the closing axis, m (the hand's `finger_half_width_m`).
    fn pad_half_width(&self) -> f64;
    /// How far the fingers reach along the tool's z axis, m: from the wrist's side of the grip
    /// point to the tips' (the finger links' collision shapes, through the encoders).
    fn fingers_z(&self) -> [f64; 2];
    /// Consecutive control periods the gripper has been commanded closed.
    fn gripper_closed_for(&self) -> u64;
    /// The arm's joint positions (rad) and velocities (rad/s), base to tool, from the encoders
    /// (the fingers apart).
    fn arm_joints(&self) -> (Vec<f64>, Vec<f64>);

    /// Half extents of a named object, m (the scene file's shape's bounding box).
    fn object_half(&self, name: &str) -> Option<[f64; 3]>;
    /// Names of the movable objects, sorted.
    fn object_names(&self) -> Vec<String>;
    /// The named region of the scene.
    fn region(&self, name: &str) -> Option<Region>;
    /// Height of the table top, m.
    fn table_top_z(&self) -> f64;

    /// The camera's latest sighting of a named object and the tool's pose at the moment it was
    /// taken (the encoders', time-stamped with it): the truth through the scene's noise and
    /// latency. A fixture is where the file puts it.
    fn sighting(&self, name: &str) -> Option<(Isometry3<f64>, Isometry3<f64>)>;
    /// The standard deviation of the observed object positions, m (the sensor's specification,
    /// 0 for an exact one).
    fn observation_noise_m(&self) -> f64;
    /// The standard deviation of the observed object orientations, rad about each axis (0 for
    /// an exact sensor).
    fn observation_noise_rad(&self) -> f64;
    /// A named object's position as the estimate has it (smoothed where it holds still under
    /// a noisy camera; the sighting itself under an exact one).
    fn estimated_position(&self, name: &str) -> Option<Vector3<f64>>;

    /// The command last set.
    fn command(&self) -> ArmCommand;
    /// Sets the command for the next control period.
    fn set_command(&mut self, c: ArmCommand);
    /// The displacement a full-scale motion command asks for, m.
    fn osc_max_step(&self) -> f64;
    /// The most the yaw goal turns in a control period, rad.
    fn max_yaw_step(&self) -> f64;
    /// The tool yaw last asked for, from the start orientation, rad.
    fn yaw_goal(&self) -> f64;
    /// The yaw the OSC's orientation goal has turned to so far under its rate limit, rad.
    fn yaw_goal_now(&self) -> f64;
    /// Asks for the tool yaw `yaw`, from the start orientation, rad (turned to at the OSC's
    /// rate limit).
    fn set_yaw_goal(&mut self, yaw: f64);
    /// Turns the gripper about the vertical so its fingers close across a pair of faces of the
    /// named object (see `grasp.rs`).
    fn align_fingers_with(&mut self, name: &str);
    /// The turn (rad, in [−π/4, π/4)) about the vertical that would now square the fingers to
    /// the named object's nearest faces, from the tool as it is or (`goal`) from the
    /// orientation the OSC was last asked for; 0 for an unknown object.
    fn finger_yaw_to(&self, name: &str, goal: bool) -> f64;
    /// How far (rad) the fingers now are from closing across a face of the named object.
    fn finger_misalignment(&self, name: &str) -> f64;
    /// Counts a learned action the policy guard refused (it never reaches the robot).
    fn count_refused_action(&mut self);
    /// Learned actions the policy guard refused so far.
    fn refused_actions(&self) -> u64;

    /// Keeps the gripper as it is and sets the motion.
    fn set_motion(&mut self, delta: [f64; 3]) {
        let c = self.command();
        self.set_command(ArmCommand { delta, ..c });
    }

    /// Sets the gripper sign and keeps the motion.
    fn set_grip(&mut self, grip: f64) {
        let c = self.command();
        self.set_command(ArmCommand { grip, ..c });
    }

    /// The grip point, world frame.
    fn grip_position(&self) -> Vector3<f64> {
        self.tool_pose().translation.vector
    }

    /// Gap between the pads, m (the hand's `open_gap_m` when open).
    fn finger_gap(&self) -> f64 {
        self.open_gap() - self.fingers().iter().sum::<f64>()
    }

    /// A named object's pose as observed now. Under latency an object in the hand is where the
    /// hand has taken it since its sighting: it moves with the grip point, whose pose then and
    /// now the encoders give. Without that a carried cube seems to trail the hand by the
    /// latency, and a descent that places it chases its own motion.
    fn object_pose(&self, name: &str) -> Option<Isometry3<f64>> {
        let (p, then) = self.sighting(name)?;
        let now = self.tool_pose();
        Some(if then != now && self.holding(name) {
            now * then.inverse() * p
        } else {
            p
        })
    }

    /// A named object's centre as observed now.
    fn object_position(&self, name: &str) -> Option<Vector3<f64>> {
        self.object_pose(name).map(|p| p.translation.vector)
    }

    /// True if the fingers hold the named object, as the robot can tell: the gripper is
    /// commanded closed and [`ArmView::grips`] it. A world that keeps the gripper's object
    /// detection across periods (as arbor's does) also keeps an object held while the fingers
    /// open until the pads leave it.
    fn holding(&self, name: &str) -> bool {
        self.gripper_closed_for() > 0 && self.grips(name)
    }

    /// True if the pads are on the named movable object, from the encoders and the camera:
    /// the fingers off their open stops, each pad at the object's face on its side (or
    /// pressed into it) where its sighting puts it relative to the hand of the same moment,
    /// and no other object seen between the pads nearer the grip point (two stacked cubes can
    /// both fit a noisy camera's tolerance). The open hand grips nothing.
    fn grips(&self, name: &str) -> bool {
        let names = self.object_names();
        let k = names.iter().position(|n| n == name);
        k.is_some_and(|k| grips_among(self, &names)[k])
    }

    /// True if the object's centre is inside the named region.
    fn in_region(&self, object: &str, region: &str) -> bool {
        predicates::in_region(self.estimated_position(object), self.region(region))
    }

    /// True if the object's centre is at least `height` above where it would rest on the table.
    fn lifted(&self, object: &str, height: f64) -> bool {
        predicates::lifted(
            self.estimated_position(object),
            self.object_half(object),
            self.table_top_z(),
            height,
        )
    }

    /// True if the object's own z axis is within `tolerance_rad` of the vertical.
    fn upright(&self, object: &str, tolerance_rad: f64) -> bool {
        predicates::upright(self.object_pose(object), tolerance_rad)
    }

    /// True if `a` and `b` touch as the camera sees them: their bounding boxes at the observed
    /// poses within the 1 mm the referee counts as touching, widened by the sensor's noise (3 σ
    /// on each of the two positions).
    fn touching(&self, a: &str, b: &str) -> bool {
        match (
            self.object_pose(a),
            self.object_pose(b),
            self.object_half(a),
            self.object_half(b),
        ) {
            (Some(pa), Some(pb), Some(ha), Some(hb)) => {
                predicates::boxes_apart(&pa, &ha, &pb, &hb)
                    <= predicates::touching_within(self.observation_noise_m())
            }
            _ => false,
        }
    }

    /// True if `a` rests on `b` as the camera sees them: centred over its top face and at the
    /// stacked height, not above it by more than the 1 mm the referee counts as touching.
    fn on_top(&self, a: &str, b: &str) -> bool {
        predicates::stacked(
            self.estimated_position(a),
            self.estimated_position(b),
            self.object_half(a),
            self.object_half(b),
            predicates::resting_above(self.observation_noise_m()),
        )
    }
}

/// A region as a place target: a patch of no height at its floor (its bottom, or the table's
/// top where it reaches below it), centred, unturned, as wide as the region; so `prime` comes
/// above its centre and `descend` sets what it carries on its floor.
pub(super) fn region_target(r: &Region, table_top_z: f64) -> (Isometry3<f64>, [f64; 3]) {
    let floor = (r.centre.z - r.half.z).max(table_top_z);
    (
        Isometry3::translation(r.centre.x, r.centre.y, floor),
        [r.half.x, r.half.y, 0.0],
    )
}

/// The hand as the encoders give it this period: what testing an object between the pads
/// needs of it, read once for every object.
struct Pads {
    axis: Vector3<f64>,
    at: [f64; 2],
    half_width: f64,
    fingers_z: [f64; 2],
    noise: predicates::Noise,
}

/// [`ArmView::grips`] for each of `names` (the movable objects), the hand read once.
pub(super) fn grips_among<V: ArmView + ?Sized>(view: &V, names: &[String]) -> Vec<bool> {
    if view.finger_gap() > view.open_gap() - OFF_THE_STOPS_M {
        return vec![false; names.len()];
    }
    let pads = Pads {
        axis: view.closing_axis(),
        at: view.pad_positions(),
        half_width: view.pad_half_width(),
        fingers_z: view.fingers_z(),
        noise: predicates::Noise {
            m: view.observation_noise_m(),
            rad: view.observation_noise_rad(),
        },
    };
    let d: Vec<Option<f64>> = names.iter().map(|n| pad_distance(view, &pads, n)).collect();
    (0..names.len())
        .map(|k| {
            d[k].is_some_and(|dk| {
                (d.iter().enumerate()).all(|(j, dj)| j == k || dj.is_none_or(|e| e > dk))
            })
        })
        .collect()
}

/// How far the named object's sighted centre is from the grip point, m, if it is seen between
/// the pads.
fn pad_distance<V: ArmView + ?Sized>(view: &V, pads: &Pads, name: &str) -> Option<f64> {
    let (p, then) = view.sighting(name)?;
    let half = view.object_half(name)?;
    let local = then.inverse() * p;
    predicates::between_pads(
        &local,
        &half,
        &pads.axis,
        pads.at,
        pads.half_width,
        pads.fingers_z,
        pads.noise,
    )
    .then(|| local.translation.vector.norm())
}
