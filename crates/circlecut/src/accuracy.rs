//! Levels chosen by accuracy: [`level_distance`], how far a level lies from the next, and
//! [`choose`], the fewest levels of one curve that reach a tolerance or a longest edge.

use crate::adaptive;
use crate::engine::stepper::Stepper;
use crate::engine::{level_sizes, subdivide_with, Options};
use crate::error::Error;
use crate::frame::Frame;
use crate::simplify::simplify;
use crate::thresholds::{FINEST_TOLERANCE, MAX_LEVELS, SLOWEST_DECAY, UNSETTLED_DECAY, UNSETTLED_LEVELS};
use crate::{Point, Scheme, Topology};

/// What levels chosen by accuracy must reach: a distance to the limit curve, a longest edge, or both.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Goal {
    /// The output lies within this distance of the scheme's limit curve, both ways.
    pub tolerance: Option<f64>,
    /// No edge of the output is longer than this.
    pub max_segment: Option<f64>,
}

/// How [`choose`] chooses: the scheme, the goal, whether to thin, the budget and threads.
pub(crate) struct Choice<'a> {
    pub scheme: &'a Scheme,
    pub goal: Goal,
    pub thin: bool,
    pub options: Options,
}

/// One curve at the level [`choose`] chose.
#[derive(Debug)]
pub(crate) struct Chosen {
    /// The level's points; with a tolerance and `thin`, only those it needs.
    pub points: Vec<Point>,
    pub level: usize,
    /// The bound on the level's distance to the limit curve (0 without a tolerance).
    pub bound: f64,
    /// The level's size before thinning, which the point budget counts.
    pub size: usize,
}

/// The fewest levels of `points` whose curve lies within `tolerance / 2` of the scheme's limit curve
/// and has no edge longer than `max_segment`, at most `ceiling`; with `thin` (and a tolerance but no
/// `max_segment`, which thinning would break), every point whose removal keeps the level within
/// `tolerance − bound` of itself is dropped (Douglas–Peucker), so that the result is within
/// `tolerance` of the limit.
///
/// The bound at level `L`: `d_L` ([`level_distance`] from level `L` to `L + 1`) times `1 / (1 − r)`,
/// the sum of the distances of all later levels if each is at most `r` times the one before, with
/// `r` the last measured ratio `d_L / d_{L−1}` or [`SLOWEST_DECAY`], whichever is larger. Each level
/// is made once, from the one before, in the curve's local frame ([`Stepper`]): the level returned is
/// the engine's level of that count, bit for bit.
///
/// A curve of many spans with a tolerance (and no `max_segment`) takes its levels span by span
/// ([`adaptive`]); the others, and a curve whose joints would leave too little of the tolerance,
/// one level for the whole curve ([`choose_uniform`]).
pub(crate) fn choose(
    points: &[Point],
    topology: Topology,
    ceiling: usize,
    parallel: bool,
    choice: &Choice,
) -> Result<Chosen, Error> {
    let Choice { scheme, goal: Goal { tolerance, max_segment }, thin, ref options } = *choice;
    let spans = if topology.is_closed() { points.len() } else { points.len().saturating_sub(1) };
    if spans >= adaptive::MIN_SPANS && !scheme.carries_normals() {
        let stepper = Stepper::new(points, scheme, topology)?;
        if let Some(tolerance) = tolerance {
            check_fineness(points, tolerance)?;
        }
        let max_points = options.max_points;
        let ask = adaptive::Ask { scheme, tolerance, max_segment, thin, ceiling, max_points, parallel };
        if let Some(chosen) = adaptive::choose(points, stepper.current(), stepper.frame(), topology, &ask)? {
            return Ok(chosen);
        }
    }
    choose_uniform(points, topology, ceiling, parallel, choice)
}

/// A tolerance below what float64 can resolve at the curve's extent is refused.
fn check_fineness(points: &[Point], tolerance: f64) -> Result<(), Error> {
    let extent = extent(points);
    if tolerance < FINEST_TOLERANCE * extent {
        return Err(Error::TooFine { tolerance, extent, finest: FINEST_TOLERANCE * extent });
    }
    Ok(())
}

