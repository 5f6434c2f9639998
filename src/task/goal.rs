//! The goal of an arm scene, as its file writes it: a condition built from the same tests the
//! trees' condition leaves make (`on_top`, `touching`, `holding`, `in_region`, `lifted`,
//! `upright`) joined
//! by `all`, `any` and `not`, and a hold time: the referee checks it once the tree has
//! succeeded, then at every control period of the hold. Object names may be blackboard keys
//! (`"{source}"`), resolved against the tree's initial blackboard before the run.

use std::fmt;

use super::arm::ArmTruth;

fn default_lift() -> f64 {
    0.05
}

fn default_upright() -> f64 {
    0.1
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectOn {
    object: String,
    on: String,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectWith {
    object: String,
    with: String,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectOnly {
    object: String,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectRegion {
    object: String,
    region: String,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectHeight {
    object: String,
    #[serde(default = "default_lift")]
    height: f64,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectTilt {
    object: String,
    #[serde(default = "default_upright")]
    tolerance_rad: f64,
}

/// A condition as a file writes it, `{on_top: {object, on}}`: serde_yaml 0.9 reads enums only
/// from YAML tags, so the one-key map is read as this and converted.
#[derive(Clone, Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ConditionSpec {
    on_top: Option<ObjectOn>,
    touching: Option<ObjectWith>,
    holding: Option<ObjectOnly>,
    in_region: Option<ObjectRegion>,
    lifted: Option<ObjectHeight>,
    upright: Option<ObjectTilt>,
    all: Option<Vec<Condition>>,
    any: Option<Vec<Condition>>,
    not: Option<Box<Condition>>,
}

impl TryFrom<ConditionSpec> for Condition {
    type Error = super::named::OneOf;
    fn try_from(s: ConditionSpec) -> Result<Condition, super::named::OneOf> {
        super::named::one_of(
            [
                (
                    "on_top",
                    s.on_top.map(|a| Condition::OnTop {
                        object: a.object,
                        on: a.on,
                    }),
                ),
                (
                    "touching",
                    s.touching.map(|a| Condition::Touching {
                        object: a.object,
                        with: a.with,
                    }),
                ),
                (
                    "holding",
                    s.holding.map(|a| Condition::Holding { object: a.object }),
                ),
                (
                    "in_region",
                    s.in_region.map(|a| Condition::InRegion {
                        object: a.object,
                        region: a.region,
                    }),
                ),
                (
                    "lifted",
                    s.lifted.map(|a| Condition::Lifted {
                        object: a.object,
                        height: a.height,
                    }),
                ),
                (
                    "upright",
                    s.upright.map(|a| Condition::Upright {
                        object: a.object,
                        tolerance_rad: a.tolerance_rad,
                    }),
                ),
                ("all", s.all.map(Condition::All)),
                ("any", s.any.map(Condition::Any)),
                ("not", s.not.map(Condition::Not)),
            ],
            "`on_top`, `touching`, `holding`, `in_region`, `lifted`, `upright`, `all`, `any` or \
             `not`",
        )
    }
}

/// A test of the scene's state.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(try_from = "ConditionSpec")]
pub enum Condition {
    /// `object` rests on `on`: touching it, centred over its top face, at the stacked height.
    OnTop {
        /// The upper object.
        object: String,
        /// The lower object.
        on: String,
    },
    /// `object` and `with` are in contact (within the 1 mm the world counts as touching).
    Touching {
        /// One object.
        object: String,
        /// The other (an object or a fixture).
        with: String,
    },
    /// Both pads touch `object`.
    Holding {
        /// The object.
        object: String,
    },
    /// `object`'s centre is inside the named region of the scene.
    InRegion {
        /// The object.
        object: String,
        /// A region of the scene's `regions:` (or a bin's own region).
        region: String,
    },
    /// `object`'s centre is at least `height` above where it rests on the table.
    Lifted {
        /// The object.
        object: String,
        /// Height above its resting height, m. Default 0.05.
        height: f64,
    },
    /// `object`'s own z axis is within `tolerance_rad` of the vertical.
    Upright {
        /// The object.
        object: String,
        /// Largest tilt, rad. Default 0.1.
        tolerance_rad: f64,
    },
    /// Every condition holds.
    All(Vec<Condition>),
    /// At least one condition holds.
    Any(Vec<Condition>),
    /// The condition does not hold.
    Not(Box<Condition>),
}

impl fmt::Display for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |f: &mut fmt::Formatter<'_>, name: &str, cs: &[Condition]| {
            write!(f, "{name}(")?;
            for (i, c) in cs.iter().enumerate() {
                if i > 0 {
                    f.write_str(", ")?;
                }
                write!(f, "{c}")?;
            }
            f.write_str(")")
        };
        match self {
            Condition::OnTop { object, on } => write!(f, "on_top({object}, on: {on})"),
            Condition::Touching { object, with } => write!(f, "touching({object}, with: {with})"),
            Condition::Holding { object } => write!(f, "holding({object})"),
            Condition::InRegion { object, region } => {
                write!(f, "in_region({object}, region: {region})")
            }
            Condition::Lifted { object, height } => write!(f, "lifted({object}, height: {height})"),
            Condition::Upright {
                object,
                tolerance_rad,
            } => write!(f, "upright({object}, tolerance_rad: {tolerance_rad})"),
            Condition::All(cs) => list(f, "all", cs),
            Condition::Any(cs) => list(f, "any", cs),
            Condition::Not(c) => write!(f, "not({c})"),
        }
    }
}

/// A goal's `{key}` the tree's blackboard does not give as a string.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{{{0}}}`: the tree's blackboard has no string `{0}` to name an object")]
pub struct Unresolved(pub String);

/// Resolves one name: `{key}` is looked up, anything else is itself.
fn resolve_name(name: &str, lookup: &dyn Fn(&str) -> Option<String>) -> Result<String, Unresolved> {
    match name.strip_prefix('{').and_then(|n| n.strip_suffix('}')) {
        Some(key) => lookup(key).ok_or_else(|| Unresolved(key.to_owned())),
        None => Ok(name.to_owned()),
    }
}

impl Condition {
    /// The same condition with every `{key}` replaced by the blackboard's value.
    pub fn resolve(
        &self,
        lookup: &dyn Fn(&str) -> Option<String>,
    ) -> Result<Condition, Unresolved> {
        let r = |n: &str| resolve_name(n, lookup);
        let all = |cs: &[Condition]| -> Result<Vec<Condition>, Unresolved> {
            cs.iter().map(|c| c.resolve(lookup)).collect()
        };
        Ok(match self {
            Condition::OnTop { object, on } => Condition::OnTop {
                object: r(object)?,
                on: r(on)?,
            },
            Condition::Touching { object, with } => Condition::Touching {
                object: r(object)?,
                with: r(with)?,
            },
            Condition::Holding { object } => Condition::Holding { object: r(object)? },
            Condition::InRegion { object, region } => Condition::InRegion {
                object: r(object)?,
                region: r(region)?,
            },
            Condition::Lifted { object, height } => Condition::Lifted {
                object: r(object)?,
                height: *height,
            },
            Condition::Upright {
                object,
                tolerance_rad,
            } => Condition::Upright {
                object: r(object)?,
                tolerance_rad: *tolerance_rad,
            },
            Condition::All(cs) => Condition::All(all(cs)?),
            Condition::Any(cs) => Condition::Any(all(cs)?),
            Condition::Not(c) => Condition::Not(Box::new(c.resolve(lookup)?)),
        })
    }

    /// Every object and region name the condition reads, for checking them against the scene.
    pub fn names(&self, objects: &mut Vec<String>, regions: &mut Vec<String>) {
        match self {
            Condition::OnTop { object, on } => objects.extend([object.clone(), on.clone()]),
            Condition::Touching { object, with } => objects.extend([object.clone(), with.clone()]),
            Condition::Holding { object }
            | Condition::Lifted { object, .. }
            | Condition::Upright { object, .. } => objects.push(object.clone()),
            Condition::InRegion { object, region } => {
                objects.push(object.clone());
                regions.push(region.clone());
            }
            Condition::All(cs) | Condition::Any(cs) => {
                cs.iter().for_each(|c| c.names(objects, regions))
            }
            Condition::Not(c) => c.names(objects, regions),
        }
    }

    /// Checks the numbers in the condition.
    pub fn check(&self, c: &mut crate::util::Checker) {
        match self {
            Condition::Lifted { height, .. } => c.non_negative("height", *height),
            Condition::Upright { tolerance_rad, .. } => c.positive("tolerance_rad", *tolerance_rad),
            Condition::All(cs) if cs.is_empty() => c.fail(
                "all",
                "an empty `all` always holds, so a tree that does nothing would succeed; \
                 give it at least one condition",
            ),
            Condition::Any(cs) if cs.is_empty() => c.fail(
                "any",
                "an empty `any` never holds, so no episode could succeed; give it at least one \
                 condition",
            ),
            Condition::All(cs) | Condition::Any(cs) => {
                for (i, x) in cs.iter().enumerate() {
                    c.under(&format!("{i}"), |c| x.check(c));
                }
            }
            Condition::Not(x) => x.check(c),
            _ => {}
        }
    }

    /// Whether the condition holds in the true world `env` now (the referee's question).
    pub fn holds(&self, env: &ArmTruth<'_>) -> bool {
        self.why_not(env).is_none()
    }

    /// `None` if the condition holds; else the part that is false (for `all`, the first false
    /// member; for `any` and `not`, the whole).
    pub fn why_not(&self, env: &ArmTruth<'_>) -> Option<String> {
        let leaf = |ok: bool| (!ok).then(|| self.to_string());
        match self {
            Condition::OnTop { object, on } => leaf(env.on_top(object, on)),
            Condition::Touching { object, with } => leaf(env.touching(object, with)),
            Condition::Holding { object } => leaf(env.holding(object)),
            Condition::InRegion { object, region } => leaf(env.in_region(object, region)),
            Condition::Lifted { object, height } => leaf(env.lifted(object, *height)),
            Condition::Upright {
                object,
                tolerance_rad,
            } => leaf(env.upright(object, *tolerance_rad)),
            Condition::All(cs) => cs.iter().find_map(|c| c.why_not(env)),
            Condition::Any(cs) => leaf(cs.iter().any(|c| c.holds(env))),
            Condition::Not(c) => leaf(!c.holds(env)),
        }
    }

    /// Each test of the condition with its value now, e.g. `on_top(cubeA, on: cubeB)=true`.
    pub fn detail(&self, env: &ArmTruth<'_>, out: &mut Vec<String>) {
        match self {
            Condition::All(cs) | Condition::Any(cs) => cs.iter().for_each(|c| c.detail(env, out)),
            Condition::Not(c) => c.detail(env, out),
            _ => out.push(format!("{self}={}", self.holds(env))),
        }
    }
}

fn default_release() -> bool {
    true
}

/// What counts as success in an arm scene.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Goal {
    /// The condition that must hold once the tree has succeeded. None: the tree's Success is
    /// the task's.
    #[serde(default)]
    pub condition: Option<Condition>,
    /// How long the condition must go on holding after the tree ends, s (checked every
    /// control period). Default 0.
    #[serde(default)]
    pub hold_s: f64,
    /// During the hold the arm stands still with its gripper open (true, the default: what was
    /// placed must stay without help) or keeps the gripper as the tree left it (false).
    #[serde(default = "default_release")]
    pub release: bool,
}

impl Default for Goal {
    fn default() -> Self {
        Goal {
            condition: None,
            hold_s: 0.0,
            release: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn condition(yaml: &str) -> Condition {
        serde_yaml::from_str(yaml).unwrap()
    }

    #[test]
    fn blackboard_keys_resolve_and_a_missing_one_names_itself() {
        let c = condition(
            "all: [{on_top: {object: '{source}', on: cubeB}}, {not: {holding: {object: '{source}'}}}]",
        );
        let lookup = |k: &str| (k == "source").then(|| "cubeA".to_owned());
        let r = c.resolve(&lookup).unwrap();
        let (mut objects, mut regions) = (Vec::new(), Vec::new());
        r.names(&mut objects, &mut regions);
        assert_eq!(objects, ["cubeA", "cubeB", "cubeA"]);
        let e = condition("holding: {object: '{target}'}")
            .resolve(&lookup)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "`{target}`: the tree's blackboard has no string `target` to name an object"
        );
    }

    #[test]
    fn a_test_written_twice_in_one_map_names_both() {
        let e = serde_yaml::from_str::<Condition>("{holding: {object: a}, lifted: {object: a}}")
            .unwrap_err()
            .to_string();
        assert!(e.contains("found `holding` and `lifted`"), "{e}");
        let e = serde_yaml::from_str::<Condition>("{}")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("give one of"), "{e}");
    }
}
