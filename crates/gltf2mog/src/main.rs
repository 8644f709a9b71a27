use clap::Parser;
use cliutil::{Failure, Output, Warnings};
use mog::import::MaterialMap;
use std::io::{Read, Write};
use std::path::PathBuf;

/// Convert a glTF 2.0 file (.gltf with embedded or external buffers, or .glb) to MOG.
///
/// Walks the default scene's node hierarchy (matrix and TRS transforms),
/// turns glTF's Y-up into MOG's Z-up (glTF x, y, z is MOG x, -z, y; metres),
/// and writes every triangle, strip and fan primitive as a shared-vertex mesh
/// with its normals and texture coordinates. Points and lines are skipped and
/// counted. Materials keep their names (through --map, or made safe for
/// Radiance) and their PBR base colour, metallic and roughness as `matinfo`.
/// Cameras become `# view NAME <Radiance view options>` comment lines.
/// Zero-area triangles are counted in a warning. Every index, type, stride
/// and byte range is checked first: a broken file is one error naming its
/// JSON path (`meshes[0].primitives[0].attributes.POSITION`), and writes
/// nothing.
#[derive(Parser, Debug)]
#[command(
    name = "gltf2mog",
    version,
    after_help = "EXAMPLES:
  gltf2mog Box.gltf > box.mog
  gltf2mog --map materials.map scene.glb | mogsplit
  gltf2mog --list-materials scene.glb > materials.map
  gltf2mog --keep-instances city.gltf -o city.mog
      a mesh used by many nodes is written once, as a define, and placed"
)]
struct Args {
    /// glTF (.gltf or .glb) file; `-` or none reads standard input (embedded buffers only).
    file: Option<PathBuf>,
    /// Write to FILE (atomically) instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Material map file: lines `NAME CODE`, `"name with blanks" CODE`, `* CODE`.
    #[arg(long, value_name = "FILE")]
    map: Option<PathBuf>,
    /// Print the material names the file uses and the codes they map to (a map file), and convert nothing.
    #[arg(long)]
    list_materials: bool,
    /// Write each mesh once as a MOG define and place it with instance records.
    #[arg(long)]
    keep_instances: bool,
    /// Treat warnings as errors.
    #[arg(long)]
    strict: bool,
}

const PROG: &str = "gltf2mog";

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run(PROG, || run(&args))
}

fn run(args: &Args) -> Result<(), Failure> {
    let map = match &args.map {
        None => MaterialMap::default(),
        Some(p) => {
            let name = p.display().to_string();
            let text = std::fs::read_to_string(p)
                .map_err(|e| Failure::Input(format!("{name}: cannot read map: {e}")))?;
            MaterialMap::parse(&text, &name).map_err(|e| Failure::Input(e.to_string()))?
        }
    };
    let mut opts = gltf2mog::Options {
        map,
        keep_instances: args.keep_instances,
        base_dir: None,
    };
    let name = cliutil::input_name(args.file.as_deref());
    // The whole file is converted in memory before anything is written (a
    // broken file writes nothing), so the records are collected here.
    let mut recs: Vec<mog::Located> = Vec::new();
    let report = match args.file.as_deref().filter(|p| p.as_os_str() != "-") {
        Some(p) => gltf2mog::import_path(p, &opts, &mut recs),
        None => {
            let mut bytes = Vec::new();
            std::io::stdin()
                .read_to_end(&mut bytes)
                .map_err(|e| Failure::Input(format!("{name}: cannot read: {e}")))?;
            opts.base_dir = None;
            gltf2mog::import(&bytes, &name, &opts, &mut recs)
        }
    }
    .map_err(|e| Failure::Input(e.to_string()))?;
    // Check every record before the first byte goes out: a record the
    // writer would refuse must not leave half a stream on standard output.
    if let Some(m) = recs.iter().find_map(|r| r.record.validate().err()) {
        return Err(Failure::Input(format!("{name}: cannot write MOG: {m}")));
    }
    let mut warnings = Warnings::new(PROG, args.strict);
    for w in &report.warnings {
        warnings.warn(w.kind, &w.message)?;
    }
    let mut out = Output::create(args.output.as_deref())?;
    if args.list_materials {
        out.write_all(report.materials.listing(&name).as_bytes())?;
        warnings.summarize();
        return out.finish();
    }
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
