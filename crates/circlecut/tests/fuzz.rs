//! Fuzzing every public entry point with arbitrary input: any float64 bits (NaN, infinities,
//! subnormals, ±0), any counts, ragged offsets, any parameters. What must hold for all of them: no
//! panic, and either a typed error or a finite result; one thread gives what several give.
//!
//! `make test` runs a bounded number of cases (`CIRCLECUT_FUZZ_CASES`, 2000 by default, about a second); `make fuzz`
//! runs many more. A failing case is saved by proptest in `tests/fuzz.proptest-regressions`, which
//! is committed and replayed first on every run: the corpus of inputs that ever failed.

use circlecut::{
    check_points, crossings, level_distance, level_sizes, padded, simplify, subdivide_many, subdivide_reporting,
    subdivide_with, LinearScheme, Options, Padding, Phantom, Point, Scheme, Threads, Topology,
};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    let cases = std::env::var("CIRCLECUT_FUZZ_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(2000);
    ProptestConfig { cases, max_shrink_iters: 2048, ..ProptestConfig::default() }
}

/// A coordinate: most often an ordinary number at some scale, sometimes any float64 at all.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -100.0..100.0f64,
        2 => (-3i32..4).prop_map(f64::from),
        1 => prop::sample::select(vec![0.0, -0.0, 5e-324, -5e-324, 1e-310, 1e-300, 1e300, -1e300, f64::MAX, f64::MIN]),
        1 => (-1.0..1.0f64, -320i32..308).prop_map(|(m, e)| m * 10f64.powi(e)),
        1 => any::<f64>(),
    ]
}

fn points(max: usize) -> impl Strategy<Value = Vec<Point>> {
    prop_oneof![
        3 => prop::collection::vec((coordinate(), coordinate()).prop_map(|(x, y)| Point::new(x, y)), 0..max),
        // Near-collinear runs and repeats: the degenerate cases of every rule.
        1 => (prop::collection::vec((-3i32..4, -3i32..4), 0..max), coordinate()).prop_map(|(cells, tilt)| {
            cells.into_iter().map(|(x, y)| Point::new(f64::from(x), f64::from(y) * tilt.abs().min(1.0))).collect()
        }),
    ]
}

fn topology() -> impl Strategy<Value = Topology> {
    prop_oneof![Just(Topology::Closed), any::<bool>().prop_map(|keep_ends| Topology::Open { keep_ends })]
}

/// A registry scheme with each parameter left at its default or set to any value its range holds
/// (a value out of range is refused, and the default stays), and whether every value asked for was taken.
fn scheme() -> impl Strategy<Value = (Scheme, bool)> {
    let names: Vec<&'static str> = circlecut::registry().iter().map(|info| info.name).collect();
    (prop::sample::select(names), prop::collection::vec(prop::option::of(coordinate()), 2)).prop_map(
        |(name, values)| {
            let mut scheme = Scheme::by_name(name).expect("a registry name");
            let mut in_range = true;
            let params: Vec<&'static str> = scheme.params().iter().map(|(p, _)| *p).collect();
            for (param, value) in params.into_iter().zip(values) {
                if let Some(value) = value {
                    match scheme.with_param(param, value) {
                        Ok(changed) => scheme = changed,
                        Err(_) => in_range = false,
                    }
                }
            }
            (scheme, in_range)
        },
    )
}

