//! `lian3` (ternary, interpolating) and `lian3b` (binary, corner cutting): the 3-point
//! circular-invariant schemes of Lian, Wang and Yang, eqs. (22)–(23).
//!
//! At vertex `P_k`, with `C_k` the circle through `P_{k−1}, P_k, P_{k+1}`, `left_k` is where the line
//! through `A = wP_{k−1} + (1−w)P_k` parallel to `P_{k+1}P_k` meets `C_k` on the arc before `P_k`, and
//! `right_k` the mirror construction after it. Both come from the power of a point,
//! `|A + ξd − c|² = ρ²` ⇔ `|d|²ξ² + 2(w d·(P_{k−1} − P_k) + |d|²/2)ξ − w(1−w)|P_{k−1}P_k|² = 0`,
//! which needs no circumcentre: the centre of a nearly straight triple is far away and imprecise,
//! while these coefficients stay exact to rounding.

use crate::local::LocalRule;
use crate::tolerance::TURN_SINE;
use crate::Point;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lian3 {
    pub w: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lian3b {
    pub w: f64,
}

/// The two circle points a vertex contributes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ArcPoints {
    left: Point,
    right: Point,
}

/// `left_k` and `right_k` of vertex `p`; on a collinear triple (its circle a line) `ξ = η = 0`.
#[inline]
fn arc_points(w: f64, prev: Point, p: Point, next: Point) -> ArcPoints {
    let left = p.lerp(prev, w);
    let right = p.lerp(next, w);
    let (u, v) = (p - prev, next - p);
    let lengths = u.length() * v.length();
    if lengths == 0.0 || (u.cross(v) / lengths).abs() <= TURN_SINE {
        return ArcPoints { left, right };
    }
    // left moves along −v from the chord −u; the root depends on them only through d·e, |d|², |e|².
    ArcPoints { left: left - v * nonnegative_root(w, v, u), right: right + u * nonnegative_root(w, u, v) }
}

/// The root `ξ ≥ 0` of `|d|²ξ² + 2(w d·e + |d|²/2)ξ − w(1−w)|e|² = 0`, where `d` is the direction the
/// point moves in and `e` the chord it starts on, each from the form that does not cancel.
#[inline]
fn nonnegative_root(w: f64, d: Point, e: Point) -> f64 {
    let dd = d.length_squared();
    let b = w * d.dot(e) + dd / 2.0;
    let c = w * (1.0 - w) * e.length_squared();
    let root = (b * b + dd * c).sqrt();
    if b > 0.0 {
        c / (b + root)
    } else {
        (root - b) / dd
    }
}

impl LocalRule for Lian3 {
    type Vertex = ArcPoints;
    const VERTEX_SLOTS: usize = 1;
    const EDGE_SLOTS: usize = 2;

    #[inline]
    fn vertex(&self, prev: Point, p: Point, next: Point) -> ArcPoints {
        arc_points(self.w, prev, p, next)
    }

    #[inline]
    fn vertex_points(&self, p: Point, _vp: &ArcPoints, out: &mut [Point]) {
        out[0] = p;
    }

    #[inline]
    fn edge_points(&self, _p: Point, _q: Point, vp: &ArcPoints, vq: &ArcPoints, out: &mut [Point]) {
        out[0] = vp.right;
        out[1] = vq.left;
    }
}

impl LocalRule for Lian3b {
    type Vertex = ArcPoints;
    const VERTEX_SLOTS: usize = 0;
    const EDGE_SLOTS: usize = 2;

    #[inline]
    fn vertex(&self, prev: Point, p: Point, next: Point) -> ArcPoints {
        arc_points(self.w, prev, p, next)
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

    #[test]
    fn collinear_triples_take_the_chord_points() {
        let arc = arc_points(0.25, Point::ZERO, Point::new(4.0, 0.0), Point::new(8.0, 0.0));
        assert_eq!(arc.left, Point::new(3.0, 0.0));
        assert_eq!(arc.right, Point::new(5.0, 0.0));
        let repeated = arc_points(0.25, Point::ZERO, Point::ZERO, Point::new(8.0, 0.0));
        assert_eq!(repeated.right, Point::new(2.0, 0.0));
    }
}
