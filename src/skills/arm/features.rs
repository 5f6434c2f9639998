//! What a learned leaf observes and commands in an arm world: the features (`ee_to_cubeA`,
//! `grip_position`, …) and the action (dx, dy, dz, grip, dyaw), as `learn::PolicyScene` asks,
//! for any world that gives the robot's view (`task::ArmView`).

use crate::learn::{FeatureError, PolicyScene, indexed, xyz};
use crate::task::{ArmCommand, ArmView};

/// An observation of the arm scene.
#[derive(Clone, Debug, PartialEq)]
pub enum ArmFeature {
    /// `ee_to_<object>`: from the grip point to the object's centre, m (seed 001's input).
    EeTo(String),
    /// `<object>_position`: the object's centre, world frame, m.
    Position(String),
    /// `grip_position`: the grip point, world frame, m.
    Grip,
    /// `grip_height`: the grip point above the table top, m.
    GripHeight,
    /// `gripper_fingers`: both finger joints, m (0 open, positive closing).
    Fingers,
    /// `misalignment_<object>`: how far the fingers are from closing square to its faces, rad.
    Misalignment(String),
    /// `face_yaw_<object>`: sin 4θ and cos 4θ of the turn θ about the vertical that squares
    /// the fingers to its nearest faces. Signed, so it says which way to turn, and continuous
    /// where θ jumps from π/4 to −π/4 (a cube has four faces: 4θ is the angle of a full turn).
    FaceYaw(String),
    /// `goal_face_yaw_<object>`: the same for the OSC's orientation goal, the yaw last asked
    /// for: what is left to command, where `face_yaw_` is what the tool still lags.
    GoalFaceYaw(String),
    /// `joint_positions`: the arm's joints, base to tool, rad; as many as the layout's arm has.
    JointPositions(usize),
    /// `joint_velocities`: the arm's joints, base to tool, rad/s.
    JointVelocities(usize),
}

/// What of an arm world shapes its features: how many joints the arm has (`robot.arm_joints`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArmLayout {
    /// The arm's joints (the gripper's fingers apart).
    pub arm_joints: usize,
}

impl Default for ArmLayout {
    /// The seeds' arms (Sawyer, Panda): seven joints.
    fn default() -> Self {
        ArmLayout { arm_joints: 7 }
    }
}

const ARM_FEATURES: &str = "ee_to_<object>, <object>_position, misalignment_<object>, face_yaw_<object>, goal_face_yaw_<object>, grip_position, grip_height, gripper_fingers, joint_positions, joint_velocities";

