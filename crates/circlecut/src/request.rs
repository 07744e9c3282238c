//! [`Request`]: everything a smoothing call decides beside the scheme, in one value, and
//! [`smooth_many`], which plans and runs a whole ragged batch of curves in one call.

use crate::accuracy::{choose, Choice, Chosen, Goal};
use crate::collection::OnInvalid;
use crate::engine::check::check_offsets;
use crate::engine::{subdivide_many, Options};
use crate::error::Error;
use crate::kernel::threads::Threads;
use crate::thresholds::{DEFAULT_MAX_POINTS, MAX_LEVELS};
use crate::{Point, Scheme, Topology};

/// How deep every curve of a request is refined.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Depth {
    /// This many levels.
    Levels(usize),
    /// Curve by curve, the fewest levels that reach the goal: a `tolerance` (within it of the
    /// scheme's limit curve, both ways, with the points it needs) and/or a `max_segment` (no edge
    /// longer); see docs/schemes.md, "Levels by accuracy".
    Accuracy(Goal),
}

/// A smoothing request: how deep, whether open curves keep their ends, whether a tolerance drops the
/// points it does not need (`thin`; an arc fitter takes the whole level instead), the point budget
/// of the whole call, the threads it may use and, for a whole collection
/// ([`crate::smooth_collection`]), which corners stay sharp and what becomes of curves that
/// smoothing makes cross.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Request {
    /// How deep every curve is refined.
    pub depth: Depth,
    /// Whether open curves start and end exactly at their first and last points.
    pub keep_ends: bool,
    /// Whether a tolerance drops the points it does not need (false: the whole level, for an arc fitter).
    pub thin: bool,
    /// The most points the call may make, before thinning.
    pub max_points: usize,
    /// How many threads the call may use.
    pub threads: Threads,
    /// Vertices turning by at least this many degrees stay sharp ([`crate::smooth_collection`]).
    pub keep_corners: Option<f64>,
    /// What becomes of curves that smoothing makes cross ([`crate::smooth_collection`]).
    pub on_invalid: OnInvalid,
}

impl Default for Request {
    fn default() -> Self {
        Request {
            depth: Depth::Levels(1),
            keep_ends: true,
            thin: true,
            max_points: DEFAULT_MAX_POINTS,
            threads: Threads::Auto,
            keep_corners: None,
            on_invalid: OnInvalid::Keep,
        }
    }
}

impl Request {
    /// The request with this depth.
    pub fn with_depth(self, depth: Depth) -> Request {
        Request { depth, ..self }
    }

    /// Refused: a tolerance or longest edge that is not a finite number > 0, a goal of neither,
    /// more levels than [`MAX_LEVELS`].
    pub fn check(&self) -> Result<(), Error> {
        match self.depth {
            Depth::Levels(levels) if levels > MAX_LEVELS => Err(Error::TooManyLevels { levels, max: MAX_LEVELS }),
            Depth::Levels(_) => Ok(()),
            Depth::Accuracy(Goal { tolerance: None, max_segment: None }) => Err(Error::BadValue {
                name: "tolerance",
                value: f64::NAN,
                expected: "a tolerance, a max_segment or both",
            }),
            Depth::Accuracy(Goal { tolerance, max_segment }) => {
                for (name, value) in [("tolerance", tolerance), ("max_segment", max_segment)] {
                    if let Some(value) = value.filter(|v| !(v.is_finite() && *v > 0.0)) {
                        return Err(Error::BadValue { name, value, expected: "a finite number > 0" });
                    }
                }
                Ok(())
            }
        }
    }

    fn options(&self) -> Options {
        Options { max_points: self.max_points, threads: self.threads }
    }
}

/// A batch smoothed: the curves one after another (`offsets` as given in), each curve's level and
/// bound on its distance to the limit curve (0 unless a tolerance chose it), and the points the
/// budget counted (the levels' sizes before thinning).
#[derive(Clone, Debug, PartialEq)]
pub struct Smoothed {
    /// The curves, one after another.
    pub coords: Vec<Point>,
    /// Where each curve starts in `coords`, and the end.
    pub offsets: Vec<usize>,
    /// Each curve's level.
    pub levels: Vec<usize>,
    /// Each curve's bound on its distance to the limit curve (0 unless a tolerance chose it).
    pub bounds: Vec<f64>,
    /// The points the budget counted: the levels' sizes before thinning.
    pub counted: usize,
}

