//! Watching a tree while it runs: servers a viewer attaches to during an episode. [`groot`]
//! speaks BehaviorTree.CPP's Groot2 publisher protocol (ZeroMQ REP: the tree's XML, every node's
//! status, the blackboard); [`foxglove`] streams the recording's topics over the Foxglove
//! WebSocket protocol. Fed through the tree engine's [`crate::bt::Observer`], the blackboard and
//! the scene's read-only view.

pub mod foxglove;
pub mod groot;

pub use foxglove::{FoxgloveLive, FoxgloveObserver};
pub use groot::{GrootObserver, GrootServer};

/// Why a live server could not start.
#[derive(Debug, thiserror::Error)]
pub enum LiveError {
    /// The port could not be bound (in use, or not allowed).
    #[error("cannot listen on port {port}: {message}")]
    Bind {
        /// The port asked for.
        port: u16,
        /// The system's reason.
        message: String,
    },
    /// The server's thread or runtime could not start.
    #[error("live server: {0}")]
    Start(String),
}
