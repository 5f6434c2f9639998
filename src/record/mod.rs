//! Episode recordings for viewers, on the simulated clock: one MCAP file per episode that
//! Foxglove and Lichtblick open (frame transforms of every body, the scene's primitive shapes,
//! joint states, the controller's target against the tool, and the tree's status changes as a
//! log), and the hashes the tick log carries for replay. Reads a scene only through
//! [`crate::task::SceneView`].

mod mcap;
mod ticklog;

pub use mcap::{McapRecorder, RecordError, TOPICS};
pub use ticklog::{
    Divergence, TICK_LOG_VERSION, TickEntry, TickHashes, TickLog, TickLogError, TickLogHeader,
    first_divergence, parse as parse_tick_log, to_jsonl as tick_log_jsonl,
};

/// FNV-1a over the bit patterns of `values`: a stable hash (same build, same input, same
/// value) of a vector of floats, for comparing runs tick by tick.
pub fn hash_f64s(values: impl IntoIterator<Item = f64>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        for b in v.to_bits().to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}
