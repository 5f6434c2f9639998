//! Building an arm scene's world for one seed ([`ArmScene::build`]): the tables, regions and
//! fixtures; the objects placed by the scene's rules (robosuite's: uniform in a region, drawn
//! again while too close); the robot with its controllers; and a start with an object in hand.
//! The draws are made in one order from one seeded stream, so a seed gives its scene bit for bit.

use std::collections::HashMap;
use std::f64::consts::TAU;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::config::{ArmScene, Bin, BoxFixture, Fixture, Object, Placement, Rule};
use super::{ArmCommand, ArmEnv, ArmView, Region};
use crate::control::{Gripper, Osc};
use crate::robot::Model;
use crate::sim::{ObjectId, RobotId, World};
use crate::task::{FaultState, TaskError};

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    // Box–Muller: deterministic across platforms, unlike a library's ziggurat tables might be.
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
}

fn rgba(c: [f64; 3]) -> [f64; 4] {
    [c[0], c[1], c[2], 1.0]
}

/// The bins' colour.
const WOOD: [f64; 4] = [0.55, 0.45, 0.3, 1.0];

/// What stands still: the fixtures' bodies, every named size and the regions (a bin's inside is
/// one).
#[derive(Default)]
struct Statics {
    fixed: HashMap<String, ObjectId>,
    sizes: HashMap<String, [f64; 3]>,
    regions: Vec<(String, Region)>,
}

/// The fixed world without its bodies: sizes, fixtures' poses (by name), regions.
pub(super) struct Known {
    pub sizes: HashMap<String, [f64; 3]>,
    pub poses: Vec<(String, Isometry3<f64>)>,
    pub regions: Vec<(String, Region)>,
}

/// The objects as placed.
struct Placed {
    /// Body of every object in the world (an object starting in hand is added later).
    objects: HashMap<String, ObjectId>,
    /// The movable objects, in placement order.
    movable: Vec<String>,
    /// The object that starts in hand, to add once the fingers are at it.
    in_hand: Option<Object>,
    /// The first object placed (the focus when the scene names none).
    first: Option<String>,
}

/// The robot in the world with its controllers.
struct Rig {
    robot: RobotId,
    base: Isometry3<f64>,
    osc: Osc,
    gripper: Gripper,
    /// The frame the fingers close along, in the hand.
    closing: Isometry3<f64>,
}

impl ArmScene {
    /// Builds the scene for one seed: the same seed gives the same scene, bit for bit.
    pub fn build(&self, model: Arc<Model>, seed: u64) -> Result<ArmEnv, TaskError> {
        self.check().map_err(TaskError::Fields)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut faults = FaultState::new(&self.faults, seed);
        let mut world = World::new(&self.sim);
        let mut statics = self.add_statics(&mut world);
        let placed = self.place(&mut world, &mut rng, &mut faults, &mut statics.sizes)?;
        let rig = self.add_robot(&mut world, &model, &mut rng, placed.in_hand.as_ref())?;
        let mut env = self.assemble(world, model, rig, statics, placed.objects, placed.movable);
        env.focus = self.focus.clone().or(placed.first).unwrap_or_default();
        if let Some(o) = placed.in_hand {
            self.start_in_hand(&mut env, &o, &mut faults);
        }
        if self.faults.any() {
            // Faults act from the first tick, on a scene that has settled without them.
            env.faults = Some(faults);
            env.applied = env.command;
        }
        env.observe();
        Ok(env)
    }

    /// The fixed world as the scene file gives it, for a world from outside: every fixture's
    /// size and pose, and the regions (a bin's inside is one).
    pub(super) fn statics(&self) -> Known {
        let mut world = World::new(&self.sim);
        let st = self.add_statics(&mut world);
        let mut poses: Vec<(String, Isometry3<f64>)> = (st.fixed.iter())
            .map(|(n, id)| (n.clone(), world.object_pose(*id)))
            .collect();
        poses.sort_by(|a, b| a.0.cmp(&b.0));
        Known {
            sizes: st.sizes,
            poses,
            regions: st.regions,
        }
    }

