//! The interface a leaf (action or condition) implements.

use super::blackboard::Blackboard;
use super::status::Status;

/// What a leaf sees while it is ticked or halted: the context and the blackboard.
pub struct LeafContext<'a, C> {
    /// The world the tree acts on.
    pub ctx: &'a mut C,
    /// The tree's blackboard; read and write it through the leaf's ports.
    pub bb: &'a mut Blackboard,
}

/// A leaf of a tree. The engine calls `on_start` on the first tick after the leaf was idle
/// (created, finished or halted), `on_running` on later ticks while it keeps returning
/// `Running`, and `on_halted` exactly once if its parent interrupts it while it is `Running`.
/// A condition is a leaf that never returns `Running`.
pub trait Leaf<C>: Send {
    /// First tick of an activation. Defaults to `on_running`.
    fn on_start(&mut self, cx: &mut LeafContext<'_, C>) -> Status {
        self.on_running(cx)
    }

    /// Every later tick while the leaf is `Running`.
    fn on_running(&mut self, cx: &mut LeafContext<'_, C>) -> Status;

    /// The leaf was `Running` and has been interrupted; release what `on_start` took.
    fn on_halted(&mut self, _cx: &mut LeafContext<'_, C>) {}
}

/// What picks the child a `choose` node runs: a learned policy over the context's observation,
/// or an outside agent's discrete action. Registered with its kind
/// ([`crate::bt::Registry::register_chooser`]); the engine asks it and keeps its answer.
pub trait Chooser<C>: Send {
    /// The child to run, of `children` (0-based); `None` when no choice can be made (the agent
    /// went away, the model failed), which fails the node.
    fn choose(&mut self, ctx: &C, children: usize) -> Option<usize>;
}
