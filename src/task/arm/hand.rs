//! The hand as the robot model and the encoders give it, for any world that reports the arm's
//! joints: where each pad is, how far the fingers reach along the tool, which objects the
//! gripper holds, and the wrist turn that squares the fingers to an object. arbor's Rapier world
//! (`sensors.rs`, `grasp.rs`) and a world from outside (`outside.rs`) answer their views through
//! it, so a leaf reads the same hand in both.

use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::{ArmView, Hand, Kinematics};
use crate::robot::{Model, ShapeKind};

/// What the hand's geometry needs of the robot: its model, its finger joints, the closing axis
/// in the tool frame, the scene file's hand, and the body whose joint turns the tool.
pub(super) struct HandGeometry<'a> {
    pub model: &'a Model,
    /// Model index of each finger joint (and its body).
    pub fingers: &'a [usize],
    pub closing_in_tool: Vector3<f64>,
    pub hand: &'a Hand,
    /// The body the tool frame is fixed in (its joint is the wrist's last).
    pub wrist: Option<usize>,
}

impl HandGeometry<'_> {
    /// How far the fingers reach along the tool's z axis, m, from their collision shapes.
    pub fn fingers_z(&self, k: &Kinematics) -> [f64; 2] {
        let to_tool = k.tool.inverse();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &b in self.fingers {
            for shape in &self.model.bodies[b].shapes {
                let e = match shape.kind {
                    ShapeKind::Box(full) => Vector3::from(full) / 2.0,
                    ShapeKind::Capsule { radius, length } => {
                        Vector3::new(radius, radius, length / 2.0 + radius)
                    }
                    ShapeKind::Cylinder { radius, length } => {
                        Vector3::new(radius, radius, length / 2.0)
                    }
                    ShapeKind::Sphere(r) => Vector3::repeat(r),
                };
                let pose = to_tool * k.poses.bodies[b] * shape.pose;
                for corner in 0..8 {
                    let c = Vector3::new(
                        if corner & 1 == 0 { -e.x } else { e.x },
                        if corner & 2 == 0 { -e.y } else { e.y },
                        if corner & 4 == 0 { -e.z } else { e.z },
                    );
                    let z = (pose * Point3::from(c)).z;
                    lo = lo.min(z);
                    hi = hi.max(z);
                }
            }
        }
        if lo > hi { [0.0, 0.0] } else { [lo, hi] }
    }

    /// Where each pad is along the closing axis from the grip point, m, from the fingers'
    /// travel.
    pub fn pad_positions(&self, k: &Kinematics) -> [f64; 2] {
        let axis = self.closing_in_tool.normalize();
        let half = self.hand.open_gap_m / 2.0;
        let mut pads = [-half, half];
        for (n, &b) in self.fingers.iter().take(2).enumerate() {
            // A finger whose travel is along +axis starts on the − side of the grip point.
            let travel = k.tool.rotation.inverse()
                * (k.poses.bodies[b].rotation * self.model.bodies[b].axis);
            let side = -travel.dot(&axis).signum();
            pads[n] = side * (half - k.fingers[n]);
        }
        pads
    }

    /// The turn about the vertical to add to the yaw goal so the fingers close across a pair of
    /// faces of `name`, from the orientation the OSC was asked for (`goal`). Of the four wrist
    /// yaws that do (two face pairs, each reachable turning either way), the smallest turn that
    /// keeps the last wrist joint 0.3 rad inside its limits, preferring the face pair whose
    /// open fingers stay 1.5 cm clear of `others` (a neighbour along the closing axis gets
    /// knocked). `None` for an unknown object.
    pub fn align_turn<V: ArmView + ?Sized>(
        &self,
        view: &V,
        k: &Kinematics,
        goal: &UnitQuaternion<f64>,
        name: &str,
        others: &[String],
    ) -> Option<f64> {
        use std::f64::consts::{FRAC_PI_2, PI};
        let d = self.face_yaw_error(view, name, goal)?;
        let (q, poses, tool) = (&k.q, &k.poses, &k.tool);
        let goal_axis = goal * self.closing_in_tool;
        let axis = tool.rotation * self.closing_in_tool;
        let goal_yaw = goal_axis.y.atan2(goal_axis.x);
        // How far the tool lags its yaw goal now.
        let lag = {
            let l = (goal_yaw - axis.y.atan2(axis.x)).rem_euclid(2.0 * PI);
            if l > PI { l - 2.0 * PI } else { l }
        };
        // The wrist joint that turns the tool about the vertical, and which way.
        let wrist = self.wrist.filter(|&b| b < q.len());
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
            self.finger_room(view, name, goal_yaw + d, others),
            self.finger_room(view, name, goal_yaw + other, others),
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
        best.map(|(_, turn)| turn)
    }

    /// The yaw (rad, in [−π/4, π/4)) from the fingers' closing axis to the nearest face
    /// direction of the named object, for the tool orientation `tool`.
    pub fn face_yaw_error<V: ArmView + ?Sized>(
        &self,
        view: &V,
        name: &str,
        tool: &UnitQuaternion<f64>,
    ) -> Option<f64> {
        let p = view.object_pose(name)?;
        let ax = p.rotation * Vector3::x();
        let face = ax.y.atan2(ax.x);
        let closing = tool * self.closing_in_tool;
        let now = closing.y.atan2(closing.x);
        let quarter = std::f64::consts::FRAC_PI_2;
        let d = (face - now).rem_euclid(quarter);
        Some(if d > quarter / 2.0 { d - quarter } else { d })
    }

    /// The horizontal distance (m) from the open fingers, closing along `axis_yaw` around the
    /// named object's centre, to the footprint of every one of `others` (itself skipped).
    fn finger_room<V: ArmView + ?Sized>(
        &self,
        view: &V,
        name: &str,
        axis_yaw: f64,
        others: &[String],
    ) -> f64 {
        let Some(c) = view.object_position(name) else {
            return f64::INFINITY;
        };
        let (s, co) = axis_yaw.sin_cos();
        let mut room = f64::INFINITY;
        for other in others {
            if other == name {
                continue;
            }
            let (Some(p), Some(h)) = (view.object_pose(other), view.object_half(other)) else {
                continue;
            };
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
}

/// The gripper's object detection after a control period: an object is held once the pads are
/// on it under a closing command (`closing`), and stays held while they are, whatever the
/// command, so a release ends when the pads leave it and not at the command. `held` is the last
/// period's, by `movable`'s order.
pub(super) fn detect_held<V: ArmView + ?Sized>(
    view: &V,
    movable: &[String],
    held: &[bool],
    closing: bool,
) -> Vec<bool> {
    let grips = super::view::grips_among(view, movable);
    (grips.iter().enumerate())
        .map(|(k, &grips)| (closing || held.get(k).copied().unwrap_or(false)) && grips)
        .collect()
}
