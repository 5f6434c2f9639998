//! Reading a URDF into a [`Model`]. urdf-rs parses; roxmltree gives the line of each element so
//! errors can point at it. Read: links (inertial, collision), joints (revolute, continuous,
//! prismatic, fixed; origin, axis, limit, dynamics damping). Ignored: visual elements, materials,
//! joint friction, calibration, mimic and safety controllers, transmissions, gazebo tags.
//! Refused: floating, planar and spherical joints, mesh collision shapes, loops, several roots.

// `!(mass >= 0.0)` refuses NaN too, where `mass < 0.0` would let it through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use super::error::UrdfError;
use super::model::{Body, Frame, JointKind, JointLimits, MassProps, Model, Shape, ShapeKind};

/// The largest URDF file read, bytes (the Panda's is 30 kB).
pub const MAX_URDF_BYTES: u64 = 16 << 20;

/// Reads and checks a URDF file.
pub fn load_urdf(path: &Path) -> Result<Model, UrdfError> {
    let src =
        crate::io::read_text_limited(path, MAX_URDF_BYTES).map_err(|source| UrdfError::Read {
            file: path.to_path_buf(),
            source,
        })?;
    parse_urdf(path, &src)
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    )
}

struct Locator<'a> {
    file: PathBuf,
    doc: roxmltree::Document<'a>,
}

impl Locator<'_> {
    /// Line and column of `<tag name="name">`, or (0, 0).
    fn pos(&self, tag: &str, name: &str) -> (u32, u32) {
        self.doc
            .descendants()
            .find(|n| n.has_tag_name(tag) && n.attribute("name") == Some(name))
            .map(|n| {
                let p = self.doc.text_pos_at(n.range().start);
                (p.row, p.col)
            })
            .unwrap_or((0, 0))
    }

    fn err(&self, tag: &str, name: &str, message: String) -> UrdfError {
        let (line, col) = self.pos(tag, name);
        UrdfError::Invalid {
            file: self.file.clone(),
            line,
            col,
            what: format!("{tag} `{name}`"),
            message,
        }
    }
}

fn mass_props(link: &urdf_rs::Link) -> MassProps {
    let i = &link.inertial.inertia;
    let inertia = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    MassProps {
        mass: link.inertial.mass.value,
        com: Vector3::zeros(),
        inertia,
    }
    .transformed(&pose(&link.inertial.origin))
}

