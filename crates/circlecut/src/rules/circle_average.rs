//! The circle average of two point-normal pairs (Lipovetsky & Dyn 2016) at weight ½: the state and
//! the one operation of the circle-average schemes (docs/schemes.md §6).
//!
//! For `(p0, n0)`, `(p1, n1)` with `θ` the signed angle from `n0` to `n1`, the contract's
//! `p = p0 + [sin(θ/4) / sin(θ/2)] · R(−θ/4)(p1 − p0)` is, at weight ½, the chord's midpoint moved
//! off the chord by `tan(θ/4)` of half its length: `p = (p0 + p1)/2 + tan(θ/4) · (p1 − p0)⊥ / 2`, with
//! `⊥` the right-hand quarter turn. The normal is the bisector `n = (n0 + n1)/|n0 + n1|`. With
//! `c = |n0 + n1| / 2 = cos(θ/2)` and `s = n0 × n = sin(θ/2)`, `tan(θ/4) = s / (1 + c)`: one square
//! root, one division and no trigonometric call, and no cancellation anywhere below a hairpin.

use crate::kernel::buffers::Zeroable;
use crate::thresholds::HAIRPIN;
use crate::Point;

/// A point of a level and the unit normal the curve has there (on its right-hand side).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Pair {
    pub p: Point,
    pub n: Point,
}

// SAFETY: a Pair is two Points (repr(C), 32 bytes of f64); all-zero bytes are two zero Points.
unsafe impl Zeroable for Pair {}

impl Pair {
    pub(crate) const fn new(p: Point, n: Point) -> Pair {
        Pair { p, n }
    }
}

/// The circle average of `a` and `b` at weight ½. Where the normals are within [`HAIRPIN`] of
/// opposite (the circle through both is not defined by them), the linear average: the midpoint, with
/// the chord's right-hand normal (or `a`'s when the points coincide).
#[inline]
pub(crate) fn circle_average(a: &Pair, b: &Pair) -> Pair {
    let (d, sum) = (b.p - a.p, a.n + b.n);
    let length = sum.length();
    let mid = a.p.lerp(b.p, 0.5);
    // NaN cannot arise from unit normals; `<=` also takes a hairpin of exactly opposite normals (length 0).
    if length <= HAIRPIN {
        let chord = d.length();
        let n = if chord > 0.0 { d.right_normal() * (1.0 / chord) } else { a.n };
        return Pair::new(mid, n);
    }
    // tan(θ/4) = sin(θ/2) / (1 + cos(θ/2)) = cross(n0, sum) / D with D = |sum| (1 + |sum|/2): one
    // division gives both 1/|sum| and 1/D.
    let denominator = length + 0.5 * (sum.x * sum.x + sum.y * sum.y);
    let reciprocal = 1.0 / (length * denominator);
    let n = sum * (denominator * reciprocal);
    let tan_quarter = a.n.cross(sum) * (length * reciprocal);
    Pair::new(mid + d.right_normal() * (0.5 * tan_quarter), n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn on_circle(angle: f64, r: f64, centre: Point) -> Pair {
        let n = Point::new(angle.cos(), angle.sin());
        Pair::new(centre + n * r, n)
    }

    #[test]
    fn averages_points_of_one_circle_at_the_middle_of_their_arc() {
        let centre = Point::new(3.0, -2.0);
        for (a0, a1) in [(0.0, 0.3), (1.0, 2.9), (-2.0, 0.5), (0.2, 0.2 + 1e-9), (-0.5, -3.0)] {
            let m = circle_average(&on_circle(a0, 2.5, centre), &on_circle(a1, 2.5, centre));
            let expected = on_circle((a0 + a1) / 2.0, 2.5, centre);
            assert!((m.p - expected.p).length() < 1e-15 * 4.0, "{a0} {a1}: {:?} {:?}", m.p, expected.p);
            assert!((m.n - expected.n).length() < 1e-15 * 2.0);
        }
    }

    #[test]
    fn is_symmetric_and_the_linear_average_for_equal_normals() {
        let a = Pair::new(Point::new(0.0, 0.0), Point::new(0.6, -0.8));
        let b = Pair::new(Point::new(2.0, 1.0), Point::new(-0.28, -0.96));
        let (ab, ba) = (circle_average(&a, &b), circle_average(&b, &a));
        assert!((ab.p - ba.p).length() < 1e-15 && (ab.n - ba.n).length() < 1e-15);
        let straight = circle_average(&a, &Pair::new(Point::new(4.0, 3.0), a.n));
        assert_eq!((straight.p, straight.n), (Point::new(2.0, 1.5), a.n));
    }

    #[test]
    fn hairpins_take_the_linear_average_and_stay_finite() {
        let a = Pair::new(Point::new(0.0, 0.0), Point::new(0.0, 1.0));
        let b = Pair::new(Point::new(2.0, 0.0), Point::new(0.0, -1.0));
        let m = circle_average(&a, &b);
        assert_eq!((m.p, m.n), (Point::new(1.0, 0.0), Point::new(0.0, -1.0)));
        // Nearly opposite, beyond the hairpin tolerance: the circle average, still finite.
        let turned = (PI - 1e-6_f64).sin_cos();
        let b = Pair::new(Point::new(2.0, 0.0), Point::new(-turned.0, turned.1));
        let m = circle_average(&Pair::new(Point::ZERO, Point::new(0.0, 1.0)), &b);
        assert!(m.p.x.is_finite() && m.p.y.is_finite() && (m.n.length() - 1.0).abs() < 1e-15);
        let same = circle_average(&a, &Pair::new(a.p, Point::new(0.0, -1.0)));
        assert_eq!((same.p, same.n), (a.p, a.n));
    }
}
