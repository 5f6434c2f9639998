//! `run-tree`'s arguments, as clap reads them, and the typed run plan they are validated into
//! (a flag that needs another is refused here, so the library sees only runs that make sense).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use arbor::bt::Plan;
use arbor::run::{
    Dagger, DatasetPlan, Episodes, Outputs, Recordings, RunPlan, Shard, TickLogs, Watch,
};
use clap::{Parser, Subcommand, ValueEnum};

#[derive(Parser, Debug)]
#[command(
    name = "run-tree",
    version,
    about = "Load, check, show, export and run arbor behaviour trees"
)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
#[command(
    after_help = "Exit codes: 0 success, 1 the task failed, 2 usage or input error.\nLogs: set RUST_LOG (e.g. RUST_LOG=arbor::bt=trace prints every status change)."
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Option<Command>,
    #[command(flatten)]
    pub(crate) run: RunArgs,
}

#[derive(clap::Args, Debug)]
pub(crate) struct RunArgs {
    /// Tree file to run.
    #[arg(required = true)]
    pub(crate) tree: Option<PathBuf>,
    /// Episodes to run (world tasks), in parallel on all cores.
    #[arg(long, default_value_t = 1)]
    pub(crate) episodes: usize,
    /// Seed of the run; episode i uses a seed derived from it and i.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Run only episode i of the run (reproduces it alone).
    #[arg(long, value_name = "I")]
    pub(crate) episode: Option<usize>,
    /// Threads for parallel episodes (default: all cores).
    #[arg(long)]
    pub(crate) threads: Option<usize>,
    /// Stop after this many ticks if the root is still running (engine-only trees).
    #[arg(long, default_value_t = 100_000)]
    pub(crate) max_ticks: u64,
    /// Write every status change of the first episode as JSON lines (tick, t_s, node, from, to).
    #[arg(long, value_name = "FILE")]
    pub(crate) tick_log: Option<PathBuf>,
    /// Write every status change of the first episode as a Groot2 .btlog file.
    #[arg(long, value_name = "FILE")]
    pub(crate) btlog: Option<PathBuf>,
    /// Override a field of the tree's world (its scene file and `world:`), e.g.
    /// `--world placement.range_m=0.15` or `--world robot.osc.kp=300` (the value is YAML;
    /// `key=~` removes it). Repeatable.
    #[arg(long = "world", value_name = "KEY=VALUE")]
    pub(crate) world: Vec<String>,
    /// Write PNG plots of the first episode (or of --episode I) into this folder.
    #[arg(long, value_name = "DIR")]
    pub(crate) plot: Option<PathBuf>,
    /// Write the run's result as JSON to this file ("-" for stdout).
    #[arg(long, value_name = "FILE")]
    pub(crate) json: Option<PathBuf>,
    /// Write a 3-D MCAP recording (Foxglove, Lichtblick) of chosen episodes into this folder,
    /// one `episode_<i>.mcap` each: episode 0 (or --episode I) unless --mcap-episodes or
    /// --mcap-failed choose.
    #[arg(long, value_name = "DIR")]
    pub(crate) mcap: Option<PathBuf>,
    /// Write a Rerun `.rrd` recording of the same episodes into this folder (a build with
    /// `--features rerun`).
    #[arg(long, value_name = "DIR")]
    pub(crate) rrd: Option<PathBuf>,
    /// Write an HTML replay of the same episodes into this folder, one self-contained
    /// `episode_<i>.html` each (3-D bodies, playhead, the tree's states, the tool against its
    /// target); `episode_0.html#t=2.5` opens paused at 2.5 s.
    #[arg(long, value_name = "DIR")]
    pub(crate) html: Option<PathBuf>,
    /// Serve Groot2's live monitoring (BehaviorTree.CPP's Groot2 publisher protocol, ZeroMQ
    /// REP) on this port while the episodes run, one at a time: the tree, every node's status,
    /// the blackboard. `--groot` alone: port 1667, BT.CPP's default.
    #[arg(long, value_name = "PORT", num_args = 0..=1, default_missing_value = "1667")]
    pub(crate) groot: Option<u16>,
    /// Stream the episodes over the Foxglove WebSocket protocol on this port while they run,
    /// at wall-clock speed, one at a time: the topics of --mcap (open in Foxglove: Open
    /// connection → Foxglove WebSocket, ws://HOST:PORT). `--live` alone: port 8765.
    #[arg(long, value_name = "PORT", num_args = 0..=1, default_missing_value = "8765")]
    pub(crate) live: Option<u16>,
    /// Run each episode at wall-clock speed (a control period takes its simulated time), so
    /// a person can watch it live.
    #[arg(long)]
    pub(crate) realtime: bool,
    /// Episodes to record with --mcap, --rrd or --html, e.g. `0,5`.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub(crate) mcap_episodes: Vec<usize>,
    /// Record the failed episodes with --mcap, --rrd or --html.
    #[arg(long)]
    pub(crate) mcap_failed: bool,
    /// Record a demonstration dataset into this folder: per control step the scene's
    /// observation features, the action and the leaf that acted; only successful episodes
    /// unless --record-all.
    #[arg(long, value_name = "DIR")]
    pub(crate) record: Option<PathBuf>,
    /// Dataset format for --record: a LeRobot v3.0 dataset folder, or one .npz file.
    #[arg(long, value_enum, default_value_t = DatasetFormat::Lerobot)]
    pub(crate) format: DatasetFormat,
    /// Keep failed episodes in the --record dataset too.
    #[arg(long)]
    pub(crate) record_all: bool,
    /// Also record this observation feature in the --record dataset (repeatable), beside the
    /// scene's own and those the tree's learned leaves observe: `--record-feature puck_at_x-0.3`.
    #[arg(long, value_name = "FEATURE")]
    pub(crate) record_feature: Vec<String>,
    /// DAgger: label --record frames with this (scripted) tree's action, ticked in shadow on
    /// the same scene, while the run's tree commands the robot.
    #[arg(long, value_name = "TREE")]
    pub(crate) expert: Option<PathBuf>,
    /// DAgger's β with --expert: the probability, each control period, that the expert's command
    /// drives the robot instead of the run's tree (drawn from the episode's seed). Frames are
    /// labelled with the expert's action either way.
    #[arg(long, value_name = "BETA", default_value_t = 0.0, value_parser = parse_beta)]
    pub(crate) expert_mix: f64,
    /// Run only shard K of N (`--shard 1/4`, counting from 1) of the --episodes: a contiguous
    /// block of them, each with the seed it has in the whole run; `run-tree merge` joins the
    /// shards' --json reports into the whole run's.
    #[arg(long, value_name = "K/N", value_parser = parse_shard, conflicts_with = "episode")]
    pub(crate) shard: Option<(usize, usize)>,
    /// Control a robot over ROS 2 instead of arbor's world: SCENE is the robot's scene file
    /// (`outside:` and `ros2:` sections; docs/ros2.md). Episodes run one after another; the
    /// report, `--json` and `--tick-log` are written as for a run in arbor's world. What needs
    /// arbor's own world (plots, recordings, viewers, threads, shards, an expert) is refused.
    #[arg(long, value_name = "SCENE", conflicts_with_all = [
        "shard", "threads", "btlog", "plot", "mcap", "rrd", "html", "groot", "live", "realtime",
        "mcap_episodes", "mcap_failed", "record", "record_all", "record_feature", "expert",
    ])]
    pub(crate) ros2: Option<PathBuf>,
    /// With --ros2: tell the robot to stop serving when the run ends.
    #[arg(long, requires = "ros2")]
    pub(crate) stop_robot: bool,
}

