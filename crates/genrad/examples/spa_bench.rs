//! Accuracy and cost of the IES equations and of our SPA against pvlib's
//! SPA positions (a CSV from `scripts/bench/genrad-spa.py --full`).
//! Run by `scripts/bench/genrad-spa.sh`; prints a markdown table.
//!
//! Altitude errors compare with pvlib's geometric elevation (no refraction:
//! the IES equations have none) and, for SPA, also its apparent elevation;
//! azimuth errors count only sun-up instants below 89 degrees, where the
//! azimuth is well defined.

use genrad::model::{ies_sun, julian_day, Site};
use genrad::spa::{self, Observer};
use std::time::Instant;

struct Row {
    year: i32,
    month: u32,
    day: u32,
    hour: f64,
    obs: Observer,
    e: f64,
    e0: f64,
    az: f64,
}

#[derive(Default)]
struct Err {
    max_alt: f64,
    sum_alt: f64,
    max_az: f64,
    sum_az: f64,
    n_alt: usize,
    n_az: usize,
}

impl Err {
    fn add(&mut self, alt: f64, az: Option<f64>) {
        self.max_alt = self.max_alt.max(alt.abs());
        self.sum_alt += alt.abs();
        self.n_alt += 1;
        if let Some(a) = az {
            self.max_az = self.max_az.max(a);
            self.sum_az += a;
            self.n_az += 1;
        }
    }
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: spa_bench REFERENCE.csv");
    let text = std::fs::read_to_string(&path).expect("read reference");
    let rows: Vec<Row> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("year"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|t| t.parse().unwrap()).collect();
            Row {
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
                az: v[12],
            }
        })
        .collect();
    let mut lats: Vec<f64> = rows.iter().map(|r| r.obs.latitude).collect();
    lats.dedup();
    println!("| latitude | method | max altitude error | mean altitude error | max azimuth error | mean azimuth error | n (sun up) |");
    println!("|---:|---|---:|---:|---:|---:|---:|");
    for lat in &lats {
        let (mut ies, mut ours, mut ours_app) = (Err::default(), Err::default(), Err::default());
        for r in rows.iter().filter(|r| r.obs.latitude == *lat && r.e0 > 0.0) {
            // IES: the thesis's equations at UT (meridian 0), longitude west positive.
            let site = Site {
                latitude: r.obs.latitude,
                longitude: -r.obs.longitude,
                meridian: 0.0,
                height: r.obs.elevation / 1000.0,
            };
            let j = f64::from(julian_day(r.month, r.day, None));
            let s = ies_sun(&site, j, r.hour, false, 0.0).2;
            let ies_az = (s.azimuth.to_degrees() + 180.0).rem_euclid(360.0);
            let az_ok = r.e0 < 89.0;
            ies.add(
                s.altitude.to_degrees() - r.e0,
                az_ok.then(|| angle_diff(ies_az, r.az)),
            );
            let p = spa::position(spa::julian_day(r.year, r.month, r.day, r.hour), &r.obs);
            ours.add(
                p.elevation_geometric - r.e0,
                az_ok.then(|| angle_diff(p.azimuth, r.az)),
            );
            ours_app.add(p.elevation - r.e, None);
        }
        let line = |name: &str, e: &Err| {
            println!(
                "| {lat} | {name} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {} |",
                e.max_alt,
                e.sum_alt / e.n_alt.max(1) as f64,
                e.max_az,
                e.sum_az / e.n_az.max(1) as f64,
                e.n_alt
            );
        };
        line("IES (thesis Eq. 8-12)", &ies);
        line("SPA (ours)", &ours);
        println!(
            "| {lat} | SPA (ours), apparent elevation | {:.3e} | {:.3e} | | | {} |",
            ours_app.max_alt,
            ours_app.sum_alt / ours_app.n_alt.max(1) as f64,
            ours_app.n_alt
        );
    }
    // Cost: every reference instant, repeated until ~0.5 s has passed.
    let time = |f: &dyn Fn(&Row) -> f64| {
        let mut n = 0usize;
        let mut sink = 0.0;
        let t0 = Instant::now();
        while t0.elapsed().as_secs_f64() < 0.5 {
            for r in &rows {
                sink += f(r);
            }
            n += rows.len();
        }
        (t0.elapsed().as_secs_f64() * 1e9 / n as f64, sink)
    };
    let (t_ies, s1) = time(&|r: &Row| {
        let site = Site {
            latitude: r.obs.latitude,
            longitude: -r.obs.longitude,
            meridian: 0.0,
            height: 0.0,
        };
        ies_sun(
            &site,
            f64::from(julian_day(r.month, r.day, None)),
            r.hour,
            false,
            0.0,
        )
        .2
        .altitude
    });
    let (t_spa, s2) = time(&|r: &Row| {
        spa::position(spa::julian_day(r.year, r.month, r.day, r.hour), &r.obs).elevation
    });
    println!();
    println!("| method | time per position | ratio to IES |");
    println!("|---|---:|---:|");
    println!("| IES (thesis Eq. 8-12) | {t_ies:.0} ns | 1 |");
    println!("| SPA (ours) | {t_spa:.0} ns | {:.0} |", t_spa / t_ies);
    eprintln!("({} positions; checksum {:.3})", rows.len(), s1 + s2);
}
