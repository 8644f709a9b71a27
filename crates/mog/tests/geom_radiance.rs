//! The geometry checked against real Radiance (pyradiance's `oconv` and
//! `rtrace`): our planarity test warns exactly where `oconv` warns, and a
//! keyholed face renders with its holes open and its material closed.

use glam::DVec3;
use mog::geom;
use mog::Polygon;
use std::fmt::Write;

/// A deterministic stream of numbers in [0, 1) (a 64-bit LCG), so the test
/// is the same every run without a dependency.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn rad_polygon(out: &mut String, name: &str, pts: &[DVec3]) {
    write!(out, "m polygon {name}\n0\n0\n{}\n", pts.len() * 3).unwrap();
    for p in pts {
        writeln!(out, "{} {} {}", p.x, p.y, p.z).unwrap();
    }
}

#[test]
fn planarity_matches_oconv_warnings() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let mut rng = Lcg(12345);
    let mut text = String::from("void plastic m\n0\n0\n5 .5 .5 .5 0 0\n");
    let mut expect = Vec::new();
    for i in 0..400 {
        // Planes through the origin (absolute test), offset planes
        // (relative test), tilted ones; deviations spread around 1e-5 of
        // whichever measure applies, so many cases sit near the threshold.
        let offset = [0.0, 3e-6, 0.5, 10.0, 1234.5][i % 5];
        let scale = [1.0, 10.0, 0.01][i / 5 % 3];
        let dev = 10f64.powf(-7.0 + 3.0 * rng.next()) * if offset > 1e-5 { offset } else { 1.0 };
        let n = 4 + (i % 4);
        let tilt = rng.next() * 0.5;
        let pts: Vec<DVec3> = (0..n)
            .map(|k| {
                let a = k as f64 / n as f64 * std::f64::consts::TAU;
                let (x, y) = (scale * a.cos(), scale * a.sin());
                let z = offset + tilt * x + if k == n / 2 { dev } else { 0.0 };
                DVec3::new(x, y, z)
            })
            .collect();
        let name = format!("p{i}");
        rad_polygon(&mut text, &name, &pts);
        expect.push((
            name,
            geom::is_planar_for_radiance(&pts),
            geom::nonplanarity(&pts),
        ));
    }
    let out = testkit::run_with_stdin(rad.cmd("oconv").arg("-"), Some(text.as_bytes()));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    let mut planar = 0;
    for (name, ours, value) in &expect {
        let theirs = !stderr.contains(&format!("non-planar vertex for polygon \"{name}\"\n"));
        assert_eq!(
            *ours, theirs,
            "{name}: nonplanarity {value}, oconv says planar={theirs}"
        );
        planar += *ours as usize;
    }
    // The cases straddle the threshold: both answers occur often.
    assert!(planar > 50 && planar < 350, "{planar} of 400 planar");
}

#[test]
fn keyholed_faces_render_with_open_holes() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let sq = |x: f64, y: f64, s: f64| {
        vec![
            DVec3::new(x, y, 0.0),
            DVec3::new(x + s, y, 0.0),
            DVec3::new(x + s, y + s, 0.0),
            DVec3::new(x, y + s, 0.0),
        ]
    };
    let face = Polygon {
        outer: sq(0.0, 0.0, 10.0),
        holes: vec![sq(1.0, 1.0, 2.0), sq(6.0, 1.0, 3.0), sq(2.0, 6.0, 2.5)],
    };
    let ring = geom::keyhole(&face).unwrap();
    let mut text = String::from("void plastic m\n0\n0\n5 .5 .5 .5 0 0\n");
    rad_polygon(&mut text, "keyhole", &ring);
    let dir = tempfile::tempdir().unwrap();
    let rad_file = dir.path().join("k.rad");
    std::fs::write(&rad_file, &text).unwrap();
    let oct = rad.cmd("oconv").arg(&rad_file).output().unwrap();
    assert!(
        oct.status.success() && oct.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&oct.stderr)
    );
    let oct_file = dir.path().join("k.oct");
    std::fs::write(&oct_file, &oct.stdout).unwrap();
    // Rays straight down on a 0.25 grid (off the edges): a hit exactly where
    // the punched face has material.
    let mut rays = String::new();
    let mut want = Vec::new();
    for i in 0..40 {
        for j in 0..40 {
            let (x, y) = (0.125 + 0.25 * i as f64, 0.125 + 0.25 * j as f64);
            writeln!(rays, "{x} {y} 1 0 0 -1").unwrap();
            want.push(
                geom::point_in_polygon(&face, DVec3::new(x, y, 0.0)) == geom::Containment::Inside,
            );
        }
    }
    let got = rad.run(
        "rtrace",
        &["-h", "-oL", oct_file.to_str().unwrap()],
        Some(rays.as_bytes()),
    );
    let hits: Vec<bool> = got
        .lines()
        .map(|l| l.trim().parse::<f64>().unwrap() < 2.0)
        .collect();
    assert_eq!(hits.len(), want.len());
    let wrong = hits.iter().zip(&want).filter(|(a, b)| a != b).count();
    assert_eq!(wrong, 0, "{wrong} of {} rays disagree", want.len());
    assert!(
        want.iter().filter(|&&w| !w).count() > 100,
        "the holes are sampled"
    );
}
