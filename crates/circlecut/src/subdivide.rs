//! The level loop: check the input once, size every level before any work, then refine between two
//! buffers allocated once, the last level straight into the returned vector.

use crate::error::Error;
use crate::frame::Frame;
use crate::parallel::Threads;
use crate::point::zeroed;
use crate::tolerance::{DEFAULT_MAX_POINTS, MAX_LEVELS};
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
    subdivide_with(points, scheme, levels, topology, &Options { max_points, ..Options::default() })
}

/// How a call may run: its point budget and its threads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    pub max_points: usize,
    pub threads: Threads,
}

impl Default for Options {
    fn default() -> Self {
        Options { max_points: DEFAULT_MAX_POINTS, threads: Threads::Auto }
    }
}

/// [`subdivide`] with [`Options`].
pub fn subdivide_with(
    points: &[Point],
    scheme: &Scheme,
    levels: usize,
    topology: Topology,
    options: &Options,
) -> Result<Vec<Point>, Error> {
    check_points(points, topology)?;
    let sizes = level_sizes(scheme, points.len(), levels, topology, options.max_points)?;
    if levels == 0 {
        return Ok(points.to_vec());
    }
    let frame = Frame::around(points);
    let mut out = zeroed(sizes[levels]);
    options.threads.install(|parallel| refine_levels(points, scheme, &sizes, topology, frame, &mut out, parallel));
    finish(points, topology, frame, &mut out)?;
    Ok(out)
}

/// The kept ends exactly as given, and a check that mapping back stayed in range.
fn finish(points: &[Point], topology: Topology, frame: Frame, out: &mut [Point]) -> Result<(), Error> {
    if topology.keep_ends() {
        // Mapping back to the frame rounds: the kept ends are the input's own points.
        let last = out.len() - 1;
        out[0] = points[0];
        out[last] = points[points.len() - 1];
    }
    if frame.rescales() {
        if let Some(index) = out.iter().position(|p| !p.is_finite()) {
            return Err(Error::OutOfRange { index });
        }
    }
    Ok(())
}

/// Every level in the local frame between two buffers allocated once, the last one mapped back as
/// it is stored into `out`.
fn refine_levels(
    points: &[Point],
    scheme: &Scheme,
    sizes: &[usize],
    topology: Topology,
    frame: Frame,
    out: &mut [Point],
    parallel: bool,
) {
    let levels = sizes.len() - 1;
    let (pad, phantom) = (scheme.padding(), scheme.phantom());
    let largest_input = sizes[..levels].iter().copied().max().unwrap_or(0);
    let mut ext = zeroed(pad.total() + largest_input);
    for (slot, &p) in ext[pad.before..].iter_mut().zip(points) {
        *slot = frame.to_local(p);
    }
    fill_padding(&mut ext[..pad.total() + points.len()], points.len(), pad, topology, phantom);
    let mut spare = if levels > 1 { zeroed(pad.total() + largest_input) } else { Vec::new() };
    let last = levels - 1;
    for level in 0..last {
        let (n, m) = (sizes[level], sizes[level + 1]);
        let output = &mut spare[..pad.total() + m];
        scheme.refine(&ext[..pad.total() + n], n, topology, &mut output[pad.before..pad.before + m], Frame::IDENTITY, parallel);
        fill_padding(output, m, pad, topology, phantom);
        std::mem::swap(&mut ext, &mut spare);
    }
    drop(spare); // the level before last is not read by the last: free it before `out` fills
    scheme.refine(&ext[..pad.total() + sizes[last]], sizes[last], topology, out, frame, parallel);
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
    let mut ext = zeroed(pad.total() + points.len());
    ext[pad.before..pad.before + points.len()].copy_from_slice(points);
    fill_padding(&mut ext, points.len(), pad, topology, phantom);
    Ok(ext)
}
