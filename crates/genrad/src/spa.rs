//! NREL's Solar Position Algorithm (Reda and Andreas 2004, NREL/TP-560-34302):
//! the sun's topocentric position to ±0.0003 degrees for the years -2000 to
//! 6000, the accurate alternative to the IES equations of chapter 3.
//!
//! The steps follow the paper's section 3 in order (3.1 time scales through
//! 3.15 azimuth, and appendix A.1 for the equation of time); each is a small
//! function named after what it computes. Angles are degrees unless a name
//! says otherwise, as in the paper. The periodic-term tables are in
//! `spa_tables.rs`.

#[path = "spa_tables.rs"]
mod tables;

use crate::model::{pressure_ratio, Site};
use tables::*;

/// ΔT = TT - UT (seconds) used when none is given: its value around 2024
/// (IERS), good to a second or two for this decade.
pub const DEFAULT_DELTA_T: f64 = 69.2;
/// Air temperature (°C) for the refraction correction when none is known:
/// the paper's and pvlib's 12 °C.
pub const DEFAULT_TEMPERATURE: f64 = 12.0;
/// Mean refraction at sunrise (degrees), the paper's default.
pub const ATMOS_REFRACT: f64 = 0.5667;

/// Where and when, for [`position`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observer {
    /// Latitude, degrees north.
    pub latitude: f64,
    /// Longitude, degrees **east**.
    pub longitude: f64,
    /// Height above sea level, m.
    pub elevation: f64,
    /// Annual mean pressure, mbar, for refraction.
    pub pressure: f64,
    /// Annual mean temperature, °C, for refraction.
    pub temperature: f64,
    /// TT - UT, seconds.
    pub delta_t: f64,
}

/// SPA's answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Position {
    /// Topocentric elevation with refraction (the apparent sun), degrees.
    pub elevation: f64,
    /// Topocentric elevation without refraction, degrees.
    pub elevation_geometric: f64,
    /// Topocentric azimuth, eastward from north, degrees in [0, 360).
    pub azimuth: f64,
    /// Topocentric declination, degrees.
    pub declination: f64,
    /// Equation of time, minutes.
    pub equation_of_time: f64,
    /// Local apparent solar time, hours in [0, 24).
    pub solar_time: f64,
}

impl Position {
    /// The azimuth as the thesis and Radiance measure it: west of south,
    /// in (-180, 180].
    pub fn azimuth_south_west(&self) -> f64 {
        let a = self.azimuth - 180.0;
        if a <= -180.0 {
            a + 360.0
        } else if a > 180.0 {
            a - 360.0
        } else {
            a
        }
    }
}

/// Reduces degrees into [0, 360).
fn limit_degrees(x: f64) -> f64 {
    let r = x.rem_euclid(360.0);
    if r >= 360.0 {
        0.0
    } else {
        r
    }
}

/// 3.1.1: Julian day of a Gregorian calendar date at `hour` UT (may run
/// below 0 or beyond 24: the days roll over).
pub fn julian_day(year: i32, month: u32, day: u32, hour: f64) -> f64 {
    let (mut y, mut m) = (f64::from(year), f64::from(month));
    if m < 3.0 {
        y -= 1.0;
        m += 12.0;
    }
    let d = f64::from(day) + hour / 24.0;
    let jd = (365.25 * (y + 4716.0)).floor() + (30.6001 * (m + 1.0)).floor() + d - 1524.5;
    if jd > 2299160.0 {
        let a = (y / 100.0).floor();
        jd + 2.0 - a + (a / 4.0).floor()
    } else {
        jd
    }
}

/// Σ A cos(B + C x) of one periodic-term table.
fn series(terms: &[[f64; 3]], x: f64) -> f64 {
    terms.iter().map(|t| t[0] * (t[1] + t[2] * x).cos()).sum()
}

/// 3.2.1-3.2.6: a polynomial in the ephemeris millennium of the series.
fn earth_value(tables: &[&[[f64; 3]]], jme: f64) -> f64 {
    tables
        .iter()
        .rev()
        .fold(0.0, |acc, t| acc * jme + series(t, jme))
        / 1e8
}

/// 3.2: earth's heliocentric longitude (degrees).
fn heliocentric_longitude(jme: f64) -> f64 {
    limit_degrees(earth_value(&[&L0, &L1, &L2, &L3, &L4, &L5], jme).to_degrees())
}

/// 3.2.7: earth's heliocentric latitude (degrees).
fn heliocentric_latitude(jme: f64) -> f64 {
    earth_value(&[&B0, &B1], jme).to_degrees()
}

/// 3.2.8: earth's radius vector (AU).
fn radius_vector(jme: f64) -> f64 {
    earth_value(&[&R0, &R1, &R2, &R3, &R4], jme)
}

/// A cubic a + b t + c t² + t³/d.
fn cubic(a: f64, b: f64, c: f64, d: f64, t: f64) -> f64 {
    a + b * t + c * t * t + t * t * t / d
}

