//! The behaviour-tree engine and its YAML format. Generic over the context it ticks (anything
//! with a clock), it knows nothing of robots: worlds plug in by registering leaf kinds.
//!
//! A tree file goes YAML → [`TreeDoc`] (parsed, checked against the [`Registry`]) → [`Plan`]
//! (subtrees expanded, blackboard keys resolved to slots) → [`Tree`] (one per episode), which
//! is ticked once per control period.

mod blackboard;
mod build;
mod context;
pub mod doc;
mod error;
mod expand;
pub mod export;
mod kind;
mod leaf;
mod log;
mod names;
mod nodes;
mod plan;
mod registry;
mod status;
mod tree;
mod value;
pub mod yaml;

pub use blackboard::{Blackboard, Input, Output, PortError, SlotId};
pub use context::{Context, ManualClock};
pub use doc::{ParamValue, TreeDoc};
pub use error::{LoadError, LoadErrors, Location};
pub use leaf::{Chooser, Leaf, LeafContext};
pub use log::{Observer, OutcomeCounter, TickRecorder, Transition, btcpp_order};
pub use names::NameUse;
pub use plan::{Plan, PlanNode, PlanParam, SlotInfo};
pub use registry::{
    Arity, ChooserBuilder, Direction, KindSpec, LeafArgs, LeafBuilder, LeafError, Learned, Names,
    NodeClass, PortSpec, Registry, RegistryError, suggest,
};
pub use status::{NodeState, Status};
pub use tree::Tree;
pub use value::{PortType, Value, ValueType};
pub use yaml::{Limits, Loader};
