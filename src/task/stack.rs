//! The stacking scene of seed 001 (robosuite's Stack with a Sawyer): a table, the red cubeA to
//! pick and the green cubeB to stack it on, placed at random per seed; optional clutter bricks
//! and a start with cubeA already in hand. Numbers from `shared/reference/stack-robosuite.md`.

use std::collections::HashMap;
use std::f64::consts::TAU;
use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::TaskError;
use super::arm_env::{ArmCommand, ArmEnv};
use crate::control::{Gripper, GripperGains, Osc, OscGains};
use crate::robot::Model;
use crate::sim::{SimParams, World};

/// Where an episode starts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StackStart {
    /// Both cubes on the table, gripper open.
    #[default]
    Table,
    /// cubeA already held above the table (seed 001's later-subtask start).
    InHand,
}

/// What counts as success.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StackGoal {
    /// cubeA rests on cubeB, released, and is still there 0.5 s later.
    #[default]
    Stack,
    /// cubeA is held at least 5 cm above the table (the pick subtask).
    Lift,
}

/// The stacking scene's parameters. Defaults are the reference's.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StackConfig {
    /// Robot description. Default `robots/sawyer.urdf`.
    pub robot: String,
    /// Base position of the robot, m. Default (−0.56, 0, 0.912).
    pub robot_base: [f64; 3],
    /// Start joint positions of the arm, rad. Default [0, −1.18, 0, 2.18, 0, 0.57, −1.57].
    pub q0: [f64; 7],
    /// Gaussian noise on the start joints, rad. Default 0.02.
    pub q0_noise: f64,
    /// Height of the table top, m. Default 0.8.
    pub table_top_z: f64,
    /// Half extents of the table top, m. Default 0.4 × 0.4 (0.025 thick).
    pub table_half: [f64; 3],
    /// Friction of table and cubes. Default 1.0.
    pub friction: f64,
    /// Half size of cubeA, m. Default 0.02.
    pub cube_a_half: f64,
    /// Mass of cubeA, kg. Default 0.064.
    pub cube_a_mass: f64,
    /// Half size of cubeB, m. Default 0.025.
    pub cube_b_half: f64,
    /// Mass of cubeB, kg. Default 0.125.
    pub cube_b_mass: f64,
    /// Cube centres are uniform in ±this around the table centre, m. Default 0.08 (seed 001: 0.15).
    pub placement_range_m: f64,
    /// Cubes are resampled while their centres are closer than this, m. Default 0.0637.
    pub min_separation_m: f64,
    /// Extra bricks (cubeA's size) placed at random as clutter. Default 0.
    pub clutter: usize,
    /// Where the episode starts. Default the table.
    pub start: StackStart,
    /// What counts as success. Default stacking.
    pub goal: StackGoal,
    /// Control rate, Hz. Default 20 (25 physics steps of 2 ms).
    pub control_hz: f64,
    /// Longest episode, control periods. Default 1000.
    pub horizon: u64,
    /// Physics.
    pub sim: SimParams,
    /// Arm controller.
    pub osc: OscGains,
    /// Gripper controller.
    pub gripper: GripperGains,
}

impl Default for StackConfig {
    fn default() -> Self {
        StackConfig {
            robot: "robots/sawyer.urdf".into(),
            robot_base: [-0.56, 0.0, 0.912],
            q0: [0.0, -1.18, 0.0, 2.18, 0.0, 0.57, -1.57],
            q0_noise: 0.02,
            table_top_z: 0.8,
            table_half: [0.4, 0.4, 0.025],
            friction: 1.0,
            cube_a_half: 0.02,
            cube_a_mass: 0.064,
            cube_b_half: 0.025,
            cube_b_mass: 0.125,
            placement_range_m: 0.08,
            min_separation_m: 0.0637,
            clutter: 0,
            start: StackStart::Table,
            goal: StackGoal::Stack,
            control_hz: 20.0,
            horizon: 1000,
            sim: SimParams::default(),
            osc: OscGains::default(),
            gripper: GripperGains::default(),
        }
    }
}

const ARM: [&str; 7] = [
    "right_j0", "right_j1", "right_j2", "right_j3", "right_j4", "right_j5", "right_j6",
];
const FINGERS: [&str; 2] = ["l_finger_joint", "r_finger_joint"];

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    // Box–Muller: deterministic across platforms, unlike a library's ziggurat tables might be.
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
}

impl StackConfig {
    /// Checks the parameters.
    pub fn check(&self) -> Result<(), TaskError> {
        let bad = |name, message: String| Err(TaskError::Param { name, message });
        if !(self.control_hz > 0.0) || (1.0 / self.control_hz / self.sim.dt_s).round() < 1.0 {
            return bad(
                "control_hz",
                format!(
                    "{} Hz is not a positive rate slower than the physics",
                    self.control_hz
                ),
            );
        }
        if !(self.placement_range_m >= 0.0 && self.placement_range_m < self.table_half[0]) {
            return bad(
                "placement_range_m",
                format!(
                    "{} m must be in [0, {}) (on the table)",
                    self.placement_range_m, self.table_half[0]
                ),
            );
        }
        Ok(())
    }

