//! [`smooth_collection`]: a whole collection of curves smoothed as one [`Request`] says, in one
//! call. The plan, step by step:
//!
//! 1. Curves with kept corners ([`Request::keep_corners`], [`Collection::corners`]) are cut at them
//!    into open pieces that keep their ends; the curves or their pieces are the *jobs*.
//! 2. With fixed levels, the point budget is checked for the whole call before any work.
//! 3. The jobs are made by a [`Runner`] (the scheme itself, or a caller's: a rule written in another
//!    language, a cluster), a batch per kind of end and chunk of about [`Runner::chunk_points`]
//!    input points, with `progress` told between chunks (and, for a lone curve at fixed levels,
//!    after each level). Each job's result depends only on the job, so any split gives the same
//!    results, bit for bit.
//! 4. With levels by accuracy, the budget is checked on the levels chosen.
//! 5. As [`OnInvalid`] says, jobs that now cross themselves or one another (within their group)
//!    where their input did not are refined a level less at a time, down to their input if need be,
//!    or the call fails naming the first.
//! 6. The pieces are joined again.

use std::borrow::Cow;
use std::collections::{BTreeSet, HashMap, HashSet};

use crate::corners::{corner_pieces, corners_of_batch, is_one_point, join_pieces};
use crate::crossings::{crossings, crossings_of_changed};
use crate::engine::check::check_offsets;
use crate::engine::{level_sizes, subdivide_reporting};
use crate::error::Error;
use crate::kernel::buffers::try_zeroed;
use crate::request::{smooth_many, Depth, Request, Smoothed};
use crate::thresholds::MAX_LEVELS;
use crate::{Point, Scheme, Topology};

/// Input points per batch a [`Runner`] is given, so that progress can be told (and the call stopped)
/// between batches.
pub const CHUNK_POINTS: usize = 1 << 16;

/// What a collection does with curves that smoothing makes cross themselves or one another where
/// their input did not.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OnInvalid {
    /// Nothing: they are returned as made.
    #[default]
    Keep,
    /// They are refined a level less at a time until none crosses, down to their input if need be.
    Reduce,
    /// The call fails, naming the first ([`Error::Crosses`]).
    Raise,
}

/// A collection of curves: curve `i` is `coords[offsets[i]..offsets[i + 1]]`, closed when
/// `closed[i]` (or `closed[0]` for all).
#[derive(Clone, Copy, Debug, Default)]
pub struct Collection<'a> {
    /// The curves' points, one curve after another.
    pub coords: &'a [Point],
    /// Where each curve starts in `coords`, and the end.
    pub offsets: &'a [usize],
    /// One flag, or one per curve.
    pub closed: &'a [bool],
    /// Which curves may not cross one another: curves of one group (one per curve). `None`: each
    /// curve only itself.
    pub groups: Option<&'a [u64]>,
    /// Corners kept by index: one list for every curve, or with [`Collection::corner_offsets`] a
    /// list per curve. `None`: none listed.
    pub corners: Option<&'a [usize]>,
    /// Where each curve's list starts in `corners`, and the end.
    pub corner_offsets: Option<&'a [usize]>,
}

/// A collection smoothed: the curves one after another, and what the call did beyond them.
#[derive(Clone, Debug, PartialEq)]
pub struct Smoothing {
    /// The curves, one after another.
    pub coords: Vec<Point>,
    /// Where each curve starts in `coords`, and the end.
    pub offsets: Vec<usize>,
    /// Each curve's level (the deepest of its pieces).
    pub levels: Vec<usize>,
    /// Each curve's bound on its distance to the limit curve (the largest of its pieces'; 0 unless a
    /// tolerance chose it).
    pub bounds: Vec<f64>,
    /// How many jobs (curves and pieces) were smoothed.
    pub jobs: usize,
    /// The curve of each job held back below its level to keep the geometry valid, in job order.
    pub held_back: Vec<usize>,
}

