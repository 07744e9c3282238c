//! The rules, one file per scheme, and `REGISTRY`: the one table where a built-in scheme is named,
//! with its metadata and its rule. Adding a scheme is a rule file here, its entry below, its
//! TypeScript rule, its golden vectors and its section of `docs/schemes.md` (see CONTRIBUTING.md).
//!
//! A nonlinear rule is "per-vertex quantities, then per-edge points" ([`LocalRule`]): each vertex
//! quantity is computed once from its three-point neighbourhood and shared by both adjacent edges,
//! and an edge's new points depend on its two end points and their two vertex quantities — a
//! 4-point rule. A linear rule is data ([`linear::LinearScheme`]). A point-normal rule
//! ([`lane_riesenfeld::PairRule`]) carries a normal with every point from level to level and shares
//! one level step, the Lane–Riesenfeld algorithm with circle averages.

pub(crate) mod circle_average;
mod circle_spline;
pub(crate) use circle_spline::circle_tangent;
mod incircle_spline;
pub(crate) use incircle_spline::touch_pairs;
pub(crate) mod lane_riesenfeld;
mod lian3;
mod lian4;
pub(crate) mod linear;
mod nasri;
mod ratbez;
mod sabin_dodgson;

use std::ops::Range as Edges;
use std::sync::Arc;

use crate::frame::Frame;
use crate::kernel::threads::for_edges;
use crate::registry::{Caveat, ParamInfo, Preserves, Range, RuleSpec, SchemeInfo, Tap};
use crate::{Padding, Point, Topology};

/// One level of a rule, as the engine calls it: a linear rule or any [`LocalRule`].
pub(crate) trait Refine: Send + Sync {
    /// One level into `out`, exactly a level long (see [`refine_local`] for the layout).
    fn refine(&self, level: &Level, out: &mut [Point]);
    /// The points of `edges` of the inside of a level, with no wrap and no ends: edge `k` reads its
    /// neighbourhood from `ext[k ..]` as in a padded level (`ext[k + padding.before]` is its first
    /// point), `part` gets its points mapped out of `frame`. The same arithmetic as [`Refine::refine`]
    /// on those edges, so a level computed a block at a time equals the whole level bit for bit.
    fn refine_inside(&self, ext: &[Point], edges: Edges<usize>, frame: Frame, stream: bool, part: &mut [Point]);
    /// Points per vertex and per edge of one level.
    fn slots(&self) -> (usize, usize);
}

/// A [`LocalRule`] as a [`Refine`].
pub(crate) struct Local<R>(pub R);

impl<R: LocalRule + Send + Sync> Refine for Local<R> {
    fn refine(&self, level: &Level, out: &mut [Point]) {
        refine_local(&self.0, level, out)
    }

    fn refine_inside(&self, ext: &[Point], edges: Edges<usize>, frame: Frame, stream: bool, part: &mut [Point]) {
        // Not closed: no edge wraps round to P₀, every quantity comes from `ext` itself.
        let first = self.0.vertex(ext[0], ext[1], ext[2]);
        let span = Span { ext, n: ext.len(), closed: false, first: &first, frame };
        self.0.edges(&span, edges, part, stream)
    }

    fn slots(&self) -> (usize, usize) {
        (R::VERTEX_SLOTS, R::EDGE_SLOTS)
    }
}

fn local<R: LocalRule + Send + Sync + 'static>(rule: R) -> Arc<dyn Refine> {
    Arc::new(Local(rule))
}

/// The neighbours a local rule reads beyond the polygon: `P₋₁` and `P_n`.
pub(crate) const LOCAL_PADDING: Padding = Padding { before: 1, after: 1 };

/// What a chunk of edges reads: the padded polygon (`ext[i + 1] = P_i`) of `n` points, whether it
/// closes, the quantity of its first vertex `P₀` (the last edge of a closed polygon ends there), and
/// the frame its points are mapped out of.
pub(crate) struct Span<'a, V> {
    pub ext: &'a [Point],
    pub n: usize,
    pub closed: bool,
    pub first: &'a V,
    pub frame: Frame,
}

pub(crate) trait LocalRule {
    /// What a rule needs to know about one vertex.
    type Vertex: Copy + Send + Sync;
    /// Points attached to each vertex, emitted before the points on its outgoing edge.
    const VERTEX_SLOTS: usize;
    /// Points put on each edge, nearest its first vertex first.
    const EDGE_SLOTS: usize;

    fn vertex(&self, prev: Point, p: Point, next: Point) -> Self::Vertex;

