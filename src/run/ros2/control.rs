//! arbor as the controller of a robot reached over ROS 2: the tree runs against the world the
//! scene's `outside:` section describes ([`OutsideRun`]), its observation made from the robot's
//! `JointState` and `/tf`, its action published as the robot's command. Each joint state is one
//! control period: the tree is ticked once on it, and the command answers it (stamped with its
//! time). No joint state for `timeout_s` fails the episode, and the robot is commanded to hold
//! where it was last seen: never to go on moving on stale data.

use std::path::Path;
use std::time::{Duration, Instant};

use super::command::{CommandOut, grip_command, trajectory};
use super::observe::Observer;
use super::protocol::{EpisodeRequest, TickReport, VerdictMsg};
use crate::bt::{LoadErrors, Status};
use crate::ros2::msg::{
    Clock, Float64MultiArray, Header, JointState, Text, Time, Twist, TwistStamped, Vector3,
};
use crate::ros2::{Node, Publisher, Ros2Error, Ros2Settings, Subscription};
use crate::run::loaded::file_error;
use crate::run::{OutsideError, OutsideRun, OutsideWorld, Report};
use crate::task::Observation;

/// How long the controller waits for the robot's first state of an episode: discovery, then
/// the robot building its scene.
const CONNECT: Duration = Duration::from_secs(20);
/// How often an unanswered episode request is sent again.
const RESEND: Duration = Duration::from_millis(200);

/// Why a ROS 2 run stopped.
#[derive(Debug, thiserror::Error)]
pub enum Ros2Run {
    /// The ROS 2 side failed.
    #[error(transparent)]
    Ros2(#[from] Ros2Error),
    /// The tree or the observation failed.
    #[error(transparent)]
    Outside(#[from] OutsideError),
    /// The robot never answered an episode request.
    #[error(
        "no robot answered on `{topic}` within {secs:.0} s (is `run-tree serve` running, on domain {domain}?)"
    )]
    NoRobot {
        /// The joint state topic.
        topic: String,
        /// Waited, s.
        secs: f64,
        /// The domain.
        domain: u16,
    },
    /// The robot's observation could not be made (its joint state lacks a joint the scene
    /// names).
    #[error(transparent)]
    Observe(#[from] super::observe::ObserveError),
    /// The robot refused the episode before it began (why, as it said).
    #[error("the robot refused the episode: {0}")]
    Refused(String),
    /// The robot publishes its state but nothing subscribes to a command topic.
    #[error(
        "the robot publishes `{states}` but nothing subscribes to `{topic}` after {secs:.0} s: \
         does the scene's `ros2:` section name the robot's command topic?"
    )]
    NoListener {
        /// The command topic.
        topic: String,
        /// The joint state topic.
        states: String,
        /// Waited, s.
        secs: f64,
    },
}

/// A tree controlling a robot over ROS 2, episode by episode.
pub struct Ros2Control<W: OutsideWorld> {
    run: OutsideRun<W>,
    /// The node: dropped, its participant and every topic below go with it.
    node: Node,
    settings: Ros2Settings,
    domain: u16,
    joint_states: Subscription<JointState>,
    /// The robot's `/clock`, when the scene follows it (`ros2.follow_clock`), and its time at
    /// the last tick.
    clock: Option<(Subscription<Clock>, f64)>,
    verdict: Subscription<Text>,
    episode: Publisher<Text>,
    tree_state: Publisher<Text>,
    command: CommandOut,
    /// The robot's `/tf`, tracked for the observation.
    observer: Observer,
    /// Whether the robot's command subscription has been discovered (once a run).
    heard: bool,
    /// The episode's latest joint state, where a hold keeps the robot.
    last: Option<JointState>,
}

