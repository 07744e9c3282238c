//! [`crossings`]: which polylines of a collection cross or touch themselves or one another, for the
//! check that smoothing keeps valid geometry valid. Candidate pairs come from a packed R-tree of
//! the boxes of runs of consecutive segments ([`BoxTree`]), so that no layout makes the check
//! quadratic in anything but the pairs whose boxes really overlap; each candidate gets exact
//! orientation tests (Shewchuk's adaptive predicates, the `robust` crate).

use robust::{orient2d, Coord};

use crate::boxes::{meets, Bounds, BoxTree};
use crate::error::Error;
use crate::kernel::threads::Threads;
use crate::Point;

/// One segment of a polyline: its curve, its place among the curve's segments of non-zero length,
/// and its two ends.
#[derive(Clone, Copy)]
struct Segment {
    curve: usize,
    index: usize,
    /// Where `a` is in the coordinates.
    at: usize,
    a: Point,
    b: Point,
}

/// The pairs `(i, j)`, `i ≤ j`, of polylines that cross or touch where they may not (`i == j`: a
/// polyline crossing or touching itself), among polylines of the same group. Curve `i` is
/// `coords[offsets[i]..offsets[i + 1]]`, closed when `closed[i]`; `groups[i]` its group (polylines of
/// different groups may cross: rings of different polygons smoothed apart, say).
///
/// Allowed contacts: consecutive segments of a polyline at their common vertex (round the seam of a
/// closed one, and at the ends of an open one that closes on itself), and two segments that share an
/// end point that is an end point of both their polylines (a node where arcs meet). Everything else
/// counts: a proper crossing, an end point on another segment, a collinear overlap.
///
/// ```
/// use circlecut::{crossings, Point};
/// let coords = [Point::new(0.0, 0.0), Point::new(2.0, 2.0), Point::new(0.0, 2.0), Point::new(2.0, 0.0)];
/// assert_eq!(crossings(&coords, &[0, 2, 4], &[false, false], &[0, 0])?, vec![(0, 1)]);
/// assert_eq!(crossings(&coords, &[0, 2, 4], &[false, false], &[0, 1])?, vec![]);
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn crossings(
    coords: &[Point],
    offsets: &[usize],
    closed: &[bool],
    groups: &[u64],
) -> Result<Vec<(usize, usize)>, Error> {
    find(coords, offsets, closed, groups, None)
}

/// The pairs of [`crossings`] with at least one curve among the `changed` ones (one flag per curve):
/// after some curves of a checked collection change, only their pairs need looking at again, and
/// only their segments are queried.
///
/// ```
/// use circlecut::{crossings_of_changed, Point};
/// let coords = [Point::new(0.0, 0.0), Point::new(2.0, 2.0), Point::new(0.0, 2.0), Point::new(2.0, 0.0)];
/// assert_eq!(crossings_of_changed(&coords, &[0, 2, 4], &[false, false], &[0, 0], &[false, true])?, vec![(0, 1)]);
/// assert_eq!(crossings_of_changed(&coords, &[0, 2, 4], &[false, false], &[0, 0], &[false, false])?, vec![]);
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn crossings_of_changed(
    coords: &[Point],
    offsets: &[usize],
    closed: &[bool],
    groups: &[u64],
    changed: &[bool],
) -> Result<Vec<(usize, usize)>, Error> {
    find(coords, offsets, closed, groups, Some(changed))
}

