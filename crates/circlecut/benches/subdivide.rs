//! The Rust API on the workloads of `bench/run.py` (run by `make bench`; `cargo bench -p circlecut`).

use circlecut::{subdivide_many, subdivide_with, Options, Point, Scheme, Threads, Topology};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use std::hint::black_box;

fn ring(n: usize) -> Vec<Point> {
    (0..n)
        .map(|k| {
            let t = k as f64 / n as f64 * std::f64::consts::TAU;
            let r = 1.0 + 0.1 * (7.0 * t).sin();
            Point::new(r * t.cos(), r * t.sin())
        })
        .collect()
}

fn octagons(m: usize) -> (Vec<Point>, Vec<usize>) {
    let mut coords = Vec::with_capacity(8 * m);
    for i in 0..m {
        let (cx, cy, s) = ((i % 1000) as f64 * 3.0, (i / 1000) as f64 * 3.0, 0.5 + (i % 7) as f64 * 0.2);
        for k in 0..8 {
            let t = k as f64 / 8.0 * std::f64::consts::TAU;
            coords.push(Point::new(cx + s * t.cos(), cy + s * t.sin()));
        }
    }
    (coords, (0..=m).map(|i| 8 * i).collect())
}

fn workloads(c: &mut Criterion) {
    let a = ring(1_000_000);
    let (b, offsets) = octagons(100_000);
    let mut group = c.benchmark_group("circlecut");
    group.sample_size(10);
    for name in ["chaikin", "lian4"] {
        let scheme = Scheme::by_name(name).unwrap_or_else(|e| panic!("{e}"));
        for threads in [1, 2] {
            let options = Options { threads: Threads::Fixed(threads), ..Options::default() };
            for levels in [1usize, 5] {
                group.throughput(Throughput::Elements((a.len() << levels) as u64));
                group.bench_function(format!("(a) {name} {levels} levels, {threads} thread(s)"), |bench| {
                    bench.iter_batched(
                        || (),
                        |_| black_box(subdivide_with(&a, &scheme, levels, Topology::Closed, &options)),
                        BatchSize::PerIteration,
                    )
                });
            }
            group.throughput(Throughput::Elements((b.len() * 8) as u64));
            group.bench_function(format!("(b) {name} batch 3 levels, {threads} thread(s)"), |bench| {
                bench.iter(|| black_box(subdivide_many(&b, &offsets, &[true], true, &scheme, 3, &options)))
            });
        }
    }
    // The point-normal schemes beside lian4 (target: at most twice its time per output point).
    for name in ["circle_spline", "incircle_spline"] {
        let scheme = Scheme::by_name(name).unwrap_or_else(|e| panic!("{e}"));
        let options = Options { threads: Threads::Fixed(1), ..Options::default() };
        group.throughput(Throughput::Elements((a.len() << 5) as u64));
        group.bench_function(format!("(a) {name} 5 levels, 1 thread(s)"), |bench| {
            bench.iter(|| black_box(subdivide_with(&a, &scheme, 5, Topology::Closed, &options)))
        });
    }
    group.finish();
}

criterion_group!(benches, workloads);
criterion_main!(benches);
