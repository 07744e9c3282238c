//! `nasri`: the biarc scheme of Nasri et al. exactly as the paper prints it, eqs. (19)–(21).
//!
//! As printed the rule is asymmetric: eq. (20) cuts `τ_k/2` of the edge after a vertex and eq. (19)
//! `(1 − τ_k)/2` before it, so on a square the cuts are 0.293 and 0.207 of an edge. It is kept as
//! printed, for comparison with the paper's Fig. 5; it is not reversal symmetric.

use super::LocalRule;
use crate::Point;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Nasri;

impl LocalRule for Nasri {
    /// `τ_k = (c + a)/(c + a + d)`, eq. (21); ½ when both adjacent edges have zero length.
    type Vertex = f64;
    const VERTEX_SLOTS: usize = 0;
    const EDGE_SLOTS: usize = 2;

    #[inline]
    fn vertex(&self, prev: Point, p: Point, next: Point) -> f64 {
        let legs = (p - prev).length() + (next - p).length();
        if legs == 0.0 {
            return 0.5;
        }
        legs / (legs + (next - prev).length())
    }

    /// Straight, the chord is the sum of the legs: τ = ½.
    fn flat(&self, _prev: Point, _p: Point, _next: Point) -> f64 {
        0.5
    }

    #[inline]
    fn edge_points(&self, p: Point, q: Point, tp: &f64, tq: &f64, out: &mut [Point]) {
        out[0] = p.lerp(q, tp / 2.0);
        out[1] = q.lerp(p, (1.0 - tq) / 2.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_cuts_are_the_printed_asymmetric_ones() {
        let tau = Nasri.vertex(Point::new(1.0, -1.0), Point::new(1.0, 1.0), Point::new(-1.0, 1.0));
        let mut out = [Point::ZERO; 2];
        Nasri.edge_points(Point::ZERO, Point::new(1.0, 0.0), &tau, &tau, &mut out);
        assert!((out[0].x - 0.2928932188134524).abs() < 1e-15);
        assert!((1.0 - out[1].x - 0.2071067811865476).abs() < 1e-15);
    }
}
