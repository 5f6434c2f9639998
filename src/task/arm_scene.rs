//! An arm scene as a file describes it (`scenes/*.yaml`, reference in `docs/scenes.md`): the
//! robot (description, base, start joints and their noise, tool frame, fingers, hand geometry,
//! controller gains), the tables, the objects with their shapes and placement distributions,
//! clutter, static fixtures (boxes, bins) and regions, the start, the goal and the physics.
//! [`ArmScene::check`] checks every value; `task/arm_build.rs` makes the world of one seed.

use std::path::PathBuf;
use std::sync::Arc;

use super::TaskError;
use super::arm_env::Hand;
use super::goal::Goal;
use super::named::{Named, one_of};
use crate::control::{GripperGains, OscGains};
use crate::robot::Model;
use crate::sim::{BodyShape, SimParams};
use crate::util::Checker;

fn one() -> f64 {
    1.0
}

/// The arm and its controllers.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmRobot {
    /// Robot description (URDF), relative to the file that names it.
    pub urdf: PathBuf,
    /// Base position, world frame, m.
    pub base: [f64; 3],
    /// Base orientation as roll, pitch, yaw about the world's x, y, z, rad. Default upright.
    #[serde(default)]
    pub base_rpy: [f64; 3],
    /// The joints the OSC drives, base to tool.
    pub arm_joints: Vec<String>,
    /// The frame the OSC moves (the grip point).
    pub tool_frame: String,
    /// Finger joints, each positive closing.
    pub fingers: Vec<String>,
    /// Start positions of `arm_joints`, rad.
    pub q0: Vec<f64>,
    /// Gaussian noise on the start joints, rad. Default 0.
    #[serde(default)]
    pub q0_noise_rad: f64,
    /// Friction of the links. Default 1.
    #[serde(default = "one")]
    pub friction: f64,
    /// The hand's geometry.
    pub hand: Hand,
    /// Arm controller.
    #[serde(default)]
    pub osc: OscGains,
    /// Gripper controller.
    #[serde(default)]
    pub gripper: GripperGains,
}

/// A table: a fixed box whose top is at `top_z`.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table {
    /// Centre of the top, x and y, m. Default (0, 0).
    #[serde(default)]
    pub centre: [f64; 2],
    /// Height of the top, m.
    pub top_z: f64,
    /// Half extents, m.
    pub half: [f64; 3],
    /// Friction. Default 1.
    #[serde(default = "one")]
    pub friction: f64,
}

/// A shape as a file writes it: one of its keys (serde_yaml 0.9 reads enums only from YAML
/// tags, so the one-key map a user writes is read as this and converted).
#[derive(Clone, Copy, Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ShapeSpec {
    #[serde(rename = "box")]
    cuboid: Option<[f64; 3]>,
    sphere: Option<f64>,
    cylinder: Option<[f64; 2]>,
    capsule: Option<[f64; 2]>,
}

impl TryFrom<ShapeSpec> for Shape {
    type Error = super::named::OneOf;
    fn try_from(s: ShapeSpec) -> Result<Shape, super::named::OneOf> {
        let all = [
            ("box", s.cuboid.map(Shape::Box)),
            ("sphere", s.sphere.map(Shape::Sphere)),
            ("cylinder", s.cylinder.map(Shape::Cylinder)),
            ("capsule", s.capsule.map(Shape::Capsule)),
        ];
        one_of(
            all,
            "`box: [hx, hy, hz]`, `sphere: r`, `cylinder: [r, half_height]` or `capsule: [r, half_height]`",
        )
    }
}

/// The shape of an object; cylinders and capsules stand on their ends.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(try_from = "ShapeSpec")]
pub enum Shape {
    /// Half extents, m.
    Box([f64; 3]),
    /// Radius, m.
    Sphere(f64),
    /// Radius and half height, m.
    Cylinder([f64; 2]),
    /// Radius and half the segment's length, m.
    Capsule([f64; 2]),
}

impl Shape {
    /// Half extents of the shape's bounding box, m (what leaves stack and grasp by).
    pub fn half(&self) -> [f64; 3] {
        match *self {
            Shape::Box(h) => h,
            Shape::Sphere(r) => [r; 3],
            Shape::Cylinder([r, h]) => [r, r, h],
            Shape::Capsule([r, h]) => [r, r, h + r],
        }
    }