/// What makes the levels of a batch of jobs: the core's own [`Scheme`], or a caller's (a rule
/// written in another language, a cluster that shares the jobs among its workers).
pub trait Runner {
    /// Every curve of the batch as `request` says, each at most at its ceiling, as
    /// [`smooth_many`] makes them; an [`Error::Curve`] names a curve by its place in the batch.
    fn smooth_many(
        &self,
        coords: &[Point],
        offsets: &[usize],
        closed: &[bool],
        request: &Request,
        ceilings: &[usize],
    ) -> Result<Smoothed, Error>;

    /// One curve at `levels` levels, telling `progress` after each level; by default the batch of
    /// one curve, telling nothing.
    fn subdivide_reporting(
        &self,
        points: &[Point],
        levels: usize,
        closed: bool,
        request: &Request,
        progress: crate::Progress,
    ) -> Result<Vec<Point>, Error> {
        let _ = progress;
        let done = self.smooth_many(points, &[0, points.len()], &[closed], request, &[levels])?;
        Ok(done.coords)
    }

    /// Input points per batch (a cluster that shares them out takes them all at once).
    fn chunk_points(&self) -> usize {
        CHUNK_POINTS
    }
}

impl Runner for Scheme {
    fn smooth_many(
        &self,
        coords: &[Point],
        offsets: &[usize],
        closed: &[bool],
        request: &Request,
        ceilings: &[usize],
    ) -> Result<Smoothed, Error> {
        smooth_many(coords, offsets, closed, self, request, Some(ceilings))
    }

    fn subdivide_reporting(
        &self,
        points: &[Point],
        levels: usize,
        closed: bool,
        request: &Request,
        progress: crate::Progress,
    ) -> Result<Vec<Point>, Error> {
        let topology = topology(closed, request.keep_ends);
        let options = crate::Options { max_points: request.max_points, threads: request.threads };
        let size = level_sizes(self, points.len(), levels, topology, request.max_points)?[levels];
        // Zeroed by the system, not written twice: a large curve's fresh pages cost as much as a level.
        let mut out = try_zeroed(size)?;
        subdivide_reporting(points, self, levels, topology, &options, &mut out, progress)?;
        Ok(out)
    }
}

/// Told `(jobs done, jobs)` as the work goes (`done` may be fractional within one long curve);
/// returning false stops the call ([`Error::Interrupted`]).
pub type CollectionProgress<'a> = &'a (dyn Fn(f64, usize) -> bool + Sync);

/// The jobs of a call: the curves or their pieces, one after another, with their ends, closure,
/// the curve each comes from and its group.
struct Jobs<'a> {
    /// The caller's own points when every curve is its own job; the pieces' otherwise.
    coords: Cow<'a, [Point]>,
    offsets: Cow<'a, [usize]>,
    closed: Vec<bool>,
    keep_ends: Vec<bool>,
    owner: Vec<usize>,
    group: Vec<u64>,
}

impl Jobs<'_> {
    fn points(&self, j: usize) -> &[Point] {
        &self.coords[self.offsets[j]..self.offsets[j + 1]]
    }

    fn len(&self) -> usize {
        self.closed.len()
    }

    fn push(&mut self, points: &[Point], closed: bool, keep_ends: bool, owner: usize, group: u64) {
        self.coords.to_mut().extend_from_slice(points);
        let end = self.coords.len();
        self.offsets.to_mut().push(end);
        self.closed.push(closed);
        self.keep_ends.push(keep_ends);
        self.owner.push(owner);
        self.group.push(group);
    }
}

/// How a curve is made again from its jobs: one job, or pieces joined.
enum Plan {
    Whole(usize),
    Pieces(Vec<Part>),
}

/// One piece of a cut curve: a job's result, or a piece of one repeated point passed through.
enum Part {
    Job(usize),
    Still(Vec<Point>),
}

/// Every job's result, level and bound, as the runner gave them, and those made again since.
struct Made {
    runs: Vec<Smoothed>,
    place: Vec<(usize, usize)>,
    again: HashMap<usize, Vec<Point>>,
    levels: Vec<usize>,
    bounds: Vec<f64>,
    counted: usize,
}

impl Made {
    fn new(jobs: usize) -> Made {
        Made {
            runs: Vec::new(),
            place: vec![(usize::MAX, 0); jobs],
            again: HashMap::new(),
            levels: vec![0; jobs],
            bounds: vec![0.0; jobs],
            counted: 0,
        }
    }

