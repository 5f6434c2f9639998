//! The Foxglove live stream: the topics of an MCAP recording (`crate::record::TOPICS`) served
//! over the Foxglove WebSocket protocol (the `foxglove` crate's server) while episodes run, so
//! the Foxglove app (Open connection → Foxglove WebSocket, `ws://HOST:PORT`) shows the robot
//! move and the tree's changes as they happen. Messages are stamped with wall-clock time (the
//! episode's start plus its simulated time), which is what a live viewer plays against.

use std::sync::{Arc, Mutex};
use std::time::{SystemTime, UNIX_EPOCH};

use foxglove::{Context, WebSocketServer, WebSocketServerHandle};

use super::LiveError;
use crate::bt::{NodeState, Observer};
use crate::record::Topics;
use crate::task::SceneView;

/// How often the bodies' shapes are sent again, in control steps: a viewer that connects
/// mid-episode draws them within this many steps.
const SHAPES_EVERY: u64 = 20;

struct Stream {
    topics: Option<Topics>,
    /// Wall-clock ns of the episode's simulated time 0.
    base_ns: u64,
    steps: u64,
}

/// A running Foxglove WebSocket server; stops when dropped.
pub struct FoxgloveLive {
    context: Arc<Context>,
    handle: Option<WebSocketServerHandle>,
    stream: Arc<Mutex<Stream>>,
    port: u16,
}

impl std::fmt::Debug for FoxgloveLive {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FoxgloveLive")
            .field("port", &self.port)
            .finish()
    }
}

fn unix_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

impl FoxgloveLive {
    /// Serves on `port` of every interface (0: any free port).
    pub fn start(port: u16, name: &str) -> Result<FoxgloveLive, LiveError> {
        let context = Context::new();
        let handle = WebSocketServer::new()
            .name(name)
            .bind("0.0.0.0", port)
            .context(&context)
            .start_blocking()
            .map_err(|e| LiveError::Bind {
                port,
                message: e.to_string(),
            })?;
        let port = handle.port();
        tracing::info!(port, "Foxglove WebSocket server listening");
        Ok(FoxgloveLive {
            context,
            handle: Some(handle),
            stream: Arc::new(Mutex::new(Stream {
                topics: None,
                base_ns: unix_ns(),
                steps: 0,
            })),
            port,
        })
    }

    /// The port it listens on.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// An episode of `scene` starts now: its shapes are sent, and its simulated time 0 is now.
    pub fn begin(&self, scene: &dyn SceneView) {
        let Ok(mut s) = self.stream.lock() else {
            return;
        };
        if s.topics.is_none() {
            // One set of channels for the whole run: a client keeps its subscriptions.
            match Topics::new(&self.context, scene) {
                Ok(t) => s.topics = Some(t),
                Err(e) => {
                    tracing::warn!("live: {e}");
                    return;
                }
            }
        }
        s.base_ns = unix_ns().saturating_sub(crate::record::nanos(scene.world().time_s()));
        s.steps = 0;
        let ns = s.base_ns;
        if let Some(t) = &s.topics {
            t.log_shapes(ns);
        }
    }

    /// Sends the scene as it is now.
    pub fn step(&self, scene: &dyn SceneView) {
        let Ok(mut s) = self.stream.lock() else {
            return;
        };
        let ns = s.base_ns + crate::record::nanos(scene.world().time_s());
        s.steps += 1;
        let resend = s.steps.is_multiple_of(SHAPES_EVERY);
        if let Some(t) = s.topics.as_mut() {
            if resend {
                t.log_shapes(ns);
            }
            t.log_step(scene, ns);
        }
    }

    /// An observer that sends each status change of the tree on `/tree` as it happens.
    pub fn observer(&self) -> FoxgloveObserver {
        FoxgloveObserver {
            stream: self.stream.clone(),
        }
    }
}

impl Drop for FoxgloveLive {
    fn drop(&mut self) {
        if let Some(h) = self.handle.take() {
            h.stop().detach_all();
        }
    }
}

/// Sends the tree's status changes on `/tree`.
pub struct FoxgloveObserver {
    stream: Arc<Mutex<Stream>>,
}

impl Observer for FoxgloveObserver {
    fn on_change(
        &mut self,
        _tick: u64,
        t_s: f64,
        _node: usize,
        path: &str,
        from: NodeState,
        to: NodeState,
    ) {
        if let Ok(s) = self.stream.lock()
            && let Some(t) = &s.topics
        {
            t.log_change(path, from, to, s.base_ns + crate::record::nanos(t_s));
        }
    }
}
