//! The `mog2rad` program: parse the command line, call the library, map the result.

use clap::Parser;
use cliutil::{Failure, Output, Warnings};
use mog2rad::{DefsDir, Materials, Options, Segmentation, UnitsMode, UpMode};
use std::path::PathBuf;

const EXAMPLES: &str = "EXAMPLES:
  Convert a model; materials assumed opaque, tori as genworm worms (10 degrees a segment):
    mog2rad plant.mog -o plant.rad
  With the material library, so light sources and glass get overlap-free tori:
    mog2rad -M materials.rad plant.mog -o plant.rad && oconv materials.rad plant.rad > plant.oct
  Smoother pipes: at most 1 mm between the true torus and the primitives:
    mog2rad --torus-tolerance 0.001 plant.mog > plant.rad
  Keep instanced definitions in their own files, placed with !xform:
    eagle2mog --keep-instances site.asc | mog2rad --defs site.d -o site.rad
  A model naming library fixtures (instance lum.spot-narrow ...): the fixtures are
  written into the scene, their data files (lum.spot-narrow.dat) beside it:
    mog2rad office.mog -o office.rad && oconv office.rad > office.oct
  Fixtures from your own library folder (its index.toml), data files into lights/:
    mog2rad --luminaires mylib --data-dir lights office.mog -o office.rad";

/// Convert MOG geometry to a Radiance scene description.
///
/// Polygons become `polygon`s (a face with holes one keyhole polygon, a face
/// Radiance would call non-planar triangles), mesh faces `polygon`s,
/// spheres `sphere`s, pipes `cylinder`s (+ `ring` caps), reducers `cone`s,
/// discs `ring`s. Tori (curved pipes) become cylinders joined by spheres as
/// Radiance's genworm makes them, or, for non-opaque materials (light
/// sources, glass, translucent; known from -M), a faceted surface without
/// overlaps. Coordinates are written in metres with +Z up. The header says
/// what was written, dropped and assumed.
#[derive(Parser, Debug)]
#[command(name = "mog2rad", version, after_help = EXAMPLES)]
struct Args {
    /// MOG input file; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Write to FILE instead of standard output (replaced only on success).
    #[arg(short = 'o', value_name = "FILE")]
    output: Option<PathBuf>,
    /// Radiance material definitions: every material code used must be
    /// defined here, and non-opaque ones get overlap-free tori.
    #[arg(short = 'M', value_name = "FILE")]
    materials: Option<PathBuf>,
    /// Put PREFIX before every material code to make the modifier name.
    #[arg(long, value_name = "PREFIX", default_value = "")]
    prefix: String,
    /// Output units: `m` converts the MOG header's units to metres; `keep`
    /// writes coordinates as they are.
    #[arg(long, value_name = "m|keep", default_value = "m", value_parser = ["m", "keep"])]
    units: String,
    /// Output up axis: `z` turns a `up y` stream to Radiance's +Z up; `keep`
    /// leaves it.
    #[arg(long, value_name = "z|keep", default_value = "z", value_parser = ["z", "keep"])]
    up: String,
    /// Cut tori into one segment per DEG degrees of sweep.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 10.0,
        conflicts_with = "torus_tolerance"
    )]
    torus_step: f64,
    /// Cut tori into as few segments as keep the largest distance between
    /// the true torus and the primitives within LENGTH (output units).
    #[arg(long, value_name = "LENGTH")]
    torus_tolerance: Option<f64>,
    /// Write each instanced definition once into DIR/NAME.rad and place it
    /// with `!xform` lines (rotation, uniform scale and translation only;
    /// other instances are expanded). DIR is written into the lines as
    /// given: run oconv from the same directory. Without it every instance
    /// is expanded.
    #[arg(long, value_name = "DIR")]
    defs: Option<PathBuf>,
    /// The luminaire library an `instance lum.NAME` places from when the
    /// model does not define `lum.NAME`: a folder holding `index.toml`, or
    /// `none` (then such an instance is an error). Default: the library
    /// shipped with the toolchain.
    #[arg(long, value_name = "DIR|none")]
    luminaires: Option<PathBuf>,
    /// Write the placed luminaires' data files (`lum.NAME.dat`) into DIR.
    /// Default: beside `-o FILE`, else the current directory (Radiance
    /// finds them along RAYPATH's `.` when run from there).
    #[arg(long, value_name = "DIR")]
    data_dir: Option<PathBuf>,
    /// Treat warnings (dropped records) as errors.
    #[arg(long)]
    strict: bool,
}

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run("mog2rad", || run(args))
}

