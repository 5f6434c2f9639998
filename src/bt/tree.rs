//! A built tree: the node arena, its blackboard, and the engine that ticks and halts it.
//!
//! Nodes are stored in pre-order, so a node's descendants follow it in the arena. Ticking a
//! node splits the arena after it, which gives the node's rule its own memory and its children
//! at once without reference counting or interior mutability.

use super::Context;
use super::blackboard::Blackboard;
use super::leaf::{Chooser, Leaf, LeafContext};
use super::log::{Observer, TickRecorder};
use super::nodes::{Choose, Control, Kids};
use super::status::{NodeState, Status};

pub(crate) enum Body<C> {
    Control(Control),
    Leaf(Box<dyn Leaf<C>>),
    /// A control node whose choice of child comes from its chooser (`choose`).
    Choose(Choose, Box<dyn Chooser<C>>),
}

pub(crate) struct Node<C> {
    pub(crate) body: Body<C>,
    /// Index of the first child in `Tree::children`, which holds each child's offset from the
    /// node's successor in the arena.
    pub(crate) first: u32,
    pub(crate) count: u32,
    pub(crate) state: NodeState,
    /// An action leaf: once finished, ticking it again (without a reset in between) returns
    /// its result without running it, as BT.CPP's `StatefulActionNode` does; a condition is
    /// evaluated at every tick.
    pub(crate) keeps_result: bool,
}

/// A behaviour tree ready to tick with a context of type `C`. Build one with
/// [`crate::bt::Loader`] from a tree file.
pub struct Tree<C> {
    pub(crate) nodes: Vec<Node<C>>,
    pub(crate) children: Vec<u32>,
    pub(crate) paths: Vec<String>,
    pub(crate) bb: Blackboard,
    pub(crate) observer: Option<Box<dyn Observer>>,
    pub(crate) ticks: u64,
    /// Arena indices of the `timeout` nodes, whose expiry is handled before each tick.
    pub(crate) timeouts: Vec<u32>,
}

struct Shared<'a, C> {
    ctx: &'a mut C,
    bb: &'a mut Blackboard,
    children: &'a [u32],
    paths: &'a [String],
    observer: Option<&'a mut (dyn Observer + 'static)>,
    trace: bool,
    /// `trace` or an observer: whether a status change needs reporting at all.
    report: bool,
    tick: u64,
    now_s: f64,
}

impl<C> Shared<'_, C> {
    #[inline(always)]
    fn set_state(&mut self, node: &mut NodeState, id: usize, to: NodeState) {
        let from = *node;
        if from == to {
            return;
        }
        *node = to;
        if self.report {
            self.emit(id, from, to);
        }
    }

    #[inline(never)]
    fn emit(&mut self, id: usize, from: NodeState, to: NodeState) {
        if self.trace {
            tracing::trace!(target: "arbor::bt", node = %self.paths[id], from = from.as_str(), to = to.as_str(), tick = self.tick, t_s = self.now_s, "status");
        }
        if let Some(o) = self.observer.as_deref_mut() {
            o.on_change(self.tick, self.now_s, id, &self.paths[id], from, to);
        }
    }
}

/// The children of one node during its tick: `rest` is the arena after the node (arena index
/// `base` onwards) and `kids` the children's offsets into it.
struct KidsAt<'s, 'a, C> {
    rest: &'s mut [Node<C>],
    base: usize,
    kids: &'a [u32],
    sh: &'s mut Shared<'a, C>,
}

impl<'s, 'a, C> KidsAt<'s, 'a, C> {
    #[inline]
    fn new(
        first: u32,
        count: u32,
        rest: &'s mut [Node<C>],
        id: usize,
        sh: &'s mut Shared<'a, C>,
    ) -> Self {
        let children: &'a [u32] = sh.children;
        let kids = &children[first as usize..(first + count) as usize];
        KidsAt {
            rest,
            base: id + 1,
            kids,
            sh,
        }
    }
}

