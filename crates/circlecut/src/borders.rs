//! [`borders`]: the shared-border graph of a collection of rings and lines (a map), so that a border
//! two polygons share is smoothed once and both get the same points (docs/topology.md §1).
//!
//! Vertices are one when their coordinates are exactly equal (`-0.0` and `0.0` alike), found by
//! sorting them, in `O(n log n)` whatever the coordinates. A *junction* is a vertex where curves
//! stop running together: an end of a line, or a vertex whose two neighbours are not the same pair on every curve through it (three or
//! more neighbours, or a spike). *Borders* are the pieces of the curves between junctions; a ring
//! with no junction on it is one closed border (a *loop*), shared whole by every ring that runs round
//! the same vertices (an island and the lake around it).

use std::borrow::Cow;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::error::Error;
use crate::Point;

/// The graph: every border's vertices (ragged), and each curve as the borders it runs along.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Borders {
    /// The vertices of every border, one after the other; a loop does not repeat its first vertex.
    pub coords: Vec<Point>,
    /// Border `k` is `coords[offsets[k]..offsets[k + 1]]`.
    pub offsets: Vec<usize>,
    /// Whether border `k` is a loop (smoothed round); the others keep their two end junctions.
    pub closed: Vec<bool>,
    /// Curve `i` runs along `uses[use_offsets[i]..use_offsets[i + 1]]`: a border and whether forward.
    pub uses: Vec<(usize, bool)>,
    /// Where each curve's uses start, and one past the last curve's.
    pub use_offsets: Vec<usize>,
    /// Whether curve `i` is in the graph; a curve outside it (too few distinct points, or running
    /// over its own border twice) has no uses and is smoothed alone.
    pub in_graph: Vec<bool>,
    /// Whether any vertex is run through more than once (by two curves, or twice by one): whether
    /// the curves have anything to keep shared.
    pub touches: bool,
}

/// The shared-border graph of the curves `coords[offsets[i]..offsets[i + 1]]`, closed where
/// `closed[i]` (a closed curve does not repeat its first point). Repeated consecutive vertices count
/// once. When any vertex is shared, the linework is first noded: a point where two curves meet
/// inside a segment (or one meets itself) becomes a vertex of both. Each border runs in a canonical direction, which
/// depends on its points only (see [`borders_knowing`]); a loop no other curve runs round starts at
/// its curve's own first point, so a ring that shares nothing smooths exactly as it would alone.
///
/// ```
/// use circlecut::{borders, Point};
/// // Two unit squares side by side share the edge from (1, 0) to (1, 1).
/// let p = |x: f64, y: f64| Point::new(x, y);
/// let coords = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0), p(1.0, 0.0), p(2.0, 0.0), p(2.0, 1.0), p(1.0, 1.0)];
/// let graph = borders(&coords, &[0, 4, 8], &[true, true])?;
/// assert_eq!(graph.closed, [false, false, false]); // the shared edge, and each square's other three
/// assert_eq!(graph.uses[graph.use_offsets[1]..graph.use_offsets[2]].len(), 2);
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn borders(coords: &[Point], offsets: &[usize], closed: &[bool]) -> Result<Borders, Error> {
    borders_knowing(coords, offsets, closed, &Known::default())
}

/// What the rest of a map cut into parts says of the vertices one part holds: which of them are
/// junctions there, and which are run along by more than one curve in all (though once here), both
/// made by [`merge_summaries`] from every part's [`vertex_summary`]; and, from the caller's exchange
/// between parts, the other parts' segments near this one and whether the map is noded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Known {
    /// Vertices that are junctions in the whole map.
    pub junctions: Vec<Point>,
    /// Vertices that more than one curve of the whole map runs through.
    pub shared: Vec<Point>,
    /// The other parts' segments that may meet this part's (their boxes share a cell of a grid
    /// with this part's), so that the part is noded where the whole map would be.
    pub nearby: Vec<[Point; 2]>,
    /// Whether the whole map has a vertex in common between two curves or parts, and so is noded
    /// ([`shares_a_vertex`] of every part); `None`: as this part alone says.
    pub noded: Option<bool>,
}