/// 3.4: nutation in longitude and obliquity (degrees).
fn nutation(jce: f64) -> (f64, f64) {
    let x = [
        cubic(297.85036, 445267.111480, -0.0019142, 189474.0, jce),
        cubic(357.52772, 35999.050340, -0.0001603, -300000.0, jce),
        cubic(134.96298, 477198.867398, 0.0086972, 56250.0, jce),
        cubic(93.27191, 483202.017538, -0.0036825, 327270.0, jce),
        cubic(125.04452, -1934.136261, 0.0020708, 450000.0, jce),
    ];
    let (mut psi, mut eps) = (0.0, 0.0);
    for (y, abcd) in NUTATION_Y.iter().zip(NUTATION_ABCD.iter()) {
        let arg: f64 = (0..5).map(|j| x[j] * y[j]).sum::<f64>().to_radians();
        psi += (abcd[0] + abcd[1] * jce) * arg.sin();
        eps += (abcd[2] + abcd[3] * jce) * arg.cos();
    }
    (psi / 36e6, eps / 36e6)
}

/// 3.5.1: mean obliquity of the ecliptic (arc seconds).
fn mean_obliquity(jme: f64) -> f64 {
    const C: [f64; 11] = [
        84381.448, -4680.93, -1.55, 1999.25, -51.38, -249.67, -39.05, 7.12, 27.87, 5.79, 2.45,
    ];
    let u = jme / 10.0;
    C.iter().rev().fold(0.0, |acc, c| acc * u + c)
}

/// The sun for an observer at a UT instant (Julian day `jd`).
pub fn position(jd: f64, obs: &Observer) -> Position {
    // 3.1: time scales.
    let jde = jd + obs.delta_t / 86400.0;
    let jc = (jd - 2451545.0) / 36525.0;
    let jce = (jde - 2451545.0) / 36525.0;
    let jme = jce / 10.0;
    // 3.2-3.3: geocentric longitude and latitude.
    let l = heliocentric_longitude(jme);
    let b = heliocentric_latitude(jme);
    let r = radius_vector(jme);
    let theta = limit_degrees(l + 180.0);
    let beta = -b;
    // 3.4-3.6: nutation, obliquity, aberration, apparent longitude.
    let (dpsi, deps) = nutation(jce);
    let eps = mean_obliquity(jme) / 3600.0 + deps;
    let dtau = -20.4898 / (3600.0 * r);
    let lambda = theta + dpsi + dtau;
    // 3.8: apparent sidereal time at Greenwich.
    let nu0 = limit_degrees(
        280.46061837 + 360.98564736629 * (jd - 2451545.0) + 0.000387933 * jc * jc
            - jc * jc * jc / 38710000.0,
    );
    let (er, lr, br) = (eps.to_radians(), lambda.to_radians(), beta.to_radians());
    let nu = nu0 + dpsi * er.cos();
    // 3.9-3.10: geocentric right ascension and declination.
    let alpha = limit_degrees(
        (lr.sin() * er.cos() - br.tan() * er.sin())
            .atan2(lr.cos())
            .to_degrees(),
    );
    let delta = (br.sin() * er.cos() + br.cos() * er.sin() * lr.sin()).asin();
    // 3.11: local hour angle.
    let h = limit_degrees(nu + obs.longitude - alpha).to_radians();
    // 3.12: parallax, topocentric right ascension and declination.
    let xi = (8.794 / (3600.0 * r)).to_radians();
    let phi = obs.latitude.to_radians();
    let u = (0.99664719 * phi.tan()).atan();
    let x = u.cos() + obs.elevation / 6378140.0 * phi.cos();
    let y = 0.99664719 * u.sin() + obs.elevation / 6378140.0 * phi.sin();
    let dalpha = (-x * xi.sin() * h.sin()).atan2(delta.cos() - x * xi.sin() * h.cos());
    let delta_p =
        ((delta.sin() - y * xi.sin()) * dalpha.cos()).atan2(delta.cos() - x * xi.sin() * h.cos());
    // 3.13: topocentric local hour angle.
    let hp = h - dalpha;
    // 3.14: elevation, refraction.
    let e0 = (phi.sin() * delta_p.sin() + phi.cos() * delta_p.cos() * hp.cos())
        .clamp(-1.0, 1.0)
        .asin()
        .to_degrees();
    let de = if e0 >= -(0.26667 + ATMOS_REFRACT) {
        obs.pressure / 1010.0 * 283.0 / (273.0 + obs.temperature) * 1.02
            / (60.0 * (e0 + 10.3 / (e0 + 5.11)).to_radians().tan())
    } else {
        0.0
    };
    // 3.15: azimuth, from the astronomers' (west of south) form.
    let gamma = limit_degrees(
        hp.sin()
            .atan2(hp.cos() * phi.sin() - delta_p.tan() * phi.cos())
            .to_degrees(),
    );
    // A.1: equation of time.
    let m = limit_degrees(
        280.4664567 + 360007.6982779 * jme + 0.03032028 * jme * jme + jme.powi(3) / 49931.0
            - jme.powi(4) / 15300.0
            - jme.powi(5) / 2000000.0,
    );
    let mut eot = 4.0 * (m - 0.0057183 - alpha + dpsi * er.cos());
    // The paper's limit: |E| never exceeds 20 minutes, so wrap by a day.
    while eot > 20.0 {
        eot -= 1440.0;
    }
    while eot < -20.0 {
        eot += 1440.0;
    }
    let ut_hours = (jd + 0.5).fract() * 24.0;
    let solar_time = (ut_hours + obs.longitude / 15.0 + eot / 60.0).rem_euclid(24.0);
    Position {
        elevation: e0 + de,
        elevation_geometric: e0,
        azimuth: limit_degrees(gamma + 180.0),
        declination: delta_p.to_degrees(),
        equation_of_time: eot,
        solar_time,
    }
}

