//! The air-hockey arm's control layer as its leaves see it ([`MalletControl`]): the mallet's
//! pose from the joints, the workspace, the one reach model (position IK from the last
//! command's joints: [`MalletControl::mallet_reach`], which `command_mallet`, `reaches` and the
//! leaves' planning all use), the Cartesian command through IK into the joint PD chain, and the
//! command's state. arbor's own table ([`HockeyEnv`]) and a table arbor does not simulate
//! (`outside.rs`) each hold one, so a leaf's command becomes the same joint reference in both.

use std::sync::Arc;

use nalgebra::{Isometry3, Vector2, Vector3};

use super::{BOUND_BRAKE, HockeyCommand, HockeyEnv};
use crate::control::JointPd;
use crate::robot::{Frame, Model, PositionIk, REACHED_M};

/// The arm's model, its IK and joint PD chain, and the Cartesian reference last commanded.
#[derive(Clone, Debug)]
pub(crate) struct MalletControl {
    pub(super) model: Arc<Model>,
    pub(super) base: Isometry3<f64>,
    pub(super) pd: JointPd,
    pub(super) ik: PositionIk,
    pub(super) mallet: Frame,
    /// The Cartesian reference last commanded (position, velocity).
    pub(super) mallet_ref: (Vector2<f64>, Vector2<f64>),
    pub(super) home: Vector2<f64>,
    /// A command was set since the period began.
    pub(super) commanded: bool,
    /// The table's length and width and the mallet's radius, m; the control period, s.
    table_size: [f64; 2],
    mallet_radius: f64,
    period_s: f64,
    /// The height the IK holds the mallet frame at (an arm in space; a planar arm's IK sets
    /// only x and y), m.
    height: f64,
}

impl MalletControl {
    /// The control layer of `model` standing at `base`, holding the joints `q0`.
    pub(super) fn new(
        config: &super::HockeyConfig,
        model: Arc<Model>,
        base: Isometry3<f64>,
        mallet: Frame,
    ) -> Result<MalletControl, crate::task::TaskError> {
        let (pd, ik) = config.controllers(&model, &base, &mallet)?;
        let home3 = model
            .frame_pose(&model.forward(&base, &config.q0), &mallet)
            .translation
            .vector;
        let home = Vector2::new(home3.x, home3.y);
        Ok(MalletControl {
            model,
            base,
            pd,
            ik,
            mallet,
            mallet_ref: (home, Vector2::zeros()),
            home,
            commanded: false,
            table_size: config.table_size,
            mallet_radius: config.mallet_radius,
            period_s: 1.0 / config.control_hz,
            height: config.spatial.as_ref().map_or(0.0, |sp| sp.height_m),
        })
    }

    /// The mallet's centre for joints `q`, m.
    pub(super) fn mallet_pose(&self, q: &[f64]) -> Vector3<f64> {
        self.model
            .frame_pose(&self.model.forward(&self.base, q), &self.mallet)
            .translation
            .vector
    }

    /// The mallet's velocity for joints `q` moving at `qd`, m/s.
    pub(super) fn mallet_velocity(&self, q: &[f64], qd: &[f64]) -> Vector2<f64> {
        let poses = self.model.forward(&self.base, q);
        let j = self.model.frame_jacobian(&poses, &self.mallet);
        let v = j * nalgebra::DVector::from_column_slice(qd);
        Vector2::new(v[0], v[1])
    }

    /// Where the mallet centre may be commanded: the challenge's table constraint (x above
    /// −0.926, |y| below 0.471) shrunk by 2 cm for tracking error (1 cm was overshot once in
    /// 1,000 defends).
    pub(super) fn workspace(&self) -> ([f64; 2], f64) {
        let lx = self.table_size[0] / 2.0;
        // The challenge's bound: the mallet centre 0.04815 m inside the home end's rim.
        let x_min = -lx + self.mallet_radius + 0.02;
        let y_max = self.table_size[1] / 2.0 - self.mallet_radius - 0.02;
        ([x_min, -0.05], y_max)
    }

