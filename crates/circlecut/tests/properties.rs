//! Property tests of the invariants every scheme promises (docs/schemes.md §3–§7).

use circlecut::{subdivide, Point, Scheme, Topology, DEFAULT_MAX_POINTS};
use proptest::prelude::*;

const TANGENCY: f64 = 1e-13;

fn run(points: &[Point], name: &str, levels: usize, topology: Topology) -> Vec<Point> {
    subdivide(points, &Scheme::by_name(name).unwrap(), levels, topology, DEFAULT_MAX_POINTS).unwrap()
}

fn worst_tangency(points: &[Point], centre: Point, r: f64) -> f64 {
    (0..points.len())
        .map(|i| {
            let (p, q) = (points[i], points[(i + 1) % points.len()]);
            let e = q - p;
            ((e.cross(centre - p) / e.length()).abs() - r).abs() / r
        })
        .fold(0.0, f64::max)
}

/// A triangle with every angle at least ~6°, so that its incircle is well conditioned.
fn triangle() -> impl Strategy<Value = [Point; 3]> {
    (prop::array::uniform6(-10.0..10.0f64)).prop_filter_map("thin triangle", |c| {
        let t = [Point::new(c[0], c[1]), Point::new(c[2], c[3]), Point::new(c[4], c[5])];
        let area = (t[1] - t[0]).cross(t[2] - t[0]).abs() / 2.0;
        let longest = (0..3).map(|i| (t[(i + 1) % 3] - t[i]).length()).fold(0.0, f64::max);
        (area > 0.05 * longest * longest).then_some(t)
    })
}

fn incircle(t: &[Point; 3]) -> (Point, f64) {
    let (a, b, c) = ((t[1] - t[2]).length(), (t[2] - t[0]).length(), (t[0] - t[1]).length());
    let perimeter = a + b + c;
    let centre = (t[0] * a + t[1] * b + t[2] * c) * (1.0 / perimeter);
    let area = (t[1] - t[0]).cross(t[2] - t[0]).abs() / 2.0;
    (centre, 2.0 * area / perimeter)
}

fn polygon(min: usize, max: usize) -> impl Strategy<Value = Vec<Point>> {
    prop::collection::vec((-50.0..50.0f64, -50.0..50.0f64).prop_map(|(x, y)| Point::new(x, y)), min..max)
}

/// Every scheme of the registry, in its order.
fn schemes() -> impl Iterator<Item = &'static str> {
    circlecut::registry().iter().map(|info| info.name)
}

