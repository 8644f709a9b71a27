//! The conversion: MOG records in, Radiance primitives out, one record at a
//! time.
//!
//! Shape: [`Converter`] holds the run's state (output frame, running number,
//! material table, definitions, counts) and is fed located records in
//! order. Surfaces are written as they arrive, so a mesh of any size passes
//! through in the memory of its vertex table. Definitions are the one thing
//! kept: their records are needed again at every instance that must be
//! expanded. Every number written is in the *output frame* (metres and
//! Radiance's +Z up unless told to keep the input's), reached by one
//! similarity transform `F` applied here and nowhere else.

use crate::materials::{MaterialError, Materials, Opacity};
use crate::torus::{self, Segmentation};
use glam::{DMat3, DMat4, DVec3};
use mog::text::VertexText;
use mog::{Face, Instance, Loc, Located, Polygon, Record, Units, UpAxis};
use radscene::write::{PrimitiveSink, Writer};
use radscene::Primitive;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::{self, Write as _};
use std::fs::File;
use std::io::{self, BufWriter};
use std::path::PathBuf;
use std::sync::Arc;

/// Radiance's `FTINY` (double-precision build): radii and lengths at or
/// below it make Radiance refuse or misread a primitive.
pub const FTINY: f64 = 1e-6;

/// Largest output coordinate Radiance handles without losing millimetres.
const FAR: f64 = 1e6;

/// What the output's coordinates are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UnitsMode {
    /// Metres (the MOG header's units converted once, here).
    #[default]
    Metres,
    /// As in the input.
    Keep,
}

/// Which way is up in the output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpMode {
    /// Radiance's +Z up: a `up y` stream is turned, (x, y, z) -> (x, -z, y).
    #[default]
    Z,
    /// As in the input.
    Keep,
}

/// Where definition files go when instances are placed with `!xform`.
#[derive(Debug, Clone, PartialEq)]
pub struct DefsDir {
    /// Directory the definition files are written into.
    pub dir: PathBuf,
    /// The same directory as the `!xform` lines name it (oconv runs the
    /// commands from its own working directory).
    pub reference: String,
}

/// Conversion options.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// What the output's coordinates are.
    pub units: UnitsMode,
    /// Which way is up in the output.
    pub up: UpMode,
    /// Put before every material code to make the modifier name.
    pub prefix: String,
    /// How tori are cut into primitives.
    pub torus: Segmentation,
    /// The `-M` material table; `None` assumes every material opaque.
    pub materials: Option<Materials>,
    /// The `-M` file name, for the header.
    pub materials_name: String,
    /// Place instances with `!xform` of per-definition files here; `None`
    /// expands every instance.
    pub defs: Option<DefsDir>,
    /// The luminaire library that `instance lum.NAME` of an undefined
    /// `lum.NAME` places from ([`crate::luminaires`]); `None`: such an
    /// instance is an error like any undefined one.
    pub luminaires: Option<Arc<ies2lum::library::Library>>,
}

/// A conversion failure; every variant about the input carries its
/// location as data.
#[derive(Debug)]
pub enum Error {
    /// The input is not valid MOG.
    Read(mog::ReadError),
    /// A record that reads but cannot be converted.
    At {
        /// Where the record is.
        loc: Loc,
        /// What is wrong, without the location.
        message: String,
        /// The instances that placed the record (innermost first), when it
        /// failed inside an expanded definition.
        placed_by: Vec<(String, Loc)>,
    },
    /// The `-M` material table does not fit the input.
    Materials {
        /// The `-M` file's name.
        file: String,
        /// What is wrong.
        problem: MaterialProblem,
    },
    /// A definition file or its directory could not be written.
    Path {
        /// The file or directory.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// The caller's warning sink refused a warning (`--strict`).
    Refused(Warning),
    /// Writing failed (a broken pipe among them).
    Io(io::Error),
}

/// What is wrong with the `-M` table.
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialProblem {
    /// Codes used by the input's surfaces that the table does not define.
    Undefined(Vec<String>),
    /// A used code that is no material.
    NotAMaterial(MaterialError),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Read(e) => e.fmt(f),
            Error::At {
                loc,
                message,
                placed_by,
            } => {
                write!(f, "{loc}: {message}")?;
                for (name, at) in placed_by {
                    write!(f, " (placed by the instance of '{name}' at {at})")?;
                }
                Ok(())
            }
            Error::Materials { file, problem } => match problem {
                MaterialProblem::Undefined(missing) => write!(
                    f,
                    "{file}: {} material code{} used but not defined: {}",
                    missing.len(),
                    if missing.len() == 1 { "" } else { "s" },
                    missing
                        .iter()
                        .map(|c| format!("'{c}'"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                MaterialProblem::NotAMaterial(e) => write!(f, "{file}: {e}"),
            },
            Error::Path { path, message } => write!(f, "{}: {message}", path.display()),
            Error::Refused(w) => write!(f, "{w} (--strict)"),
            Error::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<io::Error> for Error {
    fn from(e: io::Error) -> Self {
        Error::Io(e)
    }
}

impl From<mog::ReadError> for Error {
    fn from(e: mog::ReadError) -> Self {
        Error::Read(e)
    }
}

impl Error {
    /// True when the output went away (`mog2rad big.mog | head`).
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, Error::Io(e) if e.kind() == io::ErrorKind::BrokenPipe)
    }
}

/// A lossy-but-legal record (dropped, or far from the origin): the caller
/// counts it, prints it or, under `--strict`, refuses it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Where the record is; `None` for a finding about the whole scene.
    pub loc: Option<Loc>,
    /// A short stable key (`degenerate`, `zero-area`, `far-from-origin`).
    pub kind: &'static str,
    /// What was found, without the location.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.loc {
            Some(l) => write!(f, "{l}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

/// Where a conversion's warnings go; `Err(())` stops the run with
/// [`Error::Refused`].
pub type WarnSink<'a> = &'a mut dyn FnMut(&Warning) -> Result<(), ()>;

fn at(loc: &Loc, msg: impl fmt::Display) -> Error {
    Error::At {
        loc: loc.clone(),
        message: msg.to_string(),
        placed_by: Vec::new(),
    }
}

/// Primitive counts by Radiance type, in the order the trailer lists them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PrimCounts {
    /// `polygon`s.
    pub polygon: usize,
    /// `sphere`s.
    pub sphere: usize,
    /// `cylinder`s.
    pub cylinder: usize,
    /// `cone`s.
    pub cone: usize,
    /// `ring`s.
    pub ring: usize,
    /// `!xform` lines placing a definition.
    pub xform: usize,
}

impl PrimCounts {
    /// All primitives and commands.
    pub fn total(&self) -> usize {
        self.polygon + self.sphere + self.cylinder + self.cone + self.ring + self.xform
    }

    /// Adds another run's counts.
    pub fn add(&mut self, o: &PrimCounts) {
        self.polygon += o.polygon;
        self.sphere += o.sphere;
        self.cylinder += o.cylinder;
        self.cone += o.cone;
        self.ring += o.ring;
        self.xform += o.xform;
    }
}

/// The geometric types the converter writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Polygon,
    Sphere,
    Cylinder,
    Cone,
    Ring,
}

/// A sink with the counts of what went into it.
struct Out<'s> {
    sink: &'s mut dyn PrimitiveSink,
    counts: PrimCounts,
}

impl Out<'_> {
    fn comment(&mut self, text: &str) -> io::Result<()> {
        self.sink.comment(text)
    }
}

/// The primitive reused for every surface, and what its modifier and type
/// were made from: most primitives have the modifier and type of the one
/// before, so those are copied only when they change.
struct Scratch {
    prim: Primitive,
    modifier: Option<Arc<str>>,
    kind: Option<Kind>,
}