    pub(super) fn body(&self) -> BodyShape {
        match *self {
            Shape::Box(h) => BodyShape::Box(h),
            Shape::Sphere(r) => BodyShape::Ball(r),
            Shape::Cylinder([r, h]) => BodyShape::Cylinder(r, h),
            Shape::Capsule([r, h]) => BodyShape::Capsule(r, h),
        }
    }

    fn check(&self, c: &mut Checker) {
        match self {
            Shape::Box(h) => c.positive_all("box", h),
            Shape::Sphere(r) => c.positive("sphere", *r),
            Shape::Cylinder(v) => c.positive_all("cylinder", v),
            Shape::Capsule(v) => c.positive_all("capsule", v),
        }
    }
}

/// Beside another object: at `distance_m` from its centre, in a direction drawn at random.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Beside {
    /// The other object (placed earlier in the file).
    pub object: String,
    /// Centre to centre, m.
    pub distance_m: f64,
}

/// Where an object starts: uniform in a region (the scene's default one unless given), on top
/// of another object, beside one, or at a fixed point; with a yaw drawn from a range.
#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Placement {
    /// x and y ranges of the centre, m. Default the scene's `placement.range_m` square around
    /// the first table's centre.
    pub region: Option<[[f64; 2]; 2]>,
    /// On top of this object (placed earlier in the file), centred.
    pub on: Option<String>,
    /// Beside an object.
    pub beside: Option<Beside>,
    /// A fixed centre, x and y, m.
    pub at: Option<[f64; 2]>,
    /// Yaw range, rad. Default [0, 2π).
    pub yaw: Option<[f64; 2]>,
}

/// The scene's placement rules.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlacementRules {
    /// Objects without a region are uniform in ±this around the first table's centre, m.
    /// Default 0.08 (robosuite's Stack; seed 001 used 0.15).
    pub range_m: f64,
    /// Uniform placements are drawn again while their centre is closer than this to an
    /// object placed before, m. Default 0.0637.
    pub min_separation_m: f64,
    /// Draws of a place far enough from the objects placed before; when every one fails the
    /// scene does not build (robosuite raises its `RandomizationError`). Default 1000.
    pub attempts: usize,
    /// Objects start this far above their support, m, and settle. Default 0.01.
    pub drop_m: f64,
}

impl Default for PlacementRules {
    fn default() -> Self {
        PlacementRules {
            range_m: 0.08,
            min_separation_m: 0.0637,
            attempts: 1000,
            drop_m: 0.01,
        }
    }
}

/// A movable object.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Object {
    /// Shape and size.
    pub shape: Shape,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Friction. Default 1.
    #[serde(default = "one")]
    pub friction: f64,
    /// Colour for viewers, RGB in [0, 1].
    #[serde(default)]
    pub colour: Option<[f64; 3]>,
    /// Where it starts.
    #[serde(default)]
    pub placement: Placement,
}

/// Clutter: `count` bricks named `clutter0`, `clutter1`, …, placed after the objects by the
/// default rule.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Clutter {
    /// How many. Default 0.
    pub count: usize,
    /// Shape. Default a 4 cm cube.
    pub shape: Shape,
    /// Mass, kg. Default 0.064.
    pub mass_kg: f64,
    /// Colour, RGB in [0, 1].
    pub colour: Option<[f64; 3]>,
}

impl Default for Clutter {
    fn default() -> Self {
        Clutter {
            count: 0,
            shape: Shape::Box([0.02; 3]),
            mass_kg: 0.064,
            colour: None,
        }
    }
}

/// A bin built from boxes on a table: a floor (the fixture's own name, which leaves can descend
/// onto) and four walls; its inside is a region of the same name.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bin {
    /// Centre, x and y, m.
    pub centre: [f64; 2],
    /// Half extents of the inside, x and y, m.
    pub inner_half: [f64; 2],
    /// Height of the walls above the floor, m.
    pub height: f64,
    /// Wall thickness, m. Default 0.01.
    #[serde(default = "bin_wall")]
    pub wall: f64,
    /// Floor thickness, m. Default 0.01.
    #[serde(default = "bin_wall")]
    pub floor: f64,
}

fn bin_wall() -> f64 {
    0.01
}

/// A fixed box: centre (x, y, z) and half extents, m, and yaw, rad.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxFixture {
    /// Centre, m.
    pub at: [f64; 3],
    /// Half extents, m.
    pub half: [f64; 3],
    /// Yaw, rad. Default 0.
    #[serde(default)]
    pub yaw: f64,
}

