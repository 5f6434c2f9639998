//! The span-aware view of a tree file: one pass over saphyr's event stream that records where
//! every key and value starts, keyed by its YAML path (`tree/sequence/1/descend`), and that
//! guards the limits serde_yaml is not trusted with: nesting depth, duplicate keys, alias
//! expansion and document count. It runs before serde_yaml sees the file.

use std::collections::{HashMap, HashSet};

use saphyr_parser::{Event, Parser, Span};

/// Limits on a tree file.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Largest file accepted, in bytes. Default 4 MiB.
    pub max_bytes: usize,
    /// Deepest nesting of YAML collections. Default 100.
    pub max_depth: usize,
    /// Most YAML nodes after alias expansion. Default 100,000.
    pub max_yaml_nodes: usize,
    /// Most tree nodes after subtree expansion. Default 100,000.
    pub max_tree_nodes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_bytes: 4 << 20,
            max_depth: 100,
            max_yaml_nodes: 100_000,
            max_tree_nodes: 100_000,
        }
    }
}

/// A line and column, from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(crate) struct Pos {
    pub(crate) line: usize,
    pub(crate) col: usize,
}

fn pos(span: &Span) -> Pos {
    Pos {
        line: span.start.line(),
        col: span.start.col() + 1,
    }
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct Entry {
    /// Where the key of a map entry starts.
    pub(crate) key: Option<Pos>,
    /// Where the value starts.
    pub(crate) value: Pos,
}

/// Positions of every node of the file by YAML path.
#[derive(Debug, Default)]
pub(crate) struct SpanMap {
    map: HashMap<String, Entry>,
}

impl SpanMap {
    /// Where the value at `path` starts, or its nearest recorded ancestor (values that came
    /// through an alias have no place of their own).
    pub(crate) fn value(&self, path: &str) -> Pos {
        self.lookup(path).value
    }

    /// Where the key of the entry at `path` starts, else where its value does.
    pub(crate) fn key(&self, path: &str) -> Pos {
        let e = self.lookup(path);
        e.key.unwrap_or(e.value)
    }

    /// Where each entry under `prefix` starts (its key, else its value), by path relative to it.
    pub(crate) fn under(&self, prefix: &str) -> Vec<(String, Pos)> {
        let start = format!("{prefix}/");
        self.map
            .iter()
            .filter_map(|(k, e)| {
                let rel = if k == prefix {
                    ""
                } else {
                    k.strip_prefix(&start)?
                };
                Some((rel.to_owned(), e.key.unwrap_or(e.value)))
            })
            .collect()
    }

    /// Where every entry starts (its key, else its value), by path.
    pub(crate) fn all(&self) -> Vec<(String, Pos)> {
        self.map
            .iter()
            .map(|(k, e)| (k.clone(), e.key.unwrap_or(e.value)))
            .collect()
    }

    fn lookup(&self, mut path: &str) -> Entry {
        loop {
            if let Some(e) = self.map.get(path) {
                return *e;
            }
            match path.rfind('/') {
                Some(i) => path = &path[..i],
                None if !path.is_empty() => path = "",
                None => {
                    return Entry {
                        key: None,
                        value: Pos { line: 1, col: 1 },
                    };
                }
            }
        }
    }
}

/// Why the scan stopped.
#[derive(Debug)]
pub(crate) struct ScanFail {
    pub(crate) pos: Pos,
    pub(crate) message: String,
}

enum Kind {
    Seq {
        next: usize,
    },
    Map {
        key: Option<String>,
        seen: HashSet<String>,
    },
}

struct Frame {
    path: String,
    kind: Kind,
    /// The collection's anchor (0: none) and the node count when it opened.
    anchor: usize,
    start: usize,
}

pub(crate) fn join(path: &str, seg: &str) -> String {
    if path.is_empty() {
        seg.to_owned()
    } else {
        format!("{path}/{seg}")
    }
}

/// Scans `src`; an empty document is an error, as is anything over the limits.
pub(crate) fn scan(src: &str, limits: &Limits) -> Result<SpanMap, ScanFail> {
    let mut sc = Scanner {
        limits,
        spans: SpanMap::default(),
        stack: Vec::new(),
        documents: 0,
        nodes: 0,
        anchor_size: HashMap::new(),
        saw_node: false,
    };
    for ev in Parser::new_from_str(src) {
        let (ev, span) = ev.map_err(|e| {
            let m = e.marker();
            ScanFail {
                pos: Pos {
                    line: m.line(),
                    col: m.col() + 1,
                },
                message: format!("YAML syntax error: {}", e.info()),
            }
        })?;
        sc.event(ev, pos(&span))?;
    }
    if !sc.saw_node {
        return Err(ScanFail {
            pos: Pos { line: 1, col: 1 },
            message: "the file is empty; expected a tree file (version, tree, ...)".into(),
        });
    }
    Ok(sc.spans)
}

/// The scan's state between events.
struct Scanner<'l> {
    limits: &'l Limits,
    spans: SpanMap,
    stack: Vec<Frame>,
    documents: usize,
    nodes: usize,
    /// Per anchor: YAML nodes its value expands to, for pricing aliases.
    anchor_size: HashMap<usize, usize>,
    saw_node: bool,
}