fn all_finite(points: &[Point]) -> bool {
    points.iter().all(|p| p.x.is_finite() && p.y.is_finite())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn subdivide_gives_finite_points_or_an_error_and_threads_agree(
        input in points(12),
        (scheme, _) in scheme(),
        levels in 0usize..7,
        topology in topology(),
        max_points in prop_oneof![Just(usize::MAX), 0usize..5000],
    ) {
        let one = Options { max_points, threads: Threads::Fixed(1) };
        let many = Options { max_points, threads: Threads::Fixed(2) };
        match subdivide_with(&input, &scheme, levels, topology, &one) {
            Ok(out) => {
                prop_assert!(all_finite(&out), "{}: non-finite output", scheme.name());
                prop_assert_eq!(Ok(out), subdivide_with(&input, &scheme, levels, topology, &many));
            }
            Err(error) => prop_assert!(subdivide_with(&input, &scheme, levels, topology, &many).is_err(), "{error}"),
        }
    }

    #[test]
    fn subdivide_reporting_fills_exactly_its_buffer_or_refuses(
        input in points(10),
        (scheme, _) in scheme(),
        levels in 0usize..5,
        topology in topology(),
        length in 0usize..400,
        stop_after in 0usize..6,
    ) {
        let mut out = vec![Point::new(f64::NAN, f64::NAN); length];
        let result = subdivide_reporting(&input, &scheme, levels, topology, &Options::default(), &mut out, &|done, _| {
            done < stop_after
        });
        if result.is_ok() {
            prop_assert!(all_finite(&out));
        }
    }

    #[test]
    fn subdivide_many_takes_any_offsets(
        coords in points(20),
        offsets in prop::collection::vec(0usize..24, 0..6),
        closed in prop::collection::vec(any::<bool>(), 0..6),
        keep_ends in any::<bool>(),
        (scheme, _) in scheme(),
        levels in 0usize..5,
    ) {
        let options = Options { max_points: 100_000, threads: Threads::Fixed(1) };
        if let Ok((out, out_offsets)) = subdivide_many(&coords, &offsets, &closed, keep_ends, &scheme, levels, &options) {
            prop_assert!(all_finite(&out));
            prop_assert_eq!(out_offsets.last().copied(), Some(out.len()));
            prop_assert!(out_offsets.windows(2).all(|w| w[0] <= w[1]));
        }
    }

    #[test]
    fn level_sizes_never_overflows(
        (scheme, _) in scheme(),
        n in prop_oneof![0usize..10, Just(usize::MAX), Just(usize::MAX / 2), any::<usize>()],
        levels in prop_oneof![0usize..80, any::<usize>()],
        topology in topology(),
        max_points in any::<usize>(),
    ) {
        if let Ok(sizes) = level_sizes(&scheme, n, levels, topology, max_points) {
            prop_assert_eq!(sizes.len(), levels + 1);
            prop_assert!(sizes.iter().all(|&s| s <= max_points.max(n)));
        }
    }

    #[test]
    fn linear_schemes_from_any_masks_are_refused_or_run(
        arity in 0usize..6,
        masks in prop::collection::vec(prop::collection::vec((any::<i32>(), coordinate()), 0..4), 0..7),
        vertex_slots in prop::option::of(0usize..8),
        input in points(8),
        topology in topology(),
    ) {
        if let Ok(rule) = LinearScheme::new(arity, masks, vertex_slots) {
            let scheme = Scheme::linear("fuzzed", rule);
            if let Ok(out) = subdivide_with(&input, &scheme, 2, topology, &Options { max_points: 10_000, ..Options::default() }) {
                prop_assert!(all_finite(&out));
            }
        }
    }

    #[test]
    fn a_parameter_is_taken_exactly_when_its_range_holds_it(
        (scheme, _) in scheme(),
        pick in 0usize..3,
        other in "[a-z]{0,6}",
        value in coordinate(),
    ) {
        let info = scheme.info().expect("a registry scheme");
        match info.params.get(pick) {
            Some(param) => {
                let changed = scheme.with_param(param.name, value);
                prop_assert_eq!(changed.is_ok(), param.range.contains(value), "{} = {}", param.name, value);
                if let Ok(changed) = changed {
                    prop_assert_eq!(changed.param(param.name), Some(value));
                }
            }
            None => {
                let known = info.params.iter().any(|p| p.name == other);
                prop_assert_eq!(scheme.with_param(&other, value).is_ok(), known && info.params.iter().any(|p| p.name == other && p.range.contains(value)));
            }
        }
    }

    #[test]
    fn measures_of_curves_take_anything(
        coarse in points(10),
        fine in points(30),
        arity in 0usize..5,
        closed in any::<bool>(),
        offset in 0usize..4,
        tolerance in coordinate(),
    ) {
        if let Ok(distance) = level_distance(&coarse, &fine, arity, closed, offset) {
            prop_assert!(distance >= 0.0 && distance.is_finite(), "{distance}");
        }
        if let Ok(kept) = simplify(&fine, tolerance, closed) {
            prop_assert!(kept.windows(2).all(|w| w[0] < w[1]) && kept.iter().all(|&i| i < fine.len()));
        }
        let _ = check_points(&coarse, Topology::Open { keep_ends: true });
    }

    #[test]
    fn crossings_take_any_offsets(
        coords in points(24),
        offsets in prop::collection::vec(0usize..26, 0..6),
        closed in prop::collection::vec(any::<bool>(), 0..6),
        groups in prop::collection::vec(0u64..3, 0..6),
    ) {
        if let Ok(pairs) = crossings(&coords, &offsets, &closed, &groups) {
            let curves = offsets.len().saturating_sub(1);
            prop_assert!(pairs.iter().all(|&(a, b)| a <= b && b < curves));
        }
    }

    #[test]
    fn padding_takes_any_polygon(input in points(8), topology in topology(), before in 0usize..4, after in 0usize..4) {
        for phantom in [Phantom::Straight, Phantom::Mirror] {
            if let Ok(ext) = padded(&input, topology, Padding { before, after }, phantom) {
                prop_assert_eq!(ext.len(), input.len() + before + after);
            }
        }
    }
}