impl<C> Kids for KidsAt<'_, '_, C> {
    #[inline]
    fn len(&self) -> usize {
        self.kids.len()
    }
    #[inline]
    fn tick(&mut self, k: usize) -> Status {
        let off = self.kids[k] as usize;
        tick_at(&mut self.rest[off..], self.base + off, self.sh)
    }
    #[inline]
    fn state(&self, k: usize) -> NodeState {
        self.rest[self.kids[k] as usize].state
    }
    #[inline]
    fn halt(&mut self, k: usize) {
        let off = self.kids[k] as usize;
        stop(&mut self.rest[off..], self.base + off, self.sh)
    }
    #[inline]
    fn now_s(&self) -> f64 {
        self.sh.now_s
    }
}

/// Ticks `nodes[0]`, whose arena index is `id`; its descendants follow it in `nodes`.
#[inline]
fn tick_at<C>(nodes: &mut [Node<C>], id: usize, sh: &mut Shared<'_, C>) -> Status {
    let (me, rest) = nodes.split_first_mut().expect("arena index in range");
    let status = match &mut me.body {
        Body::Leaf(_) if me.keeps_result && me.state == NodeState::Success => Status::Success,
        Body::Leaf(_) if me.keeps_result && me.state == NodeState::Failure => Status::Failure,
        Body::Leaf(leaf) => {
            let mut cx = LeafContext {
                ctx: &mut *sh.ctx,
                bb: &mut *sh.bb,
            };
            if me.state == NodeState::Running {
                leaf.on_running(&mut cx)
            } else {
                leaf.on_start(&mut cx)
            }
        }
        Body::Control(c) => {
            // A control node is running while it ticks its children, so its start is reported
            // before theirs, as BehaviorTree.CPP reports it.
            if c.runs_when_ticked() {
                sh.set_state(&mut me.state, id, NodeState::Running);
            }
            tick_control(c, me.first, me.count, rest, id, sh)
        }
        Body::Choose(rule, chooser) => {
            sh.set_state(&mut me.state, id, NodeState::Running);
            tick_choose(rule, chooser.as_mut(), me.first, me.count, rest, id, sh)
        }
    };
    sh.set_state(&mut me.state, id, status.into());
    status
}

#[inline(never)]
fn tick_choose<C>(
    rule: &mut Choose,
    chooser: &mut dyn Chooser<C>,
    first: u32,
    count: u32,
    rest: &mut [Node<C>],
    id: usize,
    sh: &mut Shared<'_, C>,
) -> Status {
    let choice = if rule.asks() {
        chooser.choose(&*sh.ctx, count as usize)
    } else {
        None
    };
    let mut kids = KidsAt::new(first, count, rest, id, sh);
    let s = rule.tick(&mut kids, choice);
    if s.is_done() {
        // The contract, as for every control node (`tick_control`).
        rule.reset();
        kids.halt_all();
    }
    s
}

#[inline(never)]
fn tick_control<C>(
    c: &mut Control,
    first: u32,
    count: u32,
    rest: &mut [Node<C>],
    id: usize,
    sh: &mut Shared<'_, C>,
) -> Status {
    let mut kids = KidsAt::new(first, count, rest, id, sh);
    let s = c.tick(&mut kids);
    if s.is_done() {
        // Where the contract is kept (and for a choice, `tick_choose`): a finished node
        // halts what still runs beneath it and leaves every child idle for its next
        // activation.
        c.reset();
        kids.halt_all();
    }
    s
}

/// Halts `nodes[0]` (arena index `id`) if it is running and resets it to idle. A node that
/// finished has already reset its children, so only a running node needs the recursive halt.
#[inline]
fn stop<C>(nodes: &mut [Node<C>], id: usize, sh: &mut Shared<'_, C>) {
    match nodes[0].state {
        NodeState::Idle => {}
        NodeState::Running => halt_running(nodes, id, sh),
        _ => sh.set_state(&mut nodes[0].state, id, NodeState::Idle),
    }
}

/// Halts the running `nodes[0]`: its running descendants first, each halt hook exactly once.
#[inline(never)]
fn halt_running<C>(nodes: &mut [Node<C>], id: usize, sh: &mut Shared<'_, C>) {
    let (me, rest) = nodes.split_first_mut().expect("arena index in range");
    match &mut me.body {
        Body::Leaf(leaf) => {
            let mut cx = LeafContext {
                ctx: &mut *sh.ctx,
                bb: &mut *sh.bb,
            };
            leaf.on_halted(&mut cx);
        }
        Body::Control(c) => {
            KidsAt::new(me.first, me.count, rest, id, sh).halt_all();
            c.reset();
        }
        Body::Choose(rule, _) => {
            KidsAt::new(me.first, me.count, rest, id, sh).halt_all();
            rule.reset();
        }
    }
    sh.set_state(&mut me.state, id, NodeState::Idle);
}

