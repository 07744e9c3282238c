//! The golden vectors of `tests/vectors/` (written by `make vectors`), replayed on the Rust API.

use circlecut::{subdivide, Point, Scheme, Topology, DEFAULT_MAX_POINTS};
use serde_json::Value;
use std::path::Path;

/// The contract every implementation meets on the golden vectors.
const RELATIVE: f64 = 1e-12;

fn points(value: &Value) -> Vec<Point> {
    value.as_array().unwrap().iter().map(|p| Point::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap())).collect()
}

#[test]
fn every_scheme_reproduces_its_golden_vectors() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/vectors");
    let mut checked = 0;
    for info in circlecut::registry() {
        let path = dir.join(format!("{}.json", info.name));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let data: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(data["scheme"], info.name);
        for case in data["cases"].as_array().unwrap() {
            let mut scheme = Scheme::by_name(info.name).unwrap();
            for (name, value) in case["params"].as_object().unwrap() {
                scheme = scheme.with_param(name, value.as_f64().unwrap()).unwrap();
            }
            let topology = if case["closed"].as_bool().unwrap() {
                Topology::Closed
            } else {
                Topology::Open { keep_ends: case["keep_ends"].as_bool().unwrap() }
            };
            let input = points(&case["input"]);
            let expected = points(&case["output"]);
            let levels = case["levels"].as_u64().unwrap() as usize;
            let got = subdivide(&input, &scheme, levels, topology, DEFAULT_MAX_POINTS).unwrap();
            assert_eq!(got.len(), expected.len(), "{} {}", info.name, case["name"]);
            let scale = input.iter().fold(1.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
            for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
                assert!(
                    (*g - *e).length() <= RELATIVE * scale,
                    "{} {} point {i}: {g:?} vs {e:?}",
                    info.name,
                    case["name"]
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 10 * 8, "only {checked} cases");
}