    /// The quantity of a vertex known to be straight. A rule that cuts its points on the edges (lian4,
    /// ratbez, nasri) makes the kept ends of an open curve run straight, a fact rounding would hide
    /// from `vertex` (docs/schemes.md, open polygons); the default, for rules whose points leave the
    /// edges, is `vertex`.
    fn flat(&self, prev: Point, p: Point, next: Point) -> Self::Vertex {
        self.vertex(prev, p, next)
    }

    /// Writes the `VERTEX_SLOTS` points attached to vertex `p`.
    fn vertex_points(&self, _p: Point, _vp: &Self::Vertex, _out: &mut [Point]) {}

    /// Writes the `EDGE_SLOTS` points on the edge from `p` to `q`.
    fn edge_points(&self, p: Point, q: Point, vp: &Self::Vertex, vq: &Self::Vertex, out: &mut [Point]);

    /// The points of `edges` into `part`, mapped out of the span's frame. The default takes one
    /// vertex at a time, each quantity computed once; a rule may replace it with a faster loop that
    /// gives the same results. `stream`: the level is large enough for streaming stores
    /// ([`crate::kernel::store`]); a rule may ignore it.
    fn edges(&self, span: &Span<Self::Vertex>, edges: Edges<usize>, part: &mut [Point], stream: bool) {
        let _ = stream;
        default_edges(self, span, edges, part);
    }
}

/// [`LocalRule::edges`]' default loop.
pub(crate) fn default_edges<R: LocalRule + ?Sized>(
    rule: &R,
    span: &Span<R::Vertex>,
    edges: Edges<usize>,
    part: &mut [Point],
) {
    let Span { ext, n, closed, first, frame } = *span;
    let (v, e) = (R::VERTEX_SLOTS, R::EDGE_SLOTS);
    let start = edges.start;
    // A chunk starts by working out its first vertex; every other quantity is computed once.
    let mut current = if start == 0 { *first } else { rule.vertex(ext[start], ext[start + 1], ext[start + 2]) };
    let mut o = 0;
    for k in edges {
        // On a closed polygon the last edge ends at P₀, whose quantity is already known.
        let next = if closed && k + 1 == n { *first } else { rule.vertex(ext[k + 1], ext[k + 2], ext[k + 3]) };
        rule.vertex_points(ext[k + 1], &current, &mut part[o..o + v]);
        rule.edge_points(ext[k + 1], ext[k + 2], &current, &next, &mut part[o + v..o + v + e]);
        to_world(frame, &mut part[o..o + v + e]);
        o += v + e;
        current = next;
    }
}

/// One level of a local rule. `ext[i + 1] = P_i` for `i` in `-1 ..= n` (padding filled); `out` has
/// exactly [`crate::engine::level_len`] points: the kept first point of a corner cutter, the points
/// of every edge in order, those of the last vertex of an open polygon, its kept last point.
/// `level.stubs`: how many points after the first and before the last of a kept-end curve lie on
/// its straight end stubs (0: none known, as for the caller's own points, or no true end there).
pub(crate) fn refine_local<R: LocalRule + Sync>(rule: &R, level: &Level, out: &mut [Point]) {
    let Level { ext, n, topology, frame, parallel, stubs, stream } = *level;
    let (v, e) = (R::VERTEX_SLOTS, R::EDGE_SLOTS);
    let closed = topology.is_closed();
    let cut_ends = topology.keep_ends() && v == 0;
    let n_edges = if closed { n } else { n - 1 };
    let head = usize::from(cut_ends);
    let first = rule.vertex(ext[0], ext[1], ext[2]);
    let span = Span { ext, n, closed, first: &first, frame };
    let (edges, tail) = out[head..].split_at_mut(n_edges * (v + e));
    if (stubs.first > 0 || stubs.last > 0) && cut_ends {
        // Points 0 ..= stubs.first (and stubs.last before the end) lie on the straight stubs of the
        // kept ends, so every vertex before the last of them is straight.
        let quantity = |i: usize| {
            if i < stubs.first || i + stubs.last >= n {
                rule.flat(ext[i], ext[i + 1], ext[i + 2])
            } else {
                rule.vertex(ext[i], ext[i + 1], ext[i + 2])
            }
        };
        let lo = n_edges.min(stubs.first);
        let hi = n_edges.saturating_sub(stubs.last).max(lo);
        for k in (0..lo).chain(hi..n_edges) {
            let part = &mut edges[k * e..(k + 1) * e];
            rule.edge_points(ext[k + 1], ext[k + 2], &quantity(k), &quantity(k + 1), part);
            to_world(frame, part);
        }
        for_edges(hi - lo, e, &mut edges[lo * e..hi * e], parallel, stream, |start, end, part| {
            rule.edges(&span, lo + start..lo + end, part, stream)
        });
    } else {
        for_edges(n_edges, v + e, edges, parallel, stream, |start, end, part| {
            rule.edges(&span, start..end, part, stream)
        });
    }
    if !closed {
        let last = rule.vertex(ext[n - 1], ext[n], ext[n + 1]);
        rule.vertex_points(ext[n], &last, &mut tail[..v]);
        to_world(frame, &mut tail[..v]);
        if topology.keep_ends() {
            let end = out.len() - 1;
            out[0] = frame.to_world(ext[1]);
            out[end] = frame.to_world(ext[n]);
        }
    }
}

