//! The local daylight model of chapter 3: the IES sun position and
//! extraterrestrial irradiance, Kasten's air mass, Navvab's extinction and
//! Kittler's split into direct and diffuse horizontal irradiance.
//!
//! Every equation is one function named after it, taking and returning
//! radians, decimal hours and W/m², so that each can be checked against the
//! thesis on its own. Angles follow the thesis and Radiance: latitude north
//! positive, longitude and standard meridian west positive, azimuth west of
//! south. [`evaluate`] strings them together the way the original `genrad`
//! did (integer day of the year, the clock hour as given).
//!
//! The equations are used as printed, including their approximations (the
//! declination's period of 368 days, the 1350 W/m² solar constant), because
//! reproducing the thesis is the point; `spa` offers the accurate sun.

use std::f64::consts::PI;

/// The solar constant of the IES (1993) used by Eq. 13, in W/m².
pub const SOLAR_CONSTANT: f64 = 1350.0;

/// Cumulative days before each month in a common year.
const MONTH_START: [u32; 12] = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];

/// True for a Gregorian leap year.
pub fn is_leap_year(year: i32) -> bool {
    (year % 4 == 0 && year % 100 != 0) || year % 400 == 0
}

/// Days in `month` (1-12); February has 29 only when `year` is a leap year.
pub fn days_in_month(month: u32, year: Option<i32>) -> u32 {
    match month {
        2 if year.is_some_and(is_leap_year) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// The "Julian date" of the thesis: the day of the year, 1 on 1 January.
///
/// Without a year the common-year calendar is used (as gensky does); with a
/// leap year, days after February count the 29th. The caller validates
/// `month` and `day` (see [`check_date`]).
pub fn julian_day(month: u32, day: u32, year: Option<i32>) -> u32 {
    let leap = u32::from(month > 2 && year.is_some_and(is_leap_year));
    MONTH_START[(month.clamp(1, 12) - 1) as usize] + day + leap
}

/// Checks a calendar date: month 1-12, day within the month. 29 February
/// is only a date with a leap `year`.
pub fn check_date(month: u32, day: u32, year: Option<i32>) -> Result<(), String> {
    if !(1..=12).contains(&month) {
        return Err(format!("month '{month}' out of range, expected 1 to 12"));
    }
    let n = days_in_month(month, year);
    if day < 1 || day > n {
        if month == 2 && day == 29 {
            return Err(match year {
                None => "29 February needs '-y YEAR' naming a leap year".to_string(),
                Some(y) => format!("29 February does not exist in {y}, which is not a leap year"),
            });
        }
        return Err(format!(
            "day '{day}' out of range for month {month}, expected 1 to {n}"
        ));
    }
    Ok(())
}

/// Equation 8 (Lamm 1981): the equation of time in decimal hours.
pub fn equation_of_time(j: f64) -> f64 {
    0.170 * (4.0 * PI * (j - 80.0) / 373.0).sin() - 0.129 * (2.0 * PI * (j - 8.0) / 355.0).sin()
}

/// Equation 9: solar time (decimal hours) from local clock time `t_l`, the
/// equation of time `et`, standard meridian `sm` and longitude `l` (radians,
/// west positive) and the daylight saving correction `t_d` (hours).
///
/// The meridian-longitude difference is taken modulo a full turn into
/// (-π, π], so a site just across the date line from its meridian
/// (longitude 179 W on meridian 180 E) is 4 minutes off, not 24 hours.
pub fn solar_time(t_l: f64, et: f64, sm: f64, l: f64, t_d: f64) -> f64 {
    t_l + et + 12.0 * wrap_pi(sm - l) / PI - t_d
}

/// An angle reduced into (-π, π].
fn wrap_pi(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r > PI {
        r - 2.0 * PI
    } else {
        r
    }
}

/// Equation 10 (IES 1993): solar declination in radians for day `j`.
pub fn declination(j: f64) -> f64 {
    0.4093 * (2.0 * PI * (j - 81.0) / 368.0).sin()
}

/// Equation 11 (CIE 1990): solar altitude (radians) from latitude `l`,
/// declination `d` (radians) and solar time `t_s` (hours).
///
/// The sine is clamped to [-1, 1] so rounding at the poles cannot give NaN.
pub fn altitude(l: f64, d: f64, t_s: f64) -> f64 {
    let h = PI * t_s / 12.0;
    (l.sin() * d.sin() - l.cos() * d.cos() * h.cos())
        .clamp(-1.0, 1.0)
        .asin()
}

/// Equation 12 (IES 1993): solar azimuth (radians, west of south positive).
///
/// The thesis's arctangent of a quotient is taken as the two-argument
/// arctangent of its numerator and denominator, which puts the sun in the
/// right quadrant; at the poles (both zero) it is 0, south.
pub fn azimuth(l: f64, d: f64, t_s: f64) -> f64 {
    let h = PI * t_s / 12.0;
    let y = -(d.cos() * h.sin());
    let x = -(l.cos() * d.sin() + l.sin() * d.cos() * h.cos());
    if y == 0.0 && x == 0.0 {
        0.0
    } else {
        y.atan2(x)
    }
}

/// Equation 13 (IES 1993): extraterrestrial irradiance (W/m²) on day `j`.
pub fn extraterrestrial(j: f64) -> f64 {
    SOLAR_CONSTANT * (1.0 + 0.034 * (2.0 * PI * (j - 2.0) / 365.0).cos())
}

/// Equations 14 and 15 (Kasten 1989): the ratio of the site's mean pressure
/// to that at sea level for a height `h` in km.
pub fn pressure_ratio(h: f64) -> f64 {
    if h < 4.0 {
        1.0 - h / 10.0
    } else {
        (-0.1174 * h - 0.0017 * h * h).exp()
    }
}

/// Equation 16 (Kasten 1989): relative optical air mass for the pressure
/// ratio `p` and solar altitude `s_a` (radians).
///
/// Kasten's term `(degrees + 6.07995)^-1.6364` is singular at -6.08 degrees
/// and undefined below. The formula is fitted for the sun above the
/// horizon, and the model gives no light below it, so the altitude is
/// clamped to [0, π/2]: below the horizon the air mass is the horizon's
/// (about 37.9 p), finite and continuous through sunrise.
pub fn air_mass(p: f64, s_a: f64) -> f64 {
    let s = s_a.clamp(0.0, PI / 2.0);
    p / (s.sin() + 0.50572 * (s.to_degrees() + 6.07995).powf(-1.6364))
}

/// Equation 17 (Navvab 1984): mean extinction coefficient of clean dry air.
pub fn extinction(m: f64) -> f64 {
    0.1 / (1.0 + 0.0045 * m)
}

/// Equation 20 (Bouguer-Lambert-Linke): direct normal irradiance (W/m²).
pub fn direct_normal(e_xt: f64, a_r: f64, m: f64, t: f64) -> f64 {
    e_xt * (-a_r * m * t).exp()
}

/// Equation 21: direct horizontal irradiance from direct normal (W/m²).
/// Zero with the sun at or below the horizon.
pub fn direct_horizontal(e_d: f64, s_a: f64) -> f64 {
    (e_d * s_a.sin()).max(0.0)
}

/// Equation 22 (Kittler 1982a): diffuse horizontal irradiance under
/// sunshine (W/m²). Zero with the sun at or below the horizon.
pub fn diffuse_with_sun(e_xt: f64, s_a: f64, e_h: f64, t: f64) -> f64 {
    ((e_xt * s_a.sin() - e_h) * (0.025 * t + 0.25)).max(0.0)
}

/// Equation 23 (Kittler 1982a): diffuse horizontal irradiance without
/// sunshine (W/m²). Zero with the sun at or below the horizon.
pub fn diffuse_without_sun(e_xt: f64, s_a: f64, t: f64) -> f64 {
    (e_xt * s_a.sin() * (0.025 * t + 0.25)).max(0.0)
}

/// Kittler's limits on Linke turbidity (Eq. 18 and 19).
pub const CLEAR_TURBIDITY: (f64, f64) = (1.0, 10.0);
/// Limits under overcast skies (Eq. 19).
pub const CLOUDY_TURBIDITY: (f64, f64) = (-4.5, 10.0);

/// A number from the command line as a message quotes it: shortest
/// round-trip, in exponent form when huge or tiny, so that `-a 1e308` is
/// not echoed as 309 digits.
pub(crate) fn shown(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-5..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Checks a turbidity against Kittler's limits.
///
/// With sunshine, 1 to 10 (Eq. 18). Without, -4.5 to 10 (Eq. 19), but the
/// thesis's own text allows thin cirrus "between 5 and 11" and Table 3-2
/// gives 10.9, so up to 11 is accepted with a warning (the `Ok(Some(..))`).
/// Anything else is refused rather than extrapolated: below -10 Eq. 23 would
/// go negative, and a clear turbidity below 1 is cleaner than a vacuum.
pub fn check_turbidity(t: f64, sunshine: bool) -> Result<Option<String>, String> {
    let (lo, hi) = if sunshine {
        CLEAR_TURBIDITY
    } else {
        CLOUDY_TURBIDITY
    };
    let what = if sunshine {
        "with sunshine"
    } else {
        "without sunshine"
    };
    let hard_hi = if sunshine { hi } else { 11.0 };
    if !t.is_finite() || t < lo || t > hard_hi {
        return Err(format!(
            "turbidity '{}' outside Kittler's limits {what}, expected {lo} to {hard_hi}",
            shown(t)
        ));
    }
    if t > hi {
        return Ok(Some(format!(
            "turbidity '{t}' beyond Eq. 19's limit of {hi} (accepted up to 11 for thin cirrus, as Table 3-2)"
        )));
    }
    Ok(None)
}

/// Where the sun is: altitude and azimuth in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunPosition {
    /// Solar altitude above the horizon (radians).
    pub altitude: f64,
    /// Solar azimuth, west of south positive (radians).
    pub azimuth: f64,
}

/// Every intermediate value of one evaluation, as `--json` prints them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Irradiance {
    /// Day of the year used by Eq. 8, 10 and 13.
    pub julian_day: f64,
    /// Solar time in hours (Eq. 9); `None` when the sun position was given.
    pub solar_time: Option<f64>,
    /// Declination in radians (Eq. 10); `None` when the sun position was given.
    pub declination: Option<f64>,
    /// Sun position.
    pub sun: SunPosition,
    /// Extraterrestrial irradiance (Eq. 13), W/m².
    pub extraterrestrial: f64,
    /// Pressure ratio (Eq. 14/15).
    pub pressure_ratio: f64,
    /// Relative air mass (Eq. 16).
    pub air_mass: f64,
    /// Extinction coefficient (Eq. 17).
    pub extinction: f64,
    /// Direct normal irradiance (Eq. 20), W/m²; 0 without sunshine or sun.
    pub direct_normal: f64,
    /// Direct horizontal irradiance (Eq. 21), W/m².
    pub direct_horizontal: f64,
    /// Diffuse horizontal irradiance (Eq. 22 or 23), W/m².
    pub diffuse_horizontal: f64,
}

/// Irradiance from a known sun position: Eq. 13-23.
///
/// `j` is the day of the year for Eq. 13 (`None`: mean sun-earth distance,
/// i.e. the solar constant itself); `height` in km; `sunshine` chooses
/// Eq. 20-22 over Eq. 23.
pub fn irradiance_at(
    sun: SunPosition,
    j: Option<f64>,
    height: f64,
    turbidity: f64,
    sunshine: bool,
) -> Irradiance {
    let e_xt = j.map_or(SOLAR_CONSTANT, extraterrestrial);
    let p = pressure_ratio(height);
    let m = air_mass(p, sun.altitude);
    let a_r = extinction(m);
    let up = sun.altitude > 0.0;
    let (e_d, e_h, diffuse) = if !up {
        (0.0, 0.0, 0.0)
    } else if sunshine {
        let e_d = direct_normal(e_xt, a_r, m, turbidity);
        let e_h = direct_horizontal(e_d, sun.altitude);
        (
            e_d,
            e_h,
            diffuse_with_sun(e_xt, sun.altitude, e_h, turbidity),
        )
    } else {
        (0.0, 0.0, diffuse_without_sun(e_xt, sun.altitude, turbidity))
    };
    Irradiance {
        julian_day: j.unwrap_or(0.0),
        solar_time: None,
        declination: None,
        sun,
        extraterrestrial: e_xt,
        pressure_ratio: p,
        air_mass: m,
        extinction: a_r,
        direct_normal: e_d,
        direct_horizontal: e_h,
        diffuse_horizontal: diffuse,
    }
}

/// A site: latitude, longitude and standard meridian in degrees (north and
/// west positive, as Radiance), height above sea level in km.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Site {
    /// Latitude, degrees north.
    pub latitude: f64,
    /// Longitude, degrees west.
    pub longitude: f64,
    /// Standard meridian, degrees west.
    pub meridian: f64,
    /// Height above sea level, km.
    pub height: f64,
}