/// Fills the reused primitive and hands it to the sink.
fn emit(
    sc: &mut Scratch,
    out: &mut Out<'_>,
    loc: &Loc,
    modifier: &Arc<str>,
    kind: Kind,
    id: &str,
    reals: impl IntoIterator<Item = f64>,
) -> io::Result<()> {
    let prim = &mut sc.prim;
    if !sc
        .modifier
        .as_ref()
        .is_some_and(|m| Arc::ptr_eq(m, modifier))
    {
        prim.modifier.clear();
        prim.modifier.push_str(modifier);
        sc.modifier = Some(modifier.clone());
    }
    if sc.kind != Some(kind) {
        prim.ptype.clear();
        prim.ptype.push_str(match kind {
            Kind::Polygon => "polygon",
            Kind::Sphere => "sphere",
            Kind::Cylinder => "cylinder",
            Kind::Cone => "cone",
            Kind::Ring => "ring",
        });
        sc.kind = Some(kind);
    }
    prim.ident.clear();
    prim.ident.push_str(id);
    prim.rargs.clear();
    prim.rargs.extend(reals);
    if !Arc::ptr_eq(&prim.loc.file, &loc.file) {
        prim.loc.file = loc.file.clone();
    }
    prim.loc.line = loc.line;
    prim.loc.col = loc.col;
    let c = &mut out.counts;
    match kind {
        Kind::Polygon => c.polygon += 1,
        Kind::Sphere => c.sphere += 1,
        Kind::Cylinder => c.cylinder += 1,
        Kind::Cone => c.cone += 1,
        Kind::Ring => c.ring += 1,
    }
    out.sink.primitive(prim)
}

/// Appends a running number.
fn push_number(s: &mut String, mut n: usize) {
    let mut tmp = [0u8; 20];
    let mut i = tmp.len();
    loop {
        i -= 1;
        tmp[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    // One append of the digits (their UTF-8 check is a few bytes long).
    s.push_str(std::str::from_utf8(&tmp[i..]).unwrap_or_default());
}

fn xyz(p: DVec3) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// What a run did, for the header and the caller.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// Input units as read.
    pub input_units: Units,
    /// Input up axis as read.
    pub input_up: UpAxis,
    /// The input's `north` (degrees clockwise from +y), reported only.
    pub north: f64,
    /// The input's `origin` (input units), reported only.
    pub origin: DVec3,
    /// The length scale applied: output = scale * input (1 with `--units keep`).
    pub scale: f64,
    /// MOG surface records converted, by kind name (`polygons`, `tori`, ...).
    pub records: BTreeMap<&'static str, usize>,
    /// Records dropped, by reason.
    pub dropped: BTreeMap<String, usize>,
    /// Primitives written into the main output (definition files not included).
    pub prims: PrimCounts,
    /// Primitives written into definition files.
    pub def_prims: PrimCounts,
    /// Polygons Radiance would call non-planar, split into triangles.
    pub split: usize,
    /// Faces with holes written as one keyhole polygon.
    pub keyholed: usize,
    /// Tori written as worms, and their total number of segments.
    pub worms: usize,
    /// Segments of all worms.
    pub worm_segments: usize,
    /// Tori written as faceted surfaces, and their total number of facets.
    pub faceted: usize,
    /// Facets of all faceted tori.
    pub facets: usize,
    /// Largest deviation from a true torus reached (output units).
    pub max_deviation: f64,
    /// Instances placed with `!xform`, and expanded (with the reasons).
    pub placed: usize,
    /// Instances expanded, by reason.
    pub expanded: BTreeMap<String, usize>,
    /// Definition files written, by definition name.
    pub def_files: BTreeMap<String, String>,
    /// Material codes used by written surfaces.
    pub used: BTreeSet<String>,
    /// Codes of the `-M` table that no surface used.
    pub unused: Vec<String>,
    /// Non-opaque codes used (given `-M`), with their Radiance types.
    pub non_opaque: BTreeMap<String, String>,
    /// The largest output coordinate magnitude.
    pub max_coord: f64,
    /// Library luminaires placed, by name (`lum.NAME`).
    pub luminaires: BTreeMap<String, usize>,
    /// The data files the placed luminaires read: (file name, contents),
    /// each once; the caller writes them where the scene goes.
    pub data_files: BTreeMap<String, String>,
}

/// The context records in force for the records that follow.
#[derive(Debug, Clone)]
struct Scope {
    /// The modifier surfaces get (prefix + code, or an inherit alias).
    modifier: Arc<str>,
    /// The material code, `None` while inherited inside a definition file.
    code: Option<Arc<str>>,
    opaque: bool,
    material_set: bool,
    object: Arc<str>,
    /// `object` made safe for identifiers ([`safe_name`]).
    safe: Arc<str>,
    vertices: Option<Arc<Table>>,
}

/// A vertex table: its positions (input coordinates) and, when the input
/// came with it, their text (see [`mog::text`]).
#[derive(Debug)]
struct Table {
    positions: Vec<DVec3>,
    text: Option<VertexText>,
}

/// A definition file written: how `!xform` lines name it, whether its
/// surfaces use the inherit alias, and whether tori among them do (their
/// form depends on the instance's material).
#[derive(Debug, Clone)]
struct DefFile {
    /// As the main scene names it (`DIR/NAME.rad`).
    reference: String,
    /// As another definition file names it (`NAME.rad`).
    file_name: String,
    uses_inherit: bool,
    inherited_tori: bool,
}

/// The converter. Feed it records with [`Converter::record`], then call
/// [`Converter::finish`]. Primitives go to the sink as they are made; the
/// comments around them are the provenance line, the upstream `#` lines and
/// the header (units, up axis, north: what the input said) before the first
/// primitive, and a trailer with the counts after the last.
pub struct Converter<'a> {
    st: State<'a>,
    out: Out<'a>,
    provenance: Option<String>,
    /// Comments before any other record (upstream provenance), and those
    /// after a header directive but before the header was written.
    leading: Vec<String>,
    early: Vec<String>,
    seen_other: bool,
    header_written: bool,
}

/// Everything but the main writer, so that surfaces can be written to the
/// main output or a definition file by the same code.
struct State<'a> {
    opts: &'a Options,
    warn: WarnSink<'a>,
    /// Output frame: output = f * input (a similarity, no translation).
    f: DMat3,
    f_scale: f64,
    f_identity: bool,
    next_id: usize,
    /// `face` records converted (the report's `faces` at the end).
    faces: usize,
    /// The text of the `vertices` record being converted, from the reader.
    pending_text: Option<VertexText>,
    report: Report,
    /// The top-level scope (lent out while a record is handled).
    scope: Option<Scope>,
    /// The definition being read: name, where, and its records.
    capturing: Option<(String, Loc, Vec<Located>)>,
    defs: BTreeMap<String, Arc<Vec<Located>>>,
    written: BTreeMap<String, DefFile>,
    /// Set while writing a definition file: a surface used the inherit
    /// alias / a torus did.
    inherit_used: bool,
    inherit_tori: bool,
    /// True while writing a definition file: xform runs the commands of a
    /// file from that file's own directory, so references there are bare.
    in_def_file: bool,
    last_used: Option<Arc<str>>,
    /// Reused buffers.
    pts: Vec<DVec3>,
    /// A face's points as the sink takes them.
    xyz: Vec<[f64; 3]>,
    idbuf: String,
    /// The object name `idbuf` starts with.
    id_safe: Option<Arc<str>>,
    scratch: Scratch,
}

/// Makes a MOG object name safe as part of a Radiance identifier: ASCII
/// letters, digits, `_`, `-` and `/` stay, anything else (white space, `.`,
/// quotes, non-ASCII) becomes `_`. No `.` survives, so the `.N` running
/// number that follows keeps every identifier unique.
pub fn safe_name(object: &str) -> String {
    if object.is_empty() {
        return "mog".to_string();
    }
    object
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '/') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Quotes a path for the `sh -c` that runs a `!` line, when it needs it.
fn sh_quote(a: &str) -> String {
    if a.chars().all(|c| {
        c.is_ascii_alphanumeric()
            || matches!(c, '-' | '_' | '.' | '/' | '+' | ',' | ':' | '=' | '@' | '%')
    }) {
        a.to_string()
    } else {
        format!("'{}'", a.replace('\'', r"'\''"))
    }
}

fn inherit_alias(def: &str) -> String {
    format!("mog2rad:inherit:{}", safe_name(def))
}

