//! What a learned leaf observes and commands on the air-hockey table: the puck's and mallet's
//! features (`puck_position`, `puck_at_x-0.6`, …) and the action (x, y, vx, vy).

use crate::learn::{FeatureError, PolicyScene, indexed};
use crate::task::{HockeyEnv, HockeyView, ObservedTable};

/// An observation of the air-hockey scene (table frame, m and m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HockeyFeature {
    /// `puck_position`.
    PuckPosition,
    /// `puck_velocity`.
    PuckVelocity,
    /// `mallet_position`, measured.
    MalletPosition,
    /// `mallet_velocity`, measured.
    MalletVelocity,
    /// `mallet_reference`: the last commanded position and velocity (4).
    MalletReference,
    /// `joint_positions`: the arm's joints, base to mallet, rad; as many as the layout's arm has.
    JointPositions,
    /// `joint_velocities`: the arm's joints, base to mallet, rad/s.
    JointVelocities,
    /// `puck_at_x<X>` (`puck_at_x-0.6`): where and when the puck, as the scene's puck model
    /// predicts it from the observed state, first reaches x ≤ X (y, vx, vy, t in s); if it does
    /// not within 3 s or before it leaves for the opponent's end, its y and velocity now and
    /// t = 3. The bounces off the rims folded in, as the scripted leaves' own prediction.
    PuckAtX(f64),
    /// `mallet_to_puck_line`: the last commanded mallet position in the frame of the puck's
    /// motion: along it (m, positive ahead of the puck) and across it (m, positive to the
    /// left). A frictionless contact keeps the puck's speed across the line of centres, so a
    /// catch that stops the puck must meet it with `across` within millimetres of 0. A puck
    /// slower than 5 cm/s has no line: the distance to it and 0.
    MalletToPuckLine,
}

/// What of a table shapes its features: how many joints the arm has (the planar arm's 3, the
/// iiwa14's 7), so `joint_positions` is as wide as the arm that records or runs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HockeyLayout {
    /// The arm's joints.
    pub joints: usize,
}

impl Default for HockeyLayout {
    /// The seed's planar arm: three joints.
    fn default() -> Self {
        HockeyLayout { joints: 3 }
    }
}

/// How far ahead `puck_at_x` looks, s, and its step.
const CROSSING_HORIZON_S: f64 = 3.0;
const CROSSING_STEP_S: f64 = 0.002;

const HOCKEY_FEATURES: [&str; 8] = [
    "puck_position",
    "puck_velocity",
    "mallet_position",
    "mallet_velocity",
    "mallet_reference",
    "joint_positions",
    "joint_velocities",
    "mallet_to_puck_line",
];