impl Site {
    /// Perth, Western Australia: the thesis's defaults.
    pub const PERTH: Site = Site {
        latitude: -31.95,
        longitude: -115.85,
        meridian: -120.0,
        height: 0.06,
    };

    /// Checks the site is on the earth and not absurdly high.
    pub fn check(&self) -> Result<(), String> {
        if !self.latitude.is_finite() || self.latitude.abs() > 90.0 {
            return Err(format!(
                "latitude '{}' out of range, expected -90 to 90",
                shown(self.latitude)
            ));
        }
        if !self.longitude.is_finite() || self.longitude.abs() > 360.0 {
            return Err(format!(
                "longitude '{}' out of range, expected -360 to 360",
                shown(self.longitude)
            ));
        }
        if !self.meridian.is_finite() || self.meridian.abs() > 360.0 {
            return Err(format!(
                "meridian '{}' out of range, expected -360 to 360",
                shown(self.meridian)
            ));
        }
        if !self.height.is_finite() || !(-0.5..=9.0).contains(&self.height) {
            return Err(format!(
                "height '{}' km out of range, expected -0.5 to 9",
                shown(self.height)
            ));
        }
        Ok(())
    }
}

/// The IES sun (Eq. 8-12) for a site, day `j` and clock hour; with `solar`
/// the hour is already solar time (gensky's `+hour`). Returns the solar
/// time and declination with the position.
pub fn ies_sun(
    site: &Site,
    j: f64,
    hour: f64,
    solar: bool,
    daylight_saving: f64,
) -> (f64, f64, SunPosition) {
    let t_s = if solar {
        hour
    } else {
        solar_time(
            hour,
            equation_of_time(j),
            site.meridian.to_radians(),
            site.longitude.to_radians(),
            daylight_saving,
        )
    };
    let d = declination(j);
    let l = site.latitude.to_radians();
    (
        t_s,
        d,
        SunPosition {
            altitude: altitude(l, d, t_s),
            azimuth: azimuth(l, d, t_s),
        },
    )
}

