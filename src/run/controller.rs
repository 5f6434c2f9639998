//! A tree controlling a world that arbor does not step. Each control period the caller's world
//! takes in its observation (what its robot observes: `task::ArmView`, `task::HockeyView`).
//! [`Controller::act`] then ticks the tree once against it: the leaves read that view and set
//! the world's command. The caller reads the command and has its own simulator or robot execute
//! it. [`Controller::close`] ends an episode. A tree still running is halted there, exactly once:
//! a second `close` halts nothing, and neither does `reset`.
//!
//! This is the runner's episode loop (`episode.rs`) turned inside out. There the runner steps
//! arbor's own scene between ticks; here whoever owns the world steps it.

use crate::bt::{Context, LoadErrors, NodeState, Observer, OutcomeCounter, Plan, Registry};
use crate::bt::{Status, TickRecorder, Tree};

/// Why a controller cannot do what it was asked.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// The tree did not build (a model that does not load, a port the world's layout refuses).
    #[error(transparent)]
    Build(#[from] LoadErrors),
    /// `act` before `reset`: there is no episode to act in.
    #[error("no episode: call reset with the world's first observation before act")]
    NotStarted,
}

/// A tree ticked once per control period against a world it does not step.
pub struct Controller<E: Context + 'static> {
    plan: Plan,
    registry: Registry<E>,
    episode: Option<Running<E>>,
    /// Keep each episode's status changes (the tick log).
    tick_log: bool,
}

/// The tree's observer: its outcome counts, and its status changes if kept.
struct Watching {
    counter: OutcomeCounter,
    log: Option<TickRecorder>,
}

impl Observer for Watching {
    fn on_change(
        &mut self,
        tick: u64,
        t_s: f64,
        node: usize,
        path: &str,
        from: NodeState,
        to: NodeState,
    ) {
        self.counter.on_change(tick, t_s, node, path, from, to);
        if let Some(l) = self.log.as_mut() {
            l.on_change(tick, t_s, node, path, from, to);
        }
    }
}

/// The episode under way: its tree, how it stands, and its leaves' outcomes so far.
struct Running<E: Context + 'static> {
    tree: Tree<E>,
    status: Status,
    closed: bool,
}

impl<E: Context + 'static> Controller<E> {
    /// A controller of `plan`'s tree with the leaves of `registry` (made for the world's layout).
    /// The tree is built once here, so a leaf that cannot run is refused before any episode.
    pub fn new(plan: Plan, registry: Registry<E>) -> Result<Self, ControlError> {
        plan.build(&registry)?;
        Ok(Controller {
            plan,
            registry,
            episode: None,
            tick_log: false,
        })
    }

    /// Keeps each episode's status changes from the next `reset` on ([`Controller::tick_log`]).
    pub fn keep_tick_log(&mut self, keep: bool) {
        self.tick_log = keep;
    }

    /// The episode's status changes so far, if [`Controller::keep_tick_log`] asked for them.
    pub fn tick_log(&mut self) -> Option<TickRecorder> {
        self.watching(|w| w.log.clone()).flatten()
    }

    /// The status changes from the `from`-th of the episode on, if the tick log is kept.
    pub fn changes_since(&mut self, from: usize) -> Vec<crate::bt::Transition> {
        self.watching(|w| {
            w.log
                .as_ref()
                .map(|l| l.transitions.get(from..).unwrap_or_default().to_vec())
        })
        .flatten()
        .unwrap_or_default()
    }

    /// The tree it ticks.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Starts an episode in `world`: the one under way is closed first (halted if its tree is
    /// still running), and a fresh tree, blackboard included, is built.
    pub fn reset(&mut self, world: &mut E) -> Result<(), ControlError> {
        self.close(world);
        let mut tree = self.plan.build(&self.registry)?;
        tree.set_observer(Box::new(Watching {
            counter: OutcomeCounter::new(tree.len()),
            log: self.tick_log.then(TickRecorder::default),
        }));
        self.episode = Some(Running {
            tree,
            status: Status::Running,
            closed: false,
        });
        Ok(())
    }

    /// One control period: the tree ticked once against `world`'s observation while it runs,
    /// leaving its command in `world`. Once the tree has finished (or the episode is closed),
    /// its last status is given again without a tick.
    pub fn act(&mut self, world: &mut E) -> Result<Status, ControlError> {
        let e = self.episode.as_mut().ok_or(ControlError::NotStarted)?;
        if e.status == Status::Running && !e.closed {
            e.status = e.tree.tick(world);
        }
        Ok(e.status)
    }

    /// Ends the episode: a tree still running is halted (each running leaf's halt runs once).
    /// A second close halts nothing. The tree's last status, if an episode was started.
    pub fn close(&mut self, world: &mut E) -> Option<Status> {
        let e = self.episode.as_mut()?;
        if !e.closed {
            if e.status == Status::Running {
                e.tree.halt(world);
            }
            e.closed = true;
        }
        Some(e.status)
    }

    /// The tree's last status in the episode under way or last closed (`None` before the
    /// first reset).
    pub fn status(&self) -> Option<Status> {
        self.episode.as_ref().map(|e| e.status)
    }

    /// Control periods ticked in this episode.
    pub fn ticks(&self) -> u64 {
        self.episode.as_ref().map_or(0, |e| e.tree.ticks())
    }

    /// The leaves' registry, for a second tree over the same world (a DAgger expert).
    pub(crate) fn registry(&self) -> &Registry<E> {
        &self.registry
    }

    /// The deepest of `leaves` running in this episode's tree.
    pub(crate) fn deepest_running(&self, leaves: &[usize]) -> Option<usize> {
        let e = self.episode.as_ref()?;
        super::label::deepest_running(&e.tree, leaves)
    }

    /// Per node (pre-order) how its activations in this episode ended so far:
    /// `[successes, failures, halts]`.
    pub fn outcomes(&mut self) -> Vec<[u32; 3]> {
        self.watching(|w| w.counter.counts.clone())
            .unwrap_or_default()
    }

    /// `f` of the tree's observer, if an episode was started.
    fn watching<T>(&mut self, f: impl FnOnce(&Watching) -> T) -> Option<T> {
        let e = self.episode.as_mut()?;
        // The observer is taken out to be read, then put back.
        let watch = e.tree.take_observer()?;
        let any: Box<dyn std::any::Any> = watch;
        let w = any.downcast::<Watching>().expect("reset sets a Watching");
        let out = f(&w);
        e.tree.set_observer(w);
        Some(out)
    }
}
