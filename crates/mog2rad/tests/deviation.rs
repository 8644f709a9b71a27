//! `--torus-tolerance` keeps its promise: the largest distance between the
//! true torus and what we write, measured on the output itself, both ways —
//! from dense samples of the true surface to the nearest written primitive,
//! and from samples of the written primitives' visible surface (parts not
//! buried in another primitive) to the true surface. The genworm form's end
//! spheres stick out past the sweep's end planes by design (genworm's rounded
//! ends); samples beyond the end planes are left out, as the format doc says.

mod common;

use common::Prim;
use glam::DVec3;
use std::f64::consts::PI;

struct TrueTorus {
    bend: f64,
    pipe: f64,
    sweep: f64,
}

impl TrueTorus {
    fn point(&self, th: f64, ps: f64) -> DVec3 {
        let e = DVec3::new(th.cos(), th.sin(), 0.0);
        e * (self.bend + self.pipe * ps.cos()) + DVec3::Z * self.pipe * ps.sin()
    }
    /// Distance to the tube, for points between the end planes; `None` beyond them.
    fn distance(&self, x: DVec3) -> Option<f64> {
        let mut th = x.y.atan2(x.x);
        if th < -1e-9 {
            th += 2.0 * PI;
        }
        if th > self.sweep + 1e-9 && self.sweep < 2.0 * PI - 1e-9 {
            return None;
        }
        let rho = (x.x * x.x + x.y * x.y).sqrt();
        Some((((rho - self.bend).powi(2) + x.z * x.z).sqrt() - self.pipe).abs())
    }
}

fn v(r: &[f64], i: usize) -> DVec3 {
    DVec3::new(r[i], r[i + 1], r[i + 2])
}

