//! genrad: the local daylight model of "Seeing the light" (chapters 3 and
//! 4), computing direct and diffuse horizontal irradiance for a site, date,
//! time and Linke turbidity, and handing them to Radiance's sky generators.
//!
//! * [`model`]: the equations of chapter 3, one function each.
//! * [`light`]: luminous efficacy (Perez et al. 1990 by default), so that the
//!   skies carry daylight's lux rather than 179 lm per solar watt.
//! * [`presets`]: Tables 3-1 and 3-2 as named turbidities.
//! * [`sky`]: gensky's CIE skies and gendaylit's Perez sky, so that
//!   `--emit` needs no Radiance install, with a hemisphere check.
//! * [`spa`]: NREL's Solar Position Algorithm, the accurate alternative.
//! * [`table`]: hour-by-hour monthly averages (section 7.2.2, appendix A),
//!   measured CSVs and the validation statistics; [`plot`] draws them.
//!
//! A [`Request`] is what the command line says; [`evaluate`] runs the model
//! and [`command_line`], [`json`] and [`emit`] format the answer. The
//! library never prints or exits: the binary does that (behind the default
//! `cli` feature; `--no-default-features` builds the library alone).
//!
//! The thesis's example, 4 March 11:00 at Perth with turbidity 2.75, as a
//! CAD exporter would call it: the irradiance, its light through Perez's
//! luminous efficacy, the gensky command in Radiance's visible watts, and
//! the sky itself.
//!
//! ```
//! use genrad::{command_line, emit, evaluate, Request};
//!
//! let mut req = Request::perth(3, 4, 11.0);
//! req.turbidity = 2.75;
//! let ev = evaluate(&req)?;
//! assert_eq!(format!("{:.3}", ev.irradiance.direct_horizontal), "841.474"); // W/m2, solar
//! let lux = ev.light.global_horizontal();
//! assert!((lux - 100_686.0).abs() < 1.0); // below the 114.6 klx outside the atmosphere
//! assert!(lux < ev.light.extraterrestrial_horizontal);
//! assert_eq!(
//!     command_line(&req, &ev)?,
//!     "gensky -ang 57.707 -135.591 -R 486.252 -B 76.240"
//! );
//! let (sky, check) = emit(&req, &ev, true)?;
//! assert!(sky.contains("skyfunc glow skyglow"));
//! assert!(check.error().abs() < 0.01);
//! # Ok::<(), genrad::Error>(())
//! ```

#![warn(missing_docs)]

pub mod light;
pub mod model;
pub mod plot;
pub mod presets;
pub mod sky;
pub mod spa;
pub mod table;

use light::{Daylight, Efficacy};
use model::{Irradiance, Site, SunPosition};
use sky::{CieInput, CieSky, Closure, PerezInput, PerezUnits};

/// gensky's sky types, as its options name them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SkyType {
    /// `+s`: CIE clear sky with sun (the default).
    Sunny,
    /// `-s`: CIE clear sky without sun.
    ClearNoSun,
    /// `-c`: CIE overcast sky.
    Overcast,
    /// `-i`: CIE intermediate sky without sun.
    Intermediate,
    /// `+i`: CIE intermediate sky with sun.
    IntermediateSun,
    /// `-u`: uniform cloudy sky.
    Uniform,
}

impl SkyType {
    /// Whether the sun shines (Eq. 20-22) or not (Eq. 23).
    pub fn sunshine(self) -> bool {
        matches!(self, SkyType::Sunny | SkyType::IntermediateSun)
    }

    /// The option that selects this type in gensky (empty for the default).
    fn gensky_flag(self) -> &'static str {
        match self {
            SkyType::Sunny => "",
            SkyType::ClearNoSun => " -s",
            SkyType::Overcast => " -c",
            SkyType::Intermediate => " -i",
            SkyType::IntermediateSun => " +i",
            SkyType::Uniform => " -u",
        }
    }

    /// The same for gendaylit, which has no intermediate or uniform sky.
    fn gendaylit_flag(self) -> Result<&'static str, Error> {
        match self {
            SkyType::Sunny => Ok(""),
            SkyType::ClearNoSun => Ok(" -s"),
            SkyType::Overcast => Ok(" -c"),
            other => Err(Error::Usage(format!(
                "sky type '{}' has no gendaylit equivalent with '-O', expected +s, -s or -c",
                other.gensky_flag().trim()
            ))),
        }
    }
}

