//! What learned leaves need besides the tree: the observation and action registry shared with
//! dataset recording (`scene`), ONNX policies loaded and checked with tract (`onnx`), and the
//! guard every learned action passes before it reaches the controller.

mod onnx;
mod scene;

pub use onnx::{Norm, OnnxPolicy, PolicyError, PolicySession, Stats};
pub use scene::{
    ArmFeature, GuardTrip, HockeyFeature, PolicyScene, dataset_spec, guard, parse_features,
};