/// Unsigned distance from `x` to a primitive's surface.
fn dist(p: &Prim, x: DVec3) -> f64 {
    let r = &p.reals;
    match p.typ.as_str() {
        "sphere" => ((x - v(r, 0)).length() - r[3]).abs(),
        "cylinder" => {
            let (p0, p1) = (v(r, 0), v(r, 3));
            let a = p1 - p0;
            let l = a.length();
            let ah = a / l;
            let t = (x - p0).dot(ah);
            let rho = ((x - p0) - ah * t).length();
            let dt = (-t).max(t - l).max(0.0);
            (dt * dt + (rho - r[6]).powi(2)).sqrt()
        }
        "ring" => {
            let (c, n) = (v(r, 0), v(r, 3).normalize());
            let h = (x - c).dot(n);
            let rho = ((x - c) - n * h).length();
            let dr = (rho - r[7]).max(r[6] - rho).max(0.0);
            (h * h + dr * dr).sqrt()
        }
        "polygon" => {
            let pts: Vec<DVec3> = (0..r.len() / 3).map(|i| v(r, 3 * i)).collect();
            let n = mog::geom::newell_normal(&pts).normalize();
            let inside = (0..pts.len()).all(|i| {
                let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
                (b - a).cross(x - a).dot(n) >= 0.0
            });
            if inside {
                return (x - pts[0]).dot(n).abs();
            }
            (0..pts.len())
                .map(|i| {
                    let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
                    let t = ((x - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                    (x - (a + (b - a) * t)).length()
                })
                .fold(f64::INFINITY, f64::min)
        }
        t => panic!("unexpected primitive {t}"),
    }
}

/// True when `x` lies strictly inside the solid of `p` (sphere or cylinder).
fn buried(p: &Prim, x: DVec3) -> bool {
    let r = &p.reals;
    let eps = 1e-9;
    match p.typ.as_str() {
        "sphere" => (x - v(r, 0)).length() < r[3] * (1.0 - eps),
        "cylinder" => {
            let (p0, p1) = (v(r, 0), v(r, 3));
            let a = p1 - p0;
            let l = a.length();
            let t = (x - p0).dot(a / l);
            let rho = ((x - p0) - a / l * t).length();
            t > l * eps && t < l * (1.0 - eps) && rho < r[6] * (1.0 - eps)
        }
        _ => false,
    }
}

/// Points on a primitive's surface.
fn samples(p: &Prim) -> Vec<DVec3> {
    let r = &p.reals;
    let mut out = Vec::new();
    let frame = |a: DVec3| {
        let a = a.normalize();
        let u = a.any_orthonormal_vector();
        (a, u, a.cross(u))
    };
    match p.typ.as_str() {
        "sphere" => {
            for i in 0..=24 {
                let th = PI * i as f64 / 24.0;
                for j in 0..48 {
                    let ph = 2.0 * PI * j as f64 / 48.0;
                    out.push(
                        v(r, 0)
                            + r[3] * DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()),
                    );
                }
            }
        }
        "cylinder" => {
            let (p0, p1) = (v(r, 0), v(r, 3));
            let (_, u, w) = frame(p1 - p0);
            for i in 0..=32 {
                let c = p0 + (p1 - p0) * (i as f64 / 32.0);
                for j in 0..48 {
                    let ph = 2.0 * PI * j as f64 / 48.0;
                    out.push(c + r[6] * (u * ph.cos() + w * ph.sin()));
                }
            }
        }
        "ring" => {
            let (_, u, w) = frame(v(r, 3));
            for i in 0..=8 {
                let rho = r[6] + (r[7] - r[6]) * i as f64 / 8.0;
                for j in 0..48 {
                    let ph = 2.0 * PI * j as f64 / 48.0;
                    out.push(v(r, 0) + rho * (u * ph.cos() + w * ph.sin()));
                }
            }
        }
        "polygon" => {
            let pts: Vec<DVec3> = (0..r.len() / 3).map(|i| v(r, 3 * i)).collect();
            for k in 1..pts.len() - 1 {
                for a in 0..=8 {
                    for b in 0..=8 - a {
                        let (s, t) = (a as f64 / 8.0, b as f64 / 8.0);
                        out.push(pts[0] + (pts[k] - pts[0]) * s + (pts[k + 1] - pts[0]) * t);
                    }
                }
            }
        }
        t => panic!("unexpected primitive {t}"),
    }
    out
}

/// Measured two-way deviation and the header's reported one.
fn measure(t: &TrueTorus, args: &[&str], materials: Option<&str>) -> (f64, f64, usize) {
    let mat = if materials.is_some() { "glass1" } else { "A" };
    let mog = format!(
        "mog 1\nmaterial {mat}\ntorus 0 0 0 0 0 1 1 0 0 {} {} {}\n",
        t.bend,
        t.pipe,
        t.sweep.to_degrees()
    );
    let dir = tempfile::tempdir().unwrap();
    let mut cmd = common::bin();
    cmd.current_dir(dir.path()).args(args);
    if let Some(m) = materials {
        std::fs::write(dir.path().join("m.rad"), m).unwrap();
        cmd.args(["-M", "m.rad"]);
    }
    let out = testkit::run_with_stdin(cmd.arg("-"), Some(mog.as_bytes()));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let reported: f64 = text
        .lines()
        .find_map(|l| l.split("largest deviation ").nth(1))
        .and_then(|s| s.split_whitespace().next())
        .expect("deviation in header")
        .parse()
        .unwrap();
    let prims = common::parse_prims(&text);
    // Bounding spheres, to skip far primitives quickly.
    let bounds: Vec<(DVec3, f64)> = prims
        .iter()
        .map(|p| {
            let s = samples(p);
            let c = s.iter().copied().sum::<DVec3>() / s.len() as f64;
            (c, s.iter().map(|q| (*q - c).length()).fold(0.0, f64::max))
        })
        .collect();
    let mut worst: f64 = 0.0;
    let (nt, np) = (720, 36);
    for i in 0..=nt {
        let th = t.sweep * i as f64 / nt as f64;
        for j in 0..np {
            let x = t.point(th, 2.0 * PI * (j as f64 + 0.5) / np as f64);
            let mut best = f64::INFINITY;
            for (p, (c, rad)) in prims.iter().zip(&bounds) {
                if (x - *c).length() - rad < best {
                    best = best.min(dist(p, x));
                }
            }
            worst = worst.max(best);
        }
    }
    for (k, p) in prims.iter().enumerate() {
        for x in samples(p) {
            if prims
                .iter()
                .enumerate()
                .any(|(o, q)| o != k && buried(q, x))
            {
                continue;
            }
            if let Some(d) = t.distance(x) {
                worst = worst.max(d);
            }
        }
    }
    eprintln!("deviation: args {args:?} faceted {}: measured {worst:.6e}, reported {reported:.6e}, {} primitives", materials.is_some(), prims.len());
    (worst, reported, prims.len())
}

const GLASS: &str = "void glass glass1\n0\n0\n3 .9 .9 .9\n";

#[test]
fn worm_stays_within_each_tolerance() {
    let t = TrueTorus {
        bend: 5.0,
        pipe: 0.1,
        sweep: PI / 2.0,
    };
    let mut last = 0;
    for tol in ["0.05", "0.01", "0.002"] {
        let tv: f64 = tol.parse().unwrap();
        let (measured, reported, n) = measure(&t, &["--torus-tolerance", tol], None);
        assert!(measured <= tv, "tolerance {tol}: measured {measured}");
        assert!(
            reported <= tv && measured >= 0.9 * reported,
            "tolerance {tol}: reported {reported}, measured {measured}"
        );
        assert!(n > last, "finer tolerance, more primitives");
        last = n;
    }
}

#[test]
fn default_step_deviation_is_the_chord_sag() {
    let t = TrueTorus {
        bend: 5.0,
        pipe: 0.1,
        sweep: PI / 2.0,
    };
    let (measured, reported, n) = measure(&t, &[], None);
    assert_eq!(n, 19);
    let sag = 5.0 * (1.0 - 5f64.to_radians().cos());
    assert!((reported - sag).abs() < 1e-12);
    assert!(
        measured <= reported * (1.0 + 1e-9) && measured >= 0.95 * reported,
        "measured {measured}, sag {sag}"
    );
}

#[test]
fn faceted_stays_within_each_tolerance() {
    let t = TrueTorus {
        bend: 1.0,
        pipe: 0.3,
        sweep: PI,
    };
    for tol in ["0.05", "0.01"] {
        let tv: f64 = tol.parse().unwrap();
        let (measured, reported, _) = measure(&t, &["--torus-tolerance", tol], Some(GLASS));
        assert!(
            measured <= reported * (1.0 + 1e-9) && reported <= tv,
            "tolerance {tol}: measured {measured}, reported {reported}"
        );
        assert!(
            measured >= 0.3 * tv,
            "tolerance {tol}: {measured} far below; facets wasted"
        );
    }
}