/// [`choose`] with one level for the whole curve.
pub(crate) fn choose_uniform(
    points: &[Point],
    topology: Topology,
    ceiling: usize,
    parallel: bool,
    choice: &Choice,
) -> Result<Chosen, Error> {
    let Choice { scheme, goal: Goal { tolerance, max_segment }, thin, ref options } = *choice;
    let closed = topology.is_closed();
    let mut stepper = if scheme.carries_normals() {
        crate::engine::check_points(points, topology)?;
        None
    } else {
        Some(Stepper::new(points, scheme, topology)?)
    };
    if let Some(tolerance) = tolerance {
        check_fineness(points, tolerance)?;
    }
    // The kept first point of an open corner cutter: its level starts one point later.
    let offset = usize::from(topology.keep_ends() && scheme.vertex_slots() == 0);
    let unlimited = Options { max_points: usize::MAX, threads: options.threads };
    // A point-normal scheme's levels (which restart from the input) in the caller's coordinates.
    let (mut curve, mut finer) = (if stepper.is_none() { points.to_vec() } else { Vec::new() }, Vec::new());
    let (mut before, mut unsettled) = (0.0f64, 0);
    for level in 0..=MAX_LEVELS.min(ceiling) {
        let longest = match &stepper {
            Some(stepper) => stepper.to_world_length(longest_edge(stepper.current(), closed)),
            None => longest_edge(&curve, closed),
        };
        let long_edges = max_segment.is_some_and(|s| longest > s);
        if tolerance.is_none() && (!long_edges || level == ceiling) {
            if let Some(stepper) = &stepper {
                stepper.world(false, &mut curve)?;
            }
            return Ok(Chosen { size: curve.len(), points: curve, level, bound: 0.0 });
        }
        let size = match &stepper {
            Some(stepper) => stepper.next_len(),
            None => level_sizes(scheme, points.len(), level + 1, topology, usize::MAX).ok().map(|s| s[level + 1]),
        };
        if size.is_none_or(|size| size > options.max_points) {
            let goal = if long_edges { "max_segment" } else { "tolerance" };
            return Err(Error::GoalOverBudget { goal, level: level + 1, size, budget: options.max_points });
        }
        let distance = match &mut stepper {
            Some(stepper) => {
                stepper.advance(parallel)?;
                // Measured in the local frame, whose coordinates are moderate: squares are safe.
                let (coarse, fine) = (stepper.previous(), stepper.current());
                let squared = farthest(coarse, fine, scheme.arity(), closed, offset, segment_distance_squared);
                tolerance.map(|_| stepper.to_world_length(squared.sqrt()))
            }
            // A point-normal level comes from the input again: its state is more than its points.
            None => {
                finer = subdivide_with(points, scheme, level + 1, topology, &unlimited)?;
                match tolerance {
                    Some(_) => Some(level_distance(&curve, &finer, scheme.arity(), closed, offset)?),
                    None => None,
                }
            }
        };
        let (Some(tolerance), Some(distance)) = (tolerance, distance) else {
            std::mem::swap(&mut curve, &mut finer);
            continue;
        };
        let ratio = if before > 0.0 { (distance / before).max(SLOWEST_DECAY) } else { 0.5 };
        let bound = if ratio < UNSETTLED_DECAY { distance / (1.0 - ratio) } else { f64::INFINITY };
        unsettled = if ratio >= UNSETTLED_DECAY && level >= 3 { unsettled + 1 } else { 0 };
        if unsettled >= UNSETTLED_LEVELS && bound > tolerance / 2.0 {
            return Err(Error::NotSettling { tolerance, distance, level, levels: UNSETTLED_LEVELS });
        }
        if (!long_edges && bound <= tolerance / 2.0) || level == ceiling {
            if let Some(stepper) = &stepper {
                stepper.world(true, &mut curve)?;
            }
            let size = curve.len();
            if thin && max_segment.is_none() && level > 0 && size >= 3 {
                let kept = simplify(&curve, (tolerance - bound).max(0.0), closed)?;
                curve = kept.into_iter().map(|i| curve[i]).collect();
            }
            return Ok(Chosen { points: curve, level, bound, size });
        }
        std::mem::swap(&mut curve, &mut finer);
        before = distance;
    }
    Err(Error::TooManyLevels { levels: MAX_LEVELS + 1, max: MAX_LEVELS })
}

/// The larger side of the bounding box of `points` (finite), computed halved so that it cannot overflow.
fn extent(points: &[Point]) -> f64 {
    let (mut lo, mut hi) = (Point::new(f64::INFINITY, f64::INFINITY), Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY));
    for p in points {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    2.0 * (hi.x / 2.0 - lo.x / 2.0).max(hi.y / 2.0 - lo.y / 2.0)
}

/// The longest edge of a polyline (closed: with the closing edge); 0 without edges.
pub(crate) fn longest_edge(points: &[Point], closed: bool) -> f64 {
    let open = points.windows(2).map(|w| (w[1] - w[0]).length()).fold(0.0, f64::max);
    match (closed, points) {
        (true, [first, .., last]) => open.max((*first - *last).length()),
        _ => open,
    }
}

