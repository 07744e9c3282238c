//! [`Primitive`]: a line segment or a circular arc, the pieces of an arc spline.

use crate::Point;

/// A piece of an arc spline: a segment, or an arc from `start` to `end` about `centre` turning by
/// `sweep` radians (positive counter-clockwise, `0 < |sweep| ≤ π`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// A line segment.
    Line {
        /// Where it starts.
        start: Point,
        /// Where it ends.
        end: Point,
    },
    /// A circular arc.
    Arc {
        /// Where it starts.
        start: Point,
        /// Where it ends.
        end: Point,
        /// The centre of its circle.
        centre: Point,
        /// Its sweep in radians, positive counter-clockwise.
        sweep: f64,
    },
}

impl Primitive {
    /// The arc that leaves `start` along the unit `tangent` and ends at `end`; a segment where that
    /// arc is straight to within `straight` (the ratio of its sagitta to its chord).
    pub(crate) fn from_tangent(start: Point, tangent: Point, end: Point, straight: f64) -> Primitive {
        let chord = end - start;
        let (along, across) = (tangent.dot(chord), tangent.cross(chord));
        // The sweep is twice the angle between the tangent and the chord.
        let sweep = 2.0 * across.atan2(along);
        let length_squared = chord.length_squared();
        // Straight on, or (no arc exists) straight back along the tangent: a segment.
        if across.abs() <= straight * length_squared.sqrt() || length_squared == 0.0 {
            return Primitive::Line { start, end };
        }
        // Signed curvature 2 sin(half sweep) / |chord|; the centre is on the tangent's left normal.
        let curvature = 2.0 * across / length_squared;
        let left = Point::new(-tangent.y, tangent.x);
        Primitive::Arc { start, end, centre: start + left * (1.0 / curvature), sweep }
    }

    /// Where the piece starts.
    pub fn start(&self) -> Point {
        match *self {
            Primitive::Line { start, .. } | Primitive::Arc { start, .. } => start,
        }
    }

    /// Where the piece ends.
    pub fn end(&self) -> Point {
        match *self {
            Primitive::Line { end, .. } | Primitive::Arc { end, .. } => end,
        }
    }

    /// The radius of an arc, `None` for a segment.
    pub fn radius(&self) -> Option<f64> {
        match *self {
            Primitive::Line { .. } => None,
            Primitive::Arc { start, centre, .. } => Some((start - centre).length()),
        }
    }

    /// The unit tangent at the start, in the direction of travel.
    pub fn start_tangent(&self) -> Point {
        match *self {
            Primitive::Line { start, end } => unit(end - start),
            Primitive::Arc { start, centre, sweep, .. } => turned(start - centre, sweep),
        }
    }

    /// The unit tangent at the end, in the direction of travel.
    pub fn end_tangent(&self) -> Point {
        match *self {
            Primitive::Line { start, end } => unit(end - start),
            Primitive::Arc { end, centre, sweep, .. } => turned(end - centre, sweep),
        }
    }

    /// The length of the piece.
    pub fn length(&self) -> f64 {
        match *self {
            Primitive::Line { start, end } => (end - start).length(),
            Primitive::Arc { start, centre, sweep, .. } => (start - centre).length() * sweep.abs(),
        }
    }

    /// The point at `t` ∈ [0, 1] of the way along.
    pub fn at(&self, t: f64) -> Point {
        match *self {
            Primitive::Line { start, end } => start.lerp(end, t),
            Primitive::Arc { start, end, centre, sweep } => {
                if t >= 1.0 {
                    return end;
                }
                let (s, c) = (sweep * t).sin_cos();
                let r = start - centre;
                centre + Point::new(r.x * c - r.y * s, r.x * s + r.y * c)
            }
        }
    }

    /// The distance from `p` to the piece.
    pub fn distance(&self, p: Point) -> f64 {
        match *self {
            Primitive::Line { start, end } => crate::accuracy::segment_distance(p, start, end),
            Primitive::Arc { start, end, centre, sweep } => {
                let (r, q) = (start - centre, p - centre);
                // The angle from the start to p, in the direction of the sweep, in [0, 2π).
                let mut angle = r.cross(q).atan2(r.dot(q)) * sweep.signum();
                if angle < 0.0 {
                    angle += std::f64::consts::TAU;
                }
                if angle <= sweep.abs() {
                    (q.length() - r.length()).abs()
                } else {
                    (p - start).length().min((p - end).length())
                }
            }
        }
    }

    /// The point of the piece from `t_min` of the way along on that is nearest to `p`: its share of
    /// the way along and its distance from `p`.
    pub(crate) fn nearest_from(&self, p: Point, t_min: f64) -> (f64, f64) {
        match *self {
            Primitive::Line { start, end } => {
                let d = end - start;
                let length_squared = d.length_squared();
                let t =
                    if length_squared > 0.0 { ((p - start).dot(d) / length_squared).clamp(t_min, 1.0) } else { 1.0 };
                (t, (p - start.lerp(end, t)).length())
            }
            Primitive::Arc { start, centre, sweep, .. } => {
                let (r, q) = (start - centre, p - centre);
                let mut angle = r.cross(q).atan2(r.dot(q)) * sweep.signum();
                if angle < 0.0 {
                    angle += std::f64::consts::TAU;
                }
                let t = angle / sweep.abs();
                if (t_min..=1.0).contains(&t) {
                    return (t, (q.length() - r.length()).abs());
                }
                // Beyond the range the distance grows with the angle from p's own: an end is nearest.
                let (low, high) = ((p - self.at(t_min)).length(), (p - self.end()).length());
                if low <= high {
                    (t_min, low)
                } else {
                    (1.0, high)
                }
            }
        }
    }

