//! The irradiance cache (-aa > 0) against answers known exactly, and its
//! determinism.

use radtrace::run::{self, Config, Quantity};
use radtrace::trace::Options;
use std::path::Path;

/// A closed 4 x 4 x 3 m box, every wall diffuse with reflectance 0.5.
const BOX: &str = testkit::CLOSED_BOX;

const POINTS: &str = "2 2 0.85 0 0 1\n1 1 0.85 0 0 1\n3.9 2 1 -1 0 0\n0.5 3 2.5 0 0 -1\n";

fn irradiance(dir: &Path, opts: Options, threads: usize) -> Vec<f64> {
    let f = dir.join("box.rad");
    std::fs::write(&f, BOX).unwrap();
    let cfg = Config {
        files: vec![f],
        options: opts,
        quantity: Quantity::Irradiance,
        chunk: 64,
        threads: Some(threads),
    };
    let mut out = Vec::new();
    run::run(&cfg, &mut POINTS.as_bytes(), "points", &mut out).unwrap();
    String::from_utf8(out)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
        .collect()
}

fn furnace(aa: f64) -> Options {
    Options {
        ab: 3,
        ad: 128,
        as_: 64,
        aa,
        av: glam::DVec3::ONE,
        ..Options::default()
    }
}

/// With no light but the ambient value 1 after three bounces, every
/// point of the closed box receives pi 0.5^3 whatever the geometry. Pure
/// Monte Carlo gets it to rounding; the cache's records all hold that
/// value too, and only its gradients, extrapolating from a hemisphere
/// that does not quite reach the horizon, move it: rtrace's own cache is
/// off by 0.9 to 3.9 % on the first three points at -ad 256 (its figures
/// 0.3892, 0.3825, 0.3775 against 0.3927), so 4.5 % is the bound.
#[test]
fn furnace_box_gives_the_analytic_irradiance() {
    let dir = tempfile::tempdir().unwrap();
    let exact = std::f64::consts::PI * 0.125;
    for v in irradiance(dir.path(), furnace(0.0), 2) {
        assert!((v - exact).abs() < 1e-12 * exact, "Monte Carlo {v}");
    }
    let cached = irradiance(dir.path(), furnace(0.1), 2);
    let mut sum = 0.0;
    for &v in &cached {
        let d = v / exact - 1.0;
        assert!(
            d.abs() < 0.045,
            "cache {v} against {exact} ({:+.2} %)",
            100.0 * d
        );
        sum += d * d;
    }
    let rms = (sum / cached.len() as f64).sqrt();
    assert!(rms < 0.03, "RMS {:.2} %", 100.0 * rms);
}

/// Fewer divisions than the furnace test: determinism does not need
/// accuracy, and four runs in a debug build should stay quick.
fn small() -> Options {
    Options {
        ad: 64,
        as_: 16,
        ..furnace(0.2)
    }
}

#[test]
fn the_cache_gives_the_same_output_for_any_thread_count_and_run() {
    let dir = tempfile::tempdir().unwrap();
    let a = irradiance(dir.path(), small(), 1);
    let b = irradiance(dir.path(), small(), 2);
    let c = irradiance(dir.path(), small(), 3);
    let d = irradiance(dir.path(), small(), 2);
    assert_eq!(a, b);
    assert_eq!(a, c);
    assert_eq!(b, d);
}

#[test]
fn batches_through_the_library_are_deterministic_and_fill_the_cache() {
    use glam::DVec3;
    use radtrace::renderer::Query;
    let prims = radscene::parse_str(BOX, "box.rad").unwrap();
    let run = || {
        let r = radtrace::Renderer::new(&prims, small()).unwrap();
        let q = |i: u64, x: f64| Query {
            irradiance: true,
            org: DVec3::new(x, 2.0, 0.85),
            dir: DVec3::Z,
            pixel: i,
            sample: 0,
        };
        let first = r.trace_batch(&[q(0, 2.0)]);
        let made = r.cache().unwrap().len();
        assert!(made > 0, "no records");
        let rest = r.trace_batch(&[q(1, 2.1), q(2, 1.0), q(3, 3.0)]);
        let v: Vec<f64> = first
            .into_iter()
            .chain(rest)
            .map(|v| v.unwrap().x)
            .collect();
        (v, made, r.cache().unwrap().len())
    };
    let (a, made_a, total_a) = run();
    let (b, made_b, total_b) = run();
    assert_eq!(a, b);
    assert_eq!((made_a, total_a), (made_b, total_b));
    assert!(total_a >= made_a);
}

/// Within one batch, the rays of a lane see each other's records: sixteen
/// neighbouring points in one lane make a fraction of the records the
/// same points make in sixteen lanes of one (where none sees another's).
#[test]
fn rays_of_a_lane_share_their_records() {
    use glam::DVec3;
    use radtrace::renderer::Query;
    let prims = radscene::parse_str(BOX, "box.rad").unwrap();
    let qs: Vec<Query> = (0..16)
        .map(|i| Query {
            irradiance: true,
            org: DVec3::new(1.5 + 0.05 * i as f64, 2.0, 0.85),
            dir: DVec3::Z,
            pixel: i,
            sample: 0,
        })
        .collect();
    let made = |lanes: usize| {
        let opts = Options { ab: 2, ..small() };
        let mut r = radtrace::Renderer::new(&prims, opts).unwrap();
        r.set_lanes(lanes);
        let v: Vec<f64> = r
            .trace_batch(&qs)
            .into_iter()
            .map(|v| v.unwrap().x)
            .collect();
        (r.cache().unwrap().len(), v)
    };
    let (shared, a) = made(1);
    let (alone, b) = made(16);
    assert!(
        shared * 4 < alone,
        "one lane made {shared} records, sixteen made {alone}"
    );
    // Both estimate the same irradiance (the furnace's pi 0.5^2 at -ab 2).
    let exact = std::f64::consts::PI * 0.25;
    for v in a.iter().chain(&b) {
        assert!((v / exact - 1.0).abs() < 0.06, "{v} against {exact}");
    }
}
