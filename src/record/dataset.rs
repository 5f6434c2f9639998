//! Demonstration datasets: per control step the observation features, the action and the
//! subtask (the leaf that acted), per episode its seed and success. Written as a LeRobot v3.0
//! dataset (no video) so robot-learning tools read it as they are, or as one `.npz` for numpy.
//! Either is written whole or not at all.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::builder::{ListBuilder, StringBuilder};
use arrow_array::{
    ArrayRef, BooleanArray, FixedSizeListArray, Float32Array, Int64Array, RecordBatch, StringArray,
    UInt64Array,
};
use arrow_schema::{DataType, Field, Schema};

/// What every frame of a dataset holds.
#[derive(Clone, Debug, PartialEq)]
pub struct DatasetSpec {
    /// Control rate, Hz.
    pub fps: u32,
    /// LeRobot's `robot_type`, e.g. `sawyer`.
    pub robot_type: String,
    /// Observation features in frame order: name and component names.
    pub features: Vec<(String, Vec<String>)>,
    /// Action component names.
    pub action: Vec<String>,
}

impl DatasetSpec {
    /// Floats in one frame's observation.
    pub fn width(&self) -> usize {
        self.features.iter().map(|(_, c)| c.len()).sum()
    }
}

/// One episode's frames.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EpisodeFrames {
    /// Index in the run.
    pub index: usize,
    /// The episode's seed.
    pub seed: u64,
    /// The task's goal was met.
    pub success: bool,
    /// Simulated time of each frame, s.
    pub t_s: Vec<f32>,
    /// Observations, frame after frame ([`DatasetSpec::width`] floats each).
    pub obs: Vec<f32>,
    /// Actions, frame after frame.
    pub action: Vec<f32>,
    /// Per frame, the path of the leaf that acted.
    pub subtask: Vec<Arc<str>>,
}

impl EpisodeFrames {
    /// Frames recorded.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True if no frame was recorded.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// A dataset could not be written.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    /// A file system operation.
    #[error("{path}: {source}")]
    Io {
        /// Where.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Arrow or Parquet encoding.
    #[error("{path}: {detail}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// What failed.
        detail: String,
    },
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> DatasetError + '_ {
    move |source| DatasetError::Io {
        path: path.to_owned(),
        source,
    }
}

/// The columns of a whole dataset, frames of all episodes in order.
struct Columns {
    /// Per feature, its values (frames × width).
    features: Vec<Vec<f32>>,
    action: Vec<f32>,
    timestamp: Vec<f32>,
    frame_index: Vec<i64>,
    episode_index: Vec<i64>,
    index: Vec<i64>,
    task_index: Vec<i64>,
    tasks: Vec<Arc<str>>,
    /// Per episode: tasks it used, first and end frame.
    episodes: Vec<(Vec<i64>, i64, i64)>,
}

fn columns(spec: &DatasetSpec, episodes: &[EpisodeFrames]) -> Columns {
    let mut task_ids: BTreeMap<Arc<str>, i64> = BTreeMap::new();
    let mut tasks = Vec::new();
    let mut c = Columns {
        features: vec![Vec::new(); spec.features.len()],
        action: Vec::new(),
        timestamp: Vec::new(),
        frame_index: Vec::new(),
        episode_index: Vec::new(),
        index: Vec::new(),
        task_index: Vec::new(),
        tasks: Vec::new(),
        episodes: Vec::new(),
    };
    let width = spec.width();
    for (e, ep) in episodes.iter().enumerate() {
        let from = c.index.len() as i64;
        let mut used = Vec::new();
        for f in 0..ep.len() {
            let mut at = f * width;
            for (k, (_, comps)) in spec.features.iter().enumerate() {
                c.features[k].extend_from_slice(&ep.obs[at..at + comps.len()]);
                at += comps.len();
            }
            let id = *task_ids.entry(ep.subtask[f].clone()).or_insert_with(|| {
                tasks.push(ep.subtask[f].clone());
                tasks.len() as i64 - 1
            });
            if !used.contains(&id) {
                used.push(id);
            }
            c.task_index.push(id);
            c.timestamp.push(ep.t_s[f] - ep.t_s[0]);
            c.frame_index.push(f as i64);
            c.episode_index.push(e as i64);
            c.index.push(c.index.len() as i64);
        }
        c.action.extend_from_slice(&ep.action);
        c.episodes.push((used, from, c.index.len() as i64));
    }
    c.tasks = tasks;
    c
}

