//! ONNX policies run with tract: read, checked, typed and optimised once, when the tree is
//! loaded; the model's input and output checked against the leaf's declared observation and
//! action; optional normalisation stats read from `<model>.norm.json` beside it. Both of
//! PyTorch's exporters load: the dynamo one (a symbolic batch size in its value info, weights in
//! a `.onnx.data` sidecar) because the input is pinned to `[1, n]` and value info is ignored, and
//! the TorchScript one.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use tract_onnx::pb;
use tract_onnx::prelude::*;
use tract_onnx::tract_core::internal::{SimplePlan, SimpleState};

/// Why a policy could not be loaded or run. Every message names the model file.
#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    /// The file could not be read.
    #[error("{path}: cannot read the model: {source}")]
    Read {
        /// The model.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is empty.
    #[error("{path}: the model file is empty")]
    Empty {
        /// The model.
        path: PathBuf,
    },
    /// Not a protobuf ONNX model, or a truncated one.
    #[error("{path}: not an ONNX model, or a truncated one: {detail}")]
    NotOnnx {
        /// The model.
        path: PathBuf,
        /// What the decoder said.
        detail: String,
    },
    /// A tensor's external data file is missing.
    #[error(
        "{path}: initializer `{tensor}` keeps its weights in `{location}`, which is missing (looked for {expected})"
    )]
    MissingSidecar {
        /// The model.
        path: PathBuf,
        /// The initializer.
        tensor: String,
        /// The location the model names.
        location: String,
        /// Where it was looked for.
        expected: PathBuf,
    },
    /// An operator tract does not implement.
    #[error("{path}: operator `{op}` (node `{node}`) is not supported by tract")]
    Unsupported {
        /// The model.
        path: PathBuf,
        /// The ONNX op type.
        op: String,
        /// The node's name.
        node: String,
    },
    /// The model's input or output does not fit the leaf (the message starts with the file).
    #[error("{message}")]
    Contract {
        /// The model.
        path: PathBuf,
        /// What does not fit.
        message: String,
    },
    /// The normalisation stats beside the model are unreadable or do not fit.
    #[error("{path}: {message}")]
    Norm {
        /// The stats file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// tract failed to type, optimise or run the model.
    #[error("{path}: {detail}")]
    Tract {
        /// The model.
        path: PathBuf,
        /// tract's error chain.
        detail: String,
    },
}

/// Mean and standard deviation per component.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stats {
    /// Means.
    pub mean: Vec<f32>,
    /// Standard deviations (components with 0 are passed through unscaled).
    pub std: Vec<f32>,
}

/// `<model>.norm.json`: the network sees `(obs − mean) / std` and its output is mapped back by
/// `out · std + mean`.
#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Norm {
    /// Observation stats.
    pub observation: Option<Stats>,
    /// Action stats.
    pub action: Option<Stats>,
}

/// A loaded policy, shared by every episode's leaf.
pub struct OnnxPolicy {
    path: PathBuf,
    plan: Arc<TypedSimplePlan>,
    inputs: usize,
    outputs: usize,
    norm: Norm,
    /// Seconds spent reading, checking, typing and optimising.
    pub load_s: f64,
}

impl std::fmt::Debug for OnnxPolicy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OnnxPolicy")
            .field("path", &self.path)
            .field("inputs", &self.inputs)
            .field("outputs", &self.outputs)
            .finish()
    }
}

/// A dimension as the file declares it: a number or a symbol.
fn dims(t: &pb::TypeProto) -> Option<(i32, Vec<String>)> {
    let pb::type_proto::Value::TensorType(tt) = t.value.as_ref()?;
    let shape = tt.shape.as_ref()?;
    let d = shape
        .dim
        .iter()
        .map(|d| match &d.value {
            Some(pb::tensor_shape_proto::dimension::Value::DimValue(v)) => v.to_string(),
            Some(pb::tensor_shape_proto::dimension::Value::DimParam(s)) => s.clone(),
            None => "?".into(),
        })
        .collect();
    Some((tt.elem_type, d))
}

const ONNX_FLOAT: i32 = 1;

