//! What a built-in scheme is: the metadata the API, the CLI, the TypeScript port and the editor show,
//! and the rule it runs. The table itself is [`crate::rules`]' `REGISTRY`, beside the rules: one
//! entry per scheme, the only place a scheme's name, arity, masks, parameters and caveats are written.

use std::sync::Arc;

use crate::rules::lane_riesenfeld::PairRule;
use crate::rules::Refine;

/// The circle a scheme reproduces exactly, if any.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preserves {
    /// Every edge of every level stays tangent to the control polygon's incircle.
    Incircle,
    /// Points on one circle stay on it.
    Circumcircle,
    /// No circle.
    Nothing,
}

impl Preserves {
    /// Its name: `incircle`, `circumcircle` or `none`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Preserves::Incircle => "incircle",
            Preserves::Circumcircle => "circumcircle",
            Preserves::Nothing => "none",
        }
    }
}

/// The values a parameter may take: an interval, each end open or closed, whole numbers only when
/// `integer`; `text` says it in words (the messages quote it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The lower end.
    pub low: f64,
    /// The upper end.
    pub high: f64,
    /// Whether the lower end is left out.
    pub low_open: bool,
    /// Whether the upper end is left out.
    pub high_open: bool,
    /// Whole numbers only.
    pub integer: bool,
    /// The range in words.
    pub text: &'static str,
}

impl Range {
    /// `(0, ∞)`, finite.
    pub const POSITIVE: Range = Range {
        low: 0.0,
        high: f64::INFINITY,
        low_open: true,
        high_open: true,
        integer: false,
        text: "a finite number > 0",
    };
    /// `(0, 1)`.
    pub const OPEN_UNIT: Range =
        Range { low: 0.0, high: 1.0, low_open: true, high_open: true, integer: false, text: "a number in (0, 1)" };
    /// `[0, 1)`.
    pub const ZERO_TO_ONE: Range =
        Range { low: 0.0, high: 1.0, low_open: false, high_open: true, integer: false, text: "a number in [0, 1)" };

    /// Whether `x` is a value of the range (finite).
    pub fn contains(self, x: f64) -> bool {
        let above = if self.low_open { x > self.low } else { x >= self.low };
        let below = if self.high_open { x < self.high } else { x <= self.high };
        above && below && x.is_finite() && (!self.integer || x.fract() == 0.0)
    }

    /// The range in words.
    pub const fn as_str(self) -> &'static str {
        self.text
    }
}

/// A parameter of a built-in scheme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamInfo {
    /// Its name (`kappa`, `w`, `degree`, …).
    pub name: &'static str,
    /// The value a scheme takes unless given another.
    pub default: f64,
    /// The values it may take.
    pub range: Range,
    /// What it does, in words.
    pub doc: &'static str,
}

/// One weight of a linear mask: `weight + slope · w`, `w` the scheme's one parameter (if it has
/// one), at `offset` from vertex `P_k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tap {
    /// Where it reads, from the vertex.
    pub offset: i32,
    /// Its weight at `w = 0`.
    pub weight: f64,
    /// How its weight grows with `w`.
    pub slope: f64,
}

/// Builds a nonlinear rule from checked parameter values, in the registry's order.
pub(crate) type Build = fn(&[f64]) -> Arc<dyn Refine>;

/// Builds a point-normal rule from checked parameter values, in the registry's order.
pub(crate) type BuildPairs = fn(&[f64]) -> Arc<dyn PairRule>;

/// What a built-in scheme runs.
#[derive(Clone, Copy)]
pub(crate) enum RuleSpec {
    /// Masks, one per output slot, in canonical order; the first `vertex_slots` attach to the vertex.
    Linear(&'static [&'static [Tap]]),
    /// A nonlinear rule of [`crate::rules`].
    Local(Build),
    /// A point-normal rule: circle averages in the Lane–Riesenfeld algorithm.
    Pairs(BuildPairs),
}

/// A built-in scheme.
#[derive(Clone, Copy)]
pub struct SchemeInfo {
    /// The registry name (`lian4`, `chaikin`, …).
    pub name: &'static str,
    /// What it is, in one line.
    pub summary: &'static str,
    /// Points made per input point of a closed polygon: 2 binary, 3 ternary.
    pub arity: usize,
    /// Output points attached to each vertex, before the points on its outgoing edge (0: corner cutting).
    pub vertex_slots: usize,
    /// The input points are among the output points.
    pub interpolating: bool,
    /// The circle it reproduces exactly, if any.
    pub preserves: Preserves,
    /// The seed paper's equations this scheme implements (or its source, when not in the paper).
    pub equations: &'static str,
    /// Its parameters, in order.
    pub params: &'static [ParamInfo],
    /// What the scheme does badly, each with the measurement that shows it (`docs/findings.md`).
    pub caveats: &'static [Caveat],
    pub(crate) rule: RuleSpec,
}

/// What a scheme does badly: which data it does not suit, in words, and the measurement that shows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Caveat {
    /// What it does badly, in words.
    pub text: &'static str,
    /// The measurement that shows it: a key of `circlecut.paper.findings.EVIDENCE`, which writes
    /// its row of `docs/findings.md` (a test checks every caveat has one).
    pub evidence: &'static str,
}

impl SchemeInfo {
    /// Whether its rule is masks.
    pub fn is_linear(&self) -> bool {
        matches!(self.rule, RuleSpec::Linear(_))
    }

    /// The masks of a linear scheme, as `(offset, weight, slope)` per slot (see [`Tap`]).
    pub fn masks(&self) -> Option<&'static [&'static [Tap]]> {
        match self.rule {
            RuleSpec::Linear(masks) => Some(masks),
            RuleSpec::Local(_) | RuleSpec::Pairs(_) => None,
        }
    }

    /// The masks with the parameter values `params` (the registry's order) put in.
    pub fn masks_with(&self, params: &[f64]) -> Option<Vec<Vec<(i32, f64)>>> {
        let w = params.first().copied().unwrap_or(0.0);
        let masks = self.masks()?;
        Some(masks.iter().map(|m| m.iter().map(|t| (t.offset, t.weight + t.slope * w)).collect()).collect())
    }
}

impl std::fmt::Debug for SchemeInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SchemeInfo").field("name", &self.name).field("arity", &self.arity).finish_non_exhaustive()
    }
}

impl PartialEq for SchemeInfo {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

/// Every built-in scheme, in the order the paper introduces them.
pub fn registry() -> &'static [SchemeInfo] {
    crate::rules::REGISTRY
}

/// The built-in scheme of that name.
pub fn lookup(name: &str) -> Option<&'static SchemeInfo> {
    registry().iter().find(|info| info.name == name)
}
