//! What a viewer needs of the world: every body's name, world pose and collision shapes (the
//! primitives a 3-D recording draws), and the robots' joint torques. Read-only.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::convert::pose64;
use super::world::{RobotId, World};

/// A collision shape in its body's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeView {
    /// A box of these half extents, m.
    Box([f64; 3]),
    /// A ball of this radius, m.
    Ball(f64),
    /// A cylinder along its local z (Rapier's stand along y; the pose here already turns them).
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half the length, m.
        half_height: f64,
    },
    /// A capsule along its local z.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Half the segment's length, m.
        half_height: f64,
    },
}

/// One body of the world as a viewer draws it.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyView {
    /// Unique name: the object's name, or the robot link's URDF name.
    pub name: String,
    /// Shapes with their poses in the body's frame.
    pub shapes: Vec<(Isometry3<f64>, ShapeView)>,
    /// True for a robot link.
    pub robot_link: bool,
    /// Colour the scene gives it (RGBA, 0–1), if any.
    pub colour: Option<[f64; 4]>,
}

fn shape_view(c: &rapier3d::prelude::Collider) -> Option<(Isometry3<f64>, ShapeView)> {
    let local = c
        .position_wrt_parent()
        .map(pose64)
        .unwrap_or_else(Isometry3::identity);
    let s = c.shape();
    // Rapier's cylinders and capsules stand along y; turn y onto z for a viewer's convention.
    let y_up = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2);
    if let Some(b) = s.as_cuboid() {
        let h = b.half_extents;
        return Some((local, ShapeView::Box([h.x as f64, h.y as f64, h.z as f64])));
    }
    if let Some(b) = s.as_ball() {
        return Some((local, ShapeView::Ball(b.radius as f64)));
    }
    if let Some(cy) = s.as_cylinder() {
        let pose = local * Isometry3::from_parts(Default::default(), y_up);
        let v = ShapeView::Cylinder {
            radius: cy.radius as f64,
            half_height: cy.half_height as f64,
        };
        return Some((pose, v));
    }
    // A movable cylinder collides as a prism standing along z (`World::add_shape`): drawn as
    // the cylinder it stands for.
    if let Some(p) = s.as_convex_polyhedron() {
        let pts = p.points();
        let radius = pts
            .iter()
            .map(|v| v.x.hypot(v.y) as f64)
            .fold(0.0, f64::max);
        let half_height = pts.iter().map(|v| v.z.abs() as f64).fold(0.0, f64::max);
        return Some((
            local,
            ShapeView::Cylinder {
                radius,
                half_height,
            },
        ));
    }
    if let Some(cap) = s.as_capsule() {
        let (a, b) = (cap.segment.a, cap.segment.b);
        let mid = Vector3::new(
            0.5 * (a.x + b.x) as f64,
            0.5 * (a.y + b.y) as f64,
            0.5 * (a.z + b.z) as f64,
        );
        let axis = Vector3::new((b.x - a.x) as f64, (b.y - a.y) as f64, (b.z - a.z) as f64);
        let rot = UnitQuaternion::rotation_between(&Vector3::z(), &axis)
            .unwrap_or_else(UnitQuaternion::identity);
        let pose = local * Isometry3::from_parts(mid.into(), rot);
        let v = ShapeView::Capsule {
            radius: cap.radius as f64,
            half_height: 0.5 * axis.norm(),
        };
        return Some((pose, v));
    }
    None
}

impl World {
    /// Names an object (for viewers and logs); unnamed objects are `object<i>`.
    pub fn name_object(&mut self, id: super::ObjectId, name: &str) {
        self.objects[id.0].name = name.to_string();
    }

    /// Every object and robot link with its shapes, in a fixed order that
    /// [`World::body_poses`] follows.
    pub fn bodies_view(&self) -> Vec<BodyView> {
        let mut out = Vec::new();
        for o in &self.objects {
            let shapes = shape_view(&self.colliders[o.collider])
                .into_iter()
                .collect();
            out.push(BodyView {
                name: o.name.clone(),
                shapes,
                robot_link: false,
                colour: o.colour,
            });
        }
        for r in &self.robots {
            for (i, b) in r.model.bodies.iter().enumerate() {
                let shapes = r.colliders[i]
                    .iter()
                    .filter_map(|&h| shape_view(&self.colliders[h]))
                    .collect();
                out.push(BodyView {
                    name: b.name.clone(),
                    shapes,
                    robot_link: true,
                    colour: None,
                });
            }
        }
        out
    }

    /// The world pose of every body, in [`World::bodies_view`]'s order, into `out`.
    pub fn body_poses(&self, out: &mut Vec<Isometry3<f64>>) {
        out.clear();
        for o in &self.objects {
            out.push(pose64(self.bodies[o.body].position()));
        }
        for r in &self.robots {
            for &h in &r.links {
                out.push(pose64(self.bodies[h].position()));
            }
        }
    }

    /// Every dynamic object's name and state (position, rotation quaternion ijkw, linear and
    /// angular velocity), in insertion order.
    pub fn moving_objects(&self) -> Vec<(String, Vec<f64>)> {
        self.objects
            .iter()
            .filter(|o| self.bodies[o.body].is_dynamic())
            .map(|o| {
                let rb = &self.bodies[o.body];
                let p = rb.position();
                let (v, w) = (rb.linvel(), rb.angvel());
                let t = p.translation;
                let r = p.rotation;
                let values = [
                    t.x, t.y, t.z, r.x, r.y, r.z, r.w, v.x, v.y, v.z, w.x, w.y, w.z,
                ]
                .iter()
                .map(|&x| x as f64)
                .collect();
                (o.name.clone(), values)
            })
            .collect()
    }

    /// The joint torques applied in the last step, model order.
    pub fn joint_torques(&self, id: RobotId) -> &[f64] {
        &self.robots[id.0].tau
    }
}