fn describe(elem: i32, d: &[String]) -> String {
    let ty = if elem == ONNX_FLOAT {
        "floats".to_owned()
    } else {
        format!("elements of ONNX type {elem}")
    };
    format!("[{}] {ty}", d.join(", "))
}

/// Checks a declared `[batch, n]` against the width the leaf needs; a symbolic or absent shape
/// is left to tract.
fn check_width(
    path: &Path,
    what: &str,
    t: Option<&pb::TypeProto>,
    want: usize,
    declared: &str,
) -> Result<(), PolicyError> {
    let Some((elem, d)) = t.and_then(dims) else {
        return Ok(());
    };
    let fits = elem == ONNX_FLOAT
        && d.len() == 2
        && d[0].parse::<u64>().map_or(true, |b| b == 1)
        && d[1].parse::<usize>().is_ok_and(|n| n == want);
    if fits {
        return Ok(());
    }
    Err(PolicyError::Contract {
        path: path.to_owned(),
        message: format!(
            "{} {what} {} but {declared} has {want}",
            path.display(),
            describe(elem, &d),
        ),
    })
}

/// Runs tract on a model from the user's files: a malformed one can trip one of tract's own
/// assertions (GatherNd's index check, when the model runs), which must come back as this
/// model's error rather than end the run.
fn guarded<T>(
    path: &Path,
    doing: &str,
    f: impl FnOnce() -> Result<T, PolicyError>,
) -> Result<T, PolicyError> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|panic| {
        let why = panic
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "no message".into());
        Err(PolicyError::Tract {
            path: path.to_owned(),
            detail: format!("tract failed {doing} (it panicked: {why})"),
        })
    })
}

/// The graph's external weights are beside it and its operators are ones tract runs.
fn check_graph(
    path: &Path,
    dir: &Path,
    graph: &pb::GraphProto,
    onnx: &tract_onnx::Onnx,
) -> Result<(), PolicyError> {
    let p = || path.to_owned();
    for t in &graph.initializer {
        if let Some(loc) = t.external_data.iter().find(|e| e.key == "location") {
            let expected = dir.join(&loc.value);
            if !expected.is_file() {
                return Err(PolicyError::MissingSidecar {
                    path: p(),
                    tensor: t.name.clone(),
                    location: loc.value.clone(),
                    expected,
                });
            }
        }
    }
    for (i, n) in graph.node.iter().enumerate() {
        let standard = n.domain.is_empty() || n.domain == "ai.onnx";
        if !standard || !onnx.op_register.0.contains_key(&n.op_type) {
            return Err(PolicyError::Unsupported {
                path: p(),
                op: if standard {
                    n.op_type.clone()
                } else {
                    format!("{}::{}", n.domain, n.op_type)
                },
                node: if n.name.is_empty() {
                    format!("#{i}")
                } else {
                    n.name.clone()
                },
            });
        }
    }
    Ok(())
}

/// The graph has one input of `inputs` floats and an output of `outputs`, as declared.
fn check_io(
    path: &Path,
    graph: &pb::GraphProto,
    inputs: usize,
    observation: &str,
    outputs: usize,
    action: &str,
) -> Result<(), PolicyError> {
    let p = || path.to_owned();
    let init: std::collections::HashSet<&str> =
        graph.initializer.iter().map(|t| t.name.as_str()).collect();
    let real_inputs: Vec<&pb::ValueInfoProto> = graph
        .input
        .iter()
        .filter(|i| !init.contains(i.name.as_str()))
        .collect();
    if real_inputs.len() != 1 || graph.output.is_empty() {
        return Err(PolicyError::Contract {
            path: p(),
            message: format!(
                "{}: a policy has one input and one output; this model has {} inputs and {} outputs",
                path.display(),
                real_inputs.len(),
                graph.output.len()
            ),
        });
    }
    check_width(
        path,
        "takes",
        real_inputs[0].r#type.as_ref(),
        inputs,
        observation,
    )?;
    check_width(
        path,
        "returns",
        graph.output[0].r#type.as_ref(),
        outputs,
        action,
    )?;
    Ok(())
}

