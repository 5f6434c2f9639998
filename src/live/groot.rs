//! Groot2's live monitoring, as BehaviorTree.CPP's `Groot2Publisher` serves it (its
//! `groot2_protocol.h`): a ZeroMQ REP socket; each request is a 6-byte header (protocol 2, a
//! request type byte, a 32-bit request id, native byte order as the header's `memcpy` writes)
//! and an optional second part; each reply is the request's header echoed with the tree's
//! 16-byte id, then the body:
//!
//! - `T` (full tree): the tree as BT.CPP XML, every node with `_uid` (pre-order index + 1) and
//!   `_fullpath`, as in arbor's `.btlog`;
//! - `S` (status): 3 bytes a node, u16 uid and u8 status (0 idle, 1 running, 2 success,
//!   3 failure; a node back to idle is 10 + the status it left, as BT.CPP writes it);
//! - `B` (blackboard, part 2 a `;`-separated list of blackboard names): MessagePack of
//!   `{name: {key: value}}`; arbor's one blackboard answers for every name asked;
//! - anything else: the two-part reply `error`, `not_supported` (arbor has no hooks or
//!   breakpoints).

use std::net::TcpListener;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use zeromq::{RepSocket, Socket, SocketRecv, SocketSend, ZmqMessage};

use super::LiveError;
use crate::bt::{Blackboard, NodeState, Observer};

/// Groot2's protocol version, the first byte of every header.
pub const PROTOCOL: u8 = 2;

/// What the server answers from: written by the episode's thread, read by the server's.
#[derive(Debug)]
struct Shared {
    xml: String,
    /// 3 bytes a node in pre-order: uid (u16, native order) and status.
    status: Vec<u8>,
    /// `{key: value}` of the blackboard as of the last tick.
    blackboard: serde_json::Value,
}

/// A running Groot2 publisher for one tree; stops when dropped.
#[derive(Debug)]
pub struct GrootServer {
    shared: Arc<Mutex<Shared>>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
    port: u16,
}

fn status_buffer(nodes: usize) -> Vec<u8> {
    let mut b = Vec::with_capacity(3 * nodes);
    for i in 0..nodes {
        b.extend_from_slice(&((i + 1) as u16).to_ne_bytes());
        b.push(0);
    }
    b
}

/// The tree's id in every reply header: fixed per server, a version-4 UUID's layout as
/// BT.CPP's `CreateRandomUUID` makes it.
fn tree_id(port: u16, xml: &str) -> [u8; 16] {
    let h = crate::util::hash_f64s(xml.bytes().map(f64::from).chain([f64::from(port)]));
    let mut id = [0u8; 16];
    id[..8].copy_from_slice(&h.to_le_bytes());
    id[8..].copy_from_slice(&h.rotate_left(29).to_le_bytes());
    id[6] = (id[6] & 0x4F) | 0x40;
    id[8] = (id[8] & 0xBF) | 0x80;
    id
}

impl GrootServer {
    /// Binds `port` on every interface (as BT.CPP's `tcp://*:port`; 0 picks a free one) and
    /// serves the tree `xml` of `nodes` nodes, all idle until the observer reports.
    pub fn start(port: u16, xml: String, nodes: usize) -> Result<GrootServer, LiveError> {
        let bind_err = |e: std::io::Error| LiveError::Bind {
            port,
            message: e.to_string(),
        };
        let listener = TcpListener::bind(("0.0.0.0", port)).map_err(bind_err)?;
        let port = listener.local_addr().map_err(bind_err)?.port();
        let id = tree_id(port, &xml);
        let shared = Arc::new(Mutex::new(Shared {
            xml,
            status: status_buffer(nodes),
            blackboard: serde_json::json!({}),
        }));
        let stop = Arc::new(AtomicBool::new(false));
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(|e| LiveError::Start(e.to_string()))?;
        let (sh, st) = (shared.clone(), stop.clone());
        let (ready_tx, ready_rx) = std::sync::mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("arbor-groot".into())
            .spawn(move || runtime.block_on(serve(listener, sh, st, id, ready_tx)))
            .map_err(|e| LiveError::Start(e.to_string()))?;
        match ready_rx.recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                return Err(LiveError::Bind {
                    port,
                    message: e.to_string(),
                });
            }
            Err(_) => return Err(LiveError::Start("the server thread ended".into())),
        }
        tracing::info!(port, "Groot2 publisher listening");
        Ok(GrootServer {
            shared,
            stop,
            thread: Some(thread),
            port,
        })
    }

    /// The port it listens on.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// An observer that writes the tree's status changes into the server; every node starts
    /// idle again (a new episode).
    pub fn observer(&self) -> GrootObserver {
        if let Ok(mut s) = self.shared.lock() {
            let n = s.status.len() / 3;
            s.status = status_buffer(n);
        }
        GrootObserver {
            shared: self.shared.clone(),
        }
    }

    /// Publishes the blackboard as it is now.
    pub fn publish_blackboard(&self, bb: &Blackboard) {
        let mut map = serde_json::Map::new();
        for (k, v) in bb.entries() {
            let value = match v {
                Some(v) => value_json(v),
                None => serde_json::Value::Null,
            };
            map.insert(k.to_string(), value);
        }
        if let Ok(mut s) = self.shared.lock() {
            s.blackboard = serde_json::Value::Object(map);
        }
    }
}

