//! Sharp corners: a curve cut at its corners into open pieces that keep their ends, so that a corner
//! stays exactly where it was and a straight run between two corners stays straight.
//!
//! A vertex's turning angle is the angle between the directions into and out of it, from its
//! nearest distinct neighbours (repeated points do not hide a corner): 0° straight on, 180° a
//! hairpin. The ends of an open curve are corners already. The Python package
//! (`circlecut.corners`) and the PostgreSQL extension both ask these functions, so every entry
//! point finds the same corners.

use crate::error::Error;
use crate::Point;

/// The turning angle at every vertex in degrees; 0 where it is not defined (the ends of an open
/// curve, a curve of one distinct point).
///
/// ```
/// use circlecut::{turning_degrees, Point};
/// let square = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
/// assert_eq!(turning_degrees(&square, true), [90.0; 4]);
/// assert_eq!(turning_degrees(&square, false), [0.0, 90.0, 90.0, 0.0]);
/// ```
pub fn turning_degrees(points: &[Point], closed: bool) -> Vec<f64> {
    let n = points.len();
    let mut angles = vec![0.0; n];
    if n < 3 {
        return angles;
    }
    // Scaled by a power of two (exactly) so that differences, and their products, neither overflow
    // near the largest float64 nor underflow near the smallest.
    let largest = points.iter().fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    let scale = if largest > 0.0 && largest.is_finite() { power_of_two(-exponent(largest)) } else { (1.0, 1.0) };
    let scaled = |p: Point| Point::new(p.x * scale.0 * scale.1, p.y * scale.0 * scale.1);
    let edges = if closed { n } else { n - 1 };
    let step = |i: usize| scaled(points[(i + 1) % n]) - scaled(points[i]);
    let moves: Vec<usize> = (0..edges).filter(|&i| step(i) != Point::new(0.0, 0.0)).collect();
    if moves.len() < 2 {
        return angles;
    }
    let mut turn = |incoming: Point, outgoing: Point, at: usize| {
        let cross = incoming.x * outgoing.y - incoming.y * outgoing.x;
        let dot = incoming.x * outgoing.x + incoming.y * outgoing.y;
        angles[at % n] = cross.abs().atan2(dot) * (180.0 / std::f64::consts::PI);
    };
    if closed {
        turn(step(moves[moves.len() - 1]), step(moves[0]), moves[0]);
    }
    for pair in moves.windows(2) {
        turn(step(pair[0]), step(pair[1]), pair[1]);
    }
    angles
}

/// The sorted indices of the vertices that stay sharp: those turning by at least `keep_corners`
/// degrees and those listed in `corners` (an open curve's ends always). A corner inside a run of
/// repeated points marks the whole run, so that no piece starts or ends on a zero-length edge.
///
/// ```
/// use circlecut::{corner_indices, Point};
/// let l = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0)];
/// assert_eq!(corner_indices(&l, false, Some(60.0), &[])?, [0, 1, 2]);
/// assert_eq!(corner_indices(&l, false, Some(120.0), &[])?, [0, 2]);
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn corner_indices(
    points: &[Point],
    closed: bool,
    keep_corners: Option<f64>,
    corners: &[usize],
) -> Result<Vec<usize>, Error> {
    let n = points.len();
    let mut marked = vec![false; n];
    if let Some(angle) = keep_corners {
        if !(angle > 0.0 && angle <= 180.0) {
            return Err(Error::BadValue {
                name: "keep_corners",
                value: angle,
                expected: "an angle in degrees in (0, 180]",
            });
        }
        for (mark, turn) in marked.iter_mut().zip(turning_degrees(points, closed)) {
            *mark |= turn >= angle;
        }
    }
    for (i, &index) in corners.iter().enumerate() {
        if index >= n {
            return Err(Error::BadCorner { entry: i, value: index, points: n });
        }
        marked[index] = true;
    }
    if n == 0 {
        return Ok(Vec::new());
    }
    if !closed {
        marked[0] = true;
        marked[n - 1] = true;
    }
    // Spread each mark over its run of repeated points (for a closed curve, round the seam too).
    let mut run = vec![0usize; n];
    for i in 1..n {
        run[i] = run[i - 1] + usize::from(points[i] != points[i - 1]);
    }
    let last = run[n - 1];
    if closed && last > 0 && points[n - 1] == points[0] {
        run.iter_mut().filter(|r| **r == last).for_each(|r| *r = 0);
    }
    let mut marked_run = vec![false; last + 1];
    for (&r, &mark) in run.iter().zip(&marked) {
        marked_run[r] |= mark;
    }
    Ok((0..n).filter(|&i| marked_run[run[i]]).collect())
}

