//! YAML literals as the loader reads them: a value described for "found …" in messages, and
//! literals converted to port values, by a declared type or by inference.

use serde_yaml::Value as Y;

use crate::bt::value::{Value, ValueType};

/// `a`/`an` and a short description of a YAML value, for "found …" in messages.
pub(crate) fn describe(v: &Y) -> String {
    match v {
        Y::Null => "nothing (null)".into(),
        Y::Bool(b) => format!("a bool `{b}`"),
        Y::Number(n) if n.is_i64() || n.is_u64() => format!("an integer `{n}`"),
        Y::Number(n) => format!("a float `{n}`"),
        Y::String(s) => format!("a string `{s}`"),
        Y::Sequence(_) => "a list".into(),
        Y::Mapping(_) => "a map".into(),
        Y::Tagged(t) => format!("a value tagged `{}`", t.tag),
    }
}

pub(crate) fn article(t: ValueType) -> &'static str {
    match t {
        ValueType::Int => "an integer",
        ValueType::Bool => "a bool",
        ValueType::Float => "a float",
        ValueType::Str => "a string",
        ValueType::Vec3 => "a vec3 (a list of 3 numbers)",
        ValueType::List => "a list of numbers",
    }
}

pub(crate) fn numbers(v: &Y) -> Option<Vec<f64>> {
    match v {
        Y::Sequence(s) => s.iter().map(|x| x.as_f64()).collect(),
        _ => None,
    }
}

/// Converts a YAML literal to a port of type `ty`.
pub(crate) fn literal(v: &Y, ty: ValueType) -> Option<Value> {
    Some(match ty {
        ValueType::Bool => Value::Bool(v.as_bool()?),
        ValueType::Int => Value::Int(v.as_i64()?),
        ValueType::Float => Value::Float(v.as_f64()?),
        ValueType::Str => Value::Str(v.as_str()?.to_owned()),
        ValueType::Vec3 => match numbers(v)?.as_slice() {
            [a, b, c] => Value::Vec3([*a, *b, *c]),
            _ => return None,
        },
        ValueType::List => Value::List(numbers(v)?),
    })
}

/// The type a YAML literal has where no port declares one (blackboard, subtree remaps): a list
/// of three numbers is a vec3.
pub(crate) fn infer(v: &Y) -> Option<Value> {
    Some(match v {
        Y::Bool(b) => Value::Bool(*b),
        Y::Number(n) if n.is_i64() => Value::Int(n.as_i64()?),
        Y::Number(n) => Value::Float(n.as_f64()?),
        Y::String(s) => Value::Str(s.clone()),
        Y::Sequence(_) => {
            let l = numbers(v)?;
            if l.len() == 3 {
                Value::Vec3([l[0], l[1], l[2]])
            } else {
                Value::List(l)
            }
        }
        _ => return None,
    })
}
