//! The one error type of circlecut: every message names the problem, and the index where there is one.
//!
//! Each variant has a stable [`Error::kind`] name and a message template ([`TEMPLATES`]) that the
//! bindings and the TypeScript port read, so that every language reports a problem in the same words
//! and with the same structured fields ([`Error::index`], [`Error::curve`]).

use std::fmt;

/// Why a call was refused. Every variant but [`Error::Allocation`] is bad input; the core never
/// fails on good input that fits in memory.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// The point.
        index: usize,
        /// Its first coordinate.
        x: f64,
        /// Its second coordinate.
        y: f64,
    },
    /// Too few points for the topology (closed needs 3, open needs 2).
    TooFewPoints {
        /// The fewest points the topology takes.
        needed: usize,
        /// The points given.
        got: usize,
        /// Whether the polygon is closed.
        closed: bool,
    },
    /// A scheme parameter is out of its range.
    BadParameter {
        /// The scheme.
        scheme: String,
        /// The parameter.
        name: String,
        /// The value given.
        value: f64,
        /// Its range, in words.
        expected: &'static str,
    },
    /// A parameter name the scheme does not have.
    UnknownParameter {
        /// The scheme.
        scheme: String,
        /// The name given.
        name: String,
        /// The parameters it has.
        known: Vec<&'static str>,
    },
    /// A scheme name that is not in the registry.
    UnknownScheme {
        /// The name given.
        name: String,
        /// The registry's names.
        known: Vec<&'static str>,
    },
    /// A user-defined rule that cannot be a subdivision rule.
    BadRule {
        /// Why, in words.
        reason: String,
    },
    /// More levels than [`crate::thresholds::MAX_LEVELS`].
    TooManyLevels {
        /// The levels asked for.
        levels: usize,
        /// The most a call may ask for.
        max: usize,
    },
    /// The curve leaves the float64 range (input coordinates near the largest float).
    OutOfRange {
        /// The output point.
        index: usize,
    },
    /// One curve of a batch is bad: which, and why.
    Curve {
        /// The curve.
        index: usize,
        /// What is wrong with it.
        error: Box<Error>,
    },
    /// The offsets of a batch do not cut its coordinates into curves.
    BadOffsets {
        /// The offset.
        index: usize,
        /// Why, in words.
        reason: String,
    },
    /// A caller's output buffer of the wrong length.
    BufferLength {
        /// The result's points.
        expected: usize,
        /// The buffer's points.
        got: usize,
    },
    /// The output would exceed the point budget (`size` is `None` when it does not fit a `usize`).
    TooManyPoints {
        /// The output's points (`None`: more than a `usize`).
        size: Option<usize>,
        /// The levels.
        levels: usize,
        /// The point budget.
        budget: usize,
    },
    /// The system refused memory for this many points (the call did no harm; nothing is returned).
    Allocation {
        /// The points asked for.
        points: usize,
    },
    /// An argument other than a scheme parameter out of its range (a tolerance, say).
    BadValue {
        /// The argument.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Its range, in words.
        expected: &'static str,
    },
    /// A corner listed for a curve that is not one of its vertices.
    BadCorner {
        /// Its place in the list.
        entry: usize,
        /// The index given.
        value: usize,
        /// The curve's points.
        points: usize,
    },
    /// The caller's progress callback asked to stop (after `levels` levels).
    Interrupted {
        /// The levels done.
        levels: usize,
    },
    /// A tolerance finer than float64 can show on a curve `extent` across (at least `finest`).
    TooFine {
        /// The tolerance given.
        tolerance: f64,
        /// The curve's extent (the larger side of its bounding box).
        extent: f64,
        /// The finest tolerance it can take.
        finest: f64,
    },
    /// A tolerance or longest edge (`goal`) that the point budget does not reach: `level` would have
    /// `size` points (`None`: more than a `usize`).
    GoalOverBudget {
        /// `tolerance` or `max_segment`.
        goal: &'static str,
        /// The level that would be over the budget.
        level: usize,
        /// Its points (`None`: more than a `usize`).
        size: Option<usize>,
        /// The point budget.
        budget: usize,
    },
    /// Smoothed, the curve crosses itself (`other` is `None`) or the curve `other` where its input
    /// did not ([`crate::OnInvalid::Raise`]).
    Crosses {
        /// The other curve it crosses, if not itself.
        other: Option<usize>,
    },
    /// Kept corners cut a curve into pieces that keep their ends, which an open curve that does not
    /// keep its ends cannot be.
    CornersNeedEnds,
    /// A tolerance that a curve's levels do not reach: from `level` on the curve moves `distance` from
    /// one level to the next, as much as `levels` levels before.
    NotSettling {
        /// The tolerance given.
        tolerance: f64,
        /// How far the curve moves from this level to the next.
        distance: f64,
        /// The level.
        level: usize,
        /// How many levels in a row it moved as much.
        levels: usize,
    },
}

