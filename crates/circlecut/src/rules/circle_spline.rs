//! `circle_spline`: Lane–Riesenfeld with circle averages, starting from the vertices (docs/schemes.md
//! §6). Each vertex `P_k` starts with the normal of the circle through `P_{k−1}, P_k, P_{k+1}` at
//! `P_k`, so samples of one circle, at any spacing, stay on it; on general data the limit is
//! curvature continuous (degree ≥ 3).
//!
//! The circle's tangent at `P_k` is the contract's `angle(u) + atan2(|u| sin τ, |v| + |u| cos τ)`,
//! which is the direction of `|v|·û + |u|·v̂` (`u = P_k − P_{k−1}`, `v = P_{k+1} − P_k`): no angle and
//! no trigonometric call.

use super::circle_average::Pair;
use super::lane_riesenfeld::PairRule;
use crate::thresholds::ZERO_LENGTH;
use crate::{Point, Topology};

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CircleSpline {
    pub degree: usize,
}

/// The unit tangent at `p` of the circle through `prev, p, next`. Where that circle is not defined,
/// a direction still: a repeated neighbour gives the other edge's direction, a spike back onto the
/// previous point (`next = prev`) the incoming edge's; a triple of one point has none (`None`).
pub(crate) fn circle_tangent(prev: Point, p: Point, next: Point) -> Option<Point> {
    let (u, v) = (p - prev, next - p);
    let (lu, lv) = (u.length(), v.length());
    let floor = ZERO_LENGTH;
    match (lu > floor, lv > floor) {
        (true, true) => {
            let t = u * (lv / lu) + v * (lu / lv);
            let length = t.length();
            Some(if length > floor * (lu + lv) { t * (1.0 / length) } else { u * (1.0 / lu) })
        }
        (true, false) => Some(u * (1.0 / lu)),
        (false, true) => Some(v * (1.0 / lv)),
        (false, false) => None,
    }
}

/// The unit vector along `d`, when `d` is longer than [`ZERO_LENGTH`] (points closer than that count
/// as one point, here as in [`circle_tangent`]: below it a direction is rounding noise, and its
/// square may underflow).
pub(crate) fn unit(d: Point) -> Option<Point> {
    let length = d.length();
    (length > ZERO_LENGTH).then(|| d * (1.0 / length))
}

/// For a vertex inside a run of repeated points, the direction the nearest other points of the
/// polygon (`points`, wrapping when closed) give: from the nearest one before to the nearest one after
/// when both are as near, else from the one before to `points[k]` or from `points[k]` to the one after.
/// So the rule commutes with every similarity and with reversal. `None` when every point is the same
/// (then every output is that point, whatever the normals).
pub(crate) fn direction_of_run(points: &[Point], k: usize, closed: bool) -> Option<Point> {
    let (n, here) = (points.len(), points[k]);
    let other = |p: Point| unit(p - here).is_some();
    for step in 1..n {
        let before = if closed { Some((k + n - step % n) % n) } else { k.checked_sub(step) };
        let after = if closed { Some((k + step) % n) } else { Some(k + step).filter(|&i| i < n) };
        let before = before.map(|i| points[i]).filter(|&p| other(p));
        let after = after.map(|i| points[i]).filter(|&p| other(p));
        match (before, after) {
            (Some(b), Some(a)) if unit(a - b).is_some() => return unit(a - b),
            (Some(b), _) => return unit(here - b),
            (None, Some(a)) => return unit(a - here),
            (None, None) => {}
        }
    }
    None
}

impl PairRule for CircleSpline {
    fn degree(&self) -> usize {
        self.degree
    }

    fn initial_len(&self, n: usize, _topology: Topology) -> usize {
        n
    }

    fn min_points(&self, topology: Topology) -> usize {
        match topology {
            Topology::Closed => 3,
            Topology::Open { keep_ends: true } => (self.degree - 1).max(2),
            Topology::Open { keep_ends: false } => self.degree.max(2),
        }
    }

    fn initial(&self, ext: &[Point], n: usize, topology: Topology, out: &mut [Pair]) {
        let polygon = &ext[1..=n];
        for (k, pair) in out[..n].iter_mut().enumerate() {
            let tangent = circle_tangent(ext[k], ext[k + 1], ext[k + 2])
                .or_else(|| direction_of_run(polygon, k, topology.is_closed()))
                .unwrap_or(Point::new(1.0, 0.0));
            *pair = Pair::new(ext[k + 1], tangent.right_normal());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tangent_is_that_of_the_circle_through_the_three_points() {
        let centre = Point::new(1.0, -2.0);
        for (a, b, c) in [(0.1, 0.5, 2.0), (-1.0, 0.0, 0.01), (3.0, 3.5, 5.9)] {
            let at = |t: f64| centre + Point::new(t.cos(), t.sin()) * 3.0;
            let tangent = circle_tangent(at(a), at(b), at(c)).unwrap();
            let radial = Point::new(b.cos(), b.sin());
            // The points are rounded to 4e-16 at coordinates near 4: on a chord of 0.03 that is 1e-14 of a direction.
            assert!(tangent.dot(radial).abs() < 5e-14, "{a} {b} {c}: {}", tangent.dot(radial));
            assert!(tangent.cross(radial) < 0.0, "runs counter-clockwise with the points");
        }
    }

    #[test]
    fn degenerate_triples_still_have_a_unit_tangent() {
        let (o, x) = (Point::ZERO, Point::new(2.0, 0.0));
        for (prev, next) in [(o, x), (x, x), (x, Point::new(-3.0, 0.0))] {
            let t = circle_tangent(prev, o, next).unwrap();
            assert!((t.length() - 1.0).abs() < 1e-15, "{prev:?} {next:?}: {t:?}");
        }
        assert_eq!(circle_tangent(o, o, o), None);
        // Inside a run of repeated points, the direction from the nearest other point.
        let run = [x, o, o, o, Point::new(0.0, 5.0)];
        let chord = Point::new(-2.0, 5.0);
        assert_eq!(direction_of_run(&run, 2, false), Some(chord * (1.0 / chord.length())));
        assert_eq!(direction_of_run(&run, 1, false), Some(Point::new(-1.0, 0.0)));
        assert_eq!(direction_of_run(&[o, o, o], 1, true), None);
    }
}