/// The registry's nonlinear schemes.
fn nonlinear() -> impl Iterator<Item = &'static str> {
    circlecut::registry().iter().filter(|info| !info.is_linear()).map(|info| info.name)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn lian4_keeps_every_edge_of_a_triangle_tangent_to_its_incircle(t in triangle()) {
        let (centre, r) = incircle(&t);
        let curve = run(&t, "lian4", 10, Topology::Closed);
        prop_assert!(worst_tangency(&curve, centre, r) <= TANGENCY);
    }

    #[test]
    fn lian4_cuts_corners_within_each_edge(p in polygon(3, 12)) {
        let out = run(&p, "lian4", 1, Topology::Closed);
        for k in 0..p.len() {
            let (a, b) = (p[k], p[(k + 1) % p.len()]);
            let e = b - a;
            if e.length() == 0.0 {
                continue;
            }
            let w1 = (out[2 * k] - a).dot(e) / e.length_squared();
            let w2 = (b - out[2 * k + 1]).dot(e) / e.length_squared();
            prop_assert!(w1 >= 0.0 && w2 >= 0.0 && w1 + w2 <= 1.0 + 1e-15, "edge {k}: {w1} {w2}");
            prop_assert!((out[2 * k] - a).cross(e).abs() <= 1e-12 * e.length_squared());
        }
    }

    #[test]
    fn every_scheme_commutes_with_a_cyclic_shift(p in polygon(3, 9), shift in 1usize..8) {
        let shift = shift % p.len();
        let mut rolled = p.clone();
        rolled.rotate_left(shift);
        for name in schemes() {
            let out = run(&p, name, 2, Topology::Closed);
            let mut expected = out.clone();
            let a = Scheme::by_name(name).unwrap().arity();
            expected.rotate_left(a * a * shift);
            prop_assert_eq!(run(&rolled, name, 2, Topology::Closed), expected, "{}", name);
        }
    }

    #[test]
    fn nonlinear_schemes_commute_with_similarities(p in polygon(3, 8), angle in 0.0..6.3f64,
                                                  scale in 0.01..100.0f64, dx in -1e3..1e3f64, mirror in any::<bool>()) {
        let (c, s) = (angle.cos() * scale, angle.sin() * scale);
        let map = |q: Point| {
            let q = if mirror { Point::new(q.x, -q.y) } else { q };
            Point::new(c * q.x - s * q.y + dx, s * q.x + c * q.y - dx / 2.0)
        };
        let moved: Vec<Point> = p.iter().map(|&q| map(q)).collect();
        for name in nonlinear() {
            for topology in [Topology::Closed, Topology::Open { keep_ends: true }] {
                let expected: Vec<Point> = run(&p, name, 2, topology).into_iter().map(map).collect();
                let got = run(&moved, name, 2, topology);
                let size = moved.iter().fold(1.0f64, |m, q| m.max(q.x.abs()).max(q.y.abs()));
                for (g, e) in got.iter().zip(&expected) {
                    prop_assert!((*g - *e).length() <= 1e-9 * size, "{}: {:?} vs {:?}", name, g, e);
                }
            }
        }
    }

    #[test]
    fn bad_or_extreme_input_is_an_error_or_finite_output(
        coords in prop::collection::vec(prop_oneof![
            4 => -1e3..1e3f64, 1 => Just(f64::NAN), 1 => Just(f64::INFINITY),
            1 => Just(1e300), 1 => Just(-1e300), 1 => Just(1e-300), 1 => Just(0.0)], 0..14),
        levels in 0usize..5, closed in any::<bool>()) {
        let p: Vec<Point> = coords.chunks_exact(2).map(|c| Point::new(c[0], c[1])).collect();
        let topology = if closed { Topology::Closed } else { Topology::Open { keep_ends: true } };
        for name in schemes() {
            if let Ok(out) = subdivide(&p, &Scheme::by_name(name).unwrap(), levels, topology, DEFAULT_MAX_POINTS) {
                prop_assert!(out.iter().all(|q| q.is_finite()), "{}: {:?} -> non-finite", name, p);
            }
        }
    }
}

#[test]
fn regular_polygons_stay_tangent_for_twelve_levels() {
    for n in 3..=12 {
        let r = (std::f64::consts::PI / n as f64).cos();
        let centre = Point::new(0.3, -1.7);
        let p: Vec<Point> = (0..n)
            .map(|k| {
                let a = 0.4 + 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                centre + Point::new(a.cos(), a.sin())
            })
            .collect();
        let curve = run(&p, "lian4", 12, Topology::Closed);
        assert!(worst_tangency(&curve, centre, r) <= TANGENCY, "n = {n}");
    }
}

#[test]
fn reversal_gives_the_same_curve_except_for_nasri() {
    let p =
        [Point::new(0.0, 0.0), Point::new(4.0, 0.5), Point::new(5.0, 3.0), Point::new(2.0, 2.0), Point::new(0.5, 4.0)];
    let reversed: Vec<Point> = p.iter().rev().copied().collect();
    for name in schemes() {
        let scheme = Scheme::by_name(name).unwrap();
        // One level moves the last edge's points to the front; a circle-average level's output j sits
        // at refined pair j + (m − 1)/2, so reversed it moves by m, and by 2 more when it starts on the edges.
        let shift = match scheme.param("degree") {
            Some(m) => m as usize + if name == "incircle_spline" { 2 } else { 0 },
            None => scheme.arity() - scheme.vertex_slots(),
        };
        let mut forward = run(&p, name, 1, Topology::Closed);
        forward.rotate_right(shift);
        let backward: Vec<Point> = run(&reversed, name, 1, Topology::Closed).into_iter().rev().collect();
        let same = forward.iter().zip(&backward).all(|(a, b)| (*a - *b).length() < 1e-13);
        assert_eq!(same, name != "nasri", "{name}");
    }
}

#[test]
fn threads_change_nothing_but_speed() {
    use circlecut::{subdivide_with, Options, Threads, PARALLEL_MIN_POINTS};
    let n = PARALLEL_MIN_POINTS / 2 + 123;
    let p: Vec<Point> = (0..n)
        .map(|k| {
            let t = k as f64 / n as f64 * std::f64::consts::TAU;
            Point::new(t.cos() * (1.0 + 0.2 * (7.0 * t).sin()), t.sin() * (1.0 + 0.2 * (5.0 * t).cos()))
        })
        .collect();
    for name in schemes() {
        let scheme = Scheme::by_name(name).unwrap();
        for topology in [Topology::Closed, Topology::Open { keep_ends: true }, Topology::Open { keep_ends: false }] {
            let run =
                |threads| subdivide_with(&p, &scheme, 2, topology, &Options { threads, ..Options::default() }).unwrap();
            let one = run(Threads::Fixed(1));
            assert!(one.len() > PARALLEL_MIN_POINTS);
            assert_eq!(run(Threads::Fixed(2)), one, "{name}");
            assert_eq!(run(Threads::Fixed(3)), one, "{name}");
            assert_eq!(run(Threads::Auto), one, "{name}");
        }
    }
}