/// Every error kind and its message template: `{field}` is replaced by the field's text.
pub const TEMPLATES: &[(&str, &str)] = &[
    ("non_finite", "point {index} has a non-finite coordinate ({x}, {y})"),
    ("too_few_points", "{topology} polygon needs at least {needed} points, got {got}"),
    ("bad_parameter", "{scheme}: parameter {name} = {value} is out of range, expected {expected}"),
    ("unknown_parameter", "{scheme} has no parameter \"{name}\" ({known})"),
    ("unknown_scheme", "unknown scheme \"{name}\" (known: {known})"),
    ("bad_rule", "invalid linear rule: {reason}"),
    ("too_many_levels", "levels = {levels} is too many: at most {max} (a float64 curve stops changing long before)"),
    ("out_of_range", "output point {index} is beyond the float64 range: the input coordinates are too large"),
    ("curve", "curve {index}: {error}"),
    ("bad_offsets", "offsets[{index}]: {reason}"),
    ("buffer_length", "the output buffer holds {got} points, the result has {expected}"),
    (
        "too_many_points",
        "the output would have {size} points after {levels} levels, over the budget of {budget} points",
    ),
    ("allocation", "cannot allocate memory for {points} points ({bytes} bytes)"),
    ("bad_value", "{name} = {value} is out of range, expected {expected}"),
    ("interrupted", "stopped by the caller after {levels} levels"),
    ("bad_corner", "corners: entry {entry} is {value}, not a vertex index of a curve of {points} points"),
    (
        "too_fine",
        "tolerance {tolerance} is finer than float64 can show on a curve {extent} across (at least {finest}, {fraction} of it)",
    ),
    (
        "goal_over_budget",
        "{goal} is not reached within the point budget: level {level} would have {size} points, over the budget of {budget}",
    ),
    ("crosses", "smoothed, it crosses {other} (on_invalid='reduce' refines it less)"),
    (
        "corners_need_ends",
        "corners cut a curve into pieces that keep their ends: keep_ends=False does not go with keep_corners or corners",
    ),
    (
        "not_settling",
        "tolerance {tolerance} is not reached: the levels do not settle (from one level to the next the curve moves {distance} at level {level}, as much as {levels} levels before)",
    ),
];