/// Smooths a whole ragged batch as `request` says: curve `i` is `coords[offsets[i]..offsets[i + 1]]`,
/// closed when `closed[i]` (or `closed[0]` for all). `ceilings`, one per curve, caps each curve's
/// level (a caller that holds curves back to keep a geometry valid). Curves run in parallel; a bad
/// curve is an [`Error::Curve`] naming the first; the point budget holds for the whole output (with
/// a tolerance: counted before thinning).
///
/// ```
/// use circlecut::{smooth_many, Depth, Goal, Point, Request, Scheme};
/// let coords = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(1.0, 3.0), Point::new(5.0, 5.0), Point::new(9.0, 5.0)];
/// let goal = Goal { tolerance: Some(1e-3), max_segment: None };
/// let request = Request::default().with_depth(Depth::Accuracy(goal));
/// let smoothed = smooth_many(&coords, &[0, 3, 5], &[true, false], &Scheme::by_name("lian4")?, &request, None)?;
/// assert!(smoothed.levels[0] > 3 && smoothed.levels[1] == 0); // a straight line is its own limit
/// assert!(smoothed.bounds[0] <= 0.5e-3);
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn smooth_many(
    coords: &[Point],
    offsets: &[usize],
    closed: &[bool],
    scheme: &Scheme,
    request: &Request,
    ceilings: Option<&[usize]>,
) -> Result<Smoothed, Error> {
    request.check()?;
    let curves = check_offsets(offsets, coords.len())?;
    if closed.len() != curves && closed.len() != 1 {
        let reason = format!("closed has {} entries for {curves} curves (give one, or one per curve)", closed.len());
        return Err(Error::BadOffsets { index: 0, reason });
    }
    if let Some(ceilings) = ceilings.filter(|c| c.len() != curves) {
        let reason = format!("ceilings has {} entries for {curves} curves", ceilings.len());
        return Err(Error::BadOffsets { index: 0, reason });
    }
    let is_closed = |i: usize| closed[if closed.len() == 1 { 0 } else { i }];
    let ceiling = |i: usize| ceilings.map_or(usize::MAX, |c| c[i]);
    match request.depth {
        Depth::Levels(levels) => by_levels(coords, offsets, &is_closed, &ceiling, scheme, request, levels),
        Depth::Accuracy(goal) => by_accuracy(coords, offsets, &is_closed, &ceiling, scheme, request, goal),
    }
}

/// Fixed levels: one batch call per level that the ceilings leave (usually one).
fn by_levels(
    coords: &[Point],
    offsets: &[usize],
    closed: &dyn Fn(usize) -> bool,
    ceiling: &dyn Fn(usize) -> usize,
    scheme: &Scheme,
    request: &Request,
    levels: usize,
) -> Result<Smoothed, Error> {
    let curves = offsets.len() - 1;
    let level_of: Vec<usize> = (0..curves).map(|i| levels.min(ceiling(i))).collect();
    let flags: Vec<bool> = (0..curves).map(closed).collect();
    let options = request.options();
    if level_of.iter().all(|&l| l == levels) {
        let (coords, offsets) = subdivide_many(coords, offsets, &flags, request.keep_ends, scheme, levels, &options)?;
        let counted = coords.len();
        return Ok(Smoothed { coords, offsets, levels: level_of, bounds: vec![0.0; curves], counted });
    }
    let mut distinct = level_of.clone();
    distinct.sort_unstable();
    distinct.dedup();
    let mut parts: Vec<Option<&[Point]>> = vec![None; curves];
    let mut batches = Vec::with_capacity(distinct.len());
    for &level in &distinct {
        let members: Vec<usize> = (0..curves).filter(|&i| level_of[i] == level).collect();
        let mut sub = Vec::new();
        let mut sub_offsets = vec![0];
        for &i in &members {
            sub.extend_from_slice(&coords[offsets[i]..offsets[i + 1]]);
            sub_offsets.push(sub.len());
        }
        let sub_flags: Vec<bool> = members.iter().map(|&i| flags[i]).collect();
        let done = subdivide_many(&sub, &sub_offsets, &sub_flags, request.keep_ends, scheme, level, &options).map_err(
            |error| match error {
                Error::Curve { index, error } => Error::Curve { index: members[index], error },
                other => other,
            },
        )?;
        batches.push((members, done));
    }
    for (members, (out, out_offsets)) in &batches {
        for (k, &i) in members.iter().enumerate() {
            parts[i] = Some(&out[out_offsets[k]..out_offsets[k + 1]]);
        }
    }
    let total: usize = batches.iter().map(|(_, (out, _))| out.len()).sum();
    if total > request.max_points {
        let most = level_of.iter().copied().max().unwrap_or(0);
        return Err(Error::TooManyPoints { size: Some(total), levels: most, budget: request.max_points });
    }
    let (coords, offsets) = concatenate(parts.into_iter().map(|p| p.unwrap_or(&[])), total)?;
    Ok(Smoothed { coords, offsets, levels: level_of, bounds: vec![0.0; curves], counted: total })
}

