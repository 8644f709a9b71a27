use clap::Parser;
use cliutil::Failure;
use std::io::Write;
use std::path::PathBuf;

mod common;

/// Summarise a MOG stream: record counts, materials, bounding box, area.
///
/// Counts are of the records as written (meshes = vertex tables, faces
/// counted apart, holes of polygons counted apart). Materials, bounding box
/// and area are of the placed scene, instances expanded: what a renderer sees.
/// The box is the exact extent of every surface with its radii (a sphere
/// reaches r beyond its centre, a pipe the rims of its end circles, a torus
/// section its tube), in metres; the area is in square metres: polygons less
/// their holes, spheres, pipe and cone walls (plus end discs when capped),
/// torus sections, discs. A polygon or face off its plane has two areas:
/// `area` is its Newell area (the length of its Newell normal, i.e. the area
/// of its projection on its best-fit plane; `area_method` "newell" in
/// --json), `area tri` (`area_triangulated`) the sum of the triangles mogtri
/// would make of it; they are equal for planar faces. origin and up are
/// reported, not applied.
#[derive(Parser, Debug)]
#[command(
    name = "moginfo",
    version,
    after_help = "EXAMPLES:
  moginfo tree.mog
  eagle2mog tree.asc | moginfo --json
  moginfo --json scene.mog | jq -c .bbox     # the ZONE for a .rif file"
)]
struct Args {
    /// MOG file; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Print one JSON object instead of the text report.
    #[arg(long)]
    json: bool,
    /// Write to FILE (atomically) instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

const PROG: &str = "moginfo";

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run(PROG, || run(&args))
}

fn run(args: &Args) -> Result<(), Failure> {
    let (name, input) = cliutil::open_input(args.file.as_deref())?;
    let info = mog::info::info(mog::read::Reader::new(input, &name)).map_err(common::failure)?;
    let mut out = cliutil::Output::create(args.output.as_deref())?;
    if args.json {
        writeln!(out, "{}", info.to_json())?;
    } else {
        out.write_all(info.to_text().as_bytes())?;
    }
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
