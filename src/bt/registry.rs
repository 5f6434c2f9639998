//! The registry of node kinds: the built-in control nodes and decorators, and the leaves a world
//! registers, each with its declared ports. The loader checks every node of a tree file against
//! it, and `run-tree nodes` prints it as a manifest.

use std::collections::BTreeMap;

pub(crate) use super::kind::camel_case;
pub use super::kind::{
    Arity, ChooserBuilder, Direction, KindSpec, LeafArgs, LeafBuilder, LeafError, Learned, Names,
    NodeClass, PortSpec,
};
use super::nodes::builtin_leaves;

/// Every node kind a tree may use, for contexts of type `C`.
pub struct Registry<C> {
    kinds: BTreeMap<String, KindSpec>,
    builders: BTreeMap<String, LeafBuilder<C>>,
    /// Control kinds whose choice of child comes from outside the engine (`choose`).
    choosers: BTreeMap<String, ChooserBuilder<C>>,
}

impl<C> Clone for Registry<C> {
    fn clone(&self) -> Self {
        Registry {
            kinds: self.kinds.clone(),
            builders: self.builders.clone(),
            choosers: self.choosers.clone(),
        }
    }
}

impl<C: super::Context + 'static> Default for Registry<C> {
    fn default() -> Self {
        Self::new()
    }
}

/// A leaf could not be registered.
#[derive(Debug, thiserror::Error)]
pub enum RegistryError {
    /// The name is taken by a built-in or an earlier registration.
    #[error("node kind `{0}` is already registered")]
    Duplicate(String),
    /// No leaf kind of that name is registered.
    #[error("no leaf kind `{0}` is registered")]
    Unknown(String),
    /// A chooser kind must be a control kind (it has children to choose among).
    #[error("node kind `{0}` has a chooser, so it must be declared a control kind")]
    NotControl(String),
    /// The name is not `snake_case` ASCII.
    #[error("node kind `{0}` is not a snake_case name")]
    BadName(String),
}

impl<C: super::Context + 'static> Registry<C> {
    /// A registry with the built-in control nodes, decorators and generic leaves
    /// (`always_success`, `always_failure`, `wait`).
    pub fn new() -> Registry<C> {
        let mut r = Registry {
            kinds: BTreeMap::new(),
            builders: BTreeMap::new(),
            choosers: BTreeMap::new(),
        };
        for k in super::nodes::builtin_kinds() {
            r.kinds.insert(k.name.clone(), k);
        }
        for (spec, build) in builtin_leaves::<C>() {
            r.register(spec, build)
                .expect("built-in leaves have distinct names");
        }
        r
    }
}

impl<C> Registry<C> {
    /// Registers a leaf kind with its constructor.
    pub fn register(&mut self, spec: KindSpec, build: LeafBuilder<C>) -> Result<(), RegistryError> {
        self.check_new(&spec)?;
        self.builders.insert(spec.name.clone(), build);
        self.kinds.insert(spec.name.clone(), spec);
        Ok(())
    }

    /// Registers a control kind that runs the child its chooser picks (`choose`), with the
    /// chooser's constructor. `spec` must be a control kind.
    pub fn register_chooser(
        &mut self,
        spec: KindSpec,
        build: ChooserBuilder<C>,
    ) -> Result<(), RegistryError> {
        if spec.class != NodeClass::Control {
            return Err(RegistryError::NotControl(spec.name));
        }
        self.check_new(&spec)?;
        self.choosers.insert(spec.name.clone(), build);
        self.kinds.insert(spec.name.clone(), spec);
        Ok(())
    }

    /// Gives a registered chooser kind another chooser (an embedding attaching its agent).
    pub fn rebind_chooser(
        &mut self,
        name: &str,
        build: ChooserBuilder<C>,
    ) -> Result<(), RegistryError> {
        match self.choosers.get_mut(name) {
            Some(b) => {
                *b = build;
                Ok(())
            }
            None => Err(RegistryError::Unknown(name.to_owned())),
        }
    }

    fn check_new(&self, spec: &KindSpec) -> Result<(), RegistryError> {
        let ok = !spec.name.is_empty()
            && spec.name.starts_with(|c: char| c.is_ascii_lowercase())
            && spec
                .name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !ok {
            return Err(RegistryError::BadName(spec.name.clone()));
        }
        if self.kinds.contains_key(&spec.name) || spec.name == "subtree" {
            return Err(RegistryError::Duplicate(spec.name.clone()));
        }
        Ok(())
    }

    /// Gives a registered kind another constructor, its declaration unchanged (an embedding
    /// attaching what a leaf talks to, e.g. the agent of `agent` leaves).
    pub fn rebind(&mut self, name: &str, build: LeafBuilder<C>) -> Result<(), RegistryError> {
        match self.builders.get_mut(name) {
            Some(b) => {
                *b = build;
                Ok(())
            }
            None => Err(RegistryError::Unknown(name.to_owned())),
        }
    }

    /// The declaration of a kind.
    pub fn kind(&self, name: &str) -> Option<&KindSpec> {
        self.kinds.get(name)
    }

    /// Every kind, sorted by name.
    pub fn kinds(&self) -> impl Iterator<Item = &KindSpec> {
        self.kinds.values()
    }

    pub(crate) fn builder(&self, name: &str) -> Option<&LeafBuilder<C>> {
        self.builders.get(name)
    }

    pub(crate) fn chooser(&self, name: &str) -> Option<&ChooserBuilder<C>> {
        self.choosers.get(name)
    }

    /// The registered name closest to `name`, if one is close enough to be a likely typo.
    pub fn suggest(&self, name: &str) -> Option<&str> {
        suggest(
            name,
            self.kinds.keys().map(String::as_str).chain(["subtree"]),
        )
    }
}

pub use crate::util::suggest;
