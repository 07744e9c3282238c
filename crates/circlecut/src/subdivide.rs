//! The level loop: check the input once, size every level before any work, then refine between two
//! buffers allocated once, the last level straight into the returned vector.

use crate::error::Error;
use crate::frame::Frame;
use crate::local::{next_stubs, Level};
use crate::store::should_stream;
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
    let frame = survey(points, topology)?;
    let sizes = level_sizes(scheme, points.len(), levels, topology, options.max_points)?;
    if levels == 0 {
        return Ok(points.to_vec());
    }
    let mut out = zeroed(sizes[levels]);
    options.threads.install(|parallel| subdivide_one(points, scheme, &sizes, topology, frame, &mut out, parallel, None))?;
    Ok(out)
}

/// The point count checked and the frame of a single curve, in one pass over it ([`check_points`]'s
/// errors).
fn survey(points: &[Point], topology: Topology) -> Result<Frame, Error> {
    let needed = topology.min_points();
    if points.len() < needed {
        return Err(Error::TooFewPoints { needed, got: points.len(), closed: topology.is_closed() });
    }
    Frame::surveyed(points).ok_or_else(|| check_points(points, topology).unwrap_err())
}

/// One checked curve into its output slice (`sizes` from [`level_sizes`], at least one level), in
/// `frame` (its [`Frame::around`]).
#[allow(clippy::too_many_arguments)]
fn subdivide_one(
    points: &[Point],
    scheme: &Scheme,
    sizes: &[usize],
    topology: Topology,
    frame: Frame,
    out: &mut [Point],
    parallel: bool,
    scratch: Option<&mut Scratch>,
) -> Result<(), Error> {
    // Linear rules take no decisions: they need a frame only to keep coordinates near the ends of the
    // float64 range inside it.
    let frame = if scheme.is_linear() && frame.is_moderate() { Frame::IDENTITY } else { frame };
    match scratch {
        Some(scratch) => refine_levels(points, scheme, sizes, topology, frame, out, parallel, scratch),
        None => {
            // Levels that the buffers hold: all but the last, less the caller's own points when a
            // linear rule reads them directly (see refine_levels).
            let levels = sizes.len() - 1;
            let direct = reads_points_directly(scheme, frame, points.len());
            let held = if direct { &sizes[1..levels] } else { &sizes[..levels] };
            // A lone framed copy of the input is built as it is copied, not zeroed first.
            let mut fresh = match held.iter().copied().max() {
                Some(largest) if direct || held.len() > 1 => Scratch::fresh(scheme.padding().total() + largest, held.len()),
                _ => Scratch::default(),
            };
            refine_levels(points, scheme, sizes, topology, frame, out, parallel, &mut fresh);
        }
    }
    finish(points, topology, frame, out)
}