/// Which generator the sky goes to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Generator {
    /// gensky's CIE skies (the default).
    Gensky,
    /// gendaylit's Perez sky in the given output units (`-O`).
    Gendaylit(PerezUnits),
}

/// When the sun is, or where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Timing {
    /// A date and a clock hour (decimal), or solar time with `solar`.
    Date {
        /// Month, 1 to 12.
        month: u32,
        /// Day of the month.
        day: u32,
        /// Hour, decimal (10.5 is 10:30).
        hour: f64,
        /// True when the hour is solar time (gensky's `+hour`), else standard time at the meridian.
        solar: bool,
    },
    /// gensky's `-ang alt az` (degrees); an optional (month, day) dates the
    /// extraterrestrial irradiance, else the mean distance is used.
    Angles {
        /// Solar altitude, degrees.
        altitude: f64,
        /// Solar azimuth, degrees west of south.
        azimuth: f64,
        /// Month and day for the extraterrestrial irradiance.
        date: Option<(u32, u32)>,
    },
}

/// The solar position algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolarPosition {
    /// The IES equations of chapter 3 (the default; reproduces the thesis).
    Ies,
    /// NREL's SPA (Reda and Andreas 2004).
    Spa,
}

/// Everything one run of genrad is asked.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// Latitude, longitude, meridian and height.
    pub site: Site,
    /// `-y year`: leap years, and the year of SPA (default [`DEFAULT_SPA_YEAR`]).
    pub year: Option<i32>,
    /// The date and hour, or the sun's position.
    pub timing: Timing,
    /// Daylight saving correction t_d of Eq. 9, hours.
    pub daylight_saving: f64,
    /// Linke turbidity (Kittler's limits, see [`model::check_turbidity`]).
    pub turbidity: f64,
    /// gensky's sky type.
    pub sky: SkyType,
    /// `-g`, passed on (and used by `--emit`); gensky's 0.2 when absent.
    pub ground_reflectance: Option<f64>,
    /// gensky or gendaylit, and gendaylit's units.
    pub generator: Generator,
    /// The IES equations or SPA.
    pub solar_position: SolarPosition,
    /// Normalise the sky exactly (`--exact-norm`) instead of by the
    /// generator's approximation.
    pub exact_norm: bool,
    /// Reproduce real gendaylit's `-ang` defect: its day of year stays 0,
    /// so Perez's sky brightness uses January's sun-earth distance. Off by
    /// default (ours uses the true date); on for comparisons.
    pub gendaylit_day_zero: bool,
    /// How irradiance becomes light for gensky (gendaylit applies Perez's
    /// model itself): [`Efficacy::Perez`] unless asked otherwise.
    pub efficacy: Efficacy,
}

/// The year SPA uses when `-y` is not given.
pub const DEFAULT_SPA_YEAR: i32 = 2001;
/// gensky's default ground reflectance.
pub const DEFAULT_GROUND_REFLECTANCE: f64 = 0.2;
/// The thesis's default turbidity (section 4.3.1).
pub const DEFAULT_TURBIDITY: f64 = 3.4;

impl Request {
    /// The thesis's defaults at a date and clock hour: Perth, T = 3.4,
    /// gensky's sunny sky.
    pub fn perth(month: u32, day: u32, hour: f64) -> Request {
        Request {
            site: Site::PERTH,
            year: None,
            timing: Timing::Date {
                month,
                day,
                hour,
                solar: false,
            },
            daylight_saving: 0.0,
            turbidity: DEFAULT_TURBIDITY,
            sky: SkyType::Sunny,
            ground_reflectance: None,
            generator: Generator::Gensky,
            solar_position: SolarPosition::Ies,
            exact_norm: false,
            gendaylit_day_zero: false,
            efficacy: Efficacy::Perez,
        }
    }
}

