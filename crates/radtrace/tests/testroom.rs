//! The thesis's test room (section 7.2.1) and a sunlit variant against
//! converged rtrace references made once by scripts/bench/render-reference.sh
//! (the command is in each .ref's header). Debug builds are slow, so this
//! checks every fourth sensor at -ab 8 -ad 1024; the full 64-sensor check at
//! the 2 % target runs in release from scripts/bench/render-check.sh.
//!
//! The same checks run with the irradiance cache (-aa 0.2).
//!
//! Tolerances from the sampling noise: at -ad 1024 our estimate of one
//! sensor has a standard error of about 1.5 % (measured between seeds), the
//! reference about 0.6 %: the RMS over 16 sensors should be near 1.6 %, and
//! 3 % allows for a bad draw; no single sensor may be off by 6 % (3.7 sigma).

use radtrace::run::{self, Config, Quantity};
use radtrace::trace::Options;
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn check(scene: &str, options: Options) {
    let reference = std::fs::read_to_string(data(&format!("{scene}.ref")))
        .expect("reference file (scripts/bench/render-reference.sh)");
    let header: Vec<&str> = reference.lines().filter(|l| l.starts_with('#')).collect();
    let refv: Vec<f64> = reference
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.trim().parse().unwrap())
        .collect();
    let pts = std::fs::read_to_string(data(&format!("{scene}.pts"))).unwrap();
    assert_eq!(refv.len(), pts.lines().count());
    let picked: Vec<usize> = (0..refv.len()).step_by(4).collect();
    let rays: String = picked
        .iter()
        .map(|&i| format!("{}\n", pts.lines().nth(i).unwrap()))
        .collect();
    let cfg = Config {
        files: vec![data(&format!("{scene}.rad"))],
        options,
        quantity: Quantity::Lux,
        chunk: 64,
        threads: None,
    };
    let mut out = Vec::new();
    run::run(&cfg, &mut rays.as_bytes(), "rays", &mut out).unwrap();
    let ours: Vec<f64> = String::from_utf8(out)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    let mut sum = 0.0;
    for (k, &i) in picked.iter().enumerate() {
        let d = ours[k] / refv[i] - 1.0;
        assert!(
            d.abs() < 0.06,
            "{scene} sensor {i}: ours {} lux, rtrace {} lux ({:+.1} %)\n{}",
            ours[k],
            refv[i],
            100.0 * d,
            header.join("\n")
        );
        sum += d * d;
    }
    let rms = (sum / picked.len() as f64).sqrt();
    assert!(
        rms < 0.03,
        "{scene}: RMS relative difference {:.2} % over {} sensors\n{}",
        100.0 * rms,
        picked.len(),
        header.join("\n")
    );
}

fn with_raypath() {
    // skybright.cal: pyradiance's copy, which the reference used; the
    // project's own (libraries/, genrad's) only if that is absent.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let py = root.join(".venv/lib/python3.11/site-packages/pyradiance/lib");
    let path = format!(".:{}:{}", py.display(), root.join("libraries").display());
    std::env::set_var("RAYPATH", path);
}

fn monte_carlo() -> Options {
    Options {
        ab: 8,
        ad: 1024,
        ..Options::default()
    }
}

/// The irradiance cache at rtrace's settings for about 1.5 % (measured in
/// release on all 64 sensors: test room 0.9 %, sunlit room 1.6 % RMS):
/// the same tolerances hold, and its bias (under 1.5 % mean) fits inside
/// them.
fn cached() -> Options {
    Options {
        ab: 8,
        ad: 256,
        as_: 128,
        aa: 0.2,
        ..Options::default()
    }
}

#[test]
fn test_room_under_the_perth_sky_matches_rtrace() {
    with_raypath();
    check("testroom", monte_carlo());
}

#[test]
fn sunlit_room_matches_rtrace() {
    with_raypath();
    check("sunroom", monte_carlo());
}

#[test]
fn test_room_with_the_irradiance_cache_matches_rtrace() {
    with_raypath();
    check("testroom", cached());
}

#[test]
fn sunlit_room_with_the_irradiance_cache_matches_rtrace() {
    with_raypath();
    check("sunroom", cached());
}
