//! One ROS 2 node on a DDS domain, and its typed publishers and subscriptions. A subscription
//! waits for its next message with a timeout (a poll on the DDS reader, no busy loop), so a
//! lockstep loop sleeps until the other side has spoken.

use std::time::{Duration, Instant};

use ros2_client::{
    Context, ContextOptions, MessageTypeName, Name, NodeName, NodeOptions, QosProfile,
    qos::{Durability, History, WhenFull},
};
use rustdds::mio1::{Events, Interest, Poll, Token};

use super::msg::RosMessage;
use super::settings::{Reliability, Ros2Qos, TopicError, split_topic};

/// Why a ROS 2 operation failed.
#[derive(Debug, thiserror::Error)]
pub enum Ros2Error {
    /// The DDS participant or the node could not be made.
    #[error("cannot start the ROS 2 node `{node}` on domain {domain}: {error}")]
    Start {
        /// The node's name.
        node: String,
        /// The domain.
        domain: u16,
        /// Why.
        error: String,
    },
    /// A topic name ROS 2 does not allow.
    #[error("topic `{topic}`: {error}")]
    Topic {
        /// The name.
        topic: String,
        /// Why.
        error: String,
    },
    /// A topic name ROS 2 does not take.
    #[error(transparent)]
    Name(#[from] TopicError),
    /// A publish or take that failed.
    #[error("{what} on `{topic}`: {error}")]
    Io {
        /// Publish or take.
        what: &'static str,
        /// The topic.
        topic: String,
        /// Why.
        error: String,
    },
}

fn profile(q: &Ros2Qos) -> QosProfile {
    let p = QosProfile::publisher_default()
        .durability(Durability::Volatile)
        .history(History::KeepLast {
            depth: q.depth as usize,
        });
    match q.reliability {
        Reliability::Reliable => p.reliability_reliable(WhenFull::DEFAULT),
        Reliability::BestEffort => p.reliability_best_effort(),
    }
}

/// A ROS 2 node.
pub struct Node {
    node: ros2_client::Node,
    /// The DDS participant: dropped, it takes the node's readers and writers with it.
    _context: Context,
    qos: QosProfile,
    domain: u16,
}

impl Node {
    /// Node `name` (in namespace `/`) on `domain`, its topics with QoS `qos`.
    pub fn open(name: &str, domain: u16, qos: &Ros2Qos) -> Result<Node, Ros2Error> {
        let start = |error: String| Ros2Error::Start {
            node: name.to_owned(),
            domain,
            error,
        };
        let context = Context::with_options(ContextOptions::new().domain_id(domain))
            .map_err(|e| start(format!("{e:?}")))?;
        let node_name = NodeName::new("/", name).map_err(|e| start(format!("{e:?}")))?;
        let node = context
            .new_node(node_name, NodeOptions::new().enable_rosout(false))
            .map_err(|e| start(format!("{e:?}")))?;
        Ok(Node {
            node,
            _context: context,
            qos: profile(qos),
            domain,
        })
    }

    /// The node's domain.
    pub fn domain(&self) -> u16 {
        self.domain
    }

    /// How many subscriptions to `topic` (absolute) other participants on the domain have,
    /// as discovery has seen them so far: a publisher's samples before the first is
    /// discovered reach nobody (volatile durability keeps none for a late reader).
    pub fn subscribers(&self, topic: &str) -> usize {
        self.node.subscription_count(topic)
    }

    fn topic<M: RosMessage>(&mut self, topic: &str) -> Result<rustdds::Topic, Ros2Error> {
        let bad = |error: String| Ros2Error::Topic {
            topic: topic.to_owned(),
            error,
        };
        let (ns, base) = split_topic(topic)?;
        let name = Name::new(&ns, &base).map_err(|e| bad(format!("{e:?}")))?;
        let (pkg, ty) = M::TYPE;
        self.node
            .create_topic(&name, MessageTypeName::new(pkg, ty), &self.qos)
            .map_err(|e| bad(format!("{e:?}")))
    }

    /// A publisher of `M` on `topic`.
    pub fn publisher<M: RosMessage>(&mut self, topic: &str) -> Result<Publisher<M>, Ros2Error> {
        let t = self.topic::<M>(topic)?;
        let inner = self
            .node
            .create_publisher::<M>(&t, None)
            .map_err(|e| Ros2Error::Topic {
                topic: topic.to_owned(),
                error: format!("{e:?}"),
            })?;
        Ok(Publisher {
            inner,
            topic: topic.to_owned(),
        })
    }

    /// A subscription to `M` on `topic`.
    pub fn subscription<M: RosMessage>(
        &mut self,
        topic: &str,
    ) -> Result<Subscription<M>, Ros2Error> {
        let t = self.topic::<M>(topic)?;
        let io = |error: String| Ros2Error::Topic {
            topic: topic.to_owned(),
            error,
        };
        let mut inner = self
            .node
            .create_subscription::<M>(&t, None)
            .map_err(|e| io(format!("{e:?}")))?;
        let poll = Poll::new().map_err(|e| io(e.to_string()))?;
        poll.registry()
            .register(&mut inner, Token(0), Interest::READABLE)
            .map_err(|e| io(e.to_string()))?;
        Ok(Subscription {
            inner,
            poll,
            events: Events::with_capacity(4),
            topic: topic.to_owned(),
        })
    }
}

/// A typed publisher.
pub struct Publisher<M: RosMessage> {
    inner: ros2_client::Publisher<M>,
    topic: String,
}

impl<M: RosMessage> Publisher<M> {
    /// Publishes `msg`.
    pub fn publish(&self, msg: M) -> Result<(), Ros2Error> {
        // The error carries the message back; only what went wrong is kept.
        self.inner.publish(msg).map_err(|e| Ros2Error::Io {
            what: "publishing",
            topic: self.topic.clone(),
            error: e.to_string(),
        })
    }

    /// The topic.
    pub fn topic(&self) -> &str {
        &self.topic
    }
}

/// A typed subscription.
pub struct Subscription<M: RosMessage> {
    inner: ros2_client::Subscription<M>,
    poll: Poll,
    events: Events,
    topic: String,
}

impl<M: RosMessage> Subscription<M> {
    /// The next message if one has arrived.
    pub fn take(&mut self) -> Result<Option<M>, Ros2Error> {
        match self.inner.take() {
            Ok(m) => Ok(m.map(|(m, _)| m)),
            Err(e) => Err(Ros2Error::Io {
                what: "taking",
                topic: self.topic.clone(),
                error: format!("{e:?}"),
            }),
        }
    }

    /// The next message, waiting up to `timeout` for it; `None` when none came.
    pub fn wait(&mut self, timeout: Duration) -> Result<Option<M>, Ros2Error> {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(m) = self.take()? {
                return Ok(Some(m));
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Ok(None);
            }
            // Edge-triggered: a wake-up with nothing to take (or a spurious one) loops.
            self.poll
                .poll(&mut self.events, Some(left.min(Duration::from_millis(20))))
                .map_err(|e| Ros2Error::Io {
                    what: "waiting",
                    topic: self.topic.clone(),
                    error: e.to_string(),
                })?;
        }
    }

    /// The topic.
    pub fn topic(&self) -> &str {
        &self.topic
    }
}
