//! [`fit`]: a polyline as an arc spline — segments and circular arcs, tangent-continuous at every
//! joint — within a tolerance of its points (docs/arcs.md).
//!
//! The method is biarc interpolation with greedy merging (after Meek & Walton, *Approximating smooth
//! planar curves by arc splines*, 1995, and the biarcs of Bolton 1975): every point carries a unit
//! tangent (the caller's, or that of the circle through it and its neighbours); from the current
//! point, the farthest point is found (galloping, then bisection) for which the biarc between the two
//! — two arcs with the points' tangents at its ends and one tangent where they meet — passes within
//! the tolerance of every point between. Consecutive pieces are then merged wherever one piece
//! leaving the first start with its tangent still ends where, and in the direction, the second ends,
//! within the tolerance of their points: points of one circle become one arc, collinear runs one
//! segment. A closed curve that is one circle comes out as two half circles.

mod biarc;
mod primitive;

pub use primitive::Primitive;

use crate::error::Error;
use crate::frame::Frame;
use crate::rules::{circle_tangent, touch_pairs};
use crate::topology::{phantom_after, phantom_before, Padding, Phantom};
use crate::{Point, Topology};
use biarc::biarc;

pub use crate::thresholds::JOINT_ANGLE;
use crate::thresholds::STRAIGHT_ARC as STRAIGHT;

/// The arc spline within `tolerance` of `points` (every point at most that far from it), through
/// the points where its pieces meet, tangent-continuous at every joint (and, closed, where it
/// closes). `tangents`, one unit vector per point, are the directions the spline takes there;
/// `None` estimates them from the circle through each point and its neighbours, which is exact for
/// points of one circle. Repeated consecutive points count once: a curve of one point repeated has
/// no pieces, of two points the segment between them (closed: there and back).
///
/// ```
/// use circlecut::arcs::{fit, Primitive};
/// use circlecut::Point;
/// // Eight points of the unit circle: two half circles, the circle exactly.
/// let ring: Vec<Point> = (0..8).map(|k| { let t = k as f64 * std::f64::consts::FRAC_PI_4; Point::new(t.cos(), t.sin()) }).collect();
/// let spline = fit(&ring, None, true, 1e-9)?;
/// assert_eq!(spline.len(), 2);
/// assert!(spline.iter().all(|p| (p.radius().unwrap() - 1.0).abs() < 1e-12));
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn fit(
    points: &[Point],
    tangents: Option<&[Point]>,
    closed: bool,
    tolerance: f64,
) -> Result<Vec<Primitive>, Error> {
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(Error::BadValue { name: "tolerance", value: tolerance, expected: "a finite number > 0" });
    }
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        return Err(Error::NonFinite { index, x: points[index].x, y: points[index].y });
    }
    if let Some(tangents) = tangents {
        if tangents.len() != points.len() {
            return Err(Error::BufferLength { expected: points.len(), got: tangents.len() });
        }
        if let Some(index) = tangents.iter().position(|t| !(t.is_finite() && (t.length() - 1.0).abs() < 1e-6)) {
            return Err(Error::BadValue {
                name: "tangent",
                value: index as f64,
                expected: "a finite unit vector at every point (the value is the index of the first that is not)",
            });
        }
    }
    let frame = Frame::around(points);
    // One point per run of repeated points, with its tangent.
    let mut local: Vec<Point> = Vec::new();
    let mut given: Vec<Point> = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        let q = frame.to_local(p);
        if local.last() != Some(&q) {
            local.push(q);
            given.extend(tangents.map(|t| t[i]));
        }
    }
    let needed = if closed { 3 } else { 2 };
    if points.len() < needed {
        return Err(Error::TooFewPoints { needed, got: points.len(), closed });
    }
    if closed && local.len() > 1 && local.first() == local.last() {
        local.pop();
        given.truncate(local.len());
    }
    // Repeated points that leave one point have no pieces; two points, the segment (there and back).
    match local.len() {
        1 => return Ok(Vec::new()),
        2 => {
            let (a, b) = (frame.to_world(local[0]), frame.to_world(local[1]));
            let there = Primitive::Line { start: a, end: b };
            return Ok(if closed { vec![there, Primitive::Line { start: b, end: a }] } else { vec![there] });
        }
        _ => {}
    }
    let scale = frame.to_local(Point::new(tolerance, 0.0)).x - frame.to_local(Point::ZERO).x;
    let tangents = if tangents.is_some() { given } else { estimate_tangents(&local, closed) };
    let pieces = Fitter { points: &local, tangents: &tangents, closed, tolerance: scale }.run();
    Ok(pieces.into_iter().map(|piece| to_world(piece.primitive, frame)).collect())
}