fn run(args: Args) -> Result<(), Failure> {
    let torus = match args.torus_tolerance {
        Some(t) if t > 0.0 && t.is_finite() => Segmentation::Tolerance(t),
        Some(t) => {
            return Err(cliutil::usage_error(format!(
                "--torus-tolerance '{t}'; expected a length > 0"
            )))
        }
        None if args.torus_step > 0.0 && args.torus_step <= 360.0 => {
            Segmentation::Step(args.torus_step)
        }
        None => {
            return Err(cliutil::usage_error(format!(
                "--torus-step '{}'; expected degrees in (0, 360]",
                args.torus_step
            )))
        }
    };
    let (materials, materials_name) = match &args.materials {
        Some(p) => {
            let name = p.display().to_string();
            let text = std::fs::read_to_string(p)
                .map_err(|e| cliutil::input_error(format!("{name}: cannot read: {e}")))?;
            (
                Some(
                    Materials::parse(&text, &name)
                        .map_err(|e| cliutil::input_error(e.to_string()))?,
                ),
                name,
            )
        }
        None => (None, String::new()),
    };
    let defs = args.defs.as_ref().map(|d| DefsDir {
        dir: d.clone(),
        reference: d.display().to_string(),
    });
    let opts = Options {
        units: if args.units == "keep" {
            UnitsMode::Keep
        } else {
            UnitsMode::Metres
        },
        up: if args.up == "keep" {
            UpMode::Keep
        } else {
            UpMode::Z
        },
        prefix: args.prefix.clone(),
        torus,
        materials,
        materials_name,
        defs,
        luminaires: match &args.luminaires {
            Some(d) if d.as_os_str() == "none" => None,
            Some(d) => Some(std::sync::Arc::new(
                mog2rad::Library::open(d).map_err(|e| cliutil::input_error(e.to_string()))?,
            )),
            None => Some(
                mog2rad::luminaires::bundled().map_err(|e| cliutil::input_error(e.to_string()))?,
            ),
        },
    };
    cliutil::grow_pipes();
    let (name, input) = cliutil::open_input(args.file.as_deref())?;
    // Large reads: fewer system calls, and fewer wake-ups of the writer at
    // a pipe's other end.
    let input = std::io::BufReader::with_capacity(READ_BYTES, input);
    // The output's system calls in a thread of their own (a gigabyte for a
    // large mesh): conversion goes on meanwhile.
    let mut out = cliutil::Background::new(Output::create(args.output.as_deref())?)?;
    let mut warnings = Warnings::new("mog2rad", args.strict);
    // A refused warning (--strict) comes back as the run's error.
    let mut warn = |w: &mog2rad::Warning| warnings.warn(w.kind, &w.to_string()).map_err(|_| ());
    let provenance = cliutil::provenance_line("mog2rad");
    let result = mog2rad::convert_text(input, &name, &mut out, &opts, &provenance, &mut warn);
    warnings.summarize();
    match result {
        Ok(report) => {
            out.finish()?.finish()?;
            // The scene is whole; its data files follow, each atomically.
            let dir = match (&args.data_dir, &args.output) {
                (Some(d), _) => d.clone(),
                (None, Some(o)) => o.parent().map(PathBuf::from).unwrap_or_default(),
                (None, None) => PathBuf::new(),
            };
            if !report.data_files.is_empty() && !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(&dir).map_err(|e| {
                    cliutil::input_error(format!("{}: cannot create: {e}", dir.display()))
                })?;
            }
            for (name, text) in &report.data_files {
                let mut f = Output::create(Some(&dir.join(name)))?;
                std::io::Write::write_all(&mut f, text.as_bytes()).map_err(Failure::from)?;
                f.finish()?;
            }
            Ok(())
        }
        Err(mog2rad::Error::Io(e)) => Err(Failure::from(e)),
        Err(e) => Err(Failure::Input(e.to_string())),
    }
}

/// Bytes read at a time.
const READ_BYTES: usize = 1 << 18;

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn verify_cli() {
        Args::command().debug_assert();
    }
}
