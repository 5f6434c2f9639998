//! A tree as an environment an outside agent steps (what `arbor.make_env` wraps as a Gymnasium
//! environment). The tree runs its episode as `run-tree` runs it; when it ticks an `agent` leaf,
//! [`AgentEnv`] hands that leaf's observation out and the episode waits; [`AgentEnv::step`]
//! commands the action and ticks on until an agent leaf is ticked again or the episode ends.
//! Each environment's episode runs on a thread of its own, which the leaf's tick waits on, so
//! a tick is never cut in two and the episode is the one `run-tree` runs: the episode of seed
//! `s`, index `i` is `run-tree --seed s --episode i`'s, bit for bit, when the agent acts as the
//! tree's `model` would.
//!
//! The episode ends (`terminated`) when the tree finishes, the goal holds at an agent's turn,
//! or the physics faults; it is `truncated` at the scene's horizon. Rewards are read off the
//! true state ([`Reward`]).

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, SyncSender, channel, sync_channel};
use std::sync::{Arc, Mutex};

pub use super::env_spec::{EnvError, EnvSpec};
use super::env_spec::{spec_of, usage};
use super::{EpisodeError, Keep, Setup, episode_seed, isolated};
use crate::bt::{Context, Status};
use crate::learn::{PolicyScene, Reward, RewardScene, observe_all};
use crate::skills::agent::Agent;
use crate::skills::attach;
use crate::task::Scene;

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ending {
    /// The tree finished (Success or Failure) and the referee judged it.
    Tree,
    /// The goal held at an agent's turn.
    Goal,
    /// The scene's horizon came first (`truncated`).
    Horizon,
    /// The physics faulted (a blow-up, a command not finite).
    Fault,
}

/// The end of an episode, as the referee saw it.
#[derive(Clone, Debug)]
pub struct EpisodeEnd {
    /// How it ended.
    pub ending: Ending,
    /// The task succeeded (the referee's verdict; at `Goal`, the goal held).
    pub success: bool,
    /// The tree's last status.
    pub status: Status,
    /// Why it failed, naming the goal condition that was false.
    pub failed: Option<String>,
    /// Control periods stepped.
    pub ticks: u64,
    /// Simulated time, s.
    pub sim_s: f64,
    /// Actions the guard refused.
    pub actions_refused: u64,
}

/// What a step (or a reset) gives back.
#[derive(Clone, Debug)]
pub struct StepOut {
    /// The agent leaf's observation (at the end: the same features of the final state).
    pub obs: Vec<f32>,
    /// The step's reward.
    pub reward: f64,
    /// The episode is over: the tree finished, the goal held or the physics faulted.
    pub terminated: bool,
    /// The episode is over at the horizon.
    pub truncated: bool,
    /// The agent leaf whose turn it is (its path), if any.
    pub subtask: Option<String>,
    /// The goal holds now.
    pub goal: bool,
    /// Constraint kinds violated so far (air hockey).
    pub violations: Vec<&'static str>,
    /// Simulated time, s.
    pub t_s: f64,
    /// How the episode ended, once it has.
    pub end: Option<EpisodeEnd>,
}

/// The state at an agent's turn or at the end, as the episode's thread reports it.
#[derive(Clone, Debug)]
struct Seen {
    obs: Vec<f32>,
    value: f64,
    goal: bool,
    violations: Vec<&'static str>,
    /// Constraint checks failed so far ([`RewardScene::violating_checks`]).
    violating: u64,
    t_s: f64,
}

enum Msg {
    Turn(String, Seen),
    Done(Result<(Seen, EpisodeEnd), EpisodeError>),
}

/// The agent attached to the environment's registry: it reports each turn and waits for the
/// action.
struct Link<S: PolicyScene> {
    msgs: Sender<Msg>,
    actions: Mutex<Receiver<Option<Vec<f32>>>>,
    reward: Reward,
    _scene: std::marker::PhantomData<fn(&S)>,
}