/// Maps freshly stored points out of the local frame while they are still in cache.
#[inline]
pub(crate) fn to_world(frame: Frame, points: &mut [Point]) {
    for p in points {
        *p = frame.to_world(*p);
    }
}

/// One level's input: the padded polygon (`ext[padding.before + i] = P_i`, padding filled) of `n`
/// points, its topology, the frame its output is mapped out of, whether threads may share the work,
/// the length of the straight runs at its kept ends (see [`crate::engine::levels::next_stubs`]), and whether
/// it streams its output past the caches ([`crate::kernel::store`]).
#[derive(Clone, Copy)]
pub(crate) struct Level<'a> {
    pub ext: &'a [Point],
    pub n: usize,
    pub topology: Topology,
    pub frame: Frame,
    pub parallel: bool,
    pub stubs: Stubs,
    pub stream: bool,
}

/// The straight runs at the two kept ends of a level that a corner cutter cuts on (see
/// [`crate::engine::levels::next_stubs`]): points `1 ..= first` after the first point and as many
/// before the last. A piece of a curve ([`crate::adaptive`]) has a true end on one side only.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Stubs {
    pub first: usize,
    pub last: usize,
}

impl Stubs {
    /// No stubs known: the caller's own points, or a rule that does not cut on the edges.
    pub(crate) const NONE: Stubs = Stubs { first: 0, last: 0 };

    /// The same length at both ends.
    pub(crate) fn both(length: usize) -> Stubs {
        Stubs { first: length, last: length }
    }
}

const fn tap(offset: i32, weight: f64) -> Tap {
    Tap { offset, weight, slope: 0.0 }
}

const KAPPA: ParamInfo = ParamInfo {
    name: "kappa",
    default: 1.0,
    range: Range::POSITIVE,
    doc: "radius factor κ of eq. (28): the scaled circle stays tangent at the same foot point",
};
const EPS: ParamInfo = ParamInfo {
    name: "eps",
    default: crate::thresholds::TURN_SINE,
    range: Range::ZERO_TO_ONE,
    doc: "a vertex turns only when |sin θ| > eps; edges without two same-way turns take Chaikin's rule",
};

const DEGREE: ParamInfo = ParamInfo {
    name: "degree",
    default: 3.0,
    range: Range {
        low: 2.0,
        high: lane_riesenfeld::MAX_DEGREE as f64,
        low_open: false,
        high_open: false,
        integer: true,
        text: "a whole number in 2 ... 7",
    },
    doc: "the B-spline degree m with linear averages: m - 1 averaging passes per level (3: cubic)",
};

const fn caveat(text: &'static str, evidence: &'static str) -> Caveat {
    Caveat { text, evidence }
}

const fn tension(default: f64, doc: &'static str) -> ParamInfo {
    ParamInfo { name: "w", default, range: Range::OPEN_UNIT, doc }
}

