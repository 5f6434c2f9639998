//! `arbor._arbor`: the Rust side of the `arbor` Python package. It owns only the crossing:
//! paths and settings in, reports as JSON text, observations as float32 bytes (numpy reads them
//! without a copy per element), and located load errors as `arbor.TreeError`. Every run and
//! every step happens in the `arbor` crate with the GIL released.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use arbor::bt::LoadErrors;
use arbor::learn::Reward;
use arbor::run::{AgentEnv, EnvError, Episodes, RunPlan, Shard, StepOut};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

create_exception!(
    _arbor,
    TreeError,
    PyException,
    "A tree or scene file did not load; `errors` lists each with file, line, column and message."
);
create_exception!(
    _arbor,
    EpisodeError,
    PyRuntimeError,
    "An episode could not run: its scene did not build, or something inside it panicked."
);

fn tree_error(py: Python<'_>, e: &LoadErrors) -> PyErr {
    let text = e
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join("\n");
    let errors = serde_json::to_string(&arbor::run::load_errors_json(e)).unwrap_or_default();
    let err = TreeError::new_err(text);
    let value = err.value(py);
    let _ = value.setattr("errors_json", errors);
    err
}

fn env_error(py: Python<'_>, e: EnvError) -> PyErr {
    match e {
        EnvError::Load(l) => tree_error(py, &l),
        EnvError::Usage(m) => PyValueError::new_err(m),
        EnvError::Episode(x) => EpisodeError::new_err(x.to_string()),
    }
}

/// Checks a tree (or scene) file; the number of nodes (0 for a scene).
#[pyfunction]
fn validate(py: Python<'_>, path: PathBuf) -> PyResult<usize> {
    py.detach(|| arbor::run::validate(&path))
        .map_err(|e| tree_error(py, &e))
}

/// Runs `episodes` of a tree; the report as run-tree's `--json` writes it.
#[pyfunction]
#[pyo3(signature = (path, episodes=1, seed=0, world=Vec::new(), threads=None, shard=None, episode=None, name=None))]
// Python's keyword arguments, one a run-tree flag.
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    path: PathBuf,
    episodes: usize,
    seed: u64,
    world: Vec<String>,
    threads: Option<usize>,
    shard: Option<(usize, usize)>,
    episode: Option<usize>,
    name: Option<PathBuf>,
) -> PyResult<String> {
    let episodes = match (episode, shard) {
        (Some(i), _) => Episodes::One(i),
        (None, Some((k, n))) => Episodes::Shard(Shard::new(k, n, episodes).map_err(|_| {
            PyValueError::new_err(format!(
                "shard ({k}, {n}) is not a shard: give (K, N) with 0 ≤ K < N"
            ))
        })?),
        (None, None) => Episodes::Run(episodes),
    };
    let (plan, reg) = py
        .detach(|| arbor::run::plan_tree(&path))
        .map_err(|e| tree_error(py, &e))?;
    let loaded = py
        .detach(|| arbor::run::load_plan(plan, reg, &world))
        .map_err(|e| tree_error(py, &e))?;
    let mut run = RunPlan::new(name.unwrap_or_else(|| path.clone()));
    run.seed = seed;
    run.episodes = episodes;
    run.threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    run.world = world;
    let outcome = py
        .detach(|| arbor::run::execute(&loaded, &run, &|_| {}))
        .map_err(|e| EpisodeError::new_err(e.to_string()))?;
    Ok(outcome.report.json.to_string())
}

/// Joins shard reports (JSON text each) into the whole run's report (JSON text).
#[pyfunction]
fn merge(reports: Vec<String>) -> PyResult<String> {
    let mut all = Vec::with_capacity(reports.len());
    for (i, r) in reports.iter().enumerate() {
        all.push(
            serde_json::from_str(r)
                .map_err(|e| PyValueError::new_err(format!("report {}: {e}", i + 1)))?,
        );
    }
    let merged = arbor::run::merge(&all).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(merged.json.to_string())
}