    /// The jobs of `chunk` as `done` made them.
    fn keep(&mut self, chunk: &[usize], done: Smoothed) {
        self.counted = self.counted.saturating_add(done.counted);
        let run = self.runs.len();
        for (k, &j) in chunk.iter().enumerate() {
            self.place[j] = (run, k);
            self.levels[j] = done.levels[k];
            self.bounds[j] = done.bounds[k];
            self.again.remove(&j);
        }
        self.runs.push(done);
    }

    fn get(&self, j: usize) -> &[Point] {
        if let Some(points) = self.again.get(&j) {
            return points;
        }
        let (run, k) = self.place[j];
        match self.runs.get(run) {
            Some(done) => &done.coords[done.offsets[k]..done.offsets[k + 1]],
            None => &[],
        }
    }

    /// Every job's result as one ragged batch.
    fn ragged(&self) -> (Vec<Point>, Vec<usize>) {
        let count = self.place.len();
        let mut coords = Vec::with_capacity(self.runs.iter().map(|d| d.coords.len()).sum());
        let mut offsets = Vec::with_capacity(count + 1);
        offsets.push(0);
        for j in 0..count {
            coords.extend_from_slice(self.get(j));
            offsets.push(coords.len());
        }
        (coords, offsets)
    }

    /// The whole result without a copy when one run made every job in order and none was made again.
    fn into_ragged(mut self) -> (Vec<Point>, Vec<usize>) {
        let whole =
            self.again.is_empty() && self.runs.len() == 1 && self.place.iter().enumerate().all(|(j, &p)| p == (0, j));
        if whole {
            if let Some(done) = self.runs.pop() {
                return (done.coords, done.offsets);
            }
        }
        self.ragged()
    }
}

fn topology(closed: bool, keep_ends: bool) -> Topology {
    if closed {
        Topology::Closed
    } else {
        Topology::Open { keep_ends }
    }
}

/// Smooths a whole collection as `request` says, in the steps of the module's doc: its levels made
/// by `runner` (usually `scheme` itself), the point budget and the sizes read from `scheme`.
/// An error about a curve is an [`Error::Curve`] naming it by its place in the collection.
///
/// ```
/// use circlecut::{smooth_collection, Collection, OnInvalid, Point, Request, Scheme, Depth};
/// // An L whose corner stays sharp: it is cut there into two straight pieces, which stay straight.
/// let l = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0)];
/// let request = Request { keep_corners: Some(60.0), on_invalid: OnInvalid::Reduce, ..Request::default() }
///     .with_depth(Depth::Levels(2));
/// let scheme = Scheme::by_name("chaikin")?;
/// let collection = Collection { coords: &l, offsets: &[0, 3], closed: &[false], ..Collection::default() };
/// let done = smooth_collection(&collection, &scheme, &scheme, &request, &|_, _| true)?;
/// assert_eq!(done.jobs, 2);
/// assert!(done.coords.contains(&Point::new(2.0, 0.0)));
/// assert!(done.coords.iter().all(|p| p.y == 0.0 || p.x == 2.0));
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn smooth_collection(
    collection: &Collection<'_>,
    scheme: &Scheme,
    runner: &dyn Runner,
    request: &Request,
    progress: CollectionProgress<'_>,
) -> Result<Smoothing, Error> {
    request.check()?;
    let curves = check_offsets(collection.offsets, collection.coords.len())?;
    if collection.closed.len() != curves && collection.closed.len() != 1 {
        let reason =
            format!("closed has {} entries for {curves} curves (give one, or one per curve)", collection.closed.len());
        return Err(Error::BadOffsets { index: 0, reason });
    }
    if let Some(groups) = collection.groups.filter(|g| g.len() != curves) {
        let reason = format!("groups has {} entries for {curves} curves", groups.len());
        return Err(Error::BadOffsets { index: 0, reason });
    }
    let (jobs, plans) = plan(collection, curves, request)?;
    if let Depth::Levels(levels) = request.depth {
        check_budget(&jobs, scheme, levels, request.max_points)?;
    }
    let mut made = Made::new(jobs.len());
    let every: Vec<usize> = (0..jobs.len()).collect();
    let ceilings = vec![MAX_LEVELS; jobs.len()];
    make(&jobs, &every, &ceilings, runner, request, progress, &mut made)?;
    if made.counted > request.max_points {
        let most = made.levels.iter().copied().max().unwrap_or(0);
        return Err(Error::TooManyPoints { size: Some(made.counted), levels: most, budget: request.max_points });
    }
    let held = match request.on_invalid {
        OnInvalid::Keep => Vec::new(),
        policy => keep_valid(&jobs, runner, request, policy, &mut made)?,
    };
    let mut levels = vec![0; curves];
    let mut bounds = vec![0.0f64; curves];
    for j in 0..jobs.len() {
        let i = jobs.owner[j];
        levels[i] = levels[i].max(made.levels[j]);
        bounds[i] = bounds[i].max(made.bounds[j]);
    }
    let held_back = held.iter().map(|&j| jobs.owner[j]).collect();
    let count = jobs.len();
    let (coords, offsets) = match plans {
        None => made.into_ragged(),
        Some(plans) => {
            let mut coords = Vec::new();
            let mut offsets = Vec::with_capacity(curves + 1);
            offsets.push(0);
            for (i, plan) in plans.iter().enumerate() {
                match plan {
                    Plan::Whole(j) => coords.extend_from_slice(made.get(*j)),
                    Plan::Pieces(parts) => {
                        let pieces: Vec<Vec<Point>> = parts
                            .iter()
                            .map(|part| match part {
                                Part::Job(j) => made.get(*j).to_vec(),
                                Part::Still(points) => points.clone(),
                            })
                            .collect();
                        coords.extend(join_pieces(&pieces, closed_at(collection.closed, i)));
                    }
                }
                offsets.push(coords.len());
            }
            (coords, offsets)
        }
    };
    Ok(Smoothing { coords, offsets, levels, bounds, jobs: count, held_back })
}