/// The learned leaves' side of a table: arbor's own and one from outside read the same features
/// through [`HockeyView`] and command the same control layer.
macro_rules! hockey_policy_scene {
    ($table:ty) => {
        impl PolicyScene for $table {
            type Feature = HockeyFeature;
            type Layout = HockeyLayout;
            type Command = crate::task::HockeyCommand;

            fn layout(&self) -> HockeyLayout {
                HockeyLayout {
                    joints: self.joints().0.len(),
                }
            }

            fn command_state(&self) -> crate::task::HockeyCommand {
                self.command_state()
            }

            fn restore_command(&mut self, c: &crate::task::HockeyCommand) {
                self.restore_command(c);
            }

            fn shadow_command(
                &self,
                _own: &crate::task::HockeyCommand,
            ) -> crate::task::HockeyCommand {
                // The scripted hockey leaves plan from the reference last commanded: in shadow they
                // plan from the learner's, so a label is the expert's way on from where the learner
                // took the mallet (a correction), not the next point of the expert's own path.
                self.command_state()
            }

            fn feature(
                name: &str,
                layout: &HockeyLayout,
            ) -> Result<(HockeyFeature, Vec<String>), FeatureError> {
                use HockeyFeature::*;
                let f = match name {
                    "puck_position" => PuckPosition,
                    "puck_velocity" => PuckVelocity,
                    "mallet_position" => MalletPosition,
                    "mallet_velocity" => MalletVelocity,
                    "mallet_reference" => MalletReference,
                    "joint_positions" => JointPositions,
                    "joint_velocities" => JointVelocities,
                    "mallet_to_puck_line" => MalletToPuckLine,
                    _ if name.starts_with("puck_at_x") => {
                        let x = &name["puck_at_x".len()..];
                        match x.parse::<f64>() {
                            Ok(x) if x.is_finite() => PuckAtX(x),
                            _ => {
                                return Err(FeatureError::Line(name.to_owned()));
                            }
                        }
                    }
                    _ => {
                        return Err(FeatureError::Unknown {
                            name: name.to_owned(),
                            scene: "air-hockey",
                            known: format!("{}, puck_at_x<X>", HOCKEY_FEATURES.join(", ")),
                        });
                    }
                };
                let comps = match f {
                    MalletReference => ["x", "y", "vx", "vy"]
                        .iter()
                        .map(|c| format!("{name}.{c}"))
                        .collect(),
                    JointPositions | JointVelocities => indexed(name, layout.joints),
                    MalletToPuckLine => vec![format!("{name}.along"), format!("{name}.across")],
                    PuckAtX(_) => ["y", "vx", "vy", "t"]
                        .iter()
                        .map(|c| format!("{name}.{c}"))
                        .collect(),
                    _ => vec![format!("{name}.x"), format!("{name}.y")],
                };
                Ok((f, comps))
            }

            fn observe(&self, f: &HockeyFeature, out: &mut Vec<f32>) -> Result<(), FeatureError> {
                observe_feature(self, f, out);
                Ok(())
            }

            fn recorded_features(&self) -> Vec<String> {
                // The defaults, and the puck's crossing of the scripted defend's catch line.
                HOCKEY_FEATURES
                    .iter()
                    .map(|s| s.to_string())
                    .chain(std::iter::once("puck_at_x-0.6".to_owned()))
                    .collect()
            }

            fn action_names() -> &'static [&'static str] {
                &["x", "y", "vx", "vy"]
            }

            fn action_bounds() -> &'static [(f32, f32)] {
                // The table is 1.948 × 1.038 m; the fastest mallet moves at about 3 m/s.
                &[(-1.2, 1.2), (-0.7, 0.7), (-8.0, 8.0), (-8.0, 8.0)]
            }

            fn action(&self) -> Vec<f32> {
                let (p, v) = self.mallet_reference();
                vec![p.x as f32, p.y as f32, v.x as f32, v.y as f32]
            }

            fn act(&mut self, a: &[f32]) {
                let f = |i: usize| f64::from(a[i]);
                self.command_mallet(
                    nalgebra::Vector2::new(f(0), f(1)),
                    nalgebra::Vector2::new(f(2), f(3)),
                );
            }

            fn refuse_action(&mut self) {
                self.actions_refused += 1;
            }

            fn actions_refused(&self) -> u64 {
                self.actions_refused
            }
        }
    };
}

hockey_policy_scene!(HockeyEnv);
hockey_policy_scene!(ObservedTable);

/// Appends feature `f` of the world `view` gives, as its robot observes it: what the learned
/// leaves read in arbor's table or in a world arbor does not simulate.
pub fn observe_feature(view: &impl HockeyView, f: &HockeyFeature, out: &mut Vec<f32>) {
    use HockeyFeature::*;
    let v2 = |out: &mut Vec<f32>, v: nalgebra::Vector2<f64>| out.extend([v.x as f32, v.y as f32]);
    match f {
        PuckPosition => v2(out, view.puck_position()),
        PuckVelocity => v2(out, view.puck_velocity()),
        MalletPosition => v2(out, view.mallet_position()),
        MalletVelocity => v2(out, view.mallet_velocity()),
        MalletReference => {
            let (p, v) = view.mallet_reference();
            v2(out, p);
            v2(out, v);
        }
        JointPositions | JointVelocities => {
            let (q, qd) = view.joints();
            let v = if *f == JointPositions { q } else { qd };
            out.extend(v.iter().map(|&x| x as f32));
        }
        MalletToPuckLine => {
            let (p, v) = view.puck_estimate();
            let off = view.mallet_reference().0 - p;
            let speed = v.norm();
            let (along, across) = if speed < 0.05 {
                (off.norm(), 0.0)
            } else {
                let d = v / speed;
                (d.dot(&off), d.x * off.y - d.y * off.x)
            };
            out.extend([along as f32, across as f32]);
        }
        PuckAtX(line) => {
            let (p, v) = view.puck_estimate();
            let path = view
                .puck_model()
                .predict(p, v, CROSSING_STEP_S, CROSSING_HORIZON_S);
            let s = path
                .iter()
                .take_while(|s| !(s.p.x > 0.0 && s.v.x > 0.0 && s.t > 0.0))
                .find(|s| s.p.x <= *line);
            let (y, u, t) = s.map_or((p.y, v, CROSSING_HORIZON_S), |s| (s.p.y, s.v, s.t));
            out.extend([y as f32, u.x as f32, u.y as f32, t as f32]);
        }
    }
}