fn fixed_list(values: Vec<f32>, n: usize) -> Result<ArrayRef, arrow_schema::ArrowError> {
    let item = Arc::new(Field::new("item", DataType::Float32, true));
    FixedSizeListArray::try_new(item, n as i32, Arc::new(Float32Array::from(values)), None)
        .map(|a| Arc::new(a) as ArrayRef)
}

fn list_type(n: usize) -> DataType {
    DataType::FixedSizeList(
        Arc::new(Field::new("item", DataType::Float32, true)),
        n as i32,
    )
}

fn write_parquet(path: &Path, batch: &RecordBatch) -> Result<(), DatasetError> {
    let enc = |e: String| DatasetError::Encode {
        path: path.to_owned(),
        detail: e,
    };
    let mut bytes = Vec::new();
    let props = parquet::file::properties::WriterProperties::builder()
        .set_compression(parquet::basic::Compression::SNAPPY)
        .build();
    let mut w = parquet::arrow::ArrowWriter::try_new(&mut bytes, batch.schema(), Some(props))
        .map_err(|e| enc(e.to_string()))?;
    w.write(batch).map_err(|e| enc(e.to_string()))?;
    w.close().map_err(|e| enc(e.to_string()))?;
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).map_err(io_err(d))?;
    }
    std::fs::write(path, bytes).map_err(io_err(path))
}

fn batch(
    path: &Path,
    fields: Vec<Field>,
    arrays: Vec<ArrayRef>,
    meta: Option<String>,
) -> Result<RecordBatch, DatasetError> {
    let mut schema = Schema::new(fields);
    if let Some(m) = meta {
        schema = schema.with_metadata(std::collections::HashMap::from([("pandas".to_string(), m)]));
    }
    RecordBatch::try_new(Arc::new(schema), arrays).map_err(|e| DatasetError::Encode {
        path: path.to_owned(),
        detail: e.to_string(),
    })
}

/// Per component: min, max, mean, std (population) and count, as LeRobot's `stats.json` holds.
fn stats(values: &[f32], n: usize) -> serde_json::Value {
    let frames = values.len().checked_div(n).unwrap_or(0);
    let mut min = vec![f64::INFINITY; n];
    let mut max = vec![f64::NEG_INFINITY; n];
    let mut sum = vec![0.0f64; n];
    let mut sq = vec![0.0f64; n];
    for row in values.chunks_exact(n.max(1)) {
        for (k, &v) in row.iter().enumerate() {
            let v = f64::from(v);
            min[k] = min[k].min(v);
            max[k] = max[k].max(v);
            sum[k] += v;
            sq[k] += v * v;
        }
    }
    let f = frames.max(1) as f64;
    let mean: Vec<f64> = sum.iter().map(|s| s / f).collect();
    let std: Vec<f64> = sq
        .iter()
        .zip(&mean)
        .map(|(s, m)| (s / f - m * m).max(0.0).sqrt())
        .collect();
    serde_json::json!({"min": min, "max": max, "mean": mean, "std": std, "count": [frames]})
}

fn int_stats(values: &[i64]) -> serde_json::Value {
    let f: Vec<f32> = values.iter().map(|&v| v as f32).collect();
    stats(&f, 1)
}

const TASKS_PANDAS: &str = r#"{"index_columns": ["task"], "column_indexes": [{"name": null, "field_name": null, "pandas_type": "unicode", "numpy_type": "object", "metadata": {"encoding": "UTF-8"}}], "columns": [{"name": "task_index", "field_name": "task_index", "pandas_type": "int64", "numpy_type": "int64", "metadata": null}, {"name": "task", "field_name": "task", "pandas_type": "unicode", "numpy_type": "object", "metadata": null}], "creator": {"library": "arbor", "version": "0.1.0"}, "pandas_version": "2.2.3"}"#;

