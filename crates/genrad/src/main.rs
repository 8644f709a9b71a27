//! The `genrad` binary: gensky-style arguments to the library and back.

use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{ArgAction, Parser, ValueEnum};
use cliutil::{input_error, usage_error, Failure, Output, Warnings};
use genrad::light::Efficacy;
use genrad::model::Site;
use genrad::sky::PerezUnits;
use genrad::table::{self, Averaging};
use genrad::{Error, Generator, Request, SkyType, SolarPosition, Timing};

const EXAMPLES: &str = "EXAMPLES:
  The thesis's examples (section 4.3.2), 4 March 11:00 at Perth:
    genrad 3 4 11 -a -31.95 -o -115.85 -m -120 -t 2.75 --thesis
      gensky -ang 57.707 -135.591 -R 841.474 -B 101.689
  ... the same in Radiance's visible watts (Perez efficacy; 100.7 klx, as -O 0):
    genrad 3 4 11 -a -31.95 -o -115.85 -m -120 -t 2.75
      gensky -ang 57.707 -135.591 -R 486.252 -B 76.240
    genrad 3 4 11 -a -31.95 -o -115.85 -m -120 -t 2.75 -O 0
      gendaylit -ang 57.707 -135.591 -W 995.439 101.689 -O 0
    genrad 3 4 11 -c -a -31.95 -o -115.85 -m -120 -t -4.5 -O 0
      gendaylit -ang 57.707 -135.591 -W 0.000 159.569 -O 0 -c
  Run the generator it names:          genrad 6 21 +12 -t 3.1 | sh > sky.rad
  Write the sky itself, ready to render: genrad 3 4 10:30 -O 0 --emit --scene > sky.rad
  Every intermediate value, lux too:   genrad 3 4 11 --json
  A cloud type from Table 3-2:         genrad 6 4 11 -c -t stratus:9-10
  Appendix A's monthly averages:       genrad --table -t 3.1 > perth.csv
  ... plotted against appendix B:
    genrad --table -t 3.1 --measured examples/perth/measured.csv --plot perth.png
  ... as a validation table:
    genrad --table -t 3.1 --measured examples/perth/measured.csv --validate";

