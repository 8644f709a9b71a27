//! Helpers shared by the tests that compare our tracer with real rtrace
//! on the same scene text.

#![allow(dead_code)]

use radtrace::run::{self, Config, Quantity};
use radtrace::trace::Options;
use std::path::Path;

/// Our values for `rays` on `scene` (written to `dir/scene.rad`).
pub fn ours(dir: &Path, scene: &str, rays: &str, q: Quantity, opts: Options) -> Vec<f64> {
    let f = dir.join("scene.rad");
    std::fs::write(&f, scene).unwrap();
    let cfg = Config {
        files: vec![f],
        options: opts,
        quantity: q,
        chunk: 64,
        threads: Some(2),
    };
    let mut out = Vec::new();
    run::run(&cfg, &mut rays.as_bytes(), "rays", &mut out).unwrap();
    String::from_utf8(out)
        .unwrap()
        .split_whitespace()
        .map(|w| w.parse().unwrap())
        .collect()
}

/// Real rtrace's values: oconv, then `rtrace -h ARGS`.
pub fn theirs(
    rad: &testkit::Radiance,
    dir: &Path,
    scene: &str,
    rays: &str,
    args: &[&str],
) -> Vec<f64> {
    let f = dir.join("scene.rad");
    std::fs::write(&f, scene).unwrap();
    let oct = rad.run("oconv", &[f.to_str().unwrap()], None);
    let octf = dir.join("scene.oct");
    std::fs::write(&octf, oct).unwrap();
    let mut a: Vec<&str> = vec!["-h"];
    a.extend_from_slice(args);
    a.push(octf.to_str().unwrap());
    rad.run("rtrace", &a, Some(rays.as_bytes()))
        .split_whitespace()
        .map(|w| w.parse().unwrap())
        .collect()
}

/// Asserts the two lists agree within `abs + rel * max(|x|, |y|)`.
pub fn compare(name: &str, a: &[f64], b: &[f64], rel: f64, abs: f64) {
    assert_eq!(a.len(), b.len(), "{name}: value counts differ");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= abs + rel * x.abs().max(y.abs()),
            "{name}: value {i}: ours {x}, rtrace {y}\nours   {a:?}\nrtrace {b:?}"
        );
    }
}
