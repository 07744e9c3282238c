//! [`fit`]: a polyline as an arc spline — segments and circular arcs, tangent-continuous at every
//! joint — within a tolerance of its points (docs/arcs.md).
//!
//! The method is biarc interpolation (after Meek & Walton, *Approximating smooth planar curves by
//! arc splines*, 1995, and the biarcs of Bolton 1975), its steps chosen for the fewest pieces: every
//! point carries a unit tangent (the caller's, or that of the circle through it and its neighbours,
//! or where a segment meets an arc, of the circles on either side); from a point, a step is one arc
//! leaving along the tangent the spline has there, or a biarc to a later point's own tangent, that
//! passes within the tolerance of every point between. A beam search over the spline's states after
//! each count of pieces chooses the steps. Consecutive pieces are then merged
//! wherever one piece leaving the first start with its tangent still ends where, and in the
//! direction, the second ends, within the tolerance of their points: points of one circle become one
//! arc, collinear runs one segment. A closed curve that is one circle comes out as two half circles.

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
    check(points, tangents, closed, tolerance)?;
    let knots = vec![true; points.len()];
    Ok(fitted(points, &knots, tangents, closed, tolerance, Follow::Points)?.0)
}

/// The arc spline within `tolerance` of the polyline through `points`, both ways: every point of
/// the spline at most that far from the polyline and every point of the polyline from the spline.
/// Otherwise as [`fit`]; where no arc or biarc between two neighbours stays that close, the spline
/// takes the segment between them, turning onto it by a biarc near its start.
///
/// ```
/// use circlecut::arcs::{fit, fit_polyline};
/// use circlecut::Point;
/// // A square's corners lie on one circle, but its edges are far from that circle.
/// let square = [Point::new(1.0, 1.0), Point::new(-1.0, 1.0), Point::new(-1.0, -1.0), Point::new(1.0, -1.0)];
/// assert_eq!(fit(&square, None, true, 1e-3)?.len(), 2);
/// // Its edges, each corner turned by arcs within 1e-3 of it.
/// let edges = fit_polyline(&square, None, true, 1e-3)?;
/// assert!(edges.len() >= 4 && edges.iter().all(|p| p.radius().map_or(true, |r| r < 1e-2)));
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn fit_polyline(
    points: &[Point],
    tangents: Option<&[Point]>,
    closed: bool,
    tolerance: f64,
) -> Result<Vec<Primitive>, Error> {
    check(points, tangents, closed, tolerance)?;
    let knots = vec![true; points.len()];
    Ok(fitted(points, &knots, tangents, closed, tolerance, Follow::Path)?.0)
}

/// The distance from a limit curve that its level and the arcs fitted to that level share, for the
/// spline to be within `tolerance` of the limit once written: all but the share left for writing
/// ([`crate::thresholds::WRITTEN_SHARE`]). The level is chosen within half of it; the arcs take
/// the rest, which is then at least the level's distance, as the arcs of a polygon's incircle need
/// to pass its touch points' corners.
pub fn fit_goal(tolerance: f64) -> f64 {
    tolerance * (1.0 - crate::thresholds::WRITTEN_SHARE)
}

/// The arc spline of a level of a subdivision curve ([`fit_level`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LevelArcs {
    /// The pieces.
    pub pieces: Vec<Primitive>,
    /// How many times no arc or biarc between two neighbouring points kept the room, so that the
    /// spline took the level's own polyline there, its corners rounded within the room (through
    /// touch points, whose tangents are their edges', still tangent-continuous; otherwise its
    /// tangent may jump at the two points).
    pub fallbacks: usize,
}

/// Which points of a level an arc spline of it passes through ([`fit_level`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Through {
    /// The level's own points, with the tangents of the circles through them and their neighbours:
    /// for schemes whose levels lie on the circles they keep (`circle_spline`, `incircle_spline`).
    Points,
    /// On every edge the point where the circle tangent to it and its two neighbours touches it,
    /// along the edge ([`touch_points`]): a corner cutter that keeps incircles (`lian4`), whose
    /// polygon with an incircle then gives exactly that circle.
    TouchPoints,
    /// The midpoint of every edge, along the edge: every other scheme (Chaikin's limit passes
    /// through them with those tangents).
    Midpoints,
}