/// A similarity transform's parts: uniform scale and rotation (det > 0),
/// when `l` is one to 1e-9.
pub fn similarity(l: &DMat3) -> Option<(f64, DMat3)> {
    let det = l.determinant();
    // NaN fails `det > 0.0` too.
    if det.is_nan() || det <= 0.0 || !det.is_finite() {
        return None;
    }
    let s = det.cbrt();
    let q = *l * (1.0 / s);
    let e = q.transpose() * q - DMat3::IDENTITY;
    let worst = e.to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (worst <= 1e-9).then_some((s, q))
}

/// Euler angles (degrees) with q = Rz(c) Ry(b) Rx(a), xform's `-rx a -ry b -rz c`.
pub fn euler_xyz(q: &DMat3) -> (f64, f64, f64) {
    // glam is column-major: q.col(j)[i] is row i, column j.
    let r = |i: usize, j: usize| q.col(j)[i];
    let sb = (-r(2, 0)).clamp(-1.0, 1.0);
    let b = sb.asin();
    let (a, c) = if sb.abs() < 1.0 - 1e-12 {
        (r(2, 1).atan2(r(2, 2)), r(1, 0).atan2(r(0, 0)))
    } else {
        // Gimbal lock: only a - c (or a + c) is defined; put it all in c.
        (0.0, (-r(0, 1)).atan2(r(1, 1)))
    };
    (a.to_degrees(), b.to_degrees(), c.to_degrees())
}

/// The `xform` options for a similarity `p' = s q p + t`.
pub fn xform_args(s: f64, q: &DMat3, t: DVec3) -> String {
    use radscene::num::fmt_f64;
    let (a, b, c) = euler_xyz(q);
    let mut o = String::new();
    for (flag, ang) in [("-rx", a), ("-ry", b), ("-rz", c)] {
        if ang != 0.0 {
            let _ = write!(o, " {flag} {}", fmt_f64(ang));
        }
    }
    if s != 1.0 {
        let _ = write!(o, " -s {}", fmt_f64(s));
    }
    if t != DVec3::ZERO {
        let _ = write!(o, " -t {} {} {}", fmt_f64(t.x), fmt_f64(t.y), fmt_f64(t.z));
    }
    o
}

impl<'a> Converter<'a> {
    /// A converter handing primitives to `sink`; `provenance` (a whole `# ...`
    /// line, e.g. `# mog2rad in.mog`) is written first when given.
    /// `warn` gets every lossy-but-legal record and may stop the run.
    pub fn new(
        opts: &'a Options,
        sink: &'a mut dyn PrimitiveSink,
        provenance: Option<&str>,
        warn: WarnSink<'a>,
    ) -> Converter<'a> {
        let mut st = State {
            opts,
            warn,
            f: DMat3::IDENTITY,
            f_scale: 1.0,
            f_identity: true,
            next_id: 0,
            faces: 0,
            pending_text: None,
            report: Report {
                scale: 1.0,
                ..Report::default()
            },
            scope: None,
            capturing: None,
            defs: BTreeMap::new(),
            written: BTreeMap::new(),
            inherit_used: false,
            inherit_tori: false,
            in_def_file: false,
            last_used: None,
            pts: Vec::new(),
            xyz: Vec::new(),
            idbuf: String::new(),
            id_safe: None,
            scratch: Scratch {
                prim: Primitive {
                    modifier: String::new(),
                    ptype: String::new(),
                    ident: String::new(),
                    sargs: Vec::new(),
                    iargs: Vec::new(),
                    rargs: Vec::new(),
                    loc: radscene::Loc::generated(),
                },
                modifier: None,
                kind: None,
            },
        };
        let mut top = st.material_scope(
            mog::context::DEFAULT_MATERIAL,
            Arc::from(""),
            Arc::from("mog"),
            None,
        );
        // Inside a definition, surfaces before a `material` inherit; at top level `default` holds.
        top.material_set = false;
        st.scope = Some(top);
        st.update_frame();
        Converter {
            st,
            out: Out {
                sink,
                counts: PrimCounts::default(),
            },
            provenance: provenance.map(str::to_string),
            leading: Vec::new(),
            early: Vec::new(),
            seen_other: false,
            header_written: false,
        }
    }

    /// Writes the provenance, upstream comments and header, once, before
    /// anything else.
    fn header(&mut self) -> Result<(), Error> {
        if self.header_written {
            return Ok(());
        }
        self.header_written = true;
        if let Some(p) = &self.provenance {
            self.out.comment(p.strip_prefix('#').unwrap_or(p))?;
        }
        for c in self.leading.drain(..) {
            self.out.sink.comment(&c)?;
        }
        for l in crate::header_lines(&self.st.report, self.st.opts) {
            self.out.sink.comment(&l)?;
        }
        for c in self.early.drain(..) {
            self.out.sink.comment(&c)?;
        }
        Ok(())
    }

    /// Handles one record of the stream, in order.
    pub fn record(&mut self, rec: &Located) -> Result<(), Error> {
        let loc = &rec.loc;
        if let Some((_, _, body)) = &mut self.st.capturing {
            if let Record::EndDef = rec.record {
                let (name, _, body) = self.st.capturing.take().expect("capturing");
                self.st.defs.insert(name, Arc::new(body));
            } else {
                body.push(rec.clone());
            }
            return Ok(());
        }
        let st = &mut self.st;
        match &rec.record {
            Record::Comment(text) => {
                if self.header_written {
                    self.out.sink.comment(text)?;
                } else if self.seen_other {
                    self.early.push(text.clone());
                } else {
                    self.leading.push(text.clone());
                }
                return Ok(());
            }
            Record::Units(u) => {
                st.report.input_units = *u;
                st.update_frame();
            }
            Record::Up(a) => {
                st.report.input_up = *a;
                st.update_frame();
            }
            Record::North(n) => st.report.north = *n,
            Record::Origin(o) => st.report.origin = *o,
            Record::Define(name) => {
                if st.defs.contains_key(name) {
                    return Err(at(
                        loc,
                        format_args!(
                            "definition '{name}' defined twice; expected one 'define' per name"
                        ),
                    ));
                }
                st.capturing = Some((name.clone(), loc.clone(), Vec::new()));
            }
            Record::EndDef => return Err(at(loc, "'enddef' without 'define'")),
            _ => {
                self.header()?;
                let st = &mut self.st;
                // Lend the scope out rather than clone it per record.
                let mut scope = st.scope.take().expect("scope is back after every record");
                let r = st.body(&mut scope, rec, None, &mut self.out);
                st.scope = Some(scope);
                r?;
            }
        }
        self.seen_other = true;
        Ok(())
    }

    /// [`Converter::record`] for a run of faces read by
    /// [`mog::read::Reader::next_faces`] from `file`: face k has
    /// `arities[k]` of `indices`, one after another, and was read at line
    /// `first + k`. The same primitives and report as a record each, with
    /// the work per record done once per run.
    pub fn faces(
        &mut self,
        file: &Arc<str>,
        first: u32,
        indices: &[u32],
        arities: &[u32],
    ) -> Result<(), Error> {
        if self.st.capturing.is_some() {
            let mut at = 0;
            for (k, &n) in arities.iter().enumerate() {
                let rec = Located {
                    loc: Loc::new(file.clone(), first.saturating_add(k as u32), 1),
                    record: Record::Face(Face {
                        indices: indices[at..at + n as usize].to_vec(),
                    }),
                };
                at += n as usize;
                self.record(&rec)?;
            }
            return Ok(());
        }
        if arities.is_empty() {
            return Ok(());
        }
        self.header()?;
        let st = &mut self.st;
        let scope = st.scope.take().expect("scope is back after every record");
        let r = st.face_run(&scope, file, first, indices, arities, &mut self.out);
        st.scope = Some(scope);
        self.seen_other = true;
        r
    }

    /// [`Converter::record`] for a `vertices` record read with the text of
    /// its positions ([`mog::read::Reader::take_vertex_text`]): the faces
    /// of the table copy it where the output's frame is the input's.
    pub fn record_with_text(
        &mut self,
        rec: &Located,
        text: Option<VertexText>,
    ) -> Result<(), Error> {
        self.st.pending_text = text;
        let r = self.record(rec);
        self.st.pending_text = None;
        r
    }

    /// Ends the run: checks the material table, writes the trailer (the
    /// counts) and returns the report.
    pub fn finish(mut self) -> Result<Report, Error> {
        self.header()?;
        let Converter { st, out, .. } = self;
        let opts = st.opts;
        let report = st.finish(out.counts)?;
        for l in crate::trailer_lines(&report, opts) {
            out.sink.comment(&l)?;
        }
        out.sink.finish()?;
        Ok(report)
    }
}

