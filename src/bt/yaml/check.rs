//! Checking a node against its kind's declaration: literal parameters of the built-in control
//! nodes against their children, required ports, each port's value against its declared type
//! (literal or `{key}` reference).

use serde_yaml::Value as Y;

use super::literal::{article, describe, literal};
use super::parse::{Parser, reference, unquoted_ref};
use super::spans::join;
use crate::bt::doc::{NodeDoc, ParamDoc, ParamValue};
use crate::bt::error::Location;
use crate::bt::nodes::Parallel;
use crate::bt::registry::{Direction, KindSpec, PortSpec, suggest};
use crate::bt::value::Value;

impl Parser<'_> {
    /// Checks the literal parameters of built-in control nodes and decorators against their
    /// children.
    pub(super) fn check_structure(&mut self, node: &NodeDoc, path: &str) {
        let lit = |name: &str| {
            node.params
                .iter()
                .find(|p| p.name == name)
                .and_then(|p| match &p.value {
                    ParamValue::Literal(v) => Some(v.clone()),
                    ParamValue::Ref(_) => None,
                })
        };
        let n = node.children.len();
        let kind = node.kind.as_str();
        let message = match (kind, lit("n"), lit("seconds")) {
            ("parallel", ..) => ["success", "failure"].iter().find_map(|name| match lit(name) {
                Some(Value::Int(t)) => {
                    let r = Parallel::resolve(t, n);
                    (r < 1 || r > n as i64).then(|| format!("parallel `{name}: {t}` needs between 1 and {n} children to decide (it has {n}); use -1 for all"))
                }
                _ => None,
            }),
            ("retry" | "repeat", Some(Value::Int(v)), _) if v < -1 => Some(format!("`{kind}` `n: {v}` must be -1 (forever) or a count of 0 or more")),
            ("timeout" | "delay", _, Some(Value::Float(v))) if !(v.is_finite() && v >= 0.0) => {
                Some(format!("`{kind}` `seconds: {v}` must be a finite number of 0 or more"))
            }
            _ => match lit("rechoose") {
                // The engine's port of every chooser kind (`KindSpec::chooser`).
                Some(Value::Str(r)) if n > 0 && r != "end" && r != "tick" => Some(format!(
                    "`{kind}` `rechoose: {r}` must be `end` (ask when the chosen child finishes) or `tick` (ask every tick)"
                )),
                _ => None,
            },
        };
        if let Some(m) = message {
            self.err(node.location.clone(), Some(path), m);
        }
    }

    pub(super) fn check_required(
        &mut self,
        spec: &KindSpec,
        node: &mut NodeDoc,
        location: &Location,
        path: &str,
        attempted: &[String],
    ) {
        for p in &spec.ports {
            if node.params.iter().any(|q| q.name == p.name) {
                continue;
            }
            if attempted.contains(&p.name) {
                // Given but rejected, and already reported.
                continue;
            }
            match &p.default {
                Some(d) => node.params.push(ParamDoc {
                    name: p.name.clone(),
                    value: ParamValue::Literal(d.clone()),
                    location: location.clone(),
                }),
                None => {
                    let dir = if p.direction == Direction::Out {
                        "output port"
                    } else {
                        "parameter"
                    };
                    self.err(
                        location.clone(),
                        Some(path),
                        format!(
                            "missing {dir} `{}` of `{}` ({}: {})",
                            p.name, spec.name, p.ty, p.description
                        ),
                    );
                }
            }
        }
    }

    /// Parses the parameters in `m`; returns the names given or meant (a typo's suggestion), so
    /// a bad parameter is not reported a second time as missing.
    pub(super) fn params(
        &mut self,
        spec: &KindSpec,
        m: &serde_yaml::Mapping,
        yp: &str,
        path: &str,
        node: &mut NodeDoc,
        structural: &[&str],
    ) -> Vec<String> {
        let mut attempted = Vec::new();
        for (k, v) in self.keys_of(m, yp, Some(path)) {
            if structural.contains(&k) {
                continue;
            }
            let pyp = join(yp, k);
            let Some(port) = spec.find_port(k) else {
                let l = self.loc_key(&pyp);
                let names: Vec<&str> = spec
                    .ports
                    .iter()
                    .map(|p| p.name.as_str())
                    .chain(structural.iter().copied())
                    .collect();
                let meant = suggest(k, names.iter().copied());
                attempted.extend(meant.map(str::to_owned));
                let hint = meant
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default();
                let expected = if names.is_empty() {
                    format!("`{}` takes no parameters", spec.name)
                } else {
                    format!("expected one of: {}", names.join(", "))
                };
                self.err(
                    l,
                    Some(path),
                    format!(
                        "unknown parameter `{k}` of `{}`{hint} ({expected})",
                        spec.name
                    ),
                );
                continue;
            };
            let location = self.loc_value(&pyp);
            attempted.push(k.to_owned());
            if let Some(value) = self.param_value(spec, port, v, &location, path) {
                node.params.push(ParamDoc {
                    name: k.to_owned(),
                    value,
                    location,
                });
            }
        }
        attempted
    }

    pub(super) fn param_value(
        &mut self,
        spec: &KindSpec,
        port: &PortSpec,
        v: &Y,
        location: &Location,
        path: &str,
    ) -> Option<ParamValue> {
        let what = format!("`{}` of `{}`", port.name, spec.name);
        if let Some(s) = v.as_str() {
            match reference(s) {
                Some(Ok(key)) if port.literal_only => {
                    self.err(
                        location.clone(),
                        Some(path),
                        format!(
                            "parameter {what} takes a literal {}, not the reference `{{{key}}}`",
                            port.ty
                        ),
                    );
                    return None;
                }
                Some(Ok(key)) => return Some(ParamValue::Ref(key.to_owned())),
                Some(Err(m)) => {
                    self.err(location.clone(), Some(path), m.to_string());
                    return None;
                }
                None => {}
            }
        }
        if port.direction == Direction::Out {
            let hint = unquoted_ref(v)
                .map(|r| format!(" (quote it: {r})"))
                .unwrap_or_default();
            self.err(
                location.clone(),
                Some(path),
                format!(
                    "output port {what} expects a `{{key}}` reference to write; found {}{hint}",
                    describe(v)
                ),
            );
            return None;
        }
        match literal(v, port.ty) {
            Some(val) => Some(ParamValue::Literal(val)),
            None => {
                let hint = unquoted_ref(v)
                    .map(|r| format!("; an unquoted {{key}} is a YAML map, quote it: {r}"))
                    .unwrap_or_default();
                self.err(
                    location.clone(),
                    Some(path),
                    format!(
                        "parameter {what} expects {}; found {}{hint}",
                        article(port.ty),
                        describe(v)
                    ),
                );
                None
            }
        }
    }
}