impl<W: OutsideWorld> Ros2Control<W> {
    /// The tree at `tree` against the robot the scene file `scene` describes (its `outside:`
    /// and `ros2:` sections), with `overrides`; its node on the scene's domain.
    pub fn open(tree: &Path, scene: &Path, overrides: &[String]) -> Result<Self, LoadErrors> {
        let mut run = OutsideRun::<W>::open(tree, scene, overrides)?;
        run.keep_tick_log(true);
        let settings = run.view().ros2().cloned().unwrap_or_default();
        let ros = |e: Ros2Error| file_error(scene, e.to_string());
        let domain = settings.domain();
        let mut node = Node::open("arbor_controller", domain, &settings.qos).map_err(ros)?;
        let command = match run.view().level_name() {
            "joint_reference" => {
                CommandOut::Trajectory(node.publisher(&settings.command).map_err(ros)?)
            }
            "task_space" => CommandOut::Twist {
                twist: node.publisher(&settings.command).map_err(ros)?,
                gripper: node.publisher(&settings.gripper).map_err(ros)?,
                grip: -1.0,
            },
            "torque" => CommandOut::Effort {
                effort: node.publisher(&settings.command).map_err(ros)?,
                gripper: node.publisher(&settings.gripper).map_err(ros)?,
                grip: -1.0,
            },
            level => {
                return Err(file_error(
                    scene,
                    format!(
                        "`outside.command.level: {level}` is not spoken over ROS 2; \
                         `joint_reference` (a JointTrajectory) and `task_space` (a \
                         TwistStamped and a gripper command) are"
                    ),
                ));
            }
        };
        Ok(Ros2Control {
            joint_states: node.subscription(&settings.joint_states).map_err(ros)?,
            clock: match settings.follow_clock {
                true => Some((
                    node.subscription(&settings.clock).map_err(ros)?,
                    f64::NEG_INFINITY,
                )),
                false => None,
            },
            observer: Observer::new(
                node.subscription(&settings.tf).map_err(ros)?,
                &run.view().keys(),
            ),
            verdict: node.subscription(&settings.verdict).map_err(ros)?,
            episode: node.publisher(&settings.episode).map_err(ros)?,
            tree_state: node.publisher(&settings.tree_state).map_err(ros)?,
            command,
            node,
            run,
            settings,
            domain,
            heard: false,
            last: None,
        })
    }

    /// The run's episodes so far.
    pub fn outside(&self) -> &OutsideRun<W> {
        &self.run
    }

    /// Runs episode `index` of a run of seed `seed` on the robot: asks it to reset, then ticks
    /// the tree once per joint state until the robot's verdict. A robot that stops answering
    /// fails the episode (and is commanded to hold). An episode the robot refuses, or whose
    /// observation or tree fails, gives no result (the report lists why) and the robot is
    /// commanded to hold; the run goes on. What ends the run is returned: the ROS 2 side
    /// failing, no robot.
    pub fn episode(&mut self, index: usize, seed: u64) -> Result<(), Ros2Run> {
        self.last = None;
        match self.run_episode(index, seed) {
            Err(Ros2Run::Outside(e)) => {
                if let Some(state) = self.last.take() {
                    self.hold(&state)?;
                }
                let why = crate::util::chain(&e);
                tracing::warn!("episode {index}: {why}; the robot was commanded to hold");
                self.run.give_up(index, why);
                Ok(())
            }
            Err(Ros2Run::Refused(why)) => {
                self.run
                    .give_up(index, format!("the robot refused it: {why}"));
                Ok(())
            }
            other => other,
        }
    }