/// genrad: local daylight model of "Seeing the light" (IES sun, Kittler's
/// irradiance) feeding Radiance's gensky or gendaylit.
///
/// Computes direct and diffuse horizontal irradiance for a site, date, time
/// and Linke turbidity (thesis chapter 3) and prints the gensky command that
/// uses them, or with -O the gendaylit command (chapter 4), with three
/// decimals.
///
/// Units: the model's irradiance is solar W/m2. gendaylit -W takes that and
/// applies Perez's luminous efficacy itself. gensky -R -B take Radiance's
/// visible watts (1 W = 179 lm), so genrad converts first: irradiance times
/// the luminous efficacy (--efficacy, Perez et al. 1990 by default, about
/// 100 lm/W for the sun and 130 for a clear sky) gives lux, and lux / 179
/// the numbers gensky gets. --thesis hands gensky the solar W/m2 unconverted,
/// as the thesis did: its sky is 1.7 times too bright, brighter than the sun
/// outside the atmosphere. A fixed efficacy that would give more than that
/// bound is an error. The usage is gensky's: `genrad month day hour [options]`, the
/// hour decimal or H:MM with a leading + for solar time; or `genrad -ang alt
/// az [options]`; or `genrad -defaults`. Angles in degrees with Radiance's
/// signs: latitude north positive, longitude and meridian west positive,
/// azimuth west of south.
///
/// Sky types are gensky's: +s sunny sky with sun (default), -s clear sky
/// without sun, -c overcast, -i intermediate without sun, +i intermediate
/// with sun, -u uniform. With the sun shining (+s, +i) Eq. 20-22 apply;
/// otherwise direct is 0 and the diffuse is Eq. 23. Turbidity limits are
/// Kittler's: 1 to 10 with sunshine, -4.5 to 10 without (up to 11 with a
/// warning, as Table 3-2's thin cirrus).
///
/// --emit writes the sky description itself (our ports of gensky and
/// gendaylit; it needs libraries/skybright.cal or perezlum.cal on RAYPATH),
/// with a comment giving its horizontal diffuse integrated over the
/// hemisphere against the value asked for. --plot draws twelve monthly
/// panels (SVG when the name ends in .svg, else PNG) with a legend, W/m2 and
/// clock-hour axes, and with --measured each month's bias and RMS.
///
/// At the extremes: with the sun at or below the horizon (night, polar
/// night) direct and diffuse are 0, with a warning; the gensky line then
/// says -R 0.000 -B 0.000, --emit writes a black sky without a sun, and -O
/// is an error (gendaylit has no night sky). Polar day is an ordinary day.
/// Hours run 0 to 24 inclusive on the given date; the IES equations take the
/// declination and equation of time per day, so hour 24 is the sun of hour
/// 0 of the same date. 29 February needs -y naming a leap year. A turbidity
/// beyond the limits above is an error, never clamped.
///
/// Exit status: 0 success; 1 bad input (an unreadable or malformed
/// --measured file, or a warning under --strict); 2 bad usage, which includes
/// any argument value out of range (month 13, latitude 100, turbidity 20).
#[derive(Parser, Debug)]
#[command(name = "genrad", version, disable_help_flag = true, allow_negative_numbers = true, after_help = EXAMPLES)]
struct Args {
    /// Month, 1 to 12
    month: Option<u32>,
    /// Day of the month
    day: Option<u32>,
    /// Hour: decimal (10.5) or H:MM (10:30), standard time at the meridian; a leading + for solar time
    hour: Option<String>,
    /// Sun position instead of a date (gensky's -ang): altitude and azimuth in degrees
    #[arg(long = "ang", num_args = 2, value_names = ["ALT", "AZ"], allow_negative_numbers = true)]
    ang: Option<Vec<f64>>,
    /// With -ang: the date for the extraterrestrial irradiance (default the mean sun-earth distance)
    #[arg(long = "date", num_args = 2, value_names = ["MONTH", "DAY"])]
    date: Option<Vec<u32>>,
    /// Site latitude, degrees north
    #[arg(short = 'a', value_name = "LAT", default_value_t = Site::PERTH.latitude)]
    latitude: f64,
    /// Site longitude, degrees WEST (Radiance's sign)
    #[arg(short = 'o', value_name = "LON", default_value_t = Site::PERTH.longitude)]
    longitude: f64,
    /// Standard meridian, degrees WEST
    #[arg(short = 'm', value_name = "MER", default_value_t = Site::PERTH.meridian)]
    meridian: f64,
    /// Site height above sea level, km
    #[arg(short = 'h', value_name = "KM", default_value_t = Site::PERTH.height)]
    height: f64,
    /// Linke turbidity: a number or a preset of Tables 3-1 and 3-2 (--list-presets)
    #[arg(short = 't', value_name = "T|PRESET", allow_hyphen_values = true)]
    turbidity: Option<String>,
    /// Sky type; gensky's +s -s -c -i +i -u are accepted as given
    #[arg(long = "sky", value_enum, value_name = "TYPE")]
    sky: Vec<SkyArg>,
    /// Ground reflectance, passed on to the generator
    #[arg(short = 'g', value_name = "RFL")]
    ground: Option<f64>,
    /// gendaylit's Perez sky in units 0 (visible W/m2/sr), 1 (solar W/m2/sr) or 2 (cd/m2)
    #[arg(short = 'O', value_name = "0|1|2", value_parser = clap::value_parser!(u8).range(0..=2))]
    units: Option<u8>,
    /// Year: needed for 29 February (leap years count it), and the year of --solar-position spa (default 2001)
    #[arg(short = 'y', value_name = "YEAR")]
    year: Option<i32>,
    /// Daylight saving correction t_d of Eq. 9, hours
    #[arg(long, value_name = "HOURS", default_value_t = 0.0)]
    daylight_saving: f64,
    /// Solar position: the thesis's IES equations or NREL's SPA
    #[arg(long, value_enum, default_value_t = PositionArg::Ies)]
    solar_position: PositionArg,
    /// Print every intermediate value as one JSON object
    #[arg(long, conflicts_with_all = ["emit", "table"])]
    json: bool,
    /// Write the Radiance sky description instead of the command line
    #[arg(long, conflicts_with = "table")]
    emit: bool,
    /// With --emit: add glow sources for sky and ground so the output renders as is
    #[arg(long, requires = "emit")]
    scene: bool,
    /// With --emit: normalise the sky exactly (to 0.1 %) instead of by gendaylit's 145 points or gensky's fit
    #[arg(long, requires = "emit")]
    exact_norm: bool,
    /// Luminous efficacy that turns irradiance into gensky's visible watts: perez (Perez et al. 1990, as gendaylit) or a number in lm/W
    #[arg(
        long,
        value_name = "perez|LM_PER_W",
        default_value = "perez",
        conflicts_with = "thesis"
    )]
    efficacy: String,
    /// The thesis's numbers: solar W/m2 handed to gensky unconverted, as Radiance's 179 lm/W (about 1.7 times too bright)
    #[arg(long)]
    thesis: bool,
    /// With -O: reproduce real gendaylit's -ang defect (day of year 0, January's sun-earth distance) for comparisons
    #[arg(long)]
    gendaylit_day_zero: bool,
    /// Print hour-by-hour monthly averages (sunshine, Eq. 20-22) as CSV
    #[arg(long)]
    table: bool,
    /// With --table: average as appendix A did (days 1..N over N+1, truncated)
    #[arg(long, requires = "table")]
    thesis_average: bool,
    /// With --table: a measured CSV to plot against or validate with
    #[arg(long, value_name = "CSV", requires = "table")]
    measured: Option<PathBuf>,
    /// With --table: draw the table (and the measured CSV) to FILE: SVG if it ends in .svg, else PNG
    #[arg(long, value_name = "FILE", requires = "table")]
    plot: Option<PathBuf>,
    /// With --table and --measured: print bias and RMS month by month (markdown)
    #[arg(long, requires = "measured")]
    validate: bool,
    /// List the defaults (gensky's -defaults)
    #[arg(long)]
    defaults: bool,
    /// List the turbidity presets
    #[arg(long)]
    list_presets: bool,
    /// Write to FILE instead of standard output (-o is the longitude)
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Turn warnings into errors
    #[arg(long)]
    strict: bool,
    /// Print help
    #[arg(long, action = ArgAction::Help)]
    help: Option<bool>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SkyArg {
    /// +s
    Sun,
    /// -s
    Nosun,
    /// -c
    Overcast,
    /// -i
    Intermediate,
    /// +i
    IntermediateSun,
    /// -u
    Uniform,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum PositionArg {
    Ies,
    Spa,
}

/// gensky's spellings turned into clap's: `+s` and friends, `-ang`,
/// `-defaults`. Only whole tokens are rewritten.
fn rewrite(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    args.into_iter()
        .map(|a| {
            let r = match a.to_str() {
                Some("+s") => "--sky=sun",
                Some("-s") => "--sky=nosun",
                Some("-c") => "--sky=overcast",
                Some("-i") => "--sky=intermediate",
                Some("+i") => "--sky=intermediate-sun",
                Some("-u") => "--sky=uniform",
                Some("-ang") => "--ang",
                Some("-defaults") => "--defaults",
                _ => return a,
            };
            OsString::from(r)
        })
        .collect()
}

fn lib_err(e: Error) -> Failure {
    match e {
        Error::Usage(m) => usage_error(m),
        e @ (Error::Csv(_) | Error::Encode(_)) => input_error(e.to_string()),
    }
}

fn main() -> ExitCode {
    let mut raw = std::env::args_os();
    let _ = raw.next();
    let args: Args =
        cliutil::parse_args_from(std::iter::once(OsString::from("genrad")).chain(rewrite(raw)));
    cliutil::run("genrad", || run(args))
}

fn run(args: Args) -> Result<(), Failure> {
    let mut out = Output::create(args.output.as_deref())?;
    if args.defaults {
        out.write_all(genrad::defaults_text().as_bytes())?;
        return out.finish();
    }
    if args.list_presets {
        for p in genrad::presets::PRESETS {
            writeln!(out, "{}\t{}\t{}", p.name, p.turbidity, p.description)?;
        }
        return out.finish();
    }
    let turbidity = match &args.turbidity {
        Some(s) => genrad::presets::parse_turbidity(s).map_err(usage_error)?,
        None => genrad::DEFAULT_TURBIDITY,
    };
    let site = Site {
        latitude: args.latitude,
        longitude: args.longitude,
        meridian: args.meridian,
        height: args.height,
    };
    let mut warnings = Warnings::new("genrad", args.strict);

    if args.table {
        if args.month.is_some() || args.ang.is_some() {
            return Err(usage_error(
                "--table averages whole months: give no date, hour or -ang",
            ));
        }
        site.check().map_err(usage_error)?;
        if let Some(w) = genrad::model::check_turbidity(turbidity, true).map_err(usage_error)? {
            warnings.warn("turbidity", &w)?;
        }
        let averaging = if args.thesis_average {
            Averaging::Thesis
        } else {
            Averaging::Mean
        };
        let rows = table::monthly_table(&site, turbidity, args.year, averaging);
        let measured = match &args.measured {
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .map_err(|e| input_error(format!("{}: cannot read: {e}", p.display())))?;
                Some(
                    table::read_csv(&text, &p.display().to_string())
                        .map_err(|e| lib_err(e.into()))?,
                )
            }
            None => None,
        };
        if let Some(p) = &args.plot {
            let info = genrad::plot::PlotInfo {
                site,
                turbidity,
                averaging,
                measured_name: args.measured.as_ref().map(|m| m.display().to_string()),
            };
            let format = genrad::plot::Format::from_path(p);
            let bytes = genrad::plot::render(&rows, measured.as_deref(), &info, format)
                .map_err(input_error)?;
            let mut f = Output::create(Some(p))?;
            f.write_all(&bytes)?;
            f.finish()?;
        }
        if args.validate {
            let m = measured.as_deref().unwrap_or_default();
            out.write_all(table::validation_markdown(&rows, m).as_bytes())?;
        } else if args.plot.is_none() || args.output.is_some() {
            let mut s = format!("{}\n", cliutil::provenance_line("genrad"));
            table::write_csv(&rows, &mut s);
            out.write_all(s.as_bytes())?;
        }
        warnings.summarize();
        return out.finish();
    }

    let sky = match args.sky.last() {
        None | Some(SkyArg::Sun) => SkyType::Sunny,
        Some(SkyArg::Nosun) => SkyType::ClearNoSun,
        Some(SkyArg::Overcast) => SkyType::Overcast,
        Some(SkyArg::Intermediate) => SkyType::Intermediate,
        Some(SkyArg::IntermediateSun) => SkyType::IntermediateSun,
        Some(SkyArg::Uniform) => SkyType::Uniform,
    };
    let timing = match (&args.ang, args.month, args.day, &args.hour) {
        (Some(a), None, None, None) => Timing::Angles {
            altitude: a[0],
            azimuth: a[1],
            date: args.date.as_ref().map(|d| (d[0], d[1])),
        },
        (None, Some(month), Some(day), Some(h)) => {
            if args.date.is_some() {
                return Err(usage_error(
                    "--date goes with -ang; the date is already given",
                ));
            }
            let (hour, solar) = genrad::parse_hour(h).map_err(usage_error)?;
            Timing::Date {
                month,
                day,
                hour,
                solar,
            }
        }
        (Some(_), ..) => {
            return Err(usage_error(
                "give either 'month day hour' or '-ang alt az', not both",
            ))
        }
        _ => {
            return Err(usage_error(
                "expected 'month day hour', '-ang alt az' or '-defaults' (see --help)",
            ))
        }
    };
    if args.solar_position == PositionArg::Spa && matches!(timing, Timing::Angles { .. }) {
        return Err(usage_error(
            "--solar-position spa needs a date and hour, not -ang",
        ));
    }
    let efficacy = if args.thesis {
        Efficacy::Thesis
    } else if args.efficacy == "perez" {
        Efficacy::Perez
    } else {
        match args.efficacy.parse::<f64>() {
            Ok(k) => Efficacy::Fixed(k),
            Err(_) => {
                return Err(usage_error(format!(
                    "luminous efficacy '{}' not understood, expected 'perez' or a number in lm/W",
                    args.efficacy
                )))
            }
        }
    };
    let generator = match args.units {
        None => Generator::Gensky,
        Some(0) => Generator::Gendaylit(PerezUnits::Visible),
        Some(1) => Generator::Gendaylit(PerezUnits::Solar),
        Some(_) => Generator::Gendaylit(PerezUnits::Luminance),
    };
    let req = Request {
        site,
        year: args.year,
        timing,
        daylight_saving: args.daylight_saving,
        turbidity,
        sky,
        ground_reflectance: args.ground,
        generator,
        solar_position: match args.solar_position {
            PositionArg::Ies => SolarPosition::Ies,
            PositionArg::Spa => SolarPosition::Spa,
        },
        exact_norm: args.exact_norm,
        gendaylit_day_zero: args.gendaylit_day_zero,
        efficacy,
    };
    let ev = genrad::evaluate(&req).map_err(lib_err)?;
    for w in &ev.warnings {
        let kind = if w.starts_with("sun") {
            "horizon"
        } else {
            "turbidity"
        };
        warnings.warn(kind, w)?;
    }
    if args.json {
        writeln!(out, "{}", genrad::json(&req, &ev).map_err(lib_err)?)?;
    } else if args.emit {
        let (text, _closure) = genrad::emit(&req, &ev, args.scene).map_err(lib_err)?;
        writeln!(out, "{}", cliutil::provenance_line("genrad"))?;
        out.write_all(text.as_bytes())?;
    } else {
        writeln!(out, "{}", genrad::command_line(&req, &ev).map_err(lib_err)?)?;
    }
    warnings.summarize();
    out.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn verify_cli() {
        Args::command().debug_assert();
    }

    #[test]
    fn gensky_spellings() {
        let v = rewrite(["3", "4", "+11", "-c", "-ang", "+s", "-s3"].map(OsString::from));
        assert_eq!(
            v,
            [
                "3",
                "4",
                "+11",
                "--sky=overcast",
                "--ang",
                "--sky=sun",
                "-s3"
            ]
            .map(OsString::from)
        );
    }
}