/// A loaded tree: its expanded nodes and its text listing.
#[pyclass(module = "arbor._arbor", frozen)]
struct Tree {
    plan: arbor::bt::Plan,
}

#[pymethods]
impl Tree {
    /// The tree, subtrees expanded, one node a line with its ports (`run-tree show`).
    fn show(&self) -> String {
        arbor::bt::export::show(&self.plan)
    }

    /// Every node in pre-order: path, kind, class, file, line, column, ports and children.
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for n in &self.plan.nodes {
            let d = PyDict::new(py);
            d.set_item("path", &n.path)?;
            d.set_item("kind", &n.kind)?;
            d.set_item("label", &n.label)?;
            d.set_item("class", n.class.as_str())?;
            d.set_item("file", n.location.file.display().to_string())?;
            d.set_item("line", n.location.line)?;
            d.set_item("column", n.location.col)?;
            let ports = PyDict::new(py);
            for p in &n.params {
                ports.set_item(&p.name, p.written.to_string())?;
            }
            d.set_item("ports", ports)?;
            d.set_item("children", n.children.clone())?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// The `task:` the tree names (None for an engine-only tree).
    #[getter]
    fn task(&self) -> Option<String> {
        self.plan.task.clone()
    }

    /// The file it was read from.
    #[getter]
    fn file(&self) -> String {
        self.plan.file.display().to_string()
    }

    fn __len__(&self) -> usize {
        self.plan.nodes.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<arbor.Tree {} ({} nodes)>",
            self.plan.file.display(),
            self.plan.nodes.len()
        )
    }
}

/// Loads and checks a tree file.
#[pyfunction]
fn load(py: Python<'_>, path: PathBuf) -> PyResult<Tree> {
    let (plan, _) = py
        .detach(|| arbor::run::plan_tree(&path))
        .map_err(|e| tree_error(py, &e))?;
    Ok(Tree { plan })
}

fn parse_reward(reward: &str) -> PyResult<Reward> {
    Reward::parse(reward).map_err(|e| PyValueError::new_err(e.to_string()))
}

fn obs_bytes<'py>(py: Python<'py>, obs: &[f32]) -> Bound<'py, PyBytes> {
    let mut b = Vec::with_capacity(obs.len() * 4);
    for x in obs {
        b.extend_from_slice(&x.to_le_bytes());
    }
    PyBytes::new(py, &b)
}

fn info<'py>(py: Python<'py>, s: &StepOut) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("subtask", s.subtask.clone())?;
    d.set_item("goal", s.goal)?;
    d.set_item("violations", s.violations.clone())?;
    d.set_item("t_s", s.t_s)?;
    if let Some(e) = &s.end {
        let end = PyDict::new(py);
        end.set_item(
            "ending",
            match e.ending {
                arbor::run::Ending::Tree => "tree",
                arbor::run::Ending::Goal => "goal",
                arbor::run::Ending::Horizon => "horizon",
                arbor::run::Ending::Fault => "fault",
            },
        )?;
        end.set_item("success", e.success)?;
        end.set_item("status", e.status.to_string())?;
        end.set_item("failed", e.failed.clone())?;
        end.set_item("ticks", e.ticks)?;
        end.set_item("sim_s", e.sim_s)?;
        end.set_item("actions_refused", e.actions_refused)?;
        d.set_item("outcome", end)?;
        d.set_item("is_success", e.success)?;
    }
    Ok(d)
}

fn spec_dict<'py>(py: Python<'py>, env: &AgentEnv) -> PyResult<Bound<'py, PyDict>> {
    let s = env.spec();
    let d = PyDict::new(py);
    d.set_item("task", &s.task)?;
    d.set_item("observation", s.observation.clone())?;
    d.set_item("action", s.action.clone())?;
    d.set_item(
        "action_low",
        s.action_range.iter().map(|r| r.0).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "action_high",
        s.action_range.iter().map(|r| r.1).collect::<Vec<_>>(),
    )?;
    d.set_item("choices", s.choices)?;
    d.set_item("agents", s.agents.clone())?;
    d.set_item("control_period_s", s.control_period_s)?;
    Ok(d)
}