fn seen<S: RewardScene>(scene: &S, reward: &Reward, obs: Vec<f32>) -> Seen {
    Seen {
        obs,
        // A reward that does not fit the scene was refused when the environment was made.
        value: scene.reward_value(reward).unwrap_or(f64::NAN),
        goal: scene.goal_holds(),
        violations: scene.violations(),
        violating: scene.violating_checks(),
        t_s: scene.time_s(),
    }
}

impl<S: PolicyScene + RewardScene> Agent<S> for Link<S> {
    fn act(&self, scene: &S, path: &str, obs: &[f32]) -> Option<Vec<f32>> {
        let s = seen(scene, &self.reward, obs.to_vec());
        self.msgs.send(Msg::Turn(path.to_owned(), s)).ok()?;
        let actions = self.actions.lock().ok()?;
        actions.recv().ok().flatten()
    }
}

/// Starting an episode on the environment's thread.
struct Start {
    seed: u64,
    stop: Arc<AtomicBool>,
}

/// Where an environment is between calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// No episode yet.
    Fresh,
    /// An agent leaf waits for its action.
    Turn,
    /// The action is sent and the episode runs on to its next turn or its end.
    Sent,
    /// The episode is over.
    Over,
}

/// A tree with `agent` leaves as an environment.
pub struct AgentEnv {
    spec: EnvSpec,
    reward: Reward,
    starts: Option<Sender<Start>>,
    msgs: Receiver<Msg>,
    actions: SyncSender<Option<Vec<f32>>>,
    stop: Arc<AtomicBool>,
    phase: Phase,
    /// The last turn's value and failed constraint checks (the hit reward spans both ends of a
    /// step).
    last: (f64, u64),
    last_obs: Vec<f32>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// A string port of an `agent` node, as written in the file.
/// The episode's thread ended (it only does when the environment goes).
fn gone() -> EnvError {
    EnvError::Usage("the episode thread has gone".into())
}

/// Runs episodes on the environment's thread as they are asked for, until the environment goes.
fn serve<S>(
    setup: Setup<S>,
    features: Vec<S::Feature>,
    reward: Reward,
    starts: Receiver<Start>,
    msgs: Sender<Msg>,
) where
    S: Scene + Context + PolicyScene + RewardScene,
{
    while let Ok(Start { seed, stop }) = starts.recv() {
        let mut end: Option<(Seen, bool)> = None;
        let keep = Keep {
            stop: Some(stop),
            ..Keep::default()
        };
        let r = isolated(|| {
            super::episode_ending(
                &setup.plan,
                &setup.registry,
                &setup.config,
                setup.model.clone(),
                0,
                seed,
                keep,
                &mut |scene: &S| {
                    let mut obs = Vec::new();
                    if observe_all(scene, &features, &mut obs).is_err() {
                        // Refilled from the last turn's observation by `next`.
                        obs.clear();
                    }
                    end = Some((seen(scene, &reward, obs), scene.fault().is_some()));
                },
            )
        });
        let done = r.and_then(|e| {
            let (s, fault) = end.take().ok_or_else(|| {
                EpisodeError::Failed("the episode ended without its final state".into())
            })?;
            let ending = if fault {
                Ending::Fault
            } else if e.status == Status::Running {
                Ending::Horizon
            } else {
                Ending::Tree
            };
            Ok((
                s,
                EpisodeEnd {
                    ending,
                    success: e.success,
                    status: e.status,
                    failed: e.failed,
                    ticks: e.ticks,
                    sim_s: e.sim_s,
                    actions_refused: e.actions_refused,
                },
            ))
        });
        if msgs.send(Msg::Done(done)).is_err() {
            break;
        }
    }
}

impl AgentEnv {
    /// The environment of the tree `file` (with `--world` overrides), rewarded by `reward`.
    pub fn open(file: &Path, overrides: &[String], reward: Reward) -> Result<AgentEnv, EnvError> {
        super::load(file, overrides)?.agent_env(reward)
    }

