//! Many curves in one call: one check pass, one budget for the whole output, one output buffer, and
//! the curves shared among threads (or each curve's levels, when there are few curves).

use super::check::{check_offsets, check_points};
use super::levels::{run, Job};
use super::{level_sizes, Options};
use crate::error::Error;
use crate::frame::Frame;
use crate::kernel::buffers::{try_zeroed, Scratch};
use crate::{Point, Scheme, Topology};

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
    let stride = levels.checked_add(1).ok_or(Error::TooManyLevels { levels, max: crate::MAX_LEVELS })?;
    let mut plans = Vec::new();
    plans.try_reserve_exact(curves.saturating_mul(stride)).map_err(|_| Error::Allocation { points: curves })?;
    let mut out_offsets = Vec::with_capacity(curves + 1);
    out_offsets.push(0usize);
    let mut total = Some(0usize);
    for i in 0..curves {
        let points = &coords[offsets[i]..offsets[i + 1]];
        let in_curve = |error| Error::Curve { index: i, error: Box::new(error) };
        check_points(points, topology(i)).map_err(in_curve)?;
        let sizes = level_sizes(scheme, points.len(), levels, topology(i), usize::MAX).map_err(in_curve)?;
        total = total.and_then(|t| t.checked_add(sizes[levels]));
        out_offsets.push(total.unwrap_or(usize::MAX));
        plans.extend_from_slice(&sizes);
    }
    match total {
        Some(total) if total <= options.max_points => {}
        size => return Err(Error::TooManyPoints { size, levels, budget: options.max_points }),
    }
    let mut out = try_zeroed(out_offsets[curves])?;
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
        let sizes = &plans[i * stride..(i + 1) * stride];
        let frame = Frame::around(points);
        let job = Job { points, scheme, sizes, topology: topology(i), frame, parallel, progress: None };
        run(job, slice, Some(scratch)).map_err(|error| Error::Curve { index: i, error: Box::new(error) })
    };
    options.threads.install(|parallel| {
        use rayon::prelude::*;
        if parallel && curves >= 2 * rayon::current_num_threads() {
            slices
                .into_par_iter()
                .enumerate()
                .try_for_each_init(Scratch::reused, |scratch, item| one(scratch, item, false))
        } else {
            let mut scratch = Scratch::reused();
            slices.into_iter().enumerate().try_for_each(|item| one(&mut scratch, item, parallel))
        }
    })?;
    Ok((out, out_offsets))
}
