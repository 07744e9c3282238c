//! One level at a time of one checked curve, for levels chosen by accuracy: each level is looked at
//! before the next is made. The levels stay in the curve's local frame between two buffers, as
//! [`super::levels`] keeps them, so level `L` mapped out of the frame is [`super::subdivide`] with `L`
//! levels, bit for bit, and no level is made twice.

use super::check::survey;
use super::levels::next_stubs;
use crate::error::Error;
use crate::frame::Frame;
use crate::kernel::buffers::{try_with_capacity, try_zeroed};
use crate::rules::{Level, Stubs};
use crate::{fill_padding, Point, Scheme, Topology};

/// A curve's current level, padded, in its local frame; [`Stepper::advance`] makes the next one.
/// Not for point-normal schemes, whose levels are more than their points ([`Scheme::carries_normals`]).
pub(crate) struct Stepper<'a> {
    points: &'a [Point],
    scheme: &'a Scheme,
    topology: Topology,
    frame: Frame,
    /// The current level, padded as the rule reads it.
    ext: Vec<Point>,
    /// After a level is made, the one before it, padded likewise.
    spare: Vec<Point>,
    len: usize,
    /// The number of points of the level before (0 before the first is made).
    previous_len: usize,
    level: usize,
    /// The straight runs at kept ends that a corner cutter cuts on (see [`next_stubs`]).
    stubs: usize,
}

impl<'a> Stepper<'a> {
    /// Level 0 of `points`: checked (too few points, non-finite coordinates) and framed.
    pub(crate) fn new(points: &'a [Point], scheme: &'a Scheme, topology: Topology) -> Result<Self, Error> {
        let surveyed = survey(points, topology)?;
        // Linear rules take no decisions: a frame only keeps extreme coordinates in range (as `levels::run`).
        let frame = if scheme.is_linear() && surveyed.is_moderate() { Frame::IDENTITY } else { surveyed };
        let pad = scheme.padding();
        let mut ext = try_with_capacity(pad.total() + points.len())?;
        ext.resize(pad.before, Point::ZERO);
        ext.extend(points.iter().map(|&p| frame.to_local(p)));
        ext.resize(pad.total() + points.len(), Point::ZERO);
        fill_padding(&mut ext, points.len(), pad, topology, scheme.phantom());
        let len = points.len();
        Ok(Stepper {
            points,
            scheme,
            topology,
            frame,
            ext,
            spare: Vec::new(),
            len,
            previous_len: 0,
            level: 0,
            stubs: 0,
        })
    }

    /// The number of points of the next level (`None` past a `usize`).
    pub(crate) fn next_len(&self) -> Option<usize> {
        self.scheme.level_len(self.len, self.topology)
    }

    /// Makes the next level (its size must have been checked against the budget: [`Stepper::next_len`]).
    pub(crate) fn advance(&mut self, parallel: bool) -> Result<(), Error> {
        let (pad, phantom) = (self.scheme.padding(), self.scheme.phantom());
        let m = self.next_len().ok_or(Error::Allocation { points: usize::MAX })?;
        let total = pad.total().checked_add(m).ok_or(Error::Allocation { points: m })?;
        if self.spare.len() < total {
            self.spare = try_zeroed(total)?;
        }
        let input = &self.ext[..pad.total() + self.len];
        let level = Level {
            ext: input,
            n: self.len,
            topology: self.topology,
            frame: Frame::IDENTITY,
            parallel,
            stubs: Stubs::both(self.stubs),
            stream: false,
        };
        self.scheme.refine(&level, &mut self.spare[pad.before..pad.before + m]);
        fill_padding(&mut self.spare[..total], m, pad, self.topology, phantom);
        std::mem::swap(&mut self.ext, &mut self.spare);
        let cuts_ends = self.topology.keep_ends() && self.scheme.vertex_slots() == 0 && !self.scheme.is_linear();
        self.stubs = if cuts_ends { next_stubs(self.stubs) } else { 0 };
        self.previous_len = self.len;
        self.len = m;
        self.level += 1;
        Ok(())
    }

    /// The current level, in the local frame.
    pub(crate) fn current(&self) -> &[Point] {
        let before = self.scheme.padding().before;
        &self.ext[before..before + self.len]
    }

    /// The level before the current one, in the local frame (empty before the first is made).
    pub(crate) fn previous(&self) -> &[Point] {
        let before = self.scheme.padding().before;
        if self.level == 0 {
            return &[];
        }
        &self.spare[before..before + self.previous_len]
    }

