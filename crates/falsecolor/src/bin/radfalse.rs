//! radfalse: false colour of an irradiance picture or a sensor grid.

use std::ffi::OsString;
use std::io::{Read, Write};
use std::path::PathBuf;

use clap::Parser;
use cliutil::{input_error, usage_error, Failure, Output};
use falsecolor::{grid, picture, scale, Palette, Scale};

const EXAMPLES: &str = "EXAMPLES:
  A false-colour plan of a sensor grid (radtrace --lux beside its points):
    radfalse -s 1000 -o plan.png out/testroom/illuminance.txt
  The same as SVG, on a log scale of 2 decades below 2000 lux:
    radfalse -s 2000 -log 2 -o plan.svg out/testroom/illuminance.txt
  An irradiance picture (rpict -i or radpict -i) with an automatic scale:
    radfalse -s a -n 10 -o lux.png irradiance.hdr";

/// radfalse: illuminance in false colour, with a legend in lux.
///
/// Reads a Radiance HDR picture made with -i (irradiance), or a sensor grid
/// (lines of 'x y z lux', radtrace --lux output beside its points), and
/// writes a false-colour picture with a colour bar labelled in lux: a PNG,
/// or for a sensor grid also SVG when the output name ends in .svg. A grid
/// is drawn as a plan in metres, one cell per sensor with its value printed.
///
/// The options mean what they mean to Radiance's falsecolor: -s the value at
/// the top of the scale ('a' for automatic: the largest value, or for a
/// picture its 99th percentile so that a light source in view does not
/// flatten the scale, rounded up to a multiple of a round step, with the divisions near -n that this takes,
/// so the legend reads 0, 250, 500 ...), -n the number of legend divisions, -l the label (the
/// unit) of the legend, -log the decades below the maximum for a log scale,
/// -m the multiplier from picture values to the label's unit (179 lm/W for
/// a picture; grid values are lux already and -m defaults to 1), -pal the
/// palette, -d the most decimals in the legend, -cp bands of flat colour.
/// Values at or above -s take the top colour.
///
/// Exit status: 0 success; 1 bad input (unreadable file, a malformed grid
/// or picture, located as file:line:col); 2 bad usage.
#[derive(Parser, Debug)]
#[command(name = "radfalse", version, after_help = EXAMPLES, allow_negative_numbers = true)]
struct Args {
    /// Picture or sensor grid; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Write to FILE (atomically): SVG if it ends in .svg (grids only), else PNG.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: Option<PathBuf>,
    /// Top of the scale, in the legend's unit, or 'a' (auto).
    #[arg(short = 's', value_name = "MAX|a", default_value = "1000")]
    scale: String,
    /// Number of legend divisions.
    #[arg(short = 'n', value_name = "N", default_value_t = 8,
          value_parser = clap::value_parser!(u32).range(1..=50))]
    ndivs: u32,
    /// Legend label: the unit of the values.
    #[arg(short = 'l', value_name = "LABEL", default_value = "lux")]
    label: String,
    /// Log scale over DECADES below the maximum (falsecolor's -log).
    #[arg(long = "log", value_name = "DECADES")]
    decades: Option<f64>,
    /// Multiplier from input values to the label's unit (default 179 for pictures, 1 for grids).
    #[arg(short = 'm', value_name = "MULT")]
    mult: Option<f64>,
    /// Palette: def, spec, hot, eco or pm3d (falsecolor's -pal).
    #[arg(long = "pal", value_name = "NAME", default_value = "def")]
    palette: String,
    /// Most decimal places in legend values.
    #[arg(short = 'd', value_name = "DIGITS", default_value_t = 3,
          value_parser = clap::value_parser!(u32).range(0..=9))]
    digits: u32,
    /// Flat bands of colour, one per division (falsecolor's -cp).
    #[arg(long = "cp")]
    bands: bool,
    /// Title above the picture (default: the input's name).
    #[arg(long, value_name = "TEXT")]
    title: Option<String>,
    /// Keep grid sensors that saw no light (0 lux); by default they are
    /// taken to stand inside geometry and left out.
    #[arg(long)]
    keep_dark: bool,
    /// Width of the output in pixels (SVG user units).
    #[arg(long, value_name = "PX", default_value_t = 1000,
          value_parser = clap::value_parser!(u32).range(500..=8000))]
    width: u32,
}

/// falsecolor's single-dash words turned into clap's long options.
fn rewrite(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    args.into_iter()
        .map(|a| match a.to_str() {
            Some("-log") => "--log".into(),
            Some("-pal") => "--pal".into(),
            Some("-cp") => "--cp".into(),
            _ => a,
        })
        .collect()
}

