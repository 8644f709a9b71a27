//! obj2mog: Wavefront OBJ (with its `.mtl` libraries) to MOG.
//!
//! One pass over the text ([`stream`]): every statement is checked as it is
//! read (errors at `file:line:col`), faces go to the record sink as they are
//! read, in chunks that each carry one `vertices` table of the (position,
//! uv, normal) combinations their faces use, so memory is bounded by the
//! file's vertex tables, not its faces, and a pipe `obj2mog | mog2rad` runs
//! both stages at once. Coordinates are f64 (a coordinate in the millions
//! keeps its millimetres). Faces stay n-gons: MOG's `mogtri` triangulates
//! concave faces correctly where a fan (obj2rad's way) does not. `.mtl`
//! files are read by tobj; a missing one is a warning and its materials keep
//! their `usemtl` names.
//!
//! ```
//! use mog::{Located, Record};
//!
//! let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0 2\nusemtl oak\nf 1 2 3\nl 1 2 3\n";
//! let mut recs: Vec<Located> = Vec::new();
//! let report = obj2mog::import(&obj[..], "t.obj", &obj2mog::Options::default(), &mut recs)?;
//! let face = recs.iter().find(|r| matches!(r.record, Record::Face(_))).unwrap();
//! assert_eq!(face.loc.to_string(), "t.obj:5:1");
//! let kinds: Vec<&str> = report.warnings.iter().map(|w| w.kind).collect();
//! assert_eq!(kinds, ["no-surface", "vertex-weight"]);
//!
//! let e = obj2mog::import(&b"v 0 0 x\n"[..], "t.obj", &Default::default(), &mut recs).unwrap_err();
//! assert_eq!(e.to_string(), "t.obj:1:7: expected a number, found 'x'");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod stream;

/// The material map, shared by the importers (it lives in `mog::import`).
pub use mog::import as matmap;
pub use mog::import::{MaterialMap, Report, Resolver, Sink, Warning};
use mog::{Loc, Located, MatInfo, Record, Units, UpAxis};
use std::fmt;
use std::io::{self, BufReader};
use std::path::{Path, PathBuf};

/// The code of faces that follow no `usemtl`, unless the map has a `*` line.
pub const NO_MATERIAL: &str = "default";

/// Why a file cannot be converted; every variant says where.
#[derive(Debug)]
pub enum Error {
    /// A statement is wrong at `loc`.
    At {
        /// file:line:col of the offending token.
        loc: Loc,
        /// What is wrong, and what was expected.
        message: String,
    },
    /// The file (or a material library) cannot be read.
    File {
        /// The file.
        file: String,
        /// What failed.
        message: String,
    },
    /// The record sink refused a record (the output went away).
    Sink(io::Error),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::At { loc, message } => write!(f, "{loc}: {message}"),
            Error::File { file, message } => write!(f, "{file}: {message}"),
            Error::Sink(e) => write!(f, "cannot write: {e}"),
        }
    }
}

impl std::error::Error for Error {}

/// How to convert.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Source material names to codes (`--map`).
    pub map: MaterialMap,
    /// Header: the unit of the file's numbers (OBJ does not say).
    pub units: Units,
    /// Header: the file's up axis (OBJ does not say; obj2rad keeps Z).
    pub up: UpAxis,
    /// Where `mtllib` names are looked up: the OBJ file's directory.
    pub base_dir: PathBuf,
}

/// Reads OBJ from `input`, sending each record to `sink` as soon as it is
/// known; `file_name` names the input in locations and messages. See
/// [`stream`].
pub fn import(
    input: impl io::BufRead,
    file_name: &str,
    opts: &Options,
    sink: &mut dyn Sink,
) -> Result<Report, Error> {
    stream::import(input, file_name, opts, sink)
}

/// [`import`] of the file at `path`; `mtllib` names are looked up beside it
/// unless `opts.base_dir` is set.
pub fn import_path(path: &Path, opts: &Options, sink: &mut dyn Sink) -> Result<Report, Error> {
    let name = path.display().to_string();
    let f = std::fs::File::open(path).map_err(|e| Error::File {
        file: name.clone(),
        message: format!("cannot open: {e}"),
    })?;
    let mut o = opts.clone();
    if o.base_dir.as_os_str().is_empty() {
        o.base_dir = stream::base_dir_of(path);
    }
    import(
        BufReader::with_capacity(stream::READ_BYTES, f),
        &name,
        &o,
        sink,
    )
}

/// A whole conversion in memory (tests, small files); [`import`] streams.
pub struct Conversion {
    /// Every record, header first, with its location.
    pub records: Vec<Located>,
    /// Source material names and their codes.
    pub resolver: Resolver,
    /// Counted warnings.
    pub warnings: Vec<Warning>,
}

impl Conversion {
    /// Every record in order, handed to `sink`.
    pub fn for_each_record(
        self,
        mut sink: impl FnMut(&Record) -> io::Result<()>,
    ) -> io::Result<()> {
        for r in &self.records {
            sink(&r.record)?;
        }
        Ok(())
    }
}

/// [`import_path`] into memory.
pub fn convert_path(path: &Path, opts: &Options) -> Result<Conversion, Error> {
    let mut records: Vec<Located> = Vec::new();
    let r = import_path(path, opts, &mut records)?;
    Ok(Conversion {
        records,
        resolver: r.materials,
        warnings: r.warnings,
    })
}

/// [`import`] of text in memory into memory.
pub fn convert_text(text: &[u8], file_name: &str, opts: &Options) -> Result<Conversion, Error> {
    let mut records: Vec<Located> = Vec::new();
    let r = import(text, file_name, opts, &mut records)?;
    Ok(Conversion {
        records,
        resolver: r.materials,
        warnings: r.warnings,
    })
}

/// What the `.mtl` says, as a `matinfo`: Kd as the colour, the mean of Ks as
/// the specular fraction, 1 - d as the transmission, Ns as a roughness by the
/// usual Blinn-Phong-to-Beckmann reading sqrt(2 / (Ns + 2)).
fn matinfo(code: &str, m: &tobj::Material) -> Option<MatInfo> {
    let mut mi = MatInfo {
        code: code.to_string(),
        ..Default::default()
    };
    let unit = |x: f64| x.clamp(0.0, 1.0);
    // A NaN in a .mtl says nothing: left out rather than written.
    let finite3 = |c: &[f64; 3]| c.iter().all(|x| x.is_finite());
    mi.colour = m
        .diffuse
        .filter(finite3)
        .map(|c| [unit(c[0]), unit(c[1]), unit(c[2])]);
    mi.specular = m
        .specular
        .filter(finite3)
        .map(|c| unit((c[0] + c[1] + c[2]) / 3.0));
    mi.transmission = m
        .dissolve
        .filter(|d| *d < 1.0 && d.is_finite())
        .map(|d| unit(1.0 - d));
    mi.roughness = m
        .shininess
        .filter(|s| *s >= 0.0 && s.is_finite())
        .map(|s| (2.0 / (s + 2.0)).sqrt());
    if m.name != code {
        mi.source = Some(m.name.clone()).filter(|n| mog::check_token_name("source", n).is_ok());
    }
    let empty = mi.colour.is_none()
        && mi.specular.is_none()
        && mi.transmission.is_none()
        && mi.roughness.is_none()
        && mi.source.is_none();
    if empty {
        None
    } else {
        Some(mi)
    }
}
