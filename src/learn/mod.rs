//! What learned leaves need besides the tree: the observation and action registry shared with
//! dataset recording (`scene`), ONNX policies loaded and checked with tract (`onnx`), and the
//! guard every learned action passes before it reaches the controller; the rewards a leaf is
//! trained on in its tree (`reward`).

mod onnx;
mod reward;
mod scene;

pub use onnx::{Norm, OnnxPolicy, PolicyError, PolicySession, Stats};
pub use reward::{HIT_PENALTY, LIFT_M, Reward, RewardError, RewardScene, STACK_C, shaped};
pub use scene::{
    FeatureError, GuardTrip, PolicyScene, dataset_spec, guard, indexed, list_items, observe_all,
    parse_action, parse_features, recorded_features, xyz,
};