fn shapes(
    link: &urdf_rs::Link,
    offset: &Isometry3<f64>,
    loc: &Locator<'_>,
) -> Result<Vec<Shape>, UrdfError> {
    let mut out = Vec::new();
    for c in &link.collision {
        let kind = match &c.geometry {
            urdf_rs::Geometry::Box { size } => ShapeKind::Box(size.0),
            urdf_rs::Geometry::Capsule { radius, length } => ShapeKind::Capsule {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Cylinder { radius, length } => ShapeKind::Cylinder {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Sphere { radius } => ShapeKind::Sphere(*radius),
            urdf_rs::Geometry::Mesh { filename, .. } => {
                return Err(loc.err("link", &link.name, format!("collision mesh `{filename}` is not supported; use box, cylinder, capsule or sphere")));
            }
        };
        let dims_ok = match kind {
            ShapeKind::Box(s) => s.iter().all(|x| *x > 0.0),
            ShapeKind::Capsule { radius, length } | ShapeKind::Cylinder { radius, length } => {
                radius > 0.0 && length >= 0.0
            }
            ShapeKind::Sphere(r) => r > 0.0,
        };
        if !dims_ok {
            return Err(loc.err(
                "link",
                &link.name,
                format!("collision shape {kind:?} needs positive dimensions"),
            ));
        }
        out.push(Shape {
            kind,
            pose: offset * pose(&c.origin),
            link: link.name.clone(),
        });
    }
    Ok(out)
}

/// Parses URDF text; `file` names it in errors.
pub fn parse_urdf(file: &Path, src: &str) -> Result<Model, UrdfError> {
    let doc = roxmltree::Document::parse(src).map_err(|e| {
        let p = e.pos();
        UrdfError::Xml {
            file: file.to_path_buf(),
            line: p.row,
            col: p.col,
            message: e.to_string(),
        }
    })?;
    let loc = Locator {
        file: file.to_path_buf(),
        doc,
    };
    let robot = urdf_rs::read_from_string(src).map_err(|e| UrdfError::Structure {
        file: file.to_path_buf(),
        message: e.to_string(),
    })?;

    let (links, children) = check_tree(&robot, &loc)?;
    let root = find_root(&robot, file, &loc)?;
    let mut model = Model {
        name: robot.name.clone(),
        base: root.to_owned(),
        base_mass: 0.0,
        base_com: Vector3::zeros(),
        base_inertia: Matrix3::zeros(),
        base_shapes: Vec::new(),
        bodies: Vec::new(),
        frames: Vec::new(),
    };
    let mut props: Vec<MassProps> = Vec::new();
    let mut base_props = MassProps::ZERO;
    // Depth-first, children in file order: bodies come out in the order Pinocchio numbers joints.
    // A link still to visit: its name, the body it hangs from, its fixed offset from that body
    // (fixed joints are merged), and the joint that reached it.
    type Visit<'a> = (
        &'a str,
        Option<usize>,
        Isometry3<f64>,
        Option<&'a urdf_rs::Joint>,
    );
    let mut stack: Vec<Visit<'_>> = vec![(root, None, Isometry3::identity(), None)];
    let mut visited = 0usize;
    while let Some((name, mut body, mut offset, joint)) = stack.pop() {
        visited += 1;
        if visited > robot.links.len() {
            return Err(loc.err("link", name, "the joints form a loop".into()));
        }
        let link = links[name];
        if let Some(j) = joint.filter(|j| j.joint_type != urdf_rs::JointType::Fixed) {
            model.bodies.push(moving_body(name, j, body, offset, &loc)?);
            props.push(MassProps::ZERO);
            body = Some(model.bodies.len() - 1);
            offset = Isometry3::identity();
        }
        let m = mass_props(link).transformed(&offset);
        let s = shapes(link, &offset, &loc)?;
        match body {
            Some(b) => {
                props[b] = props[b].add(&m);
                model.bodies[b].shapes.extend(s);
            }
            None => {
                base_props = base_props.add(&m);
                model.base_shapes.extend(s);
            }
        }
        model.frames.push(Frame {
            name: name.to_owned(),
            body,
            offset,
        });
        for j in children
            .get(name)
            .map(Vec::as_slice)
            .unwrap_or(&[])
            .iter()
            .rev()
        {
            // A fixed child folds into this body at the composed offset; a moving one starts a
            // body whose joint sits there.
            stack.push((&j.child.link, body, offset * pose(&j.origin), Some(j)));
        }
    }
    for (b, p) in model.bodies.iter_mut().zip(props) {
        b.mass = p.mass;
        b.com = p.com;
        b.inertia = p.inertia;
    }
    model.base_mass = base_props.mass;
    model.base_com = base_props.com;
    model.base_inertia = base_props.inertia;
    Ok(model)
}

/// The links by name and each link's child joints, checked: names unique, masses not
/// negative, every joint between defined links, one parent joint a link, supported types.
#[allow(clippy::type_complexity)]
fn check_tree<'a>(
    robot: &'a urdf_rs::Robot,
    loc: &Locator<'_>,
) -> Result<
    (
        HashMap<&'a str, &'a urdf_rs::Link>,
        HashMap<&'a str, Vec<&'a urdf_rs::Joint>>,
    ),
    UrdfError,