fn main() -> std::process::ExitCode {
    let mut raw = std::env::args_os();
    let _ = raw.next();
    let rest: Vec<OsString> = raw.collect();
    if rest.len() == 1 && rest[0] == "--generate-man" {
        return match cliutil::man_page(<Args as clap::CommandFactory>::command()) {
            Ok(page) => {
                let _ = std::io::stdout().write_all(&page);
                std::process::ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("radfalse: cannot render man page: {e}");
                std::process::ExitCode::from(1)
            }
        };
    }
    let args: Args =
        cliutil::parse_args_from(std::iter::once(OsString::from("radfalse")).chain(rewrite(rest)));
    cliutil::run("radfalse", || run(&args))
}

fn run(args: &Args) -> Result<(), Failure> {
    let palette = Palette::from_name(&args.palette).ok_or_else(|| {
        usage_error(format!(
            "unknown palette '{}', expected def, spec, hot, eco or pm3d",
            args.palette
        ))
    })?;
    if let Some(d) = args.decades {
        if !(d.is_finite() && d > 0.0 && d <= 20.0) {
            return Err(usage_error(format!(
                "-log '{d}': expected decades above 0, up to 20"
            )));
        }
    }
    if let Some(m) = args.mult {
        if !(m.is_finite() && m > 0.0) {
            return Err(usage_error(format!(
                "-m '{m}': expected a multiplier above 0"
            )));
        }
    }
    let auto = args.scale.starts_with(['a', 'A']);
    let fixed = if auto {
        None
    } else {
        match args.scale.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Some(v),
            _ => {
                return Err(usage_error(format!(
                    "-s '{}': expected a scale maximum above 0 or 'a'",
                    args.scale
                )))
            }
        }
    };
    let (name, mut reader) = cliutil::open_input(args.file.as_deref())?;
    let mut bytes = Vec::new();
    reader
        .read_to_end(&mut bytes)
        .map_err(|e| input_error(format!("{name}: cannot read: {e}")))?;
    let svg = args
        .output
        .as_deref()
        .map(|p| chart::Format::from_path(p) == chart::Format::Svg)
        .unwrap_or(false);
    let title = args
        .title
        .clone()
        .unwrap_or_else(|| format!("False colour: {name}"));
    let mk_scale = |values: &mut dyn Iterator<Item = f64>| {
        let (max, ndivs) = match fixed {
            Some(m) => (m, args.ndivs as usize),
            None => scale::auto_scale(values, args.ndivs as usize),
        };
        let mut s = Scale::new(max);
        s.ndivs = ndivs;
        s.decades = args.decades.unwrap_or(0.0);
        s.palette = palette;
        s.digits = args.digits as usize;
        s.bands = args.bands;
        s
    };
    let out_bytes = if picture::is_picture(&bytes) {
        if svg {
            return Err(usage_error(
                "a picture's false colour is a PNG: name the output .png",
            ));
        }
        let p = picture::read(&bytes, &name, args.mult.unwrap_or(179.0))
            .map_err(|e| input_error(e.to_string()))?;
        // A light source in view is far brighter than anything it lights:
        // 'a' scales a picture to its 99th percentile, as falsecolor scales
        // to the top of its histogram rather than to the brightest pixel.
        let mut sorted: Vec<f64> = p.values.iter().copied().filter(|v| v.is_finite()).collect();
        sorted.sort_by(f64::total_cmp);
        let p99 = sorted
            .get((sorted.len() * 99 / 100).min(sorted.len().saturating_sub(1)))
            .copied()
            .unwrap_or(0.0);
        let s = mk_scale(&mut std::iter::once(p99));
        let fig = falsecolor::picture_figure(&p, &s, &title, &args.label);
        fig.png(falsecolor::picture_size(&p, args.width))
            .map_err(|e| input_error(e.to_string()))?
    } else {
        let text = String::from_utf8(bytes).map_err(|_| {
            input_error(format!(
                "{name}: neither a Radiance picture nor a text sensor grid"
            ))
        })?;
        let mut g = grid::parse(&text, &name).map_err(|e| input_error(e.to_string()))?;
        let dark = if args.keep_dark { 0 } else { g.drop_dark() };
        if let Some(m) = args.mult {
            for v in g.values.iter_mut().flatten() {
                *v *= m;
            }
        }
        let s = mk_scale(&mut g.present());
        let fig = falsecolor::plan_figure_noting(&g, &s, &title, &args.label, dark);
        let size = falsecolor::plan_size(&g, args.width);
        if svg {
            let body = fig.svg(size).map_err(|e| input_error(e.to_string()))?;
            falsecolor::with_provenance(&body, &cliutil::command_line("radfalse")).into_bytes()
        } else {
            fig.png(size).map_err(|e| input_error(e.to_string()))?
        }
    };
    let mut out = Output::create(args.output.as_deref())?;
    out.write_all(&out_bytes)?;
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
    fn falsecolor_spellings() {
        let v = rewrite(["-log", "2", "-pal", "hot", "-cp", "-s"].map(OsString::from));
        assert_eq!(
            v,
            ["--log", "2", "--pal", "hot", "--cp", "-s"].map(OsString::from)
        );
    }
}
