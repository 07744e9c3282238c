//! [`level_distance`]: how far a level lies from the next, for levels chosen by accuracy.

use crate::error::Error;
use crate::Point;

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
    let edges_a = if closed { n } else { n - 1 };
    let edges_b = if closed { m } else { m - 1 };
    let seg_a = |k: usize| (coarse[k], coarse[(k + 1) % n]);
    let seg_b = |k: usize| (fine[k], fine[(k + 1) % m]);
    let wrap = |k: isize, edges: usize| -> usize {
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
            .map(|shift| {
                let (a, b) = seg_a(wrap(source + shift, edges_a));
                segment_distance(p, a, b)
            })
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(best);
    }
    let reach = arity as isize + 1;
    for (j, &p) in coarse.iter().enumerate() {
        let centre = (j * arity + offset) as isize;
        let best = (-reach..=reach)
            .map(|shift| {
                let (a, b) = seg_b(wrap(centre + shift, edges_b));
                segment_distance(p, a, b)
            })
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(best);
    }
    // Points near the largest float64 can be farther apart than it.
    if !worst.is_finite() {
        return Err(Error::OutOfRange { index: 0 });
    }
    Ok(worst)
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