/// The arc spline of a level of a subdivision curve, within `room` of the level's polyline both
/// ways, so within `room` plus the level's own distance of the limit curve, through the points
/// `through` names. Through points on the edges, along them, it is tangent-continuous everywhere:
/// where no arc or biarc follows the level, the level's corner is rounded within the room.
///
/// ```
/// use circlecut::arcs::{fit_level, Through};
/// use circlecut::{subdivide, Point, Scheme, Topology};
/// let square = [Point::new(1.0, 1.0), Point::new(-1.0, 1.0), Point::new(-1.0, -1.0), Point::new(1.0, -1.0)];
/// let level = subdivide(&square, &Scheme::by_name("lian4").unwrap(), 3, Topology::Closed, 1 << 20)?;
/// let arcs = fit_level(&level, Topology::Closed, 1e-2, Through::TouchPoints)?;
/// assert_eq!((arcs.pieces.len(), arcs.fallbacks), (2, 0)); // the incircle
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn fit_level(level: &[Point], topology: Topology, room: f64, through: Through) -> Result<LevelArcs, Error> {
    let closed = topology == Topology::Closed;
    let on_edges = match through {
        Through::Points => None,
        Through::TouchPoints => Some(touch_points(level, topology)?),
        Through::Midpoints => Some(midpoints(level, topology)?),
    };
    let (pieces, fallbacks) = if let Some((at, along)) = on_edges {
        // The points lie on the level's edges: the polyline through them and the corners between
        // is the level's own. Point k is on edge (k, k + 1); with kept ends the level's ends come
        // first and last, with no corner between them and their edge's point.
        let kept = matches!(topology, Topology::Open { keep_ends: true }) as usize;
        let mut path = Vec::with_capacity(2 * at.len());
        let mut knots = Vec::with_capacity(2 * at.len());
        for (k, &p) in at.iter().enumerate() {
            path.push(p);
            knots.push(true);
            let last = k + 1 == at.len();
            if k >= kept && (closed || (!last && k + 1 + kept < at.len())) {
                path.push(level[(k - kept + 1) % level.len()]);
                knots.push(false);
            }
        }
        check(&path, None, closed, room)?;
        fitted(&path, &knots, Some(&along), closed, room, Follow::Path)?
    } else {
        check(level, None, closed, room)?;
        fitted(level, &vec![true; level.len()], None, closed, room, Follow::Path)?
    };
    Ok(LevelArcs { pieces, fallbacks })
}

/// The midpoint of every edge of `points` and the edge's direction, laid out as [`touch_points`]
/// lays out its points (open with kept ends, the two ends too, along their edges).
fn midpoints(points: &[Point], topology: Topology) -> Result<(Vec<Point>, Vec<Point>), Error> {
    crate::engine::check_points(points, topology)?;
    let n = points.len();
    let edges = if topology == Topology::Closed { n } else { n - 1 };
    let direction = |k: usize| {
        let d = points[(k + 1) % n] - points[k];
        let length = d.length();
        if length > 0.0 {
            d * (1.0 / length)
        } else {
            Point::new(1.0, 0.0)
        }
    };
    let mut at: Vec<Point> = (0..edges).map(|k| points[k].lerp(points[(k + 1) % n], 0.5)).collect();
    let mut along: Vec<Point> = (0..edges).map(direction).collect();
    if topology == (Topology::Open { keep_ends: true }) {
        at.insert(0, points[0]);
        along.insert(0, direction(0));
        at.push(points[n - 1]);
        along.push(direction(n - 2));
    }
    Ok((at, along))
}

/// What a fit keeps within its tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Follow {
    /// The given points.
    Points,
    /// The polyline through them, both ways.
    Path,
}

fn check(points: &[Point], tangents: Option<&[Point]>, closed: bool, tolerance: f64) -> Result<(), Error> {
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
    let needed = if closed { 3 } else { 2 };
    if points.len() < needed {
        return Err(Error::TooFewPoints { needed, got: points.len(), closed });
    }
    Ok(())
}

