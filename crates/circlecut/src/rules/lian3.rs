//! `lian3` (ternary, interpolating) and `lian3b` (binary, corner cutting): the 3-point
//! circular-invariant schemes of Lian, Wang and Yang, eqs. (22)–(23).
//!
//! At vertex `P_k`, with `C_k` the circle through `P_{k−1}, P_k, P_{k+1}`, `left_k` is where the line
//! through `A = wP_{k−1} + (1−w)P_k` parallel to `P_{k+1}P_k` meets `C_k` on the arc before `P_k`, and
//! `right_k` the mirror construction after it. Both come from the power of a point,
//! `|A + ξd − c|² = ρ²` ⇔ `|d|²ξ² + 2(w d·e + |d|²/2)ξ − w(1−w)|e|² = 0` (`d` the direction,
//! `e` the chord from `A`'s vertex to its neighbour, `d = P_k − P_{k+1}`, `e = P_{k−1} − P_k` for left),
//! which needs no circumcentre: the centre of a nearly straight triple is far away and imprecise,
//! while these coefficients stay exact to rounding.

use super::LocalRule;
use crate::point::unit_turn;
use crate::thresholds::TURN_SINE;
use crate::Point;

/// Both schemes: `TERNARY` keeps every vertex between the two new points of its edges (`lian3`),
/// otherwise the new points alone make the next level (`lian3b`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lian3<const TERNARY: bool> {
    pub w: f64,
}

/// The two circle points a vertex contributes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ArcPoints {
    left: Point,
    right: Point,
}

/// `left_k` and `right_k` of vertex `p` (docs/schemes.md §4.3). The quadratic below has a finite
/// limit as the turn vanishes, so a straight triple (its circle a line) takes that limit, and the
/// rule is continuous where a turn sine crosses ε; a straight triple that folds back on itself keeps
/// the chord points `ξ = η = 0`, as do zero-length edges.
#[inline]
fn arc_points(w: f64, prev: Point, p: Point, next: Point) -> ArcPoints {
    let (left, right) = (p.lerp(prev, w), p.lerp(next, w));
    match unit_turn(prev, p, next) {
        Some((sine, cosine, lu, lv)) if sine.abs() > TURN_SINE || cosine > 0.0 => {
            let (u, v) = ((p - prev) * (1.0 / lu), (next - p) * (1.0 / lv));
            // left moves along −v, right along u, each by a multiple of the other edge's length.
            ArcPoints {
                left: left - v * (lu * reach(w, cosine, lv / lu)),
                right: right + u * (lv * reach(w, cosine, lu / lv)),
            }
        }
        _ => ArcPoints { left, right },
    }
}

/// The quadratic above in units of the chord `e` the point starts on: `x = ξ|d|/|e|` solves
/// `x² + 2(w cos θ + ρ/2)x − w(1 − w) = 0` with `ρ = |d|/|e|`; its root `x ≥ 0`, from the form that
/// does not cancel. Dimensionless, so no length ratio can overflow it into NaN.
#[inline]
fn reach(w: f64, cosine: f64, ratio: f64) -> f64 {
    let b = w * cosine + ratio / 2.0;
    let c = w * (1.0 - w);
    let root = (b * b + c).sqrt();
    if b > 0.0 {
        c / (b + root)
    } else {
        root - b
    }
}

impl<const TERNARY: bool> LocalRule for Lian3<TERNARY> {
    type Vertex = ArcPoints;
    const VERTEX_SLOTS: usize = TERNARY as usize;
    const EDGE_SLOTS: usize = 2;

    #[inline]
    fn vertex(&self, prev: Point, p: Point, next: Point) -> ArcPoints {
        arc_points(self.w, prev, p, next)
    }

    #[inline]
    fn vertex_points(&self, p: Point, _vp: &ArcPoints, out: &mut [Point]) {
        if TERNARY {
            out[0] = p;
        }
    }

    #[inline]
    fn edge_points(&self, _p: Point, _q: Point, vp: &ArcPoints, vq: &ArcPoints, out: &mut [Point]) {
        out[0] = vp.right;
        out[1] = vq.left;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on_unit_circle(angle: f64) -> Point {
        Point::new(angle.cos(), angle.sin())
    }

    #[test]
    fn arc_points_lie_on_the_circle_between_the_right_vertices() {
        let (a, b, c) = (on_unit_circle(0.2), on_unit_circle(1.1), on_unit_circle(1.5));
        for &w in &[0.2, 1.0 / 3.0, 0.5, 0.8] {
            let arc = arc_points(w, a, b, c);
            assert!((arc.left.length() - 1.0).abs() < 1e-15 && (arc.right.length() - 1.0).abs() < 1e-15);
            let (left, right) = (arc.left.y.atan2(arc.left.x), arc.right.y.atan2(arc.right.x));
            assert!(0.2 < left && left < 1.1, "left {left}");
            assert!(1.1 < right && right < 1.5, "right {right}");
        }
    }

    /// The closed form of docs/schemes.md §4.3 for a straight triple, written out independently.
    fn straight_limit(w: f64, a: f64, b: f64) -> f64 {
        (((b + 2.0 * w * a).powi(2) + 4.0 * w * (1.0 - w) * a * a).sqrt() - (b + 2.0 * w * a)) / 2.0
    }

    #[test]
    fn collinear_triples_take_the_limit_of_the_circle_rule() {
        // The contract's check value.
        let arc = arc_points(1.0 / 3.0, Point::new(-1.0, 0.0), Point::ZERO, Point::new(1.0, 0.0));
        assert!((arc.left.x + 0.45743).abs() < 1e-5 && arc.left.y == 0.0, "{:?}", arc.left);
        // Uneven edges: left moves back by ℓ(a, b), right forward by ℓ(b, a).
        let (w, a, b) = (0.2, 4.0, 1.5);
        let arc = arc_points(w, Point::new(-a, 0.0), Point::ZERO, Point::new(b, 0.0));
        assert!((arc.left.x - (-w * a - straight_limit(w, a, b))).abs() < 1e-15, "{:?}", arc.left);
        assert!((arc.right.x - (w * b + straight_limit(w, b, a))).abs() < 1e-15, "{:?}", arc.right);
        // Zero-length edges and straight fold-backs keep the chord points.
        let repeated = arc_points(0.25, Point::ZERO, Point::ZERO, Point::new(8.0, 0.0));
        assert_eq!(repeated.right, Point::new(2.0, 0.0));
        let back = arc_points(0.25, Point::new(-4.0, 0.0), Point::ZERO, Point::new(-8.0, 0.0));
        assert_eq!((back.left, back.right), (Point::new(-1.0, 0.0), Point::new(-2.0, 0.0)));
    }

    #[test]
    fn bending_a_straight_triple_moves_its_points_continuously() {
        for w in [0.2, 1.0 / 3.0, 0.45] {
            let straight = arc_points(w, Point::new(-1.0, 0.0), Point::ZERO, Point::new(1.3, 0.0));
            for bend in [1e-9, -1e-9, 1e-13, 1e-11] {
                let next = Point::new(1.3 * f64::cos(bend), 1.3 * f64::sin(bend));
                let bent = arc_points(w, Point::new(-1.0, 0.0), Point::ZERO, next);
                let moved = (bent.left - straight.left).length().max((bent.right - straight.right).length());
                assert!(moved < 1e-8, "w {w} bend {bend}: moved {moved}");
            }
        }
    }
}