fn open_env(path: &Path, world: &[String], reward: Reward) -> Result<AgentEnv, EnvError> {
    AgentEnv::open(path, world, reward)
}

/// One environment: a tree whose `agent` leaves the caller fills.
#[pyclass(module = "arbor._arbor")]
struct Env {
    env: Mutex<AgentEnv>,
}

fn locked<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    // An environment's calls never panic while holding it; a poisoned lock still holds a
    // consistent environment (the episode thread owns the scene).
    m.lock().unwrap_or_else(|p| p.into_inner())
}

#[pymethods]
impl Env {
    #[new]
    #[pyo3(signature = (path, reward="goal", world=Vec::new()))]
    fn new(py: Python<'_>, path: PathBuf, reward: &str, world: Vec<String>) -> PyResult<Env> {
        let reward = parse_reward(reward)?;
        let env = py
            .detach(|| open_env(&path, &world, reward))
            .map_err(|e| env_error(py, e))?;
        Ok(Env {
            env: Mutex::new(env),
        })
    }

    /// What it observes and commands.
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        spec_dict(py, &locked(&self.env))
    }

    /// Episode `index` of a run seeded `seed`; (observation bytes, info).
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: u64,
        index: usize,
    ) -> PyResult<(Bound<'py, PyBytes>, Bound<'py, PyDict>)> {
        let s = py
            .detach(|| locked(&self.env).reset(seed, index))
            .map_err(|e| env_error(py, e))?;
        Ok((obs_bytes(py, &s.obs), info(py, &s)?))
    }

    /// (observation bytes, reward, terminated, truncated, info).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        action: Vec<f32>,
    ) -> PyResult<(Bound<'py, PyBytes>, f64, bool, bool, Bound<'py, PyDict>)> {
        let s = py
            .detach(|| locked(&self.env).step(&action))
            .map_err(|e| env_error(py, e))?;
        Ok((
            obs_bytes(py, &s.obs),
            s.reward,
            s.terminated,
            s.truncated,
            info(py, &s)?,
        ))
    }
}

/// Environments stepped side by side, each on its own thread, auto-reset: environment `i`'s
/// `k`-th episode is episode `k · n + i` of the run seeded `seed` (an episode that ends before
/// its tree ticks an agent leaf is passed over).
#[pyclass(module = "arbor._arbor")]
struct VecEnv {
    inner: Mutex<Envs>,
    num_envs: usize,
}

struct Envs {
    envs: Vec<AgentEnv>,
    seed: u64,
    /// Per environment, the episodes it has started.
    started: Vec<usize>,
}

/// Runs `f` on every environment at once, one thread each (their episodes run on threads of
/// their own; these only hand over and wait), the results in order.
fn each_env<T: Send>(
    envs: &mut [AgentEnv],
    f: impl Fn(usize, &mut AgentEnv) -> Result<T, EnvError> + Sync,
) -> Result<Vec<T>, EnvError> {
    std::thread::scope(|s| {
        let f = &f;
        let handles: Vec<_> = envs
            .iter_mut()
            .enumerate()
            .map(|(i, e)| s.spawn(move || f(i, e)))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err(EnvError::Usage("an environment's call panicked".into()))
                })
            })
            .collect()
    })
}

/// Episodes in a row a vector environment passes over when each ends before its tree ticks an
/// agent leaf (a scripted pick that failed: there is nothing for the agent to do).
const MAX_SKIPPED: usize = 100;

/// Starts environment `i` of `n` on its `k`-th episode (episode k·n + i of the run), or the
/// first after it that reaches an agent's turn; the start and how many episodes it took.
fn start(
    e: &mut AgentEnv,
    seed: u64,
    k: usize,
    i: usize,
    n: usize,
) -> Result<(StepOut, usize), EnvError> {
    for taken in 1..=MAX_SKIPPED {
        let out = e.reset(seed, (k + taken - 1) * n + i)?;
        if out.end.is_none() {
            return Ok((out, taken));
        }
    }
    Err(EnvError::Usage(format!(
        "{MAX_SKIPPED} episodes in a row ended before the tree ticked an agent leaf"
    )))
}