/// The fit of `path`, whose pieces join only at its knots (`knots[k]`: point `k` is one);
/// `tangents`, one per knot in order, or `None` for the circles' through neighbouring knots.
fn fitted(
    path: &[Point],
    knots: &[bool],
    tangents: Option<&[Point]>,
    closed: bool,
    tolerance: f64,
    follow: Follow,
) -> Result<(Vec<Primitive>, usize), Error> {
    let frame = Frame::around(path);
    // One point per run of repeated points (a knot where one of them is), with its tangent.
    let mut local: Vec<Point> = Vec::new();
    let mut is_knot: Vec<bool> = Vec::new();
    let mut given: Vec<Option<Point>> = Vec::new();
    let mut knot = 0;
    for (i, &p) in path.iter().enumerate() {
        let q = frame.to_local(p);
        let tangent = if knots[i] { tangents.map(|t| t[knot]) } else { None };
        knot += knots[i] as usize;
        if local.last() == Some(&q) {
            let last = local.len() - 1;
            if knots[i] && !is_knot[last] {
                is_knot[last] = true;
                given[last] = tangent;
            }
            continue;
        }
        local.push(q);
        is_knot.push(knots[i]);
        given.push(tangent);
    }
    if closed && local.len() > 1 && local.first() == local.last() {
        let last = local.len() - 1;
        if is_knot[last] && !is_knot[0] {
            is_knot[0] = true;
            given[0] = given[last];
        }
        local.pop();
        is_knot.pop();
        given.pop();
    }
    let at: Vec<usize> = (0..local.len()).filter(|&k| is_knot[k]).collect();
    let points: Vec<Point> = at.iter().map(|&k| local[k]).collect();
    // Repeated points that leave one knot have no pieces; two knots, the polyline between them.
    if points.len() <= 2 {
        if points.len() < 2 {
            return Ok((Vec::new(), 0));
        }
        let mut around: Vec<Point> = local[at[0]..].iter().chain(&local[..at[0]]).copied().collect();
        if !closed {
            around.truncate(local.len() - at[0]);
        }
        if closed {
            around.push(around[0]);
        }
        let lines =
            around.windows(2).map(|w| Primitive::Line { start: frame.to_world(w[0]), end: frame.to_world(w[1]) });
        return Ok((lines.collect(), 0));
    }
    let scale = frame.to_local(Point::new(tolerance, 0.0)).x - frame.to_local(Point::ZERO).x;
    let tangents = match tangents {
        Some(_) => at.iter().map(|&k| given[k].unwrap_or(Point::new(1.0, 0.0))).collect(),
        None => estimate_tangents(&points, closed),
    };
    let fitter =
        Fitter { path: &local, knots: &at, points: &points, tangents: &tangents, closed, tolerance: scale, follow };
    let (pieces, fallbacks) = fitter.run();
    Ok((pieces.into_iter().map(|piece| to_world(piece.primitive, frame)).collect(), fallbacks))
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
/// chord's direction. Where a line meets an arc tangentially, or two arcs do, the circle through a
/// point and its neighbours mixes the two and misses the tangent both share. There the circles
/// through the point and its two neighbours on either side agree with each other better than the
/// middle circle agrees with either, and the point takes their mean: exact at every joint of a
/// tangent-continuous composition of lines and arcs, and unchanged where the curve is smooth.
fn estimate_tangents(points: &[Point], closed: bool) -> Vec<Point> {
    let n = points.len();
    let before = if closed { points[n - 1] } else { phantom_before(points, Phantom::Mirror) };
    let after = if closed { points[0] } else { phantom_after(points, Phantom::Mirror) };
    let at = |k: usize| points[k % n];
    let middle: Vec<Point> = (0..n)
        .map(|k| {
            let prev = if k == 0 { before } else { points[k - 1] };
            let next = if k + 1 == n { after } else { points[k + 1] };
            circle_tangent(prev, points[k], next).unwrap_or(Point::new(1.0, 0.0))
        })
        .collect();
    if n < 5 {
        return middle;
    }
    // The tangent at `to` of the circle whose tangent at `from` is `t`: its mirror image in the chord.
    let carried = |t: Point, from: Point, to: Point| {
        let chord = to - from;
        let length = chord.length();
        (length > 0.0).then(|| {
            let c = chord * (1.0 / length);
            c * (2.0 * t.dot(c)) - t
        })
    };
    (0..n)
        .map(|k| {
            let inside = closed || (k >= 2 && k + 2 < n);
            if !inside {
                return middle[k];
            }
            let (p, prev, next) = (at(k), at(k + n - 1), at(k + 1));
            let left = circle_tangent(at(k + n - 2), prev, p).and_then(|t| carried(t, prev, p));
            let right = circle_tangent(p, next, at(k + 2)).and_then(|t| carried(t, next, p));
            match (left, right) {
                (Some(l), Some(r)) if angle(l, r) < angle(middle[k], l).min(angle(middle[k], r)) => {
                    let mean = l + r;
                    let length = mean.length();
                    if length > 0.0 {
                        mean * (1.0 / length)
                    } else {
                        middle[k]
                    }
                }
                _ => middle[k],
            }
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

/// The pieces of one step of the fit, from knot `first` to knot `last`.
struct Step {
    pieces: Vec<Primitive>,
    first: usize,
    last: usize,
}

struct Fitter<'a> {
    /// The polyline, without repeated points.
    path: &'a [Point],
    /// Where in it the knots are: the points pieces may join at.
    knots: &'a [usize],
    points: &'a [Point],
    tangents: &'a [Point],
    closed: bool,
    tolerance: f64,
    follow: Follow,
}

impl Fitter<'_> {
    fn point(&self, i: usize) -> Point {
        self.points[i % self.points.len()]
    }

    fn tangent(&self, i: usize) -> Point {
        self.tangents[i % self.points.len()]
    }

    /// Whether `chain`, pieces end to end from knot `first` to knot `last`, keeps the tolerance.
    fn holds(&self, chain: &[Primitive], first: usize, last: usize) -> bool {
        match self.follow {
            Follow::Points => self.covers(chain, first + 1, last),
            Follow::Path => self.follows(chain, first, last),
        }
    }

    /// Whether a few of the points strictly between `from` and `to` (as `point` gives them), spread
    /// over the span, are within the tolerance of the chain: a point that is not fails every check
    /// of the whole span (its distance to the chain bounds what the walk finds from below), so a
    /// candidate that leaves the curve is turned down without walking all of it.
    fn probes_near(&self, chain: &[Primitive], from: usize, to: usize, point: impl Fn(usize) -> Point) -> bool {
        const PROBES: usize = 4;
        let span = to - from;
        if span <= 2 * PROBES {
            return true;
        }
        (1..=PROBES).rev().all(|probe| {
            let p = point(from + span * probe / (PROBES + 1));
            // A NaN distance (a degenerate piece) is left to the walk.
            let distance = chain.iter().map(|q| q.distance(p)).fold(f64::INFINITY, f64::min);
            distance <= self.tolerance || distance.is_nan()
        })
    }

    /// The points a piece answers for are all within the tolerance of it.
    fn covers(&self, primitives: &[Primitive], first: usize, last: usize) -> bool {
        if !self.probes_near(primitives, first, last, |k| self.point(k)) {
            return false;
        }
        (first..=last).all(|k| {
            let p = self.point(k);
            primitives.iter().map(|q| q.distance(p)).fold(f64::INFINITY, f64::min) <= self.tolerance
        })
    }

    /// Where knot `i` is in the path unrolled past its end (a closed path's knot `i + m` is knot
    /// `i` once round).
    fn unrolled(&self, i: usize) -> usize {
        let m = self.knots.len();
        self.knots[i % m] + (i / m) * self.path.len()
    }

    /// `chain` and the path from knot `first` to knot `last` are within the tolerance of each
    /// other, both ways. Each vertex of the path between is matched to its nearest point of the
    /// chain past the previous vertex's, at most the tolerance away. Between two matched points the
    /// chain is within its parts' sagittas of the polyline of the matched points and the joints
    /// between, whose points are in turn within the largest of their distances (the vertices' and
    /// the joints' from the path's segment) of that segment, point for point: the sum of the two
    /// bounds the distance both ways.
    fn follows(&self, chain: &[Primitive], first: usize, last: usize) -> bool {
        let (from, to) = (self.unrolled(first), self.unrolled(last));
        let n = self.path.len();
        if !self.probes_near(chain, from, to, |u| self.path[u % n]) {
            return false;
        }
        let (mut at, mut previous, mut previous_gap) = (0.0, self.path[from % n], 0.0f64);
        for u in from + 1..=to {
            let vertex = self.path[u % n];
            // The chain ends at the last knot itself.
            let (s, gap) = if u == to { (chain.len() as f64, 0.0) } else { nearest(chain, vertex, at) };
            // A NaN gap (a degenerate piece) keeps nothing.
            if gap.is_nan() || gap > self.tolerance {
                return false;
            }
            let (sagitta, joints) = span_deviation(chain, at, s, previous, vertex);
            if sagitta + joints.max(gap).max(previous_gap) > self.tolerance {
                return false;
            }
            (at, previous, previous_gap) = (s, vertex, gap);
        }
        true
    }

    /// The path from knot `i` to knot `j`, each corner between rounded by the largest arc tangent
    /// to its two segments that stays within the tolerance of the corner and takes at most half of
    /// a segment between two corners: tangent-continuous, and it leaves and arrives along the
    /// path's first and last segments.
    fn path_between(&self, i: usize, j: usize) -> Vec<Primitive> {
        let n = self.path.len();
        let vertices: Vec<Point> = (self.unrolled(i)..=self.unrolled(j)).map(|u| self.path[u % n]).collect();
        let mut pieces = Vec::new();
        let mut from = vertices[0];
        for k in 1..vertices.len() - 1 {
            let (a, v, c) = (vertices[k - 1], vertices[k], vertices[k + 1]);
            let (into, out) = (v - a, c - v);
            let (before, after) = (into.length(), out.length());
            let turn = into.cross(out).atan2(into.dot(out)).abs();
            let half = |length: f64, end: bool| if end { length } else { length / 2.0 };
            // The fillet of radius ρ sits ρ (sec(φ/2) − 1) inside the corner, its ends ρ tan(φ/2) from it.
            let within = self.tolerance * (turn / 2.0).tan() / (1.0 / (turn / 2.0).cos() - 1.0);
            // The first segment is only half taken, so that the path begins with a segment a biarc can
            // turn onto ([`Fitter::turned_onto`]).
            let reach = half(before, false).min(half(after, k + 2 == vertices.len())).min(within);
            if !(turn > JOINT_ANGLE && turn < std::f64::consts::PI - JOINT_ANGLE && reach > 0.0) {
                pieces.push(Primitive::Line { start: from, end: v });
                from = v;
                continue;
            }
            let (u, w) = (into * (1.0 / before), out * (1.0 / after));
            let (enter, leave) = (v - u * reach, v + w * reach);
            if enter != from {
                pieces.push(Primitive::Line { start: from, end: enter });
            }
            pieces.push(Primitive::from_tangent(enter, u, leave, STRAIGHT));
            from = leave;
        }
        let last = vertices[vertices.len() - 1];
        if from != last || pieces.is_empty() {
            pieces.push(Primitive::Line { start: from, end: last });
        }
        pieces
    }

    /// `path`, the path on from knot `i`, entered along `tangent` where it starts in another
    /// direction: a biarc from the start onto its first segment, as near the start as keeps the
    /// tolerance, then the rest of that segment. As it is where no such biarc does.
    fn turned_onto(&self, tangent: Point, mut path: Vec<Primitive>, i: usize) -> Vec<Primitive> {
        let Some(&Primitive::Line { start, end }) = path.first() else { return path };
        let along = path[0].start_tangent();
        if angle(tangent, along) <= JOINT_ANGLE {
            return path;
        }
        let mut share = 0.5;
        for _ in 0..40 {
            let onto = start.lerp(end, share);
            if let Some(turn) = biarc(start, tangent, onto, along, STRAIGHT) {
                let chain = [turn[0], turn[1], Primitive::Line { start: onto, end }];
                let keeps = if path.len() == 1 {
                    self.follows(&chain, i, i + 1)
                } else {
                    self.follows_span(&chain, start, end)
                };
                if keeps {
                    path.splice(0..1, chain.into_iter().filter(|p| p.length() > 0.0));
                    return path;
                }
            }
            share /= 2.0;
        }
        path
    }

    /// `chain` and the segment `a`–`b` it runs along (from `a` to `b`) within the tolerance of
    /// each other, both ways.
    fn follows_span(&self, chain: &[Primitive], a: Point, b: Point) -> bool {
        let (sagitta, joints) = span_deviation(chain, 0.0, chain.len() as f64, a, b);
        sagitta + joints <= self.tolerance
    }

    /// The biarc from point `i` (leaving along `tangent`) to point `j` if it passes within the
    /// tolerance of every point between.
    fn biarc(&self, i: usize, tangent: Point, j: usize) -> Option<Vec<Primitive>> {
        let pieces = biarc(self.point(i), tangent, self.point(j), self.tangent(j), STRAIGHT)?;
        self.holds(&pieces, i, j).then(|| pieces.to_vec())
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
        (sweep_ok && arrives && self.holds(&[arc], i, j)).then(|| vec![arc])
    }

    /// The ends `j` in `i + 1 ..= reach` the search for the farthest one for which `attempt(j)`
    /// gives pieces (galloping, then bisection) found good, with the `NEAR` knots just before that
    /// farthest one, and their pieces: farthest first, none if not even `i + 1` is good. A step
    /// may end before the farthest knot it reaches, and arrive there in a direction that goes on
    /// farther.
    fn reached(
        &self,
        i: usize,
        reach: usize,
        attempt: impl Fn(usize) -> Option<Vec<Primitive>>,
    ) -> Vec<(usize, Vec<Primitive>)> {
        const NEAR: usize = 2;
        let Some(first) = attempt(i + 1) else { return Vec::new() };
        let mut good = vec![(i + 1, first)];
        let mut tried = vec![i + 1];
        let mut bad = None;
        let mut step = 1;
        while good[good.len() - 1].0 < reach {
            let j = (i + 2 * step).min(reach);
            tried.push(j);
            match attempt(j) {
                Some(found) => good.push((j, found)),
                None => {
                    bad = Some(j);
                    break;
                }
            }
            step *= 2;
        }
        if let Some(mut bad) = bad {
            let mut best = good[good.len() - 1].0;
            while bad - best > 1 {
                let mid = best + (bad - best) / 2;
                tried.push(mid);
                match attempt(mid) {
                    Some(found) => {
                        best = mid;
                        good.push((mid, found));
                    }
                    None => bad = mid,
                }
            }
        }
        good.sort_by_key(|g| std::cmp::Reverse(g.0));
        let farthest = good[0].0;
        for j in (farthest.saturating_sub(NEAR).max(i + 1)..farthest).rev() {
            if !tried.contains(&j) {
                if let Some(found) = attempt(j) {
                    good.push((j, found));
                }
            }
        }
        good.sort_by_key(|g| std::cmp::Reverse(g.0));
        good
    }

    /// The steps from knot `i`, leaving along `tangent`: one arc or a biarc to each knot the search
    /// looks at ([`Fitter::reached`]), or, where neither reaches the next knot, the path to it; and
    /// whether it was that.
    fn steps_from(&self, i: usize, tangent: Point, reach: usize) -> (Vec<Step>, bool) {
        let closing = self.closed;
        let end = if self.closed { self.points.len() } else { self.points.len() - 1 };
        let step = |(last, found): (usize, Vec<Primitive>)| Step {
            pieces: found.into_iter().filter(|p| p.length() > 0.0).collect(),
            first: i,
            last,
        };
        let by_arc = self.reached(i, reach, |j| self.arc(i, tangent, j, closing && j == end));
        let by_biarc = self.reached(i, reach, |j| self.biarc(i, tangent, j));
        // Along a straight run, the segment to its end: an arc that reaches farther bends past it.
        let is_line = |j: usize| {
            matches!(Primitive::from_tangent(self.point(i), tangent, self.point(j), STRAIGHT), Primitive::Line { .. })
        };
        let mut by_line = Vec::new();
        if is_line(i + 1) {
            by_line =
                self.reached(
                    i,
                    reach,
                    |j| if is_line(j) { self.arc(i, tangent, j, closing && j == end) } else { None },
                );
            by_line.truncate(1);
        }
        let steps: Vec<Step> = by_arc.into_iter().chain(by_line).chain(by_biarc).map(step).collect();
        if steps.is_empty() {
            let path = self.turned_onto(tangent, self.path_between(i, i + 1), i);
            return (vec![step((i + 1, path))], true);
        }
        (steps, false)
    }

    /// The pieces, and how many steps fell back on the path between two neighbouring knots.
    ///
    /// The steps are chosen for the fewest pieces by a beam search: the spline's states after
    /// `c` pieces (a knot and the direction the spline arrives there in) are each taken on by
    /// every step the search looks at ([`Fitter::steps_from`]). Of the states after `c` pieces,
    /// one per knot (the fewest flaws, then arcs, then the nearest its knot's own tangent), the
    /// `BEAM` farthest go on, and the `BEAM` farthest of the rest that arrive along their knot's
    /// tangent. A single arc that reaches far can arrive in a direction nothing goes on from; the
    /// search keeps the states a step shorter that go on farther. Of the splines that reach the
    /// end within `SLACK` counts of the first, the fewest flaws, then pieces, then arcs wins.
    fn run(&self) -> (Vec<Piece>, usize) {
        const BEAM: usize = 3;
        // Layers past the first that reaches the end in which a spline with fewer tangent jumps
        // or fallbacks is still looked for.
        const SLACK: usize = 4;
        struct Node {
            step: Option<Step>,
            knot: usize,
            tangent: Point,
            /// Tangent jumps (where no biarc turned onto the path) and fallbacks on the way here.
            flaws: (usize, usize),
            /// Arcs on the way here: of two splines of as many pieces, the one with more segments.
            bends: usize,
            parent: usize,
            count: usize,
        }
        let n = self.points.len();
        // Closed, the spline ends where it starts, at point n (= point 0).
        let end = if self.closed { n } else { n - 1 };
        let mut nodes = vec![Node {
            step: None,
            knot: 0,
            tangent: self.tangent(0),
            flaws: (0, 0),
            bends: 0,
            parent: usize::MAX,
            count: 0,
        }];
        let mut layers: Vec<Vec<usize>> = vec![vec![0]];
        let mut done: Option<(usize, usize)> = None;
        let mut c = 0;
        while c < layers.len() && done.is_none_or(|(first, _)| c <= first + SLACK) {
            let mut layer = std::mem::take(&mut layers[c]);
            // One state per knot: the fewest flaws, then arcs, then the most nearly along the knot's
            // tangent.
            let off = |node: &Node| angle(node.tangent, self.tangent(node.knot));
            layer.sort_by(|&a, &b| {
                let (a, b) = (&nodes[a], &nodes[b]);
                b.knot
                    .cmp(&a.knot)
                    .then(a.flaws.cmp(&b.flaws))
                    .then(a.bends.cmp(&b.bends))
                    .then(off(a).total_cmp(&off(b)))
            });
            layer.dedup_by_key(|&mut k| nodes[k].knot);
            layer.sort_by(|&a, &b| nodes[a].flaws.cmp(&nodes[b].flaws).then(nodes[b].knot.cmp(&nodes[a].knot)));
            // The farthest states, and the farthest of those that arrive along their knot's own
            // tangent (after a biarc): a chain of single arcs reaches far, but each arrives less
            // well than the one before, and the states it crowds out may go on farther.
            let anchored = |k: usize| off(&nodes[k]) <= JOINT_ANGLE;
            let mut kept: Vec<usize> = layer.iter().copied().take(BEAM).collect();
            kept.extend(layer.iter().copied().skip(BEAM).filter(|&k| anchored(k)).take(BEAM));
            for &k in kept.iter().filter(|&&k| nodes[k].knot == end) {
                let key = |k: usize| (nodes[k].flaws, nodes[k].count, nodes[k].bends);
                if done.is_none_or(|(_, best)| key(k) < key(best)) {
                    done = Some((done.map_or(c, |(first, _)| first), k));
                }
            }
            kept.retain(|&k| nodes[k].knot != end);
            for parent in kept {
                let (i, tangent, flaws) = (nodes[parent].knot, nodes[parent].tangent, nodes[parent].flaws);
                // At most n − 1 points ahead, so that no piece joins a point to itself.
                let reach = end.min(i + n - 1);
                let (children, fell_back) = self.steps_from(i, tangent, reach);
                for step in children {
                    let jumped = step.pieces.first().is_some_and(|p| angle(p.start_tangent(), tangent) > JOINT_ANGLE);
                    let flaws = (flaws.0 + jumped as usize, flaws.1 + fell_back as usize);
                    let bends = nodes[parent].bends + step.pieces.iter().filter(|p| p.radius().is_some()).count();
                    let count = c + step.pieces.len().max(1);
                    let tangent = step.pieces.last().map_or(self.tangent(step.last), |p| p.end_tangent());
                    let knot = step.last;
                    nodes.push(Node { step: Some(step), knot, tangent, flaws, bends, parent, count });
                    if layers.len() <= count {
                        layers.resize_with(count + 1, Vec::new);
                    }
                    layers[count].push(nodes.len() - 1);
                }
            }
            c += 1;
        }
        let (_, mut at) = done.expect("every state goes on by at least one piece, so some reaches the end");
        let fallbacks = nodes[at].flaws.1;
        let mut steps: Vec<Step> = Vec::new();
        while let Some(step) = nodes[at].step.take() {
            if !step.pieces.is_empty() {
                steps.push(step);
            }
            at = nodes[at].parent;
        }
        steps.reverse();
        let merged = match self.follow {
            Follow::Points => self.merge(
                steps
                    .into_iter()
                    .flat_map(|s| {
                        s.pieces.into_iter().map(move |primitive| Piece { primitive, first: s.first, last: s.last })
                    })
                    .collect(),
            ),
            Follow::Path => self.merge_steps(steps),
        };
        let pieces = if self.closed { self.one_circle(&merged).unwrap_or(merged) } else { merged };
        (pieces, fallbacks)
    }

    /// Neighbouring pieces joined into one wherever the one piece stays within the tolerance of both
    /// pieces' points, turns by at most a half turn, and leaves in the second's direction.
    fn merge(&self, pieces: Vec<Piece>) -> Vec<Piece> {
        let mut out: Vec<Piece> = Vec::with_capacity(pieces.len());
        for piece in pieces {
            if let Some(last) = out.last() {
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
                    let last = out.last_mut().expect("a last piece was just read");
                    *last = Piece { primitive: joined, first: last.first, last: piece.last };
                    continue;
                }
            }
            out.push(piece);
        }
        out
    }

    /// Neighbouring steps (the pieces from one knot to another) joined into one arc or segment
    /// wherever it follows the path between their knots, turns by at most a half turn, and leaves
    /// in the second's direction. Whole steps only: a piece that starts or ends at a biarc's joint
    /// has no knot there to measure the path from.
    fn merge_steps(&self, steps: Vec<Step>) -> Vec<Piece> {
        let mut out: Vec<Step> = Vec::with_capacity(steps.len());
        for step in steps {
            if let Some(last) = out.last_mut() {
                let (a, b) = (last.pieces[0], step.pieces[step.pieces.len() - 1]);
                let joined = Primitive::from_tangent(a.start(), a.start_tangent(), b.end(), STRAIGHT);
                let half_turn = match joined {
                    Primitive::Arc { sweep, .. } => sweep.abs() <= std::f64::consts::PI,
                    Primitive::Line { .. } => true,
                };
                if half_turn
                    && angle(joined.end_tangent(), b.end_tangent()) <= JOINT_ANGLE
                    && self.follows(&[joined], last.first, step.last)
                {
                    *last = Step { pieces: vec![joined], first: last.first, last: step.last };
                    continue;
                }
            }
            out.push(step);
        }
        out.into_iter()
            .flat_map(|s| s.pieces.into_iter().map(move |primitive| Piece { primitive, first: s.first, last: s.last }))
            .collect()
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
        self.holds(&halves, 0, self.points.len())
            .then(|| halves.iter().map(|&primitive| Piece { primitive, first: 0, last: self.points.len() }).collect())
    }
}

/// The point of `chain` nearest to `p` at or past position `from` (piece `k` spans positions
/// `k ..= k + 1`), and its distance from `p`.
fn nearest(chain: &[Primitive], p: Point, from: f64) -> (f64, f64) {
    let mut best = (chain.len() as f64, f64::INFINITY);
    for (k, piece) in chain.iter().enumerate().skip(from.floor() as usize) {
        // A piece surely no nearer than the best so far (its whole circle or line is not) cannot
        // win: it is passed over without its angle.
        if piece.distance_below(p) >= best.1 {
            continue;
        }
        let (t, distance) = piece.nearest_from(p, (from - k as f64).max(0.0));
        if distance < best.1 {
            best = (k as f64 + t, distance);
        }
    }
    best
}

/// For the part of `chain` between positions `from` and `to`: the largest sagitta of its pieces'
/// parts, and the largest distance of a joint strictly between from the segment `a`–`b`.
fn span_deviation(chain: &[Primitive], from: f64, to: f64, a: Point, b: Point) -> (f64, f64) {
    let (mut sagitta, mut joints) = (0.0f64, 0.0f64);
    for (k, piece) in chain.iter().enumerate().skip(from.floor() as usize) {
        let (low, high) = ((from - k as f64).max(0.0), (to - k as f64).min(1.0));
        if high < low {
            break;
        }
        sagitta = sagitta.max(piece.sagitta(high - low));
        if (k + 1) as f64 > from && ((k + 1) as f64) < to {
            joints = joints.max(crate::accuracy::segment_distance(piece.end(), a, b));
        }
    }
    (sagitta, joints)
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
    use std::f64::consts::{FRAC_PI_2, TAU};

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

    /// A rounded rectangle `w` by `h`, corners of radius `r` at 5° steps, sides at steps of 0.5: a
    /// closed composition of 4 segments and 4 quarter circles, tangent-continuous.
    fn rounded_rectangle(w: f64, h: f64, r: f64) -> Vec<Point> {
        let signs = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];
        let centres: Vec<Point> =
            signs.iter().map(|&(sx, sy)| Point::new(sx * (w / 2.0 - r), sy * (h / 2.0 - r))).collect();
        let on = |c: Point, a: f64| c + Point::new(a.cos(), a.sin()) * r;
        let mut points = Vec::new();
        for (k, &c) in centres.iter().enumerate() {
            let (start, finish) = (k as f64 * FRAC_PI_2, (k + 1) as f64 * FRAC_PI_2);
            points.extend((0..18).map(|s| on(c, start + (s as f64 * 5.0).to_radians())));
            let (a, b) = (on(c, finish), on(centres[(k + 1) % 4], finish));
            let steps = ((b - a).length() / 0.5).round() as usize;
            points.extend((0..steps).map(|s| a.lerp(b, s as f64 / steps as f64)));
        }
        points
    }

    #[test]
    fn a_composition_of_segments_and_arcs_is_fitted_by_its_own_pieces() {
        // Where a side meets a corner, the circle through a point and its neighbours mixes the two;
        // the circles on either side agree, and give the tangent both share.
        let shape = rounded_rectangle(40.0, 20.0, 5.0);
        let tangents = estimate_tangents(&shape, true);
        assert!((tangents[0] - Point::new(0.0, 1.0)).length() < 1e-12, "{:?}", tangents[0]);
        assert!((tangents[18] - Point::new(-1.0, 0.0)).length() < 1e-12, "{:?}", tangents[18]);
        for tolerance in [1e-1, 3e-2, 1e-2, 1e-3, 1e-6] {
            let spline = fit(&shape, None, true, tolerance).unwrap();
            assert_eq!(spline.len(), 8, "{tolerance}: {spline:?}");
            for (k, piece) in spline.iter().enumerate() {
                match (k % 2, piece.radius()) {
                    (0, Some(radius)) => assert!((radius - 5.0).abs() < 1e-9, "{tolerance}: {piece:?}"),
                    (1, None) => {}
                    _ => panic!("{tolerance}: piece {k} is {piece:?}"),
                }
            }
            assert_tangent_continuous(&spline, true);
        }
        // A slot: two half circles, at 10° steps, and the two sides between, at steps of 0.5.
        let half = |centre: Point, from: f64| {
            (0..18).map(move |s| {
                let a = from + (s as f64 * 10.0).to_radians();
                centre + Point::new(a.cos(), a.sin()) * 3.0
            })
        };
        let slot: Vec<Point> = half(Point::new(10.0, 0.0), -FRAC_PI_2)
            .chain((0..20).map(|s| Point::new(10.0 - s as f64 * 0.5, 3.0)))
            .chain(half(Point::ZERO, FRAC_PI_2))
            .chain((0..20).map(|s| Point::new(s as f64 * 0.5, -3.0)))
            .collect();
        for tolerance in [1e-1, 1e-4] {
            let spline = fit(&slot, None, true, tolerance).unwrap();
            assert_eq!(spline.len(), 4, "{tolerance}: {spline:?}");
            assert_tangent_continuous(&spline, true);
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

    /// Points every `step` along the spline and along the polyline, and the distances of each from
    /// the other: the two-way distance, to the sampling's own error.
    fn two_way(spline: &[Primitive], polyline: &[Point], closed: bool, step: f64) -> f64 {
        let segments: Vec<Primitive> = (0..if closed { polyline.len() } else { polyline.len() - 1 })
            .map(|k| Primitive::Line { start: polyline[k], end: polyline[(k + 1) % polyline.len()] })
            .collect();
        let sampled = |pieces: &[Primitive]| -> Vec<Point> {
            pieces
                .iter()
                .flat_map(|p| {
                    let n = (p.length() / step).ceil().max(1.0) as usize;
                    (0..=n).map(move |k| p.at(k as f64 / n as f64))
                })
                .collect()
        };
        let (a, b) = (sampled(spline), sampled(&segments));
        worst_distance(&segments, &a).max(worst_distance(spline, &b))
    }

    #[test]
    fn a_level_is_followed_within_the_room_both_ways_and_tangent_continuously() {
        // Thin rectangles, whose lian4 curves turn sharply at the short ends, and a spiky polygon.
        let lian4 = crate::Scheme::by_name("lian4").unwrap();
        let spiky = [
            Point::new(0.66, 0.74),
            Point::new(0.28, 0.93),
            Point::new(-0.06, 0.80),
            Point::new(-0.13, 0.67),
            Point::new(-0.41, 0.28),
            Point::new(-0.39, 0.12),
            Point::new(-0.97, 0.09),
            Point::new(0.0, -0.66),
        ];
        let thin = [Point::new(0.0, 0.0), Point::new(10.0, 0.0), Point::new(10.0, 1.0), Point::new(0.0, 1.0)];
        for polygon in [thin.to_vec(), spiky.to_vec()] {
            let level = crate::subdivide(&polygon, &lian4, 7, Topology::Closed, 1 << 22).unwrap();
            for room in [1e-2, 1e-3] {
                for through in [Through::TouchPoints, Through::Midpoints, Through::Points] {
                    let fit = fit_level(&level, Topology::Closed, room, through).unwrap();
                    // Sampled at a quarter of the room: the samples' distances are exact, their largest
                    // at most the true one.
                    let away = two_way(&fit.pieces, &level, true, room / 4.0);
                    assert!(away <= room * (1.0 + 1e-9), "{room} {through:?}: {away}");
                    if through != Through::Points {
                        assert_tangent_continuous(&fit.pieces, true);
                    }
                }
            }
        }
    }

    #[test]
    fn a_corner_no_biarc_follows_is_rounded_within_the_room() {
        // Two touch points either side of a right-angled corner, too close for a biarc within 1e-3:
        // the polyline there, its corner rounded by an arc tangent to both edges.
        let level = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
        let fit = fit_level(&level, Topology::Closed, 1e-3, Through::TouchPoints).unwrap();
        assert!(fit.fallbacks > 0);
        assert_tangent_continuous(&fit.pieces, true);
        assert!(two_way(&fit.pieces, &level, true, 1e-4) <= 1e-3 * (1.0 + 1e-9));
        // The square's circumcircle would do for its points, not for its edges.
        let edges = fit_polyline(&level, None, true, 1e-3).unwrap();
        assert!(two_way(&edges, &level, true, 1e-4) <= 1e-3 * (1.0 + 1e-9));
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