#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct FixtureSpec {
    #[serde(rename = "box")]
    cuboid: Option<BoxFixture>,
    bin: Option<Bin>,
}

impl TryFrom<FixtureSpec> for Fixture {
    type Error = super::named::OneOf;
    fn try_from(s: FixtureSpec) -> Result<Fixture, super::named::OneOf> {
        one_of(
            [
                ("box", s.cuboid.map(Fixture::Box)),
                ("bin", s.bin.map(Fixture::Bin)),
            ],
            "`box: {at, half, yaw}` or `bin: {centre, inner_half, height, wall, floor}`",
        )
    }
}

/// A static fixture.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(try_from = "FixtureSpec")]
pub enum Fixture {
    /// A fixed box.
    Box(BoxFixture),
    /// A bin.
    Bin(Bin),
}

/// A named box-shaped region, for goals (`in_region`): centre and half extents, m.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// Centre, m.
    pub centre: [f64; 3],
    /// Half extents, m.
    pub half: [f64; 3],
    /// Mark it on the table for viewers: a 1 mm patch of its footprint on the first table's top,
    /// which nothing collides with. Default false.
    #[serde(default)]
    pub mark: bool,
    /// The mark's colour, RGB in [0, 1]. Default a pale yellow.
    #[serde(default)]
    pub colour: Option<[f64; 3]>,
}

/// Where an episode starts.
#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// This object starts held between the closed fingers above the table (seed 001's place
    /// subtask) instead of where its placement puts it.
    pub in_hand: Option<String>,
}

/// An arm scene: what its file holds.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmScene {
    /// The robot.
    pub robot: ArmRobot,
    /// Tables by name; the first is where placements default to.
    pub tables: Named<Table>,
    /// Placement rules.
    #[serde(default)]
    pub placement: PlacementRules,
    /// Movable objects, placed in this order.
    #[serde(default)]
    pub objects: Named<Object>,
    /// Clutter bricks.
    #[serde(default)]
    pub clutter: Clutter,
    /// Static fixtures.
    #[serde(default)]
    pub fixtures: Named<Fixture>,
    /// Regions for goals.
    #[serde(default)]
    pub regions: Named<RegionSpec>,
    /// The object plots follow (finger misalignment, clearance). Default the first object.
    #[serde(default)]
    pub focus: Option<String>,
    /// The start.
    #[serde(default)]
    pub start: Start,
    /// What counts as success.
    #[serde(default)]
    pub goal: Goal,
    /// Control rate, Hz. Default 20.
    #[serde(default = "default_hz")]
    pub control_hz: f64,
    /// Longest episode, control periods. Default 1000.
    #[serde(default = "default_horizon")]
    pub horizon: u64,
    /// Physics.
    #[serde(default)]
    pub sim: SimParams,
    /// Faults, each off by default.
    #[serde(default)]
    pub faults: super::Faults,
}

fn default_hz() -> f64 {
    20.0
}

fn default_horizon() -> u64 {
    1000
}

/// Longest episode a scene may ask for, control periods (a week at 20 Hz): a run must end.
pub const MAX_HORIZON: u64 = 12_096_000;

/// Most physics steps a control period may take: a slower control rate than this would stall
/// a run between ticks.
pub const MAX_SUBSTEPS: f64 = 10_000.0;

