//! `lian4`: Lian's circular-invariant 4-point corner-cutting scheme (the paper's §2, eqs. (25)–(29)),
//! with the radius factor κ of (28) read as in the spec and the adaptive Chaikin fallback.
//!
//! On edge `E_k` the circle tangent to the lines of `E_{k−1}, E_k, E_{k+1}` touches `E_k` at a foot
//! point `F` with `|P_k F| = r·tan(θ_k/2)` and `|F P_{k+1}| = r·tan(θ_{k+1}/2)`. The new points are
//! where the tangents of that circle (scaled by κ about `F`) perpendicular to `cP_k` and `cP_{k+1}`
//! cross the edge, which gives `ω = t·R / ((R + κ)(t_k + t_{k+1}))`, `R = √(t² + κ²)`: no angle, no
//! trigonometric call, and `r` cancels.

use crate::local::LocalRule;
use crate::point::unit_turn;
use crate::Point;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lian4 {
    pub kappa: f64,
    pub eps: f64,
}

/// The turn at a vertex: signed sine and `tan(θ/2)` of the turning angle θ.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Turn {
    pub sine: f64,
    pub half_tan: f64,
}

impl Turn {
    /// The signed sine and `tan(θ/2)`, each from the branch without cancellation: `sin θ/(1 + cos θ)`
    /// while `cos θ ≥ 0`, `(1 − cos θ)/sin θ` beyond. A zero-length edge gives a zero turn.
    #[inline]
    pub fn at(prev: Point, p: Point, next: Point) -> Turn {
        let Some((sine, cosine, _, _)) = unit_turn(prev, p, next) else {
            return Turn { sine: 0.0, half_tan: 0.0 };
        };
        let half_tan = if cosine >= 0.0 { sine.abs() / (1.0 + cosine) } else { (1.0 - cosine) / sine.abs() };
        Turn { sine, half_tan }
    }
}

impl Lian4 {
    /// The two cut ratios `(ω₁, ω₂)` of an edge whose end turns are `a` and `b`.
    #[inline]
    pub fn weights(&self, a: &Turn, b: &Turn) -> (f64, f64) {
        let locally_convex = a.sine * b.sine > 0.0 && a.sine.abs() > self.eps && b.sine.abs() > self.eps;
        let sum = a.half_tan + b.half_tan;
        if !(locally_convex && sum.is_finite()) {
            return (0.25, 0.25);
        }
        (a.half_tan / sum * self.radius_share(a.half_tan), b.half_tan / sum * self.radius_share(b.half_tan))
    }

    /// `R/(R + κ)` with `R = √(t² + κ²)`, scaled so that no square overflows.
    #[inline]
    fn radius_share(&self, t: f64) -> f64 {
        let (big, small) = if t > self.kappa { (t, self.kappa) } else { (self.kappa, t) };
        let r = big * (1.0 + (small / big) * (small / big)).sqrt();
        r / (r + self.kappa)
    }
}

impl LocalRule for Lian4 {
    type Vertex = Turn;
    const VERTEX_SLOTS: usize = 0;
    const EDGE_SLOTS: usize = 2;

    #[inline]
    fn vertex(&self, prev: Point, p: Point, next: Point) -> Turn {
        Turn::at(prev, p, next)
    }

    #[inline]
    fn edge_points(&self, p: Point, q: Point, vp: &Turn, vq: &Turn, out: &mut [Point]) {
        let (w1, w2) = self.weights(vp, vq);
        out[0] = p.lerp(q, w1);
        out[1] = q.lerp(p, w2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn turn_of_angle(theta: f64) -> Turn {
        Turn::at(Point::new(-1.0, 0.0), Point::ZERO, Point::new(theta.cos(), theta.sin()))
    }

    #[test]
    fn kappa_one_is_the_papers_equation_29() {
        let rule = Lian4 { kappa: 1.0, eps: 1e-12 };
        for &(ta, tb) in &[(0.3, 0.4), (1.0, 2.0), (PI / 2.0, PI / 2.0), (2.9, 0.1)] {
            let (w1, w2) = rule.weights(&turn_of_angle(ta), &turn_of_angle(tb));
            // (29) with α = π − θ: ω₁ = tan(θ_k/4) / (cos(θ_k/2)(tan(θ_k/2) + tan(θ_{k+1}/2))).
            let denominator = (ta / 2.0).tan() + (tb / 2.0).tan();
            let e1 = (ta / 4.0).tan() / ((ta / 2.0).cos() * denominator);
            let e2 = (tb / 4.0).tan() / ((tb / 2.0).cos() * denominator);
            assert!((w1 - e1).abs() < 1e-14 && (w2 - e2).abs() < 1e-14, "{ta} {tb}: {w1} {e1} {w2} {e2}");
        }
    }

    #[test]
    fn square_cuts_like_the_octagon() {
        // On a square the new points are the corners of the regular octagon around the same incircle:
        // each cut is (2 − √2)/2 of an edge.
        let rule = Lian4 { kappa: 1.0, eps: 1e-12 };
        let t = turn_of_angle(PI / 2.0);
        let (w1, w2) = rule.weights(&t, &t);
        let expected = (2.0 - 2f64.sqrt()) / 2.0;
        assert!((w1 - expected).abs() < 1e-15 && (w2 - expected).abs() < 1e-15);
    }

    #[test]
    fn opposite_turns_and_flat_vertices_fall_back_to_chaikin() {
        let rule = Lian4 { kappa: 1.0, eps: 1e-12 };
        let left = turn_of_angle(0.5);
        let right = turn_of_angle(-0.5);
        assert_eq!(rule.weights(&left, &right), (0.25, 0.25));
        assert_eq!(rule.weights(&left, &turn_of_angle(0.0)), (0.25, 0.25));
        let repeated = Turn::at(Point::ZERO, Point::ZERO, Point::new(1.0, 0.0));
        assert_eq!(rule.weights(&left, &repeated), (0.25, 0.25));
    }

    #[test]
    fn weights_stay_in_the_corner_cutting_bounds_for_every_kappa() {
        for &kappa in &[1e-3, 0.5, 0.9, 1.0, 1.1, 10.0, 1e6] {
            let rule = Lian4 { kappa, eps: 1e-12 };
            for i in 1..40 {
                for j in 1..40 {
                    let (w1, w2) = rule.weights(&turn_of_angle(i as f64 * 0.078), &turn_of_angle(j as f64 * 0.078));
                    assert!(w1 > 0.0 && w2 > 0.0 && w1 + w2 > 0.5 && w1 + w2 < 1.0, "{kappa} {i} {j}");
                }
            }
        }
    }

    #[test]
    fn a_reversal_turn_has_a_finite_half_tangent_branch() {
        let t = Turn::at(Point::new(-1.0, 0.0), Point::ZERO, Point::new(-1.0, 1e-9));
        assert!(t.half_tan.is_finite() && t.half_tan > 1e8);
    }
}
