//! arbor's own world as a ROS 2 robot driver: each control period it publishes the robot's
//! joint states, the objects' poses and the sim clock, waits for the period's command, applies
//! it through the scene's control layer and steps the physics; the scene's referee judges each
//! episode and the verdict is published. Lockstep in sim time: the world never steps ahead of
//! its controller, so a slow controller slows the run, never the physics.

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use nalgebra::Isometry3;

use super::command::{Command, Drive, Received, joint_reference};
use super::protocol::{EpisodeRequest, TickReport, VerdictMsg};
use crate::bt::LoadErrors;
use crate::robot::Model;
use crate::ros2::msg::{
    Clock, Header, JointState, Quaternion, Text, TfMessage, Time, Transform, TransformStamped,
    Vector3,
};
use crate::ros2::{Node, Publisher, Ros2Error, Ros2Settings, Subscription};
use crate::task::Scene;

/// How long a node stays after its last message, so it is delivered (RustDDS drops a
/// writer's unacknowledged samples with it).
pub(super) const LINGER: Duration = Duration::from_millis(500);

/// Why serving stopped.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The scene file (or a `--world` override) cannot be served.
    #[error("{0}")]
    Load(#[from] LoadErrors),
    /// The ROS 2 side failed.
    #[error(transparent)]
    Ros2(#[from] Ros2Error),
    /// No request came for `--idle` seconds.
    #[error("nothing came for {0:.1} s on `{1}`: the controller is gone")]
    Idle(f64, String),
}

/// Why a served episode's scene could not be built.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The goal names a string of the controller's blackboard that its reset did not carry.
    #[error("the scene's goal asks the controller's blackboard")]
    Unresolved(#[source] crate::task::Unresolved),
    /// The goal, resolved, names what the scene does not have.
    #[error("the scene's goal: {}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
    Names(Vec<crate::util::FieldError>),
    /// The scene itself.
    #[error(transparent)]
    Scene(#[from] crate::task::TaskError),
}

/// What a served run did.
#[derive(Clone, Debug, Default)]
pub struct ServeSummary {
    /// Episodes served to their end, with their verdicts.
    pub verdicts: Vec<VerdictMsg>,
    /// Episodes left before their end (a new reset, the controller gone).
    pub abandoned: usize,
    /// Episodes refused before they began (index, why): their scene did not build.
    pub refused: Vec<(usize, String)>,
}

/// A scene kind's world as a driver serves it: the robot's encoders, the objects' poses, and
/// the command it executes.
pub(super) trait Served: Scene {
    /// Reads the scene at `scene` with `overrides` (`--world`), for serving: its config, robot,
    /// ROS 2 settings and the command it takes (by the file's `outside.command.level`).
    fn read(
        scene: &Path,
        overrides: &[String],
    ) -> Result<(Self::Config, Arc<Model>, Ros2Settings, Drive), LoadErrors>;
    /// One control period under joint torques from outside at each physics step (`drive`),
    /// the gripper commanded `grip`; false if the kind takes no torques.
    fn drive_period(&mut self, _grip: f64, _drive: &mut crate::task::Drive<'_>) -> bool {
        false
    }
    /// The scene with its goal's blackboard names (`{source}`) resolved from the controller's
    /// tree; an error names what is missing.
    fn resolve(
        config: &Self::Config,
        _blackboard: &std::collections::BTreeMap<String, String>,
    ) -> Result<Option<Self::Config>, BuildError> {
        let _ = config;
        Ok(None)
    }
    /// The names of the joints [`Served::encoders`] gives, from the robot model.
    fn joint_names(&self, model: &Model) -> Vec<String>;
    /// The joint positions and velocities from the encoders, as a driver publishes them.
    fn encoders(&self) -> (Vec<f64>, Vec<f64>);
    /// Each object's tf child frame name (scene name) and pose in the world frame.
    fn poses(&self) -> Vec<(String, Isometry3<f64>)>;
    /// Applies a joint reference (positions and velocities at the period's end, in the model's
    /// order); false if refused.
    fn joint_reference(&mut self, _q: &[f64], _qd: &[f64]) -> bool {
        false
    }
    /// Applies a period's displacement and turn (base frame) and the gripper; false if refused.
    fn displacement(&mut self, _d: [f64; 3], _turn: [f64; 3], _grip: f64) -> bool {
        false
    }
    /// How each serve of the episode ended, by name (none but for air hockey).
    fn serves(&self) -> Vec<String> {
        Vec::new()
    }
    /// The scene plays on after the tree finishes.
    fn plays(&self) -> bool {
        self.plays_on()
    }
}

/// The topics of a served robot.
struct Wire {
    joint_states: Publisher<JointState>,
    tf: Publisher<TfMessage>,
    clock: Publisher<Clock>,
    verdict: Publisher<Text>,
    command: Command,
    episode: Subscription<Text>,
    tree_state: Subscription<Text>,
}

/// Serves the scene file `scene` (its `ros2:` section, or the defaults) as a ROS 2 robot until
/// the controller says stop, `episodes` have ended, or no request comes for `idle`.
pub fn serve(
    scene: &Path,
    overrides: &[String],
    episodes: Option<usize>,
    idle: Duration,
) -> Result<ServeSummary, ServeError> {
    let kind = super::super::kinds::scene_kind_of(scene)?;
    match kind {
        "hockey" => serve_kind::<crate::task::HockeyEnv>(scene, overrides, episodes, idle),
        "arm" => serve_kind::<crate::task::ArmEnv>(scene, overrides, episodes, idle),
        other => Err(ServeError::Load(super::super::loaded::file_error(
            scene,
            format!("serving over ROS 2 is built for arm and hockey scenes, not `{other}`"),
        ))),
    }
}

fn serve_kind<S: Served>(
    scene: &Path,
    overrides: &[String],
    episodes: Option<usize>,
    idle: Duration,
) -> Result<ServeSummary, ServeError> {
    let (config, model, settings, drive) = S::read(scene, overrides)?;
    let mut names: Option<Vec<String>> = settings.joints.clone().map(|mut j| {
        j.extend(settings.fingers.iter().cloned());
        j
    });
    let mut node = Node::open("arbor_robot", settings.domain(), &settings.qos)?;
    let command = Command::open(&mut node, &settings, drive)?;
    let mut wire = Wire {
        joint_states: node.publisher(&settings.joint_states)?,
        tf: node.publisher(&settings.tf)?,
        clock: node.publisher(&settings.clock)?,
        verdict: node.publisher(&settings.verdict)?,
        command,
        episode: node.subscription(&settings.episode)?,
        tree_state: node.subscription(&settings.tree_state)?,
    };
    let timeout = Duration::from_secs_f64(settings.timeout_s);
    let mut summary = ServeSummary::default();
    let mut pending = None;
    // Episodes already judged, with their verdicts: a request sent again for one (the
    // controller resends until answered) is not a new episode, and is answered with its
    // verdict again (the first may have gone out before the asker's reader was matched).
    let mut judged = std::collections::HashMap::<(usize, u64), Text>::new();
    let answer_again =
        |wire: &Wire, judged: &std::collections::HashMap<_, Text>, key| match judged.get(&key) {
            Some(v) => wire.verdict.publish(v.clone()).map(|()| true),
            None => Ok(false),
        };
    loop {
        if episodes.is_some_and(|n| summary.verdicts.len() + summary.refused.len() >= n) {
            // The last verdict must reach the controller before this node goes: a reliable
            // writer dropped at once takes its unacknowledged samples with it. Meanwhile a
            // request sent again is answered again.
            let until = Instant::now() + LINGER;
            let left = || until.saturating_duration_since(Instant::now());
            while let Some(EpisodeRequest::Reset { index, seed, .. }) =
                next_request(&mut wire.episode, left())?
            {
                if !answer_again(&wire, &judged, (index, seed))? {
                    break;
                }
            }
            return Ok(summary);
        }
        let request = match pending.take() {
            Some(r) => r,
            None => match next_request(&mut wire.episode, idle)? {
                Some(r) => r,
                None => {
                    return Err(ServeError::Idle(
                        idle.as_secs_f64(),
                        settings.episode.clone(),
                    ));
                }
            },
        };
        tracing::debug!("request: {request:?}");
        let (index, seed, reported, blackboard) = match request {
            EpisodeRequest::Stop => return Ok(summary),
            EpisodeRequest::Reset {
                index,
                seed,
                ticks_reported,
                blackboard,
            } => (index, seed, ticks_reported, blackboard),
        };
        if answer_again(&wire, &judged, (index, seed))? {
            continue;
        }
        let episode_seed = super::super::episode_seed(seed, index);
        let built = S::resolve(&config, &blackboard).and_then(|resolved| {
            let config = resolved.as_ref().unwrap_or(&config);
            Ok(S::build(config, model.clone(), episode_seed)?)
        });
        let mut env = match built {
            Ok(env) => env,
            Err(source) => {
                // This episode is refused, with why; the robot serves on.
                let why = format!(
                    "building episode {index}'s scene: {}",
                    crate::util::chain(&source)
                );
                tracing::warn!("{why}");
                let verdict = Text {
                    data: serde_json::to_string(&VerdictMsg::refusal(index, &why))
                        .expect("a verdict serialises"),
                };
                wire.verdict.publish(verdict.clone())?;
                judged.insert((index, seed), verdict);
                summary.refused.push((index, why));
                continue;
            }
        };
        // Commands of an earlier episode still queued are not this one's.
        wire.command.drain()?;
        while wire.tree_state.take()?.is_some() {}
        let names = names.get_or_insert_with(|| env.joint_names(&model));
        match run_episode(
            &mut env,
            &mut wire,
            &settings,
            names,
            (index, seed),
            reported,
            (timeout, idle),
        )? {
            Ended::Judged(v) => {
                let verdict = Text {
                    data: serde_json::to_string(&v).expect("a verdict serialises"),
                };
                wire.verdict.publish(verdict.clone())?;
                judged.insert((index, seed), verdict);
                summary.verdicts.push(v);
            }
            Ended::Interrupted(next) => {
                summary.abandoned += 1;
                pending = Some(next);
            }
        }
    }
}

/// The next episode request, waiting up to `idle`; `None` if none came.
fn next_request(
    episode: &mut Subscription<Text>,
    idle: Duration,
) -> Result<Option<EpisodeRequest>, Ros2Error> {
    let deadline = Instant::now() + idle;
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        let Some(m) = episode.wait(left)? else {
            return Ok(None);
        };
        match serde_json::from_str::<EpisodeRequest>(&m.data) {
            Ok(r) => return Ok(Some(r)),
            Err(e) => tracing::warn!("ignored an episode request that is not arbor's: {e}"),
        }
    }
}

enum Ended {
    Judged(VerdictMsg),
    Interrupted(EpisodeRequest),
}

#[allow(clippy::too_many_arguments)]
fn run_episode<S: Served>(
    env: &mut S,
    wire: &mut Wire,
    settings: &Ros2Settings,
    names: &[String],
    (index, seed): (usize, u64),
    reported: bool,
    (timeout, idle): (Duration, Duration),
) -> Result<Ended, ServeError> {
    let mut refused = 0u64;
    let mut tree_status = "RUNNING".to_owned();
    loop {
        publish_state(env, wire, settings, names)?;
        let tick = env.control_ticks();
        if matches!(wire.command, Command::Effort { .. }) {
            if reported {
                match tick_status(wire, (index, seed), tick, timeout)? {
                    Heard::Status(s) => tree_status = s,
                    Heard::Request(r) => return Ok(Ended::Interrupted(r)),
                    Heard::Nothing => {}
                }
            }
            let grip = wire.command.latest_grip()?;
            let Wire {
                joint_states,
                command: Command::Effort { effort, .. },
                ..
            } = wire
            else {
                unreachable!("matched above");
            };
            let mut first = true;
            let mut gone = false;
            let mut drive = |t: f64, q: &[f64], qd: &[f64]| -> Option<Vec<f64>> {
                // The period's first state went out with the poses; each later physics step's
                // joint state goes out alone, and its torques answer it.
                if !std::mem::take(&mut first) {
                    let js = JointState {
                        header: Header {
                            stamp: Time::from_secs(t),
                            frame_id: String::new(),
                        },
                        name: names.to_vec(),
                        position: q.to_vec(),
                        velocity: qd.to_vec(),
                        effort: Vec::new(),
                    };
                    if joint_states.publish(js).is_err() {
                        gone = true;
                        return None;
                    }
                }
                match effort.wait(idle) {
                    Ok(Some(m)) => Some(m.data),
                    _ => {
                        gone = true;
                        None
                    }
                }
            };
            if !env.drive_period(grip, &mut drive) {
                refused += 1;
            }
            if gone {
                return Err(ServeError::Idle(
                    idle.as_secs_f64(),
                    settings.command.clone(),
                ));
            }
            let finished = tree_status != "RUNNING";
            if env.ended() || env.fault().is_some() || (finished && !env.plays()) {
                return Ok(Ended::Judged(judged(env, index, &tree_status, refused)));
            }
            continue;
        }
        // The period's command, answering this state (stamped with it); meanwhile a new
        // request ends the episode unjudged.
        let stamp = Time::from_secs(env.time_s());
        let asked = Instant::now();
        let command = loop {
            if asked.elapsed() > idle {
                return Err(ServeError::Idle(
                    idle.as_secs_f64(),
                    settings.command.clone(),
                ));
            }
            if let Some(r) = interrupting(wire, (index, seed))? {
                return Ok(Ended::Interrupted(r));
            }
            // None: an answer to an earlier state, or the controller is slow or gone (the
            // world waits).
            if let Some(c) = wire
                .command
                .wait(stamp, timeout.min(Duration::from_millis(50)))?
            {
                break c;
            }
        };
        if reported {
            match tick_status(wire, (index, seed), tick, timeout)? {
                Heard::Status(s) => tree_status = s,
                Heard::Request(r) => return Ok(Ended::Interrupted(r)),
                Heard::Nothing => {}
            }
        }
        let applied = match &command {
            Received::Trajectory(c) => {
                joint_reference(c, names).is_some_and(|(q, qd)| env.joint_reference(&q, &qd))
            }
            Received::Twist(t, grip) => {
                let dt = env.control_period_s();
                let (v, w) = (t.twist.linear, t.twist.angular);
                let d = [v.x * dt, v.y * dt, v.z * dt];
                let r = [w.x * dt, w.y * dt, w.z * dt];
                tracing::debug!(tick, ?d, ?r, grip, "twist applied");
                d.iter().chain(&r).all(|x| x.is_finite()) && env.displacement(d, r, *grip)
            }
        };
        if !applied {
            refused += 1;
        }
        env.step_period();
        let finished = tree_status != "RUNNING";
        if env.ended() || env.fault().is_some() || (finished && !env.plays()) {
            return Ok(Ended::Judged(judged(env, index, &tree_status, refused)));
        }
    }
}

/// What the robot heard while it waited for a tick report.
enum Heard {
    /// The tick's root status.
    Status(String),
    /// A request that ends the episode (a new reset, stop).
    Request(EpisodeRequest),
    /// Nothing within the wait.
    Nothing,
}

/// The tree's status in the tick report of `tick` of episode `index`, waiting up to `timeout`;
/// a request that ends the episode meanwhile is heard at once (a controller that stops or
/// moves on does not wait for the robot to notice).
fn tick_status(
    wire: &mut Wire,
    (index, seed): (usize, u64),
    tick: u64,
    timeout: Duration,
) -> Result<Heard, Ros2Error> {
    let deadline = Instant::now() + timeout;
    loop {
        if let Some(r) = interrupting(wire, (index, seed))? {
            return Ok(Heard::Request(r));
        }
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Ok(Heard::Nothing);
        }
        if let Some(m) = wire.tree_state.wait(left.min(Duration::from_millis(50)))?
            && let Ok(r) = serde_json::from_str::<TickReport>(&m.data)
            && r.episode == index
            && r.tick == tick
        {
            return Ok(Heard::Status(r.status));
        }
    }
}

