use clap::Parser;
use cliutil::Failure;
use std::path::PathBuf;

mod common;

/// Triangulate MOG polygons and mesh faces.
///
/// Every polygon, concave or with holes, becomes 3-vertex polygons; every
/// mesh `face` of more than three vertices becomes 3-index faces of the same
/// vertex table (so normals and texture coordinates stay with them). The
/// triangles are made of the input's own vertices, never moved; they cover
/// the face exactly (total area kept to rounding), lie inside it, face the
/// same way, and none has zero area. Slightly non-planar faces are
/// triangulated in their best-fit plane. Triangles and every other record
/// pass through unchanged, comments in order after this program's own
/// provenance line.
///
/// A face whose holes lie outside it, whose loops cross, or whose hole is
/// tilted out of its plane stops the run with its location and object
/// (exit 1, no output file). Zero-area polygons and faces are dropped with a
/// warning (--strict makes it an error).
#[derive(Parser, Debug)]
#[command(
    name = "mogtri",
    version,
    after_help = "EXAMPLES:
  cat 00001_polygons.mog | mogpunch | mogtri | mogshare | mog2rad
      the thesis pipeline for one material
  mogtri -o house_tri.mog house.mog
      triangulate a whole model"
)]
struct Args {
    /// MOG file; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Write to FILE instead of standard output (only on success).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: Option<PathBuf>,
    /// Treat warnings (zero-area faces) as errors.
    #[arg(long)]
    strict: bool,
}

const PROG: &str = "mogtri";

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
            mog::filter::triangulate(reader, writer, &mut sink).map_err(common::failure)?;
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