    /// Solves the mallet command (see [`HockeyEnv::command_mallet`]): the joints and joint
    /// velocities to set, and the distance by which the target was out of reach. The
    /// Cartesian reference is updated; the joint command is the caller's to set.
    pub(super) fn solve_mallet(
        &mut self,
        p: Vector2<f64>,
        v: Vector2<f64>,
    ) -> (Vec<f64>, Vec<f64>, f64) {
        let ([x_min, x_max], y_max) = self.workspace();
        let (pc, v) = self.brake_before_bounds(p, v, [x_min, -y_max], [x_max, y_max]);
        let seed = self.pd.command().0.to_vec();
        let (sol, qd) = self.ik.solve_with_velocity(
            &self.model,
            &self.base,
            &Vector3::new(pc.x, pc.y, self.height),
            &Vector3::new(v.x, v.y, 0.0),
            &seed,
        );
        // Out of reach (a corner of the box past the arm's stretch, where a learned leaf may
        // send it), the reference is where the solution puts the mallet: paths planned from
        // it then start where the arm can follow, not at a point no posture reaches.
        let at = if sol.residual > REACHED_M {
            let m = self.mallet_pose(&sol.q);
            Vector2::new(m.x, m.y)
        } else {
            pc
        };
        self.mallet_ref = (at, v);
        let off = sol.residual + (pc - p).norm();
        (sol.q, qd, off)
    }

    /// Keeps a mallet command inside the box [lo, hi]: toward each side it may not move faster
    /// than a stop at [`BOUND_BRAKE`] allows before the side, and on a side it slides along it.
    /// Leaves' paths may bulge toward a bound; without this a mallet arriving at speed would
    /// overshoot it by more than the margin.
    fn brake_before_bounds(
        &self,
        p: Vector2<f64>,
        v: Vector2<f64>,
        lo: [f64; 2],
        hi: [f64; 2],
    ) -> (Vector2<f64>, Vector2<f64>) {
        let prev = self.mallet_ref.0;
        let dt = self.period_s;
        let (mut p, mut v) = (p, v);
        for k in 0..2 {
            for (bound, s) in [(hi[k], 1.0), (lo[k], -1.0)] {
                // The point advances toward the side no faster than it could still stop, and
                // arrives with the velocity it can stop from in the room left.
                let room = ((bound - prev[k]) * s).max(0.0);
                let step_max = (dt * (2.0 * BOUND_BRAKE * room).sqrt()).min(room);
                if (p[k] - prev[k]) * s > step_max {
                    p[k] = prev[k] + s * step_max;
                }
                let left = ((bound - p[k]) * s).max(0.0);
                let allowed = (2.0 * BOUND_BRAKE * left).sqrt();
                if v[k] * s > allowed {
                    v[k] = s * allowed;
                }
            }
            if p[k] <= lo[k] || p[k] >= hi[k] {
                p[k] = p[k].clamp(lo[k], hi[k]);
                v[k] = 0.0;
            }
        }
        (p, v)
    }

    /// At a control period's start: an arm nobody commanded last period (the tree has
    /// finished) comes to rest.
    pub(super) fn begin_period(&mut self) {
        if !std::mem::take(&mut self.commanded) {
            self.pd.stop();
            self.mallet_ref.1 = Vector2::zeros();
        }
    }

    /// The control layer's command state: the joint controller, the Cartesian reference and
    /// whether a command was set this period.
    pub(super) fn command_state(&self) -> HockeyCommand {
        HockeyCommand {
            pd: self.pd.clone(),
            mallet_ref: self.mallet_ref,
            commanded: self.commanded,
        }
    }

    /// Puts back a command state taken by [`MalletControl::command_state`].
    pub(super) fn restore_command(&mut self, c: &HockeyCommand) {
        self.pd = c.pd.clone();
        self.mallet_ref = c.mallet_ref;
        self.commanded = c.commanded;
    }

    /// The point nearest `p` the arm reaches (from the last command's joints), and how far
    /// that is from `p`, m.
    pub(super) fn mallet_reach(&self, p: &Vector2<f64>) -> (Vector2<f64>, f64) {
        let sol = self.ik.solve(
            &self.model,
            &self.base,
            &Vector3::new(p.x, p.y, self.height),
            self.pd.command().0,
        );
        let m = self.mallet_pose(&sol.q);
        (Vector2::new(m.x, m.y), sol.residual)
    }

    /// The joints that put the mallet at `p` (from `seed` or the last command's joints).
    pub(super) fn mallet_ik(&self, p: &Vector2<f64>, seed: Option<&[f64]>) -> Vec<f64> {
        let seed = seed.unwrap_or(self.pd.command().0);
        self.ik
            .solve(
                &self.model,
                &self.base,
                &Vector3::new(p.x, p.y, self.height),
                seed,
            )
            .q
    }

    /// Joint velocity and acceleration limits (the model's and the controller's).
    pub(super) fn joint_rate_limits(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.model
                .bodies
                .iter()
                .map(|b| b.limits.velocity)
                .collect(),
            self.pd.gains().acceleration_limits.clone(),
        )
    }
}

impl HockeyEnv {
    pub(super) fn mallet_pose(&self, q: &[f64]) -> Vector3<f64> {
        self.arm.mallet_pose(q)
    }

