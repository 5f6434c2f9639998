//! What a node kind declares: its class (BehaviorTree.CPP's), its ports with their types and
//! defaults, how many children it takes, and how a leaf of it is built from resolved ports.
//! The built-in nodes and the registry both read these; neither is needed to write one.

use std::sync::Arc;

use super::blackboard::{Input, Output, Source};
use super::leaf::Leaf;
use super::value::{PortType, Value, ValueType};

/// What role a node kind plays, as BehaviorTree.CPP classifies them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeClass {
    /// Has children and decides which to tick.
    Control,
    /// Has exactly one child and changes its result.
    Decorator,
    /// A leaf that acts, possibly over many ticks.
    Action,
    /// A leaf that checks and returns at once.
    Condition,
    /// A call of a named subtree.
    SubTree,
}

impl NodeClass {
    /// The BehaviorTree.CPP model element name.
    pub fn btcpp_name(self) -> &'static str {
        match self {
            NodeClass::Control => "Control",
            NodeClass::Decorator => "Decorator",
            NodeClass::Action => "Action",
            NodeClass::Condition => "Condition",
            NodeClass::SubTree => "SubTree",
        }
    }

    /// Lower-case name for listings.
    pub fn as_str(self) -> &'static str {
        match self {
            NodeClass::Control => "control",
            NodeClass::Decorator => "decorator",
            NodeClass::Action => "action",
            NodeClass::Condition => "condition",
            NodeClass::SubTree => "subtree",
        }
    }
}

/// Whether a port is read or written by its node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Read: a literal or a `{key}` reference.
    In,
    /// Written: always a `{key}` reference.
    Out,
}

/// One declared parameter of a node kind.
#[derive(Clone, Debug, PartialEq)]
pub struct PortSpec {
    /// Name as written in the tree file.
    pub name: String,
    /// Type of the value.
    pub ty: ValueType,
    /// Read or written.
    pub direction: Direction,
    /// Value used when the tree file omits the port; `None` makes an input port required.
    pub default: Option<Value>,
    /// One line for manifests and editors.
    pub description: String,
    /// Control-node parameters are structural and take literals only.
    pub literal_only: bool,
    /// What of the world the port's string names, if anything: the world checks each name a
    /// tree gives at load, so a misspelt object is refused there rather than failing at run.
    pub names: Option<Names>,
}

/// A thing of the world a string port names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Names {
    /// Something a leaf can see: a movable object or a fixture.
    Object,
    /// A region of the scene.
    Region,
}

impl PortSpec {
    /// True if the tree file must give this port.
    pub fn required(&self) -> bool {
        self.direction == Direction::Out || self.default.is_none()
    }
}

/// How many children a node kind takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arity {
    /// A leaf.
    None,
    /// A decorator.
    One,
    /// At least this many.
    AtLeast(usize),
    /// Between the two, inclusive.
    Between(usize, usize),
}

impl Arity {
    /// Whether `n` children fit.
    pub fn allows(self, n: usize) -> bool {
        match self {
            Arity::None => n == 0,
            Arity::One => n == 1,
            Arity::AtLeast(k) => n >= k,
            Arity::Between(a, b) => (a..=b).contains(&n),
        }
    }

    /// Human wording, e.g. "2 or 3 children".
    pub fn describe(self) -> String {
        match self {
            Arity::None => "no children".into(),
            Arity::One => "exactly 1 child".into(),
            Arity::AtLeast(1) => "at least 1 child".into(),
            Arity::AtLeast(k) => format!("at least {k} children"),
            Arity::Between(a, b) if b == a + 1 => format!("{a} or {b} children"),
            Arity::Between(a, b) => format!("{a} to {b} children"),
        }
    }
}

/// The declaration of one node kind.
#[derive(Clone, Debug)]
pub struct KindSpec {
    /// Name as written in tree files (`snake_case`).
    pub name: String,
    /// Role.
    pub class: NodeClass,
    /// One line for manifests.
    pub description: String,
    /// Declared parameters.
    pub ports: Vec<PortSpec>,
    /// Children it takes.
    pub arity: Arity,
    /// Node ID in BehaviorTree.CPP XML (`Sequence`, or the CamelCase of a leaf name).
    pub btcpp_id: String,
    /// A learned leaf, and which: it acts on observation features, so a run says it is
    /// learned and records those features.
    pub learned: Option<Learned>,
}

