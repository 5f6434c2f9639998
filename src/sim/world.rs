//! The physics world and its handles.

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;

use super::convert::{pose, pose64, vec, vec64};
use super::robot::SimRobot;

/// Physics parameters of a world.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    /// Physics step, s. Default 0.002.
    pub dt_s: f64,
    /// Gravity, m/s². Default (0, 0, −9.81).
    pub gravity: [f64; 3],
    /// Stiffness of contacts as a natural frequency, Hz. Default 300: fingers then sink well under
    /// a millimetre into what they squeeze (Rapier's default of 30 lets them sink 5 mm).
    pub contact_frequency_hz: f64,
    /// Damping ratio of contacts. Default 10 (Rapier's).
    pub contact_damping_ratio: f64,
    /// Solver iterations (Rapier substeps) a step. Default 4 (Rapier's): 8 halved the speed and
    /// stacked no better (99.7 % against 99.6 % over 1,000 episodes). The stacking scene steps
    /// 5 ms in 2, every arm task's rate kept (docs/performance.md).
    pub solver_iterations: usize,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            dt_s: 0.002,
            gravity: [0.0, 0.0, -9.81],
            contact_frequency_hz: 300.0,
            contact_damping_ratio: 10.0,
            solver_iterations: 4,
        }
    }
}

impl SimParams {
    /// Checks the step (positive, at most 0.1 s), gravity, the contact model and the iterations.
    pub fn check(&self, c: &mut crate::util::Checker) {
        c.positive("dt_s", self.dt_s);
        if self.dt_s > 0.1 {
            c.fail(
                "dt_s",
                format!("{} s is not a physics step: give at most 0.1 s", self.dt_s),
            );
        }
        c.finite_all("gravity", &self.gravity);
        c.positive("contact_frequency_hz", self.contact_frequency_hz);
        c.non_negative("contact_damping_ratio", self.contact_damping_ratio);
        if !(1..=100).contains(&self.solver_iterations) {
            c.fail(
                "solver_iterations",
                format!("{} must be from 1 to 100", self.solver_iterations),
            );
        }
    }
}

/// A rigid object of the scene (a table, a brick).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ObjectId(pub(crate) usize);

/// A robot of the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RobotId(pub(crate) usize);

pub(crate) struct Object {
    pub(crate) body: RigidBodyHandle,
    pub(crate) collider: ColliderHandle,
    /// Exponential decay rates (1/s) of x, y and yaw velocity, for a puck on an air table.
    pub(crate) planar_damping: Option<[f64; 3]>,
    /// Name for viewers and logs.
    pub(crate) name: String,
    /// Colour for viewers (RGBA, 0–1), if the scene gives one.
    pub(crate) colour: Option<[f64; 4]>,
}

/// The collision shape of an object, in its body's frame; cylinders and capsules stand along z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BodyShape {
    /// A box of these half extents, m.
    Box([f64; 3]),
    /// A ball of this radius, m.
    Ball(f64),
    /// A cylinder: radius and half height, m.
    Cylinder(f64, f64),
    /// A capsule: radius and half the segment's length, m.
    Capsule(f64, f64),
}

/// Bounds no body of a sound simulation here comes near (a puck is served at 3 m/s at most, an
/// arm's links move at a few m/s): beyond them, or not finite, the physics has blown up.
pub struct BlowUp {
    /// Distance from the world origin, m.
    pub distance_m: f64,
    /// Linear speed, m/s.
    pub speed_m_s: f64,
    /// Angular speed, rad/s.
    pub spin_rad_s: f64,
}

/// The bounds [`World::blow_up`] checks.
pub const BLOW_UP: BlowUp = BlowUp {
    distance_m: 1.0e3,
    speed_m_s: 100.0,
    spin_rad_s: 1.0e3,
};

/// The sides of the prism a movable cylinder collides as: its faces lie within 0.5 % of the
/// radius (cos(π/32) = 0.9952), and its vertical edges and faces hold a pad's contact along
/// their length.
const CYLINDER_SIDES: usize = 32;

/// The simulation stopped being numbers: what went first, where and when.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct Unsound(pub String);