impl ArmScene {
    /// Every object name, clutter included, in placement order.
    pub fn object_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.objects.iter().map(|(n, _)| n.to_owned()).collect();
        v.extend((0..self.clutter.count).map(|i| format!("clutter{i}")));
        v
    }

    /// Every region name: the `regions:` and each bin's.
    pub fn region_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.regions.iter().map(|(n, _)| n.to_owned()).collect();
        v.extend(
            self.fixtures
                .iter()
                .filter(|(_, f)| matches!(f, Fixture::Bin(_)))
                .map(|(n, _)| n.to_owned()),
        );
        v
    }

    /// Checks the robot fields that name parts of `model`: the arm's joints, the fingers, the
    /// tool frame and the hand's closing frame must exist in it, so a misspelt name is refused
    /// at load rather than failing every episode.
    pub fn check_robot(&self, model: &Model) -> Result<(), Vec<crate::util::FieldError>> {
        let mut c = Checker::new("robot");
        let r = &self.robot;
        let joints = || model.bodies.iter().map(|b| b.joint.as_str());
        let frames = || model.frames.iter().map(|f| f.name.as_str());
        let missing = |what: &str, name: &str, known: &mut dyn Iterator<Item = &str>| {
            let known: Vec<&str> = known.collect();
            let hint = crate::util::suggest(name, known.iter().copied())
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default();
            format!(
                "robot `{}` has no {what} `{name}`{hint}; it has {}",
                model.name,
                known.join(", ")
            )
        };
        for (i, j) in r.arm_joints.iter().enumerate() {
            if model.joint_index(j).is_none() {
                c.fail(
                    &format!("arm_joints[{i}]"),
                    missing("joint", j, &mut joints()),
                );
            }
        }
        for (i, j) in r.fingers.iter().enumerate() {
            if model.joint_index(j).is_none() {
                c.fail(&format!("fingers[{i}]"), missing("joint", j, &mut joints()));
            }
        }
        if model.frame(&r.tool_frame).is_none() {
            c.fail("tool_frame", missing("frame", &r.tool_frame, &mut frames()));
        }
        if !r.hand.closing_frame.is_empty() && model.frame(&r.hand.closing_frame).is_none() {
            c.fail(
                "hand.closing_frame",
                missing("frame", &r.hand.closing_frame, &mut frames()),
            );
        }
        c.finish()
    }

    /// Why `placement.min_separation_m` cannot be met, if it cannot: an object drawn from a
    /// region must land that far from every object placed before it in a region or at a point,
    /// and no two points of their areas are that far apart.
    pub(super) fn separation_unmet(&self) -> Option<String> {
        let sep = self.placement.min_separation_m;
        if !sep.is_finite() || sep <= 0.0 {
            return None;
        }
        let (_, t0) = self.tables.0.first()?;
        let r = self.placement.range_m;
        let default = [
            [t0.centre[0] - r, t0.centre[0] + r],
            [t0.centre[1] - r, t0.centre[1] + r],
        ];
        // Each object's area (a point is an area of no size); None where it depends on another.
        let clutter = (0..self.clutter.count).map(|i| (format!("clutter{i}"), Some(default), true));
        let areas: Vec<(String, Option<[[f64; 2]; 2]>, bool)> = self
            .objects
            .iter()
            .map(|(n, o)| {
                let pl = &o.placement;
                let area = if let Some([x, y]) = pl.at {
                    Some([[x, x], [y, y]])
                } else if pl.on.is_some() || pl.beside.is_some() {
                    None
                } else {
                    Some(pl.region.unwrap_or(default))
                };
                let drawn = pl.at.is_none() && pl.on.is_none() && pl.beside.is_none();
                (n.to_string(), area, drawn)
            })
            .chain(clutter)
            .collect();
        let farthest = |a: &[[f64; 2]; 2], b: &[[f64; 2]; 2]| {
            let dx = (a[0][1] - b[0][0]).abs().max((b[0][1] - a[0][0]).abs());
            let dy = (a[1][1] - b[1][0]).abs().max((b[1][1] - a[1][0]).abs());
            dx.hypot(dy)
        };
        for (i, (name, area, drawn)) in areas.iter().enumerate() {
            let (Some(a), true) = (area, drawn) else {
                continue;
            };
            for (other, b, _) in &areas[..i] {
                if let Some(b) = b
                    && farthest(a, b) < sep
                {
                    return Some(format!(
                        "{sep} m cannot be met: `{name}` is drawn where no point is farther than \
                         {:.3} m from `{other}`",
                        farthest(a, b)
                    ));
                }
            }
        }
        None
    }

    /// Checks every value; each failure names its field's path.
    pub fn check(&self) -> Result<(), Vec<crate::util::FieldError>> {
        let mut c = Checker::new("");
        self.check_robot_values(&mut c);
        self.check_tables(&mut c);
        self.check_placement(&mut c);
        self.check_objects(&mut c);
        self.check_statics(&mut c);
        self.check_start_and_goal(&mut c);
        c.finish()
    }

    /// The robot's own values (its names are checked against its model in `check_robot`).
    fn check_robot_values(&self, c: &mut Checker) {
        let r = &self.robot;
        c.under("robot", |c| {
            c.finite_all("base", &r.base);
            c.finite_all("base_rpy", &r.base_rpy);
            c.finite_all("q0", &r.q0);
            if r.q0.len() != r.arm_joints.len() {
                c.fail(
                    "q0",
                    format!(
                        "{} values for {} arm joints",
                        r.q0.len(),
                        r.arm_joints.len()
                    ),
                );
            }
            if r.arm_joints.is_empty() {
                c.fail("arm_joints", "name at least one joint");
            }
            c.non_negative("q0_noise_rad", r.q0_noise_rad);
            c.non_negative("friction", r.friction);
            c.under("hand", |c| r.hand.check(c));
            c.under("osc", |c| r.osc.check(c));
            c.under("gripper", |c| r.gripper.check(c));
        });
    }

    /// The tables.
    fn check_tables(&self, c: &mut Checker) {
        if self.tables.is_empty() {
            c.fail("tables", "a scene needs at least one table");
        }
        for (name, t) in self.tables.iter() {
            c.under(&format!("tables.{name}"), |c| {
                c.finite_all("centre", &t.centre);
                c.finite("top_z", t.top_z);
                c.positive_all("half", &t.half);
                c.non_negative("friction", t.friction);
            });
        }
    }

    /// The placement rules, and whether their separation can be met.
    fn check_placement(&self, c: &mut Checker) {
        let p = &self.placement;
        let table_half = self
            .tables
            .0
            .first()
            .map_or(f64::INFINITY, |(_, t)| t.half[0].min(t.half[1]));
        c.under("placement", |c| {
            c.non_negative("range_m", p.range_m);
            if p.range_m.is_finite() && p.range_m >= table_half {
                c.fail(
                    "range_m",
                    format!(
                        "{} m must be in [0, {table_half}) (on the table)",
                        p.range_m
                    ),
                );
            }
            c.non_negative("min_separation_m", p.min_separation_m);
            if p.attempts == 0 || p.attempts > 1_000_000 {
                c.fail(
                    "attempts",
                    format!("{} must be from 1 to 1000000", p.attempts),
                );
            }
            c.non_negative("drop_m", p.drop_m);
            if let Some(why) = self.separation_unmet() {
                c.fail("min_separation_m", why);
            }
        });
    }

    /// Each object: shape, mass, colour and where it is placed (on or beside one before it).
    fn check_objects(&self, c: &mut Checker) {
        let names = self.object_names();
        for (i, (name, o)) in self.objects.iter().enumerate() {
            c.under(&format!("objects.{name}"), |c| {
                c.under("shape", |c| o.shape.check(c));
                c.positive("mass_kg", o.mass_kg);
                c.non_negative("friction", o.friction);
                if let Some(col) = o.colour {
                    c.fraction_all("colour", &col);
                }
                let pl = &o.placement;
                c.under("placement", |c| {
                    if let Some([x, y]) = pl.region {
                        c.range("region[0]", x);
                        c.range("region[1]", y);
                    }
                    if let Some(y) = pl.yaw {
                        c.range("yaw", y);
                    }
                    if let Some(a) = pl.at {
                        c.finite_all("at", &a);
                    }
                    let earlier = &names[..i];
                    let mut known = |field: &str, other: &str| {
                        if !earlier.iter().any(|n| n == other) {
                            c.fail(
                                field,
                                format!("`{other}` is not an object placed before `{name}`"),
                            );
                        }
                    };
                    if let Some(on) = &pl.on {
                        known("on", on);
                    }
                    if let Some(b) = &pl.beside {
                        known("beside.object", &b.object);
                    }
                    if let Some(b) = &pl.beside {
                        c.non_negative("beside.distance_m", b.distance_m);
                    }
                    let kinds = [
                        pl.region.is_some(),
                        pl.on.is_some(),
                        pl.beside.is_some(),
                        pl.at.is_some(),
                    ];
                    if kinds.iter().filter(|k| **k).count() > 1 {
                        c.fail("", "give one of `region`, `on`, `beside` and `at`");
                    }
                });
            });
        }
    }

    /// Clutter, fixtures and regions.
    fn check_statics(&self, c: &mut Checker) {
        let names = self.object_names();
        c.under("clutter", |c| {
            c.under("shape", |c| self.clutter.shape.check(c));
            c.positive("mass_kg", self.clutter.mass_kg);
            if let Some(col) = self.clutter.colour {
                c.fraction_all("colour", &col);
            }
            if self.clutter.count > 100 {
                c.fail(
                    "count",
                    format!("{} bricks: at most 100", self.clutter.count),
                );
            }
        });
        for (name, f) in self.fixtures.iter() {
            c.under(&format!("fixtures.{name}"), |c| match f {
                Fixture::Box(BoxFixture { at, half, yaw }) => c.under("box", |c| {
                    c.finite_all("at", at);
                    c.positive_all("half", half);
                    c.finite("yaw", *yaw);
                }),
                Fixture::Bin(b) => c.under("bin", |c| {
                    c.finite_all("centre", &b.centre);
                    c.positive_all("inner_half", &b.inner_half);
                    c.positive("height", b.height);
                    c.positive("wall", b.wall);
                    c.positive("floor", b.floor);
                }),
            });
            if names.iter().any(|n| n == name) {
                c.fail(&format!("fixtures.{name}"), "an object has the same name");
            }
        }
        for (name, r) in self.regions.iter() {
            c.under(&format!("regions.{name}"), |c| {
                c.finite_all("centre", &r.centre);
                c.non_negative_all("half", &r.half);
                if let Some(col) = r.colour {
                    c.fraction_all("colour", &col);
                }
            });
        }
    }

    /// The focus, the start, the goal, the control rate, the horizon and the physics.
    fn check_start_and_goal(&self, c: &mut Checker) {
        let names = self.object_names();
        self.faults.check(c);
        if let Some(f) = &self.focus
            && !names.contains(f)
        {
            c.fail("focus", format!("`{f}` is not an object of the scene"));
        }
        if let Some(h) = &self.start.in_hand
            && !self.objects.iter().any(|(n, _)| n == h)
        {
            c.fail(
                "start.in_hand",
                format!("`{h}` is not an object of the scene"),
            );
        }
        c.under("goal", |c| {
            c.non_negative("hold_s", self.goal.hold_s);
            let horizon_s = self.horizon as f64 / self.control_hz;
            if self.goal.hold_s > horizon_s {
                c.fail(
                    "hold_s",
                    format!(
                        "a {} s hold is longer than the episode's horizon ({} periods at {} Hz: \
                         {horizon_s} s)",
                        self.goal.hold_s, self.horizon, self.control_hz
                    ),
                );
            }
            if let Some(g) = &self.goal.condition {
                c.under("condition", |c| g.check(c));
            }
        });
        c.positive("control_hz", self.control_hz);
        if self.horizon > MAX_HORIZON {
            c.fail(
                "horizon",
                format!("{} control periods: at most {MAX_HORIZON}", self.horizon),
            );
        }
        c.under("sim", |c| self.sim.check(c));
        if self.control_hz > 0.0 && self.sim.dt_s > 0.0 && self.control_hz.is_finite() {
            let n = (1.0 / self.control_hz / self.sim.dt_s).round();
            if n < 1.0 {
                c.fail(
                    "control_hz",
                    format!(
                        "{} Hz is not a rate slower than the physics",
                        self.control_hz
                    ),
                );
            } else if n > MAX_SUBSTEPS {
                c.fail(
                    "control_hz",
                    format!(
                        "{} Hz takes {n} physics steps a period: at most {MAX_SUBSTEPS}",
                        self.control_hz
                    ),
                );
            }
        }
        if let Some(g) = self.goal.condition.as_ref() {
            self.check_goal_names(g, c);
        }
    }

    /// Checks that the objects and regions `goal` names are the scene's; names still written
    /// as blackboard keys (`{source}`) are left for when a tree resolves them.
    pub fn check_goal_names(&self, goal: &super::Condition, c: &mut Checker) {
        let (mut objects, mut regions) = (Vec::new(), Vec::new());
        goal.names(&mut objects, &mut regions);
        // A name the goal reads twice (`source` in `on_top` and in `holding`) is one error.
        for names in [&mut objects, &mut regions] {
            names.sort();
            names.dedup();
        }
        let (known, known_regions) = (self.object_names(), self.region_names());
        for o in objects
            .iter()
            .filter(|o| !o.starts_with('{') && !known.contains(o))
        {
            c.fail(
                "goal.condition",
                format!(
                    "`{o}` is not an object of the scene (it has {})",
                    known.join(", ")
                ),
            );
        }
        for r in regions
            .iter()
            .filter(|r| !r.starts_with('{') && !known_regions.contains(r))
        {
            c.fail(
                "goal.condition",
                format!("`{r}` is not a region of the scene"),
            );
        }
    }

    /// Loads the robot description.
    pub fn load_model(&self) -> Result<Arc<Model>, TaskError> {
        Ok(Arc::new(Model::from_urdf(&self.robot.urdf)?))
    }
}