    pub(super) fn start<S>(mut setup: Setup<S>, reward: Reward) -> Result<AgentEnv, EnvError>
    where
        S: Scene + Context + PolicyScene + RewardScene,
        S::Feature: Send,
    {
        let probe = setup
            .scene(0, 0)
            .map_err(|e| EpisodeError::Build(std::sync::Arc::new(e)))?;
        let layout = probe.layout();
        let (spec, features) = spec_of::<S>(&setup.plan, probe.control_period_s(), &layout)?;
        probe
            .reward_value(&reward)
            .map_err(|m| usage(&setup.plan, format!("reward: {m}")))?;
        drop(probe);
        let (msg_tx, msg_rx) = channel();
        let (act_tx, act_rx) = sync_channel(1);
        let (start_tx, start_rx) = channel();
        attach(
            &mut setup.registry,
            Arc::new(Link::<S> {
                msgs: msg_tx.clone(),
                actions: Mutex::new(act_rx),
                reward: reward.clone(),
                _scene: std::marker::PhantomData,
            }),
            layout,
        );
        let r = reward.clone();
        let thread = std::thread::Builder::new()
            .name("arbor-env".into())
            .spawn(move || serve(setup, features, r, start_rx, msg_tx))
            .map_err(|e| EnvError::Usage(format!("cannot start the episode thread: {e}")))?;
        Ok(AgentEnv {
            last_obs: vec![0.0; spec.observation.len()],
            spec,
            reward,
            starts: Some(start_tx),
            msgs: msg_rx,
            actions: act_tx,
            stop: Arc::new(AtomicBool::new(false)),
            phase: Phase::Fresh,
            last: (0.0, 0),
            thread: Some(thread),
        })
    }

    /// What the environment observes and commands.
    pub fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    /// The reward it gives.
    pub fn reward(&self) -> &Reward {
        &self.reward
    }

    /// Ends the running episode, if any, and waits until its thread has let it go.
    fn abandon(&mut self) -> Result<(), EnvError> {
        if self.phase == Phase::Sent {
            // The step under way ends first, at a turn (abandoned below) or at the end.
            match self.msgs.recv() {
                Ok(Msg::Turn(..)) => self.phase = Phase::Turn,
                Ok(Msg::Done(_)) => self.phase = Phase::Over,
                Err(_) => return Err(gone()),
            }
        }
        if self.phase == Phase::Turn {
            self.stop.store(true, Ordering::Relaxed);
            // The leaf waits for its action: `None` makes it fail, the stop ends the episode.
            let _ = self.actions.send(None);
            loop {
                match self.msgs.recv() {
                    Ok(Msg::Done(_)) => break,
                    Ok(Msg::Turn(..)) => {
                        let _ = self.actions.send(None);
                    }
                    Err(_) => return Err(gone()),
                }
            }
        }
        self.phase = Phase::Over;
        Ok(())
    }

    /// Starts episode `index` of a run seeded `seed` (`run-tree --seed seed --episode index`'s)
    /// and runs it to the first agent turn; an episode whose tree never ticks an agent leaf
    /// comes back over already.
    pub fn reset(&mut self, seed: u64, index: usize) -> Result<StepOut, EnvError> {
        self.abandon()?;
        self.stop = Arc::new(AtomicBool::new(false));
        let starts = self
            .starts
            .as_ref()
            .ok_or_else(|| EnvError::Usage("the environment is closed".into()))?;
        starts
            .send(Start {
                seed: episode_seed(seed, index),
                stop: self.stop.clone(),
            })
            .map_err(|_| gone())?;
        let out = self.next(false)?;
        Ok(StepOut { reward: 0.0, ..out })
    }

    /// Commands `action` in the waiting agent leaf and runs to the next agent turn or the end.
    pub fn step(&mut self, action: &[f32]) -> Result<StepOut, EnvError> {
        self.send(action)?;
        self.receive()
    }

