//! Turning the fingers square to an object before a grasp in arbor's world, from the observed
//! view only (`hand.rs` holds the geometry): the object's observed pose, the others' observed
//! footprints, the tool's pose and the last wrist joint's limits from the encoders and the
//! robot model.

use super::ArmEnv;
use super::hand::HandGeometry;

impl ArmEnv {
    /// The hand's geometry, for `hand.rs`.
    pub(super) fn hand_geometry(&self) -> HandGeometry<'_> {
        HandGeometry {
            model: &self.model,
            fingers: self.gripper.fingers(),
            closing_in_tool: self.closing_in_tool,
            hand: &self.hand,
            wrist: self.osc.tool().body,
        }
    }

    /// Turns the gripper about the vertical so its fingers close across a pair of faces of the
    /// named object (`HandGeometry::align_turn`, every other named body as a neighbour). Does
    /// nothing for an unknown object.
    pub(super) fn align_fingers_with(&mut self, name: &str) {
        let others: Vec<String> = self.objects.keys().cloned().collect();
        let turn = self.hand_geometry().align_turn(
            self,
            self.kinematics(),
            &self.osc.goal_rotation(),
            name,
            &others,
        );
        if let Some(turn) = turn {
            let yaw = self.osc.yaw() + turn;
            self.osc.set_yaw(yaw);
        }
    }

    /// The turn (rad, in [−π/4, π/4)) about the vertical that would now square the fingers to
    /// the named object's nearest faces, from the tool as it is or (`goal`) from the orientation
    /// the OSC was last asked for; 0 for an unknown object.
    pub(super) fn finger_yaw_to(&self, name: &str, goal: bool) -> f64 {
        let from = if goal {
            self.osc.goal_rotation()
        } else {
            self.kinematics().tool.rotation
        };
        (self.hand_geometry().face_yaw_error(self, name, &from)).unwrap_or(0.0)
    }

    /// How far (rad) the fingers now are from closing across a face of the named object.
    pub(super) fn finger_misalignment(&self, name: &str) -> f64 {
        let tool = self.kinematics().tool.rotation;
        (self.hand_geometry().face_yaw_error(self, name, &tool)).map_or(f64::INFINITY, f64::abs)
    }
}
