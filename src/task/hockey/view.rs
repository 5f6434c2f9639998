//! What the air-hockey robot observes and how it is commanded: the one view a hockey leaf or
//! condition reads ([`HockeyView`]). Its encoders (the mallet by forward kinematics), the scene
//! file's knowledge (the table, the radii, the puck's motion model), the camera at the end of the
//! puck's one perception chain (`observe.rs`), the serve's state, and the mallet's command
//! through the PD chain. The truth (`true_puck_position`, contacts) is not in it: the referee,
//! rewards, recorders and plots read that from [`super::HockeyEnv`] itself, so a world arbor
//! does not simulate (the Air Hockey Challenge's env) can run the same leaves by giving this
//! view.

use nalgebra::Vector2;

use super::super::puck::PuckModel;
use super::{HockeyConfig, HockeyEnv};

/// What the hockey robot observes and how it is commanded.
pub trait HockeyView {
    /// The robot's clock, s.
    fn now(&self) -> f64;
    /// The control period, s.
    fn control_dt_s(&self) -> f64;
    /// The scene file's parameters: the table, the radii, the robot's start.
    fn config(&self) -> &HockeyConfig;
    /// The puck's motion model (damping, rim bounces), for prediction.
    fn puck_model(&self) -> &PuckModel;
    /// A puck is in play (not between serves).
    fn puck_in_play(&self) -> bool;
    /// The puck's position now at the end of the perception chain, m.
    fn puck_position(&self) -> Vector2<f64>;
    /// The puck's velocity now at the end of the perception chain, m/s.
    fn puck_velocity(&self) -> Vector2<f64>;
    /// Both at once.
    fn puck_estimate(&self) -> (Vector2<f64>, Vector2<f64>);
    /// The mallet's home (its start point), m.
    fn home(&self) -> Vector2<f64>;
    /// The mallet's centre by the encoders' forward kinematics, m.
    fn mallet_position(&self) -> Vector2<f64>;
    /// The mallet's velocity by the encoders, m/s.
    fn mallet_velocity(&self) -> Vector2<f64>;
    /// The encoders: joint positions, rad, and velocities, rad/s.
    fn joints(&self) -> (Vec<f64>, Vec<f64>);
    /// The Cartesian reference last commanded: position and velocity.
    fn mallet_reference(&self) -> (Vector2<f64>, Vector2<f64>);
    /// Mallet radius plus puck radius: the centres' distance at contact, m.
    fn contact_distance(&self) -> f64;
    /// Where the mallet centre may be commanded: the lower x bound and the largest |y|, m.
    fn workspace(&self) -> ([f64; 2], f64);
    /// Whether the arm reaches `p` (from the last command's joints).
    fn reaches(&self, p: &Vector2<f64>) -> bool;
    /// The point nearest `p` the arm reaches, and how far that is from `p`, m.
    fn mallet_reach(&self, p: &Vector2<f64>) -> (Vector2<f64>, f64);
    /// The joints that put the mallet at `p`, from `seed` or the last command's joints.
    fn mallet_ik(&self, p: &Vector2<f64>, seed: Option<&[f64]>) -> Vec<f64>;
    /// Joint velocity and acceleration limits (the model's and the controller's).
    fn joint_rate_limits(&self) -> (Vec<f64>, Vec<f64>);
    /// Commands the mallet's Cartesian reference (position and velocity) for the next period;
    /// the distance by which it was out of reach, m.
    fn command_mallet(&mut self, p: Vector2<f64>, v: Vector2<f64>) -> f64;
}

impl HockeyView for HockeyEnv {
    fn now(&self) -> f64 {
        HockeyEnv::now(self)
    }
    fn control_dt_s(&self) -> f64 {
        HockeyEnv::control_dt_s(self)
    }
    fn config(&self) -> &HockeyConfig {
        HockeyEnv::config(self)
    }
    fn puck_model(&self) -> &PuckModel {
        HockeyEnv::puck_model(self)
    }
    fn puck_in_play(&self) -> bool {
        HockeyEnv::puck_in_play(self)
    }
    fn puck_position(&self) -> Vector2<f64> {
        HockeyEnv::puck_position(self)
    }
    fn puck_velocity(&self) -> Vector2<f64> {
        HockeyEnv::puck_velocity(self)
    }
    fn puck_estimate(&self) -> (Vector2<f64>, Vector2<f64>) {
        HockeyEnv::puck_estimate(self)
    }
    fn home(&self) -> Vector2<f64> {
        HockeyEnv::home(self)
    }
    fn mallet_position(&self) -> Vector2<f64> {
        HockeyEnv::mallet_position(self)
    }
    fn mallet_velocity(&self) -> Vector2<f64> {
        HockeyEnv::mallet_velocity(self)
    }
    fn joints(&self) -> (Vec<f64>, Vec<f64>) {
        HockeyEnv::joints(self)
    }
    fn mallet_reference(&self) -> (Vector2<f64>, Vector2<f64>) {
        HockeyEnv::mallet_reference(self)
    }
    fn contact_distance(&self) -> f64 {
        HockeyEnv::contact_distance(self)
    }
    fn workspace(&self) -> ([f64; 2], f64) {
        HockeyEnv::workspace(self)
    }
    fn reaches(&self, p: &Vector2<f64>) -> bool {
        HockeyEnv::reaches(self, p)
    }
    fn mallet_reach(&self, p: &Vector2<f64>) -> (Vector2<f64>, f64) {
        HockeyEnv::mallet_reach(self, p)
    }
    fn mallet_ik(&self, p: &Vector2<f64>, seed: Option<&[f64]>) -> Vec<f64> {
        HockeyEnv::mallet_ik(self, p, seed)
    }
    fn joint_rate_limits(&self) -> (Vec<f64>, Vec<f64>) {
        HockeyEnv::joint_rate_limits(self)
    }
    fn command_mallet(&mut self, p: Vector2<f64>, v: Vector2<f64>) -> f64 {
        HockeyEnv::command_mallet(self, p, v)
    }
}
