//! The robot model: moving bodies in topological order, one joint each, with the inertia and
//! collision shapes of every fixed link folded into the body it is welded to.

use nalgebra::{Isometry3, Matrix3, Vector3};

/// The motion a joint allows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, radians.
    Revolute,
    /// Translation along the axis, metres.
    Prismatic,
}

/// Joint limits as the URDF gives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lowest position (rad or m).
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
    /// Largest torque or force (N m or N).
    pub effort: f64,
    /// Largest speed (rad/s or m/s).
    pub velocity: f64,
}

/// A collision primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeKind {
    /// Full extents along x, y, z (m).
    Box([f64; 3]),
    /// A capsule along the local z axis.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the cylinder part, m.
        length: f64,
    },
    /// A cylinder along the local z axis.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length, m.
        length: f64,
    },
    /// Radius (m).
    Sphere(f64),
}

/// A collision shape, placed in its body's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// Geometry.
    pub kind: ShapeKind,
    /// Pose in the body frame.
    pub pose: Isometry3<f64>,
    /// The URDF link it came from.
    pub link: String,
}

/// A moving body: a link attached by a revolute or prismatic joint, plus the fixed links welded
/// to it. Its frame is the child link's frame, whose origin lies on the joint axis.
#[derive(Clone, Debug)]
pub struct Body {
    /// The link's name.
    pub name: String,
    /// The joint's name.
    pub joint: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit joint axis in the body frame.
    pub axis: Vector3<f64>,
    /// Limits.
    pub limits: JointLimits,
    /// Viscous damping from `<dynamics damping>`, N m s/rad or N s/m.
    pub damping: f64,
    /// Reflected rotor inertia of the joint's drive, kg m² (MuJoCo's `armature`): added to the
    /// mass matrix's diagonal. URDF carries none, so 0 unless a scene gives it.
    pub armature: f64,
    /// Parent body, or `None` for the base link.
    pub parent: Option<usize>,
    /// Parent body frame (or base frame) → this body frame at zero joint position.
    pub origin: Isometry3<f64>,
    /// Mass, kg, including welded links.
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, body-frame axes, kg m².
    pub inertia: Matrix3<f64>,
    /// Collision shapes in the body frame.
    pub shapes: Vec<Shape>,
}

/// A named frame (every URDF link has one): fixed in a body, or in the base.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Link name.
    pub name: String,
    /// The body it is fixed in; `None` for the base.
    pub body: Option<usize>,
    /// Pose in that body's frame.
    pub offset: Isometry3<f64>,
}

/// A robot: a fixed base link and a tree of moving bodies. Joint `i` moves body `i`; a parent
/// always comes before its children, so joint coordinates are in body order.
#[derive(Clone, Debug)]
pub struct Model {
    /// The robot's name.
    pub name: String,
    /// The root link, fixed to the world at the pose the scene gives.
    pub base: String,
    /// Mass, centre of mass and inertia of the base and its welded links (for the sim).
    pub base_mass: f64,
    /// Centre of mass of the base, base frame.
    pub base_com: Vector3<f64>,
    /// Inertia of the base about its centre of mass.
    pub base_inertia: Matrix3<f64>,
    /// Collision shapes of the base, base frame.
    pub base_shapes: Vec<Shape>,
    /// Moving bodies in topological order.
    pub bodies: Vec<Body>,
    /// Every link's frame.
    pub frames: Vec<Frame>,
}

impl Model {
    /// Number of joints (degrees of freedom).
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// The index of the body moved by joint `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.joint == name)
    }

    /// The frame of link `name`.
    pub fn frame(&self, name: &str) -> Option<&Frame> {
        self.frames.iter().find(|f| f.name == name)
    }

    /// Loads a URDF file (see [`super::load_urdf`]).
    pub fn from_urdf(path: &std::path::Path) -> Result<Model, super::UrdfError> {
        super::load_urdf(path)
    }

    /// True if body `ancestor` is `body` or lies on its path to the base.
    pub fn is_ancestor(&self, ancestor: usize, mut body: usize) -> bool {
        loop {
            if body == ancestor {
                return true;
            }
            match self.bodies[body].parent {
                Some(p) => body = p,
                None => return false,
            }
        }
    }
}

/// Mass, centre of mass and inertia about it, in some frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MassProps {
    pub(crate) mass: f64,
    pub(crate) com: Vector3<f64>,
    pub(crate) inertia: Matrix3<f64>,
}

impl MassProps {
    pub(crate) const ZERO: MassProps = MassProps {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// These properties expressed in a frame where their own frame sits at `pose`.
    pub(crate) fn transformed(&self, pose: &Isometry3<f64>) -> MassProps {
        let r = pose.rotation.to_rotation_matrix();
        MassProps {
            mass: self.mass,
            com: (pose * nalgebra::Point3::from(self.com)).coords,
            inertia: r.matrix() * self.inertia * r.matrix().transpose(),
        }
    }

    /// The sum of two bodies rigidly joined (parallel-axis theorem).
    pub(crate) fn add(&self, o: &MassProps) -> MassProps {
        let mass = self.mass + o.mass;
        if mass <= 0.0 {
            return MassProps::ZERO;
        }
        let com = (self.com * self.mass + o.com * o.mass) / mass;
        let shift =
            |m: f64, d: Vector3<f64>| m * (Matrix3::identity() * d.dot(&d) - d * d.transpose());
        let inertia = self.inertia
            + shift(self.mass, self.com - com)
            + o.inertia
            + shift(o.mass, o.com - com);
        MassProps { mass, com, inertia }
    }
}