/// How a learned leaf acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Learned {
    /// From its own model (`policy`).
    Model,
    /// From an agent outside the tree attached to it (`agent`), or its model when none is.
    Slot,
}

impl KindSpec {
    fn new(name: &str, class: NodeClass, description: &str, arity: Arity) -> KindSpec {
        KindSpec {
            name: name.to_owned(),
            class,
            description: description.to_owned(),
            ports: Vec::new(),
            arity,
            btcpp_id: camel_case(name),
            learned: None,
        }
    }

    /// Marks the kind as a learned leaf that acts as `how` says.
    #[must_use]
    pub fn learned(mut self, how: Learned) -> Self {
        self.learned = Some(how);
        self
    }

    /// Starts the declaration of an action leaf.
    pub fn action(name: &str, description: &str) -> KindSpec {
        KindSpec::new(name, NodeClass::Action, description, Arity::None)
    }

    /// Starts the declaration of a condition leaf.
    pub fn condition(name: &str, description: &str) -> KindSpec {
        KindSpec::new(name, NodeClass::Condition, description, Arity::None)
    }

    pub(crate) fn control(name: &str, btcpp: &str, description: &str, arity: Arity) -> KindSpec {
        let mut k = KindSpec::new(name, NodeClass::Control, description, arity);
        k.btcpp_id = btcpp.to_owned();
        k
    }

    /// Starts the declaration of a control kind that runs the child its chooser picks
    /// ([`crate::bt::Registry::register_chooser`]), at least two children, with the engine's
    /// `rechoose` port (`end`: ask when the chosen child finishes; `tick`: ask every tick).
    pub fn chooser(name: &str, btcpp: &str, description: &str) -> KindSpec {
        KindSpec::control(name, btcpp, description, Arity::AtLeast(2)).input_or::<String>(
            "rechoose",
            "end".to_owned(),
            "when the chooser is asked: `end` (when the chosen child finishes) or `tick` (every tick, halting the child it leaves)",
        )
    }

    pub(crate) fn decorator(name: &str, btcpp: &str, description: &str) -> KindSpec {
        let mut k = KindSpec::new(name, NodeClass::Decorator, description, Arity::One);
        k.btcpp_id = btcpp.to_owned();
        k
    }

    fn port(
        mut self,
        name: &str,
        ty: ValueType,
        dir: Direction,
        default: Option<Value>,
        description: &str,
    ) -> Self {
        self.ports.push(PortSpec {
            name: name.to_owned(),
            ty,
            direction: dir,
            default,
            description: description.to_owned(),
            literal_only: matches!(self.class, NodeClass::Control | NodeClass::Decorator),
            names: None,
        });
        self
    }

    /// Marks the port declared last as naming a thing of the world (an empty string, a
    /// default's "none", names nothing).
    #[must_use]
    pub fn naming(mut self, what: Names) -> Self {
        if let Some(p) = self.ports.last_mut() {
            p.names = Some(what);
        }
        self
    }

    /// Declares a required input port of type `T`.
    #[must_use]
    pub fn input<T: PortType>(self, name: &str, description: &str) -> Self {
        self.port(name, T::TYPE, Direction::In, None, description)
    }

    /// Declares an input port of type `T` with a default.
    #[must_use]
    pub fn input_or<T: PortType>(self, name: &str, default: T, description: &str) -> Self {
        self.port(
            name,
            T::TYPE,
            Direction::In,
            Some(default.into_value()),
            description,
        )
    }

    /// Declares an output port of type `T`.
    #[must_use]
    pub fn output<T: PortType>(self, name: &str, description: &str) -> Self {
        self.port(name, T::TYPE, Direction::Out, None, description)
    }

    /// The declared port with this name.
    pub fn find_port(&self, name: &str) -> Option<&PortSpec> {
        self.ports.iter().find(|p| p.name == name)
    }
}

/// `move_to` → `MoveTo`.
pub(crate) fn camel_case(s: &str) -> String {
    s.split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_uppercase().chain(c).collect::<String>())
                .unwrap_or_default()
        })
        .collect()
}

/// The resolved parameters a leaf constructor receives: every declared port is present (the
/// loader filled in defaults and checked types).
#[derive(Debug)]
pub struct LeafArgs<'a> {
    pub(crate) path: &'a str,
    pub(crate) file: &'a std::path::Path,
    pub(crate) ports: &'a [(String, Source)],
    pub(crate) children: usize,
}