/// The model typed for one observation of `inputs` floats, its first output checked to be
/// `outputs` floats, optimised into a plan.
fn compile(
    path: &Path,
    dir: &Path,
    onnx: &tract_onnx::Onnx,
    proto: &pb::ModelProto,
    inputs: usize,
    outputs: usize,
    action: &str,
) -> Result<Arc<TypedSimplePlan>, PolicyError> {
    let p = || path.to_owned();
    let tract_err = |e: TractError| PolicyError::Tract {
        path: p(),
        detail: format!("{e:#}"),
    };
    guarded(path, "loading the model", || {
        let parsed = onnx.parse(proto, dir.to_str()).map_err(tract_err)?;
        if !parsed.unresolved_inputs.is_empty() {
            return Err(PolicyError::Tract {
                path: p(),
                detail: format!("unresolved inputs {:?}", parsed.unresolved_inputs),
            });
        }
        let mut model = parsed
            .model
            .with_input_fact(0, f32::fact([1, inputs]).into())
            .map_err(tract_err)?;
        // Only the first output is the action.
        let first = model.output_outlets().map_err(tract_err)?[0];
        model.select_output_outlets(&[first]).map_err(tract_err)?;
        let typed = model.into_typed().map_err(tract_err)?;
        let out = typed.output_fact(0).map_err(tract_err)?;
        let out_dims: Vec<String> = out.shape.iter().map(|d| d.to_string()).collect();
        if out.datum_type != f32::datum_type()
            || out
                .shape
                .as_concrete()
                .is_none_or(|s| s.iter().product::<usize>() != outputs)
        {
            return Err(PolicyError::Contract {
                path: p(),
                message: format!(
                    "{} returns [{}] {:?} for one observation but {action} has {outputs}",
                    path.display(),
                    out_dims.join(", "),
                    out.datum_type
                ),
            });
        }
        let optimised = typed.into_optimized().map_err(tract_err)?;
        SimplePlan::new(optimised).map_err(tract_err)
    })
}

impl OnnxPolicy {
    /// Loads `path` for an observation of `inputs` floats (`observation` names it in messages)
    /// and an action of `outputs` floats.
    pub fn load(
        path: &Path,
        inputs: usize,
        observation: &str,
        outputs: usize,
        action: &str,
    ) -> Result<OnnxPolicy, PolicyError> {
        let start = Instant::now();
        let p = || path.to_owned();
        // Policies here are kilobytes; external weights (`.onnx.data`) are read by tract apart.
        let bytes = crate::io::read_limited(path, 256 << 20)
            .map_err(|source| PolicyError::Read { path: p(), source })?;
        if bytes.is_empty() {
            return Err(PolicyError::Empty { path: p() });
        }
        let onnx = tract_onnx::onnx().with_ignore_value_info(true);
        let proto =
            onnx.proto_model_for_read(&mut &bytes[..])
                .map_err(|e| PolicyError::NotOnnx {
                    path: p(),
                    detail: format!("{e:#}"),
                })?;
        let Some(graph) = proto.graph.as_ref().filter(|g| !g.node.is_empty()) else {
            return Err(PolicyError::NotOnnx {
                path: p(),
                detail: "it holds no graph".into(),
            });
        };
        let dir = path.parent().unwrap_or(Path::new("."));
        check_graph(path, dir, graph, &onnx)?;
        check_io(path, graph, inputs, observation, outputs, action)?;
        let plan = compile(path, dir, &onnx, &proto, inputs, outputs, action)?;
        let norm = read_norm(path, inputs, outputs)?;
        Ok(OnnxPolicy {
            path: p(),
            plan,
            inputs,
            outputs,
            norm,
            load_s: start.elapsed().as_secs_f64(),
        })
    }