/// Whether a part of a map has a vertex twice, or one that is an end of another part's `nearby`
/// segment: the whole map is noded when any part says so.
pub fn shares_a_vertex(coords: &[Point], nearby: &[[Point; 2]]) -> bool {
    let (_, keys) = vertex_ids(coords);
    keys.len() < coords.len()
        || nearby.iter().flatten().any(|p| keys.binary_search(&((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())).is_ok())
}

/// The graph of one part of a map, as [`borders`] makes it for the whole map, given what the other
/// parts say (`known`). Every border is in a canonical direction, from the end whose vertex (then
/// the next) comes first in the order of coordinate bits; a loop that more than one curve runs
/// round starts at its first vertex in that order. So a border that two parts hold has the same
/// points, in the same order, in both, and smooths to the same points bit for bit. Vertices in
/// `known` that the part does not hold are ignored.
///
/// ```
/// use circlecut::{borders, borders_knowing, merge_summaries, vertex_summary, Point};
/// let p = |x: f64, y: f64| Point::new(x, y);
/// // Two unit squares side by side, each in a part of its own.
/// let left = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
/// let right = [p(1.0, 0.0), p(2.0, 0.0), p(2.0, 1.0), p(1.0, 1.0)];
/// let told = circlecut::Known::default();
/// let summaries = [vertex_summary(&left, &[0, 4], &[true], &told)?, vertex_summary(&right, &[0, 4], &[true], &told)?];
/// let known = merge_summaries(&summaries);
/// assert_eq!(known[0].junctions, [p(1.0, 0.0), p(1.0, 1.0)]);
/// let alone = borders_knowing(&left, &[0, 4], &[true], &known[0])?;
/// let whole = borders(&[left, right].concat(), &[0, 4, 8], &[true, true])?;
/// let shared = |g: &circlecut::Borders| (0..g.closed.len()).map(|k| g.coords[g.offsets[k]..g.offsets[k + 1]].to_vec()).find(|b| b.len() == 2);
/// assert_eq!(shared(&alone), shared(&whole)); // the shared edge, the same way round
/// # Ok::<(), circlecut::Error>(())
/// ```
pub fn borders_knowing(coords: &[Point], offsets: &[usize], closed: &[bool], known: &Known) -> Result<Borders, Error> {
    let walked = walked(coords, offsets, closed, known)?;
    let mut junction = junctions(&walked.walks, closed, walked.keys.len());
    let visits = visits(&walked.walks, walked.keys.len());
    let mut shared: Vec<bool> = visits.iter().map(|&v| v > 1).collect();
    for (points, flags) in [(&known.junctions, &mut junction), (&known.shared, &mut shared)] {
        for point in points {
            if let Some(id) = walked.id_of(*point) {
                flags[id] = true;
            }
        }
    }
    let mut builder = Builder {
        coords: &walked.coords,
        graph: Borders { offsets: vec![0], use_offsets: vec![0], ..Borders::default() },
        ..Builder::default()
    };
    for (curve, walk) in walked.walks.iter().enumerate() {
        let before = builder.graph.uses.len();
        let fits = !walk.is_empty() && builder.add(walk, closed[curve], &junction, &shared);
        if !fits {
            builder.graph.uses.truncate(before);
        }
        builder.graph.in_graph.push(fits);
        builder.graph.use_offsets.push(builder.graph.uses.len());
    }
    builder.graph.touches = shared.iter().any(|&s| s);
    Ok(builder.graph.without_unused())
}

/// What one part of a map says of its vertices (those of its curves as the graph sees them), for
/// [`merge_summaries`]: each distinct vertex once, in the order of its coordinate bits.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VertexSummary {
    /// The vertices (`-0.0` written as `0.0`).
    pub keys: Vec<Point>,
    /// Whether each is a junction here.
    pub junction: Vec<bool>,
    /// A vertex's two neighbours, the lesser first (meaningless at a junction).
    pub neighbours: Vec<[Point; 2]>,
    /// How many times the part's curves run through each.
    pub visits: Vec<u32>,
}

/// The summary of one part's vertices (see [`merge_summaries`]), noded as the whole map is
/// (`known`'s `nearby` and `noded`; its junctions are not asked for). A map cut into parts gets,
/// from the parts' summaries merged, the graph the whole map has.
pub fn vertex_summary(
    coords: &[Point],
    offsets: &[usize],
    closed: &[bool],
    known: &Known,
) -> Result<VertexSummary, Error> {
    let walked = walked(coords, offsets, closed, known)?;
    let count = walked.keys.len();
    let junction = junctions(&walked.walks, closed, count);
    let visits = visits(&walked.walks, count);
    let key = |id: u32| walked.point(id as usize);
    let mut neighbours = vec![[Point::new(0.0, 0.0); 2]; count];
    for (walk, &is_closed) in walked.walks.iter().zip(closed) {
        let n = walk.len();
        for k in 0..n {
            let id = walk[k].0 as usize;
            if junction[id] {
                continue;
            }
            let (before, after) =
                if is_closed { (walk[(k + n - 1) % n].0, walk[(k + 1) % n].0) } else { (walk[k - 1].0, walk[k + 1].0) };
            neighbours[id] = [key(before.min(after)), key(before.max(after))];
        }
    }
    let seen: Vec<usize> = (0..count).filter(|&id| visits[id] > 0).collect();
    Ok(VertexSummary {
        keys: seen.iter().map(|&id| walked.point(id)).collect(),
        junction: seen.iter().map(|&id| junction[id]).collect(),
        neighbours: seen.iter().map(|&id| neighbours[id]).collect(),
        visits: seen.iter().map(|&id| visits[id]).collect(),
    })
}

/// What each part must know of the others (`known[p]` for `parts[p]`): a vertex is a junction of
/// the whole map where it is one in any part or its neighbours differ between parts, and shared
/// where the parts' curves run through it more than once in all. Only what a part could not see
/// itself is listed, so a part that shares nothing with the others is told nothing. Any split of a
/// summary's vertices (by a hash of their coordinates, say) may be merged apart.
pub fn merge_summaries(parts: &[VertexSummary]) -> Vec<Known> {
    let bits = |p: Point| ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits());
    let mut entries: Vec<((u64, u64), u32, u32)> = Vec::with_capacity(parts.iter().map(|s| s.keys.len()).sum());
    for (part, summary) in parts.iter().enumerate() {
        for (at, &key) in summary.keys.iter().enumerate() {
            entries.push((bits(key), part as u32, at as u32));
        }
    }
    crate::boxes::sort_large(&mut entries);
    let mut known = vec![Known::default(); parts.len()];
    let mut start = 0;
    while start < entries.len() {
        let end = start + entries[start..].iter().take_while(|e| e.0 == entries[start].0).count();
        let group = &entries[start..end];
        let entry = |e: &((u64, u64), u32, u32)| (&parts[e.1 as usize], e.2 as usize);
        let mut pair = None;
        let mut junction = false;
        let mut visits = 0u64;
        for e in group {
            let (summary, at) = entry(e);
            visits += u64::from(summary.visits[at]);
            if summary.junction[at] {
                junction = true;
            } else {
                let this = summary.neighbours[at].map(bits);
                junction |= pair.is_some_and(|p| p != this);
                pair = Some(this);
            }
        }
        for e in group {
            let (summary, at) = entry(e);
            let key = summary.keys[at];
            if junction && !summary.junction[at] {
                known[e.1 as usize].junctions.push(key);
            }
            if visits > 1 && summary.visits[at] < 2 {
                known[e.1 as usize].shared.push(key);
            }
        }
        start = end;
    }
    known
}

