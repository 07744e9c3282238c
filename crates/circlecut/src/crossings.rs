//! [`crossings`]: which polylines of a collection cross or touch themselves or one another, for the
//! check that smoothing keeps valid geometry valid. Candidate pairs come from a packed R-tree of
//! the segments' boxes ([`BoxTree`]), one per group, so that no layout makes the check quadratic in
//! anything but the pairs whose boxes really overlap; each candidate gets exact orientation tests
//! (Shewchuk's adaptive predicates, the `robust` crate).

use robust::{orient2d, Coord};

use crate::boxes::{Bounds, BoxTree};
use crate::error::Error;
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

/// What the contact test needs of each polyline: its ends, whether it is closed, and how many
/// segments of non-zero length it has.
struct Curves<'a> {
    ends: Vec<(Point, Point)>,
    closed: &'a [bool],
    segments: Vec<usize>,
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
    let (mut segments, info) = segments_of(coords, offsets, closed);
    // One tree per group: segments of other groups never count, and would only crowd the index.
    segments.sort_by_key(|s| groups[s.curve]);
    let mut found = Vec::new();
    let mut start = 0;
    while start < segments.len() {
        let group = groups[segments[start].curve];
        let end =
            start + segments[start..].iter().position(|s| groups[s.curve] != group).unwrap_or(segments.len() - start);
        let members = &segments[start..end];
        let boxes: Vec<Bounds> = members.iter().map(bounds).collect();
        let mut test = |k: usize, j: usize| {
            let (s, t) = (&members[k], &members[j]);
            let (i, j) = if s.curve <= t.curve { (s.curve, t.curve) } else { (t.curve, s.curve) };
            if found.last() != Some(&(i, j)) && meet(s, t) && !allowed(s, t, &info) {
                found.push((i, j));
            }
        };
        match changed {
            None => {
                let tree = BoxTree::new(&boxes);
                let pairs = tree.collect_pairs(|k, j| {
                    let (s, t) = (&members[k], &members[j]);
                    (meet(s, t) && !allowed(s, t, &info)).then(|| (s.curve.min(t.curve), s.curve.max(t.curve)))
                });
                found.extend(pairs);
            }
            Some(changed) => {
                // A tree of the changed segments only (few, after a round of the validity guard),
                // queried by every segment of the group.
                let picked: Vec<usize> = (0..members.len()).filter(|&k| changed[members[k].curve]).collect();
                if !picked.is_empty() {
                    let tree = BoxTree::new(&picked.iter().map(|&k| boxes[k]).collect::<Vec<Bounds>>());
                    let mut stack = Vec::new();
                    for k in 0..members.len() {
                        let both = changed[members[k].curve];
                        tree.search(boxes[k], &mut stack, |p| {
                            let j = picked[p];
                            // Two changed segments: tested from the first of them only.
                            if j != k && !(both && j < k) {
                                test(k, j);
                            }
                        });
                    }
                }
            }
        }
        start = end;
    }
    found.sort_unstable();
    found.dedup();
    Ok(found)
}

/// Every segment of non-zero length, and what the contact test needs of each curve.
fn segments_of<'a>(coords: &[Point], offsets: &[usize], closed: &'a [bool]) -> (Vec<Segment>, Curves<'a>) {
    let curves = closed.len();
    let mut segments = Vec::new();
    let mut info = Curves { ends: Vec::with_capacity(curves), closed, segments: Vec::with_capacity(curves) };
    for curve in 0..curves {
        let points = &coords[offsets[curve]..offsets[curve + 1]];
        let n = points.len();
        let edges = if closed[curve] && n >= 3 { n } else { n.saturating_sub(1) };
        let mut index = 0;
        for k in 0..edges {
            let (a, b) = (points[k], points[(k + 1) % n]);
            if a != b {
                segments.push(Segment { curve, index, at: offsets[curve] + k, a, b });
                index += 1;
            }
        }
        info.ends.push(points.first().zip(points.last()).map_or((Point::ZERO, Point::ZERO), |(a, b)| (*a, *b)));
        info.segments.push(index);
    }
    (segments, info)
}

/// Where the curves' linework meets other than at a vertex of both: each such point, and the
/// segment it lies inside (the one from coordinate `at` to the next point of its curve). An end of
/// one segment inside another is that end; two segments crossing properly give their computed
/// crossing point to both. Added as vertices, these points make every contact a shared vertex.
/// The input is checked (finite, offsets) by the caller.
pub(crate) fn contact_points(coords: &[Point], offsets: &[usize], closed: &[bool]) -> Vec<(usize, Point)> {
    let (segments, _) = segments_of(coords, offsets, closed);
    let boxes: Vec<Bounds> = segments.iter().map(bounds).collect();
    let tree = BoxTree::new(&boxes);
    let found = tree.collect_pairs(|k, j| {
        let (s, t) = (&segments[k], &segments[j]);
        let (o1, o2) = (orient(s.a, s.b, t.a), orient(s.a, s.b, t.b));
        let (o3, o4) = (orient(t.a, t.b, s.a), orient(t.a, t.b, s.b));
        let mut points = Vec::new();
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
        (!points.is_empty()).then_some(points)
    });
    found.into_iter().flatten().collect()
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
fn allowed(s: &Segment, t: &Segment, curves: &Curves) -> bool {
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
        let (count, gap) = (curves.segments[s.curve], s.index.abs_diff(t.index));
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
        let mut random = crate::testing::Lcg(7);
        let mut next = || ((random.next_u64() >> 33) % 1000) as f64 / 100.0;
        for _ in 0..20 {
            let curves: Vec<Vec<(f64, f64)>> = (0..6).map(|_| (0..5).map(|_| (next(), next())).collect()).collect();
            let refs: Vec<&[(f64, f64)]> = curves.iter().map(|c| c.as_slice()).collect();
            let found = check(&refs, &[false; 6]);
            let info = Curves {
                ends: curves.iter().map(|c| (Point::new(c[0].0, c[0].1), Point::new(c[4].0, c[4].1))).collect(),
                closed: &[false; 6],
                segments: vec![4; 6],
            };
            let mut brute = Vec::new();
            for i in 0..6 {
                for j in i..6 {
                    let segs = |c: usize| -> Vec<Segment> {
                        (0..4)
                            .map(|k| Segment {
                                curve: c,
                                index: k,
                                at: k,
                                a: Point::new(curves[c][k].0, curves[c][k].1),
                                b: Point::new(curves[c][k + 1].0, curves[c][k + 1].1),
                            })
                            .collect()
                    };
                    let (si, sj) = (segs(i), segs(j));
                    let hit = si.iter().any(|s| {
                        sj.iter().any(|t| (i != j || s.index != t.index) && meet(s, t) && !allowed(s, t, &info))
                    });
                    if hit {
                        brute.push((i, j));
                    }
                }
            }
            assert_eq!(found, brute);
            // Only the pairs with a changed curve, found by querying the changed curves' segments.
            let changed: Vec<bool> = (0..6).map(|c| (c * 7 + found.len()) % 3 == 0).collect();
            let (coords, offsets) = batch(&refs);
            let some = crossings_of_changed(&coords, &offsets, &[false; 6], &[0; 6], &changed).unwrap();
            let expected: Vec<(usize, usize)> =
                brute.iter().copied().filter(|&(i, j)| changed[i] || changed[j]).collect();
            assert_eq!(some, expected);
        }
    }
}