    /// The model file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Observation width.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Action width.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// A fresh execution state (one per leaf instance, reused every tick).
    pub fn session(self: &Arc<Self>) -> Result<PolicySession, PolicyError> {
        let state = SimpleState::new(&self.plan).map_err(|e| PolicyError::Tract {
            path: self.path.clone(),
            detail: format!("{e:#}"),
        })?;
        Ok(PolicySession {
            policy: self.clone(),
            state,
            input: Arc::new(Tensor::zero::<f32>(&[1, self.inputs]).map_err(|e| {
                PolicyError::Tract {
                    path: self.path.clone(),
                    detail: format!("{e:#}"),
                }
            })?),
            action: vec![0.0; self.outputs],
        })
    }
}

fn read_norm(model: &Path, inputs: usize, outputs: usize) -> Result<Norm, PolicyError> {
    let path = model.with_extension("norm.json");
    let text = match crate::io::read_text_limited(&path, 1 << 20) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Norm::default()),
        Err(e) => {
            return Err(PolicyError::Norm {
                message: format!("cannot read: {e}"),
                path,
            });
        }
    };
    let norm: Norm = serde_json::from_str(&text).map_err(|e| PolicyError::Norm {
        message: format!("line {}, column {}: {e}", e.line(), e.column()),
        path: path.clone(),
    })?;
    for (what, s, n) in [
        ("observation", &norm.observation, inputs),
        ("action", &norm.action, outputs),
    ] {
        if let Some(s) = s
            && (s.mean.len() != n || s.std.len() != n)
        {
            return Err(PolicyError::Norm {
                message: format!(
                    "`{what}` has {} means and {} stds, the model {n} components",
                    s.mean.len(),
                    s.std.len()
                ),
                path,
            });
        }
    }
    Ok(norm)
}

/// One leaf's use of a policy: its tract state, its input tensor and an action buffer.
pub struct PolicySession {
    policy: Arc<OnnxPolicy>,
    state: TypedSimpleState,
    /// `[1, inputs]`, refilled in place each run.
    input: Arc<Tensor>,
    action: Vec<f32>,
}

impl PolicySession {
    /// The action for one observation (normalised in and out as the stats say).
    pub fn run(&mut self, obs: &[f32]) -> Result<&[f32], PolicyError> {
        let p = &self.policy;
        let err = |e: TractError| PolicyError::Tract {
            path: p.path.clone(),
            detail: format!("{e:#}"),
        };
        if obs.len() != p.inputs {
            return Err(PolicyError::Tract {
                path: p.path.clone(),
                detail: format!(
                    "an observation of {} values for a model that takes {}",
                    obs.len(),
                    p.inputs
                ),
            });
        }
        // Unique once tract's run has ended; copied only if something still holds it.
        let mut plain = Arc::make_mut(&mut self.input)
            .try_as_plain_ram_mut()
            .map_err(err)?;
        let x = plain.as_slice_mut::<f32>().map_err(err)?;
        x.copy_from_slice(obs);
        if let Some(s) = &p.norm.observation {
            for (i, v) in x.iter_mut().enumerate() {
                if s.std[i] > 0.0 {
                    *v = (*v - s.mean[i]) / s.std[i];
                }
            }
        }
        let input = self.input.clone();
        let state = &mut self.state;
        let out = guarded(&p.path, "running the model", || {
            state.run(tvec![TValue::from_const(input)]).map_err(err)
        })?;
        clear_upper_vector_state();
        let plain = out[0].try_as_plain_ram().map_err(err)?;
        let y = plain.as_slice::<f32>().map_err(err)?;
        for (a, v) in self.action.iter_mut().zip(y.iter()) {
            *a = *v;
        }
        if let Some(s) = &p.norm.action {
            for (i, v) in self.action.iter_mut().enumerate() {
                if s.std[i] > 0.0 {
                    *v = *v * s.std[i] + s.mean[i];
                }
            }
        }
        Ok(&self.action)
    }
}

/// tract's AVX-512 kernels return with the upper vector registers dirty; until they are cleared,
/// every legacy-SSE instruction after them (libm's `sincos` in the forward kinematics is one)
/// pays a false dependency on those registers.
#[inline]
fn clear_upper_vector_state() {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx")]
        fn zeroupper() {
            std::arch::x86_64::_mm256_zeroupper();
        }
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU was just checked to support AVX.
            unsafe { zeroupper() }
        }
    }
}