> {
    let mut links: HashMap<&str, &urdf_rs::Link> = HashMap::new();
    for l in &robot.links {
        if links.insert(&l.name, l).is_some() {
            return Err(loc.err("link", &l.name, "duplicate link name".into()));
        }
        if !(l.inertial.mass.value >= 0.0) {
            return Err(loc.err(
                "link",
                &l.name,
                format!("mass {} must be 0 or more", l.inertial.mass.value),
            ));
        }
    }
    let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    for j in &robot.joints {
        for (role, l) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !links.contains_key(l.as_str()) {
                return Err(loc.err(
                    "joint",
                    &j.name,
                    format!("{role} link `{l}` is not defined"),
                ));
            }
        }
        if parent_joint.insert(&j.child.link, j).is_some() {
            return Err(loc.err(
                "joint",
                &j.name,
                format!(
                    "link `{}` already has a parent joint; a URDF is a tree",
                    j.child.link
                ),
            ));
        }
        children.entry(&j.parent.link).or_default().push(j);
        match j.joint_type {
            urdf_rs::JointType::Revolute
            | urdf_rs::JointType::Continuous
            | urdf_rs::JointType::Prismatic
            | urdf_rs::JointType::Fixed => {}
            ref other => return Err(loc.err(
                "joint",
                &j.name,
                format!(
                    "{other:?} joints are not supported (revolute, continuous, prismatic, fixed)"
                )
                .to_lowercase(),
            )),
        }
    }
    Ok((links, children))
}

/// The one link without a parent joint.
fn find_root<'a>(
    robot: &'a urdf_rs::Robot,
    file: &Path,
    loc: &Locator<'_>,
) -> Result<&'a str, UrdfError> {
    let children: std::collections::HashSet<&str> =
        robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| !children.contains(n))
        .collect();
    match roots.as_slice() {
        [r] => Ok(*r),
        [] => Err(UrdfError::Invalid {
            file: file.to_path_buf(),
            line: 0,
            col: 0,
            what: format!("robot `{}`", robot.name),
            message: "no root link: the joints form a loop".into(),
        }),
        many => Err(loc.err(
            "link",
            many[1],
            format!(
                "several root links ({}); every link but one needs a parent joint",
                many.join(", ")
            ),
        )),
    }
}

/// The body a moving joint `j` starts at link `name`: hanging from `parent` at `origin`, its
/// axis and limits checked; its mass and shapes are added as the links fold into it.
fn moving_body(
    name: &str,
    j: &urdf_rs::Joint,
    parent: Option<usize>,
    origin: Isometry3<f64>,
    loc: &Locator<'_>,
) -> Result<Body, UrdfError> {
    let kind = if j.joint_type == urdf_rs::JointType::Prismatic {
        JointKind::Prismatic
    } else {
        JointKind::Revolute
    };
    let axis = Vector3::from(j.axis.xyz.0);
    if !(axis.norm() > 1e-9) {
        return Err(loc.err("joint", &j.name, "axis must be a non-zero vector".into()));
    }
    let limits = if j.joint_type == urdf_rs::JointType::Continuous {
        JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            effort: j.limit.effort,
            velocity: j.limit.velocity,
        }
    } else {
        if !(j.limit.lower <= j.limit.upper) {
            return Err(loc.err(
                "joint",
                &j.name,
                format!(
                    "limit lower {} is above upper {}",
                    j.limit.lower, j.limit.upper
                ),
            ));
        }
        JointLimits {
            lower: j.limit.lower,
            upper: j.limit.upper,
            effort: j.limit.effort,
            velocity: j.limit.velocity,
        }
    };
    Ok(Body {
        name: name.to_owned(),
        joint: j.name.clone(),
        kind,
        axis: axis.normalize(),
        limits,
        damping: j.dynamics.as_ref().map_or(0.0, |d| d.damping),
        armature: 0.0,
        parent,
        origin,
        mass: 0.0,
        com: Vector3::zeros(),
        inertia: Matrix3::zeros(),
        shapes: Vec::new(),
    })
}