/// The curves as the graph sees them: noded where they meet inside a segment (when any vertex is
/// shared), each as its walk of vertex ids.
struct Walked<'a> {
    coords: Cow<'a, [Point]>,
    /// The distinct vertices' coordinate bits, in order: vertex id `i` is `keys[i]`.
    keys: Vec<(u64, u64)>,
    /// Each curve as steps (vertex id, where in `coords` it came from), repeats dropped; empty
    /// when too few are left.
    walks: Vec<Vec<(u32, usize)>>,
}

impl Walked<'_> {
    fn point(&self, id: usize) -> Point {
        Point::new(f64::from_bits(self.keys[id].0), f64::from_bits(self.keys[id].1))
    }

    fn id_of(&self, p: Point) -> Option<usize> {
        self.keys.binary_search(&((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())).ok()
    }
}

fn walked<'a>(coords: &'a [Point], offsets: &[usize], closed: &[bool], known: &Known) -> Result<Walked<'a>, Error> {
    let nearby = &known.nearby;
    let curves = crate::engine::check::check_offsets(offsets, coords.len())?;
    if closed.len() != curves {
        return Err(Error::BadOffsets {
            index: 0,
            reason: format!("closed needs one entry per curve ({curves}), got {}", closed.len()),
        });
    }
    if let Some(index) = coords.iter().position(|p| !p.is_finite()) {
        return Err(Error::NonFinite { index, x: coords[index].x, y: coords[index].y });
    }
    if let Some(index) = nearby.iter().position(|[a, b]| !a.is_finite() || !b.is_finite()) {
        let p = if nearby[index][0].is_finite() { nearby[index][1] } else { nearby[index][0] };
        return Err(Error::NonFinite { index: coords.len() + 2 * index, x: p.x, y: p.y });
    }
    if u32::try_from(coords.len()).is_err() {
        // Vertex ids are u32: a graph of more than 4 billion vertices would not fit in memory anyway.
        return Err(Error::Allocation { points: coords.len() });
    }
    // Where linework meets inside a segment (a T-junction, a crossing, an overlap), the point becomes
    // a vertex of every curve through it, so that matching vertices sees the contact. Curves that
    // have no vertex in common share nothing, and are left as they are: a road across a field
    // stays two curves.
    let (ids, keys) = vertex_ids(coords);
    let noded = known.noded.unwrap_or(keys.len() < coords.len());
    let contacts = if !noded {
        Vec::new()
    } else if nearby.is_empty() {
        crate::crossings::contact_points(coords, offsets, closed)
    } else {
        // The other parts' segments as two-point lines after this part's curves; only the points
        // found on this part's own segments are kept.
        let mut all = coords.to_vec();
        let mut cuts = offsets.to_vec();
        let mut ends = closed.to_vec();
        for segment in nearby {
            all.extend_from_slice(segment);
            cuts.push(all.len());
            ends.push(false);
        }
        let mut found = crate::crossings::contact_points(&all, &cuts, &ends);
        found.retain(|&(at, _)| at < coords.len());
        found
    };
    let (ids, keys, coords, offsets) = if contacts.is_empty() {
        (ids, keys, Cow::Borrowed(coords), Cow::Borrowed(offsets))
    } else {
        let (c, o) = with_points(coords, offsets, closed, contacts);
        if u32::try_from(c.len()).is_err() {
            return Err(Error::Allocation { points: c.len() });
        }
        let (ids, keys) = vertex_ids(&c);
        (ids, keys, Cow::Owned(c), Cow::Owned(o))
    };
    let mut walks: Vec<Vec<(u32, usize)>> = Vec::with_capacity(curves);
    for curve in 0..curves {
        let mut walk: Vec<(u32, usize)> = Vec::with_capacity(offsets[curve + 1] - offsets[curve]);
        for (at, &id) in (offsets[curve]..).zip(&ids[offsets[curve]..offsets[curve + 1]]) {
            if walk.last().is_none_or(|&(last, _)| last != id) {
                walk.push((id, at));
            }
        }
        if closed[curve] {
            while walk.len() > 1 && walk.last().map(|w| w.0) == walk.first().map(|w| w.0) {
                walk.pop();
            }
        }
        if walk.len() < if closed[curve] { 3 } else { 2 } {
            walk.clear();
        }
        walks.push(walk);
    }
    Ok(Walked { coords, keys, walks })
}

/// How many times the walks run through each vertex.
fn visits(walks: &[Vec<(u32, usize)>], count: usize) -> Vec<u32> {
    let mut visits = vec![0u32; count];
    for &(id, _) in walks.iter().flatten() {
        visits[id as usize] = visits[id as usize].saturating_add(1);
    }
    visits
}

