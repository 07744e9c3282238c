//! `incircle_spline`: Lane–Riesenfeld with circle averages, starting from one pair per edge where the
//! circle tangent to it and its two neighbours touches it (lian4's setting, docs/schemes.md §6). Every
//! polygon with an incircle starts from points of that circle with its normals, so its curve stays on
//! it; on general data the limit is curvature continuous (degree ≥ 3).
//!
//! The touch point on `E_k` is at `t_k / (t_k + t_{k+1})` of the edge from `P_k`, `t = tan(θ/2)` of the
//! turns at its ends (the contract's `L cot h₀ / (cot h₀ + cot h₁)`: `cot` of half an interior angle
//! is `tan` of half the turn), computed as lian4 computes its turns; where the turns differ in sign or
//! one is below ε (or their sum is no normal number), the edge's midpoint.

use super::circle_average::Pair;
use super::circle_spline::{direction_of_run, unit};
use super::lane_riesenfeld::PairRule;
use super::lian4::{Lian4, Turn};
use crate::thresholds::TURN_SINE;
use crate::{Point, Topology};

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct IncircleSpline {
    pub degree: usize,
}

const TURNS: Lian4 = Lian4 { kappa: 1.0, eps: TURN_SINE };

/// The unit right-hand normal of edge `k` from `p` to `q`; for an edge of no length (a repeated
/// point), of the direction the nearest other point gives ([`direction_of_run`]), so that the rule
/// commutes with every similarity.
fn edge_normal(p: Point, q: Point, polygon: &[Point], k: usize, closed: bool) -> Point {
    let direction = unit(q - p).or_else(|| direction_of_run(polygon, k, closed));
    direction.unwrap_or(Point::new(1.0, 0.0)).right_normal()
}

/// Where on the edge from `p` to `q` the circle tangent to it and its neighbours touches it.
fn touch_fraction(a: &Turn, b: &Turn) -> f64 {
    let sum = a.half_tan + b.half_tan;
    if a.direction == b.direction && a.direction != 0 && sum.is_normal() {
        a.half_tan / sum
    } else {
        0.5
    }
}

impl PairRule for IncircleSpline {
    fn degree(&self) -> usize {
        self.degree
    }

    fn initial_len(&self, n: usize, topology: Topology) -> usize {
        match topology {
            Topology::Closed => n,
            Topology::Open { keep_ends: true } => n.saturating_add(1),
            Topology::Open { keep_ends: false } => n.saturating_sub(1),
        }
    }

    fn min_points(&self, topology: Topology) -> usize {
        match topology {
            Topology::Closed => 3,
            Topology::Open { keep_ends: true } => self.degree.saturating_sub(2).max(2),
            // n − 1 edge pairs make 2n − 2 − m points: at least n (so that a level's points can be
            // subdivided again) from n = m + 2 on.
            Topology::Open { keep_ends: false } => self.degree + 2,
        }
    }

    fn initial(&self, ext: &[Point], n: usize, topology: Topology, out: &mut [Pair]) {
        let closed = topology.is_closed();
        let edges = if closed { n } else { n - 1 };
        // Vertex k's turn, from ext[k], ext[k + 1], ext[k + 2]; on a closed polygon the last edge ends at P₀.
        let turn = |k: usize| {
            let k = if closed && k == n { 0 } else { k };
            TURNS.turn(ext[k], ext[k + 1], ext[k + 2])
        };
        let point = |k: usize| ext[if closed && k == n { 1 } else { k + 1 }];
        let head = usize::from(topology.keep_ends());
        let polygon = &ext[1..=n];
        let mut start = turn(0);
        for k in 0..edges {
            let end = turn(k + 1);
            let (p, q) = (point(k), point(k + 1));
            let normal = edge_normal(p, q, polygon, k, closed);
            out[head + k] = Pair::new(p.lerp(q, touch_fraction(&start, &end)), normal);
            start = end;
        }
        if topology.keep_ends() {
            out[0] = Pair::new(ext[1], out[1].n);
            out[edges + 1] = Pair::new(ext[n], out[edges].n);
        }
    }
}

/// incircle_spline's first pairs of a polygon padded by one point each side (`ext`, in its frame):
/// the touch points of its edges with the circles of their corners, and the edges' normals.
pub(crate) fn touch_pairs(ext: &[Point], n: usize, topology: Topology) -> Vec<Pair> {
    let rule = IncircleSpline { degree: 3 };
    let mut out = vec![Pair::default(); rule.initial_len(n, topology)];
    rule.initial(ext, n, topology, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::padded;
    use crate::{Padding, Phantom};

    fn pairs(points: &[Point], topology: Topology) -> Vec<Pair> {
        let rule = IncircleSpline { degree: 3 };
        let ext = padded(points, topology, Padding { before: 1, after: 1 }, Phantom::Mirror).unwrap();
        let mut out = vec![Pair::default(); rule.initial_len(points.len(), topology)];
        rule.initial(&ext, points.len(), topology, &mut out);
        out
    }

    #[test]
    fn a_triangle_starts_from_the_touch_points_of_its_incircle() {
        let t = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(1.0, 3.0)];
        let (a, b, c) = ((t[1] - t[2]).length(), (t[2] - t[0]).length(), (t[0] - t[1]).length());
        let centre = (t[0] * a + t[1] * b + t[2] * c) * (1.0 / (a + b + c));
        let r = 2.0 * 6.0 / (a + b + c);
        for q in pairs(&t, Topology::Closed) {
            assert!(((q.p - centre).length() - r).abs() < 1e-15 * 4.0);
            // The normal points away from the centre: the right-hand side of a counter-clockwise polygon.
            assert!(((q.p - centre) * (1.0 / r) - q.n).length() < 1e-15 * 4.0, "{q:?}");
        }
    }

    #[test]
    fn open_polygons_keep_their_ends_as_pairs() {
        let line = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(2.0, 1.0)];
        let kept = pairs(&line, Topology::Open { keep_ends: true });
        assert_eq!(kept.len(), 4);
        assert_eq!((kept[0].p, kept[3].p), (line[0], line[2]));
        assert_eq!(pairs(&line, Topology::Open { keep_ends: false }).len(), 2);
    }
}
