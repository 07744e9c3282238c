//! [`simplify`]: the fewest points of a polyline that keep it within a distance of itself
//! (Douglas–Peucker), for levels chosen by accuracy: a fine level drops the points it does not need.

use crate::accuracy::{segment_distance, segment_distance_squared};
use crate::error::Error;
use crate::frame::Frame;
use crate::Point;

/// The indices of the points of `points` that a polyline within `tolerance` of it keeps, in order
/// (Douglas–Peucker: every dropped point lies within `tolerance` of the segment that replaces it).
/// An open polyline keeps its two ends; a closed one keeps its first point, the point farthest from
/// it, and always a third (the one farthest from the line through those two), so that a ring stays
/// a ring. `tolerance` must be finite and ≥ 0.
///
/// ```
/// use circlecut::{simplify, Point};
/// let zigzag = [Point::new(0.0, 0.0), Point::new(1.0, 0.01), Point::new(2.0, 0.0), Point::new(3.0, 1.0)];
/// assert_eq!(simplify(&zigzag, 0.1, false)?, vec![0, 2, 3]);
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn simplify(points: &[Point], tolerance: f64, closed: bool) -> Result<Vec<usize>, Error> {
    check(points, [tolerance])?;
    let n = points.len();
    if n <= 2 {
        return Ok((0..n).collect());
    }
    // Squares of moderate coordinates are safe and cheaper than distances (see `level_distance`).
    let keep = if Frame::around(points).rescales() {
        marked(points, closed, &Limit::Same(tolerance), segment_distance)
    } else {
        marked(points, closed, &Limit::Same(tolerance * tolerance), segment_distance_squared)
    };
    Ok(keep.iter().enumerate().filter_map(|(i, &k)| k.then_some(i)).collect())
}

/// [`simplify`] with a tolerance of each point's own (`tolerances[i]` for `points[i]`, each finite
/// and ≥ 0): every dropped point lies within its tolerance of the segment that replaces it. The
/// point split at is the one farthest beyond its tolerance.
pub(crate) fn simplify_within(points: &[Point], tolerances: &[f64], closed: bool) -> Result<Vec<usize>, Error> {
    check(points, tolerances.iter().copied())?;
    let n = points.len();
    if n <= 2 {
        return Ok((0..n).collect());
    }
    let keep = if Frame::around(points).rescales() {
        marked(points, closed, &Limit::Each(tolerances.to_vec()), segment_distance)
    } else {
        let squares = tolerances.iter().map(|t| t * t).collect();
        marked(points, closed, &Limit::Each(squares), segment_distance_squared)
    };
    Ok(keep.iter().enumerate().filter_map(|(i, &k)| k.then_some(i)).collect())
}

/// What both entries refuse: a tolerance that is not a finite number ≥ 0, a point that is not finite.
fn check(points: &[Point], tolerances: impl IntoIterator<Item = f64>) -> Result<(), Error> {
    if let Some(bad) = tolerances.into_iter().find(|t| !(*t >= 0.0 && t.is_finite())) {
        return Err(Error::BadValue { name: "tolerance", value: bad, expected: "a finite number >= 0" });
    }
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        return Err(Error::NonFinite { index, x: points[index].x, y: points[index].y });
    }
    Ok(())
}

/// How far (in the metric's units) a point may lie from the segment that replaces it.
enum Limit {
    Same(f64),
    Each(Vec<f64>),
}

impl Limit {
    /// How a point ranks among the candidates for a split: the farthest (one limit), or the farthest
    /// beyond its own limit.
    fn score(&self, i: usize, d: f64) -> f64 {
        match self {
            Limit::Same(_) => d,
            Limit::Each(limits) => d - limits[i],
        }
    }

    fn exceeded(&self, i: usize, d: f64) -> bool {
        match self {
            Limit::Same(limit) => d > *limit,
            Limit::Each(limits) => d > limits[i],
        }
    }
}