impl<'a> State<'a> {
    fn material_scope(
        &self,
        code: &str,
        object: Arc<str>,
        safe: Arc<str>,
        vertices: Option<Arc<Table>>,
    ) -> Scope {
        let opaque = match &self.opts.materials {
            Some(m) => !matches!(m.opacity(code), Ok(Opacity::NonOpaque(_))),
            None => true,
        };
        Scope {
            modifier: Arc::from(format!("{}{}", self.opts.prefix, code)),
            code: Some(Arc::from(code)),
            opaque,
            material_set: true,
            object,
            safe,
            vertices,
        }
    }

    fn update_frame(&mut self) {
        let k = match self.opts.units {
            UnitsMode::Metres => self.report.input_units.metres(),
            UnitsMode::Keep => 1.0,
        };
        let turn = match (self.opts.up, self.report.input_up) {
            (UpMode::Z, UpAxis::Y) => DMat3::from_cols(DVec3::X, DVec3::Z, -DVec3::Y),
            _ => DMat3::IDENTITY,
        };
        self.f = turn * k;
        self.f_scale = k;
        self.f_identity = self.f == DMat3::IDENTITY;
        self.report.scale = k;
    }

    #[inline]
    fn map(&mut self, p: DVec3) -> DVec3 {
        let q = if self.f_identity { p } else { self.f * p };
        let big = |x: f64, y: f64| if x > y { x } else { y };
        let m = big(q.x.abs(), big(q.y.abs(), q.z.abs()));
        if m > self.report.max_coord {
            self.report.max_coord = m;
        }
        q
    }

    fn warn(
        &mut self,
        loc: Option<&Loc>,
        kind: &'static str,
        message: String,
    ) -> Result<(), Error> {
        let w = Warning {
            loc: loc.cloned(),
            kind,
            message,
        };
        (self.warn)(&w).map_err(|()| Error::Refused(w))
    }

    fn drop_rec(
        &mut self,
        loc: &Loc,
        reason: &'static str,
        msg: impl std::fmt::Display,
    ) -> Result<(), Error> {
        *self.report.dropped.entry(reason.to_string()).or_insert(0) += 1;
        self.warn(Some(loc), reason, format!("{msg}; dropped"))
    }

    /// Builds `SAFE.N` into `idbuf`, N the next running number.
    fn new_id(&mut self, safe: &Arc<str>) {
        self.next_id += 1;
        // Nearly every primitive follows one of the same object: its
        // number is the last one's plus one, counted up in place.
        if self.id_safe.as_ref().is_some_and(|s| Arc::ptr_eq(s, safe)) {
            let mut nines = 0;
            while self.idbuf.ends_with('9') {
                self.idbuf.pop();
                nines += 1;
            }
            match self.idbuf.pop() {
                Some(c @ '0'..='8') => self.idbuf.push(char::from(c as u8 + 1)),
                // All nines: one more digit.
                _ => self.idbuf.push_str(".1"),
            }
            self.idbuf.extend(std::iter::repeat_n('0', nines));
            debug_assert_eq!(self.idbuf, format!("{safe}.{}", self.next_id));
            return;
        }
        self.id_safe = Some(safe.clone());
        self.idbuf.clear();
        self.idbuf.push_str(safe);
        self.idbuf.push('.');
        push_number(&mut self.idbuf, self.next_id);
    }

    /// The current identifier with `.suffix`.
    fn id_with(&self, suffix: &str) -> String {
        let mut v = String::with_capacity(self.idbuf.len() + 1 + suffix.len());
        v.push_str(&self.idbuf);
        v.push('.');
        v.push_str(suffix);
        v
    }

    fn note_use(&mut self, scope: &Scope) {
        match &scope.code {
            None => self.inherit_used = true,
            Some(code) => {
                // Most records share the code of the one before: skip the set.
                if self
                    .last_used
                    .as_ref()
                    .is_some_and(|l| Arc::ptr_eq(l, code))
                {
                    return;
                }
                self.last_used = Some(code.clone());
                if !self.report.used.contains(&**code) {
                    self.report.used.insert(code.to_string());
                    if let Some(m) = &self.opts.materials {
                        if let Ok(Opacity::NonOpaque(t)) = m.opacity(code) {
                            self.report.non_opaque.insert(code.to_string(), t);
                        }
                    }
                }
            }
        }
    }

    /// A context, surface or instance record. `m` is the instance transform
    /// to apply first (input coordinates) when expanding an instance.
    fn body(
        &mut self,
        scope: &mut Scope,
        rec: &Located,
        m: Option<&DMat4>,
        out: &mut Out<'_>,
    ) -> Result<(), Error> {
        let loc = &rec.loc;
        match &rec.record {
            Record::Material(code) => {
                *scope = self.material_scope(
                    code,
                    scope.object.clone(),
                    scope.safe.clone(),
                    scope.vertices.clone(),
                );
            }
            Record::Object(o) => {
                scope.object = Arc::from(o.as_str());
                scope.safe = Arc::from(safe_name(o));
            }
            Record::MatInfo(_) | Record::Comment(_) => {}
            Record::Vertices(v) => {
                // The input's text is the output's only in the input's
                // frame, and only at the top level (a definition's tables
                // come back moved by their instances).
                let text = self
                    .pending_text
                    .take()
                    .filter(|t| m.is_none() && t.len() == v.positions.len());
                scope.vertices = Some(Arc::new(Table {
                    positions: v.positions.clone(),
                    text,
                }));
            }
            Record::Instance(inst) => {
                *self.report.records.entry("instances").or_insert(0) += 1;
                self.instance(scope, loc, inst, m, out)?;
            }
            Record::Units(_) | Record::Up(_) | Record::North(_) | Record::Origin(_) => {
                return Err(at(
                    loc,
                    format_args!(
                        "header directive '{}' after the header",
                        rec.record.keyword()
                    ),
                ))
            }
            Record::Define(_) | Record::EndDef => {
                return Err(at(
                    loc,
                    format_args!("'{}' inside a definition", rec.record.keyword()),
                ))
            }
            surface => {
                match surface {
                    // Counted apart: a mesh has millions (a map lookup each).
                    Record::Face(_) => self.faces += 1,
                    s => {
                        let kind = s.kind().map(|k| k.name()).unwrap_or("records");
                        *self.report.records.entry(kind).or_insert(0) += 1;
                    }
                }
                match (m, surface) {
                    (Some(m), Record::Face(face)) => {
                        // A face moves with its vertex table: as a polygon.
                        let pts = face_points(scope, loc, face)?;
                        let poly = Record::Polygon(Polygon {
                            outer: pts,
                            holes: Vec::new(),
                        });
                        let moved = transform(&poly, m).map_err(|e| at(loc, e))?;
                        self.surface(scope, loc, &moved, out)?;
                    }
                    (Some(m), s) => {
                        let moved = transform(s, m).map_err(|e| at(loc, e))?;
                        self.surface(scope, loc, &moved, out)?;
                    }
                    (None, s) => self.surface(scope, loc, s, out)?,
                }
            }
        }
        Ok(())
    }