/// An upper bound of the Hausdorff distance between a level (`coarse`) and the next (`fine`), read
/// from their canonical order: each point of the next level is measured against the three edges of
/// the level it came from, and each vertex of the level against the next level's edges around its
/// own points. Every minimum is taken over fewer segments than the true one, so the result is at
/// least the true distance. `arity` is the scheme's; `offset` is 1 for the kept first point of an
/// open corner cutter (its level starts one point later), else 0.
///
/// Refused: fewer than 2 points in either level, a non-finite point, or a distance beyond the
/// float64 range (points near the largest float64).
///
/// ```
/// use circlecut::{level_distance, subdivide, Point, Scheme, Topology};
/// let square = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0), Point::new(0.0, 2.0)];
/// let next = subdivide(&square, &Scheme::by_name("chaikin")?, 1, Topology::Closed, 100)?;
/// // Chaikin cuts a quarter of each 2-unit edge off each corner: the corners are √2/4 from the cuts.
/// let d = level_distance(&square, &next, 2, true, 0)?;
/// assert!((d - 2f64.sqrt() / 4.0).abs() < 1e-15);
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn level_distance(
    coarse: &[Point],
    fine: &[Point],
    arity: usize,
    closed: bool,
    offset: usize,
) -> Result<f64, Error> {
    let (n, m) = (coarse.len(), fine.len());
    if n < 2 || m < 2 || arity == 0 {
        return Err(Error::TooFewPoints { needed: 2, got: n.min(m), closed });
    }
    for level in [coarse, fine] {
        if let Some(index) = level.iter().position(|p| !p.is_finite()) {
            return Err(Error::NonFinite { index, x: level[index].x, y: level[index].y });
        }
    }
    // Squares of moderate coordinates neither overflow nor lose a distance that matters; near the
    // ends of the float64 range every distance is computed scaled instead.
    let worst = if Frame::around(coarse).rescales() || Frame::around(fine).rescales() {
        farthest(coarse, fine, arity, closed, offset, segment_distance)
    } else {
        farthest(coarse, fine, arity, closed, offset, segment_distance_squared).sqrt()
    };
    // Points near the largest float64 can be farther apart than it.
    if !worst.is_finite() {
        return Err(Error::OutOfRange { index: 0 });
    }
    Ok(worst)
}

/// The largest of the per-point smallest `metric`s (a distance, or any increasing function of it)
/// of [`level_distance`]: the points of the finer level by the coarse edge they come from, each
/// against that edge and its two neighbours; every coarse vertex against the `2·arity + 3` fine edges
/// around its own points. Indices wrap (closed) or clamp (open) only near the ends.
fn farthest(
    coarse: &[Point],
    fine: &[Point],
    arity: usize,
    closed: bool,
    offset: usize,
    metric: impl Fn(Point, Point, Point) -> f64,
) -> f64 {
    let (n, m) = (coarse.len(), fine.len());
    let edges_a = if closed { n } else { n - 1 };
    let edges_b = if closed { m } else { m - 1 };
    let edge = |points: &[Point], edges: usize, k: isize| -> (Point, Point) {
        let k = if closed { k.rem_euclid(edges as isize) as usize } else { k.clamp(0, edges as isize - 1) as usize };
        (points[k], points[if k + 1 == points.len() { 0 } else { k + 1 }])
    };
    let mut worst = 0.0f64;
    for k in 0..edges_a {
        // Fine point i comes from coarse edge (i − offset) / arity, clamped to the edges there are.
        let lo = if k == 0 { 0 } else { k * arity + offset };
        let hi = if k + 1 == edges_a { m } else { (k + 1) * arity + offset };
        if lo >= hi.min(m) {
            continue;
        }
        let k = k as isize;
        let near = [edge(coarse, edges_a, k - 1), edge(coarse, edges_a, k), edge(coarse, edges_a, k + 1)];
        for &p in &fine[lo..hi.min(m)] {
            let best = near.iter().map(|&(a, b)| metric(p, a, b)).fold(f64::INFINITY, f64::min);
            worst = worst.max(best);
        }
    }
    let reach = arity + 1;
    for (j, &p) in coarse.iter().enumerate() {
        let centre = j * arity + offset;
        let best = if centre >= reach && centre + reach + 1 < m {
            // Inside: fine edges centre − reach ..= centre + reach, one after another.
            fine[centre - reach..=centre + reach + 1]
                .windows(2)
                .map(|w| metric(p, w[0], w[1]))
                .fold(f64::INFINITY, f64::min)
        } else {
            let (centre, reach) = (centre as isize, reach as isize);
            (-reach..=reach)
                .map(|shift| {
                    let (a, b) = edge(fine, edges_b, centre + shift);
                    metric(p, a, b)
                })
                .fold(f64::INFINITY, f64::min)
        };
        worst = worst.max(best);
    }
    worst
}

/// [`farthest`] by squares, for the span-by-span distances' test.
#[cfg(test)]
pub(crate) fn farthest_squared(coarse: &[Point], fine: &[Point], arity: usize, closed: bool, offset: usize) -> f64 {
    farthest(coarse, fine, arity, closed, offset, segment_distance_squared)
}