impl Borders {
    /// Every curve rebuilt from its borders once they are smoothed (border `k`'s new points are
    /// `smoothed[smoothed_offsets[k]..smoothed_offsets[k + 1]]`): borders end to end, each junction
    /// once, reversed where the curve runs backward; a closed curve does not repeat its first point,
    /// and a curve outside the graph comes out empty. Ragged, as the input was.
    pub fn rebuild(
        &self,
        smoothed: &[Point],
        smoothed_offsets: &[usize],
        closed: &[bool],
    ) -> Result<(Vec<Point>, Vec<usize>), Error> {
        let borders = crate::engine::check::check_offsets(smoothed_offsets, smoothed.len())?;
        if borders != self.closed.len() || closed.len() != self.in_graph.len() {
            return Err(Error::BadOffsets {
                index: 0,
                reason: format!(
                    "the graph has {} borders and {} curves, got {borders} smoothed borders and {} closed flags",
                    self.closed.len(),
                    self.in_graph.len(),
                    closed.len()
                ),
            });
        }
        let mut out = Vec::with_capacity(smoothed.len() * 2);
        let mut offsets = Vec::with_capacity(closed.len() + 1);
        offsets.push(0);
        for (curve, &is_closed) in closed.iter().enumerate() {
            let start = out.len();
            let uses = &self.uses[self.use_offsets[curve]..self.use_offsets[curve + 1]];
            for &(border, forward) in uses {
                let points = &smoothed[smoothed_offsets[border]..smoothed_offsets[border + 1]];
                // After the first border, an open border's first point is the last one's end.
                let skip = usize::from(out.len() > start && !self.closed[border]);
                if forward {
                    out.extend(points.iter().skip(skip).copied());
                } else {
                    out.extend(points.iter().rev().skip(skip).copied());
                }
            }
            let one_loop = uses.len() == 1 && self.closed[uses[0].0];
            if is_closed && !one_loop && out.len() > start {
                out.pop();
            }
            offsets.push(out.len());
        }
        Ok((out, offsets))
    }
}

/// The curves with `points` added, each inside the segment that starts at its coordinate index, in
/// order along it; a point already there is not added again.
fn with_points(
    coords: &[Point],
    offsets: &[usize],
    closed: &[bool],
    mut points: Vec<(usize, Point)>,
) -> (Vec<Point>, Vec<usize>) {
    let next = |at: usize| {
        let curve = offsets.partition_point(|&o| o <= at) - 1;
        if at + 1 < offsets[curve + 1] {
            at + 1
        } else {
            offsets[curve]
        }
    };
    points.sort_unstable_by(|(i, p), (j, q)| {
        let (a, b) = (coords[*i], coords[next(*i)]);
        i.cmp(j).then((*p - a).dot(b - a).total_cmp(&(*q - a).dot(b - a)))
    });
    let mut out = Vec::with_capacity(coords.len() + points.len());
    let mut new_offsets = vec![0];
    let mut extra = points.into_iter().peekable();
    for curve in 0..closed.len() {
        for at in offsets[curve]..offsets[curve + 1] {
            out.push(coords[at]);
            let end = coords[next(at)];
            while let Some(&(_, point)) = extra.peek().filter(|(k, _)| *k == at) {
                extra.next();
                if out.last() != Some(&point) && point != end {
                    out.push(point);
                }
            }
        }
        new_offsets.push(out.len());
    }
    (out, new_offsets)
}

/// The graph as it grows, curve by curve.
#[derive(Default)]
struct Builder<'a> {
    coords: &'a [Point],
    graph: Borders,
    /// The vertex ids of every border, beside `graph.coords`.
    ids: Vec<u32>,
    /// A border's first step either way (its first two vertices; its last two, reversed) → the
    /// border, and whether that step runs it forward.
    steps: HashMap<(u32, u32), (usize, bool), Fast>,
    /// Each vertex of a loop → the loop, and the vertex's place in it.
    loops: HashMap<u32, (usize, usize), Fast>,
}

impl Builder<'_> {
    /// A curve's uses, and the borders it is the first to run along. False when it does not fit the
    /// borders already there (it leaves one partway, or runs over its own border twice).
    fn add(&mut self, walk: &[(u32, usize)], is_closed: bool, junction: &[bool], shared: &[bool]) -> bool {
        let n = walk.len();
        let start = match walk.iter().position(|&(id, _)| junction[id as usize]) {
            Some(start) => start,
            None if is_closed => return self.add_loop(walk, shared),
            None => 0, // an open curve's ends are junctions
        };
        // From a junction round to it again (closed), or end to end (open).
        let total = if is_closed { n } else { n - 1 };
        let at = |k: usize| walk[(start + k) % n];
        let mut k = 0;
        while k < total {
            let mut end = k + 1;
            while end < total && !junction[at(end).0 as usize] {
                end += 1;
            }
            let mut piece: Vec<(u32, usize)> = (k..=end).map(at).collect();
            if let Some(&(border, forward)) = self.steps.get(&(piece[0].0, piece[1].0)) {
                let (lo, hi) = (self.graph.offsets[border], self.graph.offsets[border + 1]);
                let same = hi - lo == piece.len()
                    && piece
                        .iter()
                        .enumerate()
                        .all(|(j, &(id, _))| self.ids[if forward { lo + j } else { hi - 1 - j }] == id);
                if !same {
                    return false;
                }
                self.graph.uses.push((border, forward));
            } else {
                // The canonical direction: from the end whose first two vertex ids are the lesser.
                let last = piece.len() - 1;
                let forward = (piece[0].0, piece[1].0) <= (piece[last].0, piece[last - 1].0);
                if !forward {
                    piece.reverse();
                }
                let border = self.push(&piece, false);
                self.steps.insert((piece[0].0, piece[1].0), (border, true));
                self.steps.entry((piece[last].0, piece[last - 1].0)).or_insert((border, false));
                self.graph.uses.push((border, forward));
            }
            k = end;
        }
        true
    }

    /// A closed curve with no junction on it: the loop of an earlier ring round the same vertices,
    /// or a new loop, from this curve's own first point when no other curve runs round it (so that
    /// it smooths as it does alone), else from its least vertex towards the lesser neighbour.
    fn add_loop(&mut self, walk: &[(u32, usize)], shared: &[bool]) -> bool {
        let n = walk.len();
        let Some(&(border, place)) = self.loops.get(&walk[0].0) else {
            let (first, forward) = if shared[walk[0].0 as usize] {
                let least = (0..n).min_by_key(|&k| walk[k].0).unwrap_or(0);
                (least, walk[(least + 1) % n].0 < walk[(least + n - 1) % n].0)
            } else {
                (0, true)
            };
            let steps: Vec<(u32, usize)> =
                (0..n).map(|j| walk[if forward { (first + j) % n } else { (first + n - j) % n }]).collect();
            let border = self.push(&steps, true);
            for (place, &(id, _)) in steps.iter().enumerate() {
                self.loops.insert(id, (border, place));
            }
            self.graph.uses.push((border, forward));
            return true;
        };
        let lo = self.graph.offsets[border];
        if self.graph.offsets[border + 1] - lo != n {
            return false;
        }
        let forward = self.ids[lo + (place + 1) % n] == walk[1].0;
        let same = walk
            .iter()
            .enumerate()
            .all(|(j, &(id, _))| self.ids[lo + if forward { (place + j) % n } else { (place + n - j) % n }] == id);
        if same {
            self.graph.uses.push((border, forward));
        }
        same
    }

    /// A new border of these steps' vertices; its index.
    fn push(&mut self, steps: &[(u32, usize)], loop_: bool) -> usize {
        for &(id, source) in steps {
            self.graph.coords.push(self.coords[source]);
            self.ids.push(id);
        }
        self.graph.offsets.push(self.graph.coords.len());
        self.graph.closed.push(loop_);
        self.graph.closed.len() - 1
    }
}