/// The corners of every curve of a ragged batch (curve `i` is `coords[offsets[i]..offsets[i + 1]]`,
/// closed as `closed[i]`, or `closed[0]` for all): those of [`corner_indices`], as one ragged array
/// of indices into each curve. `listed` gives the corners asked for by index: one list for every
/// curve, or (with `listed_offsets`) a list per curve. A curve with a non-finite point gets none (the
/// smoothing that follows refuses it, naming the point). An error names its curve.
///
/// ```
/// use circlecut::{corners_of_batch, Point};
/// let l = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0)];
/// let coords = [l, l].concat();
/// let (corners, offsets) = corners_of_batch(&coords, &[0, 3, 6], &[false, true], Some(60.0), &[], None)?;
/// assert_eq!((corners, offsets), (vec![0, 1, 2, 0, 1, 2], vec![0, 3, 6]));
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn corners_of_batch(
    coords: &[Point],
    offsets: &[usize],
    closed: &[bool],
    keep_corners: Option<f64>,
    listed: &[usize],
    listed_offsets: Option<&[usize]>,
) -> Result<(Vec<usize>, Vec<usize>), Error> {
    let curves = offsets.len().saturating_sub(1);
    crate::engine::check::check_offsets(offsets, coords.len())?;
    if closed.len() != 1 && closed.len() != curves {
        let reason = format!("{} closed flags for {curves} curves (give one, or one per curve)", closed.len());
        return Err(Error::BadOffsets { index: 0, reason });
    }
    if let Some(cuts) = listed_offsets {
        if cuts.len() != curves + 1 {
            let reason = format!("{} corner list offsets for {curves} curves (one more than the curves)", cuts.len());
            return Err(Error::BadOffsets { index: 0, reason });
        }
        crate::engine::check::check_offsets(cuts, listed.len())?;
    }
    let mut found = Vec::new();
    let mut cuts = Vec::with_capacity(curves + 1);
    cuts.push(0);
    for i in 0..curves {
        let points = &coords[offsets[i]..offsets[i + 1]];
        let own = listed_offsets.map_or(listed, |c| &listed[c[i]..c[i + 1]]);
        if points.iter().all(|p| p.x.is_finite() && p.y.is_finite()) {
            let is_closed = closed[if closed.len() == 1 { 0 } else { i }];
            let corners = corner_indices(points, is_closed, keep_corners, own)
                .map_err(|error| Error::Curve { index: i, error: Box::new(error) })?;
            found.extend(corners);
        }
        cuts.push(found.len());
    }
    Ok((found, cuts))
}

/// The open pieces between consecutive corners, each from one corner to the next, both included.
/// A closed curve's pieces go round from its first corner back to it; a closed curve without
/// corners is not cut (one piece, the curve itself).
pub fn corner_pieces(points: &[Point], closed: bool, corners: &[usize]) -> Vec<Vec<Point>> {
    if corners.is_empty() {
        return vec![points.to_vec()];
    }
    if closed {
        let n = points.len();
        let ring = |i: usize| points[i % n];
        let mut ends = corners.to_vec();
        ends.push(corners[0] + n);
        return ends.windows(2).map(|w| (w[0]..=w[1]).map(ring).collect()).collect();
    }
    corners.windows(2).map(|w| points[w[0]..=w[1]].to_vec()).collect()
}

/// Whether a piece is one repeated point: passed through, not smoothed.
pub fn is_one_point(piece: &[Point]) -> bool {
    piece.iter().all(|&p| p == piece[0])
}

/// The pieces one after another, each shared corner once; a closed curve does not repeat its first
/// corner at the end.
pub fn join_pieces(smoothed: &[Vec<Point>], closed: bool) -> Vec<Point> {
    let mut out = Vec::new();
    for (k, piece) in smoothed.iter().enumerate() {
        let skip = usize::from(!closed && k > 0);
        let keep = if closed { piece.len().saturating_sub(1) } else { piece.len() };
        out.extend_from_slice(&piece[skip.min(keep)..keep]);
    }
    out
}

/// The exponent `e` of `x = m 2^e` with `m` in [0.5, 1), for a finite `x > 0` (C's `frexp`).
fn exponent(x: f64) -> i32 {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Subnormal: scaled into the normal range first.
        return exponent(x * f64::from_bits(0x4350_0000_0000_0000)) - 54; // 2^54
    }
    biased - 1022
}

/// `2^e` as two factors, each a normal float64, whose product with a number is `ldexp(x, e)` exactly
/// wherever that is normal.
fn power_of_two(e: i32) -> (f64, f64) {
    let half = e / 2;
    let factor = |k: i32| f64::from_bits(((k + 1023) as u64) << 52);
    (factor(half), factor(e - half))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn a_repeated_point_hides_no_corner_and_a_corner_marks_its_run() {
        let square = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
        let turns = turning_degrees(&square, true);
        assert_eq!(turns[0], 90.0);
        assert_eq!(turns[3], 90.0);
        assert_eq!(corner_indices(&square, true, Some(45.0), &[]).unwrap(), [0, 1, 2, 3, 4]);
    }

    #[test]
    fn pieces_go_round_a_closed_curve_and_join_back_to_it() {
        let square = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
        let pieces = corner_pieces(&square, true, &[1, 3]);
        assert_eq!(pieces, [vec![p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)], vec![p(0.0, 1.0), p(0.0, 0.0), p(1.0, 0.0)]]);
        assert_eq!(join_pieces(&pieces, true), [p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0), p(0.0, 0.0)]);
        let open = corner_pieces(&square, false, &[0, 2, 3]);
        assert_eq!(join_pieces(&open, false), square);
    }

    #[test]
    fn huge_and_tiny_coordinates_turn_as_their_shapes_do() {
        for scale in [1e-310, 1e-300, 1.0, 1e300, 1.7e308] {
            let l = [p(0.0, 0.0), p(scale, 0.0), p(scale, scale)];
            assert_eq!(turning_degrees(&l, false)[1], 90.0, "scale {scale}");
        }
        assert_eq!(exponent(1.0), 1);
        assert_eq!(exponent(0.75), 0);
        assert_eq!(exponent(f64::MIN_POSITIVE / 4.0), -1023);
        assert!(corner_indices(&[p(0.0, 0.0)], true, Some(0.0), &[]).is_err());
        assert!(corner_indices(&[p(0.0, 0.0)], true, None, &[3]).is_err());
    }
}