fn find(
    coords: &[Point],
    offsets: &[usize],
    closed: &[bool],
    groups: &[u64],
    changed: Option<&[bool]>,
) -> Result<Vec<(usize, usize)>, Error> {
    let curves = crate::engine::check::check_offsets(offsets, coords.len())?;
    if closed.len() != curves || groups.len() != curves || changed.is_some_and(|c| c.len() != curves) {
        return Err(Error::BadOffsets {
            index: 0,
            reason: format!(
                "closed, groups and changed need one entry per curve ({curves}), got {}, {} and {}",
                closed.len(),
                groups.len(),
                changed.map_or(curves, <[bool]>::len)
            ),
        });
    }
    if let Some(index) = coords.iter().position(|p| !p.is_finite()) {
        return Err(Error::NonFinite { index, x: coords[index].x, y: coords[index].y });
    }
    // One index for every group, a pair of runs of different groups passed over before any test:
    // a tree per group costs more than it saves when the groups are many and small (a polygon
    // each, in a map smoothed without shared borders).
    let lines = Linework::new(coords, offsets, closed);
    let runs = &lines.runs;
    let together = |c: usize, d: usize| groups[c] == groups[d];
    let mut found = Vec::new();
    match changed {
        None => found.extend(lines.meeting_pairs(together, |s, t, out| {
            if !consecutive_apart(s, t) && meet(s, t) && !allowed(s, t, &lines) {
                out.push((s.curve.min(t.curve), s.curve.max(t.curve)));
            }
        })),
        Some(changed) => {
            // A tree of the changed segments only (few, after a round of the validity guard),
            // queried by every run.
            let picked: Vec<Segment> = runs
                .iter()
                .filter(|run| changed[run.curve])
                .flat_map(|run| lines.segments(run).into_iter().take(run.count))
                .collect();
            if !picked.is_empty() {
                let tree = BoxTree::new(&picked.iter().map(bounds).collect::<Vec<Bounds>>());
                let mut stack = Vec::new();
                for run in runs {
                    let (own, both) = (lines.segments(run), changed[run.curve]);
                    tree.search(run.bounds, &mut stack, |p| {
                        let t = &picked[p];
                        if !together(run.curve, t.curve) {
                            return;
                        }
                        for s in &own[..run.count] {
                            // Two changed segments: tested from the first of them only.
                            if s.at != t.at
                                && !(both && t.at < s.at)
                                && meets(bounds(s), bounds(t))
                                && meet(s, t)
                                && !allowed(s, t, &lines)
                            {
                                found.push((s.curve.min(t.curve), s.curve.max(t.curve)));
                            }
                        }
                    });
                }
            }
        }
    }
    found.sort_unstable();
    found.dedup();
    Ok(found)
}

/// The segments of a collection's curves, read from its coordinates where needed (a list of them
/// all would be the largest thing the check makes, and filling fresh memory costs more than the
/// tests), in runs, and what the contact test needs of each curve: its ends, whether it is closed,
/// and how many segments of non-zero length it has.
struct Linework<'a> {
    coords: &'a [Point],
    offsets: &'a [usize],
    closed: &'a [bool],
    ends: Vec<(Point, Point)>,
    /// Each curve's number of segments of non-zero length.
    counts: Vec<usize>,
    /// Every curve's runs, curve by curve.
    runs: Vec<Run>,
}

/// Up to [`RUN`] consecutive edges of one curve, the item the index holds: a smoothed curve's
/// segments are short and each meets its neighbours' boxes, so a tree of runs has a sixteenth of
/// the items and far fewer pairs of boxes to look at, while a run's box stays small.
struct Run {
    curve: usize,
    /// The curve's edge the run starts at.
    first: usize,
    /// The curve's segments of non-zero length before it.
    index: usize,
    /// The segments of non-zero length in the run.
    count: usize,
    bounds: Bounds,
}

/// Measured on a smoothed coverage of 1.4M points: 8 edges a run take 1.4 times as long as 16, 32
/// about as long.
const RUN: usize = 16;

/// Collections of fewer runs than this look inside their runs on one thread.
const PARALLEL_RUNS: usize = 1 << 13;

impl<'a> Linework<'a> {
    fn new(coords: &'a [Point], offsets: &'a [usize], closed: &'a [bool]) -> Self {
        let curves = closed.len();
        let mut lines = Linework {
            coords,
            offsets,
            closed,
            ends: Vec::with_capacity(curves),
            counts: Vec::with_capacity(curves),
            runs: Vec::new(),
        };
        for curve in 0..curves {
            let points = &coords[offsets[curve]..offsets[curve + 1]];
            lines.ends.push(points.first().zip(points.last()).map_or((Point::ZERO, Point::ZERO), |(a, b)| (*a, *b)));
            let count = lines.add_runs(curve);
            lines.counts.push(count);
        }
        lines
    }