    /// The first half of [`AgentEnv::step`]: hands `action` to the waiting leaf and returns at
    /// once while the episode runs on its thread. Many environments stepped as `send` to each,
    /// then [`AgentEnv::receive`] from each, run at once without a thread per call.
    pub fn send(&mut self, action: &[f32]) -> Result<(), EnvError> {
        match self.phase {
            Phase::Turn => {}
            Phase::Fresh => {
                return Err(EnvError::Usage(
                    "step before reset: call reset first".into(),
                ));
            }
            Phase::Sent => {
                return Err(EnvError::Usage(
                    "an action is already on its way: receive its step first".into(),
                ));
            }
            Phase::Over => {
                return Err(EnvError::Usage(
                    "the episode is over (terminated or truncated): call reset".into(),
                ));
            }
        }
        if action.len() != self.spec.action.len() {
            return Err(EnvError::Usage(format!(
                "the action has {} numbers; this scene's is [{}]",
                action.len(),
                self.spec.action.join(", ")
            )));
        }
        self.actions
            .send(Some(action.to_vec()))
            .map_err(|_| gone())?;
        self.phase = Phase::Sent;
        Ok(())
    }

    /// The second half of [`AgentEnv::step`]: waits for the step [`AgentEnv::send`] began.
    pub fn receive(&mut self) -> Result<StepOut, EnvError> {
        if self.phase != Phase::Sent {
            return Err(EnvError::Usage(
                "no action is on its way: send one first".into(),
            ));
        }
        self.next(true)
    }

    /// The step's reward from the state it ended in.
    fn reward_to(&mut self, s: &Seen, stepped: bool) -> f64 {
        let (last, violating) = self.last;
        self.last = (s.value, s.violating);
        if !stepped {
            return 0.0;
        }
        if self.reward.pays_increments() {
            s.value - last
        } else if self.reward.over_both_states() {
            let penalty = if s.violating > violating {
                crate::learn::HIT_PENALTY
            } else {
                0.0
            };
            last + s.value + penalty
        } else {
            s.value
        }
    }

    fn next(&mut self, stepped: bool) -> Result<StepOut, EnvError> {
        let msg = self.msgs.recv().map_err(|_| gone())?;
        match msg {
            Msg::Turn(path, s) => {
                let reward = self.reward_to(&s, stepped);
                self.phase = Phase::Turn;
                self.last_obs.clone_from(&s.obs);
                // The goal holding at an agent's turn ends the episode there (not at a reset's
                // first turn: nothing has been done yet).
                let end = if s.goal && stepped {
                    self.abandon()?;
                    Some(EpisodeEnd {
                        ending: Ending::Goal,
                        success: true,
                        status: Status::Running,
                        failed: None,
                        ticks: (s.t_s / self.spec.control_period_s).round() as u64,
                        sim_s: s.t_s,
                        actions_refused: 0,
                    })
                } else {
                    None
                };
                Ok(StepOut {
                    obs: s.obs,
                    reward,
                    terminated: end.is_some(),
                    truncated: false,
                    subtask: Some(path),
                    goal: s.goal,
                    violations: s.violations,
                    t_s: s.t_s,
                    end,
                })
            }
            Msg::Done(r) => {
                self.phase = Phase::Over;
                let (mut s, end) = r?;
                if matches!(self.reward, Reward::Goal) && end.ending == Ending::Tree {
                    // The referee's verdict, hold included, is the goal's last word.
                    s.value = f64::from(u8::from(end.success));
                }
                let reward = self.reward_to(&s, stepped);
                if s.obs.len() != self.spec.observation.len() {
                    s.obs.clone_from(&self.last_obs);
                }
                Ok(StepOut {
                    obs: s.obs,
                    reward,
                    terminated: end.ending != Ending::Horizon,
                    truncated: end.ending == Ending::Horizon,
                    subtask: None,
                    goal: s.goal,
                    violations: s.violations,
                    t_s: s.t_s,
                    end: Some(end),
                })
            }
        }
    }
}

impl Drop for AgentEnv {
    fn drop(&mut self) {
        let _ = self.abandon();
        // Closing the starts channel ends the thread's loop.
        self.starts = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