    /// Writes one surface record (input coordinates) in the output frame.
    fn surface(
        &mut self,
        scope: &Scope,
        loc: &Loc,
        rec: &Record,
        out: &mut Out<'_>,
    ) -> Result<(), Error> {
        let k = self.f_scale;
        let md: &Arc<str> = &scope.modifier;
        match rec {
            Record::Polygon(p) => {
                let mut outer = std::mem::take(&mut self.pts);
                outer.clear();
                for &v in &p.outer {
                    let q = self.map(v);
                    outer.push(q);
                }
                let holes: Vec<Vec<DVec3>> = p
                    .holes
                    .iter()
                    .map(|h| h.iter().map(|&v| self.map(v)).collect())
                    .collect();
                self.polygon(scope, loc, outer, holes, out)?;
            }
            Record::Face(face) => {
                self.face(scope, scope.vertices.as_deref(), loc, &face.indices, out)?
            }
            Record::Sphere(s) => {
                let r = s.radius * k;
                if r <= FTINY {
                    return self.drop_rec(
                        loc,
                        "degenerate",
                        format_args!(
                            "sphere radius '{}' at or below Radiance's FTINY (1e-6 m)",
                            s.radius
                        ),
                    );
                }
                let c = self.map(s.centre);
                self.note_use(scope);
                self.new_id(&scope.safe);
                emit(
                    &mut self.scratch,
                    out,
                    loc,
                    md,
                    Kind::Sphere,
                    &self.idbuf,
                    [c.x, c.y, c.z, r],
                )?;
            }
            Record::Cylinder(cy) => {
                let (p0, p1, r) = (self.map(cy.p0), self.map(cy.p1), cy.radius * k);
                if r <= FTINY {
                    return self.drop_rec(
                        loc,
                        "degenerate",
                        format_args!(
                            "cylinder radius '{}' at or below Radiance's FTINY (1e-6 m)",
                            cy.radius
                        ),
                    );
                }
                if (p1 - p0).length() <= FTINY {
                    return self.drop_rec(loc, "degenerate", "cylinder of zero length");
                }
                self.note_use(scope);
                self.new_id(&scope.safe);
                emit(
                    &mut self.scratch,
                    out,
                    loc,
                    md,
                    Kind::Cylinder,
                    &self.idbuf,
                    xyz(p0).into_iter().chain(xyz(p1)).chain([r]),
                )?;
                if cy.capped {
                    let axis = (p1 - p0).normalize();
                    self.ring(out, loc, md, "e0", p0, -axis, 0.0, r)?;
                    self.ring(out, loc, md, "e1", p1, axis, 0.0, r)?;
                }
            }
            Record::Reducer(rd) => {
                let (p0, p1) = (self.map(rd.p0), self.map(rd.p1));
                let (mut r0, mut r1) = (rd.r0 * k, rd.r1 * k);
                if r0 < 0.0 || r1 < 0.0 {
                    return Err(at(
                        loc,
                        format_args!(
                            "negative radius in 'reducer' ('{}', '{}'); expected radii >= 0",
                            rd.r0, rd.r1
                        ),
                    ));
                }
                // Radiance reads a radius within FTINY of 0 as an apex.
                if r0 <= FTINY {
                    r0 = 0.0;
                }
                if r1 <= FTINY {
                    r1 = 0.0;
                }
                if r0 == 0.0 && r1 == 0.0 {
                    return self.drop_rec(loc, "degenerate", "reducer with both radii zero");
                }
                if (p1 - p0).length() <= FTINY {
                    return self.drop_rec(
                        loc,
                        "degenerate",
                        "reducer of zero length (a flat annulus without an axis to face)",
                    );
                }
                self.note_use(scope);
                self.new_id(&scope.safe);
                if (r0 - r1).abs() <= FTINY {
                    // Radiance itself reads radii this close as a cylinder.
                    let r = if r0 == r1 { r0 } else { 0.5 * (r0 + r1) };
                    emit(
                        &mut self.scratch,
                        out,
                        loc,
                        md,
                        Kind::Cylinder,
                        &self.idbuf,
                        xyz(p0).into_iter().chain(xyz(p1)).chain([r]),
                    )?;
                } else {
                    emit(
                        &mut self.scratch,
                        out,
                        loc,
                        md,
                        Kind::Cone,
                        &self.idbuf,
                        xyz(p0).into_iter().chain(xyz(p1)).chain([r0, r1]),
                    )?;
                }
                if rd.capped {
                    let axis = (p1 - p0).normalize();
                    if r0 > 0.0 {
                        self.ring(out, loc, md, "e0", p0, -axis, 0.0, r0)?;
                    }
                    if r1 > 0.0 {
                        self.ring(out, loc, md, "e1", p1, axis, 0.0, r1)?;
                    }
                }
            }
            Record::Disc(d) => {
                let (r, ri) = (d.radius * k, d.inner_radius * k);
                if r <= FTINY || r - ri <= FTINY {
                    return self.drop_rec(loc, "zero-area", "disc of zero area");
                }
                let c = self.map(d.centre);
                let n = (self.f * d.normal).normalize();
                self.note_use(scope);
                self.new_id(&scope.safe);
                emit(
                    &mut self.scratch,
                    out,
                    loc,
                    md,
                    Kind::Ring,
                    &self.idbuf,
                    xyz(c).into_iter().chain(xyz(n)).chain([ri, r]),
                )?;
            }
            Record::Torus(t) => self.torus(scope, loc, t, out)?,
            other => {
                return Err(at(
                    loc,
                    format_args!("'{}' is not a surface", other.keyword()),
                ))
            }
        }
        Ok(())
    }

    /// A ring `ID.suffix`: an end cap.
    #[allow(clippy::too_many_arguments)]
    fn ring(
        &mut self,
        out: &mut Out<'_>,
        loc: &Loc,
        md: &Arc<str>,
        suffix: &str,
        c: DVec3,
        n: DVec3,
        r_in: f64,
        r_out: f64,
    ) -> io::Result<()> {
        let id = self.id_with(suffix);
        emit(
            &mut self.scratch,
            out,
            loc,
            md,
            Kind::Ring,
            &id,
            xyz(c).into_iter().chain(xyz(n)).chain([r_in, r_out]),
        )
    }

    /// A polygon `id` of points `pts`.
    fn poly(
        &mut self,
        out: &mut Out<'_>,
        loc: &Loc,
        md: &Arc<str>,
        id: Option<&str>,
        pts: &[DVec3],
    ) -> io::Result<()> {
        let id = id.unwrap_or(&self.idbuf);
        emit(
            &mut self.scratch,
            out,
            loc,
            md,
            Kind::Polygon,
            id,
            pts.iter().flat_map(|&p| xyz(p)),
        )
    }

    /// A face of `verts` (the scope's table, lent separately so a run of
    /// faces borrows it once): a polygon primitive, its points' text
    /// copied when the table has it and the frame is the input's.
    fn face(
        &mut self,
        scope: &Scope,
        verts: Option<&Table>,
        loc: &Loc,
        indices: &[u32],
        out: &mut Out<'_>,
    ) -> Result<(), Error> {
        let verts = verts.ok_or_else(|| at(loc, "'face' without a 'vertices' table before it"))?;
        if let ([i, j, k], Some(text)) = (indices, &verts.text) {
            if self.text_triangle(scope, verts, text, [*i, *j, *k], loc, out)? {
                return Ok(());
            }
        }
        let mut pts = std::mem::take(&mut self.pts);
        pts.clear();
        for &i in indices {
            let v = *verts.positions.get(i as usize).ok_or_else(|| {
                at(
                    loc,
                    format_args!(
                        "face index '{i}' out of range; the vertex table has {} vertices",
                        verts.positions.len()
                    ),
                )
            })?;
            let q = self.map(v);
            pts.push(q);
        }
        if !self.clean_face(&pts) {
            return self.polygon(scope, loc, pts, Vec::new(), out);
        }
        self.begin_face(scope, loc, out);
        // The sink's polygon: no primitive built for a face.
        self.xyz.clear();
        self.xyz.extend(pts.iter().map(|p| p.to_array()));
        let rl = &self.scratch.prim.loc;
        let md: &str = &scope.modifier;
        match verts.text.as_ref().filter(|_| self.f_identity) {
            Some(t) if indices.len() <= 8 => {
                let mut text = [None; 8];
                for (k, &i) in indices.iter().enumerate() {
                    text[k] = t.window(i as usize);
                }
                let n = indices.len();
                out.sink
                    .polygon_text(md, &self.idbuf, &self.xyz, &text[..n], rl)?;
            }
            _ => out.sink.polygon(md, &self.idbuf, &self.xyz, rl)?,
        }
        self.pts = pts;
        Ok(())
    }

