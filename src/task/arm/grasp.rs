//! Turning the fingers square to an object before a grasp, from the observed view only: the
//! object's observed pose, the others' observed footprints, the tool's pose and the last wrist
//! joint's limits from the encoders and the robot model.

use nalgebra::{UnitQuaternion, Vector3};

use super::{ArmEnv, ArmView};

impl ArmEnv {
    /// The yaw (rad, in [−π/4, π/4)) from the fingers' closing axis to the nearest face
    /// direction of the named object, for the tool orientation `tool`.
    fn face_yaw_error(&self, name: &str, tool: &UnitQuaternion<f64>) -> Option<f64> {
        let p = self.object_pose(name)?;
        let ax = p.rotation * Vector3::x();
        let face = ax.y.atan2(ax.x);
        let closing = tool * self.closing_in_tool;
        let now = closing.y.atan2(closing.x);
        let quarter = std::f64::consts::FRAC_PI_2;
        let d = (face - now).rem_euclid(quarter);
        Some(if d > quarter / 2.0 { d - quarter } else { d })
    }

    /// Turns the gripper about the vertical so its fingers close across a pair of faces of the
    /// named object. Of the four wrist yaws that do (two face pairs, each reachable turning either
    /// way), it takes the smallest turn that keeps the last wrist joint 0.3 rad inside its
    /// limits, preferring the face pair whose open fingers stay 1.5 cm clear of other objects
    /// (a neighbour along the closing axis gets knocked). Does nothing for an unknown object.
    pub(super) fn align_fingers_with(&mut self, name: &str) {
        use std::f64::consts::{FRAC_PI_2, PI};
        let Some(d) = self.face_yaw_error(name, &self.osc.goal_rotation()) else {
            return;
        };
        let k = self.kinematics();
        let (q, poses, tool) = (&k.q, &k.poses, &k.tool);
        let goal_axis = self.osc.goal_rotation() * self.closing_in_tool;
        let axis = tool.rotation * self.closing_in_tool;
        let goal_yaw = goal_axis.y.atan2(goal_axis.x);
        // How far the tool lags its yaw goal now.
        let lag = {
            let l = (goal_yaw - axis.y.atan2(axis.x)).rem_euclid(2.0 * PI);
            if l > PI { l - 2.0 * PI } else { l }
        };
        // The wrist joint that turns the tool about the vertical, and which way.
        let wrist = self.osc.tool().body.filter(|&b| b < q.len());
        let wrist_limits = wrist.map(|b| {
            let j = &self.model.bodies[b];
            let up = (poses.bodies[b].rotation * j.axis).z;
            (b, j.limits.lower + 0.3, j.limits.upper - 0.3, up)
        });
        let other = if d < 0.0 {
            d + FRAC_PI_2
        } else {
            d - FRAC_PI_2
        };
        let (room_d, room_o) = (
            self.finger_room(name, goal_yaw + d),
            self.finger_room(name, goal_yaw + other),
        );
        let mut best: Option<((bool, bool, f64), f64)> = None;
        for (base, room, rival) in [(d, room_d, room_o), (other, room_o, room_d)] {
            for turn in [base, base + PI, base - PI] {
                let feasible = wrist_limits.is_none_or(|(b, lo, hi, up)| {
                    let q = q[b] + (turn + lag) / up;
                    up.abs() > 0.5 && (lo..=hi).contains(&q)
                });
                let roomy = room >= 0.015 || room >= rival;
                let key = (feasible, roomy, -turn.abs());
                if best.is_none_or(|(k, _)| key > k) {
                    best = Some((key, turn));
                }
            }
        }
        if let Some((_, turn)) = best {
            let yaw = self.osc.yaw() + turn;
            self.osc.set_yaw(yaw);
        }
    }

    /// The horizontal distance (m) from the open fingers, closing along `axis_yaw` around the
    /// named object's centre, to the footprint of every other object.
    fn finger_room(&self, name: &str, axis_yaw: f64) -> f64 {
        let Some(c) = self.object_position(name) else {
            return f64::INFINITY;
        };
        let (s, co) = axis_yaw.sin_cos();
        let mut room = f64::INFINITY;
        for other in self.objects.keys() {
            if other == name {
                continue;
            }
            let Some(p) = self.object_pose(other) else {
                continue;
            };
            let h = self.sizes[other];
            let inv = p.rotation.inverse();
            for side in [-1.0, 1.0] {
                for &r in &self.hand.finger_samples_m {
                    let f = Vector3::new(c.x + side * r * co, c.y + side * r * s, p.translation.z);
                    let l = inv * (f - p.translation.vector);
                    let dx = (l.x.abs() - h[0]).max(0.0);
                    let dy = (l.y.abs() - h[1]).max(0.0);
                    room = room.min((dx * dx + dy * dy).sqrt() - self.hand.finger_half_width_m);
                }
            }
        }
        room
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
        self.face_yaw_error(name, &from).unwrap_or(0.0)
    }

    /// How far (rad) the fingers now are from closing across a face of the named object.
    pub(super) fn finger_misalignment(&self, name: &str) -> f64 {
        let tool = self.kinematics().tool.rotation;
        self.face_yaw_error(name, &tool)
            .map_or(f64::INFINITY, f64::abs)
    }
}
