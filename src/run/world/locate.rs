//! Where a tree's world reports an error: at the file, line and column that wrote the field
//! (or `--world`), its path as the user reads it, serde's message with a did-you-mean, a one-key
//! map given two keys by two layers with where each came from, and a tree's `rate_hz` its scene
//! does not tick at.

use super::{Origin, WorldDoc, slash_path};
use crate::bt::{LoadError, LoadErrors, Location, Plan};
use crate::util::FieldError;

impl Origin {
    /// Where it was written, as a message says it: `file:line:col`, or `set by --world`.
    fn at(&self) -> String {
        match self {
            Origin::File(f, line, col) => format!("{}:{line}:{col}", f.display()),
            Origin::Flag => "set by --world".to_owned(),
        }
    }
}

impl WorldDoc {
    pub(super) fn origin(&self, slash: &str) -> Option<Origin> {
        let mut p = slash.to_owned();
        loop {
            if let Some(o) = self.origins.get(&p) {
                return Some(o.clone());
            }
            match p.rfind('/') {
                Some(i) => p.truncate(i),
                None if !p.is_empty() => p.clear(),
                None => return None,
            }
        }
    }

    /// An error about the field at dotted `field` (`robot.osc.kp`), at the place that wrote it.
    pub fn error(&self, field: &str, message: &str) -> LoadError {
        let origin = self.origin(&slash_path(field));
        let flag = matches!(origin, Some(Origin::Flag));
        let (location, name) = match origin {
            Some(Origin::File(f, line, col)) => {
                let name = if f == self.tree {
                    format!("world.{field}")
                } else {
                    field.to_owned()
                };
                (Location { file: f, line, col }, name)
            }
            Some(Origin::Flag) | None => {
                (Location::file(self.tree.clone()), format!("world.{field}"))
            }
        };
        let mut message = if field.is_empty() {
            format!("`world`: {message}")
        } else {
            format!("`{name}`: {message}")
        };
        if flag {
            message.push_str(" (set by --world)");
        }
        LoadError {
            location,
            node_path: None,
            message,
        }
    }

    /// Deserialises the world into `T`; a bad field is reported where it was written, with a
    /// suggestion for a misspelt key.
    pub fn parse<T: serde::de::DeserializeOwned>(&self) -> Result<T, LoadErrors> {
        serde_path_to_error::deserialize(self.value.clone()).map_err(|e| {
            let mut path = e.path().to_string();
            if path == "." {
                path.clear();
            }
            let inner = e.into_inner().to_string();
            let message = self.two_keys(&path, &with_suggestion(&inner));
            // An unknown key is reported where it is written.
            let field = match unknown_name(&inner) {
                Some(k) if inner.starts_with("unknown field") && !path.ends_with(k) => {
                    if path.is_empty() {
                        k.to_owned()
                    } else {
                        format!("{path}.{k}")
                    }
                }
                _ => path,
            };
            LoadErrors(vec![self.error(&field, &message)])
        })
    }

    /// A map of one key given two (`found `all` and `any``, from `OneOf`) by two layers: which
    /// layer wrote each, and how to remove the earlier one where the later is written. Maps
    /// merge key by key, so a tree's `any` lands beside its base scene's `all` instead of
    /// replacing it.
    fn two_keys(&self, field: &str, message: &str) -> String {
        let keys = message.split_once("; found `").and_then(|(head, rest)| {
            let (a, rest) = rest.split_once("` and `")?;
            let (b, _) = rest.split_once('`')?;
            Some((head, a, b))
        });
        let Some((head, a, b)) = keys else {
            return message.to_owned();
        };
        let slash = slash_path(field);
        let at = |k: &str| self.origins.get(&format!("{slash}/{k}")).cloned();
        let (Some(oa), Some(ob)) = (at(a), at(b)) else {
            return message.to_owned();
        };
        let rank = |o: &Origin| match o {
            Origin::File(f, ..) => self.layers.iter().position(|l| l == f).unwrap_or(0),
            Origin::Flag => usize::MAX,
        };
        if rank(&oa) == rank(&ob) {
            return message.to_owned();
        }
        let ((early, eo), (late, lo)) = if rank(&oa) < rank(&ob) {
            ((a, oa), (b, ob))
        } else {
            ((b, ob), (a, oa))
        };
        let remove = match lo {
            Origin::Flag => format!("`--world {field}.{early}=~`"),
            Origin::File(..) => format!("`{early}: ~` beside `{late}`"),
        };
        format!(
            "{head}; found `{early}` ({}) and `{late}` ({}). Maps merge key by key, so `{late}` \
             was added beside the base's `{early}` instead of replacing it: remove that with \
             {remove}",
            eo.at(),
            lo.at()
        )
    }

    /// A tree's `rate_hz:`, where it writes one, is its scene's control rate `control_hz`: the
    /// scene ticks the tree once a control period, so another rate would be silently ignored.
    pub fn check_rate(&self, plan: &Plan, control_hz: f64) -> Result<(), LoadErrors> {
        let Some(at) = plan.docs.first().and_then(|d| d.rate_at.clone()) else {
            return Ok(());
        };
        if (plan.rate_hz - control_hz).abs() <= 1e-9 * control_hz.abs() {
            return Ok(());
        }
        let from =
            (self.origins.get("control_hz")).map_or_else(|| "the default".to_owned(), Origin::at);
        Err(LoadErrors(vec![LoadError {
            location: at,
            node_path: None,
            message: format!(
                "`rate_hz`: the tree says {} Hz, and its scene ticks it once a control period, \
                 at {control_hz} Hz (`control_hz`, {from}); remove `rate_hz`, or set the scene's \
                 rate: `world: {{ control_hz: {} }}`",
                plan.rate_hz, plan.rate_hz
            ),
        }]))
    }

    /// The field errors of a check, each located.
    pub fn field_errors(&self, errors: Vec<FieldError>) -> LoadErrors {
        LoadErrors(
            errors
                .iter()
                .map(|e| self.error(&e.field, &e.message))
                .collect(),
        )
    }
}

/// The name in backquotes that an "unknown field/variant `x`" message is about.
fn unknown_name(message: &str) -> Option<&str> {
    let rest = message
        .strip_prefix("unknown field `")
        .or_else(|| message.strip_prefix("unknown variant `"))?;
    rest.split('`').next()
}

/// serde's "unknown field `kpp`, expected one of `kp`, …" with "; did you mean `kp`?".
fn with_suggestion(message: &str) -> String {
    let Some(name) = unknown_name(message) else {
        return message.to_owned();
    };
    let Some((_, expected)) = message.split_once("expected") else {
        return message.to_owned();
    };
    let candidates: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    match crate::bt::suggest(name, candidates) {
        Some(s) => format!("{message}; did you mean `{s}`?"),
        None => message.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_misspelt_key_gets_a_suggestion() {
        let m = with_suggestion("unknown field `kpp`, expected one of `kp`, `kd`");
        assert!(m.ends_with("did you mean `kp`?"), "{m}");
        assert_eq!(
            with_suggestion("invalid type: string"),
            "invalid type: string"
        );
    }
}