impl Borders {
    /// The graph without the borders no curve uses (those of a curve that did not fit), renumbered.
    fn without_unused(self) -> Borders {
        let mut used = vec![false; self.closed.len()];
        for &(border, _) in &self.uses {
            used[border] = true;
        }
        if used.iter().all(|&u| u) {
            return self;
        }
        let mut new_index = vec![usize::MAX; used.len()];
        let mut out = Borders { offsets: vec![0], ..Borders::default() };
        for (border, _) in used.iter().enumerate().filter(|(_, &u)| u) {
            new_index[border] = out.closed.len();
            out.coords.extend_from_slice(&self.coords[self.offsets[border]..self.offsets[border + 1]]);
            out.offsets.push(out.coords.len());
            out.closed.push(self.closed[border]);
        }
        out.uses = self.uses.iter().map(|&(border, forward)| (new_index[border], forward)).collect();
        out.use_offsets = self.use_offsets;
        out.in_graph = self.in_graph;
        out.touches = self.touches;
        out
    }
}

/// An id per distinct point (exact equality, `-0.0` as `0.0`), and the distinct points' coordinate
/// bits in order (id `i` is the `i`-th). By sorting rather than hashing, so that no choice of
/// coordinates makes it slow; ids follow the order of the bits, so comparing ids compares points
/// the same way in any collection that holds them.
fn vertex_ids(coords: &[Point]) -> (Vec<u32>, Vec<(u64, u64)>) {
    // The keys beside their places, sorted in one array (no lookups into `coords` while sorting).
    let mut order: Vec<(u64, u64, u32)> = (0..coords.len() as u32)
        .zip(coords)
        .map(|(at, p)| ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits(), at))
        .collect();
    crate::boxes::sort_large(&mut order);
    let mut ids = vec![0; coords.len()];
    let mut keys: Vec<(u64, u64)> = Vec::new();
    for &(x, y, at) in &order {
        if keys.last() != Some(&(x, y)) {
            keys.push((x, y));
        }
        ids[at as usize] = (keys.len() - 1) as u32;
    }
    (ids, keys)
}

/// Which vertices are junctions: the ends of open curves, and vertices whose pair of neighbours is
/// not the same on every pass of a curve through them.
fn junctions(walks: &[Vec<(u32, usize)>], closed: &[bool], count: usize) -> Vec<bool> {
    const NONE: (u32, u32) = (u32::MAX, u32::MAX);
    let mut pair = vec![NONE; count];
    let mut junction = vec![false; count];
    for (walk, &is_closed) in walks.iter().zip(closed) {
        let n = walk.len();
        for k in 0..n {
            let id = walk[k].0 as usize;
            let (before, after) = match (is_closed, k) {
                (true, _) => (walk[(k + n - 1) % n].0, walk[(k + 1) % n].0),
                (false, k) if k == 0 || k == n - 1 => {
                    junction[id] = true;
                    continue;
                }
                (false, k) => (walk[k - 1].0, walk[k + 1].0),
            };
            let neighbours = (before.min(after), before.max(after));
            if before == after || (pair[id] != NONE && pair[id] != neighbours) {
                junction[id] = true;
            }
            pair[id] = neighbours;
        }
    }
    junction
}

/// A fast hash for vertex ids (Fx's multiply-rotate): the ids are small integers handed out in
/// order, not chosen by the input, and SipHash would cost as much as the whole graph.
#[derive(Default)]
struct FxHasher(u64);

type Fast = BuildHasherDefault<FxHasher>;

impl Hasher for FxHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u64(&mut self, value: u64) {
        self.0 = (self.0.rotate_left(5) ^ value).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn write_u32(&mut self, value: u32) {
        self.write_u64(u64::from(value));
    }