    fn run_episode(&mut self, index: usize, seed: u64) -> Result<(), Ros2Run> {
        self.observer.clear();
        while self.verdict.take()?.is_some() {}
        while self.joint_states.take()?.is_some() {}
        let request = EpisodeRequest::Reset {
            index,
            seed,
            ticks_reported: true,
            blackboard: super::protocol::blackboard_strings(self.run.plan()),
        };
        let text = Text {
            data: serde_json::to_string(&request).expect("a request serialises"),
        };
        // The request is sent again until the robot's first state answers it: the first may
        // go out before discovery has matched the robot's reader. A live robot is asked
        // nothing: its next state starts the episode, whatever its stamp.
        let live = !self.settings.handshake;
        let start = Instant::now();
        let first = loop {
            if !live {
                self.episode.publish(text.clone())?;
            }
            if let Some(js) = self.joint_states.wait(RESEND)?
                && (live || js.header.stamp == Time::default())
            {
                break js;
            }
            while let Some(v) = self.verdict.take()? {
                if let Ok(v) = serde_json::from_str::<VerdictMsg>(&v.data)
                    && v.episode == index
                    && let Some(why) = v.refused
                {
                    return Err(Ros2Run::Refused(why));
                }
            }
            if start.elapsed() > CONNECT {
                return Err(Ros2Run::NoRobot {
                    topic: self.settings.joint_states.clone(),
                    secs: CONNECT.as_secs_f64(),
                    domain: self.domain,
                });
            }
        };
        let mut state = first;
        if !self.heard {
            self.await_listener()?;
            self.heard = true;
            if live {
                // The stream went on while discovery finished: start on its latest state.
                while let Some(js) = self.joint_states.take()? {
                    state = js;
                }
            }
        }
        if let Some((clock, ticked)) = self.clock.as_mut() {
            // The first tick is at the clock's time now: the latest `/clock`, else the first
            // to come. Never the joint state's stamp, which may keep another time (the CI at
            // 5405936 saw a first state before any clock, and the next tick then waited for a
            // clock 400 s ahead).
            *ticked = f64::NEG_INFINITY;
            while let Some(c) = clock.take()? {
                *ticked = c.clock.secs();
            }
            if *ticked == f64::NEG_INFINITY
                && let Some(c) = clock.wait(Duration::from_secs_f64(self.settings.timeout_s))?
            {
                *ticked = c.clock.secs();
                // The tick answers the latest state, not one from before the wait.
                while let Some(js) = self.joint_states.take()? {
                    if live || js.header.stamp == state.header.stamp {
                        state = js;
                    }
                }
            }
        }
        self.last = Some(state.clone());
        let obs = self.observer.observe(&state, &self.settings, true)?;
        self.run.reset(&obs, index, seed)?;
        let mut changes = 0;
        let mut obs = obs;
        let torque = matches!(self.command, CommandOut::Effort { .. });
        let (period, physics) = (self.run.view().period_s(), self.run.view().physics_dt_s());
        // The tree ticks once a control period; at the torque level the joint states come
        // each physics step, and each is answered with torques.
        let mut ticked = state.header.stamp.secs();
        let mut boundary = true;
        loop {
            if !boundary {
                self.effort(&obs, physics)?;
                match self.next(index, &state, 0.5 * physics)? {
                    Next::State(js) => {
                        boundary = js.header.stamp.secs() >= ticked + period - 0.5 * physics;
                        state = js;
                        self.last = Some(state.clone());
                        obs = self.observer.observe(&state, &self.settings, boundary)?;
                        continue;
                    }
                    other => return self.end(other, &state),
                }
            }
            ticked = state.header.stamp.secs();
            let action = self.run.act(&obs)?;
            let tick = self.run.view().ticks().saturating_sub(1);
            let new = self.run.changes_since(changes);
            changes += new.len();
            let status = match self.run.status() {
                Some(Status::Success) => "SUCCESS",
                Some(Status::Failure) => "FAILURE",
                _ => "RUNNING",
            };
            let report = Text {
                data: serde_json::to_string(&TickReport {
                    episode: index,
                    tick,
                    status: status.into(),
                    changes: new,
                })
                .expect("a report serialises"),
            };
            self.send(&state, &action, report)?;
            if torque {
                self.effort(&obs, physics)?;
            }
            if live && status != "RUNNING" {
                // No referee on a live robot: the tree's own status is the verdict, and the
                // robot is left holding where it is. The hold answers each state for half a
                // second more: sent once, it was lost to a command reader matched late (the
                // clean-clone CI at 740cab4, after discovery had seen that reader).
                self.hold(&state)?;
                let until = Instant::now() + super::serve::LINGER;
                while let Some(_) =
                    (self.joint_states).wait(until.saturating_duration_since(Instant::now()))?
                {
                    self.hold(&state)?;
                }
                let detail = format!("the tree's status, {status} (a live robot has no referee)");
                self.run.close(status == "SUCCESS", &detail);
                return Ok(());
            }
            // A quarter period of slack for a live clock's jitter.
            let due = if torque { 0.5 * physics } else { 0.75 * period };
            match self.next(index, &state, due)? {
                Next::State(js) => {
                    boundary = !torque || js.header.stamp.secs() >= ticked + period - 0.5 * physics;
                    state = js;
                    self.last = Some(state.clone());
                    obs = self.observer.observe(&state, &self.settings, boundary)?;
                }
                other => return self.end(other, &state),
            }
        }
    }

    /// Waits until the robot's subscriptions to the command topics have been discovered: a
    /// command published before reaches nobody, and a live robot would miss its first commands
    /// and the hold at the end (as the 2-core CI once saw). A robot that publishes its state but
    /// never subscribes to the commands is refused, naming the topic.
    fn await_listener(&self) -> Result<(), Ros2Run> {
        let start = Instant::now();
        let mut waited = false;
        for topic in self.command.topics() {
            while self.node.subscribers(topic) == 0 {
                if start.elapsed() > CONNECT {
                    return Err(Ros2Run::NoListener {
                        topic: topic.to_owned(),
                        states: self.settings.joint_states.clone(),
                        secs: CONNECT.as_secs_f64(),
                    });
                }
                waited = true;
                std::thread::sleep(Duration::from_millis(5));
            }
        }
        if waited {
            // Discovery's record comes a moment before the writer is matched to the reader.
            std::thread::sleep(Duration::from_millis(50));
        }
        Ok(())
    }