fn value_json(v: &crate::bt::Value) -> serde_json::Value {
    use crate::bt::Value;
    match v {
        Value::Bool(b) => (*b).into(),
        Value::Int(i) => (*i).into(),
        Value::Float(f) => (*f).into(),
        Value::Str(s) => s.as_str().into(),
        Value::Vec3(x) => x.iter().copied().collect(),
        Value::List(x) => x.iter().copied().collect(),
    }
}

impl Drop for GrootServer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Writes each status change into the server's status buffer.
#[derive(Debug)]
pub struct GrootObserver {
    shared: Arc<Mutex<Shared>>,
}

impl Observer for GrootObserver {
    fn on_change(
        &mut self,
        _tick: u64,
        _t_s: f64,
        node: usize,
        _path: &str,
        from: NodeState,
        to: NodeState,
    ) {
        let code = match to {
            NodeState::Idle => 10 + from as u8,
            s => s as u8,
        };
        if let Ok(mut s) = self.shared.lock()
            && let Some(b) = s.status.get_mut(3 * node + 2)
        {
            *b = code;
        }
    }
}

/// One request answered: the reply's parts.
fn answer(shared: &Mutex<Shared>, id: &[u8; 16], msg: &ZmqMessage) -> Vec<Vec<u8>> {
    let error = |why: &str| vec![b"error".to_vec(), why.as_bytes().to_vec()];
    let Some(head) = msg.get(0).filter(|h| h.len() == 6) else {
        return error("wrong request header");
    };
    let mut reply_head = head.to_vec();
    reply_head[0] = PROTOCOL;
    reply_head.extend_from_slice(id);
    let Ok(s) = shared.lock() else {
        return error("server state poisoned");
    };
    let body = match head[1] {
        b'T' => s.xml.as_bytes().to_vec(),
        b'S' => s.status.clone(),
        b'B' => {
            let Some(names) = msg.get(1) else {
                return error("must be 2 parts message");
            };
            let names = String::from_utf8_lossy(names);
            let dump: serde_json::Map<String, serde_json::Value> = names
                .split(';')
                .filter(|n| !n.is_empty())
                .map(|n| (n.to_string(), s.blackboard.clone()))
                .collect();
            match rmp_serde::to_vec(&serde_json::Value::Object(dump)) {
                Ok(b) => b,
                Err(e) => return error(&e.to_string()),
            }
        }
        _ => return error("not_supported"),
    };
    vec![reply_head, body]
}

async fn serve(
    listener: TcpListener,
    shared: Arc<Mutex<Shared>>,
    stop: Arc<AtomicBool>,
    id: [u8; 16],
    ready: std::sync::mpsc::Sender<std::io::Result<()>>,
) {
    let mut socket = RepSocket::new();
    if let Err(e) = socket.bind_listener(listener).await {
        let _ = ready.send(Err(std::io::Error::other(e.to_string())));
        return;
    }
    let _ = ready.send(Ok(()));
    while !stop.load(Ordering::Relaxed) {
        // Wake every 100 ms to notice the stop, as BT.CPP's receive timeout does.
        let msg = match tokio::time::timeout(Duration::from_millis(100), socket.recv()).await {
            Ok(Ok(m)) => m,
            Ok(Err(e)) => {
                tracing::debug!("groot: {e}");
                continue;
            }
            Err(_) => continue,
        };
        let mut parts = answer(&shared, &id, &msg).into_iter();
        let mut reply = ZmqMessage::from(parts.next().unwrap_or_default());
        for p in parts {
            reply.push_back(p.into());
        }
        if let Err(e) = socket.send(reply).await {
            tracing::debug!("groot: reply: {e}");
        }
    }
}