/// Many curves in one call. Curve `i` is `coords[offsets[i]..offsets[i + 1]]`, closed when
/// `closed[i]` (or `closed[0]` for all, when `closed` has one entry); open curves keep their ends when
/// `keep_ends`. Returns the curves one after another and their offsets. A bad curve is an
/// [`Error::Curve`] naming it; the point budget applies to the whole output.
///
/// ```
/// use circlecut::{subdivide_many, Options, Point, Scheme};
/// let coords = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(1.0, 2.0), Point::new(5.0, 5.0), Point::new(6.0, 5.0)];
/// let (out, offsets) = subdivide_many(&coords, &[0, 3, 5], &[true, false], true, &Scheme::by_name("chaikin")?, 2, &Options::default())?;
/// assert_eq!(offsets, vec![0, 12, 20]);
/// assert_eq!(out.len(), 20);
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn subdivide_many(
    coords: &[Point],
    offsets: &[usize],
    closed: &[bool],
    keep_ends: bool,
    scheme: &Scheme,
    levels: usize,
    options: &Options,
) -> Result<(Vec<Point>, Vec<usize>), Error> {
    let curves = check_offsets(offsets, coords.len())?;
    if closed.len() != curves && closed.len() != 1 {
        return Err(Error::BadOffsets {
            index: 0,
            reason: format!("closed has {} entries for {curves} curves (give one, or one per curve)", closed.len()),
        });
    }
    let topology = |i: usize| {
        if closed[if closed.len() == 1 { 0 } else { i }] {
            Topology::Closed
        } else {
            Topology::Open { keep_ends }
        }
    };
    let mut plans = Vec::with_capacity(curves * (levels + 1));
    let mut out_offsets = Vec::with_capacity(curves + 1);
    out_offsets.push(0usize);
    for i in 0..curves {
        let points = &coords[offsets[i]..offsets[i + 1]];
        let in_curve = |error| Error::Curve { index: i, error: Box::new(error) };
        check_points(points, topology(i)).map_err(in_curve)?;
        let sizes = level_sizes(scheme, points.len(), levels, topology(i), usize::MAX).map_err(in_curve)?;
        out_offsets.push(out_offsets[i].saturating_add(sizes[levels]));
        plans.extend_from_slice(&sizes);
    }
    let total = out_offsets[curves];
    if total > options.max_points {
        let size = (total != usize::MAX).then_some(total);
        return Err(Error::TooManyPoints { size, levels, budget: options.max_points });
    }
    let mut out = zeroed(out_offsets[curves]);
    let mut slices = Vec::with_capacity(curves);
    let mut rest = out.as_mut_slice();
    for i in 0..curves {
        let (head, tail) = rest.split_at_mut(out_offsets[i + 1] - out_offsets[i]);
        slices.push(head);
        rest = tail;
    }
    let one = |scratch: &mut Scratch, (i, slice): (usize, &mut [Point]), parallel: bool| -> Result<(), Error> {
        let points = &coords[offsets[i]..offsets[i + 1]];
        if levels == 0 {
            slice.copy_from_slice(points);
            return Ok(());
        }
        let sizes = &plans[i * (levels + 1)..(i + 1) * (levels + 1)];
        subdivide_one(points, scheme, sizes, topology(i), Frame::around(points), slice, parallel, Some(scratch))
            .map_err(|error| Error::Curve { index: i, error: Box::new(error) })
    };
    options.threads.install(|parallel| {
        use rayon::prelude::*;
        if parallel && curves >= 2 * rayon::current_num_threads() {
            slices.into_par_iter().enumerate().try_for_each_init(Scratch::reused, |scratch, item| one(scratch, item, false))
        } else {
            let mut scratch = Scratch::reused();
            slices.into_iter().enumerate().try_for_each(|item| one(&mut scratch, item, parallel))
        }
    })?;
    Ok((out, out_offsets))
}

