use clap::Parser;
use cliutil::Failure;
use std::path::PathBuf;

mod common;

/// Check and order the punched holes of MOG polygons.
///
/// Each hole is assigned to the loop that contains it: holes must lie inside
/// their polygon's outer loop, in its plane, and no two loops may cross or
/// share an edge (they may touch at a vertex). Outer loops are wound
/// anticlockwise about the face normal (the outer loop's winding says which
/// side is the front, and it is kept), holes clockwise. A loop inside a hole
/// is an island and becomes a polygon of its own. Every other record passes
/// through unchanged, comments in order after this program's own provenance
/// line.
///
/// With --keyhole, each polygon with holes is written as one loop joined to
/// its holes by zero-width bridges that cross nothing, with the area kept
/// exactly: the form a Radiance `polygon` renders directly.
///
/// A hole outside its face, a crossing, or a tilted hole stops the run with
/// the polygon's location and object (exit 1, no output file). A zero-area
/// polygon is passed on with a warning (--strict makes it an error).
#[derive(Parser, Debug)]
#[command(
    name = "mogpunch",
    version,
    after_help = "EXAMPLES:
  cat 00001_polygons.mog | mogpunch | mogtri | mog2rad
      check the holes, then triangulate
  mogpunch --keyhole -o walls_keyhole.mog walls.mog
      one simple polygon per face, for Radiance directly"
)]
struct Args {
    /// MOG file; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Write to FILE instead of standard output (only on success).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: Option<PathBuf>,
    /// Write each face with holes as one loop with zero-width bridges.
    #[arg(short = 'k', long)]
    keyhole: bool,
    /// Treat warnings (zero-area polygons) as errors.
    #[arg(long)]
    strict: bool,
}

const PROG: &str = "mogpunch";

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run(PROG, || run(&args))
}

fn run(args: &Args) -> Result<(), Failure> {
    let (file, output) = (args.file.as_deref(), args.output.as_deref());
    common::filter(
        PROG,
        file,
        output,
        args.strict,
        |reader, writer, warnings, _| {
            // A refused warning (--strict) comes back as the run's error.
            let mut sink =
                |w: &mog::error::Warning| warnings.warn(w.kind, &w.to_string()).map_err(|_| ());
            mog::filter::punch(reader, writer, args.keyhole, &mut sink).map_err(common::failure)?;
            Ok(())
        },
    )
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
