//! The one error type of circlecut: every message names the problem, and the index where there is one.

use std::fmt;

/// Why a call was refused. Every variant is bad input; the core never fails on good input.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A coordinate is NaN or infinite.
    NonFinite { index: usize, x: f64, y: f64 },
    /// Too few points for the topology (closed needs 3, open needs 2).
    TooFewPoints { needed: usize, got: usize, closed: bool },
    /// A scheme parameter is out of its range.
    BadParameter { scheme: String, name: String, value: f64, expected: &'static str },
    /// A parameter name the scheme does not have.
    UnknownParameter { scheme: String, name: String, known: Vec<&'static str> },
    /// A scheme name that is not in the registry.
    UnknownScheme { name: String },
    /// A user-defined rule that cannot be a subdivision rule.
    BadRule { reason: String },
    /// More levels than [`crate::tolerance::MAX_LEVELS`].
    TooManyLevels { levels: usize, max: usize },
    /// The curve leaves the float64 range (input coordinates near the largest float).
    OutOfRange { index: usize },
    /// One curve of a batch is bad: which, and why.
    Curve { index: usize, error: Box<Error> },
    /// The offsets of a batch do not cut its coordinates into curves.
    BadOffsets { index: usize, reason: String },
    /// A caller's output buffer of the wrong length.
    BufferLength { expected: usize, got: usize },
    /// The output would exceed the point budget.
    TooManyPoints { size: Option<usize>, levels: usize, budget: usize },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite { index, x, y } => {
                write!(f, "point {index} has a non-finite coordinate ({x}, {y})")
            }
            Error::TooFewPoints { needed, got, closed } => {
                let kind = if *closed { "a closed" } else { "an open" };
                write!(f, "{kind} polygon needs at least {needed} points, got {got}")
            }
            Error::BadParameter { scheme, name, value, expected } => {
                write!(f, "{scheme}: parameter {name} = {value} is out of range, expected {expected}")
            }
            Error::UnknownParameter { scheme, name, known } => {
                if known.is_empty() {
                    write!(f, "{scheme} has no parameter {name:?} (it takes no parameters)")
                } else {
                    write!(f, "{scheme} has no parameter {name:?} (it takes: {})", known.join(", "))
                }
            }
            Error::UnknownScheme { name } => {
                let names: Vec<&str> = crate::registry().iter().map(|i| i.name).collect();
                write!(f, "unknown scheme {name:?} (known: {})", names.join(", "))
            }
            Error::BadRule { reason } => write!(f, "invalid linear rule: {reason}"),
            Error::OutOfRange { index } => {
                write!(f, "output point {index} is beyond the float64 range: the input coordinates are too large")
            }
            Error::BufferLength { expected, got } => {
                write!(f, "the output buffer holds {got} points, the result has {expected}")
            }
            Error::Curve { index, error } => write!(f, "curve {index}: {error}"),
            Error::BadOffsets { index, reason } => write!(f, "offsets[{index}]: {reason}"),
            Error::TooManyLevels { levels, max } => {
                write!(f, "levels = {levels} is too many: at most {max} (a float64 curve stops changing long before)")
            }
            Error::TooManyPoints { size: Some(size), levels, budget } => write!(
                f,
                "the output would have {size} points after {levels} levels, over the budget of {budget} points"
            ),
            Error::TooManyPoints { size: None, levels, budget } => write!(
                f,
                "the output would have more than {} points after {levels} levels, over the budget of {budget} points",
                usize::MAX
            ),
        }
    }
}

impl std::error::Error for Error {}