#[pymethods]
impl VecEnv {
    #[new]
    #[pyo3(signature = (path, num_envs, seed=0, reward="goal", world=Vec::new()))]
    fn new(
        py: Python<'_>,
        path: PathBuf,
        num_envs: usize,
        seed: u64,
        reward: &str,
        world: Vec<String>,
    ) -> PyResult<VecEnv> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be at least 1"));
        }
        let reward = parse_reward(reward)?;
        let envs = py
            .detach(|| {
                (0..num_envs)
                    .map(|_| open_env(&path, &world, reward.clone()))
                    .collect::<Result<Vec<_>, _>>()
            })
            .map_err(|e| env_error(py, e))?;
        Ok(VecEnv {
            inner: Mutex::new(Envs {
                envs,
                seed,
                started: vec![0; num_envs],
            }),
            num_envs,
        })
    }

    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        spec_dict(py, &locked(&self.inner).envs[0])
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.num_envs
    }

    /// Starts every environment's next episode, from the seed given (or the one it has);
    /// (observations bytes, infos).
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<(Bound<'py, PyBytes>, Vec<Bound<'py, PyDict>>)> {
        let mut guard = locked(&self.inner);
        let this = &mut *guard;
        if let Some(s) = seed {
            this.seed = s;
            this.started.iter_mut().for_each(|k| *k = 0);
        }
        let (seed, n, started) = (this.seed, this.envs.len(), this.started.clone());
        let outs = py
            .detach(|| each_env(&mut this.envs, |i, e| start(e, seed, started[i], i, n)))
            .map_err(|e| env_error(py, e))?;
        for (k, (_, taken)) in this.started.iter_mut().zip(&outs) {
            *k += taken;
        }
        let outs: Vec<StepOut> = outs.into_iter().map(|(o, _)| o).collect();
        let obs: Vec<f32> = outs.iter().flat_map(|o| o.obs.iter().copied()).collect();
        let infos = outs.iter().map(|o| info(py, o)).collect::<PyResult<_>>()?;
        Ok((obs_bytes(py, &obs), infos))
    }

    /// Steps every environment with its row of `actions` (float32 bytes, n × action width);
    /// an environment whose episode ended starts its next one, its last observation in
    /// `info["terminal_observation"]` (bytes). (observations, rewards, terminated, truncated,
    /// infos).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        actions: &[u8],
    ) -> PyResult<(
        Bound<'py, PyBytes>,
        Vec<f64>,
        Vec<bool>,
        Vec<bool>,
        Vec<Bound<'py, PyDict>>,
    )> {
        let mut guard = locked(&self.inner);
        let this = &mut *guard;
        let n = this.envs.len();
        let width = this.envs[0].spec().action.len();
        if actions.len() != n * width * 4 {
            return Err(PyValueError::new_err(format!(
                "actions must be {n} × {width} float32 ({} bytes), not {} bytes",
                n * width * 4,
                actions.len()
            )));
        }
        let a: Vec<f32> = actions
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        let seed = this.seed;
        let started = this.started.clone();
        let outs = py
            .detach(|| -> Result<Vec<_>, EnvError> {
                // Every episode runs on its own thread: hand each its action, then wait for
                // each, so they step at once with no thread spawned per step.
                for (i, e) in this.envs.iter_mut().enumerate() {
                    e.send(&a[i * width..(i + 1) * width])?;
                }
                let steps: Vec<StepOut> = this
                    .envs
                    .iter_mut()
                    .map(AgentEnv::receive)
                    .collect::<Result<_, _>>()?;
                let ended: Vec<bool> = steps.iter().map(|o| o.terminated || o.truncated).collect();
                let resets = if ended.contains(&true) {
                    each_env(&mut this.envs, |i, e| {
                        ended[i]
                            .then(|| start(e, seed, started[i], i, n))
                            .transpose()
                    })?
                } else {
                    (0..n).map(|_| None).collect()
                };
                Ok(steps.into_iter().zip(resets).collect())
            })
            .map_err(|e| env_error(py, e))?;
        let mut obs = Vec::with_capacity(n * this.envs[0].spec().observation.len());
        let (mut rewards, mut terms, mut truncs, mut infos) = (vec![], vec![], vec![], vec![]);
        for (i, (out, reset)) in outs.iter().enumerate() {
            let d = info(py, out)?;
            rewards.push(out.reward);
            terms.push(out.terminated);
            truncs.push(out.truncated);
            match reset {
                Some((r, taken)) => {
                    this.started[i] += taken;
                    d.set_item("terminal_observation", obs_bytes(py, &out.obs))?;
                    d.set_item("reset_info", info(py, r)?)?;
                    obs.extend_from_slice(&r.obs);
                }
                None => obs.extend_from_slice(&out.obs),
            }
            infos.push(d);
        }
        Ok((obs_bytes(py, &obs), rewards, terms, truncs, infos))
    }
}