/// Every built-in scheme, in the order the paper introduces them.
pub(crate) static REGISTRY: &[SchemeInfo] = &[
    SchemeInfo {
        name: "chaikin",
        summary: "Chaikin's corner cutting: the quadratic B-spline, C1",
        arity: 2,
        vertex_slots: 0,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(1)-(2)",
        params: &[],
        caveats: &[
            caveat("reproduces no circle: a regular polygon's curve is not round", "roundness"),
        ],
        rule: RuleSpec::Linear(&[&[tap(0, 0.75), tap(1, 0.25)], &[tap(0, 0.25), tap(1, 0.75)]]),
    },
    SchemeInfo {
        name: "dlg4",
        summary: "Dyn-Levin-Gregory 4-point interpolating scheme, C1",
        arity: 2,
        vertex_slots: 1,
        interpolating: true,
        preserves: Preserves::Nothing,
        equations: "(3)-(4)",
        params: &[tension(1.0 / 16.0, "tension w of the 4-point rule")],
        caveats: &[
            caveat("overshoots: the curve bulges past the control polygon's edges, most beside sharp corners", "overshoot"),
        ],
        rule: RuleSpec::Linear(&[
            &[tap(0, 1.0)],
            &[
                Tap { offset: -1, weight: 0.0, slope: -1.0 },
                Tap { offset: 0, weight: 0.5, slope: 1.0 },
                Tap { offset: 1, weight: 0.5, slope: 1.0 },
                Tap { offset: 2, weight: 0.0, slope: -1.0 },
            ],
        ]),
    },
    SchemeInfo {
        name: "quintic",
        summary: "binary scheme of the quintic B-spline N6, C4",
        arity: 2,
        vertex_slots: 1,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(5)-(6)",
        params: &[],
        caveats: &[
            caveat("shrinks most: the curve stays far from the control polygon's corners (a third of a square's side)", "corner_gap"),
        ],
        rule: RuleSpec::Linear(&[
            &[tap(-1, 3.0 / 16.0), tap(0, 5.0 / 8.0), tap(1, 3.0 / 16.0)],
            &[tap(-1, 1.0 / 32.0), tap(0, 15.0 / 32.0), tap(1, 15.0 / 32.0), tap(2, 1.0 / 32.0)],
        ]),
    },
    SchemeInfo {
        name: "quartic3",
        summary: "ternary scheme of the quartic B-spline N5, C3",
        arity: 3,
        vertex_slots: 1,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(7)-(9)",
        params: &[],
        caveats: &[
            caveat("shrinks: the curve stays away from the control polygon's corners", "corner_gap"),
        ],
        rule: RuleSpec::Linear(&[
            &[tap(-1, 5.0 / 27.0), tap(0, 17.0 / 27.0), tap(1, 5.0 / 27.0)],
            &[tap(-1, 5.0 / 81.0), tap(0, 5.0 / 9.0), tap(1, 10.0 / 27.0), tap(2, 1.0 / 81.0)],
            &[tap(-1, 1.0 / 81.0), tap(0, 10.0 / 27.0), tap(1, 5.0 / 9.0), tap(2, 5.0 / 81.0)],
        ]),
    },
    SchemeInfo {
        name: "lian4",
        summary: "Lian's circular-invariant 4-point corner cutting, Chaikin where not locally convex",
        arity: 2,
        vertex_slots: 0,
        interpolating: false,
        preserves: Preserves::Incircle,
        equations: "(25)-(29)",
        params: &[KAPPA, EPS],
        caveats: &[
            caveat("G1 only on general data: the curvature jumps where neighbouring corners' circles meet", "curvature_jumps"),
        ],
        rule: RuleSpec::Local(|p| local(lian4::Lian4 { kappa: p[0], eps: p[1] })),
    },
    SchemeInfo {
        name: "ratbez",
        summary: "corner cutting induced by the rational quadratic Bezier circle arc",
        arity: 2,
        vertex_slots: 0,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(16)-(18)",
        params: &[],
        caveats: &[
            caveat("not circular-invariant: where a polygon's turns differ (a scalene triangle) its curve leaves the incircle", "leaves_incircle"),
        ],
        rule: RuleSpec::Local(|_| local(ratbez::RatBez)),
    },
    SchemeInfo {
        name: "nasri",
        summary: "biarc corner cutting of Nasri et al., as printed (asymmetric)",
        arity: 2,
        vertex_slots: 0,
        interpolating: false,
        preserves: Preserves::Nothing,
        equations: "(19)-(21)",
        params: &[],
        caveats: &[
            caveat("asymmetric as printed: the reversed polygon gives another curve", "reversal"),
        ],
        rule: RuleSpec::Local(|_| local(nasri::Nasri)),
    },
    SchemeInfo {
        name: "lian3",
        summary: "Lian-Wang-Yang 3-point ternary interpolating scheme on circles through three vertices",
        arity: 3,
        vertex_slots: 1,
        interpolating: true,
        preserves: Preserves::Circumcircle,
        equations: "(22)",
        params: &[tension(0.2, "tension w: where the parallel lines start on each edge")],
        caveats: &[
            caveat("folds at w >= 1/4: an edge between two much shorter ones gets new points that cross", "folds"),
            caveat("does not settle on data with sharp reversals: on Alaska's 110m outline the distance between levels \
             stays near 0.33 degrees from level 3 on, so a tolerance there is never reached", "not_settling"),
        ],
        rule: RuleSpec::Local(|p| local(lian3::Lian3::<true> { w: p[0] })),
    },
    SchemeInfo {
        name: "lian3b",
        summary: "Lian-Wang-Yang 3-point binary corner cutting on circles through three vertices",
        arity: 2,
        vertex_slots: 0,
        interpolating: false,
        preserves: Preserves::Circumcircle,
        equations: "(23)",
        params: &[tension(0.2, "tension w: where the parallel lines start on each edge")],
        caveats: &[
            caveat("does not settle on data with sharp reversals: on Alaska's 110m outline the distance between \
                    levels stays near 0.3 degrees from level 3 on, so a tolerance there is never reached", "not_settling"),
        ],
        rule: RuleSpec::Local(|p| local(lian3::Lian3::<false> { w: p[0] })),
    },
    SchemeInfo {
        name: "sabin_dodgson",
        summary: "Sabin-Dodgson circle-preserving 4-point interpolating scheme",
        arity: 2,
        vertex_slots: 1,
        interpolating: true,
        preserves: Preserves::Circumcircle,
        equations: "Sabin & Dodgson 2005 (not in the paper)",
        params: &[],
        caveats: &[
            caveat("keeps samples of a circle on it only where consecutive samples are less than 180 degrees apart", "circle_gaps"),
        ],
        rule: RuleSpec::Local(|_| local(sabin_dodgson::SabinDodgson)),
    },
    SchemeInfo {
        name: "circle_spline",
        summary: "Lane-Riesenfeld with circle averages from the vertices: keeps circles through the points, \
                  curvature continuous",
        arity: 2,
        vertex_slots: 0,
        interpolating: false,
        preserves: Preserves::Circumcircle,
        equations: "Lipovetsky & Dyn 2016 circle average (not in the paper)",
        params: &[DEGREE],
        caveats: &[
            caveat("for points on the curve, not a control polygon: a polygon with an incircle does not become that circle", "not_incircle"),
            caveat("where two normals are within 1e-8 radians of opposite (a hairpin) the average is the linear one", "hairpin"),
        ],
        rule: RuleSpec::Pairs(|p| Arc::new(circle_spline::CircleSpline { degree: p[0] as usize })),
    },
    SchemeInfo {
        name: "incircle_spline",
        summary: "Lane-Riesenfeld with circle averages from the incircle touch points: lian4's circles, \
                  curvature continuous",
        arity: 2,
        vertex_slots: 0,
        interpolating: false,
        preserves: Preserves::Incircle,
        equations: "Lipovetsky & Dyn 2016 circle average on lian4's steps 1-3 (not in the paper)",
        params: &[DEGREE],
        caveats: &[
            caveat("for a control polygon the curve touches: samples of a circle do not stay on it", "off_circle"),
            caveat("no corner cutter: where an edge's touch point and its neighbour's lie unevenly far from their \
             corner, the curve passes beyond the edge", "beyond_edges"),
            caveat("where two normals are within 1e-8 radians of opposite (a hairpin) the average is the linear one", "hairpin"),
        ],
        rule: RuleSpec::Pairs(|p| Arc::new(incircle_spline::IncircleSpline { degree: p[0] as usize })),
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_registry_agrees_with_its_rules() {
        for info in REGISTRY {
            let defaults: Vec<f64> = info.params.iter().map(|p| p.default).collect();
            assert!(info.params.iter().all(|p| p.range.contains(p.default)), "{}", info.name);
            match info.rule {
                RuleSpec::Linear(masks) => {
                    assert_eq!(masks.len(), info.arity, "{}", info.name);
                    assert!(info.params.len() <= 1, "{}: a linear mask has one parameter at most", info.name);
                    let rules = info.masks_with(&defaults).unwrap();
                    let found = linear::LinearScheme::new(info.arity, rules.clone(), None).unwrap();
                    assert_eq!(found.vertex_slots(), info.vertex_slots, "{}", info.name);
                    assert_eq!(info.interpolating, info.vertex_slots > 0 && rules[0] == [(0, 1.0)], "{}", info.name);
                }
                RuleSpec::Local(build) => {
                    let (v, e) = build(&defaults).slots();
                    assert_eq!((v, v + e), (info.vertex_slots, info.arity), "{}", info.name);
                }
                RuleSpec::Pairs(build) => {
                    assert_eq!((info.vertex_slots, info.arity), (0, 2), "{}", info.name);
                    assert_eq!(build(&defaults).degree(), 3, "{}", info.name);
                }
            }
            assert!(!info.caveats.is_empty(), "{}: say which data it does not suit", info.name);
        }
    }
}