    /// The edges of a curve: one per point when it is closed (the last back to the first), one
    /// fewer when it is open.
    fn edges(&self, curve: usize) -> usize {
        let n = self.offsets[curve + 1] - self.offsets[curve];
        if self.closed[curve] && n >= 3 {
            n
        } else {
            n.saturating_sub(1)
        }
    }

    /// Edge `k` of a curve: where its first point is in the coordinates, and its two points.
    fn edge(&self, curve: usize, k: usize) -> (Point, Point) {
        let (start, n) = (self.offsets[curve], self.offsets[curve + 1] - self.offsets[curve]);
        let next = if k + 1 == n { start } else { start + k + 1 };
        (self.coords[start + k], self.coords[next])
    }

    /// The runs of a curve, after those of the curves before it; returns its number of segments
    /// of non-zero length.
    fn add_runs(&mut self, curve: usize) -> usize {
        let (edges, mut index) = (self.edges(curve), 0);
        for first in (0..edges).step_by(RUN) {
            let mut run = Run {
                curve,
                first,
                index,
                count: 0,
                bounds: [f64::INFINITY, f64::INFINITY, -f64::INFINITY, -f64::INFINITY],
            };
            for k in first..(first + RUN).min(edges) {
                let (a, b) = self.edge(curve, k);
                if a != b {
                    run.count += 1;
                    run.bounds =
                        crate::boxes::union(run.bounds, [a.x.min(b.x), a.y.min(b.y), a.x.max(b.x), a.y.max(b.y)]);
                }
            }
            index += run.count;
            if run.count > 0 {
                self.runs.push(run);
            }
        }
        index
    }

    /// A run's segments of non-zero length (the first `run.count` entries).
    fn segments(&self, run: &Run) -> [Segment; RUN] {
        let mut out = [Segment { curve: run.curve, index: 0, at: 0, a: Point::ZERO, b: Point::ZERO }; RUN];
        let (start, end) = (self.offsets[run.curve], self.offsets[run.curve + 1]);
        let last = (start + run.first + RUN).min(start + self.edges(run.curve));
        let mut count = 0;
        for at in start + run.first..last {
            let (a, b) = (self.coords[at], self.coords[if at + 1 == end { start } else { at + 1 }]);
            if a != b {
                out[count] = Segment { curve: run.curve, index: run.index + count, at, a, b };
                count += 1;
            }
        }
        out
    }

    /// What `keep` makes of every pair of segments whose boxes meet (of curves that
    /// `together` says may meet), in an order that depends only on the segments: the pairs inside
    /// each run directly, the pairs of runs from a tree of their boxes.
    fn meeting_pairs<T: Send>(
        &self,
        together: impl Fn(usize, usize) -> bool + Sync,
        keep: impl Fn(&Segment, &Segment, &mut Vec<T>) + Sync,
    ) -> Vec<T> {
        let runs = &self.runs[..];
        let inside = |runs: &[Run]| {
            let mut out = Vec::new();
            for run in runs {
                let own = &self.segments(run)[..run.count];
                for (p, s) in own.iter().enumerate() {
                    for t in &own[p + 1..] {
                        if meets(bounds(s), bounds(t)) {
                            keep(s, t, &mut out);
                        }
                    }
                }
            }
            out
        };
        let mut out = if runs.len() < PARALLEL_RUNS {
            inside(runs)
        } else {
            use rayon::prelude::*;
            Threads::Auto.install(|parallel| match parallel {
                false => inside(runs),
                true => runs.par_chunks(PARALLEL_RUNS / 4).map(inside).flatten_iter().collect(),
            })
        };
        let boxes: Vec<Bounds> = runs.iter().map(|run| run.bounds).collect();
        out.extend(BoxTree::new(&boxes).collect_pairs(|a, b, out| {
            if !together(runs[a].curve, runs[b].curve) {
                return;
            }
            let (first, second) = (self.segments(&runs[a]), self.segments(&runs[b]));
            let second = &second[..runs[b].count];
            for s in &first[..runs[a].count] {
                let near = bounds(s);
                if !meets(near, runs[b].bounds) {
                    continue;
                }
                for t in second {
                    if meets(near, bounds(t)) {
                        keep(s, t, out);
                    }
                }
            }
        }));
        out
    }
}

