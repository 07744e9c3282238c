//! `lian4`: Lian's circular-invariant 4-point corner-cutting scheme (the paper's §2, eqs. (25)–(29)),
//! with the radius factor κ of (28) read as in the spec and the adaptive Chaikin fallback.
//!
//! On edge `E_k` the circle tangent to the lines of `E_{k−1}, E_k, E_{k+1}` touches `E_k` at a foot
//! point `F` with `|P_k F| = r·tan(θ_k/2)` and `|F P_{k+1}| = r·tan(θ_{k+1}/2)`. The new points are
//! where the tangents of that circle (scaled by κ about `F`) perpendicular to `cP_k` and `cP_{k+1}`
//! cross the edge, which gives `ω = t·R / ((R + κ)(t_k + t_{k+1}))`, `R = √(t² + κ²)`: no angle, no
//! trigonometric call, and `r` cancels.

use crate::local::LocalRule;
use crate::tolerance::ZERO_LENGTH;
use crate::Point;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lian4 {
    pub kappa: f64,
    pub eps: f64,
}

/// What an edge needs of each end vertex: the direction it turns (`+1` left, `−1` right, `0` for a
/// turn with `|sin θ| ≤ ε` or a zero-length edge), `t = tan(θ/2)` and `R/(R + κ)` with
/// `R = √(t² + κ²)`, each computed once per vertex.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Turn {
    pub direction: i8,
    pub half_tan: f64,
    pub share: f64,
}

impl Lian4 {
    /// The turn at `p`. `|u||v|` comes from one square root of `|u|²|v|²`, which stays a normal
    /// number above [`ZERO_LENGTH`] in the core's frame; `tan(θ/2)` from the branch without
    /// cancellation: `|u×v|/(|u||v| + u·v)` while `u·v ≥ 0`, `(|u||v| − u·v)/|u×v|` beyond.
    #[inline]
    pub fn turn(&self, prev: Point, p: Point, next: Point) -> Turn {
        const FLAT: Turn = Turn { direction: 0, half_tan: 0.0, share: 0.0 };
        let (u, v) = (p - prev, next - p);
        let (uu, vv) = (u.length_squared(), v.length_squared());
        if !(uu >= ZERO_LENGTH * ZERO_LENGTH && vv >= ZERO_LENGTH * ZERO_LENGTH) {
            return FLAT;
        }
        let lengths = (uu * vv).sqrt();
        let (c, d) = (u.cross(v), u.dot(v));
        if c.abs() <= self.eps * lengths {
            return FLAT;
        }
        let half_tan = if d >= 0.0 { c.abs() / (lengths + d) } else { (lengths - d) / c.abs() };
        Turn { direction: if c > 0.0 { 1 } else { -1 }, half_tan, share: self.radius_share(half_tan) }
    }

    /// The two cut ratios `(ω₁, ω₂)` of an edge whose end turns are `a` and `b`: Lian's where both
    /// turn the same way, Chaikin's ¼ elsewhere.
    #[inline]
    pub fn weights(&self, a: &Turn, b: &Turn) -> (f64, f64) {
        let sum = a.half_tan + b.half_tan;
        if a.direction != b.direction || a.direction == 0 || !sum.is_finite() {
            return (0.25, 0.25);
        }
        let inverse = 1.0 / sum;
        (a.half_tan * a.share * inverse, b.half_tan * b.share * inverse)
    }

    /// `R/(R + κ)` with `R = √(t² + κ²)`, scaled where a square could overflow.
    #[inline]
    fn radius_share(&self, t: f64) -> f64 {
        let k = self.kappa;
        let r = if t < 1e150 && k < 1e150 {
            (t * t + k * k).sqrt()
        } else {
            let (big, small) = if t > k { (t, k) } else { (k, t) };
            big * (1.0 + (small / big) * (small / big)).sqrt()
        };
        r / (r + k)
    }
}

impl LocalRule for Lian4 {
    type Vertex = Turn;
    const VERTEX_SLOTS: usize = 0;
    const EDGE_SLOTS: usize = 2;

    #[inline]
    fn vertex(&self, prev: Point, p: Point, next: Point) -> Turn {
        self.turn(prev, p, next)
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

    const RULE: Lian4 = Lian4 { kappa: 1.0, eps: 1e-12 };

    fn turn_of_angle(theta: f64) -> Turn {
        RULE.turn(Point::new(-1.0, 0.0), Point::ZERO, Point::new(theta.cos(), theta.sin()))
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
        let repeated = rule.turn(Point::ZERO, Point::ZERO, Point::new(1.0, 0.0));
        assert_eq!(rule.weights(&left, &repeated), (0.25, 0.25));
    }

    #[test]
    fn weights_stay_in_the_corner_cutting_bounds_for_every_kappa() {
        for &kappa in &[1e-3, 0.5, 0.9, 1.0, 1.1, 10.0, 1e6, 1e200] {
            // As κ grows ω₁ + ω₂ falls to ½ (reached in rounding by κ = 1e200).
            let low = if kappa > 1e100 { 0.5 - 1e-15 } else { 0.5 };
            let rule = Lian4 { kappa, eps: 1e-12 };
            let turn = |theta: f64| rule.turn(Point::new(-1.0, 0.0), Point::ZERO, Point::new(theta.cos(), theta.sin()));
            for i in 1..40 {
                for j in 1..40 {
                    let (w1, w2) = rule.weights(&turn(i as f64 * 0.078), &turn(j as f64 * 0.078));
                    assert!(w1 > 0.0 && w2 > 0.0 && w1 + w2 > low && w1 + w2 < 1.0, "{kappa} {i} {j}");
                }
            }
        }
    }

    #[test]
    fn a_reversal_turn_has_a_finite_half_tangent_branch() {
        let t = RULE.turn(Point::new(-1.0, 0.0), Point::ZERO, Point::new(-1.0, 1e-9));
        assert!(t.half_tan.is_finite() && t.half_tan > 1e8 && t.direction == 1);
    }
}
