//! The one list of built-in schemes, with the metadata the API, the CLI and the web page show.

/// The circle a scheme reproduces exactly, if any.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preserves {
    /// Every edge of every level stays tangent to the control polygon's incircle.
    Incircle,
    /// Points on one circle stay on it.
    Circumcircle,
    Nothing,
}

impl Preserves {
    pub const fn as_str(self) -> &'static str {
        match self {
            Preserves::Incircle => "incircle",
            Preserves::Circumcircle => "circumcircle",
            Preserves::Nothing => "none",
        }
    }
}

/// The values a parameter may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Range {
    /// `(0, ∞)`, finite.
    Positive,
    /// `(0, 1)`.
    OpenUnit,
    /// `[0, 1)`.
    ZeroToOne,
}

impl Range {
    pub fn contains(self, x: f64) -> bool {
        match self {
            Range::Positive => x > 0.0 && x.is_finite(),
            Range::OpenUnit => x > 0.0 && x < 1.0,
            Range::ZeroToOne => (0.0..1.0).contains(&x),
        }
    }

    pub const fn as_str(self) -> &'static str {
        match self {
            Range::Positive => "a finite number > 0",
            Range::OpenUnit => "a number in (0, 1)",
            Range::ZeroToOne => "a number in [0, 1)",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamInfo {
    pub name: &'static str,
    pub default: f64,
    pub range: Range,
    pub doc: &'static str,
}

/// What a built-in scheme is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SchemeInfo {
    pub name: &'static str,
    pub summary: &'static str,
    /// Points made per input point of a closed polygon: 2 binary, 3 ternary.
    pub arity: usize,
    pub linear: bool,
    /// The input points are among the output points.
    pub interpolating: bool,
    pub preserves: Preserves,
    /// The seed paper's equations this scheme implements (or its source, when not in the paper).
    pub equations: &'static str,
    pub params: &'static [ParamInfo],
}

const KAPPA: ParamInfo = ParamInfo {
    name: "kappa",
    default: 1.0,
    range: Range::Positive,
    doc: "radius factor κ of eq. (28): the scaled circle stays tangent at the same foot point",
};
const EPS: ParamInfo = ParamInfo {
    name: "eps",
    default: crate::tolerance::TURN_SINE,
    range: Range::ZeroToOne,
    doc: "a vertex turns only when |sin θ| > eps; edges without two same-way turns take Chaikin's rule",
};

const fn tension(default: f64, doc: &'static str) -> ParamInfo {
    ParamInfo { name: "w", default, range: Range::OpenUnit, doc }
}

static REGISTRY: [SchemeInfo; 10] = [
    SchemeInfo {
        name: "chaikin",
        summary: "Chaikin's corner cutting: the quadratic B-spline, C1",
        arity: 2,
        linear: true,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(1)-(2)",
        params: &[],
    },
    SchemeInfo {
        name: "dlg4",
        summary: "Dyn-Levin-Gregory 4-point interpolating scheme, C1",
        arity: 2,
        linear: true,
        interpolating: true,
        preserves: Preserves::Nothing,
        equations: "(3)-(4)",
        params: &[tension(1.0 / 16.0, "tension w of the 4-point rule")],
    },
    SchemeInfo {
        name: "quintic",
        summary: "binary scheme of the quintic B-spline N6, C4",
        arity: 2,
        linear: true,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(5)-(6)",
        params: &[],
    },
    SchemeInfo {
        name: "quartic3",
        summary: "ternary scheme of the quartic B-spline N5, C3",
        arity: 3,
        linear: true,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(7)-(9)",
        params: &[],
    },
    SchemeInfo {
        name: "lian4",
        summary: "Lian's circular-invariant 4-point corner cutting, Chaikin where not locally convex",
        arity: 2,
        linear: false,
        interpolating: false,
        preserves: Preserves::Incircle,
        equations: "(25)-(29)",
        params: &[KAPPA, EPS],
    },
    SchemeInfo {
        name: "ratbez",
        summary: "corner cutting induced by the rational quadratic Bezier circle arc",
        arity: 2,
        linear: false,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(16)-(18)",
        params: &[],
    },
    SchemeInfo {
        name: "nasri",
        summary: "biarc corner cutting of Nasri et al., as printed (asymmetric)",
        arity: 2,
        linear: false,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(19)-(21)",
        params: &[],
    },
    SchemeInfo {
        name: "lian3",
        summary: "Lian-Wang-Yang 3-point ternary interpolating scheme on circles through three vertices",
        arity: 3,
        linear: false,
        interpolating: true,
        preserves: Preserves::Circumcircle,
        equations: "(22)",
        params: &[tension(1.0 / 3.0, "tension w: where the parallel lines start on each edge")],
    },
    SchemeInfo {
        name: "lian3b",
        summary: "Lian-Wang-Yang 3-point binary corner cutting on circles through three vertices",
        arity: 2,
        linear: false,
        interpolating: false,
        preserves: Preserves::Circumcircle,
        equations: "(23)",
        params: &[tension(0.2, "tension w: where the parallel lines start on each edge")],
    },
    SchemeInfo {
        name: "sabin_dodgson",
        summary: "Sabin-Dodgson circle-preserving 4-point interpolating scheme",
        arity: 2,
        linear: false,
        interpolating: true,
        preserves: Preserves::Circumcircle,
        equations: "Sabin & Dodgson 2005 (not in the paper)",
        params: &[],
    },
];

/// Every built-in scheme, in the order the paper introduces them.
pub fn registry() -> &'static [SchemeInfo] {
    &REGISTRY
}

/// The built-in scheme of that name.
pub fn lookup(name: &str) -> Option<&'static SchemeInfo> {
    REGISTRY.iter().find(|info| info.name == name)
}