/// Where the curves' linework meets other than at a vertex of both: each such point, and the
/// segment it lies inside (the one from coordinate `at` to the next point of its curve). An end of
/// one segment inside another is that end; two segments crossing properly give their computed
/// crossing point to both. Added as vertices, these points make every contact a shared vertex.
/// The input is checked (finite, offsets) by the caller.
pub(crate) fn contact_points(coords: &[Point], offsets: &[usize], closed: &[bool]) -> Vec<(usize, Point)> {
    let lines = Linework::new(coords, offsets, closed);
    lines.meeting_pairs(
        |_, _| true,
        |s, t, points| {
            if consecutive_apart(s, t) {
                return;
            }
            let (o1, o2) = (orient(s.a, s.b, t.a), orient(s.a, s.b, t.b));
            let (o3, o4) = (orient(t.a, t.b, s.a), orient(t.a, t.b, s.b));
            if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
                let point = crossing_point((s.a, s.b), (t.a, t.b));
                points.extend([(s.at, point), (t.at, point)]);
            } else {
                for (end, side, on) in [(t.a, o1, s), (t.b, o2, s), (s.a, o3, t), (s.b, o4, t)] {
                    if side == 0.0 && end != on.a && end != on.b && within(end, on.a, on.b) {
                        points.push((on.at, end));
                    }
                }
            }
        },
    )
}

/// Whether `s` and `t` are consecutive segments of one curve that meet only at their common vertex
/// (the far end of one off the other's line): the contact every curve has, told by one orientation
/// test instead of four.
fn consecutive_apart(s: &Segment, t: &Segment) -> bool {
    let (first, second) = if s.index < t.index { (s, t) } else { (t, s) };
    s.curve == t.curve
        && second.index == first.index + 1
        && first.b == second.a
        && orient(first.a, first.b, second.b) != 0.0
}

/// Where two segments that cross properly cross, computed from the segments as sets: the same
/// point whichever way each runs and whichever comes first, so that two curves that share a segment
/// get the same point from it.
fn crossing_point(s: (Point, Point), t: (Point, Point)) -> Point {
    let lexical = |p: &Point, q: &Point| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y));
    let sorted = |(a, b): (Point, Point)| if lexical(&a, &b).is_le() { (a, b) } else { (b, a) };
    let (s, t) = (sorted(s), sorted(t));
    let (s, t) = if lexical(&s.0, &t.0).then(lexical(&s.1, &t.1)).is_le() { (s, t) } else { (t, s) };
    let (d, e) = (s.1 - s.0, t.1 - t.0);
    let along = (t.0 - s.0).cross(e) / d.cross(e);
    s.0 + d * along.clamp(0.0, 1.0)
}

fn bounds(s: &Segment) -> Bounds {
    [s.a.x.min(s.b.x), s.a.y.min(s.b.y), s.a.x.max(s.b.x), s.a.y.max(s.b.y)]
}

fn orient(a: Point, b: Point, c: Point) -> f64 {
    orient2d(Coord { x: a.x, y: a.y }, Coord { x: b.x, y: b.y }, Coord { x: c.x, y: c.y })
}