impl Error {
    /// The stable name of this kind of error (a key of [`TEMPLATES`]); a batch's [`Error::Curve`]
    /// reports the kind of the error inside it.
    pub fn kind(&self) -> &'static str {
        match self {
            Error::NonFinite { .. } => "non_finite",
            Error::TooFewPoints { .. } => "too_few_points",
            Error::BadParameter { .. } => "bad_parameter",
            Error::UnknownParameter { .. } => "unknown_parameter",
            Error::UnknownScheme { .. } => "unknown_scheme",
            Error::BadRule { .. } => "bad_rule",
            Error::TooManyLevels { .. } => "too_many_levels",
            Error::OutOfRange { .. } => "out_of_range",
            Error::Curve { error, .. } => error.kind(),
            Error::BadOffsets { .. } => "bad_offsets",
            Error::BufferLength { .. } => "buffer_length",
            Error::TooManyPoints { .. } => "too_many_points",
            Error::Allocation { .. } => "allocation",
            Error::BadValue { .. } => "bad_value",
            Error::Interrupted { .. } => "interrupted",
            Error::BadCorner { .. } => "bad_corner",
            Error::TooFine { .. } => "too_fine",
            Error::GoalOverBudget { .. } => "goal_over_budget",
            Error::NotSettling { .. } => "not_settling",
            Error::Crosses { .. } => "crosses",
            Error::CornersNeedEnds => "corners_need_ends",
        }
    }

    /// The point (or offset) the error is about, where there is one.
    pub fn index(&self) -> Option<usize> {
        match self {
            Error::NonFinite { index, .. } | Error::OutOfRange { index } | Error::BadOffsets { index, .. } => {
                Some(*index)
            }
            Error::Curve { error, .. } => error.index(),
            _ => None,
        }
    }

    /// The curve of a batch the error is about.
    pub fn curve(&self) -> Option<usize> {
        match self {
            Error::Curve { index, .. } => Some(*index),
            _ => None,
        }
    }

    /// The error without the batch's curve around it.
    pub fn innermost(&self) -> &Error {
        match self {
            Error::Curve { error, .. } => error.innermost(),
            other => other,
        }
    }

    /// The innermost error's message template (of [`TEMPLATES`]) and the text of every field it
    /// names: what a binding renders the message from, with the curve and its own label around it.
    ///
    /// ```
    /// use circlecut::Error;
    /// let error = Error::Curve { index: 2, error: Box::new(Error::OutOfRange { index: 7 }) };
    /// let (template, values) = error.parts();
    /// assert!(template.starts_with("output point {index}"));
    /// assert_eq!(values, vec![("index", "7".to_string())]);
    /// assert_eq!(error.to_string(), format!("curve 2: {}", template.replace("{index}", "7")));
    /// ```
    pub fn parts(&self) -> (&'static str, Vec<(&'static str, String)>) {
        let inner = self.innermost();
        (inner.template(), inner.fields())
    }

    /// The fields the template of this kind names, as text.
    fn fields(&self) -> Vec<(&'static str, String)> {
        match self {
            Error::NonFinite { index, x, y } => {
                vec![("index", index.to_string()), ("x", x.to_string()), ("y", y.to_string())]
            }
            Error::TooFewPoints { needed, got, closed } => vec![
                ("topology", (if *closed { "a closed" } else { "an open" }).to_string()),
                ("needed", needed.to_string()),
                ("got", got.to_string()),
            ],
            Error::BadParameter { scheme, name, value, expected } => vec![
                ("scheme", scheme.clone()),
                ("name", name.clone()),
                ("value", value.to_string()),
                ("expected", expected.to_string()),
            ],
            Error::UnknownParameter { scheme, name, known } => {
                let known = if known.is_empty() {
                    "it takes no parameters".to_string()
                } else {
                    format!("it takes: {}", known.join(", "))
                };
                vec![("scheme", scheme.clone()), ("name", name.clone()), ("known", known)]
            }
            Error::UnknownScheme { name, known } => vec![("name", name.clone()), ("known", known.join(", "))],
            Error::BadRule { reason } => vec![("reason", reason.clone())],
            Error::TooManyLevels { levels, max } => vec![("levels", levels.to_string()), ("max", max.to_string())],
            Error::OutOfRange { index } => vec![("index", index.to_string())],
            Error::Curve { index, error } => vec![("index", index.to_string()), ("error", error.to_string())],
            Error::BadOffsets { index, reason } => vec![("index", index.to_string()), ("reason", reason.clone())],
            Error::BufferLength { expected, got } => vec![("expected", expected.to_string()), ("got", got.to_string())],
            Error::TooManyPoints { size, levels, budget } => vec![
                ("size", size.map_or_else(|| format!("more than {}", usize::MAX), |s| s.to_string())),
                ("levels", levels.to_string()),
                ("budget", budget.to_string()),
            ],
            Error::Allocation { points } => vec![
                ("points", points.to_string()),
                ("bytes", points.saturating_mul(std::mem::size_of::<crate::Point>()).to_string()),
            ],
            Error::BadValue { name, value, expected } => {
                vec![("name", name.to_string()), ("value", value.to_string()), ("expected", expected.to_string())]
            }
            Error::Interrupted { levels } => vec![("levels", levels.to_string())],
            Error::BadCorner { entry, value, points } => {
                vec![("entry", entry.to_string()), ("value", value.to_string()), ("points", points.to_string())]
            }
            Error::TooFine { tolerance, extent, finest } => vec![
                ("tolerance", general(*tolerance, 6)),
                ("extent", general(*extent, 6)),
                ("finest", general(*finest, 2)),
                ("fraction", general(crate::thresholds::FINEST_TOLERANCE, 6)),
            ],
            Error::GoalOverBudget { goal, level, size, budget } => vec![
                ("goal", goal.to_string()),
                ("level", level.to_string()),
                ("size", size.map_or_else(|| format!("more than {}", usize::MAX), |s| s.to_string())),
                ("budget", budget.to_string()),
            ],
            Error::Crosses { other } => {
                let named = other.map_or_else(|| "itself".to_string(), |curve| format!("curve {curve}"));
                let mut fields = vec![("other", named)];
                fields.extend(other.map(|curve| ("other_curve", curve.to_string())));
                fields
            }
            Error::CornersNeedEnds => Vec::new(),
            Error::NotSettling { tolerance, distance, level, levels } => vec![
                ("tolerance", general(*tolerance, 6)),
                ("distance", general(*distance, 3)),
                ("level", level.to_string()),
                ("levels", levels.to_string()),
            ],
        }
    }

    fn template(&self) -> &'static str {
        let kind = match self {
            Error::Curve { .. } => "curve",
            other => other.kind(),
        };
        TEMPLATES.iter().find(|(k, _)| *k == kind).map_or("{error}", |(_, t)| t)
    }
}

