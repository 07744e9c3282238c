//! The level loop shared by every nonlinear scheme.
//!
//! A nonlinear rule here is "per-vertex quantities, then per-edge points": each vertex quantity is
//! computed once from its three-point neighbourhood and shared by both adjacent edges, and an edge's
//! new points depend on its two end points and their two vertex quantities — a 4-point rule.

use crate::frame::Frame;
use crate::{Padding, Point, Topology};

/// The neighbours a local rule reads beyond the polygon: `P₋₁` and `P_n`.
pub(crate) const LOCAL_PADDING: Padding = Padding { before: 1, after: 1 };

pub(crate) trait LocalRule {
    /// What a rule needs to know about one vertex.
    type Vertex: Copy;
    /// Points attached to each vertex, emitted before the points on its outgoing edge.
    const VERTEX_SLOTS: usize;
    /// Points put on each edge, nearest its first vertex first.
    const EDGE_SLOTS: usize;

    fn vertex(&self, prev: Point, p: Point, next: Point) -> Self::Vertex;

    /// Writes the `VERTEX_SLOTS` points attached to vertex `p`.
    fn vertex_points(&self, _p: Point, _vp: &Self::Vertex, _out: &mut [Point]) {}

    /// Writes the `EDGE_SLOTS` points on the edge from `p` to `q`.
    fn edge_points(&self, p: Point, q: Point, vp: &Self::Vertex, vq: &Self::Vertex, out: &mut [Point]);
}

/// One level of a local rule. `ext[i + 1] = P_i` for `i` in `-1 ..= n` (padding filled); `out` has
/// exactly [`level_len`] points.
pub(crate) fn refine_local<R: LocalRule>(
    rule: &R,
    ext: &[Point],
    n: usize,
    topology: Topology,
    out: &mut [Point],
    frame: Frame,
) {
    let (v, e) = (R::VERTEX_SLOTS, R::EDGE_SLOTS);
    let closed = topology.is_closed();
    let cut_ends = topology.keep_ends() && v == 0;
    let mut o = 0;
    if cut_ends {
        out[0] = frame.to_world(ext[1]);
        o = 1;
    }
    let n_edges = if closed { n } else { n - 1 };
    let first = rule.vertex(ext[0], ext[1], ext[2]);
    let mut current = first;
    for k in 0..n_edges {
        // On a closed polygon the last edge ends at P₀, whose quantity is already known.
        let next = if closed && k + 1 == n { first } else { rule.vertex(ext[k + 1], ext[k + 2], ext[k + 3]) };
        rule.vertex_points(ext[k + 1], &current, &mut out[o..o + v]);
        rule.edge_points(ext[k + 1], ext[k + 2], &current, &next, &mut out[o + v..o + v + e]);
        to_world(frame, &mut out[o..o + v + e]);
        o += v + e;
        current = next;
    }
    if !closed {
        rule.vertex_points(ext[n], &current, &mut out[o..o + v]);
        to_world(frame, &mut out[o..o + v]);
        o += v;
        if cut_ends {
            out[o] = frame.to_world(ext[n]);
        } else if topology.keep_ends() {
            out[0] = frame.to_world(ext[1]);
            out[o - 1] = frame.to_world(ext[n]);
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