/// The whole model for a date and clock time, as the original genrad
/// evaluated it: day of the year an integer, hour used as given.
pub fn evaluate(
    site: &Site,
    j: u32,
    hour: f64,
    solar: bool,
    daylight_saving: f64,
    turbidity: f64,
    sunshine: bool,
) -> Irradiance {
    let jf = f64::from(j);
    let (t_s, d, sun) = ies_sun(site, jf, hour, solar, daylight_saving);
    let mut r = irradiance_at(sun, Some(jf), site.height, turbidity, sunshine);
    r.solar_time = Some(t_s);
    r.declination = Some(d);
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn julian_days() {
        assert_eq!(julian_day(3, 4, None), 63);
        assert_eq!(julian_day(1, 1, None), 1);
        assert_eq!(julian_day(12, 31, None), 365);
        assert_eq!(julian_day(12, 31, Some(2024)), 366);
        assert_eq!(julian_day(2, 29, Some(2024)), 60);
        assert_eq!(julian_day(3, 1, Some(2024)), 61);
        assert!(check_date(2, 29, None).is_err());
        assert!(check_date(2, 29, Some(2023)).is_err());
        assert!(check_date(2, 29, Some(2024)).is_ok());
        assert!(check_date(2, 29, Some(2000)).is_ok());
        assert!(check_date(2, 29, Some(1900)).is_err());
        assert!(check_date(4, 31, None).is_err());
        assert!(check_date(13, 1, None).is_err());
    }

    #[test]
    fn thesis_example_intermediates() {
        // 4 March, 11:00, Perth, T = 2.75 (section 4.3.2).
        let site = Site {
            height: 0.06,
            ..Site::PERTH
        };
        let r = evaluate(&site, 63, 11.0, false, 0.0, 2.75, true);
        assert_eq!(format!("{:.3}", r.sun.altitude.to_degrees()), "57.707");
        assert_eq!(format!("{:.3}", r.sun.azimuth.to_degrees()), "-135.591");
        assert_eq!(format!("{:.3}", r.direct_horizontal), "841.474");
        assert_eq!(format!("{:.3}", r.direct_normal), "995.439");
        assert_eq!(format!("{:.3}", r.diffuse_horizontal), "101.689");
        let c = evaluate(&site, 63, 11.0, false, 0.0, -4.5, false);
        assert_eq!(format!("{:.3}", c.diffuse_horizontal), "159.569");
        assert_eq!(c.direct_normal, 0.0);
    }

    #[test]
    fn equations_by_hand() {
        // Eq. 14 and 15 meet nearly at 4 km; Eq. 13 peaks on 2 January.
        assert!((pressure_ratio(0.0) - 1.0).abs() < 1e-15);
        assert!((pressure_ratio(3.999) - 0.6001).abs() < 1e-12);
        assert!((pressure_ratio(4.0) - (-0.4696f64 - 0.0272).exp()).abs() < 1e-12);
        assert!((extraterrestrial(2.0) - 1350.0 * 1.034).abs() < 1e-9);
        // Declination reaches +0.4093 at J = 81 + 92.
        assert!((declination(81.0 + 92.0) - 0.4093).abs() < 1e-12);
        // Air mass 1 at the zenith to within Kasten's fit.
        assert!((air_mass(1.0, PI / 2.0) - 1.0).abs() < 1e-3);
        assert!((extinction(0.0) - 0.1).abs() < 1e-15);
    }

    #[test]
    fn horizon_is_continuous() {
        let m0 = air_mass(1.0, 0.0);
        assert!(m0.is_finite() && (m0 - 37.92).abs() < 0.05, "{m0}");
        // Through the singular -6.08 degrees: still finite, still the horizon's.
        for deg in [-90.0, -6.08, -6.07995, -6.0, -1.0, -1e-9] {
            let m = air_mass(1.0, f64::to_radians(deg));
            assert_eq!(m, m0, "air mass at {deg} degrees");
        }
        // Irradiance rises from 0 without a jump.
        let at = |deg: f64| {
            irradiance_at(
                SunPosition {
                    altitude: deg.to_radians(),
                    azimuth: 0.0,
                },
                Some(80.0),
                0.06,
                3.1,
                true,
            )
        };
        let below = at(-0.001);
        assert_eq!(
            (below.direct_horizontal, below.diffuse_horizontal),
            (0.0, 0.0)
        );
        let just = at(0.001);
        assert!(just.direct_horizontal < 1e-3 && just.diffuse_horizontal < 0.01);
    }

    #[test]
    fn date_line_wraps() {
        let a = solar_time(
            12.0,
            0.0,
            (-180.0f64).to_radians(),
            179.0f64.to_radians(),
            0.0,
        );
        let b = solar_time(12.0, 0.0, 180.0f64.to_radians(), 179.0f64.to_radians(), 0.0);
        assert!(
            (a - b).abs() < 1e-12 && (a - (12.0 + 4.0 / 60.0)).abs() < 1e-12,
            "{a} {b}"
        );
    }

    #[test]
    fn poles_are_finite() {
        for lat in [-90.0f64, 90.0] {
            for t in [0.0, 6.0, 12.0, 18.0] {
                let s = ies_sun(
                    &Site {
                        latitude: lat,
                        ..Site::PERTH
                    },
                    172.0,
                    t,
                    true,
                    0.0,
                )
                .2;
                assert!(s.altitude.is_finite() && s.azimuth.is_finite());
            }
        }
        // Polar day at the north pole in June: the sun stays up at midnight.
        let s = ies_sun(
            &Site {
                latitude: 90.0,
                ..Site::PERTH
            },
            172.0,
            0.0,
            true,
            0.0,
        )
        .2;
        assert!((s.altitude - declination(172.0)).abs() < 1e-9);
    }

    #[test]
    fn turbidity_limits() {
        assert_eq!(check_turbidity(1.0, true), Ok(None));
        assert_eq!(check_turbidity(10.0, true), Ok(None));
        assert!(check_turbidity(0.99, true).is_err());
        assert!(check_turbidity(10.01, true).is_err());
        assert_eq!(check_turbidity(-4.5, false), Ok(None));
        assert!(check_turbidity(-4.6, false).is_err());
        assert!(matches!(check_turbidity(10.9, false), Ok(Some(_))));
        assert!(check_turbidity(11.1, false).is_err());
        assert!(check_turbidity(f64::NAN, false).is_err());
    }
}