    /// A lower bound of the distance from `p` to the piece, cheap (no angle): its distance to the
    /// piece's whole circle or line, less a margin far above the rounding of either, so that it is
    /// below the distance [`Primitive::nearest_from`] computes too.
    pub(crate) fn distance_below(&self, p: Point) -> f64 {
        const MARGIN: f64 = 1e-9;
        let (distance, scale) = match *self {
            Primitive::Line { start, end } => {
                let (d, q) = (end - start, p - start);
                let length = d.length();
                let across = if length > 0.0 { q.cross(d).abs() / length } else { q.length() };
                (across, q.length() + length)
            }
            Primitive::Arc { start, centre, .. } => {
                let (q, r) = ((p - centre).length(), (start - centre).length());
                ((q - r).abs(), q + r)
            }
        };
        distance - MARGIN * scale
    }

    /// How far a part of the piece, `share` of it long, is at most from its chord: an arc's
    /// sagitta `r (1 − cos(θ/2)) = 2 r sin²(θ/4)` for the part's sweep `θ` (≤ π), 0 for a segment.
    pub(crate) fn sagitta(&self, share: f64) -> f64 {
        match *self {
            Primitive::Line { .. } => 0.0,
            Primitive::Arc { start, centre, sweep, .. } => {
                let quarter = (sweep.abs() * share / 4.0).sin();
                2.0 * (start - centre).length() * quarter * quarter
            }
        }
    }

    /// DXF's bulge of the piece: `tan(sweep / 4)`, 0 for a segment.
    pub fn bulge(&self) -> f64 {
        match *self {
            Primitive::Line { .. } => 0.0,
            Primitive::Arc { sweep, .. } => (sweep / 4.0).tan(),
        }
    }
}

fn unit(d: Point) -> Point {
    let length = d.length();
    if length > 0.0 {
        d * (1.0 / length)
    } else {
        Point::new(1.0, 0.0)
    }
}

/// The tangent of a circle at radius vector `r`, travelling with the sign of `sweep`.
fn turned(r: Point, sweep: f64) -> Point {
    let left = unit(Point::new(-r.y, r.x));
    if sweep >= 0.0 {
        left
    } else {
        -left
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn an_arc_from_a_tangent_is_the_circle_s() {
        // Leaving (1, 0) upwards towards (0, 1): a quarter of the unit circle, counter-clockwise.
        let quarter = Primitive::from_tangent(Point::new(1.0, 0.0), Point::new(0.0, 1.0), Point::new(0.0, 1.0), 1e-12);
        let Primitive::Arc { centre, sweep, .. } = quarter else { panic!("{quarter:?}") };
        assert!(centre.length() < 1e-15 && (sweep - FRAC_PI_2).abs() < 1e-15);
        assert!((quarter.radius().unwrap() - 1.0).abs() < 1e-15);
        assert!((quarter.end_tangent() - Point::new(-1.0, 0.0)).length() < 1e-15);
        assert!((quarter.at(0.5) - Point::new(0.5f64.sqrt(), 0.5f64.sqrt())).length() < 1e-15);
        assert!((quarter.length() - FRAC_PI_2).abs() < 1e-15);
        assert!((quarter.bulge() - (PI / 8.0).tan()).abs() < 1e-15);
        // Distances: to the arc where p is within its sweep, else to the nearer end.
        assert!((quarter.distance(Point::new(2.0, 2.0)) - (8f64.sqrt() - 1.0)).abs() < 1e-15);
        assert!((quarter.distance(Point::new(0.0, -1.0)) - 2f64.sqrt()).abs() < 1e-15);
        // Clockwise: leaving (1, 0) downwards to (0, −1).
        let down = Primitive::from_tangent(Point::new(1.0, 0.0), Point::new(0.0, -1.0), Point::new(0.0, -1.0), 1e-12);
        assert!(matches!(down, Primitive::Arc { sweep, .. } if (sweep + FRAC_PI_2).abs() < 1e-15));
        assert!((down.start_tangent() - Point::new(0.0, -1.0)).length() < 1e-15);
    }

    #[test]
    fn the_cheap_lower_bound_is_below_every_distance_computed() {
        // Arcs of radii 1e-6 to 1e6 and segments, points near and far: the bound the nearest-point
        // search skips pieces by never exceeds the distance it would have computed.
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..20_000 {
            let scale = 10f64.powf(12.0 * next() - 6.0);
            let start = Point::new(next() - 0.5, next() - 0.5) * 100.0;
            let angle = std::f64::consts::TAU * next();
            let tangent = Point::new(angle.cos(), angle.sin());
            let end = start + Point::new(next() - 0.5, next() - 0.5) * scale;
            let piece = Primitive::from_tangent(start, tangent, end, 1e-12);
            let p = start + Point::new(next() - 0.5, next() - 0.5) * scale * 3.0 * next();
            for t_min in [0.0, 0.3, 0.9] {
                let (_, distance) = piece.nearest_from(p, t_min);
                assert!(piece.distance_below(p) <= distance, "{piece:?} {p:?}");
            }
            assert!(piece.distance_below(p) <= piece.distance(p));
        }
    }

    #[test]
    fn a_straight_arc_is_a_segment() {
        let line = Primitive::from_tangent(Point::ZERO, Point::new(1.0, 0.0), Point::new(3.0, 1e-14), 1e-12);
        assert!(matches!(line, Primitive::Line { .. }));
        assert_eq!(line.bulge(), 0.0);
        assert_eq!(line.radius(), None);
        // Straight back along the tangent no arc reaches: a segment, never an infinite centre.
        let back = Primitive::from_tangent(Point::ZERO, Point::new(1.0, 0.0), Point::new(-2.0, 0.0), 1e-12);
        assert!(matches!(back, Primitive::Line { .. }));
    }
}