    /// The tables, the regions (marked on the table if asked) and the fixtures.
    fn add_statics(&self, world: &mut World) -> Statics {
        let mut st = Statics::default();
        let top = self.tables.0[0].1.top_z;
        for (name, t) in self.tables.iter() {
            let id = world.add_fixed_box(
                &Isometry3::translation(t.centre[0], t.centre[1], t.top_z - t.half[2]),
                t.half,
                t.friction,
            );
            world.name_object(id, name);
        }
        st.regions = self
            .regions
            .iter()
            .map(|(n, r)| {
                let region = Region {
                    centre: Vector3::from(r.centre),
                    half: Vector3::from(r.half),
                };
                (n.to_owned(), region)
            })
            .collect();
        for (name, r) in self.regions.iter().filter(|(_, r)| r.mark) {
            let at = Isometry3::translation(r.centre[0], r.centre[1], top + 0.0005);
            let id = world.add_marker(&at, [r.half[0], r.half[1], 0.0005]);
            world.name_object(id, &format!("{name}_mark"));
            world.set_object_colour(id, rgba(r.colour.unwrap_or([0.95, 0.9, 0.4])));
        }
        for (name, f) in self.fixtures.iter() {
            match f {
                Fixture::Box(b) => self.add_box_fixture(world, name, b, &mut st),
                Fixture::Bin(b) => self.add_bin(world, name, b, &mut st),
            }
        }
        st
    }

