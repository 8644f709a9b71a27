use clap::Parser;
use cliutil::{Failure, Output, Warnings};
use mog::import::MaterialMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Convert a Wavefront OBJ file (and its .mtl libraries) to MOG.
///
/// Each group or object with one material becomes a shared-vertex mesh (a
/// `vertices` table with the normals and texture coordinates the faces use,
/// then `face` records). Faces stay n-gons, so `mogtri` can triangulate
/// concave ones correctly. Negative (relative) indices are resolved. `usemtl`
/// names become material codes through --map, or pass through made safe for
/// Radiance; .mtl colours are recorded as `matinfo` (a missing .mtl is a
/// warning). `l` and `p` elements, a vertex weight w and standard statements
/// MOG cannot keep (free-form geometry, display attributes) are counted in
/// warnings. Faces stream out as they are read, so memory stays flat in the
/// number of faces. Errors name the file, line and column; a file found
/// broken before its first MiB of output writes nothing.
#[derive(Parser, Debug)]
#[command(
    name = "obj2mog",
    version,
    after_help = "EXAMPLES:
  obj2mog chair.obj > chair.mog
  obj2mog --map materials.map office.obj | mogsplit
      map usemtl names to library codes (docs/formats/material-map.md)
  obj2mog --list-materials office.obj > materials.map
      list the material names and the codes they get; edit it into a map
  obj2mog --units mm part.obj | mogtri | mog2rad > part.rad"
)]
struct Args {
    /// OBJ file; `-` or none reads standard input (mtllib then relative to the current directory).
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
    /// Unit of the file's coordinates, for the MOG header.
    #[arg(long, default_value = "m", value_parser = ["m", "mm", "cm", "ft", "in"])]
    units: String,
    /// Up axis of the file, for the MOG header (obj2rad keeps coordinates as they are: z).
    #[arg(long, default_value = "z", value_parser = ["z", "y"])]
    up: String,
    /// Treat warnings as errors.
    #[arg(long)]
    strict: bool,
}

const PROG: &str = "obj2mog";

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run(PROG, || run(&args))
}

fn read_map(path: Option<&Path>) -> Result<MaterialMap, Failure> {
    let Some(p) = path else {
        return Ok(MaterialMap::default());
    };
    let name = p.display().to_string();
    let text = std::fs::read_to_string(p)
        .map_err(|e| Failure::Input(format!("{name}: cannot read map: {e}")))?;
    MaterialMap::parse(&text, &name).map_err(|e| Failure::Input(e.to_string()))
}

fn run(args: &Args) -> Result<(), Failure> {
    let map = read_map(args.map.as_deref())?;
    let stdin = args.file.as_deref().is_none_or(|p| p.as_os_str() == "-");
    let name = cliutil::input_name(args.file.as_deref());
    let mut opts = obj2mog::Options {
        map,
        units: mog::Units::from_token(&args.units).expect("clap checked the unit"),
        up: mog::UpAxis::from_token(&args.up).expect("clap checked the axis"),
        base_dir: PathBuf::from("."),
    };
    let (_, input) = cliutil::open_input(args.file.as_deref())?;
    // A buffer of megabytes: vertex lines are read two halves of it at a
    // time (its reads pass the small buffer underneath).
    let input = std::io::BufReader::with_capacity(obj2mog::stream::READ_BYTES, input);
    if !stdin {
        let p = args.file.as_deref().expect("a file");
        if let Some(d) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            opts.base_dir = d.to_path_buf();
        }
    }
    if args.list_materials {
        // Read everything, write no records: only the names are wanted.
        let mut none = |_: mog::Located| Ok(());
        let report = obj2mog::import(input, &name, &opts, &mut none).map_err(failure)?;
        let mut warnings = Warnings::new(PROG, args.strict);
        for w in &report.warnings {
            warnings.warn(w.kind, &w.message)?;
        }
        let mut out = Output::create(args.output.as_deref())?;
        out.write_all(report.materials.listing(&name).as_bytes())?;
        warnings.summarize();
        return out.finish();
    }
    // Records stream out as they are read: the pipe's next stage starts
    // after the first MiB and memory stays flat. A file found broken (or a
    // warning under --strict) before then writes nothing; a later error ends
    // a partial stream on standard output (exit 1) and leaves no `-o` file.
    cliutil::grow_pipes();
    let out = Deferred {
        // Large writes from a thread of their own: this stage goes on
        // converting while a burst of output waits for room in the pipe.
        out: cliutil::Background::new(Output::create(args.output.as_deref())?)?,
        buf: Vec::with_capacity(DEFER),
        through: false,
    };
    let mut sink = MogOut(mog::write::Writer::new(
        out,
        &cliutil::provenance_line(PROG),
    )?);
    let report = obj2mog::import(input, &name, &opts, &mut sink).map_err(failure)?;
    let w = &mut sink.0;
    let mut warnings = Warnings::new(PROG, args.strict);
    for wn in &report.warnings {
        warnings.warn(wn.kind, &wn.message)?;
    }
    w.finish()?;
    warnings.summarize();
    let out = sink.0.into_inner().finish()?;
    out.finish()?.finish()
}

/// Records written as they come; a face the importer keeps is written
/// without a copy.
struct MogOut<W: Write>(mog::write::Writer<W>);

impl<W: Write> mog::import::Sink for MogOut<W> {
    fn record(&mut self, r: mog::Located) -> std::io::Result<()> {
        self.0.write(&r.record)
    }
    fn record_ref(&mut self, r: &mog::Located) -> std::io::Result<()> {
        self.0.write(&r.record)
    }
    fn vertices_text(
        &mut self,
        r: &mog::Located,
        text: &mog::text::VertexText,
    ) -> std::io::Result<()> {
        self.0.write_vertices_text(&r.record, text)
    }
    fn faces(
        &mut self,
        _file: &std::sync::Arc<str>,
        indices: &[u32],
        arities: &[u32],
        _lines: &[(u32, u32)],
    ) -> std::io::Result<()> {
        self.0.write_faces(indices, arities)
    }
}

/// Output held back until this many bytes.
const DEFER: usize = 1 << 20;

/// Holds the first [`DEFER`] bytes back, then writes through.
struct Deferred<W: Write> {
    out: W,
    buf: Vec<u8>,
    through: bool,
}

impl<W: Write> Write for Deferred<W> {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        if self.through {
            return self.out.write(b);
        }
        self.buf.extend_from_slice(b);
        if self.buf.len() >= DEFER {
            self.out.write_all(&self.buf)?;
            self.buf = Vec::new();
            self.through = true;
        }
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        if self.through {
            self.out.flush()
        } else {
            Ok(())
        }
    }
}

impl<W: Write> Deferred<W> {
    /// Writes what is held back; the input was good.
    fn finish(mut self) -> std::io::Result<W> {
        self.out.write_all(&self.buf)?;
        self.out.flush()?;
        Ok(self.out)
    }
}

fn failure(e: obj2mog::Error) -> Failure {
    match e {
        obj2mog::Error::Sink(io) => Failure::from(io),
        other => Failure::Input(other.to_string()),
    }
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