impl LeafArgs<'_> {
    /// How many children the node has (a leaf none; a `choose` node the choices it has).
    pub fn children(&self) -> usize {
        self.children
    }

    /// The node path of the leaf being built, for messages.
    pub fn path(&self) -> &str {
        self.path
    }

    /// The tree file the leaf is written in; paths in its ports resolve against its folder.
    pub fn file(&self) -> &std::path::Path {
        self.file
    }

    fn source(&self, name: &str) -> Result<&Source, LeafError> {
        self.ports
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, s)| s)
            .ok_or_else(|| LeafError::Undeclared(name.to_owned()))
    }

    /// The input port `name`.
    pub fn input<T: PortType>(&self, name: &str) -> Result<Input<T>, LeafError> {
        Ok(Input::new(self.source(name)?.clone()))
    }

    /// The literal value of input port `name`, or `None` if it is a blackboard reference.
    pub fn literal(&self, name: &str) -> Result<Option<&Value>, LeafError> {
        Ok(match self.source(name)? {
            Source::Literal(v) => Some(v),
            Source::Slot(_) => None,
        })
    }

    /// The output port `name`.
    pub fn output<T: PortType>(&self, name: &str) -> Result<Output<T>, LeafError> {
        match self.source(name)? {
            Source::Slot(s) => Ok(Output::new(*s)),
            Source::Literal(_) => Err(LeafError::NotAReference(name.to_owned())),
        }
    }

    /// The string written for input port `name` in the tree file; `None` if it is not given.
    /// A port read when the tree loads (a model's path) cannot be a blackboard reference.
    pub fn literal_str(&self, name: &str) -> Result<Option<String>, LeafError> {
        match self.literal(name)? {
            Some(Value::Str(s)) => Ok(Some(s.clone())),
            Some(other) => Err(LeafError::NotAString {
                port: name.to_owned(),
                found: other.to_string(),
            }),
            None => Err(LeafError::NotLiteral(name.to_owned())),
        }
    }
}

/// Why a leaf could not be built from its ports; reported as a load error at the leaf.
#[derive(Debug, thiserror::Error)]
pub enum LeafError {
    /// The leaf's code asked for a port its kind does not declare (a bug in the leaf).
    #[error("leaf asked for port `{0}`, which its declaration lacks")]
    Undeclared(String),
    /// An output port written as a literal.
    #[error("output port `{0}` is not a blackboard reference")]
    NotAReference(String),
    /// A port read at load written as a blackboard reference.
    #[error(
        "`{0}` must be written in the tree file (it is read when the tree loads), not a blackboard reference"
    )]
    NotLiteral(String),
    /// A string port given another type of value.
    #[error("`{port}` must be a string, not {found}")]
    NotAString {
        /// The port.
        port: String,
        /// The value given.
        found: String,
    },
    /// A node kind the registry does not have.
    #[error("node kind `{0}` is not registered with this world")]
    Unregistered(String),
    /// A port's value the leaf cannot use.
    #[error("`{port}`: {source}")]
    Port {
        /// The port.
        port: String,
        /// Why.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// Two ports that contradict each other.
    #[error("{0}")]
    Conflict(String),
    /// A port value the leaf refuses, its error naming the port.
    #[error(transparent)]
    Invalid(Box<dyn std::error::Error + Send + Sync>),
    /// The leaf's model could not be loaded or started.
    #[error(transparent)]
    Model(Box<dyn std::error::Error + Send + Sync>),
}

impl LeafError {
    /// Port `port`'s value refused, for `reason` (a message or an error).
    pub fn port(port: &str, reason: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> Self {
        LeafError::Port {
            port: port.to_owned(),
            source: reason.into(),
        }
    }
}

/// Builds a leaf from its resolved parameters; an `Err` is reported as a load error at the
/// leaf's location.
pub type LeafBuilder<C> =
    Arc<dyn Fn(&LeafArgs<'_>) -> Result<Box<dyn Leaf<C>>, LeafError> + Send + Sync>;

/// Builds a `choose` node's chooser from its resolved ports (the node's own, as a leaf's).
pub type ChooserBuilder<C> =
    Arc<dyn Fn(&LeafArgs<'_>) -> Result<Box<dyn super::leaf::Chooser<C>>, LeafError> + Send + Sync>;