/// A Rapier world stepped at a fixed dt.
pub struct World {
    pub(crate) params: SimParams,
    gravity: Vector,
    integration: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    pub(crate) bodies: RigidBodySet,
    pub(crate) colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    pub(crate) multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    pub(crate) objects: Vec<Object>,
    pub(crate) robots: Vec<SimRobot>,
    steps: u64,
}

impl World {
    /// An empty world.
    pub fn new(params: &SimParams) -> World {
        let mut integration = IntegrationParameters {
            dt: params.dt_s as f32,
            num_solver_iterations: params.solver_iterations,
            // Recycling keeps a pair's contact points until the pair has moved 5 cm, far more
            // than a gripper's clearance: a stale pad–cube contact 18 mm apart pushed a cube away.
            contact_recycling: false,
            ..IntegrationParameters::default()
        };
        integration.contact_softness.natural_frequency = params.contact_frequency_hz as f32;
        integration.contact_softness.damping_ratio = params.contact_damping_ratio as f32;
        World {
            params: params.clone(),
            gravity: vec(&Vector3::from(params.gravity)),
            integration,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            objects: Vec::new(),
            robots: Vec::new(),
            steps: 0,
        }
    }

    /// The physics step, s.
    pub fn dt_s(&self) -> f64 {
        self.params.dt_s
    }

