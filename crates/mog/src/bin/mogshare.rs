use clap::Parser;
use cliutil::Failure;
use std::path::PathBuf;

mod common;

/// Rewrite polygons as shared-vertex mesh blocks, or undo it.
///
/// Each run of hole-free polygons under one material and object becomes a
/// `vertices` table with one `face` per polygon; equal vertices are welded
/// (with --tolerance, also vertices within that distance of an earlier one,
/// which keeps its coordinates). Faces keep their vertex order, so fronts stay
/// fronts. Polygons with holes, other primitives and existing mesh blocks pass
/// through unchanged (run mogtri or mogpunch --keyhole first to share holed
/// faces). A polygon that welding reduces below three vertices is dropped with
/// a warning. --unshare writes every mesh face back as a polygon.
#[derive(Parser, Debug)]
#[command(
    name = "mogshare",
    version,
    after_help = "EXAMPLES:
  cat 00001_polygons.mog | mogpunch | mogtri | mogshare | mog2rad > 00001.rad
  mogshare --tolerance 0.0005 scan.mog -o scan-welded.mog
      weld vertices within half a millimetre (units m)
  mogshare --unshare mesh.mog | mogcheck"
)]
struct Args {
    /// MOG file; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Write to FILE (atomically) instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Weld vertices within this distance (in the stream's units).
    #[arg(short, long, value_name = "DIST", default_value_t = 0.0, value_parser = parse_tolerance)]
    tolerance: f64,
    /// Start a new vertex table after this many vertices (0: no limit).
    #[arg(long, value_name = "N", default_value_t = 0)]
    max_vertices: usize,
    /// Write mesh faces as polygons instead.
    #[arg(long, conflicts_with_all = ["tolerance", "max_vertices"])]
    unshare: bool,
    /// Treat warnings as errors.
    #[arg(long)]
    strict: bool,
}

fn parse_tolerance(s: &str) -> Result<f64, String> {
    let t: f64 = s
        .parse()
        .map_err(|_| format!("expected a distance, found '{s}'"))?;
    if t.is_finite() && t >= 0.0 {
        Ok(t)
    } else {
        Err(format!("expected a finite distance >= 0, found '{s}'"))
    }
}

const PROG: &str = "mogshare";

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
        |reader, w, warnings, name| {
            if args.unshare {
                let st = mog::share::unshare(reader, w).map_err(common::failure)?;
                if st.attributes_lost > 0 {
                    warnings.warn(
                "attributes",
                &format!("{name}: {} faces lost their vertex normals or texture coordinates (a polygon has none)", st.attributes_lost),
            )?;
                }
            } else {
                let opts = mog::share::ShareOptions {
                    tolerance: args.tolerance,
                    max_vertices: args.max_vertices,
                };
                let st = mog::share::share(reader, w, &opts).map_err(common::failure)?;
                if st.with_holes > 0 {
                    warnings.warn(
                "holes",
                &format!(
                    "{name}: {} polygons with holes passed through unshared (a face has no holes: run mogtri or mogpunch --keyhole first)",
                    st.with_holes
                ),
            )?;
                }
                if st.collapsed > 0 {
                    warnings.warn(
                        "collapsed",
                        &format!(
                    "{name}: {} polygons fell below 3 vertices when welded and were dropped",
                    st.collapsed
                ),
                    )?;
                }
            }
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
