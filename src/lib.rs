//! arbor: a hierarchical behaviour-tree robot controller.
//!
//! Layers (see `DESIGN.md` in the steering repository): `bt` is the behaviour-tree engine and its
//! YAML format, generic over the context it ticks and ignorant of robots. The robot, sim, control,
//! task, skills and policy layers plug in underneath without changing it.
#![warn(missing_docs)]

pub mod bt;
pub mod control;
pub mod io;
pub mod learn;
pub mod live;
pub mod record;
pub mod robot;
pub mod ros2;
pub mod run;
pub mod sim;
pub mod skills;
pub mod task;
pub mod util;

/// The README's Rust examples, compiled and run as doctests so they cannot drift.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// docs/rust.md's examples, run the same way.
#[cfg(doctest)]
#[doc = include_str!("../docs/rust.md")]
pub struct RustDocDoctests;
