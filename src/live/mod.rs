//! Watching a tree while it runs: servers a viewer attaches to during an episode. [`groot`]
//! speaks BehaviorTree.CPP's Groot2 publisher protocol (ZeroMQ REP: the tree's XML, every node's
//! status, the blackboard). Fed through the tree engine's [`crate::bt::Observer`] and the
//! blackboard; knows nothing of the physics.

pub mod groot;

pub use groot::{GrootObserver, GrootServer};

/// Why a live server could not start.
#[derive(Debug, thiserror::Error)]
pub enum LiveError {
    /// The port could not be bound (in use, or not allowed).
    #[error("--groot: cannot listen on port {port}: {message}")]
    Bind {
        /// The port asked for.
        port: u16,
        /// The system's reason.
        message: String,
    },
    /// The server's thread or runtime could not start.
    #[error("--groot: {0}")]
    Start(String),
}