    /// Commands the robot to hold where `state` saw it, at rest; the gripper keeps its last
    /// command.
    fn hold(&self, state: &JointState) -> Result<(), Ros2Error> {
        let joints = self.settings.joints.as_deref();
        self.command.hold(state, joints, self.run.view().period_s())
    }

    /// Ends the episode at the robot's verdict, or as lost (the robot commanded to hold where
    /// `state` saw it).
    fn end(&mut self, next: Next, state: &JointState) -> Result<(), Ros2Run> {
        match next {
            Next::State(_) => unreachable!("a state goes on"),
            Next::Verdict(v) => {
                let detail = format!("{} ({} periods)", v.detail, v.ticks);
                (self.run).close_served(v.success, &detail, &v.violations, &v.serves)?;
            }
            Next::Lost => {
                self.hold(state)?;
                let why = format!(
                    "lost connection: no joint state on `{}` for {:.2} s; the robot was \
                     commanded to hold",
                    self.settings.joint_states, self.settings.timeout_s
                );
                tracing::warn!("{why}");
                self.run.close(false, &why);
            }
        }
        Ok(())
    }

    /// Torque level: the arm's joint torques for `obs`, one physics step on, published.
    fn effort(&mut self, obs: &Observation, physics: f64) -> Result<(), Ros2Run> {
        let tau = self.run.torques_of(obs, physics)?;
        if let CommandOut::Effort { effort, .. } = &self.command {
            effort.publish(Float64MultiArray {
                data: tau,
                ..Default::default()
            })?;
        }
        Ok(())
    }

    /// Tells the robot the run is over.
    pub fn stop(&mut self) -> Result<(), Ros2Run> {
        let text = serde_json::to_string(&EpisodeRequest::Stop).expect("a request serialises");
        self.episode.publish(Text { data: text })?;
        // Delivered before the node goes (see `serve::LINGER`).
        std::thread::sleep(super::serve::LINGER);
        Ok(())
    }

    /// The report of the episodes run, as `run-tree` reports its own.
    pub fn report(&self, seed: u64) -> Report {
        self.run.report(seed)
    }

    /// The next joint state at least `due` s newer than `last`, or the verdict of episode
    /// `index`, waiting up to the timeout.
    fn next(&mut self, index: usize, last: &JointState, due: f64) -> Result<Next, Ros2Run> {
        let deadline = Instant::now() + Duration::from_secs_f64(self.settings.timeout_s);
        if self.clock.is_some() {
            return self.next_on_clock(last, due, deadline);
        }
        loop {
            while let Some(v) = self.verdict.take()? {
                if let Ok(v) = serde_json::from_str::<VerdictMsg>(&v.data)
                    && v.episode == index
                {
                    return Ok(Next::Verdict(v));
                }
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Ok(Next::Lost);
            }
            // One tick a control period of the robot's clock (a physics step at the torque
            // level): a driver publishing faster is sampled.
            if let Some(js) = self.joint_states.wait(left.min(Duration::from_millis(2)))?
                && js.header.stamp.secs() >= last.header.stamp.secs() + due
            {
                return Ok(Next::State(js));
            }
        }
    }

    /// [`Ros2Control::next`] on the robot's `/clock`: the tick comes when the clock has gone
    /// `due` s past the last tick's, on the latest joint state newer than `last` (a driver's
    /// joint states may come at any rate, their stamps late or coarse).
    fn next_on_clock(
        &mut self,
        last: &JointState,
        due: f64,
        deadline: Instant,
    ) -> Result<Next, Ros2Run> {
        let mut newest: Option<JointState> = None;
        loop {
            while let Some(js) = self.joint_states.take()? {
                if js.header.stamp.secs() > last.header.stamp.secs() {
                    newest = Some(js);
                }
            }
            let Some((clock, ticked)) = self.clock.as_mut() else {
                unreachable!("called with a clock");
            };
            let mut now = f64::NEG_INFINITY;
            while let Some(c) = clock.take()? {
                now = now.max(c.clock.secs());
            }
            if newest.is_some() && now >= *ticked + due {
                *ticked = now;
                return Ok(Next::State(newest.take().expect("checked")));
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Ok(Next::Lost);
            }
            if let Some(c) = clock.wait(left.min(Duration::from_millis(2)))? {
                let t = c.clock.secs();
                if newest.is_some() && t >= *ticked + due {
                    *ticked = t;
                    return Ok(Next::State(newest.take().expect("checked")));
                }
            }
        }
    }

