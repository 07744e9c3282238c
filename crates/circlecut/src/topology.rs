//! Closed and open polygons: how many points they need, how many a level makes, and the phantom
//! vertices that give an open polygon's end edges their missing neighbours (docs/schemes.md §7).

use crate::Point;

/// Whether the polygon closes on itself, and for an open one whether its ends stay fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Topology {
    /// A closed polygon: the last point joins the first.
    Closed,
    /// `keep_ends`: the output starts at the first point and ends at the last (docs/schemes.md §7).
    Open {
        /// Whether the curve starts and ends exactly at the first and last points.
        keep_ends: bool,
    },
}

impl Topology {
    /// Whether the polygon is closed.
    pub const fn is_closed(self) -> bool {
        matches!(self, Topology::Closed)
    }

    /// Fewest points this topology accepts.
    pub const fn min_points(self) -> usize {
        match self {
            Topology::Closed => 3,
            Topology::Open { .. } => 2,
        }
    }

    pub(crate) const fn keep_ends(self) -> bool {
        matches!(self, Topology::Open { keep_ends: true })
    }
}

/// How a missing neighbour beyond an open end is made up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phantom {
    /// `P₋₁ = 2P₀ − P₁`: linear schemes; with it the B-spline rules reproduce the end point.
    Straight,
    /// `P₋₁` = `P₂` reflected in the perpendicular bisector of the first edge, so that the turn at `P₀`
    /// equals the turn at `P₁` and arcs stay arcs; the straight one when there is no `P₂`.
    Mirror,
}

/// How many extra points a rule reads before the first and after the last vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Padding {
    /// Neighbours before the first point.
    pub before: usize,
    /// Neighbours after the last point.
    pub after: usize,
}

impl Padding {
    /// Both together.
    pub const fn total(self) -> usize {
        self.before + self.after
    }
}

/// Fills the padding around `ext[pad.before .. pad.before + n]` (the polygon) in place: the wrapped
/// neighbours of a closed polygon, or phantom vertices of an open one.
pub fn fill_padding(ext: &mut [Point], n: usize, pad: Padding, topology: Topology, phantom: Phantom) {
    let b = pad.before;
    match topology {
        Topology::Closed => {
            for j in 1..=b {
                ext[b - j] = ext[b + (n - j % n) % n];
            }
            for j in 0..pad.after {
                ext[b + n + j] = ext[b + j % n];
            }
        }
        Topology::Open { .. } => {
            if b > 0 {
                ext[b - 1] = phantom_before(&ext[b..b + n], phantom);
                for j in 2..=b {
                    ext[b - j] = ext[b - j + 1] * 2.0 - ext[b - j + 2];
                }
            }
            if pad.after > 0 {
                let last = b + n;
                ext[last] = phantom_after(&ext[b..b + n], phantom);
                for j in 1..pad.after {
                    ext[last + j] = ext[last + j - 1] * 2.0 - ext[last + j - 2];
                }
            }
        }
    }
}

/// The vertex before `P₀` of an open polygon.
pub fn phantom_before(points: &[Point], phantom: Phantom) -> Point {
    let (p0, p1) = (points[0], points[1]);
    match (phantom, points.get(2)) {
        (Phantom::Mirror, Some(&p2)) => reflect_in_bisector(p2, p0, p1),
        _ => p0 * 2.0 - p1,
    }
}

/// The vertex after `P_{n-1}` of an open polygon.
pub fn phantom_after(points: &[Point], phantom: Phantom) -> Point {
    let n = points.len();
    let (pl, pm) = (points[n - 1], points[n - 2]);
    match phantom {
        Phantom::Mirror if n >= 3 => reflect_in_bisector(points[n - 3], pl, pm),
        _ => pl * 2.0 - pm,
    }
}

/// `q` reflected in the perpendicular bisector of segment `ab`; the straight continuation `2a − b`
/// when the segment has no length (then the bisector is undefined).
fn reflect_in_bisector(q: Point, a: Point, b: Point) -> Point {
    let d = b - a;
    if d.length() < crate::thresholds::ZERO_LENGTH {
        return a * 2.0 - b;
    }
    let dd = d.length_squared();
    let mid = (a + b) * 0.5;
    q - d * (2.0 * (q - mid).dot(d) / dd)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn turn(a: Point, b: Point, c: Point) -> f64 {
        let (u, v) = (b - a, c - b);
        u.cross(v) / (u.length() * v.length())
    }

    #[test]
    fn mirror_phantom_repeats_the_turn_of_the_next_vertex() {
        let pts = [Point::new(0.0, 0.0), Point::new(2.0, 0.5), Point::new(3.0, 2.0), Point::new(3.2, 4.0)];
        let before = phantom_before(&pts, Phantom::Mirror);
        assert!((turn(before, pts[0], pts[1]) - turn(pts[0], pts[1], pts[2])).abs() < 1e-15);
        let after = phantom_after(&pts, Phantom::Mirror);
        assert!((turn(pts[2], pts[3], after) - turn(pts[1], pts[2], pts[3])).abs() < 1e-15);
    }

    #[test]
    fn two_points_use_the_straight_phantom() {
        let pts = [Point::new(1.0, 1.0), Point::new(2.0, 3.0)];
        assert_eq!(phantom_before(&pts, Phantom::Mirror), Point::new(0.0, -1.0));
        assert_eq!(phantom_after(&pts, Phantom::Mirror), Point::new(3.0, 5.0));
    }

    #[test]
    fn closed_padding_wraps_even_past_n() {
        let n = 3;
        let pad = Padding { before: 4, after: 5 };
        let mut ext = vec![Point::ZERO; pad.total() + n];
        for i in 0..n {
            ext[pad.before + i] = Point::new(i as f64, 0.0);
        }
        fill_padding(&mut ext, n, pad, Topology::Closed, Phantom::Straight);
        let xs: Vec<f64> = ext.iter().map(|p| p.x).collect();
        assert_eq!(xs, vec![2.0, 0.0, 1.0, 2.0, 0.0, 1.0, 2.0, 0.0, 1.0, 2.0, 0.0, 1.0]);
    }

    #[test]
    fn open_padding_continues_straight_beyond_the_first_phantom() {
        let n = 2;
        let pad = Padding { before: 2, after: 2 };
        let mut ext = vec![Point::ZERO; pad.total() + n];
        ext[2] = Point::new(0.0, 0.0);
        ext[3] = Point::new(1.0, 0.0);
        fill_padding(&mut ext, n, pad, Topology::Open { keep_ends: true }, Phantom::Straight);
        let xs: Vec<f64> = ext.iter().map(|p| p.x).collect();
        assert_eq!(xs, vec![-2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
    }
}