    /// What every face written as a polygon does first: its material
    /// noted, its identifier in `idbuf`, its location in the scratch
    /// primitive's, counted.
    fn begin_face(&mut self, scope: &Scope, loc: &Loc, out: &mut Out<'_>) {
        self.note_use(scope);
        self.new_id(&scope.safe);
        let rl = &mut self.scratch.prim.loc;
        if !Arc::ptr_eq(&rl.file, &loc.file) {
            rl.file = loc.file.clone();
        }
        rl.line = loc.line;
        rl.col = loc.col;
        out.counts.polygon += 1;
    }

    /// The common face of a large mesh: a clean triangle of a table with
    /// text, in the input's frame. Written straight from the table (no
    /// point lists built); false, with nothing done, for any other, which
    /// [`State::face`] handles in general.
    fn text_triangle(
        &mut self,
        scope: &Scope,
        verts: &Table,
        text: &VertexText,
        idx: [u32; 3],
        loc: &Loc,
        out: &mut Out<'_>,
    ) -> Result<bool, Error> {
        if !self.f_identity {
            return Ok(false);
        }
        let p = &verts.positions;
        let (Some(&a), Some(&b), Some(&c)) = (
            p.get(idx[0] as usize),
            p.get(idx[1] as usize),
            p.get(idx[2] as usize),
        ) else {
            return Ok(false);
        };
        let (Some(ta), Some(tb), Some(tc)) = (
            text.window(idx[0] as usize),
            text.window(idx[1] as usize),
            text.window(idx[2] as usize),
        ) else {
            return Ok(false);
        };
        if !clean_triangle(a, b, c) {
            return Ok(false);
        }
        for q in [a, b, c] {
            self.map(q);
        }
        self.begin_face(scope, loc, out);
        out.sink.polygon_text(
            &scope.modifier,
            &self.idbuf,
            &[a.to_array(), b.to_array(), c.to_array()],
            &[Some(ta), Some(tb), Some(tc)],
            &self.scratch.prim.loc,
        )?;
        Ok(true)
    }

    /// Faces read as a run ([`mog::read::Reader::next_faces`]) at the top
    /// level: face k has `arities[k]` of `indices` and was read at line
    /// `first + k`.
    fn face_run(
        &mut self,
        scope: &Scope,
        file: &Arc<str>,
        first: u32,
        indices: &[u32],
        arities: &[u32],
        out: &mut Out<'_>,
    ) -> Result<(), Error> {
        let verts = scope.vertices.clone();
        let mut loc = Loc::new(file.clone(), first, 1);
        let mut at = 0;
        for &n in arities {
            let face = &indices[at..at + n as usize];
            at += n as usize;
            self.faces += 1;
            self.face(scope, verts.as_deref(), &loc, face, out)?;
            loc.line = loc.line.saturating_add(1);
        }
        Ok(())
    }

    /// True when a face needs none of [`State::polygon`]'s repairs: no
    /// repeated vertex, some area, planar as Radiance judges it.
    fn clean_face(&self, pts: &[DVec3]) -> bool {
        if let [a, b, c] = *pts {
            return clean_triangle(a, b, c);
        }
        if pts.windows(2).any(|w| w[0] == w[1]) || pts.first() == pts.last() {
            return false;
        }
        let area2 = mog::geom::newell_normal(pts).length();
        let ext = extent(pts);
        area2 > 1e-14 * ext * ext && mog::geom::is_planar_for_radiance(pts)
    }

    /// A polygon already in the output frame.
    fn polygon(
        &mut self,
        scope: &Scope,
        loc: &Loc,
        mut outer: Vec<DVec3>,
        holes: Vec<Vec<DVec3>>,
        out: &mut Out<'_>,
    ) -> Result<(), Error> {
        dedup_loop(&mut outer);
        if outer.len() < 3 {
            self.pts = outer;
            return self.drop_rec(
                loc,
                "degenerate",
                "polygon with fewer than 3 distinct vertices",
            );
        }
        let area2 = if outer.len() == 3 {
            (outer[1] - outer[0]).cross(outer[2] - outer[0]).length()
        } else {
            mog::geom::newell_normal(&outer).length()
        };
        let ext = extent(&outer);
        if area2.is_nan() || area2 <= 1e-14 * ext * ext {
            self.pts = outer;
            return self.drop_rec(loc, "zero-area", "polygon of zero area");
        }
        self.note_use(scope);
        self.new_id(&scope.safe);
        if holes.is_empty() {
            if outer.len() == 3 || mog::geom::is_planar_for_radiance(&outer) {
                let r = self.poly(out, loc, &scope.modifier, None, &outer);
                self.pts = outer;
                return Ok(r?);
            }
            let poly = Polygon { outer, holes };
            return self.split(scope, loc, &poly, out);
        }
        let poly = Polygon { outer, holes };
        match mog::geom::keyhole(&poly) {
            Ok(ring) if mog::geom::is_planar_for_radiance(&ring) => {
                self.report.keyholed += 1;
                self.poly(out, loc, &scope.modifier, None, &ring)?;
                Ok(())
            }
            Ok(_) => self.split(scope, loc, &poly, out),
            Err(e) => Err(at(
                loc,
                format_args!("face with holes in object '{}': {e}", scope.object),
            )),
        }
    }

    /// A face Radiance would call non-planar: triangles of its best-fit-plane triangulation.
    fn split(
        &mut self,
        scope: &Scope,
        loc: &Loc,
        poly: &Polygon,
        out: &mut Out<'_>,
    ) -> Result<(), Error> {
        let tris = mog::geom::triangulate(poly).map_err(|e| {
            at(
                loc,
                format_args!(
                    "non-planar face in object '{}' cannot be split: {e}",
                    scope.object
                ),
            )
        })?;
        self.report.split += 1;
        for (k, t) in tris.iter().enumerate() {
            let id = self.id_with(&k.to_string());
            self.poly(out, loc, &scope.modifier, Some(&id), t)?;
        }
        Ok(())
    }

    fn torus(
        &mut self,
        scope: &Scope,
        loc: &Loc,
        t: &mog::Torus,
        out: &mut Out<'_>,
    ) -> Result<(), Error> {
        let k = self.f_scale;
        let moved = mog::Torus {
            centre: self.map(t.centre),
            axis: self.f * t.axis,
            start: self.f * t.start,
            bend_radius: t.bend_radius * k,
            pipe_radius: t.pipe_radius * k,
            ..*t
        };
        let f = torus::Frame::new(&moved).map_err(|e| at(loc, e))?;
        if f.pipe <= FTINY {
            return self.drop_rec(
                loc,
                "degenerate",
                format_args!(
                    "torus pipe radius '{}' at or below Radiance's FTINY (1e-6 m)",
                    t.pipe_radius
                ),
            );
        }
        self.map(f.centre_line(f.sweep) + f.pipe * f.w);
        self.note_use(scope);
        self.new_id(&scope.safe);
        let md: &Arc<str> = &scope.modifier;
        let n = torus::worm_segments(self.opts.torus, f.bend, f.sweep);
        if scope.opaque {
            if scope.code.is_none() {
                self.inherit_tori = true;
            }
            let dev = torus::worm_deviation(&f, n);
            self.report.worms += 1;
            self.report.worm_segments += n;
            self.report.max_deviation = self.report.max_deviation.max(dev);
            for part in torus::worm(&f, n, t.capped) {
                match part {
                    torus::WormPart::Sphere { i, centre } => {
                        let id = self.id_with(&format!("s{i}"));
                        emit(
                            &mut self.scratch,
                            out,
                            loc,
                            md,
                            Kind::Sphere,
                            &id,
                            [centre.x, centre.y, centre.z, f.pipe],
                        )?
                    }
                    torus::WormPart::Cylinder { i, p0, p1 } => {
                        let id = self.id_with(&format!("c{i}"));
                        emit(
                            &mut self.scratch,
                            out,
                            loc,
                            md,
                            Kind::Cylinder,
                            &id,
                            xyz(p0).into_iter().chain(xyz(p1)).chain([f.pipe]),
                        )?
                    }
                    torus::WormPart::Cap {
                        end,
                        centre,
                        normal,
                    } => self.ring(
                        out,
                        loc,
                        md,
                        &format!("e{end}"),
                        centre,
                        normal,
                        0.0,
                        f.pipe,
                    )?,
                }
            }
        } else {
            let target = match self.opts.torus {
                Segmentation::Tolerance(tol) => tol,
                Segmentation::Step(_) => torus::worm_deviation(&f, n),
            };
            let (na, nm) = torus::facet_counts(&f, target);
            let dev = torus::facet_deviation(&f, na, nm);
            let quads = torus::facets(&f, na, nm, t.capped);
            self.report.faceted += 1;
            self.report.facets += quads.len();
            self.report.max_deviation = self.report.max_deviation.max(dev);
            for (j, q) in quads.iter().enumerate() {
                let id = self.id_with(&format!("f{j}"));
                self.poly(out, loc, md, Some(&id), q)?;
            }
        }
        Ok(())
    }