/// An ONNX policy run by tract as a `policy` leaf runs it (its `.norm.json` applied): what a
/// policy trained in an agent's slot does once exported, checked from Python.
#[pyclass(module = "arbor._arbor")]
struct Policy {
    session: Mutex<arbor::learn::PolicySession>,
}

#[pymethods]
impl Policy {
    #[new]
    fn new(py: Python<'_>, path: PathBuf, inputs: usize, outputs: usize) -> PyResult<Policy> {
        let load = || -> Result<arbor::learn::PolicySession, arbor::learn::PolicyError> {
            let p = std::sync::Arc::new(arbor::learn::OnnxPolicy::load(
                &path,
                inputs,
                &format!("an observation of {inputs}"),
                outputs,
                &format!("an action of {outputs}"),
            )?);
            p.session()
        };
        let session = py
            .detach(load)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Policy {
            session: Mutex::new(session),
        })
    }

    /// The action for one observation.
    fn act(&self, obs: Vec<f32>) -> PyResult<Vec<f32>> {
        locked(&self.session)
            .run(&obs)
            .map(<[f32]>::to_vec)
            .map_err(|e| EpisodeError::new_err(e.to_string()))
    }
}

/// A tree controlling a world arbor does not simulate (docs/worlds.md): the scene file's
/// `outside:` section maps the world's observations, and each control period `act` ticks the
/// tree once against one observation and gives back the world's action.
#[pyclass(module = "arbor._arbor")]
struct Controller {
    run: Mutex<OutsideAny>,
}

/// An outside run of either kind: an arm tree against an arm world, a hockey tree against a
/// table.
enum OutsideAny {
    Arm(Box<arbor::run::OutsideRun<arbor::task::ObservedArm>>),
    Table(Box<arbor::run::OutsideRun<arbor::task::ObservedTable>>),
}

/// `$body` with `$r` bound to the run, whichever its kind.
macro_rules! each_run {
    ($run:expr, $r:ident => $body:expr) => {
        match $run {
            OutsideAny::Arm($r) => $body,
            OutsideAny::Table($r) => $body,
        }
    };
}

impl OutsideAny {
    fn open(
        tree: &Path,
        scene: &Path,
        world: &[String],
    ) -> Result<OutsideAny, arbor::bt::LoadErrors> {
        use arbor::run::OutsideRun;
        let (_, kind) = arbor::run::plan_tree(tree)?;
        Ok(if kind.name() == "hockey" {
            OutsideAny::Table(Box::new(OutsideRun::open(tree, scene, world)?))
        } else {
            OutsideAny::Arm(Box::new(OutsideRun::open(tree, scene, world)?))
        })
    }
}

