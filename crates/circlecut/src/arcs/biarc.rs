//! The biarc between two points with tangents: two arcs, tangent to each other where they meet, that
//! leave the first point along its tangent and reach the second along its own.

use super::primitive::Primitive;
use crate::Point;

/// The biarc from `p1` (unit tangent `t1`) to `p2` (unit tangent `t2`) whose two arcs have tangent
/// segments of equal length `d` (Bolton's equal-chord biarc): the joint is the midpoint of
/// `p1 + d t1` and `p2 − d t2`, where `d` solves `|p2 − p1 − d (t1 + t2)| = 2d`. `None` where no such
/// `d > 0` exists (the tangents point away from each other along the chord).
pub(crate) fn biarc(p1: Point, t1: Point, p2: Point, t2: Point, straight: f64) -> Option<[Primitive; 2]> {
    let v = p2 - p1;
    let t = t1 + t2;
    let vv = v.length_squared();
    if vv == 0.0 {
        return None;
    }
    let vt = v.dot(t);
    // 2 (1 − t1·t2) for unit tangents, without the cancellation of 1 − cos when they nearly agree
    // (an S-bend's inflection), which cost the joint its tangency.
    let denominator = (t1 - t2).length_squared();
    if denominator <= 1e-12 && v.dot(t2).abs() <= 1e-12 * vv.sqrt() {
        // Equal tangents across the chord: two half circles.
        let joint = p1 + v * 0.5;
        return Some([
            Primitive::from_tangent(p1, t1, joint, straight),
            Primitive::from_tangent(joint, -t1, p2, straight),
        ]);
    }
    // The positive root of denominator d² + 2 (v·t) d − |v|² = 0, in the form that does not cancel.
    let root = (vt * vt + denominator * vv).sqrt();
    let d = if vt >= 0.0 { vv / (vt + root) } else { (root - vt) / denominator };
    if !(d > 0.0 && d.is_finite()) {
        return None;
    }
    let (q1, q2) = (p1 + t1 * d, p2 - t2 * d);
    let joint = q1.lerp(q2, 0.5);
    let middle = q2 - q1;
    let length = middle.length();
    let tm = if length > 0.0 { middle * (1.0 / length) } else { t1 };
    Some([Primitive::from_tangent(p1, t1, joint, straight), Primitive::from_tangent(joint, tm, p2, straight)])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angle(a: Point, b: Point) -> f64 {
        a.cross(b).atan2(a.dot(b)).abs()
    }

    #[test]
    fn the_two_arcs_meet_tangentially_and_end_along_the_given_tangents() {
        let cases = [
            (Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(3.0, 1.0), Point::new(0.6, 0.8)),
            (Point::new(0.0, 0.0), Point::new(0.0, 1.0), Point::new(2.0, 0.0), Point::new(0.0, -1.0)),
            (Point::new(1.0, 2.0), Point::new(0.8, -0.6), Point::new(4.0, 0.0), Point::new(0.8, 0.6)),
        ];
        for (p1, t1, p2, t2) in cases {
            let [a, b] = biarc(p1, t1, p2, t2, 1e-10).unwrap();
            assert_eq!((a.start(), b.end()), (p1, p2));
            assert!((a.end() - b.start()).length() < 1e-15);
            assert!(angle(a.start_tangent(), t1) < 1e-12, "{a:?}");
            assert!(angle(a.end_tangent(), b.start_tangent()) < 1e-12, "{a:?} {b:?}");
            assert!(angle(b.end_tangent(), t2) < 1e-12, "{b:?}");
        }
    }

    #[test]
    fn an_s_bend_whose_end_tangents_nearly_agree_still_meets_tangentially() {
        // Tangents 1e-7 rad apart, as at an inflection of a smoothed border: 1 − t1·t2 is 5e-15,
        // all but lost to rounding when computed as it reads.
        let t1 = Point::new(1.0, 0.0);
        let t2 = Point::new(1e-7f64.cos(), 1e-7f64.sin());
        for p2 in [Point::new(1.0, 0.3), Point::new(0.2, -0.05), Point::new(89.9, 25.7)] {
            let p1 = Point::new(0.0, 0.0);
            let [a, b] = biarc(p1, t1, p2, t2, 1e-10).unwrap();
            assert!((a.end() - b.start()).length() < 1e-15);
            assert!(angle(a.end_tangent(), b.start_tangent()) < 1e-12, "{a:?} {b:?}");
            assert!(angle(b.end_tangent(), t2) < 1e-12, "{b:?}");
        }
    }

    #[test]
    fn two_points_of_a_circle_give_two_arcs_of_it() {
        let at = |t: f64| Point::new(t.cos(), t.sin());
        let tangent = |t: f64| Point::new(-t.sin(), t.cos());
        let [a, b] = biarc(at(0.2), tangent(0.2), at(1.7), tangent(1.7), 1e-10).unwrap();
        for piece in [a, b] {
            let Primitive::Arc { centre, .. } = piece else { panic!("{piece:?}") };
            assert!(centre.length() < 1e-14 && (piece.radius().unwrap() - 1.0).abs() < 1e-14);
        }
    }
}