/// A request on the episode topic that ends episode `index` of seed `seed` (a new reset, stop),
/// if one came; a resent request for this episode is not one.
fn interrupting(
    wire: &mut Wire,
    (index, seed): (usize, u64),
) -> Result<Option<EpisodeRequest>, Ros2Error> {
    while let Some(m) = wire.episode.take()? {
        let Ok(r) = serde_json::from_str::<EpisodeRequest>(&m.data) else {
            continue;
        };
        let again = matches!(&r, EpisodeRequest::Reset { index: i, seed: s, .. }
            if (*i, *s) == (index, seed));
        if !again {
            tracing::debug!(index, "a request ends the episode: {r:?}");
            return Ok(Some(r));
        }
    }
    Ok(None)
}

/// The referee's verdict of the episode, once it is over.
fn judged<S: Served>(env: &mut S, index: usize, tree_status: &str, refused: u64) -> VerdictMsg {
    let verdict = match env.fault() {
        Some(why) => crate::task::Verdict {
            success: false,
            detail: why.to_string(),
            failed: Some(why.to_string()),
        },
        None => env.judge(tree_status == "SUCCESS", &mut |_| {}),
    };
    VerdictMsg {
        episode: index,
        success: verdict.success,
        detail: verdict.detail,
        failed: verdict.failed,
        violations: env.violations().iter().map(|s| s.to_string()).collect(),
        serves: env.serves(),
        ticks: env.control_ticks(),
        commands_refused: refused,
        refused: None,
    }
}