fn closed_at(closed: &[bool], i: usize) -> bool {
    closed[if closed.len() == 1 { 0 } else { i }]
}

/// The jobs, and per curve its plan (`None`: every curve is its own job, in order).
fn plan<'a>(
    collection: &Collection<'a>,
    curves: usize,
    request: &Request,
) -> Result<(Jobs<'a>, Option<Vec<Plan>>), Error> {
    let Collection { coords, offsets, closed, groups, corners, corner_offsets } = *collection;
    let group = |i: usize| groups.map_or(i as u64, |g| g[i]);
    let mut jobs = Jobs {
        coords: Cow::Owned(Vec::new()),
        offsets: Cow::Owned(vec![0]),
        closed: Vec::with_capacity(curves),
        keep_ends: Vec::with_capacity(curves),
        owner: Vec::with_capacity(curves),
        group: Vec::with_capacity(curves),
    };
    if request.keep_corners.is_none() && corners.is_none() {
        jobs.coords = Cow::Borrowed(coords);
        jobs.offsets = Cow::Borrowed(offsets);
        for i in 0..curves {
            jobs.closed.push(closed_at(closed, i));
            jobs.keep_ends.push(request.keep_ends);
            jobs.owner.push(i);
            jobs.group.push(group(i));
        }
        return Ok((jobs, None));
    }
    let wanted = |i: usize| {
        request.keep_corners.is_some()
            || (corners.is_some() && corner_offsets.is_none_or(|cuts| cuts.get(i + 1) > cuts.get(i)))
    };
    if !request.keep_ends {
        if let Some(i) = (0..curves).find(|&i| wanted(i) && !closed_at(closed, i)) {
            return Err(Error::Curve { index: i, error: Box::new(Error::CornersNeedEnds) });
        }
    }
    let (found, cuts) =
        corners_of_batch(coords, offsets, closed, request.keep_corners, corners.unwrap_or(&[]), corner_offsets)?;
    let mut plans = Vec::with_capacity(curves);
    for i in 0..curves {
        let points = &coords[offsets[i]..offsets[i + 1]];
        let is_closed = closed_at(closed, i);
        let own = &found[cuts[i]..cuts[i + 1]];
        if !(wanted(i) && !own.is_empty() && points.len() >= 2) {
            plans.push(Plan::Whole(jobs.len()));
            jobs.push(points, is_closed, request.keep_ends, i, group(i));
            continue;
        }
        let mut parts = Vec::new();
        for piece in corner_pieces(points, is_closed, own) {
            if is_one_point(&piece) {
                parts.push(Part::Still(piece));
            } else {
                parts.push(Part::Job(jobs.len()));
                jobs.push(&piece, false, true, i, group(i));
            }
        }
        plans.push(Plan::Pieces(parts));
    }
    Ok((jobs, Some(plans)))
}

