use clap::Parser;
use cliutil::Failure;
use std::io::Write;
use std::path::PathBuf;

mod common;

/// Split a MOG stream into one file per material code and primitive kind.
///
/// Writes CODE_KIND.mog files (00001_polygons.mog, 00001_reducers.mog,
/// 00001_spheres.mog, ...: the kinds are polygons, spheres, cylinders,
/// reducers, tori, discs, meshes and instances) into DIR, each a complete MOG
/// stream with the input's header, and prints the names it wrote, one a line,
/// sorted, so make or a shell loop can pick them up. Existing files of the same
/// names are replaced; on bad input no file is written at all. Instance files
/// carry the definitions their instances use. Characters a file name cannot
/// hold are written %XX.
#[derive(Parser, Debug)]
#[command(
    name = "mogsplit",
    version,
    after_help = "EXAMPLES:
  eagle2mog tree.asc | mogsplit
      prints 00001_polygons.mog 00001_reducers.mog 00001_spheres.mog
  mogsplit -d build/geom scene.mog
      writes into build/geom/ and prints build/geom/CODE_KIND.mog names
  for f in $(mogsplit scene.mog); do mog2rad $f > ${f%.mog}.rad; done"
)]
struct Args {
    /// MOG file; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Directory to write the files into (created if missing).
    #[arg(short = 'd', long = "dir", value_name = "DIR", default_value = ".")]
    dir: PathBuf,
}

const PROG: &str = "mogsplit";

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run(PROG, || run(&args))
}

fn run(args: &Args) -> Result<(), Failure> {
    let (name, input) = cliutil::open_input(args.file.as_deref())?;
    let reader = mog::read::Reader::new(input, &name);
    let opts = mog::split::SplitOptions {
        dir: args.dir.clone(),
        provenance: cliutil::provenance_line(PROG),
    };
    let names = mog::split::split(reader, &opts).map_err(common::failure)?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for n in &names {
        writeln!(out, "{}", mog::split::display_name(n))?;
    }
    out.flush()?;
    Ok(())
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