/// Which points [`simplify`] keeps, with `metric` (a distance, or its square) against `limit`.
fn marked(
    points: &[Point],
    closed: bool,
    limit: &Limit,
    metric: impl Fn(Point, Point, Point) -> f64 + Copy,
) -> Vec<bool> {
    let n = points.len();
    let mut keep = vec![false; n];
    if closed {
        // Two anchors far apart: the first point and the one farthest from it; each half is then open.
        let far = (1..n)
            .max_by(|&a, &b| {
                (points[a] - points[0]).length_squared().total_cmp(&(points[b] - points[0]).length_squared())
            })
            .unwrap_or(1);
        keep[0] = true;
        keep[far] = true;
        reduce(points, 0, far, |i| i, limit, metric, &mut keep);
        // The second half runs from the far point back round to the first, which is points[n] here.
        let ring: Vec<Point> = points[far..].iter().copied().chain(std::iter::once(points[0])).collect();
        let mut keep_ring = vec![false; ring.len()];
        reduce(&ring, 0, ring.len() - 1, |k| (far + k) % n, limit, metric, &mut keep_ring);
        for (k, &kept) in keep_ring.iter().enumerate().take(ring.len() - 1) {
            keep[far + k] |= kept;
        }
        if keep.iter().filter(|&&k| k).count() < 3 {
            let off = |i: usize| segment_distance(points[i], points[0], points[far]);
            let third = (1..n).filter(|&i| i != far).max_by(|&a, &b| off(a).total_cmp(&off(b))).unwrap_or(1);
            keep[third] = true;
        }
    } else {
        keep[0] = true;
        keep[n - 1] = true;
        reduce(points, 0, n - 1, |i| i, limit, metric, &mut keep);
    }
    keep
}

/// Marks the points between `first` and `last` that Douglas–Peucker keeps, without recursion: those
/// whose `metric` (a distance, or its square) from the segment that would replace them is above
/// their `limit` (`index` maps a position in `points` to the point's index there).
fn reduce(
    points: &[Point],
    first: usize,
    last: usize,
    index: impl Fn(usize) -> usize,
    limit: &Limit,
    metric: impl Fn(Point, Point, Point) -> f64,
    keep: &mut [bool],
) {
    let mut stack = vec![(first, last)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (start, end) = (points[a], points[b]);
        let (mut worst, mut at, mut distance) = (f64::NEG_INFINITY, a, 0.0);
        for (i, &p) in points.iter().enumerate().take(b).skip(a + 1) {
            let d = metric(p, start, end);
            let score = limit.score(index(i), d);
            if score > worst {
                worst = score;
                at = i;
                distance = d;
            }
        }
        if limit.exceeded(index(at), distance) {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, b));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(n: usize) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let t = k as f64 / n as f64 * std::f64::consts::TAU;
                Point::new(t.cos(), t.sin())
            })
            .collect()
    }

    #[test]
    fn every_dropped_point_stays_within_the_tolerance_of_the_kept_polyline() {
        let points = circle(1000);
        for tolerance in [1e-1, 1e-3, 1e-6] {
            let kept = simplify(&points, tolerance, true).unwrap();
            let ring: Vec<usize> = kept.iter().copied().chain(std::iter::once(kept[0] + points.len())).collect();
            for w in ring.windows(2) {
                let (a, b) = (points[w[0]], points[w[1] % points.len()]);
                for i in w[0] + 1..w[1] {
                    assert!(segment_distance(points[i % points.len()], a, b) <= tolerance);
                }
            }
            // A circle of radius 1 needs π/√(2t) points at tolerance t; Douglas–Peucker halves arcs,
            // so it keeps up to twice as many (and at least as many).
            let fewest = std::f64::consts::PI / (2.0 * tolerance).sqrt();
            let kept_count = kept.len() as f64;
            let available = points.len() as f64;
            assert!(kept_count >= fewest.floor().min(available) && kept_count <= 2.0 * fewest + 4.0, "{tolerance}");
        }
    }

    #[test]
    fn a_small_ring_stays_a_ring() {
        let ring = [Point::new(0.0, 0.0), Point::new(1.0, 0.01), Point::new(2.0, 0.0), Point::new(1.0, -0.02)];
        let kept = simplify(&ring, 10.0, true).unwrap();
        assert_eq!(kept, vec![0, 2, 3]);
    }

    #[test]
    fn straight_runs_keep_their_ends_only_and_bad_tolerances_are_refused() {
        let line: Vec<Point> = (0..50).map(|i| Point::new(i as f64, 2.0 * i as f64)).collect();
        assert_eq!(simplify(&line, 1e-12, false).unwrap(), vec![0, 49]);
        assert!(simplify(&line, 0.0, false).unwrap().len() >= 2);
        assert_eq!(simplify(&line[..2], 1.0, false).unwrap(), vec![0, 1]);
        assert!(simplify(&line, f64::NAN, false).is_err());
        assert!(simplify(&line, -1.0, false).is_err());
        let mut bad = line.clone();
        bad[3].y = f64::INFINITY;
        assert!(matches!(simplify(&bad, 1.0, false), Err(Error::NonFinite { index: 3, .. })));
    }
}