    fn instance(
        &mut self,
        scope: &Scope,
        loc: &Loc,
        inst: &Instance,
        outer: Option<&DMat4>,
        out: &mut Out<'_>,
    ) -> Result<(), Error> {
        if self.is_library_ref(&inst.name) {
            if let Some(lib) = self.opts.luminaires.clone() {
                return self.luminaire(&lib, scope, loc, inst, outer, out);
            }
        }
        let body = self.defs.get(&inst.name).cloned().ok_or_else(|| {
            at(
                loc,
                format_args!(
                    "instance of '{}' before its definition; expected 'define {}' first",
                    inst.name, inst.name
                ),
            )
        })?;
        let m = match outer {
            Some(o) => *o * inst.to_dmat4(),
            None => inst.to_dmat4(),
        };
        // The placement in the output frame, P = F M F^-1, takes the
        // definition file's (output-frame) coordinates to the scene's.
        let f4 = DMat4::from_mat3(self.f);
        let p = f4 * m * f4.inverse();
        let lin = DMat3::from_mat4(p);
        let mut reason: Option<&str> = None;
        let mut sim = None;
        if self.opts.defs.is_none() {
            reason = Some("no --defs directory");
        } else {
            sim = similarity(&lin);
            if sim.is_none() {
                reason = Some("not rotation, uniform scale and translation");
            }
        }
        if reason.is_none() && self.holds_luminaire(&inst.name, 0) {
            // A definition file moved by xform would scale the fixture with it.
            reason = Some("holds a library luminaire");
        }
        if reason.is_none() {
            self.ensure_def_file(&inst.name, loc)?;
            if self.written[&inst.name].inherited_tori && !scope.opaque {
                reason = Some("tori inheriting a non-opaque material");
            }
        }
        if let Some(why) = reason {
            *self.report.expanded.entry(why.to_string()).or_insert(0) += 1;
            if self.opts.defs.is_some() {
                out.comment(&format!(
                    " mog2rad: instance of '{}' at {loc} expanded: {why}",
                    inst.name
                ))?;
            }
            let mut inner = Scope {
                material_set: false,
                object: Arc::from(""),
                safe: Arc::from("mog"),
                vertices: None,
                ..scope.clone()
            };
            for r in body.iter() {
                self.body(&mut inner, r, Some(&m), out)
                    .map_err(|e| match e {
                        Error::At {
                            loc: l,
                            message,
                            mut placed_by,
                        } => {
                            placed_by.push((inst.name.clone(), loc.clone()));
                            Error::At {
                                loc: l,
                                message,
                                placed_by,
                            }
                        }
                        other => other,
                    })?;
            }
            return Ok(());
        }
        let (s, q) = sim.expect("a similarity");
        let def = self.written[&inst.name].clone();
        self.report.placed += 1;
        self.new_id(&scope.safe);
        let prefix = self.idbuf.clone();
        if def.uses_inherit {
            if scope.code.is_none() {
                self.inherit_used = true;
            } else {
                self.note_use(scope);
            }
            let alias = Primitive {
                modifier: radscene::VOID_ID.to_string(),
                ptype: radscene::ALIAS_KEY.to_string(),
                ident: inherit_alias(&inst.name),
                sargs: vec![scope.modifier.to_string()],
                iargs: Vec::new(),
                rargs: Vec::new(),
                loc: rloc(loc),
            };
            out.sink.primitive(&alias)?;
        }
        if def.inherited_tori && scope.code.is_none() {
            self.inherit_tori = true;
        }
        let reference = if self.in_def_file {
            &def.file_name
        } else {
            &def.reference
        };
        out.counts.xform += 1;
        out.sink.command(
            &format!(
                "xform -n {prefix}{} {reference}",
                xform_args(s, &q, p.w_axis.truncate())
            ),
            &rloc(loc),
        )?;
        Ok(())
    }

    /// Whether an instance of `name` places the library's fixture: a
    /// `lum.NAME` the model leaves undefined or defines empty (MOG's way of
    /// declaring it), with a library given.
    fn is_library_ref(&self, name: &str) -> bool {
        self.opts.luminaires.is_some()
            && crate::luminaires::is_luminaire(name)
            && self.defs.get(name).is_none_or(|body| {
                body.iter().all(|r| {
                    matches!(
                        r.record,
                        Record::Comment(_) | Record::Object(_) | Record::Material(_)
                    )
                })
            })
    }

    /// Whether definition `name` places a library luminaire, itself or in
    /// a definition it places (depth-bounded: definitions cannot recurse
    /// usefully, and a cycle must not hang the check).
    fn holds_luminaire(&self, name: &str, depth: u32) -> bool {
        let Some(body) = self.defs.get(name) else {
            return false;
        };
        depth < 64
            && body.iter().any(|r| match &r.record {
                Record::Instance(i) => {
                    self.is_library_ref(&i.name) || self.holds_luminaire(&i.name, depth + 1)
                }
                _ => false,
            })
    }

    /// `instance lum.NAME` of the luminaire library: the fixture written
    /// in place, rigidly, with its own identifiers.
    fn luminaire(
        &mut self,
        lib: &ies2lum::library::Library,
        scope: &Scope,
        loc: &Loc,
        inst: &Instance,
        outer: Option<&DMat4>,
        out: &mut Out<'_>,
    ) -> Result<(), Error> {
        let m = match outer {
            Some(o) => *o * inst.to_dmat4(),
            None => inst.to_dmat4(),
        };
        self.new_id(&scope.safe);
        let id = self.idbuf.clone();
        let placed = crate::luminaires::place(
            lib,
            &inst.name,
            &id,
            &m,
            &self.f,
            self.report.input_units,
            self.report.input_up,
        )
        .map_err(|e| at(loc, format_args!("instance of '{}': {e}", inst.name)))?;
        out.comment(&format!(" {}", placed.comment.trim_start()))?;
        for mut p in placed.primitives {
            p.loc = rloc(loc);
            out.sink.primitive(&p)?;
        }
        *self.report.luminaires.entry(inst.name.clone()).or_insert(0) += 1;
        for (f, text) in placed.data_files {
            self.report.data_files.entry(f).or_insert(text);
        }
        Ok(())
    }