fn fail<T>(pos: Pos, message: String) -> Result<T, ScanFail> {
    Err(ScanFail { pos, message })
}

impl Scanner<'_> {
    /// Takes in one event at `p`.
    fn event(&mut self, ev: Event<'_>, p: Pos) -> Result<(), ScanFail> {
        let (is_node, anchor) = match &ev {
            Event::Scalar(_, _, a, _) => (true, *a),
            Event::SequenceStart(a, _) | Event::MappingStart(a, _) => (true, *a),
            Event::Alias(_) => (true, 0),
            _ => (false, 0),
        };
        let mut node_path = None;
        if is_node {
            self.saw_node = true;
            self.nodes += 1;
            match self.node_path(&ev, p)? {
                // A mapping's key: its place is noted, and it opens nothing.
                None => return Ok(()),
                Some(np) => {
                    self.spans.map.entry(np.clone()).or_insert(Entry {
                        key: None,
                        value: p,
                    });
                    node_path = Some(np);
                }
            }
        }
        self.structure(ev, p, node_path, anchor)?;
        if self.nodes > self.limits.max_yaml_nodes {
            return fail(
                p,
                format!(
                    "document expands to more than {} YAML nodes (aliases of aliases?)",
                    self.limits.max_yaml_nodes
                ),
            );
        }
        Ok(())
    }

    /// A node event's path from the enclosing collection; `None` for a mapping's key, whose
    /// place is noted here.
    fn node_path(&mut self, ev: &Event<'_>, p: Pos) -> Result<Option<String>, ScanFail> {
        let Some(frame) = self.stack.last_mut() else {
            return Ok(Some(String::new()));
        };
        match &mut frame.kind {
            Kind::Seq { next } => {
                let np = join(&frame.path, &next.to_string());
                *next += 1;
                Ok(Some(np))
            }
            Kind::Map { key, seen } => match key.take() {
                None => {
                    let Event::Scalar(text, ..) = ev else {
                        return fail(p, "mapping keys must be plain strings".into());
                    };
                    if !seen.insert(text.to_string()) {
                        return fail(p, format!("duplicate key `{text}` in this mapping"));
                    }
                    let k = text.to_string();
                    self.spans.map.insert(
                        join(&frame.path, &k),
                        Entry {
                            key: Some(p),
                            value: p,
                        },
                    );
                    *key = Some(k);
                    Ok(None)
                }
                Some(k) => {
                    let full = join(&frame.path, &k);
                    let e = self.spans.map.entry(full.clone()).or_insert(Entry {
                        key: None,
                        value: p,
                    });
                    e.value = p;
                    Ok(Some(full))
                }
            },
        }
    }

    /// Documents, anchors, aliases and the collections' nesting.
    fn structure(
        &mut self,
        ev: Event<'_>,
        p: Pos,
        node_path: Option<String>,
        anchor: usize,
    ) -> Result<(), ScanFail> {
        match ev {
            Event::DocumentStart(_) => {
                self.documents += 1;
                if self.documents > 1 {
                    return fail(
                        p,
                        "a tree file holds one YAML document; found a second `---`".into(),
                    );
                }
            }
            Event::Scalar(..) if anchor > 0 => {
                self.anchor_size.insert(anchor, 1);
            }
            Event::Alias(id) => {
                // The alias stands for a copy of its anchor's whole value.
                self.nodes += self.anchor_size.get(&id).copied().unwrap_or(1);
            }
            Event::SequenceStart(..) | Event::MappingStart(..) => {
                if self.stack.len() >= self.limits.max_depth {
                    return fail(
                        p,
                        format!("nesting deeper than {} levels", self.limits.max_depth),
                    );
                }
                let kind = if matches!(ev, Event::SequenceStart(..)) {
                    Kind::Seq { next: 0 }
                } else {
                    Kind::Map {
                        key: None,
                        seen: HashSet::new(),
                    }
                };
                self.stack.push(Frame {
                    path: node_path.unwrap_or_default(),
                    kind,
                    anchor,
                    start: self.nodes - 1,
                });
            }
            Event::SequenceEnd | Event::MappingEnd => {
                if let Some(f) = self.stack.pop()
                    && f.anchor > 0
                {
                    self.anchor_size.insert(f.anchor, self.nodes - f.start);
                }
            }
            _ => {}
        }
        Ok(())
    }
}