/// The whole call's output at `levels` levels within the budget, before any work. A job the runner
/// refuses for its own reason (too few points, say) counts as empty here: its batch names it.
fn check_budget(jobs: &Jobs<'_>, scheme: &Scheme, levels: usize, budget: usize) -> Result<(), Error> {
    let mut sizes: HashMap<(usize, bool, bool), Option<usize>> = HashMap::new();
    let mut total = Some(0usize);
    for j in 0..jobs.len() {
        let key = (jobs.offsets[j + 1] - jobs.offsets[j], jobs.closed[j], jobs.keep_ends[j]);
        let size = *sizes.entry(key).or_insert_with(|| {
            match level_sizes(scheme, key.0, levels, topology(key.1, key.2), usize::MAX) {
                Ok(sizes) => Some(sizes[levels]),
                Err(Error::TooManyPoints { .. }) => None,
                Err(_) => Some(0),
            }
        });
        total = total.zip(size).and_then(|(t, s)| t.checked_add(s));
    }
    match total {
        Some(total) if total <= budget => Ok(()),
        size => Err(Error::TooManyPoints { size, levels, budget }),
    }
}

/// The jobs `which` (in order), each at most at its ceiling: a batch per kind of end and chunk,
/// told to `progress` after each.
fn make(
    jobs: &Jobs<'_>,
    which: &[usize],
    ceilings: &[usize],
    runner: &dyn Runner,
    request: &Request,
    progress: CollectionProgress<'_>,
    made: &mut Made,
) -> Result<(), Error> {
    let total = which.len();
    let mut done = 0usize;
    let chunk_points = runner.chunk_points().max(1);
    for ends in [false, true] {
        let members: Vec<usize> = which.iter().copied().filter(|&j| jobs.keep_ends[j] == ends).collect();
        let asked = Request { keep_ends: ends, ..*request };
        let mut start = 0;
        while start < members.len() {
            let mut stop = start;
            let mut points = 0usize;
            while stop < members.len() && (stop == start || points < chunk_points) {
                points += jobs.offsets[members[stop] + 1] - jobs.offsets[members[stop]];
                stop += 1;
            }
            let chunk = &members[start..stop];
            let in_job = |error: Error| match error {
                Error::Curve { index, error } => {
                    Error::Curve { index: jobs.owner[chunk.get(index).copied().unwrap_or(chunk[0])], error }
                }
                other => other,
            };
            match (chunk, request.depth) {
                ([j], Depth::Levels(levels)) => {
                    let j = *j;
                    let level = levels.min(ceilings[j]);
                    let tell =
                        |level_done: usize, of: usize| progress(done as f64 + level_done as f64 / of as f64, total);
                    let points = runner
                        .subdivide_reporting(jobs.points(j), level, jobs.closed[j], &asked, &tell)
                        .map_err(|error| Error::Curve { index: jobs.owner[j], error: Box::new(error) })?;
                    let size = points.len();
                    let one = Smoothed {
                        coords: points,
                        offsets: vec![0, size],
                        levels: vec![level],
                        bounds: vec![0.0],
                        counted: size,
                    };
                    made.keep(chunk, one);
                }
                _ => {
                    let (coords, offsets, closed, caps) = gathered(jobs, chunk, ceilings);
                    let result = runner.smooth_many(&coords, &offsets, &closed, &asked, &caps).map_err(in_job)?;
                    if result.offsets.len() != chunk.len() + 1 || result.levels.len() != chunk.len() {
                        let reason = format!("the runner gave {} curves for {}", result.levels.len(), chunk.len());
                        return Err(Error::BadOffsets { index: 0, reason });
                    }
                    made.keep(chunk, result);
                }
            }
            done += chunk.len();
            start = stop;
            if !progress(done as f64, total) {
                return Err(Error::Interrupted { levels: 0 });
            }
        }
    }
    Ok(())
}