/// Levels by accuracy: each curve chosen by itself ([`choose`]), the curves shared among threads
/// (or, when there are few, each curve's levels).
fn by_accuracy(
    coords: &[Point],
    offsets: &[usize],
    closed: &(dyn Fn(usize) -> bool + Sync),
    ceiling: &(dyn Fn(usize) -> usize + Sync),
    scheme: &Scheme,
    request: &Request,
    goal: Goal,
) -> Result<Smoothed, Error> {
    let curves = offsets.len() - 1;
    let choice = Choice { scheme, goal, thin: request.thin, options: request.options() };
    let topology =
        |i: usize| if closed(i) { Topology::Closed } else { Topology::Open { keep_ends: request.keep_ends } };
    let one = |i: usize, parallel: bool| -> Result<Chosen, Error> {
        let points = &coords[offsets[i]..offsets[i + 1]];
        choose(points, topology(i), ceiling(i), parallel, &choice)
            .map_err(|error| Error::Curve { index: i, error: Box::new(error) })
    };
    let chosen: Vec<Result<Chosen, Error>> = request.threads.install(|parallel| {
        use rayon::prelude::*;
        if parallel && curves >= 2 * rayon::current_num_threads() {
            // A long curve among short ones still shares its large levels among the threads.
            (0..curves).into_par_iter().map(|i| one(i, parallel)).collect()
        } else {
            (0..curves).map(|i| one(i, parallel)).collect()
        }
    });
    let mut done = Vec::with_capacity(curves);
    for result in chosen {
        done.push(result?);
    }
    let counted = match done.iter().try_fold(0usize, |total, c| total.checked_add(c.size)) {
        Some(size) if size <= request.max_points => size,
        size => {
            let most = done.iter().map(|c| c.level).max().unwrap_or(0);
            return Err(Error::TooManyPoints { size, levels: most, budget: request.max_points });
        }
    };
    let total = done.iter().map(|c| c.points.len()).sum();
    let (coords, offsets) = concatenate(done.iter().map(|c| c.points.as_slice()), total)?;
    let levels = done.iter().map(|c| c.level).collect();
    let bounds = done.iter().map(|c| c.bound).collect();
    Ok(Smoothed { coords, offsets, levels, bounds, counted })
}