    /// Mallet centre, measured, m.
    pub fn mallet_position(&self) -> Vector2<f64> {
        let p = self.mallet_pose(&self.world.robot_state(self.robot).q);
        Vector2::new(p.x, p.y)
    }

    /// Mallet velocity, measured, m/s.
    pub fn mallet_velocity(&self) -> Vector2<f64> {
        let s = self.world.robot_state(self.robot);
        self.arm.mallet_velocity(&s.q, &s.qd)
    }

    /// The mallet's home (its start point), m.
    pub fn home(&self) -> Vector2<f64> {
        self.arm.home
    }

    /// The Cartesian reference last commanded: position and velocity.
    pub fn mallet_reference(&self) -> (Vector2<f64>, Vector2<f64>) {
        self.arm.mallet_ref
    }

    /// Gap between the mallet's and the puck's collision shapes, m (0 in contact).
    pub fn mallet_puck_gap(&self) -> f64 {
        match self.disc {
            Some(disc) => self.world.object_distance(disc, self.puck),
            None => {
                let last = self.arm.model.dof() - 1;
                self.world.link_distance(self.robot, last, self.puck)
            }
        }
    }

    /// Mallet radius plus puck radius: centre distance at contact, m.
    pub fn contact_distance(&self) -> f64 {
        self.config.mallet_radius + self.config.puck_radius
    }

    /// Where the mallet centre may be commanded (see [`MalletControl::workspace`]).
    pub fn workspace(&self) -> ([f64; 2], f64) {
        self.arm.workspace()
    }

    /// Commands the mallet to be at `p` moving at `v` at the end of the coming control period,
    /// through inverse kinematics; the point is first kept inside [`HockeyEnv::workspace`].
    /// Returns the distance (m) by which the target was out of reach.
    ///
    /// The box's far corners are past the arm's reach: there the reference (what
    /// [`HockeyEnv::mallet_reference`] returns) is the nearest point the arm reaches.
    pub fn command_mallet(&mut self, p: Vector2<f64>, v: Vector2<f64>) -> f64 {
        let (q, qd, off) = self.arm.solve_mallet(p, v);
        self.set_joint_command(&q, &qd);
        off
    }

    /// The control layer's command state: the joint controller, the Cartesian reference and
    /// whether a command was set this period.
    pub fn command_state(&self) -> HockeyCommand {
        self.arm.command_state()
    }

    /// Puts back a command state taken by [`HockeyEnv::command_state`].
    pub fn restore_command(&mut self, c: &HockeyCommand) {
        self.arm.restore_command(c);
    }

    /// Commands joint positions and velocities for the end of the coming control period. A
    /// non-finite command is refused and counted; the last one is held.
    pub fn set_joint_command(&mut self, q: &[f64], qd: &[f64]) -> bool {
        self.arm.commanded = true;
        if self.faults.as_ref().is_some_and(|f| f.drop_now) {
            // Lost on the way: the controller keeps the last command.
            return true;
        }
        let ok = self.arm.pd.set_command(q, qd);
        if !ok {
            self.commands_refused += 1;
            if self.fault.is_none() && !q.iter().chain(qd).all(|x| x.is_finite()) {
                self.fault = Some(crate::task::Fault::Command(format!(
                    "non-finite joint command q={q:?} q̇={qd:?} at t = {:.3} s",
                    self.now()
                )));
            }
        }
        ok
    }

    /// The point nearest `p` the arm reaches (from the last command's joints), and how far
    /// that is from `p`, m.
    pub fn mallet_reach(&self, p: &Vector2<f64>) -> (Vector2<f64>, f64) {
        self.arm.mallet_reach(p)
    }

    /// Whether the arm reaches `p` (from the last command's joints).
    pub fn reaches(&self, p: &Vector2<f64>) -> bool {
        self.mallet_reach(p).1 < REACHED_M
    }

    /// The joints that put the mallet at `p` (from the last command's joints).
    pub fn mallet_ik(&self, p: &Vector2<f64>, seed: Option<&[f64]>) -> Vec<f64> {
        self.arm.mallet_ik(p, seed)
    }

    /// Joint velocity and acceleration limits (the model's and the controller's).
    pub fn joint_rate_limits(&self) -> (Vec<f64>, Vec<f64>) {
        self.arm.joint_rate_limits()
    }

    /// Joint positions and velocities, measured.
    pub fn joints(&self) -> (Vec<f64>, Vec<f64>) {
        let s = self.world.robot_state(self.robot);
        (s.q, s.qd)
    }

    /// The joint controller (its reference, limiter counts).
    pub fn controller(&self) -> &JointPd {
        &self.arm.pd
    }

    /// The robot model.
    pub fn model(&self) -> &Arc<Model> {
        &self.arm.model
    }
}