    /// Writes a definition's file once, in the output frame; its surfaces
    /// without a material of their own get the inherit alias, which each
    /// placement defines just before its `!xform` line.
    fn ensure_def_file(&mut self, name: &str, loc: &Loc) -> Result<(), Error> {
        if self.written.contains_key(name) {
            return Ok(());
        }
        let defs = self.opts.defs.clone().expect("defs mode");
        let body = self.defs[name].clone();
        let file_name = format!("{}.rad", safe_name(name));
        let path = defs.dir.join(&file_name);
        let reference = if defs.reference.is_empty() {
            file_name.clone()
        } else {
            sh_quote(&format!(
                "{}/{}",
                defs.reference.trim_end_matches('/'),
                file_name
            ))
        };
        std::fs::create_dir_all(&defs.dir).map_err(|e| Error::Path {
            path: defs.dir.clone(),
            message: format!("cannot create definition directory: {e}"),
        })?;
        let fh = File::create(&path).map_err(|e| Error::Path {
            path: path.clone(),
            message: format!("cannot create: {e}"),
        })?;
        let mut writer = Writer::new(BufWriter::new(fh));
        let mut w = Out {
            sink: &mut writer,
            counts: PrimCounts::default(),
        };
        w.comment(&format!(
            " mog2rad: definition '{name}' of {}, placed by the scene's !xform lines",
            loc.file
        ))?;
        let mut scope = Scope {
            modifier: Arc::from(inherit_alias(name)),
            code: None,
            opaque: true,
            material_set: false,
            object: Arc::from(""),
            safe: Arc::from("mog"),
            vertices: None,
        };
        // Recursion is forbidden by the format; mark it anyway so it cannot loop.
        self.written.insert(
            name.to_string(),
            DefFile {
                reference: reference.clone(),
                file_name: file_name.clone(),
                uses_inherit: false,
                inherited_tori: false,
            },
        );
        let saved = (
            std::mem::take(&mut self.inherit_used),
            std::mem::take(&mut self.inherit_tori),
            std::mem::replace(&mut self.in_def_file, true),
        );
        for r in body.iter() {
            self.body(&mut scope, r, None, &mut w)?;
        }
        let (uses_inherit, inherited_tori) = (self.inherit_used, self.inherit_tori);
        (self.inherit_used, self.inherit_tori, self.in_def_file) = saved;
        self.report.def_prims.add(&w.counts);
        writer.into_inner()?;
        self.report
            .def_files
            .insert(name.to_string(), path.display().to_string());
        self.written.insert(
            name.to_string(),
            DefFile {
                reference,
                file_name,
                uses_inherit,
                inherited_tori,
            },
        );
        Ok(())
    }

    fn finish(mut self, prims: PrimCounts) -> Result<Report, Error> {
        if let Some((name, loc, _)) = &self.capturing {
            return Err(at(loc, format_args!("definition '{name}' has no 'enddef'")));
        }
        if let Some(m) = &self.opts.materials {
            let missing: Vec<&str> = self
                .report
                .used
                .iter()
                .map(String::as_str)
                .filter(|c| !m.is_defined(c))
                .collect();
            if !missing.is_empty() {
                return Err(Error::Materials {
                    file: self.opts.materials_name.clone(),
                    problem: MaterialProblem::Undefined(
                        missing.iter().map(|c| c.to_string()).collect(),
                    ),
                });
            }
            for c in &self.report.used {
                if let Err(e) = m.opacity(c) {
                    return Err(Error::Materials {
                        file: self.opts.materials_name.clone(),
                        problem: MaterialProblem::NotAMaterial(e),
                    });
                }
            }
            self.report.unused = m
                .names()
                .filter(|n| !self.report.used.contains(*n))
                .map(str::to_string)
                .collect();
        }
        if self.report.max_coord >= FAR {
            let msg = format!(
                "coordinates reach {} m from the origin; Radiance keeps about 1e-6 of the scene's size as its smallest detail (store the model near 0 with a MOG 'origin')",
                radscene::num::fmt_f64(self.report.max_coord)
            );
            self.warn(None, "far-from-origin", msg)?;
        }
        if self.faces > 0 {
            *self.report.records.entry("faces").or_insert(0) += self.faces;
        }
        self.report.prims = prims;
        Ok(self.report)
    }
}

/// [`State::clean_face`] of a triangle. A triangle is planar, and one with
/// a repeated vertex has a cross product of exactly zero: its area alone
/// decides.
#[inline]
fn clean_triangle(a: DVec3, b: DVec3, c: DVec3) -> bool {
    let area2 = (b - a).cross(c - a).length();
    // Plain comparisons, not f64::max's NaN rules: every point is finite
    // (the reader and the frame see to it), and this runs for every face of
    // a mesh.
    let big = |x: f64, y: f64| if x > y { x } else { y };
    let small = |x: f64, y: f64| if x < y { x } else { y };
    let e = |x: f64, y: f64, z: f64| big(x, big(y, z)) - small(x, small(y, z));
    let ext = big(e(a.x, b.x, c.x), big(e(a.y, b.y, c.y), e(a.z, b.z, c.z)));
    area2 > 1e-14 * ext * ext
}

fn face_points(scope: &Scope, loc: &Loc, face: &Face) -> Result<Vec<DVec3>, Error> {
    let verts = scope
        .vertices
        .as_ref()
        .ok_or_else(|| at(loc, "'face' without a 'vertices' table before it"))?;
    face.indices
        .iter()
        .map(|&i| {
            verts.positions.get(i as usize).copied().ok_or_else(|| {
                at(
                    loc,
                    format_args!(
                        "face index '{i}' out of range; the vertex table has {} vertices",
                        verts.positions.len()
                    ),
                )
            })
        })
        .collect()
}

/// An instance transform applied to a definition's record.
fn transform(rec: &Record, m: &DMat4) -> Result<Record, String> {
    mog::geom::transform_record(rec, m).map_err(|e| e.to_string())
}

/// Drops consecutive repeated vertices (and a last that repeats the first).
fn dedup_loop(pts: &mut Vec<DVec3>) {
    pts.dedup();
    while pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
}

fn extent(pts: &[DVec3]) -> f64 {
    let (mut lo, mut hi) = (pts[0], pts[0]);
    for &p in &pts[1..] {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (hi - lo).max_element()
}

/// A MOG location as a Radiance primitive's.
fn rloc(loc: &Loc) -> radscene::Loc {
    radscene::Loc {
        file: loc.file.clone(),
        line: loc.line,
        col: loc.col,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn rot(a: f64, b: f64, c: f64) -> DMat3 {
        DMat3::from_rotation_z(c.to_radians())
            * DMat3::from_rotation_y(b.to_radians())
            * DMat3::from_rotation_x(a.to_radians())
    }

    #[test]
    fn xform_arguments_read_as_xform_applies_them() {
        assert_eq!(xform_args(1.0, &DMat3::IDENTITY, DVec3::ZERO), "");
        assert_eq!(
            xform_args(2.0, &rot(0.0, 0.0, 90.0), DVec3::new(5.0, 1.0, 0.0)),
            " -rz 90 -s 2 -t 5 1 0"
        );
        // Gimbal lock: b = 90 degrees, the rest folded into c.
        let (a, b, c) = euler_xyz(&rot(30.0, 90.0, 10.0));
        let back = rot(a, b, c);
        assert!((back - rot(30.0, 90.0, 10.0))
            .to_cols_array()
            .iter()
            .all(|x| x.abs() < 1e-12));
    }

    #[test]
    fn similarity_refuses_mirrors_shears_and_stretches() {
        assert!(similarity(&DMat3::from_diagonal(DVec3::new(-1.0, 1.0, 1.0))).is_none());
        assert!(similarity(&DMat3::from_diagonal(DVec3::new(1.0, 2.0, 1.0))).is_none());
        assert!(similarity(&DMat3::from_cols(
            DVec3::X,
            DVec3::new(0.5, 1.0, 0.0),
            DVec3::Z
        ))
        .is_none());
        let (s, q) = similarity(&(rot(10.0, 20.0, 30.0) * 3.0)).unwrap();
        assert!(
            (s - 3.0).abs() < 1e-15 && (q - rot(10.0, 20.0, 30.0)).abs_diff_eq(DMat3::ZERO, 1e-15)
        );
    }

    #[test]
    fn paths_in_commands_are_quoted_for_sh() {
        assert_eq!(sh_quote("defs/chair.rad"), "defs/chair.rad");
        assert_eq!(sh_quote("my defs/chair.rad"), "'my defs/chair.rad'");
        assert_eq!(sh_quote("it's/a.rad"), r"'it'\''s/a.rad'");
    }

    #[test]
    fn safe_names_keep_identifiers_unique() {
        assert_eq!(safe_name(""), "mog");
        assert_eq!(safe_name("tree/ground"), "tree/ground");
        assert_eq!(safe_name("wall 1.5 \"x\""), "wall_1_5__x_");
        assert!(!safe_name("a.b.c").contains('.'));
    }

    proptest! {
        #[test]
        fn euler_angles_recompose_any_rotation(a in -180.0f64..180.0, b in -90.0f64..90.0, c in -180.0f64..180.0) {
            let q = rot(a, b, c);
            let (x, y, z) = euler_xyz(&q);
            let back = rot(x, y, z);
            prop_assert!((back - q).to_cols_array().iter().all(|e| e.abs() < 1e-12), "{a} {b} {c} -> {x} {y} {z}");
        }
    }
}
