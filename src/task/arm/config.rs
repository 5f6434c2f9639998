//! An arm scene as a file describes it (`scenes/*.yaml`, reference in `docs/scenes.md`): the
//! robot (description, base, start joints and their noise, tool frame, fingers, hand geometry,
//! controller gains), the tables, the objects with their shapes and placement distributions,
//! clutter, static fixtures (boxes, bins) and regions, the start, the goal and the physics.
//! `check.rs` checks every value; `build.rs` makes the world of one seed.

use std::path::PathBuf;
use std::sync::Arc;

use super::Hand;
use crate::control::{GripperGains, OscGains};
use crate::robot::Model;
use crate::sim::{BodyShape, SimParams};
use crate::task::TaskError;
use crate::task::goal::Goal;
use crate::task::named::{Named, one_of};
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
    type Error = crate::task::named::OneOf;
    fn try_from(s: ShapeSpec) -> Result<Shape, crate::task::named::OneOf> {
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

    pub(super) fn check(&self, c: &mut Checker) {
        match self {
            Shape::Box(h) => c.positive_all("box", h),
            Shape::Sphere(r) => c.positive("sphere", *r),
            Shape::Cylinder(v) => c.positive_all("cylinder", v),
            Shape::Capsule(v) => c.positive_all("capsule", v),
        }
    }
}

/// Beside another object: at `distance_m` from its centre, in a direction drawn at random.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Beside {
    /// The other object (placed earlier in the file).
    pub object: String,
    /// Centre to centre, m.
    pub distance_m: f64,
}

/// The `placement:` map as a file writes it: at most one of its rule keys, and a yaw range.
#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PlacementSpec {
    region: Option<[[f64; 2]; 2]>,
    on: Option<String>,
    beside: Option<Beside>,
    at: Option<[f64; 2]>,
    yaw: Option<[f64; 2]>,
}

/// Where an object starts, by one rule.
#[derive(Clone, Debug, PartialEq)]
pub enum Rule {
    /// Uniform in a region: x and y ranges of the centre, m; `None` is the scene's
    /// `placement.range_m` square around the first table's centre. Drawn again while too close
    /// to an object placed before.
    Uniform(Option<[[f64; 2]; 2]>),
    /// On top of this object (placed earlier in the file) or fixture (a box's top, a bin's
    /// floor), centred.
    On(String),
    /// Beside an object.
    Beside(Beside),
    /// A fixed centre, x and y, m.
    At([f64; 2]),
}

/// Where an object starts: one rule (`region`, `on`, `beside` or `at`; none: uniform in the
/// scene's default region), and a yaw drawn from a range.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(try_from = "PlacementSpec")]
pub struct Placement {
    /// The rule.
    pub rule: Rule,
    /// Yaw range, rad. Default [0, 2π).
    pub yaw: Option<[f64; 2]>,
}

impl Default for Placement {
    fn default() -> Self {
        Placement {
            rule: Rule::Uniform(None),
            yaw: None,
        }
    }
}

impl TryFrom<PlacementSpec> for Placement {
    type Error = crate::task::named::OneOf;

    fn try_from(s: PlacementSpec) -> Result<Placement, crate::task::named::OneOf> {
        let given = [
            ("region", s.region.map(|r| Rule::Uniform(Some(r)))),
            ("on", s.on.map(Rule::On)),
            ("beside", s.beside.map(Rule::Beside)),
            ("at", s.at.map(Rule::At)),
        ];
        let rule = if given.iter().all(|(_, r)| r.is_none()) {
            Rule::Uniform(None)
        } else {
            one_of(given, "`region`, `on`, `beside` and `at`")?
        };
        Ok(Placement { rule, yaw: s.yaw })
    }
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
    type Error = crate::task::named::OneOf;
    fn try_from(s: FixtureSpec) -> Result<Fixture, crate::task::named::OneOf> {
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
    pub faults: crate::task::Faults,
    /// A world from outside: what its observations mean and what command it takes
    /// (`outside.rs`). Without it the scene is arbor's own Rapier world.
    #[serde(default)]
    pub outside: Option<super::outside::Outside>,
    /// The arm over ROS 2: topics, frames, QoS (`run-tree --ros2`, docs/ros2.md).
    #[serde(default)]
    pub ros2: Option<crate::ros2::Ros2Settings>,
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

    /// Every name a leaf can see: the movable objects, the fixtures and each bin's walls.
    pub fn sighted_names(&self) -> Vec<String> {
        let mut v = self.object_names();
        for (name, f) in self.fixtures.iter() {
            v.push(name.to_owned());
            if let Fixture::Bin(_) = f {
                v.extend(["x+", "x-", "y+", "y-"].map(|s| format!("{name}_wall{s}")));
            }
        }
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

    /// Loads the robot description.
    pub fn load_model(&self) -> Result<Arc<Model>, TaskError> {
        Ok(Arc::new(Model::from_urdf(&self.robot.urdf)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A placement is one rule; none given is the scene's default region; two given is refused
    /// with how to remove the one a `--world` value merged in beside the other.
    #[test]
    fn a_placement_is_one_rule_and_two_are_named() {
        let on: Placement = serde_yaml::from_str("{ on: cubeB }").unwrap();
        assert_eq!(on.rule, Rule::On("cubeB".into()));
        let default: Placement = serde_yaml::from_str("{ yaw: [0.0, 1.0] }").unwrap();
        assert_eq!(default.rule, Rule::Uniform(None));
        assert_eq!(default.yaw, Some([0.0, 1.0]));
        let e = serde_yaml::from_str::<Placement>("{ on: cubeB, at: [0.0, 0.0] }")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("give only one of") && e.contains("found `on` and `at`: remove one"),
            "{e}"
        );
    }
}