    /// Builds the scene for one seed: the same seed gives the same scene, bit for bit.
    pub fn build(&self, model: Arc<Model>, seed: u64) -> Result<ArmEnv, TaskError> {
        self.check()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut world = World::new(&self.sim);
        let top = self.table_top_z;
        let th = self.table_half;
        let table = world.add_fixed_box(
            &Isometry3::translation(0.0, 0.0, top - th[2]),
            th,
            self.friction,
        );
        world.name_object(table, "table");

        // Cube placement: uniform in the range, resampled while too close (robosuite's rule).
        let r = self.placement_range_m;
        let place = |rng: &mut ChaCha8Rng, placed: &[(f64, f64)]| -> (f64, f64) {
            for _ in 0..1000 {
                let p = (rng.random_range(-r..=r), rng.random_range(-r..=r));
                if placed.iter().all(|q| {
                    ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt() >= self.min_separation_m
                }) {
                    return p;
                }
            }
            (rng.random_range(-r..=r), rng.random_range(-r..=r))
        };
        let mut placed = Vec::new();
        let mut objects = HashMap::new();
        let mut sizes = HashMap::new();
        let mut cubes = vec![
            ("cubeB".to_owned(), self.cube_b_half, self.cube_b_mass),
            ("cubeA".to_owned(), self.cube_a_half, self.cube_a_mass),
        ];
        for i in 0..self.clutter {
            cubes.push((format!("clutter{i}"), self.cube_a_half, self.cube_a_mass));
        }
        let mut in_hand_a = None;
        for (name, h, m) in &cubes {
            let (x, y) = place(&mut rng, &placed);
            let yaw = rng.random_range(0.0..TAU);
            placed.push((x, y));
            let pose = Isometry3::from_parts(
                Translation3::new(x, y, top + h + 0.01),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
            );
            if name == "cubeA" && self.start == StackStart::InHand {
                in_hand_a = Some((*h, *m));
                continue;
            }
            let id = world.add_box(&pose, [*h; 3], *m, self.friction);
            world.name_object(id, name);
            objects.insert(name.clone(), id);
            sizes.insert(name.clone(), [*h; 3]);
        }

        let base =
            Isometry3::translation(self.robot_base[0], self.robot_base[1], self.robot_base[2]);
        let mut q: Vec<f64> = self
            .q0
            .iter()
            .map(|q| q + self.q0_noise * gauss(&mut rng))
            .collect();
        // In hand, the fingers start just closed on cubeA so the squeeze holds it at once.
        let f0 = if self.start == StackStart::InHand {
            (0.0596 - 2.0 * self.cube_a_half) / 2.0
        } else {
            0.0
        };
        q.extend([f0, f0]);
        let robot = world.add_robot(model.clone(), &base, &q, self.friction);
        let osc = Osc::new(&model, &ARM, "grip_point", self.osc.clone(), &base, &q)?;
        let gripper = Gripper::new(&model, &FINGERS, self.gripper.clone())?;
        let substeps = (1.0 / self.control_hz / self.sim.dt_s).round() as usize;
        let mut env = ArmEnv {
            world,
            model,
            robot,
            base,
            osc,
            gripper,
            objects,
            sizes,
            substeps,
            command: ArmCommand {
                delta: [0.0; 3],
                grip: -1.0,
            },
            ticks: 0,
            closed_for: 0,
            actions_refused: 0,
            table_top_z: top,
            trace: None,
            kinematics: std::sync::OnceLock::new(),
        };
        if let Some((h, m)) = in_hand_a {
            // cubeA between the open pads at the grip point, yaw aligned with the fingers; close
            // and let the squeeze settle before the episode's first tick.
            let g = env.grip_position();
            let pose = env.model.frame_pose(
                &env.model
                    .forward(&env.base, &env.world.robot_state(env.robot).q),
                env.osc.tool(),
            );
            let at = Isometry3::from_parts(Translation3::from(g), pose.rotation);
            let id = env.world.add_box(&at, [h; 3], m, self.friction);
            env.world.name_object(id, "cubeA");
            env.objects.insert("cubeA".into(), id);
            env.sizes.insert("cubeA".into(), [h; 3]);
            env.set_command(ArmCommand {
                delta: [0.0; 3],
                grip: 1.0,
            });
            for _ in 0..4 {
                env.step();
            }
            env.ticks = 0;
        }
        Ok(env)
    }

    /// Whether the scene meets the goal now (the stack goal's 0.5 s is the runner's to wait).
    pub fn goal_met(&self, env: &ArmEnv) -> bool {
        match self.goal {
            StackGoal::Stack => env.on_top("cubeA", "cubeB") && !env.holding("cubeA"),
            StackGoal::Lift => {
                env.holding("cubeA")
                    && env
                        .object_position("cubeA")
                        .is_some_and(|p| p.z > self.table_top_z + self.cube_a_half + 0.05)
            }
        }
    }

    /// Loads the robot description named by `robot`, relative to `root`.
    pub fn load_model(&self, root: &Path) -> Result<Arc<Model>, TaskError> {
        Ok(Arc::new(Model::from_urdf(&root.join(&self.robot))?))
    }
}
