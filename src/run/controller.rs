//! A tree controlling a world that arbor does not step. Each control period the caller's world
//! takes in its observation (what its robot observes: `task::ArmView`, `task::HockeyView`).
//! [`Controller::act`] then ticks the tree once against it: the leaves read that view and set
//! the world's command. The caller reads the command and has its own simulator or robot execute
//! it. [`Controller::close`] ends an episode. A tree still running is halted there, exactly once:
//! a second `close` halts nothing, and neither does `reset`.
//!
//! This is the runner's episode loop (`episode.rs`) turned inside out. There the runner steps
//! arbor's own scene between ticks; here whoever owns the world steps it.

use crate::bt::{Context, LoadErrors, OutcomeCounter, Plan, Registry, Status, Tree};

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
        })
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
        tree.set_observer(Box::new(OutcomeCounter::new(tree.len())));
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

    /// Control periods ticked in this episode.
    pub fn ticks(&self) -> u64 {
        self.episode.as_ref().map_or(0, |e| e.tree.ticks())
    }

    /// Per node (pre-order) how its activations in this episode ended so far:
    /// `[successes, failures, halts]`.
    pub fn outcomes(&mut self) -> Vec<[u32; 3]> {
        let Some(e) = self.episode.as_mut() else {
            return Vec::new();
        };
        // The counter is the tree's observer: taken out to be read, then put back.
        let Some(watch) = e.tree.take_observer() else {
            return Vec::new();
        };
        let any: Box<dyn std::any::Any> = watch;
        let counter = any
            .downcast::<OutcomeCounter>()
            .expect("reset sets an OutcomeCounter");
        let counts = counter.counts.clone();
        e.tree.set_observer(counter);
        counts
    }
}