/// `K/N`, counting from 1, as the 0-based shard and the count.
fn parse_shard(s: &str) -> Result<(usize, usize), FlagError> {
    let bad = || FlagError::Shard(s.to_owned());
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || k > n {
        return Err(bad());
    }
    Ok((k - 1, n))
}

fn parse_beta(s: &str) -> Result<f64, FlagError> {
    match s.parse::<f64>() {
        Ok(b) if (0.0..=1.0).contains(&b) => Ok(b),
        Ok(b) => Err(FlagError::NotProbability(b)),
        Err(_) => Err(FlagError::NotNumber(s.to_owned())),
    }
}

/// A flag's value that is not of its form.
#[derive(Debug, thiserror::Error)]
pub(crate) enum FlagError {
    #[error("`{0}` is not a shard: give K/N with 1 ≤ K ≤ N, e.g. 2/4")]
    Shard(String),
    #[error("{0} is not a probability: give a number from 0 to 1")]
    NotProbability(f64),
    #[error("`{0}` is not a number: give a probability from 0 to 1")]
    NotNumber(String),
    /// A flag given without the one it needs: what it does, and what to give.
    #[error("{0}: give {1} too")]
    Needs(&'static str, &'static str),
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum DatasetFormat {
    /// LeRobot v3.0: meta/info.json, data/chunk-000/file-000.parquet, meta/episodes, tasks, stats.
    Lerobot,
    /// One .npz of the same columns (the --record path is the file).
    Npz,
}

#[derive(Subcommand, Debug)]
pub(crate) enum Command {
    /// Check tree files; print every error found.
    Validate {
        /// Tree files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print the result as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Print a tree, subtrees expanded, one node a line with its ports.
    Show {
        /// Tree file.
        file: PathBuf,
        /// Print Graphviz dot instead of text.
        #[arg(long)]
        dot: bool,
        /// Write to this file instead of stdout.
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// List every registered node kind with its ports.
    Nodes {
        /// Print the manifest as JSON.
        #[arg(long)]
        json: bool,
        /// The world whose leaves to list (none, stack).
        #[arg(long, default_value = "stack")]
        task: String,
    },
    /// Run a tick log's episode again from its header (tree, seed, episode, --world) and say
    /// whether it is identical, tick by tick; exit 1 if not.
    Replay {
        /// A tick log written by `--tick-log`.
        log: PathBuf,
    },
    /// Report the first tick, node and quantity where two tick logs part ways; exit 1 if they do.
    Diff {
        /// First log.
        a: PathBuf,
        /// Second log.
        b: PathBuf,
    },
    /// Join the --json reports of every shard of one run (`--shard K/N`) into the report of the
    /// whole run: the same successes, subtasks, failed episodes and mean simulated time; the
    /// wall time is the longest shard's. Exit 1 if an episode failed, as the run would.
    Merge {
        /// The shards' reports, in any order.
        #[arg(required = true)]
        reports: Vec<PathBuf>,
        /// Write the merged JSON here ("-" for stdout); the table goes to stdout either way.
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// Serve a scene's world as a ROS 2 robot (joint states, /tf, /clock; it executes the
    /// commands), episode by episode as a controller asks, until it says stop.
    Serve {
        /// Scene file (its `ros2:` section, or the defaults).
        scene: PathBuf,
        /// Over ROS 2 (DDS); the only transport.
        #[arg(long, required = true)]
        ros2: bool,
        /// Stop after this many episodes have been judged.
        #[arg(long)]
        episodes: Option<usize>,
        /// Stop when nothing comes from the controller for this long, s.
        #[arg(long, default_value_t = 60.0)]
        idle_s: f64,
        /// Override a field of the scene (as `run-tree --world`). Repeatable.
        #[arg(long = "world", value_name = "KEY=VALUE")]
        world: Vec<String>,
    },
    /// Write a tree in another tool's format.
    Export {
        /// Tree file.
        file: PathBuf,
        /// Target format.
        #[arg(long, value_enum)]
        to: ExportFormat,
        /// Write to this file instead of stdout.
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum ExportFormat {
    /// BehaviorTree.CPP 4 XML (opens in Groot2).
    Btcpp,
}

impl RunArgs {
    /// The run plan these arguments ask for, or the flag given without the one it needs; the
    /// `--expert` tree, once loaded, goes in with [`with_expert`].
    pub(crate) fn run_plan(&self, file: &Path) -> Result<RunPlan, FlagError> {
        let args = self;
        let needs = |flag: &'static str, what: &'static str| Err(FlagError::Needs(flag, what));
        if args.record.is_none() {
            if args.expert.is_some() {
                return needs("--expert labels a dataset", "--record DIR");
            }
            if !args.record_feature.is_empty() {
                return needs("--record-feature adds to a dataset", "--record DIR");
            }
            if args.record_all {
                return needs(
                    "--record-all keeps failed episodes in a dataset",
                    "--record DIR",
                );
            }
        }
        if args.expert_mix > 0.0 && args.expert.is_none() {
            return needs(
                "--expert-mix mixes in the expert's command",
                "--expert TREE",
            );
        }
        let recorded = args.mcap.is_some() || args.rrd.is_some() || args.html.is_some();
        if !recorded && (!args.mcap_episodes.is_empty() || args.mcap_failed) {
            return needs(
                "--mcap-episodes and --mcap-failed choose episodes to record",
                "--mcap, --rrd or --html DIR",
            );
        }
        let episodes = match (args.episode, args.shard) {
            (Some(i), _) => Episodes::One(i),
            (None, Some((k, n))) => Episodes::Shard(
                Shard::new(k, n, args.episodes)
                    .map_err(|_| FlagError::Shard(format!("{}/{n}", k + 1)))?,
            ),
            (None, None) => Episodes::Run(args.episodes),
        };
        let dataset = args.record.as_ref().map(|path| DatasetPlan {
            path: path.clone(),
            format: match args.format {
                DatasetFormat::Lerobot => arbor::run::DatasetFormat::Lerobot,
                DatasetFormat::Npz => arbor::run::DatasetFormat::Npz,
            },
            all: args.record_all,
            features: args.record_feature.clone(),
            expert: None,
        });
        let recordings = recorded.then(|| Recordings {
            mcap: args.mcap.clone(),
            rrd: args.rrd.clone(),
            html: args.html.clone(),
            episodes: args.mcap_episodes.clone(),
            failed: args.mcap_failed,
        });
        Ok(RunPlan {
            tree: file.to_path_buf(),
            seed: args.seed,
            episodes,
            threads: args
                .threads
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
            world: args.world.clone(),
            max_ticks: args.max_ticks,
            watch: Watch {
                groot: args.groot,
                live: args.live,
                realtime: args.realtime,
            },
            outputs: Outputs {
                tick_log: TickLogs {
                    jsonl: args.tick_log.clone(),
                    btlog: args.btlog.clone(),
                },
                plot: args.plot.clone(),
                recordings,
                dataset,
            },
            stop: None,
        })
    }
}

/// `run` with the DAgger expert `plan` labelling its dataset (β from `--expert-mix`).
pub(crate) fn with_expert(mut run: RunPlan, args: &RunArgs, plan: Arc<Plan>) -> RunPlan {
    if let Some(d) = run.outputs.dataset.as_mut() {
        d.expert = Some(Dagger {
            plan,
            mix: args.expert_mix,
        });
    }
    run
}