/// The square of the distance from `p` to the segment from `a` to `b`, for moderate coordinates
/// (no square overflows; one that underflows is far below their rounding): no square root, which
/// costs more than the rest.
#[inline(always)]
pub(crate) fn segment_distance_squared(p: Point, a: Point, b: Point) -> f64 {
    let (d, w) = (b - a, p - a);
    let dd = d.length_squared();
    let t = if dd > 0.0 { (w.dot(d) / dd).clamp(0.0, 1.0) } else { 0.0 };
    (w - d * t).length_squared()
}

/// The distance from `p` to the segment from `a` to `b`, computed in units of the segment's larger
/// extent so that no square underflows (coordinates near 1e-300) or overflows.
pub(crate) fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let d = b - a;
    let unit = d.x.abs().max(d.y.abs());
    let t = if unit > 0.0 {
        let (dn, pn) = (d * (1.0 / unit), (p - a) * (1.0 / unit));
        let t = pn.dot(dn) / dn.length_squared();
        if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else if (p - a).dot(d) > 0.0 {
            1.0
        } else {
            0.0
        }
    } else {
        0.0
    };
    let gap = p - (a + d * t);
    gap.x.hypot(gap.y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{subdivide, Scheme};

    /// [`farthest`] as first written: every candidate edge of every point through a wrap or clamp.
    fn farthest_everywhere(coarse: &[Point], fine: &[Point], arity: usize, closed: bool, offset: usize) -> f64 {
        let (n, m) = (coarse.len(), fine.len());
        let (edges_a, edges_b) = if closed { (n, m) } else { (n - 1, m - 1) };
        let wrap = |k: isize, edges: usize| {
            if closed {
                k.rem_euclid(edges as isize) as usize
            } else {
                k.clamp(0, edges as isize - 1) as usize
            }
        };
        let mut worst = 0.0f64;
        for (i, &p) in fine.iter().enumerate() {
            let source = ((i as isize - offset as isize).div_euclid(arity as isize)).clamp(0, edges_a as isize - 1);
            let best = (-1..=1)
                .map(|s| {
                    let k = wrap(source + s, edges_a);
                    segment_distance_squared(p, coarse[k], coarse[(k + 1) % n])
                })
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(best);
        }
        let reach = arity as isize + 1;
        for (j, &p) in coarse.iter().enumerate() {
            let centre = (j * arity + offset) as isize;
            let best = (-reach..=reach)
                .map(|s| {
                    let k = wrap(centre + s, edges_b);
                    segment_distance_squared(p, fine[k], fine[(k + 1) % m])
                })
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(best);
        }
        worst
    }

    /// The loop by coarse edge takes the same candidates as every point through a wrap: the same
    /// value, bit for bit, for binary and ternary schemes, both kinds of end, short and long curves.
    #[test]
    fn the_distance_by_edges_is_the_distance_by_points() {
        let mut random = crate::testing::Lcg(7);
        let mut next = || random.unit();
        for name in ["chaikin", "lian4", "dlg4", "quartic3", "lian3"] {
            let scheme = Scheme::by_name(name).unwrap();
            for n in [3, 4, 7, 40] {
                let points: Vec<Point> = (0..n).map(|_| Point::new(10.0 * next(), 10.0 * next())).collect();
                for topology in
                    [Topology::Closed, Topology::Open { keep_ends: true }, Topology::Open { keep_ends: false }]
                {
                    let closed = topology.is_closed();
                    let offset = usize::from(topology.keep_ends() && scheme.vertex_slots() == 0);
                    let fine = subdivide(&points, &scheme, 1, topology, usize::MAX).unwrap();
                    let fast = farthest(&points, &fine, scheme.arity(), closed, offset, segment_distance_squared);
                    let slow = farthest_everywhere(&points, &fine, scheme.arity(), closed, offset);
                    assert_eq!(fast.to_bits(), slow.to_bits(), "{name} on {n} points, {topology:?}");
                }
            }
        }
    }

    #[test]
    fn a_level_is_at_its_own_distance_from_itself_and_short_input_is_refused() {
        let line = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(2.0, 1.0)];
        assert_eq!(level_distance(&line, &line, 1, false, 0).unwrap(), 0.0);
        assert!(level_distance(&line[..1], &line, 2, false, 0).is_err());
        // Lengths whose squares underflow: still the distance, not 0.
        let tiny = Point::new(0.0, 2.77e-229);
        assert_eq!(segment_distance(tiny, Point::ZERO, Point::ZERO), 2.77e-229);
        assert!((segment_distance(tiny, Point::new(-1e-229, 0.0), Point::new(1e-229, 0.0)) - 2.77e-229).abs() < 1e-243);
    }
}