fn outside_error(e: arbor::run::OutsideError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

type Obs = std::collections::HashMap<String, Vec<f64>>;

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (tree, scene, world=Vec::new(), tick_log=false))]
    fn new(
        py: Python<'_>,
        tree: PathBuf,
        scene: PathBuf,
        world: Vec<String>,
        tick_log: bool,
    ) -> PyResult<Controller> {
        let mut run = py
            .detach(|| OutsideAny::open(&tree, &scene, &world))
            .map_err(|e| tree_error(py, &e))?;
        each_run!(&mut run, r => r.keep_tick_log(tick_log));
        Ok(Controller {
            run: Mutex::new(run),
        })
    }

    /// The command's level: `task_space` or `torque` (an arm), `joint_reference` (a table).
    fn level(&self) -> String {
        use arbor::run::OutsideWorld;
        each_run!(&*locked(&self.run), r => r.view().level_name().into())
    }

    /// The scene kind: `arm` or `hockey`.
    fn kind(&self) -> String {
        match &*locked(&self.run) {
            OutsideAny::Arm(_) => "arm".into(),
            OutsideAny::Table(_) => "hockey".into(),
        }
    }

    /// The observation keys the scene maps (the only ones `act` reads).
    fn keys(&self) -> Vec<String> {
        use arbor::run::OutsideWorld;
        each_run!(&*locked(&self.run), r => r.view().keys())
    }

    /// Starts episode `episode` (default: the next) at the world's first observation.
    #[pyo3(signature = (obs, seed=0, episode=None))]
    fn reset(&self, py: Python<'_>, obs: Obs, seed: u64, episode: Option<usize>) -> PyResult<()> {
        py.detach(|| {
            each_run!(&mut *locked(&self.run), run => {
                let k = episode.unwrap_or_else(|| run.next_episode());
                run.reset(&obs, k, seed)
            })
        })
        .map_err(outside_error)
    }

    /// One control period: the world's action for its observation.
    fn act(&self, py: Python<'_>, obs: Obs) -> PyResult<Vec<f64>> {
        py.detach(|| each_run!(&mut *locked(&self.run), r => r.act(&obs)))
            .map_err(outside_error)
    }

    /// Torque level: the arm's joint torques for the observation's joint state, one physics
    /// step of `dt_s` on.
    fn torques(&self, py: Python<'_>, obs: Obs, dt_s: f64) -> PyResult<Vec<f64>> {
        py.detach(|| match &mut *locked(&self.run) {
            OutsideAny::Arm(r) => r.torques(&obs, dt_s).map_err(outside_error),
            OutsideAny::Table(_) => Err(PyValueError::new_err(
                "a table's command is its joint reference; it takes no torques from arbor",
            )),
        })
    }

    /// Ends the episode as the world judged it; a tree still running is halted, once.
    /// `violations`: the constraint kinds the world's own functions found violated.
    #[pyo3(signature = (success, detail="the world's success check", violations=Vec::new()))]
    fn close(&self, success: bool, detail: &str, violations: Vec<String>) -> PyResult<()> {
        each_run!(&mut *locked(&self.run), r => r.close_judged(success, detail, &violations))
            .map_err(outside_error)
    }

    /// The tree's status (`running`, `success`, `failure`), or None before the first reset.
    fn status(&self) -> Option<String> {
        each_run!(&*locked(&self.run), r => r.status().map(|s| s.to_string()))
    }

    /// Control periods ticked in this episode.
    fn ticks(&self) -> u64 {
        each_run!(&*locked(&self.run), r => r.view().ticks())
    }

    /// The grip point and the OSC's position goal now, world frame, m (an arm world).
    fn grip_and_goal(&self) -> PyResult<(Vec<f64>, Vec<f64>)> {
        match &*locked(&self.run) {
            OutsideAny::Arm(run) => {
                let v = run.view();
                let p = arbor::task::ArmView::grip_position(v);
                let g = v.goal();
                Ok((vec![p.x, p.y, p.z], vec![g.x, g.y, g.z]))
            }
            OutsideAny::Table(_) => Err(PyValueError::new_err("a table has no grip point")),
        }
    }

    /// A table's view now, table frame: the puck's position and velocity, the mallet's
    /// centre (forward kinematics of the observed joints) and its Cartesian reference, the
    /// joints.
    fn table_view(&self) -> PyResult<std::collections::HashMap<String, Vec<f64>>> {
        use arbor::task::HockeyView;
        match &*locked(&self.run) {
            OutsideAny::Table(run) => {
                let v = run.view();
                let (r, rv) = v.mallet_reference();
                let (q, qd) = v.joints();
                Ok([
                    ("puck_position", v.puck_position().as_slice().to_vec()),
                    ("puck_velocity", v.puck_velocity().as_slice().to_vec()),
                    ("mallet_position", v.mallet_position().as_slice().to_vec()),
                    ("mallet_velocity", v.mallet_velocity().as_slice().to_vec()),
                    ("mallet_reference", vec![r.x, r.y, rv.x, rv.y]),
                    ("joint_positions", q),
                    ("joint_velocities", qd),
                ]
                .into_iter()
                .map(|(k, v)| (k.to_owned(), v))
                .collect())
            }
            OutsideAny::Arm(_) => Err(PyValueError::new_err("an arm world has no table")),
        }
    }

    /// The report of the episodes closed so far, as run-tree's `--json` (text) and its table.
    #[pyo3(signature = (seed=0))]
    fn report(&self, seed: u64) -> (String, String) {
        let r = each_run!(&*locked(&self.run), run => run.report(seed));
        (r.json.to_string(), r.text)
    }

    /// Episode `k`'s tick log as JSON lines, if tick logs were kept.
    fn tick_log(&self, k: usize) -> Option<String> {
        each_run!(&*locked(&self.run), r => r.tick_log_jsonl(k))
    }

    /// Records a dataset frame each control period from the next episode on, as `run-tree
    /// --record` does: the scene's features, the learned leaves' and `features`, the action
    /// and the leaf that acted. With `expert` (a tree file) the frames carry that tree's
    /// action, ticked in shadow (DAgger), and with probability `expert_mix` each period its
    /// command drives the world.
    #[pyo3(signature = (features=Vec::new(), expert=None, expert_mix=0.0))]
    fn record(
        &self,
        py: Python<'_>,
        features: Vec<String>,
        expert: Option<PathBuf>,
        expert_mix: f64,
    ) -> PyResult<()> {
        let x = expert.as_deref().map(|p| (p, expert_mix));
        if x.is_none() && expert_mix != 0.0 {
            return Err(PyValueError::new_err(
                "expert_mix mixes in an expert: give expert=",
            ));
        }
        each_run!(&mut *locked(&self.run), r => r.record(&features, x))
            .map_err(|e| tree_error(py, &e))
    }

    /// Writes the recorded episodes (the successful ones, or `all`) as a LeRobot v3.0 folder,
    /// or one `.npz` if `path` ends in `.npz`; what it wrote, in a line.
    #[pyo3(signature = (path, all=false))]
    fn write_dataset(&self, py: Python<'_>, path: PathBuf, all: bool) -> PyResult<String> {
        let format = if path.extension().is_some_and(|e| e == "npz") {
            arbor::run::DatasetFormat::Npz
        } else {
            arbor::run::DatasetFormat::Lerobot
        };
        py.detach(|| each_run!(&mut *locked(&self.run), r => r.write_dataset(&path, format, all)))
            .map_err(outside_error)
    }
}

#[pymodule]
fn _arbor(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("TreeError", m.py().get_type::<TreeError>())?;
    m.add("EpisodeError", m.py().get_type::<EpisodeError>())?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_class::<Tree>()?;
    m.add_class::<Env>()?;
    m.add_class::<VecEnv>()?;
    m.add_class::<Policy>()?;
    m.add_class::<Controller>()?;
    Ok(())
}