/// The observer at a genrad site (Radiance's west-positive longitude),
/// pressure from Eq. 14/15 and the default temperature and ΔT.
pub fn observer(site: &Site) -> Observer {
    Observer {
        latitude: site.latitude,
        longitude: -site.longitude,
        elevation: site.height * 1000.0,
        pressure: 1013.25 * pressure_ratio(site.height),
        temperature: DEFAULT_TEMPERATURE,
        delta_t: DEFAULT_DELTA_T,
    }
}

/// SPA for genrad's inputs: a date, a clock hour at the site's standard
/// meridian (less daylight saving), or with `solar` an apparent solar time,
/// which is turned into UT with SPA's own equation of time.
pub fn for_site(
    site: &Site,
    year: i32,
    month: u32,
    day: u32,
    hour: f64,
    solar: bool,
    daylight_saving: f64,
) -> Position {
    let obs = observer(site);
    if solar {
        // UT = solar time - longitude - E; E barely changes in a few
        // minutes, so two passes settle it to well under a second.
        let mut ut = hour - obs.longitude / 15.0;
        for _ in 0..3 {
            let e = position(julian_day(year, month, day, ut), &obs).equation_of_time;
            ut = hour - obs.longitude / 15.0 - e / 60.0;
        }
        position(julian_day(year, month, day, ut), &obs)
    } else {
        let ut = hour - daylight_saving + site.meridian / 15.0;
        position(julian_day(year, month, day, ut), &obs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn papers_example() {
        // Reda and Andreas (2004), table A5.1: 17 October 2003, 12:30:30
        // local (UT-7), Golden CO, ΔT 67 s, 820 mbar, 11 °C.
        let obs = Observer {
            latitude: 39.742476,
            longitude: -105.1786,
            elevation: 1830.14,
            pressure: 820.0,
            temperature: 11.0,
            delta_t: 67.0,
        };
        let jd = julian_day(2003, 10, 17, 12.0 + 30.0 / 60.0 + 30.0 / 3600.0 + 7.0);
        assert!((jd - 2452930.312847).abs() < 1e-6, "{jd}");
        let p = position(jd, &obs);
        assert!(
            (90.0 - p.elevation - 50.11162).abs() < 1e-5,
            "zenith {}",
            90.0 - p.elevation
        );
        assert!(
            (p.azimuth - 194.34024).abs() < 1e-5,
            "azimuth {}",
            p.azimuth
        );
        assert!(
            (p.declination - -9.316179).abs() < 1e-5,
            "declination {}",
            p.declination
        );
        assert!(
            (p.equation_of_time - 14.641503).abs() < 1e-4,
            "eot {}",
            p.equation_of_time
        );
    }

    #[test]
    fn azimuth_convention() {
        let p = |a: f64| Position {
            elevation: 0.0,
            elevation_geometric: 0.0,
            azimuth: a,
            declination: 0.0,
            equation_of_time: 0.0,
            solar_time: 0.0,
        };
        assert_eq!(p(180.0).azimuth_south_west(), 0.0);
        assert_eq!(p(270.0).azimuth_south_west(), 90.0);
        assert_eq!(p(90.0).azimuth_south_west(), -90.0);
        assert_eq!(p(0.0).azimuth_south_west(), 180.0);
    }

    #[test]
    fn solar_time_round_trips() {
        let site = Site::PERTH;
        let p = for_site(&site, 2001, 3, 4, 11.0, false, 0.0);
        let q = for_site(&site, 2001, 3, 4, p.solar_time, true, 0.0);
        assert!((p.elevation - q.elevation).abs() < 1e-6 && (p.azimuth - q.azimuth).abs() < 1e-6);
        // Near solar noon the sun is due north at Perth.
        let noon = for_site(&site, 2001, 3, 4, 12.0, true, 0.0);
        assert!(
            (noon.azimuth_south_west().abs() - 180.0).abs() < 0.01,
            "{}",
            noon.azimuth_south_west()
        );
    }
}