/// What can go wrong. Every value genrad's model checks is a parameter of
/// the [`Request`], given on the command line, so a value out of range is a
/// usage error (exit 2, as clap gives for a malformed one). What is read
/// from a file carries its location as data.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A parameter out of range or in conflict with another: what it is,
    /// what was given and what was expected.
    Usage(String),
    /// A malformed measured CSV, with its file, line and column.
    Csv(table::CsvError),
    /// The answer could not be encoded (JSON), which no input causes.
    Encode(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Usage(m) | Error::Encode(m) => f.write_str(m),
            Error::Csv(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for Error {}

impl From<table::CsvError> for Error {
    fn from(e: table::CsvError) -> Self {
        Error::Csv(e)
    }
}

/// The model's answer with what it warns about.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Irradiance and every intermediate value of chapter 3, W/m² (solar).
    pub irradiance: Irradiance,
    /// The same as light: efficacies and illuminances (lx).
    pub light: Daylight,
    /// Day of the year, when a date was given.
    pub day_of_year: Option<u32>,
    /// Warnings for stderr (the binary counts them).
    pub warnings: Vec<String>,
}

/// Runs the model for a request.
pub fn evaluate(req: &Request) -> Result<Evaluation, Error> {
    req.site.check().map_err(Error::Usage)?;
    let mut warnings = Vec::new();
    if let Some(g) = req.ground_reflectance {
        if !g.is_finite() || !(0.0..=1.0).contains(&g) {
            return Err(Error::Usage(format!(
                "ground reflectance '{}' out of range, expected 0 to 1",
                model::shown(g)
            )));
        }
    }
    if !req.daylight_saving.is_finite() || req.daylight_saving.abs() > 2.0 {
        return Err(Error::Usage(format!(
            "daylight saving '{}' h out of range, expected -2 to 2",
            model::shown(req.daylight_saving)
        )));
    }
    if let Some(w) =
        model::check_turbidity(req.turbidity, req.sky.sunshine()).map_err(Error::Usage)?
    {
        warnings.push(w);
    }
    let sunshine = req.sky.sunshine();
    let (irr, day) = match req.timing {
        Timing::Date {
            month,
            day,
            hour,
            solar,
        } => {
            model::check_date(month, day, req.year).map_err(Error::Usage)?;
            if !hour.is_finite() || !(0.0..=24.0).contains(&hour) {
                return Err(Error::Usage(format!(
                    "hour '{hour}' out of range, expected 0 to 24"
                )));
            }
            let j = model::julian_day(month, day, req.year);
            let irr = match req.solar_position {
                SolarPosition::Ies => model::evaluate(
                    &req.site,
                    j,
                    hour,
                    solar,
                    req.daylight_saving,
                    req.turbidity,
                    sunshine,
                ),
                SolarPosition::Spa => {
                    let year = req.year.unwrap_or(DEFAULT_SPA_YEAR);
                    // SPA's periodic terms are fitted to these years only;
                    // outside them it returns a position, but not the sun's.
                    if !(-2000..=6000).contains(&year) {
                        return Err(Error::Usage(format!(
                            "year '{year}' outside the range of --solar-position spa, expected -2000 to 6000"
                        )));
                    }
                    let p = spa::for_site(
                        &req.site,
                        year,
                        month,
                        day,
                        hour,
                        solar,
                        req.daylight_saving,
                    );
                    let sun = SunPosition {
                        altitude: p.elevation.to_radians(),
                        azimuth: p.azimuth_south_west().to_radians(),
                    };
                    let mut irr = model::irradiance_at(
                        sun,
                        Some(f64::from(j)),
                        req.site.height,
                        req.turbidity,
                        sunshine,
                    );
                    irr.solar_time = Some(p.solar_time);
                    irr.declination = Some(p.declination.to_radians());
                    irr
                }
            };
            (irr, Some(j))
        }
        Timing::Angles {
            altitude,
            azimuth,
            date,
        } => {
            if !altitude.is_finite() || altitude.abs() > 90.0 {
                return Err(Error::Usage(format!(
                    "altitude '{}' out of range, expected -90 to 90",
                    model::shown(altitude)
                )));
            }
            if !azimuth.is_finite() || azimuth.abs() > 360.0 {
                return Err(Error::Usage(format!(
                    "azimuth '{}' out of range, expected -360 to 360",
                    model::shown(azimuth)
                )));
            }
            let j = match date {
                Some((m, d)) => {
                    model::check_date(m, d, req.year).map_err(Error::Usage)?;
                    Some(model::julian_day(m, d, req.year))
                }
                None => None,
            };
            let sun = SunPosition {
                altitude: altitude.to_radians(),
                azimuth: azimuth.to_radians(),
            };
            (
                model::irradiance_at(
                    sun,
                    j.map(f64::from),
                    req.site.height,
                    req.turbidity,
                    sunshine,
                ),
                j,
            )
        }
    };
    req.efficacy.check().map_err(Error::Usage)?;
    let ecc = day.map_or(1.0, |d| sky::eccentricity(f64::from(d)));
    let light = light::daylight(&irr, ecc, req.efficacy);
    // Perez's efficacies keep every sky below the bound (the sweep in
    // tests/light.rs); a fixed one may not, and the thesis's numbers
    // exceed it on purpose.
    if matches!(req.efficacy, Efficacy::Fixed(_)) && light.exceeds_bound() {
        return Err(Error::Usage(format!(
            "with a luminous efficacy of {} lm/W the global horizontal illuminance is {:.0} lux, above the {:.0} lux of the sun outside the atmosphere: expected a lower efficacy",
            model::shown(light.direct_efficacy),
            light.global_horizontal(),
            light.extraterrestrial_horizontal
        )));
    }
    if irr.sun.altitude <= 0.0 {
        warnings.push(format!(
            "sun at or below the horizon (altitude {:.3} degrees): no direct or diffuse light",
            irr.sun.altitude.to_degrees()
        ));
    }
    Ok(Evaluation {
        irradiance: irr,
        light,
        day_of_year: day,
        warnings,
    })
}

/// A number with three decimals as the thesis prints them, never "-0.000".
fn three(x: f64) -> String {
    let s = format!("{x:.3}");
    if s == "-0.000" {
        "0.000".to_string()
    } else {
        s
    }
}

/// The one line genrad prints by default: the gensky or gendaylit command.
pub fn command_line(req: &Request, ev: &Evaluation) -> Result<String, Error> {
    let r = &ev.irradiance;
    let (alt, az) = (
        three(r.sun.altitude.to_degrees()),
        three(r.sun.azimuth.to_degrees()),
    );
    let g = req
        .ground_reflectance
        .map(|g| format!(" -g {g}"))
        .unwrap_or_default();
    match req.generator {
        Generator::Gensky => Ok(format!(
            "gensky -ang {alt} {az} -R {} -B {}{}{g}",
            three(ev.light.direct_horizontal_visible),
            three(ev.light.diffuse_horizontal_visible),
            req.sky.gensky_flag()
        )),
        Generator::Gendaylit(units) => {
            let flag = req.sky.gendaylit_flag()?;
            if r.sun.altitude <= 0.0 {
                return Err(Error::Usage(format!(
                    "sun below the horizon (altitude {:.3} degrees): gendaylit has no night sky, use --emit for a black one",
                    r.sun.altitude.to_degrees()
                )));
            }
            Ok(format!(
                "gendaylit -ang {alt} {az} -W {} {} -O {}{flag}{g}",
                three(r.direct_normal),
                three(r.diffuse_horizontal),
                units as i32
            ))
        }
    }
}

/// `--json`: every intermediate value, angles in degrees, irradiance in W/m²
/// (solar), and under `light` the efficacies (lm/W), illuminances (lux) and
/// gensky's inputs in Radiance visible W/m².
pub fn json(req: &Request, ev: &Evaluation) -> Result<String, Error> {
    #[derive(serde::Serialize)]
    struct SkyJson {
        generator: &'static str,
        /// The generator's arguments, as the command line passes them.
        arguments: Option<Vec<String>>,
        command: Option<String>,
    }
    /// Light, lux and lm/W.
    #[derive(serde::Serialize)]
    struct LightJson {
        efficacy_model: &'static str,
        clearness: Option<f64>,
        brightness: Option<f64>,
        direct_efficacy: f64,
        diffuse_efficacy: f64,
        direct_normal_illuminance: f64,
        direct_horizontal_illuminance: f64,
        diffuse_horizontal_illuminance: f64,
        global_horizontal_illuminance: f64,
        extraterrestrial_horizontal_illuminance: f64,
        /// gensky's -R and -B, Radiance visible W/m2.
        direct_horizontal_visible: f64,
        diffuse_horizontal_visible: f64,
    }
    #[derive(serde::Serialize)]
    struct Out {
        julian_day: Option<u32>,
        solar_time: Option<f64>,
        declination: Option<f64>,
        altitude: f64,
        azimuth: f64,
        extraterrestrial: f64,
        pressure_ratio: f64,
        air_mass: f64,
        extinction: f64,
        direct_normal: f64,
        direct_horizontal: f64,
        diffuse_horizontal: f64,
        turbidity: f64,
        solar_position: &'static str,
        light: LightJson,
        sky: SkyJson,
    }
    let r = &ev.irradiance;
    let command = command_line(req, ev).ok();
    let out = Out {
        julian_day: ev.day_of_year,
        solar_time: r.solar_time,
        declination: r.declination.map(f64::to_degrees),
        altitude: r.sun.altitude.to_degrees(),
        azimuth: r.sun.azimuth.to_degrees(),
        extraterrestrial: r.extraterrestrial,
        pressure_ratio: r.pressure_ratio,
        air_mass: r.air_mass,
        extinction: r.extinction,
        direct_normal: r.direct_normal,
        direct_horizontal: r.direct_horizontal,
        diffuse_horizontal: r.diffuse_horizontal,
        turbidity: req.turbidity,
        solar_position: match req.solar_position {
            SolarPosition::Ies => "ies",
            SolarPosition::Spa => "spa",
        },
        light: {
            let l = &ev.light;
            LightJson {
                efficacy_model: l.model.name(),
                clearness: l.clearness_brightness.map(|c| c.0),
                brightness: l.clearness_brightness.map(|c| c.1),
                direct_efficacy: l.direct_efficacy,
                diffuse_efficacy: l.diffuse_efficacy,
                direct_normal_illuminance: l.direct_normal,
                direct_horizontal_illuminance: l.direct_horizontal,
                diffuse_horizontal_illuminance: l.diffuse_horizontal,
                global_horizontal_illuminance: l.global_horizontal(),
                extraterrestrial_horizontal_illuminance: l.extraterrestrial_horizontal,
                direct_horizontal_visible: l.direct_horizontal_visible,
                diffuse_horizontal_visible: l.diffuse_horizontal_visible,
            }
        },
        sky: SkyJson {
            generator: match req.generator {
                Generator::Gensky => "gensky",
                Generator::Gendaylit(_) => "gendaylit",
            },
            arguments: command
                .as_ref()
                .map(|c| c.split_whitespace().skip(1).map(str::to_string).collect()),
            command,
        },
    };
    serde_json::to_string_pretty(&out).map_err(|e| Error::Encode(e.to_string()))
}

/// The sky genrad's answer describes, as our own port of the generator
/// it would have called.
pub fn sky_for(req: &Request, ev: &Evaluation) -> Result<sky::Sky, Error> {
    let r = &ev.irradiance;
    let g = req.ground_reflectance.unwrap_or(DEFAULT_GROUND_REFLECTANCE);
    match req.generator {
        Generator::Gensky => {
            let (cie, sun) = match req.sky {
                SkyType::Sunny => (CieSky::Clear, true),
                SkyType::ClearNoSun => (CieSky::Clear, false),
                SkyType::Overcast => (CieSky::Overcast, false),
                SkyType::Intermediate => (CieSky::Intermediate, false),
                SkyType::IntermediateSun => (CieSky::Intermediate, true),
                SkyType::Uniform => (CieSky::Uniform, false),
            };
            Ok(sky::cie_sky(&CieInput {
                altitude: r.sun.altitude,
                azimuth: r.sun.azimuth,
                sky: cie,
                sun,
                direct_horizontal: ev.light.direct_horizontal_visible,
                diffuse_horizontal: ev.light.diffuse_horizontal_visible,
                ground_reflectance: g,
                exact_norm: req.exact_norm,
            }))
        }
        Generator::Gendaylit(units) => {
            req.sky.gendaylit_flag()?;
            let day = if req.gendaylit_day_zero {
                Some(0)
            } else {
                ev.day_of_year
            };
            // Without a date, the mean sun-earth distance, as Eq. 13 uses.
            let ecc = day.map_or(1.0, |d| sky::eccentricity(f64::from(d)));
            Ok(sky::perez_sky(&PerezInput {
                altitude: r.sun.altitude,
                azimuth: r.sun.azimuth,
                direct_normal: r.direct_normal,
                diffuse_horizontal: r.diffuse_horizontal,
                eccentricity: ecc,
                units,
                sun: req.sky == SkyType::Sunny,
                cloudy: req.sky == SkyType::Overcast,
                ground_reflectance: g,
                exact_norm: req.exact_norm,
            }))
        }
    }
}

/// `--emit`: the Radiance sky description (after the caller's provenance
/// line), with the hemisphere check in a comment. `scene` adds the glow
/// sources of sky and ground.
pub fn emit(req: &Request, ev: &Evaluation, scene: bool) -> Result<(String, Closure), Error> {
    let s = sky_for(req, ev)?;
    let closure = sky::check(&s);
    let r = &ev.irradiance;
    let l = &ev.light;
    let mut out = String::new();
    if let Some(t) = r.solar_time {
        out.push_str(&format!("# Local solar time: {:.2} h\n", t));
    }
    out.push_str(&format!(
        "# Solar altitude and azimuth: {} {} degrees\n",
        sky::num(r.sun.altitude.to_degrees()),
        sky::num(r.sun.azimuth.to_degrees())
    ));
    out.push_str(&format!(
        "# genrad irradiance: direct normal {} direct horizontal {} diffuse horizontal {} W/m2 (solar)\n",
        sky::num(r.direct_normal),
        sky::num(r.direct_horizontal),
        sky::num(r.diffuse_horizontal)
    ));
    let model = match (req.generator, l.model) {
        (Generator::Gendaylit(_), _) => "Perez et al. 1990, applied by gendaylit".to_string(),
        (_, Efficacy::Perez) => "Perez et al. 1990".to_string(),
        (_, Efficacy::Fixed(_)) => "fixed".to_string(),
        (_, Efficacy::Thesis) => {
            "--thesis: solar W/m2 taken as Radiance's 179 lm/W, too bright".to_string()
        }
    };
    let indices = match l.clearness_brightness {
        Some((e, d)) => format!(", clearness {e:.4} brightness {d:.4}"),
        None => String::new(),
    };
    out.push_str(&format!(
        "# luminous efficacy ({model}{indices}): direct {} diffuse {} lm/W\n",
        sky::num(l.direct_efficacy),
        sky::num(l.diffuse_efficacy)
    ));
    out.push_str(&format!(
        "# illuminance: direct horizontal {} diffuse horizontal {} global horizontal {} lux, bound (extraterrestrial horizontal) {} lux\n",
        sky::num(l.direct_horizontal),
        sky::num(l.diffuse_horizontal),
        sky::num(l.global_horizontal()),
        sky::num(l.extraterrestrial_horizontal)
    ));
    let unit = match req.generator {
        Generator::Gensky if l.model == Efficacy::Thesis => {
            "solar W/m2 read as Radiance visible W/m2 (--thesis)"
        }
        Generator::Gensky | Generator::Gendaylit(PerezUnits::Visible) => {
            "Radiance visible W/m2 (lux / 179)"
        }
        Generator::Gendaylit(PerezUnits::Solar) => {
            "solar W/m2 (-O 1: render with -I for W/m2; --lux of it is not illuminance)"
        }
        Generator::Gendaylit(PerezUnits::Luminance) => "lux (-O 2: the sky in cd/m2)",
    };
    if req.generator == Generator::Gensky {
        out.push_str(&format!(
            "# gensky -R {} -B {} in {unit}\n",
            sky::num(l.direct_horizontal_visible),
            sky::num(l.diffuse_horizontal_visible)
        ));
    }
    if l.exceeds_bound() {
        out.push_str(
            "# warning: this sky is brighter than the sun outside the atmosphere (--thesis reproduces the thesis, not daylight)\n",
        );
    }
    sky::write_sky(&s, Some(&closure), scene, &mut out, unit);
    Ok((out, closure))
}

/// `-defaults`: the defaults, one option a line, as section 4.3.1 lists them.
pub fn defaults_text() -> String {
    let s = Site::PERTH;
    format!(
        "-a {}\t\t# Site latitude (deg)\n-o {}\t\t# Site longitude (deg)\n-m {:.1}\t\t# Site meridian (deg)\n-h {}\t\t# Site altitude (km)\n-t {}\t\t# Site turbidity\n",
        s.latitude, s.longitude, s.meridian, s.height, DEFAULT_TURBIDITY
    )
}

/// Parses gensky's hour: decimal (`10.5`) or `H:MM`, a leading `+` for
/// solar time. Returns (hours, solar).
pub fn parse_hour(s: &str) -> Result<(f64, bool), String> {
    let (solar, body) = match s.strip_prefix('+') {
        Some(b) => (true, b),
        None => (false, s),
    };
    let bad = || {
        format!("hour '{s}' not understood, expected decimal hours (10.5) or H:MM (10:30), '+' for solar time")
    };
    let h = if let Some((h, m)) = body.split_once(':') {
        let hh: u32 = h.parse().map_err(|_| bad())?;
        if m.len() != 2 {
            return Err(bad());
        }
        let mm: u32 = m.parse().map_err(|_| bad())?;
        if mm >= 60 {
            return Err(format!("minutes in '{s}' out of range, expected 00 to 59"));
        }
        f64::from(hh) + f64::from(mm) / 60.0
    } else {
        if body.is_empty() || !body.chars().all(|c| c.is_ascii_digit() || c == '.') {
            return Err(bad());
        }
        body.parse::<f64>().map_err(|_| bad())?
    };
    if !(0.0..=24.0).contains(&h) {
        return Err(format!("hour '{s}' out of range, expected 0 to 24"));
    }
    Ok((h, solar))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis(t: f64, sky: SkyType, generator: Generator) -> String {
        let mut r = Request::perth(3, 4, 11.0);
        r.efficacy = Efficacy::Thesis;
        r.turbidity = t;
        r.sky = sky;
        r.generator = generator;
        command_line(&r, &evaluate(&r).unwrap()).unwrap()
    }

    #[test]
    fn the_three_thesis_examples() {
        assert_eq!(
            thesis(2.75, SkyType::Sunny, Generator::Gensky),
            "gensky -ang 57.707 -135.591 -R 841.474 -B 101.689"
        );
        assert_eq!(
            thesis(
                2.75,
                SkyType::Sunny,
                Generator::Gendaylit(PerezUnits::Visible)
            ),
            "gendaylit -ang 57.707 -135.591 -W 995.439 101.689 -O 0"
        );
        assert_eq!(
            thesis(
                -4.5,
                SkyType::Overcast,
                Generator::Gendaylit(PerezUnits::Visible)
            ),
            "gendaylit -ang 57.707 -135.591 -W 0.000 159.569 -O 0 -c"
        );
    }

    #[test]
    fn gensky_gets_visible_watts_by_default() {
        // The same case with Perez's efficacy: 103.4 lm/W for the beam and
        // 134.2 for the sky, so 486.252 and 76.240 visible W/m2, 100.7 klx.
        let r = Request {
            turbidity: 2.75,
            ..Request::perth(3, 4, 11.0)
        };
        let ev = evaluate(&r).unwrap();
        assert_eq!(
            command_line(&r, &ev).unwrap(),
            "gensky -ang 57.707 -135.591 -R 486.252 -B 76.240"
        );
        let e = ev.light.global_horizontal();
        assert!((e - 100_686.0).abs() < 1.0, "{e}");
        let vis = ev.light.direct_horizontal_visible + ev.light.diffuse_horizontal_visible;
        assert!((vis * sky::WHTEFFICACY - e).abs() < 1e-9 * e);
    }

    #[test]
    fn hours() {
        assert_eq!(parse_hour("11"), Ok((11.0, false)));
        assert_eq!(parse_hour("10:30"), Ok((10.5, false)));
        assert_eq!(parse_hour("+12"), Ok((12.0, true)));
        assert_eq!(parse_hour("+9:15"), Ok((9.25, true)));
        assert_eq!(parse_hour("24"), Ok((24.0, false)));
        assert!(parse_hour("24:01").is_err());
        assert!(parse_hour("10:75").is_err());
        assert!(parse_hour("10PST").is_err());
        assert!(parse_hour("-1").is_err());
        assert!(parse_hour("").is_err());
    }

    #[test]
    fn gendaylit_has_no_intermediate_sky() {
        let mut r = Request::perth(3, 4, 11.0);
        r.sky = SkyType::Intermediate;
        r.generator = Generator::Gendaylit(PerezUnits::Visible);
        let e = command_line(&r, &evaluate(&r).unwrap()).unwrap_err();
        assert!(
            matches!(e, Error::Usage(ref m) if m.contains("'-i'")),
            "{e:?}"
        );
    }
}