    /// Simulated time since the world was made, s.
    pub fn time_s(&self) -> f64 {
        self.steps as f64 * self.params.dt_s
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Inserts a body with one collider as a named-object slot.
    fn insert_object(
        &mut self,
        rb: RigidBody,
        c: ColliderBuilder,
        planar_damping: Option<[f64; 3]>,
    ) -> ObjectId {
        let body = self.bodies.insert(rb);
        let collider = self
            .colliders
            .insert_with_parent(c.build(), body, &mut self.bodies);
        let name = format!("object{}", self.objects.len());
        self.objects.push(Object {
            body,
            collider,
            planar_damping,
            name,
            colour: None,
        });
        ObjectId(self.objects.len() - 1)
    }

    fn add_object(
        &mut self,
        rb: RigidBody,
        half: [f64; 3],
        mass: Option<f64>,
        friction: f64,
    ) -> ObjectId {
        let mut c = ColliderBuilder::cuboid(half[0] as f32, half[1] as f32, half[2] as f32)
            .friction(friction as f32)
            .restitution(0.0);
        if let Some(m) = mass {
            c = c.mass(m as f32);
        }
        self.insert_object(rb, c, None)
    }

    /// A fixed, frictionless box (a rim of an air-hockey table) with restitution `restitution`.
    /// Robots pass through it (the challenge excludes the arm from the rims).
    pub fn add_rim(&mut self, at: &Isometry3<f64>, half: [f64; 3], restitution: f64) -> ObjectId {
        let c = ColliderBuilder::cuboid(half[0] as f32, half[1] as f32, half[2] as f32)
            .friction(0.0)
            .restitution(restitution as f32)
            .collision_groups(InteractionGroups::new(
                Group::GROUP_3,
                Group::ALL.difference(Group::GROUP_2 | Group::GROUP_3),
                InteractionTestMode::And,
            ));
        self.insert_object(RigidBodyBuilder::fixed().pose(pose(at)).build(), c, None)
    }

    /// A puck: a frictionless disc of `radius` and `mass` sliding in the plane of its centre
    /// `at`, with no table contact (an air table), its x, y and yaw velocities decaying at
    /// `damping` (1/s). Its restitution is combined with the larger of
    /// the two (Rapier's `Max` rule), so a rim's and a mallet's own values apply.
    pub fn add_puck(
        &mut self,
        at: &Vector3<f64>,
        radius: f64,
        mass: f64,
        restitution: f64,
        damping: [f64; 3],
    ) -> ObjectId {
        let rb = RigidBodyBuilder::dynamic()
            .translation(vec(at))
            .enabled_translations(true, true, false)
            .enabled_rotations(false, false, true)
            .gravity_scale(0.0)
            .can_sleep(false)
            .build();
        // A ball, not a cylinder: parry's cylinder contacts are polygonal (a measured 11° error
        // in the normal); a ball against a ball or a box at the same height is an exact disc.
        let c = ColliderBuilder::ball(radius as f32)
            .mass(mass as f32)
            .friction(0.0)
            .restitution(restitution as f32)
            .restitution_combine_rule(CoefficientCombineRule::Max);
        self.insert_object(rb, c, Some(damping))
    }

    /// A mallet's disc moved by its arm, not by contact (kinematic): a ball of `radius` at `at`
    /// with restitution `restitution` (combined as the larger), which the rims and the robots
    /// pass through as they pass through a mallet on the arm. Moved with
    /// [`World::move_kinematic`].
    pub fn add_kinematic_ball(
        &mut self,
        at: &Vector3<f64>,
        radius: f64,
        restitution: f64,
    ) -> ObjectId {
        let rb = RigidBodyBuilder::kinematic_position_based()
            .translation(vec(at))
            .build();
        let c = ColliderBuilder::ball(radius as f32)
            .friction(0.0)
            .restitution(restitution as f32)
            .restitution_combine_rule(CoefficientCombineRule::Max)
            .collision_groups(InteractionGroups::new(
                Group::GROUP_2,
                Group::ALL.difference(Group::GROUP_2),
                InteractionTestMode::And,
            ));
        self.insert_object(rb, c, None)
    }

    /// Where a kinematic object is at the end of the coming step: the step moves it there at
    /// the velocity that takes, and contacts see that velocity.
    pub fn move_kinematic(&mut self, id: ObjectId, position: &Vector3<f64>) {
        self.bodies[self.objects[id.0].body].set_next_kinematic_translation(vec(position));
    }

    /// Moves an object to `position` with velocities `linvel` and `angvel` (world frame).
    pub fn set_object_state(
        &mut self,
        id: ObjectId,
        position: &Vector3<f64>,
        linvel: &Vector3<f64>,
        angvel: &Vector3<f64>,
    ) {
        let rb = &mut self.bodies[self.objects[id.0].body];
        rb.set_translation(vec(position), true);
        rb.set_linvel(vec(linvel), true);
        rb.set_angvel(vec(angvel), true);
    }

    /// Makes an object fixed where it is, at rest: taken out of play (it fell off its table).
    pub fn freeze_object(&mut self, id: ObjectId) {
        let rb = &mut self.bodies[self.objects[id.0].body];
        rb.set_linvel(rapier3d::glamx::Vec3::ZERO, false);
        rb.set_angvel(rapier3d::glamx::Vec3::ZERO, false);
        rb.set_body_type(RigidBodyType::Fixed, true);
    }

    /// A fixed box (e.g. a table) with half extents `half` (m).
    pub fn add_fixed_box(
        &mut self,
        at: &Isometry3<f64>,
        half: [f64; 3],
        friction: f64,
    ) -> ObjectId {
        self.add_object(
            RigidBodyBuilder::fixed().pose(pose(at)).build(),
            half,
            None,
            friction,
        )
    }

    /// A dynamic box of `mass` kg, uniform density.
    pub fn add_box(
        &mut self,
        at: &Isometry3<f64>,
        half: [f64; 3],
        mass: f64,
        friction: f64,
    ) -> ObjectId {
        let rb = RigidBodyBuilder::dynamic()
            .pose(pose(at))
            .can_sleep(false)
            .build();
        self.add_object(rb, half, Some(mass), friction)
    }

    /// An object of any [`BodyShape`]: fixed, or dynamic with `mass` kg of uniform density.
    /// A box is built exactly as [`World::add_box`] and [`World::add_fixed_box`] build one.
    pub fn add_shape(
        &mut self,
        at: &Isometry3<f64>,
        shape: BodyShape,
        mass: Option<f64>,
        friction: f64,
    ) -> ObjectId {
        let rb = match mass {
            Some(_) => RigidBodyBuilder::dynamic().pose(pose(at)).can_sleep(false),
            None => RigidBodyBuilder::fixed().pose(pose(at)),
        }
        .build();
        let c = match shape {
            BodyShape::Box(half) => return self.add_object(rb, half, mass, friction),
            BodyShape::Ball(r) => ColliderBuilder::ball(r as f32),
            // A prism, not Rapier's cylinder: a flat pad on a cylinder's side touches it along
            // one line, and that contact held no turn about the closing axis (a can turned 18°
            // between a Robotiq's pads as the hand came down; as this prism, 2–4°).
            BodyShape::Cylinder(r, h) => {
                let sides = (0..CYLINDER_SIDES).flat_map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / CYLINDER_SIDES as f64;
                    [-h, h]
                        .map(|z| Vector::new((r * a.cos()) as f32, (r * a.sin()) as f32, z as f32))
                });
                let points: Vec<Vector> = sides.collect();
                // A size too small for a hull in f32 (the check refuses only non-positive ones)
                // takes Rapier's cylinder, which stands along y: turned onto z.
                ColliderBuilder::convex_hull(&points).unwrap_or_else(|| {
                    let upright = Pose::from_parts(
                        Vector::ZERO,
                        rapier3d::glamx::Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                    );
                    ColliderBuilder::cylinder(h as f32, r as f32).position(upright)
                })
            }
            BodyShape::Capsule(r, h) => ColliderBuilder::capsule_z(h as f32, r as f32),
        };
        let mut c = c.friction(friction as f32).restitution(0.0);
        if let Some(m) = mass {
            c = c.mass(m as f32);
        }
        self.insert_object(rb, c, None)
    }

    /// A marker: a fixed box that nothing collides with (a sensor), drawn by viewers, e.g. a
    /// target region marked on a table.
    pub fn add_marker(&mut self, at: &Isometry3<f64>, half: [f64; 3]) -> ObjectId {
        let c =
            ColliderBuilder::cuboid(half[0] as f32, half[1] as f32, half[2] as f32).sensor(true);
        self.insert_object(RigidBodyBuilder::fixed().pose(pose(at)).build(), c, None)
    }

    /// Gives an object a colour for viewers (RGBA, 0–1).
    pub fn set_object_colour(&mut self, id: ObjectId, rgba: [f64; 4]) {
        self.objects[id.0].colour = Some(rgba);
    }

    /// An object's pose.
    pub fn object_pose(&self, id: ObjectId) -> Isometry3<f64> {
        pose64(self.bodies[self.objects[id.0].body].position())
    }

    /// An object's linear and angular velocity, world frame.
    pub fn object_velocity(&self, id: ObjectId) -> (Vector3<f64>, Vector3<f64>) {
        let rb = &self.bodies[self.objects[id.0].body];
        (vec64(rb.linvel()), vec64(rb.angvel()))
    }

    /// Sets the joint torques (N m, or N for prismatic joints) applied at every step until
    /// changed, in the model's joint order.
    pub fn set_joint_torques(&mut self, id: RobotId, tau: &[f64]) {
        let r = &mut self.robots[id.0];
        assert_eq!(tau.len(), r.tau.len(), "torque vector length");
        r.tau.copy_from_slice(tau);
    }

    /// Advances the world by one physics step.
    pub fn step(&mut self) {
        for i in 0..self.robots.len() {
            self.apply_joint_torques(i);
        }
        self.pipeline.step(
            self.gravity,
            &self.integration,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        self.steps += 1;
        let dt = self.params.dt_s;
        for o in &self.objects {
            if let Some([cx, cy, cw]) = o.planar_damping {
                let rb = &mut self.bodies[o.body];
                let v = rb.linvel();
                let w = rb.angvel();
                let v = rapier3d::glamx::Vec3::new(
                    v.x * (-cx * dt).exp() as f32,
                    v.y * (-cy * dt).exp() as f32,
                    v.z,
                );
                let w = rapier3d::glamx::Vec3::new(w.x, w.y, w.z * (-cw * dt).exp() as f32);
                rb.set_linvel(v, false);
                rb.set_angvel(w, false);
            }
        }
    }

    /// True if the two colliders are within 1 mm of each other.
    pub(crate) fn colliders_touch(&self, a: ColliderHandle, b: ColliderHandle) -> bool {
        // Measured on the current poses: the narrow phase keeps a pair's contact flag set after
        // the shapes have parted (a gripper 8 cm above a released cube still "touched" it).
        let (ca, cb) = (&self.colliders[a], &self.colliders[b]);
        rapier3d::parry::query::distance(ca.position(), ca.shape(), cb.position(), cb.shape())
            .is_ok_and(|d| d.distance < 1e-3)
    }

    /// True if two objects touch.
    pub fn objects_touch(&self, a: ObjectId, b: ObjectId) -> bool {
        self.colliders_touch(self.objects[a.0].collider, self.objects[b.0].collider)
    }

    /// The distance (m) between two objects' shapes (0 when touching).
    pub fn object_distance(&self, a: ObjectId, b: ObjectId) -> f64 {
        let (a, b) = (
            &self.colliders[self.objects[a.0].collider],
            &self.colliders[self.objects[b.0].collider],
        );
        rapier3d::parry::query::distance(a.position(), a.shape(), b.position(), b.shape())
            .map_or(f64::INFINITY, |d| d.distance as f64)
    }

    /// The smallest distance (m) from robot link `body`'s shapes to `object` (0 when touching).
    pub fn link_distance(&self, robot: RobotId, body: usize, object: ObjectId) -> f64 {
        let o = &self.colliders[self.objects[object.0].collider];
        self.robots[robot.0].colliders[body]
            .iter()
            .filter_map(|c| {
                let c = &self.colliders[*c];
                rapier3d::parry::query::distance(c.position(), c.shape(), o.position(), o.shape())
                    .ok()
                    .map(|d| d.distance as f64)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The robot's joint state, or why it cannot be trusted (not finite: the blow-up named):
    /// what a controller is handed, so that it is never handed a NaN.
    pub fn sound_robot_state(&self, id: RobotId) -> Result<super::RobotState, Unsound> {
        let s = self.robot_state(id);
        if s.q.iter().chain(&s.qd).all(|x| x.is_finite()) {
            return Ok(s);
        }
        Err(Unsound(self.blow_up().unwrap_or_else(|| {
            format!(
                "numerical blow-up: joint state not finite at t = {:.3} s",
                self.time_s()
            )
        })))
    }

    /// The first body whose state is not finite or beyond what any scene here reaches (a
    /// numerical blow-up), described; `None` while every body is sound.
    pub fn blow_up(&self) -> Option<String> {
        let objects = self.objects.iter().map(|o| (o.body, o.name.as_str()));
        let links = self.robots.iter().flat_map(|r| {
            r.links
                .iter()
                .zip(&r.model.bodies)
                .map(|(h, b)| (*h, b.name.as_str()))
        });
        for (h, name) in objects.chain(links) {
            let rb = &self.bodies[h];
            let p = pose64(rb.position()).translation.vector;
            let (v, w) = (vec64(rb.linvel()), vec64(rb.angvel()));
            let bad =
                |x: &Vector3<f64>, max: f64| !(x.iter().all(|c| c.is_finite()) && x.norm() <= max);
            let what = if bad(&p, BLOW_UP.distance_m) {
                format!("position ({:.3e}, {:.3e}, {:.3e}) m", p.x, p.y, p.z)
            } else if bad(&v, BLOW_UP.speed_m_s) {
                format!("velocity {:.3e} m/s", v.norm())
            } else if bad(&w, BLOW_UP.spin_rad_s) {
                format!("angular velocity {:.3e} rad/s", w.norm())
            } else {
                continue;
            };
            return Some(format!(
                "numerical blow-up: body {name} {what} at t = {:.3} s",
                self.time_s()
            ));
        }
        None
    }

    /// True if any collision shape of robot link `body` (model body index) touches `object`.
    pub fn link_touches(&self, robot: RobotId, body: usize, object: ObjectId) -> bool {
        let o = self.objects[object.0].collider;
        self.robots[robot.0].colliders[body]
            .iter()
            .any(|c| self.colliders_touch(*c, o))
    }
}
