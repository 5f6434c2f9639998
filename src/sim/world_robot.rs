//! The world's robots: their joint state, torques, links and base, read and set by id.

use std::sync::Arc;

use nalgebra::Isometry3;
use rapier3d::prelude::*;

use super::convert::{pose64, vec};
use super::robot::{RobotState, Sets, SimRobot};
use super::world::{RobotId, World};
use crate::robot::{JointKind, Model};

impl World {
    /// Adds a robot as one multibody with its base fixed at `base` and joints at `q0`; every
    /// collision shape gets `friction`.
    pub fn add_robot(
        &mut self,
        model: Arc<Model>,
        base: &Isometry3<f64>,
        q0: &[f64],
        friction: f64,
    ) -> RobotId {
        let mut sets = Sets {
            bodies: &mut self.bodies,
            colliders: &mut self.colliders,
            multibody_joints: &mut self.multibody_joints,
        };
        let r = SimRobot::build(&mut sets, model, base, q0, friction);
        self.robots.push(r);
        RobotId(self.robots.len() - 1)
    }

    fn multibody(&self, r: &SimRobot) -> &Multibody {
        let id = self
            .multibody_joints
            .rigid_body_link(r.links[0])
            .expect("robot link");
        self.multibody_joints
            .get_multibody(id.multibody)
            .expect("multibody")
    }

    /// The robot's joint positions and velocities.
    pub fn robot_state(&self, id: RobotId) -> RobotState {
        let r = &self.robots[id.0];
        let mb = self.multibody(r);
        let v = mb.generalized_velocity();
        let mut s = RobotState {
            q: Vec::with_capacity(r.links.len()),
            qd: Vec::with_capacity(r.links.len()),
        };
        for (i, b) in r.model.bodies.iter().enumerate() {
            let c = mb.link(r.link_ids[i]).expect("link").joint().coords();
            s.q.push(match b.kind {
                JointKind::Revolute => c[3] as f64,
                JointKind::Prismatic => c[0] as f64,
            });
            s.qd.push(v[r.dofs[i]] as f64);
        }
        s
    }

    /// Gives every collision shape of the robot restitution `e` (combined with the larger of
    /// the two in a contact), e.g. an air-hockey mallet's.
    pub fn set_robot_restitution(&mut self, id: RobotId, e: f64) {
        let handles: Vec<ColliderHandle> = self.robots[id.0]
            .colliders
            .iter()
            .flatten()
            .copied()
            .collect();
        for h in handles {
            let c = &mut self.colliders[h];
            c.set_restitution(e as f32);
            c.set_restitution_combine_rule(CoefficientCombineRule::Max);
        }
    }

    /// The robot's model.
    pub fn robot_model(&self, id: RobotId) -> &Arc<Model> {
        &self.robots[id.0].model
    }

    /// The world pose of robot body `body` as Rapier has it.
    pub fn link_pose(&self, id: RobotId, body: usize) -> Isometry3<f64> {
        pose64(self.bodies[self.robots[id.0].links[body]].position())
    }

    /// The robot's base pose.
    pub fn robot_base(&self, id: RobotId) -> Isometry3<f64> {
        pose64(self.bodies[self.robots[id.0].base].position())
    }

    pub(crate) fn apply_joint_torques(&mut self, i: usize) {
        let r = &self.robots[i];
        let (links, base, model) = (r.links.clone(), r.base, r.model.clone());
        let tau = r.tau.clone();
        for &h in &links {
            let rb = &mut self.bodies[h];
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        for (k, b) in model.bodies.iter().enumerate() {
            if tau[k] == 0.0 {
                continue;
            }
            let child = &self.bodies[links[k]];
            let axis = vec(&(pose64(child.position()).rotation * b.axis));
            let parent = b.parent.map(|p| links[p]).unwrap_or(base);
            match b.kind {
                JointKind::Revolute => {
                    let t = axis * tau[k] as f32;
                    self.bodies[links[k]].add_torque(t, true);
                    if self.bodies[parent].is_dynamic() {
                        self.bodies[parent].add_torque(-t, true);
                    }
                }
                JointKind::Prismatic => {
                    let f = axis * tau[k] as f32;
                    let at = self.bodies[links[k]].center_of_mass();
                    self.bodies[links[k]].add_force(f, true);
                    if self.bodies[parent].is_dynamic() {
                        self.bodies[parent].add_force_at_point(-f, at, true);
                    }
                }
            }
        }
    }
}