/// The largest distance from a vertex of `from` to the polyline `to`, by brute force.
fn one_way(from: &[Point], to: &[Point], closed: bool) -> f64 {
    let edges = if closed { to.len() } else { to.len() - 1 };
    from.iter()
        .map(|&p| {
            (0..edges)
                .map(|k| {
                    let (a, b) = (to[k], to[(k + 1) % to.len()]);
                    let d = b - a;
                    let t = if d.length_squared() > 0.0 {
                        ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    (p - (a + d * t)).length()
                })
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Levels by tolerance (docs/schemes.md §11): the thinned output lies within T of the limit curve
    /// both ways, measured against a level five finer than the one chosen; or the scheme's levels
    /// do not settle on these points, and the call says so. Not `lian3` and `lian3b`, whose levels
    /// settle too slowly for a tolerance on many polygons (their caveats say so).
    #[test]
    fn levels_by_tolerance_lie_within_it_of_the_limit_both_ways(points in polygon(4, 7), closed: bool) {
        let extent = points.iter().fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
        within_tolerance(&points, closed, 0.02 * extent.max(1.0), |level, arity| (level + 5).min(if arity == 3 { 7 } else { 11 }))?;
    }

}

/// A star-shaped polygon of `min .. max` vertices round a circle of radius 10, each radius moved by
/// up to 3 and one vertex in `spike` pushed out by 6: sharp spots among gentle ones.
fn star(min: usize, max: usize, spike: usize) -> impl Strategy<Value = Vec<Point>> {
    prop::collection::vec(-3.0..3.0f64, min..max).prop_map(move |noise| {
        let n = noise.len();
        noise
            .iter()
            .enumerate()
            .map(|(i, &dr)| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = 10.0 + dr + if i % spike == 0 { 6.0 } else { 0.0 };
                Point::new(r * t.cos(), r * t.sin())
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Levels by tolerance span by span (docs/schemes.md §11): on curves of many spans, each refined
    /// only as deep as its own bound needs and joined to spans of other depths, the thinned output
    /// still lies within T of the limit both ways, against a uniform level two finer than the
    /// deepest span.
    #[test]
    fn spans_by_tolerance_lie_within_it_of_the_limit_both_ways(points in star(32, 48, 9), closed: bool) {
        within_tolerance(&points, closed, 0.01, |level, arity| (level + 2).min(if arity == 3 { 6 } else { 9 }))?;
    }

}

/// The property of levels by tolerance: every scheme but lian3 and lian3b smooths `points` within
/// `tolerance` of the limit both ways, measured against the uniform level `deeper(level, arity)`;
/// or its levels do not settle, and the call says so.
fn within_tolerance(
    points: &[Point],
    closed: bool,
    tolerance: f64,
    deeper: impl Fn(usize, usize) -> usize,
) -> Result<(), TestCaseError> {
    use circlecut::{smooth_many, Depth, Error, Goal, Request};
    let topology = if closed { Topology::Closed } else { Topology::Open { keep_ends: true } };
    let request =
        Request::default().with_depth(Depth::Accuracy(Goal { tolerance: Some(tolerance), max_segment: None }));
    for name in schemes().filter(|name| !name.starts_with("lian3")) {
        let scheme = Scheme::by_name(name).unwrap();
        let done = match smooth_many(points, &[0, points.len()], &[closed], &scheme, &request, None) {
            Ok(done) => done,
            Err(Error::Curve { error, .. }) if matches!(*error, Error::NotSettling { .. }) => continue,
            Err(error) => panic!("{name}: {error}"),
        };
        let limit = subdivide(points, &scheme, deeper(done.levels[0], scheme.arity()), topology, usize::MAX).unwrap();
        let there = one_way(&done.coords, &limit, closed);
        let back = one_way(&limit, &done.coords, closed);
        prop_assert!(there <= tolerance && back <= tolerance, "{name}: {there} and {back} over {tolerance}");
    }
    Ok(())
}
