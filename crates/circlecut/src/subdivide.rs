//! The level loop: check the input once, size every level before any work, then refine between two
//! buffers reserved once, the last level straight into the returned vector.

use crate::error::Error;
use crate::tolerance::MAX_LEVELS;
use crate::{fill_padding, Padding, Phantom, Point, Scheme, Topology};

/// Applies `levels` levels of `scheme` to `points`.
///
/// Refused before any work: non-finite coordinates, too few points for the topology, more than
/// [`MAX_LEVELS`] levels, or an output over `max_points` points.
///
/// ```
/// use circlecut::{subdivide, Point, Scheme, Topology, DEFAULT_MAX_POINTS};
/// let triangle = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(1.0, 3.0)];
/// let curve = subdivide(&triangle, &Scheme::by_name("lian4")?, 3, Topology::Closed, DEFAULT_MAX_POINTS)?;
/// assert_eq!(curve.len(), 3 * 8);
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn subdivide(
    points: &[Point],
    scheme: &Scheme,
    levels: usize,
    topology: Topology,
    max_points: usize,
) -> Result<Vec<Point>, Error> {
    check_points(points, topology)?;
    let sizes = level_sizes(scheme, points.len(), levels, topology, max_points)?;
    if levels == 0 {
        return Ok(points.to_vec());
    }
    match exact_rescale(points) {
        None => Ok(refine_levels(points, scheme, &sizes, topology)),
        Some((factor, back)) => {
            // Every rule is homogeneous in the coordinates and a power of two scales exactly, so this is
            // the same curve, computed where no product of lengths overflows or underflows.
            let scaled: Vec<Point> = points.iter().map(|&p| p * factor).collect();
            let mut out = refine_levels(&scaled, scheme, &sizes, topology);
            out.iter_mut().for_each(|p| *p = *p * back);
            match out.iter().position(|p| !p.is_finite()) {
                Some(index) => Err(Error::OutOfRange { index }),
                None => Ok(out),
            }
        }
    }
}

/// The power of two that brings the largest coordinate near 1, and its inverse, when that coordinate
/// is beyond `2^±RANGE_EXPONENT`. The exponent stays within ±1000 so that neither factor overflows.
fn exact_rescale(points: &[Point]) -> Option<(f64, f64)> {
    let largest = points.iter().fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    if largest == 0.0 || (largest < RANGE_EXPONENT.exp2() && largest > (-RANGE_EXPONENT).exp2()) {
        return None;
    }
    let exponent = (-largest.log2().round()).clamp(-1000.0, 1000.0);
    Some((exponent.exp2(), (-exponent).exp2()))
}

/// Beyond this exponent the rules' fourth powers of lengths could leave the float64 range.
const RANGE_EXPONENT: f64 = 100.0;

fn refine_levels(points: &[Point], scheme: &Scheme, sizes: &[usize], topology: Topology) -> Vec<Point> {
    let levels = sizes.len() - 1;
    let (pad, phantom) = (scheme.padding(), scheme.phantom());
    let largest_input = sizes[..levels].iter().copied().max().unwrap_or(0);
    let mut ext = Vec::with_capacity(pad.total() + largest_input);
    ext.resize(pad.total() + points.len(), Point::ZERO);
    ext[pad.before..pad.before + points.len()].copy_from_slice(points);
    fill_padding(&mut ext, points.len(), pad, topology, phantom);
    let mut spare = Vec::with_capacity(if levels > 1 { pad.total() + largest_input } else { 0 });
    for level in 0..levels {
        let (n, m) = (sizes[level], sizes[level + 1]);
        if level + 1 == levels {
            let mut out = vec![Point::ZERO; m];
            scheme.refine(&ext, n, topology, &mut out);
            return out;
        }
        spare.clear();
        spare.resize(pad.total() + m, Point::ZERO);
        scheme.refine(&ext, n, topology, &mut spare[pad.before..pad.before + m]);
        fill_padding(&mut spare, m, pad, topology, phantom);
        std::mem::swap(&mut ext, &mut spare);
    }
    unreachable!("the loop returns at its last level")
}

/// The point counts of levels `0 ..= levels`, refused when one is over the budget.
pub fn level_sizes(
    scheme: &Scheme,
    n: usize,
    levels: usize,
    topology: Topology,
    max_points: usize,
) -> Result<Vec<usize>, Error> {
    if levels > MAX_LEVELS {
        return Err(Error::TooManyLevels { levels, max: MAX_LEVELS });
    }
    let mut sizes = Vec::with_capacity(levels + 1);
    sizes.push(n);
    for _ in 0..levels {
        let last = sizes[sizes.len() - 1];
        sizes.push(scheme.level_len(last, topology).unwrap_or(usize::MAX));
    }
    let size = sizes[levels];
    if size > max_points {
        let size = (size != usize::MAX).then_some(size);
        return Err(Error::TooManyPoints { size, levels, budget: max_points });
    }
    Ok(sizes)
}

/// Enough points for the topology, every coordinate finite.
pub fn check_points(points: &[Point], topology: Topology) -> Result<(), Error> {
    let needed = topology.min_points();
    if points.len() < needed {
        return Err(Error::TooFewPoints { needed, got: points.len(), closed: topology.is_closed() });
    }
    match points.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(Error::NonFinite { index, x: points[index].x, y: points[index].y }),
        None => Ok(()),
    }
}

/// The polygon with `pad` neighbours added around it: wrapped when closed, phantoms when open.
/// For rules written outside the core (the Python layer's user-defined nonlinear rules).
pub fn padded(points: &[Point], topology: Topology, pad: Padding, phantom: Phantom) -> Result<Vec<Point>, Error> {
    check_points(points, topology)?;
    let mut ext = vec![Point::ZERO; pad.total() + points.len()];
    ext[pad.before..pad.before + points.len()].copy_from_slice(points);
    fill_padding(&mut ext, points.len(), pad, topology, phantom);
    Ok(ext)
}