impl<C: Context> Tree<C> {
    fn shared<'a>(&'a mut self, ctx: &'a mut C) -> (&'a mut [Node<C>], Shared<'a, C>) {
        let now_s = ctx.now_s();
        let trace = tracing::enabled!(target: "arbor::bt", tracing::Level::TRACE);
        let report = trace || self.observer.is_some();
        let sh = Shared {
            ctx,
            bb: &mut self.bb,
            children: &self.children,
            paths: &self.paths,
            observer: self.observer.as_deref_mut(),
            trace,
            report,
            tick: self.ticks,
            now_s,
        };
        (&mut self.nodes, sh)
    }

    /// Ticks the root once. When the root finishes, the next tick starts a new activation.
    pub fn tick(&mut self, ctx: &mut C) -> Status {
        self.ticks += 1;
        let timeouts = std::mem::take(&mut self.timeouts);
        let (nodes, mut sh) = self.shared(ctx);
        // A finished root starts a new activation (BT.CPP resets it to idle when it finishes).
        if matches!(nodes[0].state, NodeState::Success | NodeState::Failure) {
            sh.set_state(&mut nodes[0].state, 0, NodeState::Idle);
        }
        // A timeout whose time is up halts its child before anything else ticks, as
        // BehaviorTree.CPP's timer does between ticks; the node fails when it is next ticked.
        for &i in &timeouts {
            let i = i as usize;
            let (me, rest) = nodes[i..].split_first_mut().expect("arena index in range");
            if let Body::Control(Control::Timeout(t)) = &me.body
                && me.state == NodeState::Running
                && t.expired(sh.now_s)
            {
                let mut kids = KidsAt::new(me.first, me.count, rest, i, &mut sh);
                kids.halt(0);
            }
        }
        let s = tick_at(nodes, 0, &mut sh);
        self.timeouts = timeouts;
        s
    }

    /// Halts every running node (their halt hooks run once each) and resets the tree to idle.
    pub fn halt(&mut self, ctx: &mut C) {
        let (nodes, mut sh) = self.shared(ctx);
        stop(nodes, 0, &mut sh)
    }
}

impl<C> Tree<C> {
    /// Number of nodes, subtree instances expanded.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always false: a tree has a root.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The state node `id` (pre-order index) was left in.
    pub fn state(&self, id: usize) -> NodeState {
        self.nodes[id].state
    }

    /// The path of node `id`, e.g. `tree/sequence[1]/pick/descend`.
    pub fn path(&self, id: usize) -> &str {
        &self.paths[id]
    }

    /// The pre-order index of the node with this path.
    pub fn find(&self, path: &str) -> Option<usize> {
        self.paths.iter().position(|p| p == path)
    }

    /// Ticks so far.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The blackboard.
    pub fn blackboard(&self) -> &Blackboard {
        &self.bb
    }

    /// The blackboard, to write keys the world provides.
    pub fn blackboard_mut(&mut self) -> &mut Blackboard {
        &mut self.bb
    }

    /// Sets the observer told of every status change (tick logs); replaces any earlier one.
    pub fn set_observer(&mut self, observer: Box<dyn Observer>) {
        self.observer = Some(observer);
    }

    /// Removes and returns the observer, e.g. to finish a log file.
    pub fn take_observer(&mut self) -> Option<Box<dyn Observer>> {
        self.observer.take()
    }

    /// Starts recording every status change (replacing any observer).
    pub fn record_ticks(&mut self) {
        self.observer = Some(Box::new(TickRecorder::default()));
    }

    /// Removes the observer and returns it if it is a [`TickRecorder`].
    pub fn take_recorder(&mut self) -> Option<TickRecorder> {
        let o: Box<dyn std::any::Any> = self.observer.take()?;
        o.downcast::<TickRecorder>().ok().map(|b| *b)
    }

    /// Node paths in pre-order, for writing logs.
    pub fn paths(&self) -> &[String] {
        &self.paths
    }
}
