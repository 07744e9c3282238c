//! The level engine: check the input once, size every level before any work, then refine between
//! two buffers allocated once, the last level straight into the returned vector; a large closed
//! curve runs all its levels fused, a block of the output at a time, and holds no level whole.
//!
//! - [`check`]: point counts, finite coordinates and batch offsets, once at the boundary;
//! - [`sizing`]: every level's size and the point budget, in checked arithmetic;
//! - [`buffers`]: fallible, zeroed allocations and the two level buffers;
//! - [`levels`]: the loop over the levels of one curve;
//! - [`stepper`]: one level at a time, for levels chosen by accuracy;
//! - [`batch`]: many curves in one call.

pub(crate) mod batch;
pub(crate) mod check;
pub(crate) mod levels;
mod pairs;
pub(crate) mod sizing;
pub(crate) mod stepper;

pub use batch::subdivide_many;
pub use check::check_points;
pub(crate) use sizing::level_len;
pub use sizing::level_sizes;

use crate::kernel::buffers::{self, try_zeroed};
use check::survey;
pub(crate) use levels::next_stubs;
pub use levels::Progress;
use levels::{run, Job};

use crate::error::Error;
use crate::kernel::threads::Threads;
use crate::thresholds::DEFAULT_MAX_POINTS;
use crate::{fill_padding, Padding, Phantom, Point, Scheme, Topology};

/// Applies `levels` levels of `scheme` to `points`.
///
/// Refused before any work: non-finite coordinates, too few points for the topology, more than
/// [`crate::MAX_LEVELS`] levels, or an output over `max_points` points.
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
    /// The most points the call may make (its output, and any level before it).
    pub max_points: usize,
    /// How many threads the call may use.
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
    let frame = survey(points, topology)?;
    let sizes = level_sizes(scheme, points.len(), levels, topology, options.max_points)?;
    if levels == 0 {
        let mut copy = buffers::try_with_capacity(points.len())?;
        copy.extend_from_slice(points);
        return Ok(copy);
    }
    let mut out = try_zeroed(sizes[levels])?;
    options.threads.install(|parallel| {
        run(Job { points, scheme, sizes: &sizes, topology, frame, parallel, progress: None }, &mut out, None)
    })?;
    Ok(out)
}

/// [`subdivide_with`] into the caller's buffer, which must hold exactly the result
/// (`level_sizes(..)[levels]` points): for callers that own their memory, such as an array library.
pub fn subdivide_into(
    points: &[Point],
    scheme: &Scheme,
    levels: usize,
    topology: Topology,
    options: &Options,
    out: &mut [Point],
) -> Result<(), Error> {
    subdivide_reporting(points, scheme, levels, topology, options, out, &|_, _| true)
}

/// [`subdivide_into`], telling `progress` after each level ([`Progress`]): a caller's progress bar
/// moves during one long curve, and the caller may stop it between levels.
pub fn subdivide_reporting(
    points: &[Point],
    scheme: &Scheme,
    levels: usize,
    topology: Topology,
    options: &Options,
    out: &mut [Point],
    progress: Progress,
) -> Result<(), Error> {
    let frame = survey(points, topology)?;
    let sizes = level_sizes(scheme, points.len(), levels, topology, options.max_points)?;
    if out.len() != sizes[levels] {
        return Err(Error::BufferLength { expected: sizes[levels], got: out.len() });
    }
    if levels == 0 {
        out.copy_from_slice(points);
        return Ok(());
    }
    options.threads.install(|parallel| {
        let job = Job { points, scheme, sizes: &sizes, topology, frame, parallel, progress: Some(progress) };
        run(job, out, None)
    })
}

