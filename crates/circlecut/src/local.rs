//! The level loop shared by every nonlinear scheme.
//!
//! A nonlinear rule here is "per-vertex quantities, then per-edge points": each vertex quantity is
//! computed once from its three-point neighbourhood and shared by both adjacent edges, and an edge's
//! new points depend on its two end points and their two vertex quantities — a 4-point rule.

use crate::frame::Frame;
use crate::parallel::for_edges;
use crate::{Padding, Point, Topology};

/// The neighbours a local rule reads beyond the polygon: `P₋₁` and `P_n`.
pub(crate) const LOCAL_PADDING: Padding = Padding { before: 1, after: 1 };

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
    /// from `vertex` (spec §5); the default, for rules whose points leave the edges, is `vertex`.
    fn flat(&self, prev: Point, p: Point, next: Point) -> Self::Vertex {
        self.vertex(prev, p, next)
    }

    /// Writes the `VERTEX_SLOTS` points attached to vertex `p`.
    fn vertex_points(&self, _p: Point, _vp: &Self::Vertex, _out: &mut [Point]) {}

    /// Writes the `EDGE_SLOTS` points on the edge from `p` to `q`.
    fn edge_points(&self, p: Point, q: Point, vp: &Self::Vertex, vq: &Self::Vertex, out: &mut [Point]);

    /// The points of edges `start..end` into `part`, mapped out of `frame`. The default takes one
    /// vertex at a time, each quantity computed once; a rule may replace it with a faster loop that
    /// gives the same results.
    #[allow(clippy::too_many_arguments)]
    /// `stream`: the level is large enough for streaming stores ([`crate::store`]); a rule may ignore it.
    #[allow(clippy::too_many_arguments)]
    fn edges(&self, ext: &[Point], n: usize, closed: bool, first: &Self::Vertex, start: usize, end: usize,
             part: &mut [Point], frame: Frame, stream: bool) {
        let _ = stream;
        default_edges(self, ext, n, closed, first, start, end, part, frame);
    }
}

/// [`LocalRule::edges`]' default loop.
#[allow(clippy::too_many_arguments)]
pub(crate) fn default_edges<R: LocalRule + ?Sized>(rule: &R, ext: &[Point], n: usize, closed: bool, first: &R::Vertex,
                                                   start: usize, end: usize, part: &mut [Point], frame: Frame) {
    let (v, e) = (R::VERTEX_SLOTS, R::EDGE_SLOTS);
    // A chunk starts by working out its first vertex; every other quantity is computed once.
    let mut current = if start == 0 { *first } else { rule.vertex(ext[start], ext[start + 1], ext[start + 2]) };
    let mut o = 0;
    for k in start..end {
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
/// exactly [`level_len`] points: the kept first point of a corner cutter, the points of every edge in
/// order, those of the last vertex of an open polygon, its kept last point. `stubs`: how many points
/// after the first (and before the last) of a kept-end curve lie on its straight end stubs (0: none
/// known, as for the caller's own points).
pub(crate) fn refine_local<R: LocalRule + Sync>(rule: &R, level: &Level, out: &mut [Point]) {
    let Level { ext, n, topology, frame, parallel, stubs, stream } = *level;
    let (v, e) = (R::VERTEX_SLOTS, R::EDGE_SLOTS);
    let closed = topology.is_closed();
    let cut_ends = topology.keep_ends() && v == 0;
    let n_edges = if closed { n } else { n - 1 };
    let head = usize::from(cut_ends);
    let first = rule.vertex(ext[0], ext[1], ext[2]);
    let (edges, tail) = out[head..].split_at_mut(n_edges * (v + e));
    if stubs > 0 && cut_ends {
        // Points 0 ..= stubs (and as many at the other end) lie on the straight stubs of the kept ends,
        // so every vertex before the last of them is straight.
        let quantity = |i: usize| {
            if i < stubs || i + stubs >= n {
                rule.flat(ext[i], ext[i + 1], ext[i + 2])
            } else {
                rule.vertex(ext[i], ext[i + 1], ext[i + 2])
            }
        };
        let lo = n_edges.min(stubs);
        let hi = n_edges.saturating_sub(stubs).max(lo);
        for k in (0..lo).chain(hi..n_edges) {
            let part = &mut edges[k * e..(k + 1) * e];
            rule.edge_points(ext[k + 1], ext[k + 2], &quantity(k), &quantity(k + 1), part);
            to_world(frame, part);
        }
        for_edges(hi - lo, e, &mut edges[lo * e..hi * e], parallel, stream, |start, end, part| {
            rule.edges(ext, n, closed, &first, lo + start, lo + end, part, frame, stream)
        });
    } else {
        for_edges(n_edges, v + e, edges, parallel, stream, |start, end, part| {
            rule.edges(ext, n, closed, &first, start, end, part, frame, stream)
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
/// the length of the straight runs at its kept ends (see [`next_stubs`]), and whether it streams its
/// output past the caches ([`crate::store`]).
#[derive(Clone, Copy)]
pub(crate) struct Level<'a> {
    pub ext: &'a [Point],
    pub n: usize,
    pub topology: Topology,
    pub frame: Frame,
    pub parallel: bool,
    pub stubs: usize,
    pub stream: bool,
}

/// The size of one level's output: `a·n` closed; open, `v` points per vertex and `a − v` per edge,
/// plus the two kept end points of a corner-cutting rule (`v = 0`).
pub(crate) fn level_len(arity: usize, vertex_slots: usize, n: usize, topology: Topology) -> Option<usize> {
    match topology {
        Topology::Closed => arity.checked_mul(n),
        Topology::Open { keep_ends } => {
            let edges = (arity - vertex_slots).checked_mul(n - 1)?;
            let ends = if keep_ends && vertex_slots == 0 { 2 } else { 0 };
            vertex_slots.checked_mul(n)?.checked_add(edges)?.checked_add(ends)
        }
    }
}

/// The stub length of the next level: a rule that cuts on the edges keeps the cuts of a straight run
/// on it, so the first level makes a run of 2 points after the kept end and every further one doubles it.
pub(crate) fn next_stubs(stubs: usize) -> usize {
    if stubs == 0 {
        2
    } else {
        stubs.saturating_mul(2)
    }
}