    /// The frame the levels are held in.
    pub(crate) fn frame(&self) -> Frame {
        self.frame
    }

    /// A length in the local frame, in the caller's units: the frame scales by an exact power of two.
    pub(crate) fn to_world_length(&self, length: f64) -> f64 {
        self.frame.to_world_length(length)
    }

    /// The current level (or, with `previous`, the one before it) in the caller's coordinates, into
    /// `out` (its contents replaced): the kept ends exactly the input's, and refused where mapping
    /// back leaves the float64 range.
    pub(crate) fn world(&self, previous: bool, out: &mut Vec<Point>) -> Result<(), Error> {
        let (level, local) = if previous { (self.level - 1, self.previous()) } else { (self.level, self.current()) };
        out.clear();
        out.try_reserve_exact(local.len()).map_err(|_| Error::Allocation { points: local.len() })?;
        if level == 0 {
            out.extend_from_slice(self.points);
            return Ok(());
        }
        out.extend(local.iter().map(|&q| self.frame.to_world(q)));
        if self.topology.keep_ends() {
            let last = out.len() - 1;
            out[0] = self.points[0];
            out[last] = self.points[self.points.len() - 1];
        }
        if self.frame.rescales() {
            if let Some(index) = out.iter().position(|p| !p.is_finite()) {
                return Err(Error::OutOfRange { index });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry::registry;
    use crate::{subdivide, DEFAULT_MAX_POINTS};

    fn same(a: &[Point], b: &[Point]) -> bool {
        a.len() == b.len()
            && a.iter().zip(b).all(|(p, q)| p.x.to_bits() == q.x.to_bits() && p.y.to_bits() == q.y.to_bits())
    }

    /// Every level the stepper makes is the engine's level of the same count, bit for bit: every
    /// built-in scheme that refines points, closed and open with and without kept ends, at UTM-like
    /// coordinates (a frame to map out of) and near 1.
    #[test]
    fn each_level_is_the_engines_level_bit_for_bit() {
        let shapes: [Vec<Point>; 2] = [
            vec![
                Point::new(0.0, 0.0),
                Point::new(4.0, 0.0),
                Point::new(5.0, 3.0),
                Point::new(1.0, 4.0),
                Point::new(0.5, 2.0),
            ],
            (0..9)
                .map(|i| {
                    let t = i as f64 * 0.7;
                    Point::new(5e5 + t.cos() * (3.0 + (i % 3) as f64), 4e6 + t.sin() * 2.0)
                })
                .collect(),
        ];
        for info in registry() {
            let scheme = Scheme::by_name(info.name).unwrap();
            if scheme.carries_normals() {
                continue;
            }
            for points in &shapes {
                for topology in
                    [Topology::Closed, Topology::Open { keep_ends: true }, Topology::Open { keep_ends: false }]
                {
                    let mut stepper = Stepper::new(points, &scheme, topology).unwrap();
                    let (mut level, mut before) = (Vec::new(), Vec::new());
                    for levels in 0..=4 {
                        stepper.world(false, &mut level).unwrap();
                        let engine = subdivide(points, &scheme, levels, topology, DEFAULT_MAX_POINTS).unwrap();
                        assert!(same(&level, &engine), "{} {topology:?} at level {levels}", info.name);
                        if levels > 0 {
                            stepper.world(true, &mut before).unwrap();
                            let engine = subdivide(points, &scheme, levels - 1, topology, DEFAULT_MAX_POINTS).unwrap();
                            assert!(same(&before, &engine), "{} {topology:?} before level {levels}", info.name);
                        }
                        stepper.advance(false).unwrap();
                    }
                }
            }
        }
    }

    #[test]
    fn bad_input_is_refused_as_the_engine_refuses_it() {
        let scheme = Scheme::by_name("lian4").unwrap();
        let short = [Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
        assert!(matches!(Stepper::new(&short, &scheme, Topology::Closed), Err(Error::TooFewPoints { needed: 3, .. })));
        let bad = [Point::new(0.0, 0.0), Point::new(f64::NAN, 0.0), Point::new(0.0, 1.0)];
        assert!(matches!(Stepper::new(&bad, &scheme, Topology::Closed), Err(Error::NonFinite { index: 1, .. })));
    }
}