/// Every arm world is observed and commanded through what its robot observes
/// ([`ArmView`]): arbor's Rapier scene, or a world it does not simulate.
impl<V: ArmView + 'static> PolicyScene for V {
    type Feature = ArmFeature;
    type Layout = ArmLayout;
    type Command = (ArmCommand, f64);

    fn layout(&self) -> ArmLayout {
        ArmLayout {
            arm_joints: self.arm_joints().0.len(),
        }
    }

    fn command_state(&self) -> (ArmCommand, f64) {
        (self.command(), self.yaw_goal())
    }

    fn restore_command(&mut self, c: &(ArmCommand, f64)) {
        self.set_command(c.0);
        self.set_yaw_goal(c.1);
    }

    fn shadow_command(&self, own: &(ArmCommand, f64)) -> (ArmCommand, f64) {
        // The yaw goal is where the wrist is being turned to, and the learner has turned it:
        // the expert's turn (its dyaw label) is from there, as the learner observes it
        // (`goal_face_yaw_`), not from the yaw the expert last asked for, which can sit a face
        // pair away from the learner's. The gripper, likewise, is the learner's: the expert's
        // motions keep the gripper as they find it and its grasp and ungrasp set it, so a
        // motion's label carries the gripper the hand has, not one the expert last set from a
        // state the learner has since left (an expert that had let go in shadow labelled the
        // learner's carry "open" and taught the place to drop its cube).
        let grip = self.command().grip;
        (ArmCommand { grip, ..own.0 }, self.yaw_goal())
    }

    fn feature(name: &str, layout: &ArmLayout) -> Result<(ArmFeature, Vec<String>), FeatureError> {
        let f = if let Some(o) = name.strip_prefix("ee_to_").filter(|o| !o.is_empty()) {
            ArmFeature::EeTo(o.to_owned())
        } else if name == "grip_position" {
            ArmFeature::Grip
        } else if name == "grip_height" {
            ArmFeature::GripHeight
        } else if let Some(o) = name.strip_prefix("misalignment_").filter(|o| !o.is_empty()) {
            ArmFeature::Misalignment(o.to_owned())
        } else if let Some(o) = name
            .strip_prefix("goal_face_yaw_")
            .filter(|o| !o.is_empty())
        {
            ArmFeature::GoalFaceYaw(o.to_owned())
        } else if let Some(o) = name.strip_prefix("face_yaw_").filter(|o| !o.is_empty()) {
            ArmFeature::FaceYaw(o.to_owned())
        } else if let Some(o) = name.strip_suffix("_position").filter(|o| !o.is_empty()) {
            ArmFeature::Position(o.to_owned())
        } else {
            match name {
                "gripper_fingers" => ArmFeature::Fingers,
                "joint_positions" => ArmFeature::JointPositions(layout.arm_joints),
                "joint_velocities" => ArmFeature::JointVelocities(layout.arm_joints),
                _ => {
                    return Err(FeatureError::Unknown {
                        name: name.to_owned(),
                        scene: "stacking",
                        known: ARM_FEATURES.to_owned(),
                    });
                }
            }
        };
        let comps = match &f {
            ArmFeature::Fingers => vec![format!("{name}.left"), format!("{name}.right")],
            ArmFeature::GripHeight | ArmFeature::Misalignment(_) => vec![name.to_owned()],
            ArmFeature::FaceYaw(_) | ArmFeature::GoalFaceYaw(_) => {
                vec![format!("{name}.sin4"), format!("{name}.cos4")]
            }
            ArmFeature::JointPositions(n) | ArmFeature::JointVelocities(n) => indexed(name, *n),
            _ => xyz(name),
        };
        Ok((f, comps))
    }

    fn observe(&self, f: &ArmFeature, out: &mut Vec<f32>) -> Result<(), FeatureError> {
        let object = |o: &str| {
            self.estimated_position(o)
                .ok_or_else(|| FeatureError::NoObject(o.to_owned()))
        };
        let v3 = |out: &mut Vec<f32>, v: nalgebra::Vector3<f64>| {
            out.extend([v.x as f32, v.y as f32, v.z as f32])
        };
        match f {
            ArmFeature::EeTo(o) => v3(out, object(o)? - self.grip_position()),
            ArmFeature::Position(o) => v3(out, object(o)?),
            ArmFeature::Grip => v3(out, self.grip_position()),
            ArmFeature::Misalignment(o) => {
                object(o)?;
                out.push(self.finger_misalignment(o) as f32)
            }
            ArmFeature::FaceYaw(o) | ArmFeature::GoalFaceYaw(o) => {
                object(o)?;
                let goal = matches!(f, ArmFeature::GoalFaceYaw(_));
                let (s, c) = (4.0 * self.finger_yaw_to(o, goal)).sin_cos();
                out.extend([s as f32, c as f32]);
            }
            ArmFeature::GripHeight => {
                out.push((self.grip_position().z - self.table_top_z()) as f32)
            }
            ArmFeature::Fingers => out.extend(self.fingers().iter().map(|&x| x as f32)),
            ArmFeature::JointPositions(n) | ArmFeature::JointVelocities(n) => {
                let (q, qd) = self.arm_joints();
                let positions = matches!(f, ArmFeature::JointPositions(_));
                let v = if positions { q } else { qd };
                // Parsed for this world's layout; a feature parsed for another arm is refused.
                if v.len() != *n {
                    return Err(FeatureError::Width {
                        feature: if positions {
                            "joint_positions"
                        } else {
                            "joint_velocities"
                        },
                        width: *n,
                        joints: v.len(),
                    });
                }
                out.extend(v.iter().map(|&x| x as f32));
            }
        }
        Ok(())
    }

    fn recorded_features(&self) -> Vec<String> {
        let objects = self.object_names();
        let mut v: Vec<String> = objects.iter().map(|o| format!("ee_to_{o}")).collect();
        v.extend(["gripper_fingers", "grip_position", "grip_height"].map(String::from));
        v.extend(objects.iter().map(|o| format!("{o}_position")));
        v.extend(objects.iter().map(|o| format!("misalignment_{o}")));
        v.extend(objects.iter().map(|o| format!("face_yaw_{o}")));
        v.extend(objects.iter().map(|o| format!("goal_face_yaw_{o}")));
        v.extend(["joint_positions", "joint_velocities"].map(String::from));
        v
    }

    fn hold_orientation(&mut self, object: &str) {
        self.align_fingers_with(object);
    }

    fn action_names() -> &'static [&'static str] {
        &["dx", "dy", "dz", "grip", "dyaw"]
    }

    fn default_action_width() -> usize {
        4
    }

    fn action_bounds() -> &'static [(f32, f32)] {
        &[(-1.5, 1.5); 5]
    }

    fn action_range() -> &'static [(f32, f32)] {
        // The OSC clamps each component of the motion, the gripper's command and the wrist's
        // turn to ±1.
        &[(-1.0, 1.0); 5]
    }

    fn action(&self) -> Vec<f32> {
        // As the OSC applies it: scripted leaves command the whole error, the OSC clamps. The
        // wrist's turn is what is left of the yaw asked for, in full turns of this period.
        let c = self.command();
        let d = |x: f64| x.clamp(-1.0, 1.0) as f32;
        let dyaw = (self.yaw_goal() - self.yaw_goal_now()) / self.max_yaw_step();
        vec![
            d(c.delta[0]),
            d(c.delta[1]),
            d(c.delta[2]),
            d(c.grip),
            d(dyaw),
        ]
    }

    fn act(&mut self, a: &[f32]) {
        let d = |i: usize| f64::from(a[i]).clamp(-1.0, 1.0);
        self.set_command(ArmCommand {
            delta: [d(0), d(1), d(2)],
            grip: d(3),
        });
        if a.len() > Self::default_action_width() {
            // Turns the yaw goal by that share of the most it can turn in a period: what a
            // scripted leaf's yaw asked for does through the OSC's rate limit.
            let yaw = self.yaw_goal_now() + d(4) * self.max_yaw_step();
            self.set_yaw_goal(yaw);
        }
    }

    fn refuse_action(&mut self) {
        self.count_refused_action();
    }

    fn actions_refused(&self) -> u64 {
        self.refused_actions()
    }
}
