//! `ratbez`: the subdivision rule induced by the rational quadratic Bézier circle arc, eqs. (16)–(18).
//! It cuts more where the corner is sharper, but it is not circular-invariant (the paper's Fig. 5).

use super::LocalRule;
use crate::point::unit_turn;
use crate::Point;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RatBez;

impl LocalRule for RatBez {
    /// `s_k = sin(β_k/2)/(1 + sin(β_k/2))` with `β_k` the interior angle.
    type Vertex = f64;
    const VERTEX_SLOTS: usize = 0;
    const EDGE_SLOTS: usize = 2;

    #[inline]
    fn vertex(&self, prev: Point, p: Point, next: Point) -> f64 {
        let half_sine = half_interior_sine(prev, p, next);
        half_sine / (1.0 + half_sine)
    }

    /// β = π: sin(β/2) = 1.
    fn flat(&self, _prev: Point, _p: Point, _next: Point) -> f64 {
        0.5
    }

    #[inline]
    fn edge_points(&self, p: Point, q: Point, sp: &f64, sq: &f64, out: &mut [Point]) {
        out[0] = p.lerp(q, (1.0 - sp) / 2.0);
        out[1] = q.lerp(p, (1.0 - sq) / 2.0);
    }
}

/// `sin(β/2) = cos(θ/2)` for interior angle `β = π − θ`; 1 (β = π) when an edge has zero length.
/// Beyond a right turn it uses `cos²(θ/2) = sin²θ / (2(1 − cos θ))`, which does not cancel.
#[inline]
fn half_interior_sine(prev: Point, p: Point, next: Point) -> f64 {
    match unit_turn(prev, p, next) {
        None => 1.0,
        Some((_, cosine, _, _)) if cosine >= 0.0 => ((1.0 + cosine) / 2.0).sqrt(),
        Some((sine, cosine, _, _)) => sine.abs() / (2.0 * (1.0 - cosine)).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn right_angle_cuts_at_the_rational_bezier_ratio() {
        let s = RatBez.vertex(Point::new(0.0, -1.0), Point::ZERO, Point::new(1.0, 0.0));
        let half = std::f64::consts::FRAC_PI_4.sin();
        assert!((s - half / (1.0 + half)).abs() < 1e-15);
    }

    #[test]
    fn straight_and_degenerate_vertices() {
        let straight = half_interior_sine(Point::new(-1.0, 0.0), Point::ZERO, Point::new(2.0, 0.0));
        assert!((straight - 1.0).abs() < 1e-15);
        assert_eq!(half_interior_sine(Point::ZERO, Point::ZERO, Point::new(2.0, 0.0)), 1.0);
        let reversal = half_interior_sine(Point::new(-1.0, 0.0), Point::ZERO, Point::new(-1.0, 0.0));
        assert_eq!(reversal, 0.0);
    }
}