/// The polygon with `pad` neighbours added around it: wrapped when closed, phantoms when open.
/// For rules written outside the core (the Python layer's user-defined nonlinear rules).
pub fn padded(points: &[Point], topology: Topology, pad: Padding, phantom: Phantom) -> Result<Vec<Point>, Error> {
    check_points(points, topology)?;
    let mut ext = try_zeroed(pad.total().saturating_add(points.len()))?;
    ext[pad.before..pad.before + points.len()].copy_from_slice(points);
    fill_padding(&mut ext, points.len(), pad, topology, phantom);
    Ok(ext)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Frame;
    use crate::kernel::buffers::zeroed;
    use crate::kernel::store::should_stream;
    use crate::rules::{Level, Stubs};

    /// Several levels of a long curve, whose first level reads the points directly, are the levels
    /// one at a time, bit for bit, for every linear rule and topology.
    #[test]
    fn levels_of_long_curves_compose() {
        let n = 5000;
        let curve: Vec<Point> = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * 5.0;
                Point::new(t.cos() * (1.0 + t), t.sin() * (1.0 + 0.5 * (9.0 * t).sin()))
            })
            .collect();
        for name in ["chaikin", "dlg4", "quintic", "quartic3"] {
            let scheme = Scheme::by_name(name).unwrap();
            for topology in [Topology::Closed, Topology::Open { keep_ends: true }, Topology::Open { keep_ends: false }]
            {
                let mut stepwise = curve.clone();
                for levels in 1..=3 {
                    stepwise = subdivide(&stepwise, &scheme, 1, topology, usize::MAX).unwrap();
                    let at_once = subdivide(&curve, &scheme, levels, topology, usize::MAX).unwrap();
                    assert!(at_once == stepwise, "{name} {topology:?} {levels}");
                }
            }
        }
    }

    /// Levels large enough to stream store exactly what cached stores store, with and without threads.
    #[test]
    fn streamed_levels_equal_cached_ones() {
        let n = 600_000; // one level makes 1.2M points, 19 MB: over the streaming threshold
        let ring: Vec<Point> = (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                Point::new(t.cos() * (1.0 + 0.1 * (7.0 * t).sin()), t.sin())
            })
            .collect();
        for name in ["chaikin", "quintic", "lian4", "ratbez"] {
            let scheme = Scheme::by_name(name).unwrap();
            let ext = padded(&ring, Topology::Closed, scheme.padding(), scheme.phantom()).unwrap();
            let mut results = Vec::new();
            for (stream, parallel) in [(false, false), (true, false), (true, true)] {
                let mut out = zeroed(2 * n);
                assert!(!stream || should_stream(&out));
                let level = Level {
                    ext: &ext,
                    n,
                    topology: Topology::Closed,
                    frame: Frame::IDENTITY,
                    parallel,
                    stubs: Stubs::NONE,
                    stream,
                };
                scheme.refine(&level, &mut out);
                results.push(out);
            }
            assert!(results[1] == results[0] && results[2] == results[0], "{name}");
        }
    }

    #[test]
    fn progress_is_told_every_level_and_may_stop_the_call() {
        let ring: Vec<Point> = (0..50).map(|i| Point::new((i as f64 * 0.3).cos(), (i as f64 * 0.3).sin())).collect();
        for name in ["chaikin", "lian4"] {
            let scheme = Scheme::by_name(name).unwrap();
            let mut out = vec![Point::ZERO; 50 << 4];
            let seen = std::sync::Mutex::new(Vec::new());
            let options = Options::default();
            let record = |done, total| {
                seen.lock().unwrap().push((done, total));
                true
            };
            subdivide_reporting(&ring, &scheme, 4, Topology::Closed, &options, &mut out, &record).unwrap();
            assert_eq!(*seen.lock().unwrap(), vec![(1, 4), (2, 4), (3, 4), (4, 4)], "{name}");
            assert_eq!(out, subdivide(&ring, &scheme, 4, Topology::Closed, usize::MAX).unwrap(), "{name}");
            let stop = |done, _| done < 2;
            let err = subdivide_reporting(&ring, &scheme, 4, Topology::Closed, &options, &mut out, &stop).unwrap_err();
            assert_eq!(err, Error::Interrupted { levels: 2 });
        }
    }

    #[test]
    fn an_output_that_cannot_be_allocated_is_an_error() {
        let big = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(0.0, 1.0)];
        let scheme = Scheme::by_name("chaikin").unwrap();
        // 3·2⁵⁸ points pass a budget of usize::MAX but are more bytes than the address space.
        let err = subdivide(&big, &scheme, 58, Topology::Closed, usize::MAX).unwrap_err();
        assert_eq!(err, Error::Allocation { points: 3 << 58 });
    }
}