    fn add_box_fixture(&self, world: &mut World, name: &str, b: &BoxFixture, st: &mut Statics) {
        let BoxFixture { at, half, yaw } = b;
        let pose = Isometry3::from_parts(
            Translation3::new(at[0], at[1], at[2]),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), *yaw),
        );
        let id = world.add_fixed_box(&pose, *half, self.tables.0[0].1.friction);
        world.name_object(id, name);
        st.fixed.insert(name.to_owned(), id);
        st.sizes.insert(name.to_owned(), *half);
    }

    /// A bin: a floor and four walls on the first table, and its inside as a region.
    fn add_bin(&self, world: &mut World, name: &str, b: &Bin, st: &mut Statics) {
        let t0 = &self.tables.0[0].1;
        let top = t0.top_z;
        let [ix, iy] = b.inner_half;
        let (w, fl, h) = (b.wall, b.floor, b.height);
        let (cx, cy) = (b.centre[0], b.centre[1]);
        let floor_half = [ix + w, iy + w, fl / 2.0];
        let id = world.add_fixed_box(
            &Isometry3::translation(cx, cy, top + fl / 2.0),
            floor_half,
            t0.friction,
        );
        world.name_object(id, name);
        world.set_object_colour(id, WOOD);
        st.fixed.insert(name.to_owned(), id);
        st.sizes.insert(name.to_owned(), floor_half);
        let wz = top + fl + h / 2.0;
        let walls = [
            ("x+", [cx + ix + w / 2.0, cy], [w / 2.0, iy + w, h / 2.0]),
            ("x-", [cx - ix - w / 2.0, cy], [w / 2.0, iy + w, h / 2.0]),
            ("y+", [cx, cy + iy + w / 2.0], [ix, w / 2.0, h / 2.0]),
            ("y-", [cx, cy - iy - w / 2.0], [ix, w / 2.0, h / 2.0]),
        ];
        for (side, [x, y], half) in walls {
            let id = world.add_fixed_box(&Isometry3::translation(x, y, wz), half, t0.friction);
            let wall = format!("{name}_wall{side}");
            world.name_object(id, &wall);
            world.set_object_colour(id, WOOD);
            st.fixed.insert(wall.clone(), id);
            st.sizes.insert(wall, half);
        }
        let inside = Region {
            centre: Vector3::new(cx, cy, top + fl + h / 2.0),
            half: Vector3::new(ix, iy, h / 2.0),
        };
        st.regions.push((name.to_owned(), inside));
    }

    /// The objects, then the clutter, each placed by its rule and dropped from `drop_m`.
    fn place(
        &self,
        world: &mut World,
        rng: &mut ChaCha8Rng,
        faults: &mut FaultState,
        sizes: &mut HashMap<String, [f64; 3]>,
    ) -> Result<Placed, TaskError> {
        let drop = self.placement.drop_m;
        let clutter = (0..self.clutter.count).map(|i| {
            let o = Object {
                shape: self.clutter.shape,
                mass_kg: self.clutter.mass_kg,
                friction: 1.0,
                colour: self.clutter.colour,
                placement: Placement::default(),
            };
            (format!("clutter{i}"), o)
        });
        let all: Vec<(String, Object)> = self.objects.0.iter().cloned().chain(clutter).collect();
        let mut placed: Vec<(String, f64, f64, f64)> = Vec::new(); // name, x, y, top z
        let mut out = Placed {
            objects: HashMap::new(),
            movable: Vec::new(),
            in_hand: None,
            first: all.first().map(|(n, _)| n.clone()),
        };
        for (name, o) in &all {
            let half = o.shape.half();
            let (x, y, z) = self.position(name, &o.placement, half, &placed, rng)?;
            let [y0, y1] = o.placement.yaw.unwrap_or([0.0, TAU]);
            let yaw = if y1 > y0 {
                rng.random_range(y0..y1)
            } else {
                y0
            };
            placed.push((name.clone(), x, y, z + half[2] - drop));
            sizes.insert(name.clone(), half);
            out.movable.push(name.clone());
            if self.start.in_hand.as_deref() == Some(name.as_str()) {
                out.in_hand = Some(o.clone());
                continue;
            }
            let pose = Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
            );
            let id = self.add_object(world, name, o, &pose, faults);
            out.objects.insert(name.clone(), id);
        }
        Ok(out)
    }

    /// Where object `name` starts (its centre, lifted by `drop_m`): on or beside an object
    /// placed before it, on a fixture, at a point, or drawn in its region away from those
    /// placed before.
    fn position(
        &self,
        name: &str,
        pl: &Placement,
        half: [f64; 3],
        placed: &[(String, f64, f64, f64)],
        rng: &mut ChaCha8Rng,
    ) -> Result<(f64, f64, f64), TaskError> {
        let rules = &self.placement;
        let top = self.tables.0[0].1.top_z;
        let lifted = top + half[2] + rules.drop_m;
        let find = |n: &str| placed.iter().find(|p| p.0 == n).cloned();
        let region = match &pl.rule {
            Rule::On(on) => {
                let (x, y, t) = match self.fixtures.get(on) {
                    Some(f) => {
                        let ([x, y, t], _) = f.support(top);
                        (x, y, t)
                    }
                    None => {
                        let (_, x, y, t) = find(on).expect("checked: placed before");
                        (x, y, t)
                    }
                };
                return Ok((x, y, t + half[2] + rules.drop_m));
            }
            Rule::Beside(b) => {
                let (_, x, y, _) = find(&b.object).expect("checked: placed before");
                let (s, c) = rng.random_range(0.0..TAU).sin_cos();
                return Ok((x + b.distance_m * c, y + b.distance_m * s, lifted));
            }
            Rule::At([x, y]) => return Ok((*x, *y, lifted)),
            Rule::Uniform(region) => *region,
        };
        let [rx, ry] = region
            .or_else(|| self.default_region())
            .expect("checked: a scene has a table");
        let far = |p: (f64, f64)| {
            placed.iter().all(|q| {
                ((p.0 - q.1).powi(2) + (p.1 - q.2).powi(2)).sqrt() >= rules.min_separation_m
            })
        };
        for _ in 0..rules.attempts {
            let p = (
                rng.random_range(rx[0]..=rx[1]),
                rng.random_range(ry[0]..=ry[1]),
            );
            if far(p) {
                return Ok((p.0, p.1, lifted));
            }
        }
        Err(TaskError::Config(format!(
            "no place for `{name}` at least {} m from the objects placed before it in {} draws \
             (placement.min_separation_m, placement.attempts)",
            rules.min_separation_m, rules.attempts
        )))
    }

    /// One movable object's body at `pose`, its mass and friction scaled by the faults.
    fn add_object(
        &self,
        world: &mut World,
        name: &str,
        o: &Object,
        pose: &Isometry3<f64>,
        faults: &mut FaultState,
    ) -> ObjectId {
        let mass = o.mass_kg * faults.scale(self.faults.mass_scale);
        let friction = o.friction * faults.scale(self.faults.friction_scale);
        let id = world.add_shape(pose, o.shape.body(), Some(mass), friction);
        world.name_object(id, name);
        if let Some(c) = o.colour {
            world.set_object_colour(id, rgba(c));
        }
        id
    }

    /// The robot at its base with its start joints (noised), and its controllers.
    fn add_robot(
        &self,
        world: &mut World,
        model: &Arc<Model>,
        rng: &mut ChaCha8Rng,
        in_hand: Option<&Object>,
    ) -> Result<Rig, TaskError> {
        let rb = &self.robot;
        let [roll, pitch, yaw] = rb.base_rpy;
        let base = Isometry3::from_parts(
            Translation3::new(rb.base[0], rb.base[1], rb.base[2]),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        );
        let joint = |n: &str| {
            model.joint_index(n).ok_or_else(|| {
                TaskError::Config(format!("robot `{}` has no joint `{n}`", model.name))
            })
        };
        let mut q = vec![0.0; model.dof()];
        for (k, name) in rb.arm_joints.iter().enumerate() {
            q[joint(name)?] = rb.q0[k] + rb.q0_noise_rad * gauss(rng);
        }
        // In hand, the fingers start just closed on the object so the squeeze holds it at once.
        let f0 = in_hand.map_or(0.0, |o| {
            ((rb.hand.open_gap_m - 2.0 * o.shape.half()[1]) / rb.fingers.len().max(1) as f64)
                .max(0.0)
        });
        for name in &rb.fingers {
            q[joint(name)?] = f0;
        }
        let robot = world.add_robot(model.clone(), &base, &q, rb.friction);
        let arm: Vec<&str> = rb.arm_joints.iter().map(String::as_str).collect();
        let fingers: Vec<&str> = rb.fingers.iter().map(String::as_str).collect();
        let osc = Osc::new(model, &arm, &rb.tool_frame, rb.osc.clone(), &base, &q)?;
        let gripper = Gripper::new(model, &fingers, rb.gripper.clone())?;
        let closing = match model.frame(&rb.hand.closing_frame) {
            Some(f) => f.offset,
            None if rb.hand.closing_frame.is_empty() => Isometry3::identity(),
            None => {
                return Err(TaskError::Config(format!(
                    "robot `{}` has no frame `{}` (robot.hand.closing_frame)",
                    model.name, rb.hand.closing_frame
                )));
            }
        };
        Ok(Rig {
            robot,
            base,
            osc,
            gripper,
            closing,
        })
    }

    /// The environment of the built world, before its first tick.
    fn assemble(
        &self,
        world: World,
        model: Arc<Model>,
        rig: Rig,
        statics: Statics,
        mut objects: HashMap<String, ObjectId>,
        movable: Vec<String>,
    ) -> ArmEnv {
        let rb = &self.robot;
        for (n, id) in statics.fixed {
            objects.insert(n, id);
        }
        let open = ArmCommand {
            delta: [0.0; 3],
            grip: -1.0,
        };
        let closing_in_tool = (rig.osc.tool().offset.inverse() * rig.closing).rotation
            * Vector3::from(rb.hand.closing_axis);
        ArmEnv {
            world,
            model,
            robot: rig.robot,
            base: rig.base,
            osc: rig.osc,
            gripper: rig.gripper,
            objects,
            sizes: statics.sizes,
            movable,
            regions: statics.regions,
            hand: rb.hand.clone(),
            closing_in_tool,
            focus: String::new(),
            goal: self.goal.clone(),
            horizon: self.horizon,
            substeps: (1.0 / self.control_hz / self.sim.dt_s).round() as usize,
            command: open,
            ticks: 0,
            closed_for: 0,
            actions_refused: 0,
            table_top_z: self.tables.0[0].1.top_z,
            trace: None,
            kinematics: std::sync::OnceLock::new(),
            fault: None,
            faults: None,
            estimates: Default::default(),
            held: Vec::new(),
            applied: open,
            torques_refused: 0,
            fallen: Vec::new(),
        }
    }

    /// The object between the open pads at the grip point, yaw aligned with the fingers;
    /// closed on and let settle before the episode's first tick.
    fn start_in_hand(&self, env: &mut ArmEnv, o: &Object, faults: &mut FaultState) {
        let name = self.start.in_hand.clone().expect("in hand");
        let g = env.grip_position();
        let pose = env.model.frame_pose(
            &env.model
                .forward(&env.base, &env.world.robot_state(env.robot).q),
            env.osc.tool(),
        );
        let at = Isometry3::from_parts(Translation3::from(g), pose.rotation);
        let id = self.add_object(&mut env.world, &name, o, &at, faults);
        env.objects.insert(name, id);
        env.set_command(ArmCommand {
            delta: [0.0; 3],
            grip: 1.0,
        });
        for _ in 0..4 {
            env.step();
        }
        env.ticks = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stacking scene as its file gives it (its `kind:` is the loader's, not the scene's).
    fn stack() -> ArmScene {
        let src = include_str!("../../../scenes/stack.yaml").replace("kind: arm\n", "");
        serde_yaml::from_str(&src).unwrap()
    }

    fn cube_b(scene: &ArmScene) -> Vec<(String, f64, f64, f64)> {
        let t = &scene.tables.0[0].1;
        vec![("cubeB".into(), t.centre[0], t.centre[1], t.top_z)]
    }

    #[test]
    fn a_drawn_object_keeps_its_separation_from_those_placed_before() {
        let scene = stack();
        let placed = cube_b(&scene);
        let half = [0.02; 3];
        let sep = scene.placement.min_separation_m;
        let r = scene.placement.range_m;
        let centre = scene.tables.0[0].1.centre;
        for seed in 0..300 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let (x, y, z) = scene
                .position("cubeA", &Placement::default(), half, &placed, &mut rng)
                .unwrap();
            let d = (x - placed[0].1).hypot(y - placed[0].2);
            assert!(d >= sep, "seed {seed}: {d} m from cubeB, under {sep}");
            assert!((x - centre[0]).abs() <= r && (y - centre[1]).abs() <= r);
            // Dropped from drop_m above the table, resting on its half height.
            let want = scene.tables.0[0].1.top_z + half[2] + scene.placement.drop_m;
            assert!((z - want).abs() < 1e-12);
        }
    }

    #[test]
    fn a_separation_no_draw_meets_is_an_error_not_a_placement() {
        let mut scene = stack();
        // Within ±0.08 m of the table's centre no point is 0.3 m from cubeB there, nor from
        // anywhere cubeB itself is drawn (two such squares' farthest points are 0.226 m apart).
        scene.placement.min_separation_m = 0.3;
        scene.placement.attempts = 50;
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let e = scene
            .position(
                "cubeA",
                &Placement::default(),
                [0.02; 3],
                &cube_b(&scene),
                &mut rng,
            )
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("no place for `cubeA`") && e.contains("50 draws"),
            "{e}"
        );
        // And the scene's check says so before any episode.
        let why = scene.separation_unmet().expect("unmet");
        assert!(why.contains("cannot be met"), "{why}");
        assert!(stack().separation_unmet().is_none());
    }
}
