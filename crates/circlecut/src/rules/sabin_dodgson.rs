//! `sabin_dodgson`: the circle-preserving 4-point interpolating scheme of Sabin and Dodgson (2005),
//! as docs/schemes.md §5 writes it. Not in the paper; here for comparison, since it keeps points of a
//! circle on it even when they are unevenly spaced.

use super::LocalRule;
use crate::point::unit_turn;
use crate::thresholds::ZERO_LENGTH;
use crate::Point;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SabinDodgson;

/// What an edge needs from each of its end vertices.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bend {
    /// Signed curvature of the circle through the vertex and its neighbours; 0 if two coincide.
    curvature: f64,
    /// Distance between the two neighbours.
    chord: f64,
    prev: Point,
    next: Point,
}

/// The DLG tension the rule falls back to where no circle fits.
const FALLBACK_TENSION: f64 = 1.0 / 16.0;

impl LocalRule for SabinDodgson {
    type Vertex = Bend;
    const VERTEX_SLOTS: usize = 1;
    const EDGE_SLOTS: usize = 1;

    #[inline]
    fn vertex(&self, prev: Point, p: Point, next: Point) -> Bend {
        let chord = (next - prev).length();
        let curvature = match unit_turn(prev, p, next) {
            Some((sine, ..)) if chord >= ZERO_LENGTH => 2.0 * sine / chord,
            _ => 0.0,
        };
        Bend { curvature, chord, prev, next }
    }

    #[inline]
    fn vertex_points(&self, p: Point, _vp: &Bend, out: &mut [Point]) {
        out[0] = p;
    }

    #[inline]
    fn edge_points(&self, b: Point, c: Point, vb: &Bend, vc: &Bend, out: &mut [Point]) {
        out[0] = circle_point(b, c, vb, vc).unwrap_or_else(|| {
            let w = FALLBACK_TENSION;
            (b + c) * (0.5 + w) - (vb.prev + vc.next) * w
        });
    }
}

/// docs/schemes.md §5, steps 1–5; `None` where they are undefined (a zero length, a square root of
/// a negative number, a point that would not be finite), so that the linear 4-point rule applies.
#[inline]
fn circle_point(b: Point, c: Point, vb: &Bend, vc: &Bend) -> Option<Point> {
    let (ac, bd) = (vb.chord, vc.chord);
    let edge = c - b;
    let len = edge.length();
    if ac < ZERO_LENGTH || bd < ZERO_LENGTH || len < ZERO_LENGTH {
        return None;
    }
    let curvature = (bd * vb.curvature + ac * vc.curvature) / (ac + bd);
    let mu = ac / bd;
    // In exact arithmetic s ≤ 1 (every circle through B and C has a radius of at least |BC|/2, and κ
    // blends two of them); s = 1 where BC is a diameter, a right angle opposite it, and there rounding
    // may pass 1 by an ulp. Clamped, the point there does not depend on that last bit.
    let s = (curvature * len / 2.0).powi(2).min(1.0);
    let root = (1.0 - s).sqrt();
    let h = s / (1.0 + root);
    let lambda = ((mu - 1.0) / (mu + 1.0)) / (1.0 - 2.0 * h * mu / ((mu + 1.0) * (mu + 1.0)));
    let ls = lambda * lambda * s;
    if !(lambda.is_finite() && ls <= 1.0) {
        return None;
    }
    let y = curvature * len * len / 4.0 * (1.0 / (1.0 + root) - lambda * lambda / (1.0 + (1.0 - ls).sqrt()));
    // y carries the sign of the curvature, so the right-hand normal points away from the centre.
    let point = (b + c) * 0.5 + edge * (lambda / 2.0) + edge.right_normal() * (y / len);
    point.is_finite().then_some(point)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn new_point(a: Point, b: Point, c: Point, d: Point) -> Point {
        let mut out = [Point::ZERO];
        SabinDodgson.edge_points(b, c, &SabinDodgson.vertex(a, b, c), &SabinDodgson.vertex(b, c, d), &mut out);
        out[0]
    }

    #[test]
    fn the_contracts_check_value_both_ways() {
        let (a, b, c, d) = (Point::new(1.0, 1.1), Point::new(2.2, 0.5), Point::new(3.0, 1.5), Point::new(3.5, 2.9));
        let expected = Point::new(2.64619661516195, 0.8388990046231528);
        for p in [new_point(a, b, c, d), new_point(d, c, b, a)] {
            assert!((p - expected).length() < 1e-14, "{p:?}");
        }
    }

    #[test]
    fn unevenly_spaced_circle_points_stay_on_the_circle() {
        let on = |t: f64| Point::new(3.0 * t.cos(), 3.0 * t.sin());
        let p = new_point(on(0.1), on(0.5), on(1.4), on(1.6));
        assert!((p.length() - 3.0).abs() < 1e-14);
    }

    #[test]
    fn a_zero_chord_falls_back_to_the_dlg_rule() {
        // Any circle through B and C has radius at least |BC|/2, so s ≤ 1 for honest data and the
        // fallback is reached through degenerate lengths: here A = C, so |AC| = 0.
        let (a, b, c, d) = (Point::new(1.0, 0.0), Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(2.0, 1.0));
        let p = new_point(a, b, c, d);
        let expected = (b + c) * (9.0 / 16.0) - (a + d) * (1.0 / 16.0);
        assert!((p - expected).length() < 1e-15);
    }

    #[test]
    fn a_right_angle_opposite_the_edge_gives_one_point_whatever_the_rounding() {
        // (0, 3), (0, 0), (1, 3): the right angle at (0, 3) faces the edge from (0, 0) to (1, 3), a
        // diameter of the circumcircle, where s = 1 in exact arithmetic. Moved and scaled copies round
        // s to either side of 1; each must give the copy of one point. Not to 1e-15: √(1 − s) turns
        // an ulp of s into 1e-8 (the rounded copies are triangles whose angle is off 90° by an ulp,
        // and the rule is that sensitive there); the guard this clamp replaced jumped to the 4-point
        // rule, 0.44 of |BC| away.
        let corner = [Point::new(0.0, 3.0), Point::new(0.0, 0.0), Point::new(1.0, 3.0)];
        let reference = new_point(corner[0], corner[1], corner[2], corner[0]);
        assert!(reference.is_finite());
        let mut seen_above = false;
        for k in 0..200 {
            let (shift, scale) = (Point::new(0.1 * k as f64 / 7.0, -0.3 * k as f64 / 11.0), 1.0 + k as f64 * 1e-3);
            let map = |p: Point| p * scale + shift;
            let [a, b, c] = corner.map(map);
            let (vb, vc) = (SabinDodgson.vertex(a, b, c), SabinDodgson.vertex(b, c, a));
            let blended = (vc.chord * vb.curvature + vb.chord * vc.curvature) / (vb.chord + vc.chord);
            seen_above |= (blended * (c - b).length() / 2.0).powi(2) > 1.0;
            let p = new_point(a, b, c, a);
            assert!((p - map(reference)).length() < 1e-7 * scale, "copy {k}: {p:?}");
        }
        assert!(seen_above, "some copy should have rounded s past 1");
    }
}
