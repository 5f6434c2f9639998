//! Small helpers every layer may use: the stable hash of float vectors that tick logs compare,
//! and the value checks of configuration structs (every field finite and in its range, the
//! error naming the field's path).

/// FNV-1a over the bit patterns of `values`: a stable hash (same build, same input, same
/// value) of a vector of floats, for comparing runs tick by tick.
pub fn hash_f64s(values: impl IntoIterator<Item = f64>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        for b in v.to_bits().to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// A value of a configuration that is out of its range: the field's dotted path
/// (`robot.osc.kp`, `objects.cubeA.mass_kg`) and what was expected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{field}`: {message}")]
pub struct FieldError {
    /// Dotted path of the field.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// Collects range checks of a configuration, field by field, under a path prefix.
#[derive(Debug, Default)]
pub struct Checker {
    prefix: String,
    /// The failures, in the order checked.
    pub errors: Vec<FieldError>,
}

impl Checker {
    /// A checker whose fields are named under `prefix` (empty: at the top).
    pub fn new(prefix: &str) -> Checker {
        Checker {
            prefix: prefix.to_owned(),
            errors: Vec::new(),
        }
    }

    /// The path of `field` under this checker's prefix.
    pub fn path(&self, field: &str) -> String {
        match (self.prefix.is_empty(), field.is_empty()) {
            (true, _) => field.to_owned(),
            (false, true) => self.prefix.clone(),
            (false, false) => format!("{}.{field}", self.prefix),
        }
    }

    /// Runs `f` on a checker for the fields under `field`, keeping its errors.
    pub fn under(&mut self, field: &str, f: impl FnOnce(&mut Checker)) {
        let mut c = Checker::new(&self.path(field));
        f(&mut c);
        self.errors.append(&mut c.errors);
    }

    /// Records a failure of `field`.
    pub fn fail(&mut self, field: &str, message: impl Into<String>) {
        self.errors.push(FieldError {
            field: self.path(field),
            message: message.into(),
        });
    }

    /// `v` must be a finite number.
    pub fn finite(&mut self, field: &str, v: f64) -> bool {
        if v.is_finite() {
            true
        } else {
            self.fail(field, format!("{v} is not a finite number"));
            false
        }
    }

    /// Every component of `v` must be finite.
    pub fn finite_all(&mut self, field: &str, v: &[f64]) -> bool {
        let mut ok = true;
        for (i, x) in v.iter().enumerate() {
            ok &= self.finite(&format!("{field}[{i}]"), *x);
        }
        ok
    }

    /// `v` must be finite and greater than zero.
    pub fn positive(&mut self, field: &str, v: f64) {
        if self.finite(field, v) && v <= 0.0 {
            self.fail(field, format!("{v} must be greater than 0"));
        }
    }

    /// Every component of `v` must be finite and greater than zero.
    pub fn positive_all(&mut self, field: &str, v: &[f64]) {
        for (i, x) in v.iter().enumerate() {
            self.positive(&format!("{field}[{i}]"), *x);
        }
    }

    /// `v` must be finite and at least zero.
    pub fn non_negative(&mut self, field: &str, v: f64) {
        if self.finite(field, v) && v < 0.0 {
            self.fail(field, format!("{v} must not be negative"));
        }
    }

    /// Every component of `v` must be finite and at least zero.
    pub fn non_negative_all(&mut self, field: &str, v: &[f64]) {
        for (i, x) in v.iter().enumerate() {
            self.non_negative(&format!("{field}[{i}]"), *x);
        }
    }

    /// `v` must be a fraction, in [0, 1].
    pub fn fraction(&mut self, field: &str, v: f64) {
        if self.finite(field, v) && !(0.0..=1.0).contains(&v) {
            self.fail(field, format!("{v} is not a fraction in [0, 1]"));
        }
    }

    /// Every component of `v` must be a fraction, in [0, 1].
    pub fn fraction_all(&mut self, field: &str, v: &[f64]) {
        for (i, x) in v.iter().enumerate() {
            self.fraction(&format!("{field}[{i}]"), *x);
        }
    }

    /// `v` must be finite and within [lo, hi].
    pub fn within(&mut self, field: &str, v: f64, lo: f64, hi: f64) {
        if self.finite(field, v) && !(lo..=hi).contains(&v) {
            self.fail(field, format!("{v} is outside [{lo}, {hi}]"));
        }
    }

    /// `r` must be a finite range `[low, high]` with low ≤ high.
    pub fn range(&mut self, field: &str, r: [f64; 2]) -> bool {
        if !self.finite_all(field, &r) {
            return false;
        }
        if r[0] > r[1] {
            self.fail(
                field,
                format!("[{}, {}] is reversed: give [low, high]", r[0], r[1]),
            );
            return false;
        }
        true
    }

    /// Turns the collected failures into a result.
    pub fn finish(self) -> Result<(), Vec<FieldError>> {
        if self.errors.is_empty() {
            Ok(())
        } else {
            Err(self.errors)
        }
    }
}

/// Why a control rate of `hz` is not a whole number of physics steps of `dt_s`, if it is not
/// (30 Hz on 5 ms steps is 6.67 steps a period, which would run at 28.6 Hz): with the two
/// rates nearest it that are.
pub fn substeps_unwhole(hz: f64, dt_s: f64) -> Option<String> {
    let n = 1.0 / (hz * dt_s);
    if !n.is_finite() || n < 1.0 || (n - n.round()).abs() <= 1e-6 * n {
        return None;
    }
    let rate = |k: f64| 1.0 / (k * dt_s);
    Some(format!(
        "{hz} Hz is {n:.3} physics steps of {dt_s} s a period, and a period is a whole number \
         of them: give {:.4} Hz ({} steps) or {:.4} Hz ({} steps), or another `sim.dt_s`",
        rate(n.floor()),
        n.floor(),
        rate(n.ceil()),
        n.ceil()
    ))
}

/// The candidate closest to `name` by edit distance, if within a third of its length (at least
/// 2 edits); the basis of every "did you mean" in load errors.
pub fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(2);
    candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(name, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_check_names_the_field_under_its_prefix() {
        let mut c = Checker::new("robot");
        c.under("osc", |c| c.positive("kp", f64::NAN));
        c.range("x", [3.0, 1.0]);
        c.fraction("f", 0.5);
        let e = c.finish().unwrap_err();
        assert_eq!(e[0].field, "robot.osc.kp");
        assert!(e[0].message.contains("not a finite number"));
        assert_eq!(e[1].field, "robot.x");
        assert!(e[1].message.contains("reversed"));
        assert_eq!(e.len(), 2);
    }

    #[test]
    fn a_rate_must_be_a_whole_number_of_physics_steps() {
        assert_eq!(substeps_unwhole(20.0, 0.005), None);
        assert_eq!(substeps_unwhole(50.0, 0.001), None);
        let why = substeps_unwhole(30.0, 0.005).expect("6.67 steps");
        assert!(
            why.contains("6.667") && why.contains("33.3333 Hz (6 steps) or 28.5714 Hz (7 steps)"),
            "{why}"
        );
    }
}

/// An error and its sources, joined by `: ` (as anyhow's `{:#}` prints them), for a message
/// that leaves the process whole (a verdict, a report).
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}