/// Writes `episodes` as a LeRobot v3.0 dataset at `dir`, replacing what was there only once the
/// whole dataset is written.
pub fn write_lerobot(
    dir: &Path,
    spec: &DatasetSpec,
    episodes: &[EpisodeFrames],
) -> Result<(), DatasetError> {
    let tmp = sibling(dir, "tmp");
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp).map_err(io_err(&tmp))?;
    }
    let c = columns(spec, episodes);
    write_frames(&tmp, spec, &c)?;
    write_tasks(&tmp, &c)?;
    write_episodes(&tmp, &c, episodes)?;
    write_meta(&tmp, spec, &c, episodes.len())?;
    replace_dir(&tmp, dir)
}

/// `data/chunk-000/file-000.parquet`: one row a frame.
fn write_frames(tmp: &Path, spec: &DatasetSpec, c: &Columns) -> Result<(), DatasetError> {
    let data = tmp.join("data/chunk-000/file-000.parquet");
    let mut fields = Vec::new();
    let mut arrays: Vec<ArrayRef> = Vec::new();
    let enc = |e: String| DatasetError::Encode {
        path: data.clone(),
        detail: e,
    };
    for ((name, comps), values) in spec.features.iter().zip(&c.features) {
        let key = format!("observation.{name}");
        // LeRobot stores a feature of shape [1] as a plain column.
        if comps.len() == 1 {
            fields.push(Field::new(key, DataType::Float32, true));
            arrays.push(Arc::new(Float32Array::from(values.clone())));
        } else {
            fields.push(Field::new(key, list_type(comps.len()), true));
            arrays.push(fixed_list(values.clone(), comps.len()).map_err(|e| enc(e.to_string()))?);
        }
    }
    fields.push(Field::new("action", list_type(spec.action.len()), true));
    arrays.push(fixed_list(c.action.clone(), spec.action.len()).map_err(|e| enc(e.to_string()))?);
    fields.push(Field::new("timestamp", DataType::Float32, true));
    arrays.push(Arc::new(Float32Array::from(c.timestamp.clone())));
    for (name, v) in [
        ("frame_index", &c.frame_index),
        ("episode_index", &c.episode_index),
        ("index", &c.index),
        ("task_index", &c.task_index),
    ] {
        fields.push(Field::new(name, DataType::Int64, true));
        arrays.push(Arc::new(Int64Array::from(v.clone())));
    }
    write_parquet(&data, &batch(&data, fields, arrays, None)?)?;

    Ok(())
}

/// `meta/tasks.parquet`: the subtask labels, indexed by text as pandas writes it.
fn write_tasks(tmp: &Path, c: &Columns) -> Result<(), DatasetError> {
    let tasks_path = tmp.join("meta/tasks.parquet");
    let texts: Vec<&str> = c.tasks.iter().map(|t| &**t).collect();
    write_parquet(
        &tasks_path,
        &batch(
            &tasks_path,
            vec![
                Field::new("task_index", DataType::Int64, true),
                Field::new("task", DataType::Utf8, true),
            ],
            vec![
                Arc::new(Int64Array::from_iter_values(0..c.tasks.len() as i64)),
                Arc::new(StringArray::from(texts)),
            ],
            Some(TASKS_PANDAS.to_string()),
        )?,
    )
}