    fn write_usize(&mut self, value: usize) {
        self.write_u64(value as u64);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn batch(curves: &[Vec<(f64, f64)>]) -> (Vec<Point>, Vec<usize>) {
        let mut coords = Vec::new();
        let mut offsets = vec![0];
        for curve in curves {
            coords.extend(curve.iter().map(|&(x, y)| Point::new(x, y)));
            offsets.push(coords.len());
        }
        (coords, offsets)
    }

    /// Curve `i` rebuilt from its borders: end to end, each junction once; closed without its last.
    fn rebuilt(graph: &Borders, i: usize, is_closed: bool) -> Vec<Point> {
        let mut out: Vec<Point> = Vec::new();
        let uses = &graph.uses[graph.use_offsets[i]..graph.use_offsets[i + 1]];
        for &(border, forward) in uses {
            let mut points = graph.coords[graph.offsets[border]..graph.offsets[border + 1]].to_vec();
            if !forward {
                points.reverse();
            }
            let skip = usize::from(!out.is_empty() && !graph.closed[border]);
            out.extend_from_slice(&points[skip..]);
        }
        if is_closed && !(uses.len() == 1 && graph.closed[uses[0].0]) {
            out.pop();
        }
        out
    }

    /// Whether `a` is `b` turned round (closed) or equal (open), repeats in `b` dropped.
    fn same_curve(a: &[Point], b: &[Point], is_closed: bool) -> bool {
        let mut b: Vec<Point> = b.to_vec();
        b.dedup();
        if is_closed {
            while b.len() > 1 && b.first() == b.last() {
                b.pop();
            }
        }
        if !is_closed || a.len() != b.len() {
            return a == b.as_slice();
        }
        (0..b.len()).any(|shift| (0..b.len()).all(|k| a[k] == b[(k + shift) % b.len()]))
    }

    fn check(curves: &[Vec<(f64, f64)>], closed: &[bool]) -> Borders {
        let (coords, offsets) = batch(curves);
        let graph = borders(&coords, &offsets, closed).unwrap();
        let (again, again_offsets) = graph.rebuild(&graph.coords, &graph.offsets, closed).unwrap();
        for i in 0..curves.len() {
            assert!(graph.in_graph[i], "curve {i} left out");
            let points = &coords[offsets[i]..offsets[i + 1]];
            assert!(same_curve(&rebuilt(&graph, i, closed[i]), points, closed[i]), "curve {i} not rebuilt");
            assert_eq!(&again[again_offsets[i]..again_offsets[i + 1]], rebuilt(&graph, i, closed[i]).as_slice());
        }
        graph
    }

    #[test]
    fn neighbours_share_their_border_once_each_way() {
        let left = vec![(0.0, 0.0), (1.0, 0.0), (1.0, 0.5), (1.0, 1.0), (0.0, 1.0)];
        let right = vec![(1.0, 1.0), (1.0, 0.5), (1.0, 0.0), (2.0, 0.0), (2.0, 1.0)];
        let graph = check(&[left, right], &[true, true]);
        assert_eq!(graph.closed, [false, false, false]);
        let shared: Vec<usize> = (0..3).filter(|&k| graph.uses.iter().filter(|u| u.0 == k).count() == 2).collect();
        assert_eq!(shared.len(), 1);
        let k = shared[0];
        assert_eq!(graph.offsets[k + 1] - graph.offsets[k], 3, "the border (1,0)–(1,0.5)–(1,1)");
        let ways: Vec<bool> = graph.uses.iter().filter(|u| u.0 == k).map(|u| u.1).collect();
        assert_eq!(ways, [true, false], "the first ring's direction, the second runs it backward");
    }

    #[test]
    fn an_island_and_its_lake_share_one_loop_and_a_lone_ring_is_its_own() {
        let island = vec![(2.0, 2.0), (1.0, 2.0), (1.0, 1.0), (2.0, 1.0)];
        let lake = vec![(2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (2.0, 2.0)];
        let far = vec![(5.0, 5.0), (6.0, 5.0), (5.5, 6.0)];
        let graph = check(&[island, lake, far.clone()], &[true, true, true]);
        assert_eq!(graph.closed, [true, true]);
        let loop_ = |k: usize| -> Vec<(f64, f64)> {
            graph.coords[graph.offsets[k]..graph.offsets[k + 1]].iter().map(|p| (p.x, p.y)).collect()
        };
        // A shared loop from its least vertex (by coordinate bits) towards the lesser neighbour,
        // whichever ring came first.
        assert_eq!(loop_(0), [(1.0, 1.0), (1.0, 2.0), (2.0, 2.0), (2.0, 1.0)]);
        assert_eq!(graph.uses, [(0, false), (0, true), (1, true)]);
        assert_eq!(loop_(1), far, "a ring that shares nothing keeps its own first point and order");
    }

    #[test]
    fn lines_end_at_junctions_and_repeats_count_once() {
        // A road from a ring's vertex outwards; the ring's vertex becomes a junction.
        let ring = vec![(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (2.0, 2.0), (0.0, 2.0), (0.0, 0.0)];
        let road = vec![(2.0, 0.0), (3.0, -1.0), (4.0, -1.0)];
        let graph = check(&[ring, road], &[true, false]);
        assert_eq!(graph.closed, [false, false]);
        assert_eq!(graph.offsets, [0, 5, 8], "the ring from its junction round to it, then the road");
    }

    #[test]
    fn a_vertex_on_another_curves_edge_and_a_crossing_become_vertices_of_both() {
        // A T-junction: the right square's corner (1, 0.5) lies inside the left square's edge.
        let left = vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let right = vec![(1.0, 0.5), (1.0, 0.0), (2.0, 0.0), (2.0, 0.5)];
        let (coords, offsets) = batch(&[left, right]);
        let graph = borders(&coords, &offsets, &[true, true]).unwrap();
        let shared: Vec<usize> =
            (0..graph.closed.len()).filter(|&k| graph.uses.iter().filter(|u| u.0 == k).count() == 2).collect();
        assert_eq!(shared.len(), 1);
        let k = shared[0];
        let edge: Vec<(f64, f64)> =
            graph.coords[graph.offsets[k]..graph.offsets[k + 1]].iter().map(|p| (p.x, p.y)).collect();
        assert!(edge == [(1.0, 0.0), (1.0, 0.5)] || edge == [(1.0, 0.5), (1.0, 0.0)], "{edge:?}");
        // Two lines crossing between their vertices, in a collection that shares a vertex (a third
        // line goes on from the first), meet at one vertex both have.
        let crossing = [vec![(0.0, 0.0), (2.0, 2.0)], vec![(0.0, 2.0), (2.0, 0.0)], vec![(2.0, 2.0), (3.0, 3.0)]];
        let (coords, offsets) = batch(&crossing);
        let graph = borders(&coords, &offsets, &[false; 3]).unwrap();
        assert_eq!(graph.closed.len(), 5, "each crossing line in two at the crossing, and the third");
        let ends: Vec<Point> = (0..5).map(|k| graph.coords[graph.offsets[k + 1] - 1]).collect();
        assert!(ends.iter().filter(|&&p| p == Point::new(1.0, 1.0)).count() >= 2);
        // Without a vertex in common, nothing is shared and nothing is noded.
        let (coords, offsets) = batch(&crossing[..2]);
        let graph = borders(&coords, &offsets, &[false; 2]).unwrap();
        assert_eq!((graph.closed.len(), graph.coords.len(), graph.touches), (2, 4, false));
    }

    #[test]
    fn curves_with_too_few_points_stay_out_and_bad_batches_are_refused() {
        let (coords, offsets) = batch(&[vec![(0.0, 0.0), (0.0, 0.0), (1.0, 0.0)], vec![(3.0, 3.0)]]);
        let graph = borders(&coords, &offsets, &[true, false]).unwrap();
        assert_eq!(graph.in_graph, [false, false]);
        assert!(graph.closed.is_empty() && graph.uses.is_empty() && graph.use_offsets == [0, 0, 0]);
        assert!(matches!(borders(&coords, &offsets, &[true]), Err(Error::BadOffsets { .. })));
        let nan = [Point::new(0.0, f64::NAN)];
        assert!(matches!(borders(&nan, &[0, 1], &[false]), Err(Error::NonFinite { index: 0, .. })));
    }

    /// Cells of a 6×6 grid, about one in five missing, each edge cut in thirds; every ring runs
    /// either way from any of its points.
    type Curves = Vec<Vec<(f64, f64)>>;

    fn grid(random: &mut crate::testing::Lcg) -> (Curves, Vec<(i32, i32)>) {
        let mut curves = Vec::new();
        let mut cells: Vec<(i32, i32)> = Vec::new();
        for cx in 0..6 {
            for cy in 0..6 {
                if random.next_u64() % 5 == 0 {
                    continue;
                }
                cells.push((cx, cy));
                let corners = [(cx, cy), (cx + 1, cy), (cx + 1, cy + 1), (cx, cy + 1)];
                let mut ring = Vec::new();
                for k in 0..4 {
                    let (a, b) = (corners[k], corners[(k + 1) % 4]);
                    for t in 0..3 {
                        let f = f64::from(t) / 3.0;
                        ring.push((
                            f64::from(a.0) + f * f64::from(b.0 - a.0),
                            f64::from(a.1) + f * f64::from(b.1 - a.1),
                        ));
                    }
                }
                // The same point on both sides: thirds computed from the lower corner.
                for p in &mut ring {
                    *p = ((p.0 * 3.0).round() / 3.0, (p.1 * 3.0).round() / 3.0);
                }
                if random.next_u64() % 2 == 0 {
                    ring.reverse();
                }
                let shift = (random.next_u64() % 12) as usize;
                ring.rotate_left(shift);
                curves.push(ring);
            }
        }
        (curves, cells)
    }

    #[test]
    fn a_grid_of_cells_in_any_direction_and_from_any_start_is_rebuilt_from_its_borders() {
        // Borders are the cells' shared sides (and the outline's runs).
        let mut random = crate::testing::Lcg(3);
        for _ in 0..20 {
            let (curves, cells) = grid(&mut random);
            let closed = vec![true; curves.len()];
            let graph = check(&curves, &closed);
            // Every side two cells share is one border, used by both; nothing else is used twice.
            let mut count = vec![0; graph.closed.len()];
            for &(border, _) in &graph.uses {
                count[border] += 1;
            }
            let adjacent = (0..cells.len())
                .flat_map(|a| (a + 1..cells.len()).map(move |b| (a, b)))
                .filter(|&(a, b)| cells[a].0.abs_diff(cells[b].0) + cells[a].1.abs_diff(cells[b].1) == 1)
                .count();
            assert!(count.iter().all(|&c| c <= 2));
            assert_eq!(count.iter().filter(|&&c| c == 2).count(), adjacent);
        }
    }

    /// Each border of `graph` as its points and whether it is a loop.
    fn border_set(graph: &Borders) -> Vec<(Vec<(u64, u64)>, bool)> {
        let mut out: Vec<(Vec<(u64, u64)>, bool)> = (0..graph.closed.len())
            .map(|k| {
                let points = graph.coords[graph.offsets[k]..graph.offsets[k + 1]].iter();
                (points.map(|p| (p.x.to_bits(), p.y.to_bits())).collect(), graph.closed[k])
            })
            .collect();
        out.sort();
        out
    }

    #[test]
    fn a_part_shares_a_vertex_with_another_through_its_nearby_segments() {
        let p = Point::new;
        let road = [p(0.0, 0.0), p(2.0, 2.0)];
        let (across, touching) = ([p(0.0, 2.0), p(2.0, 0.0)], [p(2.0, 2.0), p(3.0, 3.0)]);
        assert!(!shares_a_vertex(&road, &[across]), "crossing is not sharing a vertex");
        assert!(shares_a_vertex(&road, &[across, touching]));
        assert!(shares_a_vertex(&[p(0.0, 0.0), p(1.0, 0.0), p(-0.0, 0.0)], &[]), "-0 is 0");
        // Told the map is noded, a part is noded where a nearby segment crosses it.
        let told = Known { nearby: vec![across], noded: Some(true), ..Known::default() };
        let graph = borders_knowing(&road, &[0, 2], &[false], &told).unwrap();
        assert_eq!(graph.coords, [p(0.0, 0.0), p(1.0, 1.0), p(2.0, 2.0)]);
        let told = Known { noded: Some(false), ..told };
        assert_eq!(borders_knowing(&road, &[0, 2], &[false], &told).unwrap().coords, road);
    }

    #[test]
    fn a_map_cut_into_parts_has_the_whole_maps_borders_in_each_part() {
        // The grid's cells dealt at random to three parts, with an island and its lake, two squares
        // that meet at a T, and two triangles that cross.
        let mut random = crate::testing::Lcg(11);
        for round in 0..20 {
            let (mut curves, _) = grid(&mut random);
            let island = vec![(10.0, 10.0), (11.0, 10.0), (11.5, 11.0), (10.0, 11.0)];
            curves.push(island.iter().rev().copied().collect());
            curves.push(island);
            curves.push(vec![(20.0, 0.0), (21.0, 0.0), (21.0, 1.0), (20.0, 1.0)]);
            curves.push(vec![(21.0, 0.5), (21.0, 0.0), (22.0, 0.0), (22.0, 0.5)]);
            curves.push(vec![(30.0, 0.0), (32.0, 2.0), (29.0, 3.0)]);
            curves.push(vec![(32.0, 0.0), (30.0, 2.5), (33.0, 3.0)]);
            let part_of: Vec<usize> = (0..curves.len()).map(|_| (random.next_u64() % 3) as usize).collect();
            let parts: Vec<(Vec<Point>, Vec<usize>, Vec<bool>)> = (0..3)
                .map(|part| {
                    let mine: Vec<Vec<(f64, f64)>> =
                        curves.iter().zip(&part_of).filter(|(_, &p)| p == part).map(|(c, _)| c.clone()).collect();
                    let (coords, offsets) = batch(&mine);
                    (coords, offsets, vec![true; mine.len()])
                })
                .collect();
            // Each part is told every segment of the others (a superset of those near it).
            let segments = |(coords, offsets, _): &(Vec<Point>, Vec<usize>, Vec<bool>)| -> Vec<[Point; 2]> {
                (0..offsets.len() - 1)
                    .flat_map(|c| {
                        let ring = &coords[offsets[c]..offsets[c + 1]];
                        (0..ring.len()).map(move |k| [ring[k], ring[(k + 1) % ring.len()]])
                    })
                    .collect()
            };
            let nearby: Vec<Vec<[Point; 2]>> =
                (0..3).map(|part| (0..3).filter(|&q| q != part).flat_map(|q| segments(&parts[q])).collect()).collect();
            // The whole map shares vertices (the grid does): every part is noded.
            let noded = parts.iter().zip(&nearby).any(|((c, _, _), n)| shares_a_vertex(c, n));
            assert!(noded);
            let told: Vec<Known> =
                nearby.iter().map(|n| Known { nearby: n.clone(), noded: Some(noded), ..Known::default() }).collect();
            let summaries: Vec<VertexSummary> =
                parts.iter().zip(&told).map(|((c, o, f), k)| vertex_summary(c, o, f, k).unwrap()).collect();
            // Merged in two halves apart, the vertices split by a hash of their coordinates, as a
            // shuffle would split them.
            let half = |s: &VertexSummary, keep: u64| {
                let take: Vec<usize> = (0..s.keys.len())
                    .filter(|&i| {
                        let (x, y) = (s.keys[i].x.to_bits(), s.keys[i].y.to_bits());
                        (x.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ y).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 63 == keep
                    })
                    .collect();
                VertexSummary {
                    keys: take.iter().map(|&i| s.keys[i]).collect(),
                    junction: take.iter().map(|&i| s.junction[i]).collect(),
                    neighbours: take.iter().map(|&i| s.neighbours[i]).collect(),
                    visits: take.iter().map(|&i| s.visits[i]).collect(),
                }
            };
            let mut known: Vec<Known> =
                nearby.iter().map(|n| Known { nearby: n.clone(), ..Known::default() }).collect();
            for keep in 0..2 {
                let halves: Vec<VertexSummary> = summaries.iter().map(|s| half(s, keep)).collect();
                for (all, some) in known.iter_mut().zip(merge_summaries(&halves)) {
                    all.junctions.extend(some.junctions);
                    all.shared.extend(some.shared);
                }
            }
            let (coords, offsets) = batch(&curves);
            let whole = border_set(&borders(&coords, &offsets, &vec![true; curves.len()]).unwrap());
            for (part, (coords, offsets, closed)) in parts.iter().enumerate() {
                let graph = borders_knowing(coords, offsets, closed, &known[part]).unwrap();
                assert!(graph.in_graph.iter().all(|&b| b));
                for border in border_set(&graph) {
                    assert!(
                        whole.binary_search(&border).is_ok(),
                        "round {round}, part {part}: {border:?} is not a border of the whole map"
                    );
                }
            }
        }
    }
}