/// `p` on the segment from `a` to `b`, given that the three are collinear.
fn within(p: Point, a: Point, b: Point) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether two segments have a point in common (exactly).
fn meet(s: &Segment, t: &Segment) -> bool {
    let (o1, o2) = (orient(s.a, s.b, t.a), orient(s.a, s.b, t.b));
    let (o3, o4) = (orient(t.a, t.b, s.a), orient(t.a, t.b, s.b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && within(t.a, s.a, s.b))
        || (o2 == 0.0 && within(t.b, s.a, s.b))
        || (o3 == 0.0 && within(s.a, t.a, t.b))
        || (o4 == 0.0 && within(s.b, t.a, t.b))
}

/// Whether the contact of two meeting segments is one a valid collection has.
fn allowed(s: &Segment, t: &Segment, curves: &Linework) -> bool {
    // The shared point, if the segments meet only at one common end point.
    let common = [(s.a, t.a), (s.a, t.b), (s.b, t.a), (s.b, t.b)].into_iter().find(|(p, q)| p == q).map(|(p, _)| p);
    let Some(point) = common else { return false };
    let other_s = if s.a == point { s.b } else { s.a };
    let other_t = if t.a == point { t.b } else { t.a };
    // Collinear and pointing the same way from the common point: they overlap beyond it.
    if orient(point, other_s, other_t) == 0.0 && (other_s - point).dot(other_t - point) > 0.0 {
        return false;
    }
    if s.curve == t.curve {
        // Consecutive segments, or the last and the first of a curve that closes.
        let (count, gap) = (curves.counts[s.curve], s.index.abs_diff(t.index));
        let (first, last) = curves.ends[s.curve];
        return gap == 1 || (gap + 1 == count && (curves.closed[s.curve] || first == last));
    }
    let node = |curve: usize| {
        let (first, last) = curves.ends[curve];
        !curves.closed[curve] && (point == first || point == last)
    };
    node(s.curve) && node(t.curve)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn batch(curves: &[&[(f64, f64)]]) -> (Vec<Point>, Vec<usize>) {
        let mut coords = Vec::new();
        let mut offsets = vec![0];
        for curve in curves {
            coords.extend(curve.iter().map(|&(x, y)| Point::new(x, y)));
            offsets.push(coords.len());
        }
        (coords, offsets)
    }

    fn check(curves: &[&[(f64, f64)]], closed: &[bool]) -> Vec<(usize, usize)> {
        let (coords, offsets) = batch(curves);
        crossings(&coords, &offsets, closed, &vec![0; curves.len()]).unwrap()
    }

    #[test]
    fn arcs_meeting_at_their_nodes_are_allowed_and_crossings_are_found() {
        // Three arcs from one node: a valid arc graph.
        let star: [&[(f64, f64)]; 3] = [
            &[(0.0, 0.0), (1.0, 0.0), (2.0, 1.0)],
            &[(0.0, 0.0), (0.0, 1.0), (-1.0, 2.0)],
            &[(0.0, 0.0), (-1.0, -1.0)],
        ];
        assert!(check(&star, &[false; 3]).is_empty());
        // A ring and a line through it; a ring touching itself; a line touching another's interior.
        let ring: &[(f64, f64)] = &[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)];
        assert_eq!(check(&[ring, &[(-1.0, 2.0), (5.0, 2.0)]], &[true, false]), vec![(0, 1)]);
        let bow: &[(f64, f64)] = &[(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)];
        assert_eq!(check(&[bow], &[true]), vec![(0, 0)]);
        assert!(check(&[ring], &[true]).is_empty());
        let t: [&[(f64, f64)]; 2] = [&[(0.0, 0.0), (4.0, 0.0)], &[(2.0, 0.0), (2.0, 3.0)]];
        assert_eq!(check(&t, &[false, false]), vec![(0, 1)]);
        // Collinear overlap beyond a shared node.
        let overlap: [&[(f64, f64)]; 2] = [&[(0.0, 0.0), (4.0, 0.0)], &[(0.0, 0.0), (2.0, 0.0), (2.0, 5.0)]];
        assert_eq!(check(&overlap, &[false, false]), vec![(0, 1)]);
        // An open arc that closes on itself at a node (a loop) is not a self-touch.
        let loop_: &[(f64, f64)] = &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 0.0)];
        assert!(check(&[loop_, &[(0.0, 0.0), (-1.0, 0.0)]], &[false, false]).is_empty());
    }

    #[test]
    fn a_crossing_point_is_the_same_whichever_way_the_segments_run() {
        let (a, b) = (Point::new(0.1, 0.3), Point::new(2.7, 1.9));
        let (c, d) = (Point::new(0.2, 1.7), Point::new(2.3, 0.1));
        let first = crossing_point((a, b), (c, d));
        for (s, t) in [((b, a), (c, d)), ((a, b), (d, c)), ((c, d), (a, b)), ((d, c), (b, a))] {
            assert_eq!(crossing_point(s, t), first);
        }
        assert!(orient(a, b, first).abs() < 1e-12 && orient(c, d, first).abs() < 1e-12);
    }

    #[test]
    fn the_index_finds_what_all_pairs_find() {
        // Curves of 2 to 24 points, open and closed, some with repeated points: several runs of
        // the index per curve, segments of zero length inside them.
        let mut random = crate::testing::Lcg(7);
        let mut next = |m: u64| (random.next_u64() >> 33) % m;
        for round in 0..40 {
            let curves: Vec<Vec<(f64, f64)>> = (0..6)
                .map(|_| {
                    let n = 2 + next(23) as usize;
                    let mut points: Vec<(f64, f64)> =
                        (0..n).map(|_| (next(1000) as f64 / 100.0, next(1000) as f64 / 100.0)).collect();
                    if n > 3 && round % 3 == 0 {
                        points[n / 2] = points[n / 2 - 1];
                    }
                    points
                })
                .collect();
            let closed: Vec<bool> = (0..6).map(|c| curves[c].len() >= 3 && (c + round) % 2 == 0).collect();
            let refs: Vec<&[(f64, f64)]> = curves.iter().map(|c| c.as_slice()).collect();
            // Every curve in one group, or three groups (curves of different groups may cross).
            let groups: Vec<u64> = (0..6).map(|c| if round % 2 == 0 { 0 } else { c as u64 % 3 }).collect();
            let (coords, offsets) = batch(&refs);
            let found = crossings(&coords, &offsets, &closed, &groups).unwrap();
            let lines = Linework::new(&coords, &offsets, &closed);
            // Every segment of non-zero length, numbered along its curve, by hand.
            let segs = |c: usize| -> Vec<Segment> {
                let points: Vec<Point> = curves[c].iter().map(|&(x, y)| Point::new(x, y)).collect();
                let n = points.len();
                let edges = if closed[c] { n } else { n - 1 };
                let mut out = Vec::new();
                for k in 0..edges {
                    let (a, b) = (points[k], points[(k + 1) % n]);
                    if a != b {
                        out.push(Segment { curve: c, index: out.len(), at: offsets[c] + k, a, b });
                    }
                }
                out
            };
            let mut brute = Vec::new();
            for i in 0..6 {
                for j in (i..6).filter(|&j| groups[i] == groups[j]) {
                    let (si, sj) = (segs(i), segs(j));
                    let hit = si.iter().any(|s| {
                        sj.iter().any(|t| (i != j || s.index != t.index) && meet(s, t) && !allowed(s, t, &lines))
                    });
                    if hit {
                        brute.push((i, j));
                    }
                }
            }
            assert_eq!(found, brute, "round {round}");
            // Only the pairs with a changed curve, found by querying the changed curves' segments.
            let changed: Vec<bool> = (0..6).map(|c| (c * 7 + found.len()) % 3 == 0).collect();
            let some = crossings_of_changed(&coords, &offsets, &closed, &groups, &changed).unwrap();
            let expected: Vec<(usize, usize)> =
                brute.iter().copied().filter(|&(i, j)| changed[i] || changed[j]).collect();
            assert_eq!(some, expected, "round {round}");
        }
    }

    #[test]
    fn contacts_are_found_across_runs_of_a_long_curve() {
        // A 40-point zigzag crossed by a line near its far end (in its last run), and touched by
        // a point on its tenth segment.
        let zigzag: Vec<(f64, f64)> = (0..40).map(|k| (k as f64, (k % 2) as f64)).collect();
        let (coords, offsets) = batch(&[&zigzag, &[(35.2, -1.0), (35.2, 2.0)], &[(9.5, 0.5), (9.5, 3.0)]]);
        let found = contact_points(&coords, &offsets, &[false; 3]);
        assert!(found.iter().any(|&(at, p)| at == 35 && p.x == 35.2), "{found:?}");
        assert!(found.iter().any(|&(at, p)| at == 9 && p == Point::new(9.5, 0.5)), "{found:?}");
        assert_eq!(found.len(), 3, "{found:?}");
    }
}