/// The jobs of `chunk` as one batch (a slice of the jobs' points when they follow one another), with
/// their ceilings.
fn gathered<'j>(
    jobs: &'j Jobs<'_>,
    chunk: &[usize],
    ceilings: &[usize],
) -> (Cow<'j, [Point]>, Vec<usize>, Vec<bool>, Vec<usize>) {
    let first = chunk[0];
    let consecutive = chunk.windows(2).all(|w| w[1] == w[0] + 1);
    let (coords, offsets) = if consecutive {
        let base = jobs.offsets[first];
        let end = jobs.offsets[first + chunk.len()];
        let offsets = jobs.offsets[first..=first + chunk.len()].iter().map(|o| o - base).collect();
        (Cow::Borrowed(&jobs.coords[base..end]), offsets)
    } else {
        let mut coords = Vec::new();
        let mut offsets = vec![0];
        for &j in chunk {
            coords.extend_from_slice(jobs.points(j));
            offsets.push(coords.len());
        }
        (Cow::Owned(coords), offsets)
    };
    let closed = chunk.iter().map(|&j| jobs.closed[j]).collect();
    let caps = chunk.iter().map(|&j| ceilings[j]).collect();
    (coords, offsets, closed, caps)
}

/// Jobs that cross where their input did not are made a level less at a time until none does, down
/// to their input; returns the jobs held back, in order. With [`OnInvalid::Raise`], the first such
/// crossing is an error.
fn keep_valid(
    jobs: &Jobs<'_>,
    runner: &dyn Runner,
    request: &Request,
    policy: OnInvalid,
    made: &mut Made,
) -> Result<Vec<usize>, Error> {
    if jobs.len() == 0 {
        return Ok(Vec::new());
    }
    let mut ceilings = vec![MAX_LEVELS; jobs.len()];
    let mut held = BTreeSet::new();
    // The contacts the input already had are allowed. They are looked up only for the jobs found in
    // a contact, which on valid data smoothed well are none: one check of the output, not two.
    let mut allowed: HashSet<(usize, usize)> = HashSet::new();
    let mut looked_up = vec![false; jobs.len()];
    let mut new_contacts = |pairs: Vec<(usize, usize)>| -> Result<BTreeSet<(usize, usize)>, Error> {
        let mut unknown = vec![false; jobs.len()];
        let mut any = false;
        for &(i, j) in &pairs {
            for k in [i, j] {
                if !looked_up[k] {
                    unknown[k] = true;
                    looked_up[k] = true;
                    any = true;
                }
            }
        }
        if any {
            allowed.extend(crossings_of_changed(&jobs.coords, &jobs.offsets, &jobs.closed, &jobs.group, &unknown)?);
        }
        Ok(pairs.into_iter().filter(|pair| !allowed.contains(pair)).collect())
    };
    let (coords, offsets) = made.ragged();
    let mut pairs = new_contacts(crossings(&coords, &offsets, &jobs.closed, &jobs.group)?)?;
    loop {
        let offending: Vec<usize> = pairs
            .iter()
            .flat_map(|&(i, j)| [i, j])
            .filter(|&j| made.levels[j] > 0)
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        if offending.is_empty() {
            return Ok(held.into_iter().collect());
        }
        if policy == OnInvalid::Raise {
            let &(i, j) = pairs.iter().next().unwrap_or_else(|| unreachable!("a pair offends"));
            let other = (i != j).then(|| jobs.owner[j]);
            return Err(Error::Curve { index: jobs.owner[i], error: Box::new(Error::Crosses { other }) });
        }
        for &j in &offending {
            ceilings[j] = made.levels[j] - 1;
            held.insert(j);
        }
        make(jobs, &offending, &ceilings, runner, request, &|_, _| true, made)?;
        for &j in &offending {
            if made.levels[j] == 0 {
                made.again.insert(j, jobs.points(j).to_vec());
            }
        }
        let mut changed = vec![false; jobs.len()];
        for &j in &offending {
            changed[j] = true;
        }
        pairs.retain(|&(i, j)| !changed[i] && !changed[j]);
        let (coords, offsets) = made.ragged();
        let fresh = crossings_of_changed(&coords, &offsets, &jobs.closed, &jobs.group, &changed)?;
        pairs.extend(new_contacts(fresh)?);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    fn levels(n: usize) -> Request {
        Request::default().with_depth(Depth::Levels(n))
    }

    /// Without corners or a policy, the collection is [`smooth_many`]'s batch, bit for bit.
    #[test]
    fn a_plain_collection_is_the_batch() {
        let scheme = Scheme::by_name("lian4").unwrap();
        let coords = [p(0.0, 0.0), p(4.0, 0.0), p(5.0, 3.0), p(1.0, 4.0), p(0.0, 0.0), p(3.0, 1.0), p(6.0, 0.0)];
        let collection =
            Collection { coords: &coords, offsets: &[0, 4, 7], closed: &[true, false], ..Default::default() };
        let done = smooth_collection(&collection, &scheme, &scheme, &levels(3), &|_, _| true).unwrap();
        let batch = smooth_many(&coords, &[0, 4, 7], &[true, false], &scheme, &levels(3), None).unwrap();
        assert_eq!((done.coords, done.offsets, done.jobs), (batch.coords, batch.offsets, 2));
    }

    /// A square's corners kept: each side is a piece that stays straight, every corner stays.
    #[test]
    fn kept_corners_stay_and_straight_pieces_stay_straight() {
        let scheme = Scheme::by_name("lian4").unwrap();
        let square = [p(0.0, 0.0), p(2.0, 0.0), p(2.0, 2.0), p(0.0, 2.0)];
        let request = Request { keep_corners: Some(45.0), ..levels(3) };
        let collection = Collection { coords: &square, offsets: &[0, 4], closed: &[true], ..Default::default() };
        let done = smooth_collection(&collection, &scheme, &scheme, &request, &|_, _| true).unwrap();
        assert_eq!(done.jobs, 4);
        for corner in square {
            assert!(done.coords.contains(&corner));
        }
        assert!(done.coords.iter().all(|q| q.x == 0.0 || q.x == 2.0 || q.y == 0.0 || q.y == 2.0));
        let listed = Collection { corners: Some(&[0, 2]), ..collection };
        let done = smooth_collection(&listed, &scheme, &scheme, &levels(3), &|_, _| true).unwrap();
        assert_eq!(done.jobs, 2);
        let bad = Collection { corners: Some(&[4]), ..collection };
        let error = smooth_collection(&bad, &scheme, &scheme, &levels(3), &|_, _| true).unwrap_err();
        assert!(matches!(error, Error::Curve { index: 0, ref error } if matches!(**error, Error::BadCorner { .. })));
        let open = Collection { closed: &[false], ..collection };
        let no_ends = Request { keep_ends: false, ..request };
        let error = smooth_collection(&open, &scheme, &scheme, &no_ends, &|_, _| true).unwrap_err();
        assert_eq!(error.innermost(), &Error::CornersNeedEnds);
    }

    /// Two open curves that do not touch, close enough that 3 levels of an overshooting scheme make
    /// them cross: `Reduce` holds one back until they do not, `Raise` names them, `Keep` lets them.
    #[test]
    fn curves_smoothing_makes_cross_are_held_back_or_named() {
        let scheme = Scheme::by_name("dlg4").unwrap();
        let coords =
            [p(0.0, 0.0), p(2.0, 0.0), p(4.0, 0.0), p(4.0, 0.0), p(3.0, 0.02), p(2.0, 0.45), p(1.0, 0.33), p(0.0, 0.0)];
        let groups = [0, 0];
        let collection = Collection {
            coords: &coords,
            offsets: &[0, 3, 8],
            closed: &[false],
            groups: Some(&groups),
            ..Default::default()
        };
        let run = |policy| {
            let request = Request { on_invalid: policy, ..levels(3) };
            smooth_collection(&collection, &scheme, &scheme, &request, &|_, _| true)
        };
        let kept = run(OnInvalid::Keep).unwrap();
        let crossing = |done: &Smoothing| crossings(&done.coords, &done.offsets, &[false, false], &groups).unwrap();
        assert!(!crossing(&kept).is_empty());
        let reduced = run(OnInvalid::Reduce).unwrap();
        assert!(crossing(&reduced).is_empty());
        assert!(!reduced.held_back.is_empty() && reduced.levels.iter().any(|&l| l < 3));
        let error = run(OnInvalid::Raise).unwrap_err();
        assert_eq!(error.innermost(), &Error::Crosses { other: Some(1) });
        assert_eq!(error.curve(), Some(0));
    }

    /// Jobs made again replace what their batch gave them; the whole comes out in job order.
    #[test]
    fn jobs_made_again_replace_their_batch_and_come_out_in_order() {
        let batch = |points: &[Point], offsets: Vec<usize>| Smoothed {
            coords: points.to_vec(),
            levels: vec![1; offsets.len() - 1],
            bounds: vec![0.0; offsets.len() - 1],
            offsets,
            counted: points.len(),
        };
        let mut made = Made::new(4);
        made.keep(&[0, 1], batch(&[p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)], vec![0, 2, 3]));
        made.keep(&[2, 3], batch(&[p(3.0, 0.0), p(4.0, 0.0)], vec![0, 1, 2]));
        made.again.insert(1, vec![p(9.0, 9.0); 3]);
        let (coords, offsets) = made.ragged();
        assert_eq!(offsets, [0, 2, 5, 6, 7]);
        assert_eq!(coords[2..5], [p(9.0, 9.0); 3]);
        made.keep(&[1], batch(&[p(5.0, 5.0)], vec![0, 1])); // a later batch wins over a job made again
        assert_eq!(made.get(1), [p(5.0, 5.0)]);
        assert_eq!(made.counted, 6);
        let mut whole = Made::new(2);
        whole.keep(&[0, 1], batch(&[p(0.0, 0.0), p(1.0, 0.0)], vec![0, 1, 2]));
        assert_eq!(whole.into_ragged().1, [0, 1, 2]);
    }

    /// Progress is told after every chunk and every level of a lone curve; false stops the call.
    #[test]
    fn progress_is_told_and_can_stop_the_call() {
        let scheme = Scheme::by_name("chaikin").unwrap();
        let square = [p(0.0, 0.0), p(2.0, 0.0), p(2.0, 2.0), p(0.0, 2.0)];
        let collection = Collection { coords: &square, offsets: &[0, 4], closed: &[true], ..Default::default() };
        let seen = std::sync::Mutex::new(Vec::new());
        let tell = |done: f64, _: usize| {
            seen.lock().unwrap().push(done);
            true
        };
        smooth_collection(&collection, &scheme, &scheme, &levels(4), &tell).unwrap();
        assert_eq!(seen.into_inner().unwrap(), [0.25, 0.5, 0.75, 1.0, 1.0]);
        let error = smooth_collection(&collection, &scheme, &scheme, &levels(4), &|_, _| false).unwrap_err();
        assert!(matches!(error.innermost(), Error::Interrupted { .. }), "{error:?}");
    }

    /// With fixed levels the budget holds for the whole call before any work.
    #[test]
    fn the_budget_is_checked_before_any_work() {
        let scheme = Scheme::by_name("chaikin").unwrap();
        let square = [p(0.0, 0.0), p(2.0, 0.0), p(2.0, 2.0), p(0.0, 2.0)];
        let coords = [square, square].concat();
        let collection = Collection { coords: &coords, offsets: &[0, 4, 8], closed: &[true], ..Default::default() };
        let request = Request { max_points: 100, ..levels(4) };
        let error = smooth_collection(&collection, &scheme, &scheme, &request, &|_, _| panic!("no work")).unwrap_err();
        assert_eq!(error, Error::TooManyPoints { size: Some(128), levels: 4, budget: 100 });
    }
}
