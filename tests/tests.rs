//! arbor's integration tests, one binary (as ripgrep's `tests/tests.rs`): each file of this
//! folder is a module, so the suite links tract and Rapier once instead of once per file.
//! `cargo test --release <module>::` runs one file's tests, e.g. `cargo test --release stack::`.

mod claim;
mod common;
mod pyenv;

mod agent_env;
mod alloc;
mod btcpp;
mod cli;
mod controller;
mod dataset;
mod docs;
mod export;
mod fake_robot;
mod fuzz_regressions;
mod goals;
mod hockey;
mod html;
mod iiwa_hockey;
mod loader_errors;
mod nodes;
mod observed;
mod outside;
mod outside_table;
mod policy;
mod props;
mod python;
mod record;
mod refusals;
mod reliability;
mod robosuite;
mod robot_dynamics;
mod robustness;
mod ros2;
mod scene_values;
mod sim_robot;
mod stack;
mod tracing_events;
mod trees;
mod urdf_errors;