/// `x` with `digits` significant digits, as C's and Python's `%g` write it: fixed notation for
/// exponents from −4 to `digits − 1`, else `1.5e-08`; trailing zeros dropped. Tolerances read
/// the same in a message as where the user wrote them.
fn general(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "nan".into()
        } else if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = digits.max(1);
    let scientific = format!("{:.*e}", digits - 1, x);
    let (mantissa, exponent) = scientific.split_once('e').unwrap_or((&scientific, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let trim = |text: String| -> String {
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    };
    if (-4..digits as i32).contains(&exponent) {
        let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
        trim(format!("{x:.decimals$}"))
    } else {
        let sign = if exponent < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(mantissa.to_string()), exponent.abs())
    }
}

/// `template` with every `{field}` replaced by its text.
fn render(template: &str, fields: &[(&str, String)]) -> String {
    let mut out = String::with_capacity(template.len() + 32);
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let after = &rest[open + 1..];
        match after.find('}') {
            Some(close) => {
                let key = &after[..close];
                match fields.iter().find(|(k, _)| *k == key) {
                    Some((_, value)) => out.push_str(value),
                    None => out.push_str(&rest[open..open + close + 2]),
                }
                rest = &after[close + 1..];
            }
            None => {
                out.push_str(&rest[open..]);
                rest = "";
            }
        }
    }
    out.push_str(rest);
    out
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&render(self.template(), &self.fields()))
    }
}

impl std::error::Error for Error {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_a_template_and_every_field_is_filled() {
        let errors = [
            Error::NonFinite { index: 3, x: f64::NAN, y: 1.0 },
            Error::TooFewPoints { needed: 3, got: 2, closed: true },
            Error::BadParameter {
                scheme: "lian4".into(),
                name: "kappa".into(),
                value: 0.0,
                expected: "a finite number > 0",
            },
            Error::UnknownParameter { scheme: "chaikin".into(), name: "w".into(), known: vec![] },
            Error::UnknownScheme { name: "nope".into(), known: vec!["chaikin", "lian4"] },
            Error::BadRule { reason: "slot 1 has no pair".into() },
            Error::TooManyLevels { levels: 99, max: 64 },
            Error::OutOfRange { index: 7 },
            Error::BadOffsets { index: 2, reason: "offsets must not decrease".into() },
            Error::BufferLength { expected: 8, got: 4 },
            Error::TooManyPoints { size: None, levels: 70, budget: 10 },
            Error::Allocation { points: 1 << 40 },
            Error::BadValue { name: "tolerance", value: -1.0, expected: "a finite number >= 0" },
            Error::Interrupted { levels: 2 },
            Error::BadCorner { entry: 1, value: 9, points: 4 },
            Error::TooFine { tolerance: 1e-300, extent: 4.0, finest: 8e-13 },
            Error::GoalOverBudget { goal: "tolerance", level: 8, size: Some(1024), budget: 1000 },
            Error::NotSettling { tolerance: 0.05, distance: 0.3312, level: 5, levels: 3 },
        ];
        for error in errors {
            let text = error.to_string();
            assert!(!text.contains('{') && !text.is_empty(), "{text}");
            assert!(TEMPLATES.iter().any(|(k, _)| *k == error.kind()), "{}", error.kind());
            let wrapped = Error::Curve { index: 5, error: Box::new(error.clone()) };
            assert_eq!(wrapped.to_string(), format!("curve 5: {text}"));
            assert_eq!((wrapped.kind(), wrapped.curve(), wrapped.index()), (error.kind(), Some(5), error.index()));
        }
        assert_eq!(
            Error::TooFewPoints { needed: 2, got: 1, closed: false }.to_string(),
            "an open polygon needs at least 2 points, got 1"
        );
    }

    /// The digits Python's `format(x, "g")` and `format(x, ".3g")` give.
    #[test]
    fn general_numbers_read_as_percent_g_writes_them() {
        for (x, digits, text) in [
            (1e-8, 6, "1e-08"),
            (1e-300, 6, "1e-300"),
            (0.05, 6, "0.05"),
            (0.001, 6, "0.001"),
            (1e-5, 6, "1e-05"),
            (123456.0, 6, "123456"),
            (1234567.0, 6, "1.23457e+06"),
            (0.33124, 3, "0.331"),
            (-2.5, 6, "-2.5"),
            (8e-13, 2, "8e-13"),
            (9.999, 3, "10"),
            (0.0, 6, "0"),
        ] {
            assert_eq!(general(x, digits), text, "{x} to {digits} digits");
        }
    }

    #[test]
    fn render_leaves_unknown_and_unclosed_braces_as_they_are() {
        assert_eq!(render("a {x} {y} {", &[("x", "1".into())]), "a 1 {y} {");
    }
}