/// The number of curves `offsets` describes: it starts at 0, never decreases, ends at `len`.
fn check_offsets(offsets: &[usize], len: usize) -> Result<usize, Error> {
    let bad = |index, reason: String| Err(Error::BadOffsets { index, reason });
    match offsets {
        [] => bad(0, "offsets must hold at least one entry (0)".into()),
        [first, ..] if *first != 0 => bad(0, format!("the first offset must be 0, got {first}")),
        [.., last] if *last != len => bad(offsets.len() - 1, format!("the last offset must be {len} (the number of points), got {last}")),
        _ => match offsets.windows(2).position(|w| w[1] < w[0]) {
            Some(i) => bad(i + 1, format!("offsets must not decrease, got {} after {}", offsets[i + 1], offsets[i])),
            None => Ok(offsets.len() - 1),
        },
    }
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
    let frame = survey(points, topology)?;
    let sizes = level_sizes(scheme, points.len(), levels, topology, options.max_points)?;
    if out.len() != sizes[levels] {
        return Err(Error::BufferLength { expected: sizes[levels], got: out.len() });
    }
    if levels == 0 {
        out.copy_from_slice(points);
        return Ok(());
    }
    options.threads.install(|parallel| subdivide_one(points, scheme, &sizes, topology, frame, out, parallel, None))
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

/// The two level buffers. A single curve allocates them fresh (zeroed, huge pages) and frees the
/// spare one before its last level; a batch keeps one pair per thread for all of its curves.
#[derive(Default)]
struct Scratch {
    ext: Vec<Point>,
    spare: Vec<Point>,
    reuse: bool,
}

impl Scratch {
    fn fresh(len: usize, levels: usize) -> Scratch {
        Scratch { ext: zeroed(len), spare: if levels > 1 { zeroed(len) } else { Vec::new() }, reuse: false }
    }

    fn reused() -> Scratch {
        Scratch { reuse: true, ..Scratch::default() }
    }

    fn ensure(&mut self, len: usize) {
        for buffer in [&mut self.ext, &mut self.spare] {
            if buffer.len() < len {
                buffer.resize(len, Point::ZERO);
            }
        }
    }
}

/// Every level in the local frame between the two scratch buffers, the last one mapped back as it
/// is stored into `out`. A linear rule's first level reads `points` where they are instead of a
/// framed copy of them.
#[allow(clippy::too_many_arguments)]
fn refine_levels(
    points: &[Point],
    scheme: &Scheme,
    sizes: &[usize],
    topology: Topology,
    frame: Frame,
    out: &mut [Point],
    parallel: bool,
    scratch: &mut Scratch,
) {
    let levels = sizes.len() - 1;
    let (pad, phantom) = (scheme.padding(), scheme.phantom());
    let largest_input = sizes[..levels].iter().copied().max().unwrap_or(0);
    if scratch.reuse {
        scratch.ensure(pad.total() + largest_input);
    }
    let last = levels - 1;
    // Streamed when large: the caller's new array is read by nobody here (not for a batch's small curves:
    // see store.rs).
    let stream_out = !scratch.reuse && should_stream(out);
    let mut first = 0;
    match scheme.linear_rule() {
        // A linear rule's first level reads the caller's points as they are: no frame, no copy.
        Some(rule) if reads_points_directly(scheme, frame, points.len()) => {
            if levels == 1 {
                return rule.refine_points(points, topology, phantom, parallel, stream_out, out);
            }
            let m = sizes[1];
            rule.refine_points(points, topology, phantom, parallel, false, &mut scratch.ext[pad.before..pad.before + m]);
            fill_padding(&mut scratch.ext[..pad.total() + m], m, pad, topology, phantom);
            first = 1;
        }
        _ => {
            let len = pad.total() + points.len();
            if scratch.ext.len() < len {
                let zeros = |count| std::iter::repeat_n(Point::ZERO, count);
                let framed = points.iter().map(|&p| frame.to_local(p));
                scratch.ext = zeros(pad.before).chain(framed).chain(zeros(pad.after)).collect();
            } else {
                for (slot, &p) in scratch.ext[pad.before..].iter_mut().zip(points) {
                    *slot = frame.to_local(p);
                }
            }
            fill_padding(&mut scratch.ext[..len], points.len(), pad, topology, phantom);
        }
    }
    // The straight runs at kept ends that the rules cut on (none in the caller's own points).
    let cuts_ends = topology.keep_ends() && scheme.vertex_slots() == 0 && !scheme.is_linear();
    let mut stubs = 0;
    for level in first..last {
        let (n, m) = (sizes[level], sizes[level + 1]);
        let output = &mut scratch.spare[..pad.total() + m];
        let input = &scratch.ext[..pad.total() + n];
        // Kept in the cache: the next level reads it at once.
        let level = Level { ext: input, n, topology, frame: Frame::IDENTITY, parallel, stubs, stream: false };
        scheme.refine(&level, &mut output[pad.before..pad.before + m]);
        fill_padding(output, m, pad, topology, phantom);
        std::mem::swap(&mut scratch.ext, &mut scratch.spare);
        stubs = if cuts_ends { next_stubs(stubs) } else { 0 };
    }
    if !scratch.reuse {
        scratch.spare = Vec::new(); // the level before last is not read by the last: free it before `out` fills
    }
    let n = sizes[last];
    scheme.refine(&Level { ext: &scratch.ext[..pad.total() + n], n, topology, frame, parallel, stubs, stream: stream_out }, out);
}

/// Whether the first level reads the caller's points where they are: a linear rule, in their own
/// frame, on a curve long enough for the copy to matter (a batch's small curves copy into buffers
/// they reuse).
fn reads_points_directly(scheme: &Scheme, frame: Frame, n: usize) -> bool {
    const DIRECT_MIN_POINTS: usize = 4096;
    scheme.is_linear() && frame == Frame::IDENTITY && n >= DIRECT_MIN_POINTS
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

#[cfg(test)]
mod streaming_tests {
    use super::*;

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
            for topology in [Topology::Closed, Topology::Open { keep_ends: true }, Topology::Open { keep_ends: false }] {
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
                let level = Level { ext: &ext, n, topology: Topology::Closed, frame: Frame::IDENTITY, parallel, stubs: 0, stream };
                scheme.refine(&level, &mut out);
                results.push(out);
            }
            assert!(results[1] == results[0] && results[2] == results[0], "{name}");
        }
    }
}
