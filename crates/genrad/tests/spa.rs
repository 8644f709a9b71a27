//! Our SPA against pvlib's (a published implementation of the same NREL
//! algorithm): the checked-in reference (`tests/data/spa-pvlib.csv`, made by
//! `scripts/bench/genrad-spa.py --test`) and, when pvlib is installed, a
//! live run. A missing pvlib fails the test unless `RADIANCE_SKIP=1` (never
//! under `CI=true`).
//!
//! Tolerance: 1e-6 degrees. Both sides evaluate the same series in double
//! precision, so they agree to rounding (observed: a few 1e-9 degrees).

use genrad::spa::{self, Observer};

const TOL_DEG: f64 = 1e-6;

struct Ref {
    year: i32,
    month: u32,
    day: u32,
    hour: f64,
    obs: Observer,
    e: f64,
    e0: f64,
    azimuth: f64,
    eot: f64,
}

fn reference() -> Vec<Ref> {
    let path = testkit::workspace_root().join("crates/genrad/tests/data/spa-pvlib.csv");
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("year"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|t| t.parse().unwrap()).collect();
            Ref {
                year: v[0] as i32,
                month: v[1] as u32,
                day: v[2] as u32,
                hour: v[3],
                obs: Observer {
                    latitude: v[4],
                    longitude: v[5],
                    elevation: v[6],
                    pressure: v[7],
                    temperature: v[8],
                    delta_t: v[9],
                },
                e: v[10],
                e0: v[11],
                azimuth: v[12],
                eot: v[13],
            }
        })
        .collect()
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

fn check(r: &Ref, e: f64, e0: f64, az: f64, eot: f64) {
    let p = spa::position(spa::julian_day(r.year, r.month, r.day, r.hour), &r.obs);
    let what = format!(
        "{}-{}-{} {}h at {} {}",
        r.year, r.month, r.day, r.hour, r.obs.latitude, r.obs.longitude
    );
    assert!(
        (p.elevation - e).abs() < TOL_DEG,
        "{what}: elevation {} vs pvlib {e}",
        p.elevation
    );
    assert!(
        (p.elevation_geometric - e0).abs() < TOL_DEG,
        "{what}: geometric elevation {} vs pvlib {e0}",
        p.elevation_geometric
    );
    // The azimuth is undefined at the zenith; no reference point is within 0.1 degree of it.
    assert!(
        angle_diff(p.azimuth, az) < TOL_DEG,
        "{what}: azimuth {} vs pvlib {az}",
        p.azimuth
    );
    assert!(
        (p.equation_of_time - eot).abs() < 1e-5,
        "{what}: equation of time {} vs pvlib {eot}",
        p.equation_of_time
    );
}

#[test]
fn spa_equals_pvlib_reference() {
    let refs = reference();
    assert_eq!(refs.len(), 7 * 25 * 6);
    for r in &refs {
        check(r, r.e, r.e0, r.azimuth, r.eot);
    }
}

#[test]
fn spa_equals_pvlib_live() {
    let python = testkit::workspace_root().join(".venv/bin/python");
    let has_pvlib = std::process::Command::new(&python)
        .args(["-c", "import pvlib"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !has_pvlib {
        // As for real Radiance: a skip note would be swallowed by the
        // harness, so only an explicit RADIANCE_SKIP=1 (never under CI)
        // skips the reference comparisons.
        if testkit::in_ci() || !testkit::skip_requested() {
            panic!(
                "pvlib not importable by {}: run scripts/test, which installs it (or set RADIANCE_SKIP=1 to skip the comparisons with the references)",
                python.display()
            );
        }
        eprintln!("note: pvlib not installed; live SPA comparison skipped (RADIANCE_SKIP=1)");
        return;
    }
    // Every 37th reference instant, recomputed by pvlib now.
    let refs: Vec<Ref> = reference().into_iter().step_by(37).collect();
    let input: String = refs
        .iter()
        .map(|r| {
            format!(
                "{} {} {} {} {} {} {} {} {} {}\n",
                r.year,
                r.month,
                r.day,
                r.hour,
                r.obs.latitude,
                r.obs.longitude,
                r.obs.elevation,
                r.obs.pressure,
                r.obs.temperature,
                r.obs.delta_t
            )
        })
        .collect();
    let script = testkit::workspace_root().join("scripts/bench/genrad-spa.py");
    let mut cmd = std::process::Command::new(&python);
    cmd.arg(&script).arg("--points");
    let out = testkit::run_with_stdin(&mut cmd, Some(input.as_bytes()));
    assert!(
        out.status.success(),
        "pvlib run failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), refs.len());
    for (r, l) in refs.iter().zip(lines) {
        let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
        check(r, v[0], v[1], v[2], v[3]);
    }
}

#[test]
fn ies_is_within_a_degree_of_spa_at_perth() {
    // The thesis's equations against the accurate sun, daylight hours of a
    // year at Perth: the IES fit is good to about a degree (measured in
    // docs/benchmarks.md).
    let site = genrad::model::Site::PERTH;
    let mut worst: f64 = 0.0;
    for month in 1..=12 {
        for day in [1, 15] {
            for hour in 7..=17 {
                let j = f64::from(genrad::model::julian_day(month, day, None));
                let ies = genrad::model::ies_sun(&site, j, f64::from(hour), false, 0.0).2;
                let p = spa::for_site(&site, 2001, month, day, f64::from(hour), false, 0.0);
                if p.elevation_geometric > 5.0 {
                    worst = worst.max((ies.altitude.to_degrees() - p.elevation_geometric).abs());
                }
            }
        }
    }
    assert!(
        worst < 1.0 && worst > 0.01,
        "worst IES altitude error {worst} degrees"
    );
}