    /// Publishes the period's tick report and command, answering `state`: the gripper's
    /// command first, the tick report, then the command the robot steps on.
    fn send(&mut self, state: &JointState, action: &[f64], report: Text) -> Result<(), Ros2Run> {
        let header = Header {
            stamp: state.header.stamp,
            frame_id: String::new(),
        };
        let dt = self.run.view().period_s();
        match &mut self.command {
            CommandOut::Effort { gripper, grip, .. } => {
                *grip = self.run.view().grip_of(action).unwrap_or(-1.0);
                gripper.publish(grip_command(*grip))?;
                self.tree_state.publish(report)?;
            }
            CommandOut::Trajectory(p) => {
                self.tree_state.publish(report)?;
                let n = action.len() / 2;
                let names = (self.settings.joints.clone()).unwrap_or_else(|| state.name.clone());
                p.publish(trajectory(header, names, &action[..n], &action[n..], dt))?;
            }
            CommandOut::Twist {
                twist,
                gripper,
                grip,
            } => {
                let Some((d, r, g)) = self.run.view().displacement_of(action) else {
                    unreachable!("a task-space world gives a displacement");
                };
                *grip = g;
                gripper.publish(grip_command(g))?;
                self.tree_state.publish(report)?;
                let v = |a: [f64; 3]| Vector3 {
                    x: a[0] / dt,
                    y: a[1] / dt,
                    z: a[2] / dt,
                };
                twist.publish(TwistStamped {
                    header,
                    twist: Twist {
                        linear: v(d),
                        angular: v(r),
                    },
                })?;
            }
        }
        Ok(())
    }
}

enum Next {
    State(JointState),
    Verdict(VerdictMsg),
    Lost,
}

/// Why `run-tree TREE --ros2 SCENE` could not run.
#[derive(Debug, thiserror::Error)]
pub enum Ros2Failure {
    /// The tree or the scene cannot run (exit 2).
    #[error("{0}")]
    Load(#[from] LoadErrors),
    /// The run stopped.
    #[error(transparent)]
    Run(#[from] Ros2Run),
}

/// What a run over ROS 2 gives: the report, as `run-tree` reports, and the first finished
/// episode's tick log (JSON lines, as `--tick-log` writes one).
pub struct Ros2Ran {
    /// The report.
    pub report: Report,
    /// The first finished episode's tick log.
    pub tick_log: Option<String>,
}

/// Runs episodes `first..first + count` of a run of seed `seed` of the tree at `tree` against
/// the robot the scene `scene` describes, over ROS 2. `stop` asks the robot to stop serving at
/// the end.
pub fn run_over_ros2(
    tree: &Path,
    scene: &Path,
    overrides: &[String],
    span: (usize, usize, u64),
    stop: bool,
    done: &dyn Fn(bool),
) -> Result<Ros2Ran, Ros2Failure> {
    let (_, kind) = crate::run::plan_tree(tree)?;
    match kind.name() {
        "hockey" => {
            run_kind::<crate::task::ObservedTable>(tree, scene, overrides, span, stop, done)
        }
        "arm" => run_kind::<crate::task::ObservedArm>(tree, scene, overrides, span, stop, done),
        other => Err(Ros2Failure::Load(file_error(
            tree,
            format!("a tree over ROS 2 is built for arm and hockey trees, not `{other}`"),
        ))),
    }
}

fn run_kind<W: OutsideWorld>(
    tree: &Path,
    scene: &Path,
    overrides: &[String],
    (first, count, seed): (usize, usize, u64),
    stop: bool,
    done: &dyn Fn(bool),
) -> Result<Ros2Ran, Ros2Failure> {
    let mut control = Ros2Control::<W>::open(tree, scene, overrides)?;
    for i in first..first + count {
        control.episode(i, seed)?;
        done(
            control
                .outside()
                .episodes()
                .last()
                .is_some_and(|e| e.success),
        );
    }
    if stop {
        control.stop()?;
    }
    Ok(Ros2Ran {
        report: control.report(seed),
        tick_log: control.outside().tick_log_jsonl(0),
    })
}