/// `meta/episodes/chunk-000/file-000.parquet`: one row an episode.
fn write_episodes(tmp: &Path, c: &Columns, episodes: &[EpisodeFrames]) -> Result<(), DatasetError> {
    let ep_path = tmp.join("meta/episodes/chunk-000/file-000.parquet");
    let mut task_lists = ListBuilder::new(StringBuilder::new());
    for (used, _, _) in &c.episodes {
        for &t in used {
            task_lists.values().append_value(&*c.tasks[t as usize]);
        }
        task_lists.append(true);
    }
    let n_ep = episodes.len();
    let zeros = || Arc::new(Int64Array::from(vec![0i64; n_ep])) as ArrayRef;
    let mut ep_fields = vec![
        Field::new("episode_index", DataType::Int64, true),
        Field::new(
            "tasks",
            DataType::List(Arc::new(Field::new("item", DataType::Utf8, true))),
            true,
        ),
        Field::new("length", DataType::Int64, true),
    ];
    let mut ep_arrays: Vec<ArrayRef> = vec![
        Arc::new(Int64Array::from_iter_values(0..n_ep as i64)),
        Arc::new(task_lists.finish()),
        Arc::new(Int64Array::from_iter_values(
            episodes.iter().map(|e| e.len() as i64),
        )),
    ];
    for name in ["data/chunk_index", "data/file_index"] {
        ep_fields.push(Field::new(name, DataType::Int64, true));
        ep_arrays.push(zeros());
    }
    ep_fields.push(Field::new("dataset_from_index", DataType::Int64, true));
    ep_arrays.push(Arc::new(Int64Array::from_iter_values(
        c.episodes.iter().map(|e| e.1),
    )));
    ep_fields.push(Field::new("dataset_to_index", DataType::Int64, true));
    ep_arrays.push(Arc::new(Int64Array::from_iter_values(
        c.episodes.iter().map(|e| e.2),
    )));
    for name in ["meta/episodes/chunk_index", "meta/episodes/file_index"] {
        ep_fields.push(Field::new(name, DataType::Int64, true));
        ep_arrays.push(zeros());
    }
    ep_fields.push(Field::new("run_episode", DataType::Int64, true));
    ep_arrays.push(Arc::new(Int64Array::from_iter_values(
        episodes.iter().map(|e| e.index as i64),
    )));
    ep_fields.push(Field::new("seed", DataType::UInt64, true));
    ep_arrays.push(Arc::new(UInt64Array::from_iter_values(
        episodes.iter().map(|e| e.seed),
    )));
    ep_fields.push(Field::new("success", DataType::Boolean, true));
    ep_arrays.push(Arc::new(BooleanArray::from(
        episodes.iter().map(|e| e.success).collect::<Vec<_>>(),
    )));
    write_parquet(&ep_path, &batch(&ep_path, ep_fields, ep_arrays, None)?)
}

/// `meta/info.json` and `meta/stats.json`.
fn write_meta(
    tmp: &Path,
    spec: &DatasetSpec,
    c: &Columns,
    n_ep: usize,
) -> Result<(), DatasetError> {
    let frames = c.index.len();
    let mut features = serde_json::Map::new();
    let mut all_stats = serde_json::Map::new();
    for ((name, comps), values) in spec.features.iter().zip(&c.features) {
        let key = format!("observation.{name}");
        features.insert(
            key.clone(),
            serde_json::json!({"dtype": "float32", "shape": [comps.len()], "names": comps}),
        );
        all_stats.insert(key, stats(values, comps.len()));
    }
    features.insert(
        "action".into(),
        serde_json::json!({"dtype": "float32", "shape": [spec.action.len()], "names": spec.action}),
    );
    all_stats.insert("action".into(), stats(&c.action, spec.action.len()));
    features.insert(
        "timestamp".into(),
        serde_json::json!({"dtype": "float32", "shape": [1], "names": null}),
    );
    all_stats.insert("timestamp".into(), stats(&c.timestamp, 1));
    for (name, v) in [
        ("frame_index", &c.frame_index),
        ("episode_index", &c.episode_index),
        ("index", &c.index),
        ("task_index", &c.task_index),
    ] {
        features.insert(
            name.into(),
            serde_json::json!({"dtype": "int64", "shape": [1], "names": null}),
        );
        all_stats.insert(name.into(), int_stats(v));
    }
    let info = serde_json::json!({
        "codebase_version": "v3.0",
        "robot_type": spec.robot_type,
        "total_episodes": n_ep,
        "total_frames": frames,
        "total_tasks": c.tasks.len(),
        "chunks_size": 1000,
        "data_files_size_in_mb": 100,
        "video_files_size_in_mb": 200,
        "fps": spec.fps,
        "splits": {"train": format!("0:{n_ep}")},
        "data_path": "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
        "video_path": null,
        "features": features,
    });
    for (name, v) in [
        ("info.json", info),
        ("stats.json", serde_json::Value::Object(all_stats)),
    ] {
        let p = tmp.join("meta").join(name);
        let text = serde_json::to_string_pretty(&v).expect("JSON values serialise");
        std::fs::write(&p, text).map_err(io_err(&p))?;
    }
    Ok(())
}

/// `dir` with `.<name>.<what>-<pid>` beside it.
fn sibling(dir: &Path, what: &str) -> PathBuf {
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "dataset".into());
    dir.with_file_name(format!(".{name}.{what}-{}", std::process::id()))
}