/// The parts one after another, and their offsets.
fn concatenate<'p>(parts: impl Iterator<Item = &'p [Point]>, total: usize) -> Result<(Vec<Point>, Vec<usize>), Error> {
    let mut coords = Vec::new();
    coords.try_reserve_exact(total).map_err(|_| Error::Allocation { points: total })?;
    let mut offsets = vec![0];
    for part in parts {
        coords.extend_from_slice(part);
        offsets.push(coords.len());
    }
    Ok((coords, offsets))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdivide;

    fn quad() -> Vec<Point> {
        vec![Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(5.0, 3.0), Point::new(1.0, 4.0)]
    }

    fn accuracy(tolerance: Option<f64>, max_segment: Option<f64>) -> Request {
        Request::default().with_depth(Depth::Accuracy(Goal { tolerance, max_segment }))
    }

    /// Without thinning, the level a tolerance chose is the engine's level of that count, bit for bit;
    /// its bound holds against a far finer level; one level less does not reach the goal.
    #[test]
    fn the_chosen_level_is_the_engines_and_the_fewest() {
        let scheme = Scheme::by_name("lian4").unwrap();
        let points = quad();
        for tolerance in [0.5, 0.05, 0.005, 1e-4] {
            let request = Request { thin: false, ..accuracy(Some(tolerance), None) };
            let got = smooth_many(&points, &[0, 4], &[true], &scheme, &request, None).unwrap();
            let level = got.levels[0];
            assert_eq!(got.coords, subdivide(&points, &scheme, level, Topology::Closed, usize::MAX).unwrap());
            assert!(got.bounds[0] <= tolerance / 2.0);
            let limit = subdivide(&points, &scheme, level + 8, Topology::Closed, usize::MAX).unwrap();
            let far = crate::accuracy::level_distance(&got.coords, &limit, 1 << 8, true, 0).unwrap();
            assert!(far <= tolerance / 2.0, "{tolerance}: {far}");
            let ceiling = smooth_many(&points, &[0, 4], &[true], &scheme, &request, Some(&[level - 1])).unwrap();
            assert_eq!(ceiling.levels[0], level - 1);
            assert!(ceiling.bounds[0] > tolerance / 2.0);
        }
    }

    #[test]
    fn max_segment_refines_until_no_edge_is_longer() {
        let scheme = Scheme::by_name("chaikin").unwrap();
        let got = smooth_many(&quad(), &[0, 4], &[true], &scheme, &accuracy(None, Some(0.3)), None).unwrap();
        let level = got.levels[0];
        assert!(crate::accuracy::longest_edge(&got.coords, true) <= 0.3);
        let before = subdivide(&quad(), &scheme, level - 1, Topology::Closed, usize::MAX).unwrap();
        assert!(crate::accuracy::longest_edge(&before, true) > 0.3);
    }

    #[test]
    fn bad_requests_and_bad_curves_are_named() {
        let scheme = Scheme::by_name("lian4").unwrap();
        let points = quad();
        let refuse = |request: &Request| smooth_many(&points, &[0, 4], &[true], &scheme, request, None).unwrap_err();
        assert!(matches!(refuse(&accuracy(Some(0.0), None)), Error::BadValue { name: "tolerance", .. }));
        assert!(matches!(refuse(&accuracy(None, Some(f64::NAN))), Error::BadValue { name: "max_segment", .. }));
        assert!(matches!(refuse(&accuracy(None, None)), Error::BadValue { .. }));
        let error = refuse(&accuracy(Some(1e-300), None));
        assert!(error.to_string().starts_with("curve 0: tolerance 1e-300 is finer than float64 can show"), "{error}");
        let error = refuse(&Request { max_points: 1000, ..accuracy(Some(1e-12), None) });
        assert_eq!(
            error.to_string(),
            "curve 0: tolerance is not reached within the point budget: level 8 would have 1024 points, over the budget of 1000"
        );
        let two = [points.clone(), vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)]].concat();
        let error = smooth_many(&two, &[0, 4, 6], &[true], &scheme, &accuracy(Some(0.1), None), None).unwrap_err();
        assert!(matches!(error, Error::Curve { index: 1, .. }), "{error:?}");
    }

    /// Ceilings hold curves below the levels asked for; the rest run at them.
    #[test]
    fn ceilings_cap_fixed_levels_curve_by_curve() {
        let scheme = Scheme::by_name("chaikin").unwrap();
        let points = [quad(), quad()].concat();
        let request = Request::default().with_depth(Depth::Levels(3));
        let got = smooth_many(&points, &[0, 4, 8], &[true], &scheme, &request, Some(&[1, 9])).unwrap();
        assert_eq!(got.levels, vec![1, 3]);
        assert_eq!(got.offsets, vec![0, 8, 8 + 32]);
        assert_eq!(&got.coords[8..], subdivide(&quad(), &scheme, 3, Topology::Closed, usize::MAX).unwrap());
    }
}