/// Points on the curve a corner cutter's polygon touches, with its tangents there: on every edge the
/// point where the circle tangent to it and its two neighbours touches it, with the edge's direction
/// (incircle_spline's first pairs, docs/schemes.md §6); open with kept ends, the two end points too.
/// For a polygon with an incircle, these are points of it with its tangents; for a fine level of a
/// corner-cutting scheme, points within that level's distance of the limit curve, with the limit's
/// tangents to second order.
pub fn touch_points(points: &[Point], topology: Topology) -> Result<(Vec<Point>, Vec<Point>), Error> {
    crate::engine::check_points(points, topology)?;
    let frame = Frame::around(points);
    let local: Vec<Point> = points.iter().map(|&p| frame.to_local(p)).collect();
    let ext = crate::engine::padded(&local, topology, Padding { before: 1, after: 1 }, Phantom::Mirror)?;
    let pairs = touch_pairs(&ext, points.len(), topology);
    let at = pairs.iter().map(|q| frame.to_world(q.p)).collect();
    let along = pairs.iter().map(|q| Point::new(-q.n.y, q.n.x)).collect();
    Ok((at, along))
}

/// The tangent at each point of the circle through it and its neighbours (mirror phantoms at open
/// ends: the circle through the first three points, the last three); where no circle is defined, the
/// chord's direction.
fn estimate_tangents(points: &[Point], closed: bool) -> Vec<Point> {
    let n = points.len();
    let before = if closed { points[n - 1] } else { phantom_before(points, Phantom::Mirror) };
    let after = if closed { points[0] } else { phantom_after(points, Phantom::Mirror) };
    (0..n)
        .map(|k| {
            let prev = if k == 0 { before } else { points[k - 1] };
            let next = if k + 1 == n { after } else { points[k + 1] };
            circle_tangent(prev, points[k], next).unwrap_or(Point::new(1.0, 0.0))
        })
        .collect()
}

fn to_world(primitive: Primitive, frame: Frame) -> Primitive {
    match primitive {
        Primitive::Line { start, end } => Primitive::Line { start: frame.to_world(start), end: frame.to_world(end) },
        Primitive::Arc { start, end, centre, sweep } => Primitive::Arc {
            start: frame.to_world(start),
            end: frame.to_world(end),
            centre: frame.to_world(centre),
            sweep,
        },
    }
}

/// A piece and the points it answers for (indices `first ..= last`, wrapping when closed).
#[derive(Clone, Copy, Debug)]
struct Piece {
    primitive: Primitive,
    first: usize,
    last: usize,
}

struct Fitter<'a> {
    points: &'a [Point],
    tangents: &'a [Point],
    closed: bool,
    tolerance: f64,
}

