//! How a scene file's maps are read: an ordered map of named entries, as a scene file writes
//! its objects, tables and fixtures (`objects: { cubeB: {...}, cubeA: {...} }`; the order is the
//! file's, because it is the order in which placements draw from the episode's random stream),
//! and the one-key maps that stand for a choice (`shape: { box: [...] }`).

use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};

/// Entries by name, in the order written; a repeated name is an error.
#[derive(Clone, Debug, PartialEq)]
pub struct Named<T>(pub Vec<(String, T)>);

impl<T> Default for Named<T> {
    fn default() -> Self {
        Named(Vec::new())
    }
}

impl<T> Named<T> {
    /// The entry named `name`.
    pub fn get(&self, name: &str) -> Option<&T> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    /// The entries in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &T)> {
        self.0.iter().map(|(n, v)| (n.as_str(), v))
    }

    /// How many.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// True if there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Named<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Named<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a map from names to entries")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<Named<T>, A::Error> {
                let mut out: Vec<(String, T)> = Vec::new();
                while let Some(k) = m.next_key::<String>()? {
                    if out.iter().any(|(n, _)| *n == k) {
                        return Err(serde::de::Error::custom(format!("`{k}` is named twice")));
                    }
                    let v = m.next_value()?;
                    out.push((k, v));
                }
                Ok(Named(out))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}

/// The one value given, by key, or an error naming what may be given. Two given is usually a
/// layer (a tree's `world:`, a `--world` value) merged into its base's map beside the key it
/// meant to replace; the world's reader then says which layer gave each and how to remove the
/// base's (`box: ~`).
pub(crate) fn one_of<T, const N: usize>(
    all: [(&'static str, Option<T>); N],
    what: &'static str,
) -> Result<T, OneOf> {
    let mut given = all.into_iter().filter_map(|(k, v)| v.map(|v| (k, v)));
    match (given.next(), given.next()) {
        (Some((_, v)), None) => Ok(v),
        (None, _) => Err(OneOf::None { what }),
        (Some((a, _)), Some((b, _))) => Err(OneOf::Two { what, a, b }),
    }
}

/// A map that must give exactly one of its keys (a shape, a fixture, a goal's test) gave none
/// or more than one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OneOf {
    /// None of the keys.
    #[error("give one of {what}")]
    None {
        /// The keys it may give, for the message.
        what: &'static str,
    },
    /// Two (or more) keys.
    #[error("give only one of {what}; found `{a}` and `{b}`: remove one")]
    Two {
        /// The keys it may give.
        what: &'static str,
        /// The first key given.
        a: &'static str,
        /// The second.
        b: &'static str,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_of_takes_the_one_given_and_names_two() {
        assert_eq!(one_of([("a", None), ("b", Some(2))], "`a` or `b`"), Ok(2));
        assert_eq!(
            one_of::<i32, 2>([("a", None), ("b", None)], "`a` or `b`")
                .unwrap_err()
                .to_string(),
            "give one of `a` or `b`"
        );
        let two = one_of([("box", Some(1)), ("sphere", Some(2))], "a shape")
            .unwrap_err()
            .to_string();
        assert!(
            two.contains("found `box` and `sphere`: remove one"),
            "{two}"
        );
    }
}