/// Moves the finished `tmp` to `dir`; an old `dir` is moved aside first and removed after.
fn replace_dir(tmp: &Path, dir: &Path) -> Result<(), DatasetError> {
    if dir.exists() {
        let old = sibling(dir, "old");
        std::fs::rename(dir, &old).map_err(io_err(dir))?;
        std::fs::rename(tmp, dir).map_err(io_err(dir))?;
        std::fs::remove_dir_all(&old).map_err(io_err(&old))
    } else {
        if let Some(p) = dir.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(p).map_err(io_err(p))?;
        }
        std::fs::rename(tmp, dir).map_err(io_err(dir))
    }
}

/// One `.npy` array (format 1.0): little-endian `descr`, C order.
fn npy(descr: &str, shape: &[usize], data: &[u8]) -> Vec<u8> {
    let dims = match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {dims}, }}");
    // Magic (6) + version (2) + length (2) + header + '\n' is a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend((header.len() as u16).to_le_bytes());
    out.extend(header.as_bytes());
    out.extend(data);
    out
}

fn le<T: Copy, const N: usize>(v: &[T], f: impl Fn(T) -> [u8; N]) -> Vec<u8> {
    v.iter().flat_map(|&x| f(x)).collect()
}

/// Writes `episodes` as one `.npz` (as `numpy.savez` does): the same columns as the LeRobot
/// dataset, `tasks` as fixed-width unicode, and per episode `episode_seed`, `episode_success`,
/// `episode_length`. Written whole or not at all.
pub fn write_npz(
    path: &Path,
    spec: &DatasetSpec,
    episodes: &[EpisodeFrames],
) -> Result<(), DatasetError> {
    let c = columns(spec, episodes);
    let frames = c.index.len();
    let mut arrays: Vec<(String, Vec<u8>)> = Vec::new();
    for ((name, comps), values) in spec.features.iter().zip(&c.features) {
        arrays.push((
            format!("observation.{name}"),
            npy("<f4", &[frames, comps.len()], &le(values, f32::to_le_bytes)),
        ));
    }
    arrays.push((
        "action".into(),
        npy(
            "<f4",
            &[frames, spec.action.len()],
            &le(&c.action, f32::to_le_bytes),
        ),
    ));
    arrays.push((
        "timestamp".into(),
        npy("<f4", &[frames], &le(&c.timestamp, f32::to_le_bytes)),
    ));
    for (name, v) in [
        ("frame_index", &c.frame_index),
        ("episode_index", &c.episode_index),
        ("index", &c.index),
        ("task_index", &c.task_index),
    ] {
        arrays.push((name.into(), npy("<i8", &[frames], &le(v, i64::to_le_bytes))));
    }
    let width = c
        .tasks
        .iter()
        .map(|t| t.chars().count())
        .max()
        .unwrap_or(1)
        .max(1);
    let mut text = Vec::new();
    for t in &c.tasks {
        let mut chars: Vec<u32> = t.chars().map(u32::from).collect();
        chars.resize(width, 0);
        text.extend(le(&chars, u32::to_le_bytes));
    }
    arrays.push((
        "tasks".into(),
        npy(&format!("<U{width}"), &[c.tasks.len()], &text),
    ));
    let seeds: Vec<u64> = episodes.iter().map(|e| e.seed).collect();
    arrays.push((
        "episode_seed".into(),
        npy("<u8", &[seeds.len()], &le(&seeds, u64::to_le_bytes)),
    ));
    let ok: Vec<u8> = episodes.iter().map(|e| u8::from(e.success)).collect();
    arrays.push(("episode_success".into(), npy("|b1", &[ok.len()], &ok)));
    let lens: Vec<i64> = episodes.iter().map(|e| e.len() as i64).collect();
    arrays.push((
        "episode_length".into(),
        npy("<i8", &[lens.len()], &le(&lens, i64::to_le_bytes)),
    ));

    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut z = zip::ZipWriter::new(&mut buf);
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored)
            .large_file(true);
        for (name, data) in &arrays {
            z.start_file(format!("{name}.npy"), opts)
                .map_err(|e| DatasetError::Encode {
                    path: path.to_owned(),
                    detail: e.to_string(),
                })?;
            std::io::Write::write_all(&mut z, data).map_err(io_err(path))?;
        }
        z.finish().map_err(|e| DatasetError::Encode {
            path: path.to_owned(),
            detail: e.to_string(),
        })?;
    }
    crate::io::write_atomic_unsynced(path, &buf.into_inner()).map_err(io_err(path))
}