impl Fitter<'_> {
    fn point(&self, i: usize) -> Point {
        self.points[i % self.points.len()]
    }

    fn tangent(&self, i: usize) -> Point {
        self.tangents[i % self.points.len()]
    }

    /// The points a piece answers for are all within the tolerance of it.
    fn covers(&self, primitives: &[Primitive], first: usize, last: usize) -> bool {
        (first..=last).all(|k| {
            let p = self.point(k);
            primitives.iter().map(|q| q.distance(p)).fold(f64::INFINITY, f64::min) <= self.tolerance
        })
    }

    /// The biarc from point `i` (leaving along `tangent`) to point `j` if it passes within the
    /// tolerance of every point between.
    fn biarc(&self, i: usize, tangent: Point, j: usize) -> Option<Vec<Primitive>> {
        let pieces = biarc(self.point(i), tangent, self.point(j), self.tangent(j), STRAIGHT)?;
        self.covers(&pieces, i + 1, j).then(|| pieces.to_vec())
    }

    /// The one arc from point `i` (leaving along `tangent`) to point `j` if it passes within the
    /// tolerance of every point between; at the end of a closed curve only if it arrives in the
    /// direction the curve started with.
    fn arc(&self, i: usize, tangent: Point, j: usize, closing: bool) -> Option<Vec<Primitive>> {
        let arc = Primitive::from_tangent(self.point(i), tangent, self.point(j), STRAIGHT);
        let sweep_ok = match arc {
            Primitive::Arc { sweep, .. } => sweep.abs() <= std::f64::consts::PI,
            Primitive::Line { .. } => true,
        };
        let arrives = !closing || angle(arc.end_tangent(), self.tangent(j)) <= JOINT_ANGLE;
        (sweep_ok && arrives && self.covers(&[arc], i + 1, j)).then(|| vec![arc])
    }

    /// The farthest `j` in `i + 1 ..= reach` for which `attempt(j)` gives pieces (galloping, then
    /// bisection), with them; `None` if not even `i + 1` does.
    fn farthest(
        &self,
        i: usize,
        reach: usize,
        attempt: impl Fn(usize) -> Option<Vec<Primitive>>,
    ) -> Option<(usize, Vec<Primitive>)> {
        let mut best = (i + 1, attempt(i + 1)?);
        let mut step = 1;
        let mut bad = None;
        while best.0 < reach {
            let j = (i + 2 * step).min(reach);
            match attempt(j) {
                Some(found) => best = (j, found),
                None => {
                    bad = Some(j);
                    break;
                }
            }
            step *= 2;
        }
        if let Some(mut bad) = bad {
            while bad - best.0 > 1 {
                let mid = best.0 + (bad - best.0) / 2;
                match attempt(mid) {
                    Some(found) => best = (mid, found),
                    None => bad = mid,
                }
            }
        }
        Some(best)
    }

    fn run(&self) -> Vec<Piece> {
        let n = self.points.len();
        // Closed, the spline ends where it starts, at point n (= point 0).
        let end = if self.closed { n } else { n - 1 };
        let mut pieces = Vec::new();
        let (mut i, mut tangent) = (0, self.tangent(0));
        while i < end {
            // At most n − 1 points ahead, so that no piece joins a point to itself.
            let reach = end.min(i + n - 1);
            // One arc on from the tangent the spline has here, or a biarc to a point's own tangent,
            // whichever reaches farther (the arc on a tie: one piece, not two).
            let closing = self.closed;
            let by_arc = self.farthest(i, reach, |j| self.arc(i, tangent, j, closing && j == end));
            let by_biarc = self.farthest(i, reach, |j| self.biarc(i, tangent, j));
            let (good, found) = match (by_arc, by_biarc) {
                (Some(a), Some(b)) => {
                    if a.0 >= b.0 {
                        a
                    } else {
                        b
                    }
                }
                (Some(a), None) => a,
                (None, Some(b)) => b,
                // Two neighbours always get a piece: a segment where neither fits.
                (None, None) => (i + 1, vec![Primitive::Line { start: self.point(i), end: self.point(i + 1) }]),
            };
            for &primitive in &found {
                if primitive.length() > 0.0 {
                    pieces.push(Piece { primitive, first: i, last: good });
                }
            }
            tangent = found.last().map_or(self.tangent(good), |p| p.end_tangent());
            i = good;
        }
        let merged = self.merge(pieces);
        if self.closed {
            self.one_circle(&merged).unwrap_or(merged)
        } else {
            merged
        }
    }

    /// Neighbouring pieces joined into one wherever the one piece stays within the tolerance of both
    /// pieces' points, turns by at most a half turn, and leaves in the second's direction.
    fn merge(&self, pieces: Vec<Piece>) -> Vec<Piece> {
        let mut out: Vec<Piece> = Vec::with_capacity(pieces.len());
        for piece in pieces {
            if let Some(last) = out.last_mut() {
                let (a, b) = (last.primitive, piece.primitive);
                let joined = Primitive::from_tangent(a.start(), a.start_tangent(), b.end(), STRAIGHT);
                let half_turn = match joined {
                    Primitive::Arc { sweep, .. } => sweep.abs() <= std::f64::consts::PI,
                    Primitive::Line { .. } => true,
                };
                if half_turn
                    && angle(joined.end_tangent(), b.end_tangent()) <= JOINT_ANGLE
                    && self.covers(&[joined], last.first, piece.last)
                {
                    *last = Piece { primitive: joined, first: last.first, last: piece.last };
                    continue;
                }
            }
            out.push(piece);
        }
        out
    }

    /// A closed spline of arcs of one circle, as two half circles of the circle fitted to the points.
    fn one_circle(&self, pieces: &[Piece]) -> Option<Vec<Piece>> {
        // Arcs only, all turning one way, once round: a candidate. The circle fitted to the points
        // decides (it must cover them all); the arcs' own centres do not, since a short arc's centre
        // is poorly determined by its ends and tangents.
        let turning: f64 = pieces
            .iter()
            .map(|p| match p.primitive {
                Primitive::Arc { sweep, .. } => Some(sweep),
                Primitive::Line { .. } => None,
            })
            .sum::<Option<f64>>()?;
        let one_way = pieces.iter().all(|p| match p.primitive {
            Primitive::Arc { sweep, .. } => sweep * turning > 0.0,
            Primitive::Line { .. } => false,
        });
        if !one_way {
            return None;
        }
        if (turning.abs() - std::f64::consts::TAU).abs() > 1e-6 {
            return None;
        }
        let (centre, _) = circle_of(self.points)?;
        let start = self.points[0];
        let opposite = centre * 2.0 - start;
        let half = std::f64::consts::PI.copysign(turning);
        let halves = [
            Primitive::Arc { start, end: opposite, centre, sweep: half },
            Primitive::Arc { start: opposite, end: start, centre, sweep: half },
        ];
        self.covers(&halves, 0, self.points.len() - 1)
            .then(|| halves.iter().map(|&primitive| Piece { primitive, first: 0, last: self.points.len() }).collect())
    }
}

