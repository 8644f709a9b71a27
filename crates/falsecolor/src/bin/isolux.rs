//! isolux: isolux contour lines of a sensor grid as SVG or GeoJSON.

use std::io::{Read, Write};
use std::path::PathBuf;

use clap::{Parser, ValueEnum};
use cliutil::{input_error, usage_error, Failure, Output};
use falsecolor::{contour, grid, scale, Palette, Scale};

const EXAMPLES: &str = "EXAMPLES:
  Isolux lines of the test room's work plane, as a drawing:
    isolux -o isolux.svg out/testroom/illuminance.txt
  Every 100 lux, as GeoJSON for a GIS:
    isolux --step 100 -o isolux.geojson out/testroom/illuminance.txt
  Chosen levels:
    isolux --levels 300,500,750 -o task.svg illuminance.txt";

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Fmt {
    /// A labelled drawing over the plan (vectors)
    Svg,
    /// A FeatureCollection of LineStrings with their lux level
    Geojson,
    /// The drawing as a bitmap
    Png,
}

/// isolux: isolux contour lines of a sensor grid, as vectors.
///
/// Reads a sensor grid (lines of 'x y z lux': radtrace --lux output beside
/// its points, on a rectilinear plan grid) and traces lines of equal
/// illuminance by marching squares (linear interpolation along cell edges;
/// the saddle cases decided by the cell's mean). Writes SVG: the lines over
/// the plan of the sensors in metres, each labelled in lux, with a colour
/// key, printing cleanly at any scale; or GeoJSON (RFC 7946): one
/// LineString feature per line with its level in the 'lux' property, in the
/// model's plan metres. The format follows the output name's extension
/// (.svg, .geojson or .json, .png) or --format; standard output is SVG.
///
/// Levels are round numbers (1, 2, 2.5 or 5 times a power of ten) between
/// the least and greatest value, about -n of them, unless --step or
/// --levels says otherwise.
///
/// Exit status: 0 success; 1 bad input (unreadable file, a malformed grid,
/// located as file:line:col); 2 bad usage.
#[derive(Parser, Debug)]
#[command(name = "isolux", version, after_help = EXAMPLES)]
struct Args {
    /// Sensor grid; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Write to FILE (atomically) instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: Option<PathBuf>,
    /// Output format (default: from the output name, else svg).
    #[arg(long, value_enum)]
    format: Option<Fmt>,
    /// About how many round levels to draw.
    #[arg(short = 'n', value_name = "N", default_value_t = 8,
          value_parser = clap::value_parser!(u32).range(1..=100))]
    count: u32,
    /// Levels every STEP lux (multiples of STEP).
    #[arg(long, value_name = "LUX", conflicts_with = "levels")]
    step: Option<f64>,
    /// Exactly these levels, comma-separated (lux).
    #[arg(long, value_name = "L1,L2,..", value_delimiter = ',')]
    levels: Option<Vec<f64>>,
    /// Top of the colour scale for the lines (default: the greatest value, rounded up).
    #[arg(short = 's', value_name = "MAX")]
    scale: Option<f64>,
    /// Label (unit) of the values.
    #[arg(short = 'l', value_name = "LABEL", default_value = "lux")]
    label: String,
    /// Palette of the lines: def, spec, hot, eco or pm3d.
    #[arg(long = "pal", value_name = "NAME", default_value = "def")]
    palette: String,
    /// Title above the drawing (default: the input's name).
    #[arg(long, value_name = "TEXT")]
    title: Option<String>,
    /// Keep grid sensors that saw no light (0 lux); by default they are
    /// taken to stand inside geometry and left out.
    #[arg(long)]
    keep_dark: bool,
    /// Width of the drawing in pixels (SVG user units).
    #[arg(long, value_name = "PX", default_value_t = 1000,
          value_parser = clap::value_parser!(u32).range(500..=8000))]
    width: u32,
}

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run("isolux", || run(&args))
}

fn run(args: &Args) -> Result<(), Failure> {
    let palette = Palette::from_name(&args.palette).ok_or_else(|| {
        usage_error(format!(
            "unknown palette '{}', expected def, spec, hot, eco or pm3d",
            args.palette
        ))
    })?;
    let format = args.format.unwrap_or_else(|| {
        match args
            .output
            .as_deref()
            .and_then(|p| p.extension())
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("geojson") | Some("json") => Fmt::Geojson,
            Some("png") => Fmt::Png,
            _ => Fmt::Svg,
        }
    });
    if let Some(s) = args.step {
        if !(s.is_finite() && s > 0.0) {
            return Err(usage_error(format!("--step '{s}': expected lux above 0")));
        }
    }
    if let Some(l) = &args.levels {
        if let Some(bad) = l.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(usage_error(format!(
                "--levels: '{bad}' is not an illuminance >= 0"
            )));
        }
    }
    if let Some(s) = args.scale {
        if !(s.is_finite() && s > 0.0) {
            return Err(usage_error(format!(
                "-s '{s}': expected a scale maximum above 0"
            )));
        }
    }
    let (name, mut reader) = cliutil::open_input(args.file.as_deref())?;
    let mut text = String::new();
    reader
        .read_to_string(&mut text)
        .map_err(|e| input_error(format!("{name}: cannot read as text: {e}")))?;
    let mut g = grid::parse(&text, &name).map_err(|e| input_error(e.to_string()))?;
    let dark = if args.keep_dark { 0 } else { g.drop_dark() };
    let levels = match (&args.levels, args.step) {
        (Some(l), _) => {
            let mut l = l.clone();
            l.sort_by(f64::total_cmp);
            l.dedup();
            l
        }
        (None, Some(step)) => {
            let (lo, hi) = g
                .present()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            chart::ticks::ticks_with_step(lo, hi, step)
                .into_iter()
                .filter(|l| *l > lo && *l < hi)
                .collect()
        }
        (None, None) => contour::round_levels(&g, args.count as usize),
    };
    let lines = contour::contours(&g, &levels);
    let command = cliutil::command_line("isolux");
    let bytes = match format {
        Fmt::Geojson => {
            let j = falsecolor::geojson(&lines);
            // The command as a foreign member, GeoJSON's provenance line.
            let quoted = serde_json::to_string(&command).unwrap_or_default();
            j.replacen("{", &format!("{{\"generator\":{quoted},"), 1)
                .into_bytes()
        }
        Fmt::Svg | Fmt::Png => {
            let max = args
                .scale
                .unwrap_or_else(|| scale::auto_max(g.present(), 8));
            let mut s = Scale::new(max);
            s.palette = palette;
            let title = args
                .title
                .clone()
                .unwrap_or_else(|| format!("Isolux lines: {name}"));
            let fig = falsecolor::isolux_figure_noting(&g, &lines, &s, &title, &args.label, dark);
            let size = falsecolor::isolux_size(&g, args.width);
            if format == Fmt::Svg {
                let svg = fig.svg(size).map_err(|e| input_error(e.to_string()))?;
                falsecolor::with_provenance(&svg, &command).into_bytes()
            } else {
                fig.png(size).map_err(|e| input_error(e.to_string()))?
            }
        }
    };
    let mut out = Output::create(args.output.as_deref())?;
    out.write_all(&bytes)?;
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
}
