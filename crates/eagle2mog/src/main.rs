use clap::Parser;
use cliutil::{Failure, Output, Warnings};
use std::path::PathBuf;

/// Convert an EAGLE ASCII export to MOG.
///
/// Reads the ASCII file EAGLE writes (docs/formats/eagle-ascii.md) and writes
/// the MOG stream: faces become polygons (with their punched holes), extruded
/// solids become their outward-facing faces, pipes, reducers, spheres, tori
/// and discs become the MOG primitives of the same name. Sub-models are
/// expanded recursively, as EAGLE's own export does, unless --keep-instances.
/// Lines, arcs, circles and annotation have no surface: they are skipped and
/// counted in one warning. An element without a material code takes 00001.
#[derive(Parser, Debug)]
#[command(
    name = "eagle2mog",
    version,
    after_help = "EXAMPLES:
  eagle2mog tree.asc | mogsplit
      the thesis's lollipop tree: 00001_polygons.mog 00001_reducers.mog 00001_spheres.mog
  eagle2mog --keep-instances reception.asc -o reception.mog
      keep sub-models as MOG define/instance records
  eagle2mog --strict model.asc > model.mog
      fail on any warning (skipped annotation, colour conflicts)"
)]
struct Args {
    /// EAGLE ASCII file; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Write to FILE (atomically) instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Keep sub-models as MOG define/instance records instead of expanding them.
    #[arg(long)]
    keep_instances: bool,
    /// Treat warnings as errors.
    #[arg(long)]
    strict: bool,
}

const PROG: &str = "eagle2mog";

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run(PROG, || run(&args))
}

fn run(args: &Args) -> Result<(), Failure> {
    let (name, input) = cliutil::open_input(args.file.as_deref())?;
    let opts = eagle2mog::Options {
        keep_instances: args.keep_instances,
    };
    let mut recs: Vec<mog::Located> = Vec::new();
    let report = eagle2mog::import(input, &name, &opts, &mut recs)
        .map_err(|e| Failure::Input(e.to_string()))?;
    // Check every record before the first byte goes out: a record the
    // writer would refuse must not leave half a stream on standard output.
    if let Some((l, m)) = recs
        .iter()
        .find_map(|r| r.record.validate().err().map(|m| (&r.loc, m)))
    {
        return Err(Failure::Input(format!("{l}: cannot write MOG: {m}")));
    }
    let mut warnings = Warnings::new(PROG, args.strict);
    for w in &report.warnings {
        warnings.warn(w.kind, &w.message)?;
    }
    let out = Output::create(args.output.as_deref())?;
    let mut w = mog::write::Writer::new(out, &cliutil::provenance_line(PROG))?;
    for r in &recs {
        w.write(&r.record)?;
    }
    w.finish()?;
    warnings.summarize();
    w.into_inner().finish()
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