/// The angle between two unit vectors.
fn angle(a: Point, b: Point) -> f64 {
    a.cross(b).atan2(a.dot(b)).abs()
}

/// The least-squares circle of points (Kåsa's algebraic fit, exact for points of one circle):
/// `(centre, radius)`, `None` for collinear points.
fn circle_of(points: &[Point]) -> Option<(Point, f64)> {
    let n = points.len() as f64;
    let mean = points.iter().fold(Point::ZERO, |s, &p| s + p) * (1.0 / n);
    let (mut suu, mut suv, mut svv, mut suuu, mut svvv, mut suvv, mut svuu) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for &p in points {
        let (u, v) = (p.x - mean.x, p.y - mean.y);
        suu += u * u;
        suv += u * v;
        svv += v * v;
        suuu += u * u * u;
        svvv += v * v * v;
        suvv += u * v * v;
        svuu += v * u * u;
    }
    let det = suu * svv - suv * suv;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let (bu, bv) = (0.5 * (suuu + suvv), 0.5 * (svvv + svuu));
    let (uc, vc) = ((bu * svv - bv * suv) / det, (suu * bv - suv * bu) / det);
    let centre = mean + Point::new(uc, vc);
    let radius = (uc * uc + vc * vc + (suu + svv) / n).sqrt();
    Some((centre, radius))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn circle(n: usize, r: f64, centre: Point, phase: f64) -> Vec<Point> {
        (0..n)
            .map(|k| {
                centre
                    + Point::new((phase + TAU * k as f64 / n as f64).cos(), (phase + TAU * k as f64 / n as f64).sin())
                        * r
            })
            .collect()
    }

    fn worst_distance(spline: &[Primitive], points: &[Point]) -> f64 {
        points.iter().map(|&p| spline.iter().map(|q| q.distance(p)).fold(f64::INFINITY, f64::min)).fold(0.0, f64::max)
    }

    fn assert_tangent_continuous(spline: &[Primitive], closed: bool) {
        let joints = if closed { spline.len() } else { spline.len() - 1 };
        for k in 0..joints {
            let (a, b) = (spline[k], spline[(k + 1) % spline.len()]);
            assert!((a.end() - b.start()).length() < 1e-12, "joint {k}: {a:?} {b:?}");
            assert!(angle(a.end_tangent(), b.start_tangent()) <= 1e-9, "joint {k}: {a:?} {b:?}");
        }
    }

    #[test]
    fn points_of_a_circle_are_two_half_circles_of_it() {
        for n in [3, 5, 12, 200] {
            let centre = Point::new(3.0, -1.0);
            let ring = circle(n, 2.5, centre, 0.3);
            let spline = fit(&ring, None, true, 1e-9).unwrap();
            assert_eq!(spline.len(), 2, "{n}: {spline:?}");
            for piece in &spline {
                let Primitive::Arc { centre: c, sweep, .. } = *piece else { panic!("{piece:?}") };
                assert!((c - centre).length() < 1e-12 * 2.5 && (piece.radius().unwrap() - 2.5).abs() < 1e-12 * 2.5);
                assert!((sweep - std::f64::consts::PI).abs() < 1e-15);
            }
            assert_tangent_continuous(&spline, true);
        }
    }

    #[test]
    fn collinear_points_are_one_segment_and_an_open_arc_one_arc() {
        let line: Vec<Point> = (0..10).map(|k| Point::new(k as f64 * 0.7, 1.0 + k as f64 * 0.2)).collect();
        let spline = fit(&line, None, false, 1e-9).unwrap();
        assert_eq!(spline, vec![Primitive::Line { start: line[0], end: line[9] }]);
        let arc: Vec<Point> =
            [0.1, 0.3, 0.35, 0.9, 1.4, 2.0].iter().map(|&t: &f64| Point::new(t.cos(), t.sin())).collect();
        let spline = fit(&arc, None, false, 1e-9).unwrap();
        assert_eq!(spline.len(), 1, "{spline:?}");
        assert!((spline[0].radius().unwrap() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_wavy_curve_is_followed_within_the_tolerance_and_tangent_continuous() {
        let wave: Vec<Point> = (0..400)
            .map(|k| {
                let x = k as f64 / 40.0;
                Point::new(x, (x * 1.3).sin() + 0.3 * (x * 3.1).cos())
            })
            .collect();
        for tolerance in [1e-2, 1e-4, 1e-6] {
            let spline = fit(&wave, None, false, tolerance).unwrap();
            assert!(worst_distance(&spline, &wave) <= tolerance * (1.0 + 1e-9), "{tolerance}");
            assert_tangent_continuous(&spline, false);
            // Finer than the tangents' own error (O(h²) of the spacing), each biarc spans one gap.
            if tolerance >= 1e-4 {
                assert!(spline.len() < wave.len() / 2, "{tolerance}: {} pieces", spline.len());
            }
        }
    }

    #[test]
    fn a_lian4_level_of_a_tangential_polygon_touches_its_incircle_at_the_touch_points() {
        // A square around the unit circle: the touch points are on the circle, the tangents its own.
        let square = [Point::new(1.0, 1.0), Point::new(-1.0, 1.0), Point::new(-1.0, -1.0), Point::new(1.0, -1.0)];
        let level =
            crate::subdivide(&square, &crate::Scheme::by_name("lian4").unwrap(), 4, Topology::Closed, 1 << 20).unwrap();
        let (at, along) = touch_points(&level, Topology::Closed).unwrap();
        assert_eq!(at.len(), level.len());
        for (p, t) in at.iter().zip(&along) {
            assert!((p.length() - 1.0).abs() < 1e-14 && p.dot(*t).abs() < 1e-14, "{p:?} {t:?}");
        }
        let spline = fit(&at, Some(&along), true, 1e-9).unwrap();
        assert_eq!(spline.len(), 2);
        assert!(spline.iter().all(|p| matches!(*p, Primitive::Arc { centre, .. } if centre.length() < 1e-14)));
    }

    #[test]
    fn bad_input_is_refused() {
        let ring = circle(6, 1.0, Point::ZERO, 0.0);
        for tolerance in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(fit(&ring, None, true, tolerance), Err(Error::BadValue { name: "tolerance", .. })));
        }
        let mut bad = ring.clone();
        bad[2].y = f64::NAN;
        assert!(matches!(fit(&bad, None, true, 1e-3), Err(Error::NonFinite { index: 2, .. })));
        assert!(matches!(fit(&ring[..2], None, true, 1e-3), Err(Error::TooFewPoints { .. })));
        let same = [Point::new(1.0, 1.0); 5];
        assert_eq!(fit(&same, None, false, 1e-3), Ok(vec![]));
        let (a, b) = (Point::new(1.0, 1.0), Point::new(2.0, 1.0));
        let there_and_back = vec![Primitive::Line { start: a, end: b }, Primitive::Line { start: b, end: a }];
        assert_eq!(fit(&[a, a, b, b, a], None, true, 1e-3), Ok(there_and_back));
        assert!(matches!(fit(&ring, Some(&ring[..3]), true, 1e-3), Err(Error::BufferLength { .. })));
    }
}