fn publish_state<S: Served>(
    env: &S,
    wire: &mut Wire,
    settings: &Ros2Settings,
    names: &[String],
) -> Result<(), Ros2Error> {
    let stamp = Time::from_secs(env.time_s());
    let (q, qd) = env.encoders();
    let transforms = env
        .poses()
        .into_iter()
        .map(|(name, pose)| {
            let t = pose.translation.vector;
            let r = pose.rotation;
            TransformStamped {
                header: Header {
                    stamp,
                    frame_id: settings.world_frame.clone(),
                },
                child_frame_id: settings.frame_of(&name).to_owned(),
                transform: Transform {
                    translation: Vector3 {
                        x: t.x,
                        y: t.y,
                        z: t.z,
                    },
                    rotation: Quaternion {
                        x: r.i,
                        y: r.j,
                        z: r.k,
                        w: r.w,
                    },
                },
            }
        })
        .collect();
    // The clock and the poses first: a controller that wakes on the joint state finds them.
    wire.clock.publish(Clock { clock: stamp })?;
    wire.tf.publish(TfMessage { transforms })?;
    wire.joint_states.publish(JointState {
        header: Header {
            stamp,
            frame_id: String::new(),
        },
        name: names.to_vec(),
        position: q,
        velocity: qd,
        effort: Vec::new(),
    })
}
