//! The streaming OBJ reader: one pass over the bytes, faces written as they
//! are read, memory bounded by the vertex tables (`v`, `vt`, `vn`) and one
//! chunk of faces.
//!
//! OBJ faces index one global vertex list with separate position, texture
//! and normal indices; MOG faces index a `vertices` table whose rows carry
//! all three. Faces are therefore gathered in chunks, one per run of faces
//! with the same group/object and material (what tobj calls a model) or at
//! most [`CHUNK_FACES`] faces; each chunk becomes one `vertices` record of
//! the distinct (v, vt, vn) corners its faces use, in order of first use,
//! then its `face` records. Small files come out exactly as tobj's models
//! made them; a large group is split into several tables, which costs a
//! few repeated vertices at the seams and keeps memory flat in the number
//! of faces.
//!
//! Every statement is checked as it is read and a broken one is an error at
//! `file:line:col` naming the token. Statements of the OBJ specification
//! that MOG cannot keep (free-form geometry, display and render attributes,
//! `l` and `p` elements, smoothing groups, a `w` weight that is not 1) are
//! counted and reported once each; only text that is no OBJ statement is an
//! error. `.mtl` libraries are parsed by tobj, which does that well.

use crate::{matinfo, Error, Options, NO_MATERIAL};
use mog::import::{Report, Resolver, Sink, Warning};
use mog::text::VertexText;
use mog::{Loc, Located, Record, Vertices};
use std::collections::{BTreeMap, HashMap};
use std::hash::{BuildHasherDefault, Hasher};
use std::io::BufRead;
use std::path::Path;
use std::sync::Arc;

/// Most faces gathered before a chunk is written.
pub const CHUNK_FACES: usize = 1 << 16;

/// Statements of the OBJ specification that MOG has no use for: free-form
/// geometry, grouping and display/render attributes (and `vw`, which some
/// exporters write). Skipped, counted in a warning.
pub const UNSUPPORTED: &[&str] = &[
    "vp",
    "cstype",
    "deg",
    "bmat",
    "step",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "con",
    "mg",
    "bevel",
    "c_interp",
    "d_interp",
    "lod",
    "usemap",
    "maplib",
    "shadow_obj",
    "trace_obj",
    "ctech",
    "stech",
    "res",
    "call",
    "csh",
    "vw",
    "bsp",
    "bzp",
    "cdc",
    "cdp",
];

/// A fast hasher for the (v, vt, vn) corner keys (no HashDoS concern: the
/// keys are indices already checked in range, and nothing iterates the map).
#[derive(Default)]
struct CornerHasher(u64);

impl Hasher for CornerHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(5) ^ u64::from(b)).wrapping_mul(0x517c_c1b7_2722_0a95);
        }
    }
    fn write_u32(&mut self, i: u32) {
        self.0 = (self.0.rotate_left(5) ^ u64::from(i)).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
}

type CornerMap = HashMap<(u32, u32, u32), u32, BuildHasherDefault<CornerHasher>>;

fn is_blank(c: u8) -> bool {
    c == b' ' || (b'\t'..=b'\r').contains(&c)
}

/// Byte ranges of `line`'s blank-separated tokens. Only ASCII blanks
/// separate (as tobj and tinyobjloader read OBJ); columns are byte offsets + 1.
fn split(line: &[u8], out: &mut Vec<(usize, usize)>) {
    out.clear();
    let mut i = 0;
    while i < line.len() {
        while i < line.len() && is_blank(line[i]) {
            i += 1;
        }
        if i == line.len() {
            break;
        }
        let s = i;
        while i < line.len() && !is_blank(line[i]) {
            i += 1;
        }
        out.push((s, i));
    }
}

/// A signed decimal integer, without the general parser (face indices are
/// the bulk of an OBJ file).
fn int(b: &[u8]) -> Option<i64> {
    let (neg, d) = match b.first()? {
        b'-' => (true, &b[1..]),
        b'+' => (false, &b[1..]),
        _ => (false, b),
    };
    if d.is_empty() || d.len() > 18 {
        return None;
    }
    let mut v: i64 = 0;
    for &c in d {
        if !c.is_ascii_digit() {
            return None;
        }
        v = v * 10 + i64::from(c - b'0');
    }
    Some(if neg { -v } else { v })
}

/// `mtllib` file names: several per line. A name may hold blanks: Blender
/// groups the line by its `.mtl` extensions ("my lib.mtl other.mtl" is two
/// names), tinyobjloader splits at blanks not escaped by `\`. Both agree
/// on every ordinary line; a line with `.mtl` in it is read Blender's way,
/// any other tinyobjloader's.
pub fn mtllib_names(rest: &str) -> Vec<String> {
    let rest = rest.trim();
    let lower = rest.to_ascii_lowercase();
    let mut names = Vec::new();
    if lower.contains(".mtl") {
        let mut start = 0;
        let mut from = 0;
        while let Some(k) = lower[from..].find(".mtl") {
            let end = from + k + 4;
            // An extension ends at a blank or the end of the line.
            if end == rest.len() || rest.as_bytes()[end].is_ascii_whitespace() {
                let n = rest[start..end].trim();
                if !n.is_empty() {
                    names.push(n.replace("\\ ", " "));
                }
                start = end;
            }
            from = end;
        }
        let tail = rest[start..].trim();
        if !tail.is_empty() {
            names.push(tail.replace("\\ ", " "));
        }
        return names;
    }
    let mut cur = String::new();
    let mut chars = rest.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\\' && chars.peek().is_some_and(|n| n.is_whitespace()) {
            cur.push(chars.next().unwrap_or(' '));
        } else if c.is_whitespace() {
            if !cur.is_empty() {
                names.push(std::mem::take(&mut cur));
            }
        } else {
            cur.push(c);
        }
    }
    if !cur.is_empty() {
        names.push(cur);
    }
    names
}

/// One chunk of faces with the same object and material.
#[derive(Default)]
struct Chunk {
    /// Distinct corners (v, vt + 1, vn + 1; 0 = none) in order of first use.
    corners: Vec<(u32, u32, u32)>,
    /// Local index per face corner, faces one after another.
    indices: Vec<u32>,
    arities: Vec<u32>,
    lines: Vec<(u32, u32)>,
    map: CornerMap,
    /// Generation stamps for the common position-only corner.
    generation: u32,
}

struct State<'a> {
    file: Arc<str>,
    opts: &'a Options,
    sink: &'a mut dyn Sink,
    positions: Vec<[f64; 3]>,
    /// The text of each position, made once from its tokens: a vertex is
    /// written into every chunk that uses it, copied, not printed again.
    position_text: VertexText,
    /// The current chunk's table text, reused.
    chunk_text: VertexText,
    /// Threads the machine runs at once.
    threads: usize,
    uvs: Vec<[f64; 2]>,
    normals: Vec<[f64; 3]>,
    /// For position-only corners: the local index of global vertex v in the
    /// current chunk, valid when `stamp[v] == chunk.generation`.
    local: Vec<u32>,
    stamp: Vec<u32>,
    chunk: Chunk,
    /// The object name and material name the current chunk's faces have.
    object: String,
    object_loc: Loc,
    material: Option<String>,
    material_loc: Loc,
    /// What was last written, to write `object`/`material` only on change.
    written_object: Option<String>,
    written_material: Option<String>,
    resolver: Resolver,
    /// Codes given their matinfo already.
    described: std::collections::BTreeSet<String>,
    /// Materials of the libraries read so far; a later definition wins, as
    /// in tobj.
    library: BTreeMap<String, tobj::Material>,
    libraries_loaded: usize,
    used: Vec<String>,
    warnings: Vec<Warning>,
    degenerate: usize,
    skipped: BTreeMap<&'static str, usize>,
    unsupported: BTreeMap<String, usize>,
    weights: usize,
    partial_normals: usize,
    partial_uvs: usize,
}

/// Reads OBJ from `input` and sends its records to `sink` as it goes;
/// see the module doc. `mtllib` names are looked up in `opts.base_dir`.
pub fn import(
    mut input: impl BufRead,
    file_name: &str,
    opts: &Options,
    sink: &mut dyn Sink,
) -> Result<Report, Error> {
    let file: Arc<str> = Arc::from(file_name);
    let mut st = State {
        file: file.clone(),
        opts,
        sink,
        positions: Vec::new(),
        position_text: Default::default(),
        chunk_text: Default::default(),
        threads: std::thread::available_parallelism().map_or(1, usize::from),
        uvs: Vec::new(),
        normals: Vec::new(),
        local: Vec::new(),
        stamp: Vec::new(),
        chunk: Chunk {
            generation: 1,
            ..Default::default()
        },
        object: "unnamed_object".to_string(),
        object_loc: Loc::new(file.clone(), 0, 0),
        material: None,
        material_loc: Loc::new(file.clone(), 0, 0),
        written_object: None,
        written_material: None,
        resolver: Resolver::new(opts.map.clone()),
        described: Default::default(),
        library: BTreeMap::new(),
        libraries_loaded: 0,
        used: Vec::new(),
        warnings: Vec::new(),
        degenerate: 0,
        skipped: BTreeMap::new(),
        unsupported: BTreeMap::new(),
        weights: 0,
        partial_normals: 0,
        partial_uvs: 0,
    };
    let header = Loc::new(file.clone(), 0, 0);
    st.emit(header.clone(), Record::Units(opts.units))?;
    st.emit(header, Record::Up(opts.up))?;

    let mut buf: Vec<u8> = Vec::with_capacity(256);
    let mut joined: Vec<u8> = Vec::new();
    let mut toks: Vec<(usize, usize)> = Vec::with_capacity(16);
    let mut lno: u32 = 0;
    // Bytes read so far, and where a block of vertex lines may next be
    // tried (not again within a buffer where one stopped early).
    let (mut pos, mut no_block_before) = (0u64, 0u64);
    loop {
        // Most lines are plain faces and vertices: read them in the
        // input's buffer, without copying the line out (what follows does,
        // for the rest and for any line these refuse).
        if lno > 0 {
            let chunk = input.fill_buf().map_err(|e| Error::File {
                file: file_name.to_string(),
                message: format!("cannot read: {e}"),
            })?;
            if st.threads > 1
                && chunk.len() >= 2 * MIN_HALF
                && pos >= no_block_before
                && matches!(chunk, [b'v', c, ..] if is_blank(*c))
            {
                let (n, lines) = st.vertex_block(chunk);
                if n == 0 {
                    no_block_before = pos + chunk.len().min(READ_BYTES) as u64;
                } else {
                    input.consume(n);
                    pos += n as u64;
                    lno += lines;
                    continue;
                }
            }
            let chunk = input.fill_buf().map_err(|e| Error::File {
                file: file_name.to_string(),
                message: format!("cannot read: {e}"),
            })?;
            let used = match chunk {
                // A face is read to its newline in one pass.
                [b'f', c, ..] if is_blank(*c) => st.plain_face(chunk, lno + 1, true)?,
                [b'v', c, ..] if is_blank(*c) => st.text_vertex(chunk).or_else(|| {
                    memchr::memchr(b'\n', chunk)
                        .filter(|&nl| {
                            let line = trim_eol(&chunk[..=nl]);
                            line.last() != Some(&b'\\') && st.plain_vertex(line)
                        })
                        .map(|nl| nl + 1)
                }),
                _ => None,
            };
            if let Some(n) = used {
                input.consume(n);
                pos += n as u64;
                lno += 1;
                continue;
            }
        }
        buf.clear();
        let n = input.read_until(b'\n', &mut buf).map_err(|e| Error::File {
            file: file_name.to_string(),
            message: format!("cannot read: {e}"),
        })?;
        if n == 0 {
            break;
        }
        pos += n as u64;
        lno += 1;
        let first_line = lno;
        let mut line = trim_eol(&buf);
        if lno == 1 {
            // A UTF-8 byte order mark (some Windows exporters write one).
            line = line.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(line);
        }
        // `\` at the end of a line continues the statement on the next.
        if line.last() == Some(&b'\\') {
            joined.clear();
            joined.extend_from_slice(&line[..line.len() - 1]);
            loop {
                buf.clear();
                let n = input.read_until(b'\n', &mut buf).map_err(|e| Error::File {
                    file: file_name.to_string(),
                    message: format!("cannot read: {e}"),
                })?;
                if n == 0 {
                    break;
                }
                pos += n as u64;
                lno += 1;
                let next = trim_eol(&buf);
                joined.push(b' ');
                match next.strip_suffix(b"\\") {
                    Some(more) => joined.extend_from_slice(more),
                    None => {
                        joined.extend_from_slice(next);
                        break;
                    }
                }
            }
            line = &joined;
        }
        if st.plain_face(line, first_line, false)?.is_some() {
            continue;
        }
        // ASCII (nearly every line) is UTF-8: the full check only for the rest.
        if !line.is_ascii() && std::str::from_utf8(line).is_err() {
            return Err(st.at(first_line, 1, "not UTF-8 text; is this an OBJ file?".into()));
        }
        split(line, &mut toks);
        let Some(&(s0, e0)) = toks.first() else {
            continue;
        };
        let kw = &line[s0..e0];
        if kw[0] == b'#' {
            continue;
        }
        st.statement(line, &toks, first_line)?;
    }
    st.flush()?;
    Ok(st.finish())
}

/// Bytes obj2mog's input buffer holds: vertex lines are read two halves
/// of it at a time, two threads at once.
pub const READ_BYTES: usize = 1 << 22;

/// Smallest half worth a thread of its own.
const MIN_HALF: usize = 1 << 18;

/// The commonest vertex line, `v` and three canonical decimals
/// ([`numtext::canonical_decimal_prefix`]) to the newline, at the start
/// of `buf`, read in one pass into `positions` and `text`; the bytes read,
/// or `None` (nothing done) for any other line.
fn text_vertex_line(
    buf: &[u8],
    positions: &mut Vec<[f64; 3]>,
    text: &mut VertexText,
) -> Option<usize> {
    if !matches!(buf, [b'v', c, ..] if is_blank(*c)) {
        return None;
    }
    let mut texts: [&[u8]; 3] = [&[]; 3];
    let mut xyz = [0.0f64; 3];
    let mut i = 1;
    let blank = |c: Option<&u8>| c.is_some_and(|&c| is_blank(c) && c != b'\n');
    for k in 0..3 {
        while blank(buf.get(i)) {
            i += 1;
        }
        let (t, x, n) = numtext::canonical_decimal_prefix(buf.get(i..)?)?;
        i += n;
        if !buf.get(i).is_some_and(|&c| is_blank(c)) {
            return None;
        }
        (texts[k], xyz[k]) = (t, x);
    }
    while blank(buf.get(i)) {
        i += 1;
    }
    if buf.get(i) != Some(&b'\n') {
        return None;
    }
    positions.push(xyz);
    text.push_canonical(texts);
    Some(i + 1)
}

/// The common vertex, `v` and three numbers of the common form
/// ([`mog::read::parse_common_number`]; `line` without its newline), read
/// without the general tokenizer; false (and nothing done) for any other
/// line, which the general path reads and judges.
fn plain_vertex_line(line: &[u8], positions: &mut Vec<[f64; 3]>, text: &mut VertexText) -> bool {
    if !matches!(line, [b'v', c, ..] if is_blank(*c)) || line.last() == Some(&b'\\') {
        return false;
    }
    let mut texts: [&[u8]; 3] = [&[]; 3];
    let mut all_text = true;
    let mut xyz = [0.0f64; 3];
    let mut n = 0;
    for t in line[1..].split(|&c| is_blank(c)) {
        if t.is_empty() {
            continue;
        }
        if n == 3 {
            return false;
        }
        // Text and value in one pass; other spellings by the reader's.
        match numtext::canonical_decimal(t) {
            Some((c, x)) => (xyz[n], texts[n]) = (x, c),
            None => match mog::read::parse_common_number(t) {
                Some(x) => (xyz[n], all_text) = (x, false),
                None => return false,
            },
        }
        n += 1;
    }
    if n != 3 {
        return false;
    }
    positions.push(xyz);
    if all_text {
        text.push_canonical(texts);
    } else {
        text.push_none();
    }
    true
}

/// The vertex lines at the start of `block` that the line-by-line path's
/// fast readers take ([`text_vertex_line`], else [`plain_vertex_line`]),
/// up to the first other line: the bytes and the lines read.
fn vertex_lines(
    block: &[u8],
    positions: &mut Vec<[f64; 3]>,
    text: &mut VertexText,
) -> (usize, u32) {
    let (mut at, mut lines) = (0, 0);
    loop {
        let rest = &block[at..];
        let n = match text_vertex_line(rest, positions, text) {
            Some(n) => n,
            None => match memchr::memchr(b'\n', rest) {
                Some(nl) if plain_vertex_line(trim_eol(&rest[..=nl]), positions, text) => nl + 1,
                _ => return (at, lines),
            },
        };
        at += n;
        lines += 1;
    }
}

fn trim_eol(b: &[u8]) -> &[u8] {
    let b = b.strip_suffix(b"\n").unwrap_or(b);
    b.strip_suffix(b"\r").unwrap_or(b)
}

impl State<'_> {
    fn at(&self, line: u32, col: usize, message: String) -> Error {
        Error::At {
            loc: Loc::new(self.file.clone(), line, col as u32),
            message,
        }
    }

    fn emit(&mut self, loc: Loc, record: Record) -> Result<(), Error> {
        self.sink
            .record(Located { loc, record })
            .map_err(Error::Sink)
    }

    fn number(&self, line: &[u8], (s, e): (usize, usize), lno: u32) -> Result<f64, Error> {
        if let Some(x) = mog::read::parse_common_number(&line[s..e]) {
            return Ok(x);
        }
        // The line was checked to be UTF-8 and tokens split at ASCII bytes.
        let t = std::str::from_utf8(&line[s..e]).unwrap_or("");
        match mog::read::parse_number(t) {
            Ok(x) => Ok(x),
            Err(_) => match t.parse::<f64>() {
                Ok(_) => Err(self.at(lno, s + 1, format!("'{t}' is not a finite number; NaN and infinite coordinates cannot be placed"))),
                Err(_) => Err(self.at(lno, s + 1, format!("expected a number, found '{}'", short(t)))),
            },
        }
    }

    /// The rest of the line after the keyword, trimmed (names with blanks).
    fn rest<'l>(line: &'l [u8], toks: &[(usize, usize)]) -> &'l str {
        std::str::from_utf8(&line[toks[0].1..]).unwrap_or("").trim()
    }

    fn statement(&mut self, line: &[u8], toks: &[(usize, usize)], lno: u32) -> Result<(), Error> {
        let (s0, e0) = toks[0];
        let kw = &line[s0..e0];
        let c0 = s0 + 1;
        let nrest = toks.len() - 1;
        match kw {
            b"v" => {
                // x y z, then optionally w (a weight of rational curves and
                // surfaces: polygons ignore it, as obj2rad does) or r g b.
                if nrest != 3 && nrest != 4 && nrest != 6 {
                    let col = if nrest > 6 { toks[7].0 + 1 } else { c0 };
                    return Err(self.at(lno, col, format!("expected 3 numbers after 'v' (or 4 with w, 6 with r g b), found {nrest}")));
                }
                let x = self.number(line, toks[1], lno)?;
                let y = self.number(line, toks[2], lno)?;
                let z = self.number(line, toks[3], lno)?;
                for &t in &toks[4..] {
                    let v = self.number(line, t, lno)?;
                    if nrest == 4 && v != 1.0 {
                        self.weights += 1;
                    }
                }
                self.positions.push([x, y, z]);
                let tok = |(s, e): (usize, usize)| &line[s..e];
                self.position_text
                    .push_tokens([tok(toks[1]), tok(toks[2]), tok(toks[3])]);
            }
            b"vt" => {
                if !(1..=3).contains(&nrest) {
                    let col = if nrest > 3 { toks[4].0 + 1 } else { c0 };
                    return Err(self.at(
                        lno,
                        col,
                        format!("expected 1 to 3 numbers after 'vt', found {nrest}"),
                    ));
                }
                let u = self.number(line, toks[1], lno)?;
                let v = if nrest >= 2 {
                    self.number(line, toks[2], lno)?
                } else {
                    0.0
                };
                if nrest == 3 {
                    self.number(line, toks[3], lno)?;
                }
                self.uvs.push([u, v]);
            }
            b"vn" => {
                if nrest != 3 {
                    let col = if nrest > 3 { toks[4].0 + 1 } else { c0 };
                    return Err(self.at(
                        lno,
                        col,
                        format!("expected 3 numbers after 'vn', found {nrest}"),
                    ));
                }
                let x = self.number(line, toks[1], lno)?;
                let y = self.number(line, toks[2], lno)?;
                let z = self.number(line, toks[3], lno)?;
                self.normals.push([x, y, z]);
            }
            b"f" => {
                if nrest < 3 {
                    self.check_refs(line, toks, lno)?;
                    self.degenerate += 1;
                } else {
                    self.corners(line, toks, lno)?;
                    self.chunk.arities.push(nrest as u32);
                    self.chunk.lines.push((lno, c0 as u32));
                    if self.chunk.arities.len() >= CHUNK_FACES {
                        self.flush()?;
                    }
                }
            }
            b"l" | b"p" => {
                // Checked like faces, then counted: no surface.
                self.check_refs(line, toks, lno)?;
                let k = if kw == b"l" { "line" } else { "point" };
                *self.skipped.entry(k).or_default() += 1;
            }
            b"o" | b"g" => {
                // As tobj: the rest of the line names the object, and a
                // name ends the faces of the one before.
                let name = Self::rest(line, toks);
                let name = if name.is_empty() {
                    "unnamed_object"
                } else {
                    name
                };
                if name != self.object {
                    self.flush()?;
                    self.object = name.to_string();
                }
                self.object_loc = Loc::new(self.file.clone(), lno, c0 as u32);
            }
            b"s" => {
                let v = if nrest > 0 {
                    &line[toks[1].0..toks[1].1]
                } else {
                    b"off"
                };
                if v != b"off" && v != b"0" {
                    *self
                        .unsupported
                        .entry("s (smoothing groups; only explicit vn normals are kept)".into())
                        .or_default() += 1;
                }
            }
            b"mtllib" => {
                let names = mtllib_names(Self::rest(line, toks));
                if names.is_empty() {
                    return Err(self.at(lno, c0, "'mtllib' needs a file name".into()));
                }
                for n in names {
                    self.load_library(&n, lno)?;
                }
            }
            b"usemtl" => {
                let name = Self::rest(line, toks);
                if name.is_empty() {
                    return Err(self.at(lno, c0, "'usemtl' needs a material name".into()));
                }
                if self.material.as_deref() != Some(name) {
                    self.flush()?;
                    self.material = Some(name.to_string());
                }
                self.material_loc = Loc::new(self.file.clone(), lno, c0 as u32);
                if !self.used.iter().any(|u| u == name) {
                    self.used.push(name.to_string());
                }
            }
            k => {
                let k = std::str::from_utf8(k).unwrap_or("?");
                if UNSUPPORTED.contains(&k) {
                    *self.unsupported.entry(format!("'{k}'")).or_default() += 1;
                } else {
                    return Err(self.at(lno, c0, format!("unknown OBJ statement '{}'; expected v, vt, vn, f, g, o, usemtl, mtllib, s or a comment", short(k))));
                }
            }
        }
        Ok(())
    }

    /// The 0-based (v, vt, vn) of one vertex reference, checked in range.
    fn reference(
        &self,
        line: &[u8],
        (s, e): (usize, usize),
        lno: u32,
    ) -> Result<(u32, Option<u32>, Option<u32>), Error> {
        let t = &line[s..e];
        let shown = || std::str::from_utf8(t).unwrap_or("?").to_string();
        let mut parts: [&[u8]; 3] = [b""; 3];
        let mut np = 0;
        for p in t.split(|&c| c == b'/') {
            if np == 3 {
                np = 4;
                break;
            }
            parts[np] = p;
            np += 1;
        }
        if np > 3 || parts[0].is_empty() {
            return Err(self.at(
                lno,
                s + 1,
                format!(
                    "bad vertex reference '{}'; expected v, v/vt, v//vn or v/vt/vn",
                    short(&shown())
                ),
            ));
        }
        let mut out = [None; 3];
        for (k, p) in parts[..np].iter().enumerate() {
            if p.is_empty() {
                continue;
            }
            let (what, whats, count) = [
                ("vertex", "vertices", self.positions.len()),
                ("texture coordinate", "texture coordinates", self.uvs.len()),
                ("normal", "normals", self.normals.len()),
            ][k];
            let ps = std::str::from_utf8(p).unwrap_or("?");
            let Some(idx) = int(p) else {
                return Err(self.at(
                    lno,
                    s + 1,
                    format!(
                        "bad {what} index '{}' in '{}'; expected a non-zero integer",
                        short(ps),
                        short(&shown())
                    ),
                ));
            };
            let zero_based = if idx > 0 {
                (idx as u64 - 1 < count as u64).then(|| idx as u64 - 1)
            } else if idx < 0 && idx.unsigned_abs() <= count as u64 {
                Some(count as u64 - idx.unsigned_abs())
            } else {
                None
            };
            let Some(i) = zero_based.filter(|&i| i < u32::MAX as u64) else {
                return Err(self.at(
                    lno,
                    s + 1,
                    format!(
                        "{what} index {idx} in '{}' is out of range: {count} {} defined before this line",
                        short(&shown()),
                        if count == 1 { what } else { whats }
                    ),
                ));
            };
            out[k] = Some(i as u32);
        }
        Ok((out[0].unwrap_or(0), out[1], out[2]))
    }

    fn check_refs(&self, line: &[u8], toks: &[(usize, usize)], lno: u32) -> Result<(), Error> {
        for &t in &toks[1..] {
            self.reference(line, t, lno)?;
        }
        Ok(())
    }

    /// The common face, `f` and three or more positive position indices in
    /// range, added to the chunk without the general tokenizer: `text` is
    /// the line, or (`in_buffer`) the input's buffer from the line's start,
    /// read to its first newline. Returns the bytes read (the newline's too); `None`
    /// (and nothing done) for any other line, or one that does not end in
    /// the buffer, which the general path reads.
    fn plain_face(
        &mut self,
        text: &[u8],
        lno: u32,
        in_buffer: bool,
    ) -> Result<Option<usize>, Error> {
        let Some(rest) = text.strip_prefix(b"f") else {
            return Ok(None);
        };
        if !rest.first().is_some_and(|&c| is_blank(c) && c != b'\n') {
            return Ok(None);
        }
        let count = self.positions.len() as u64;
        let mut refs = [0u32; 8];
        let mut n = 0usize;
        let mut i = 0usize;
        // The end of the line: its newline, or the end of a line given
        // without one (the general path's); the end of a buffer is neither.
        let end = loop {
            let Some(&c) = rest.get(i) else {
                if in_buffer {
                    return Ok(None);
                }
                break i;
            };
            if c == b'\n' {
                break i + 1;
            }
            if is_blank(c) {
                i += 1;
                continue;
            }
            let (v, len) = numtext::leading_digits(&rest[i..]);
            i += len;
            // Not a plain index (a '/', a sign, a '#', too long, out of
            // range, too many corners): the general path says what it is.
            let plain = len <= 9 && len > 0 && rest.get(i).is_none_or(|&c| is_blank(c));
            if !plain || v == 0 || v > count || n == refs.len() {
                return Ok(None);
            }
            refs[n] = (v - 1) as u32;
            n += 1;
        };
        if n < 3 {
            return Ok(None);
        }
        for &v in &refs[..n] {
            self.position_corner(v);
        }
        self.chunk.arities.push(n as u32);
        self.chunk.lines.push((lno, 1));
        if self.chunk.arities.len() >= CHUNK_FACES {
            self.flush()?;
        }
        Ok(Some(1 + end))
    }

    /// The commonest vertex line ([`text_vertex_line`]) at the start of the
    /// input's buffer; the bytes read, or `None` (nothing done).
    fn text_vertex(&mut self, buf: &[u8]) -> Option<usize> {
        text_vertex_line(buf, &mut self.positions, &mut self.position_text)
    }

    /// A run of vertex lines at the start of `buf` (the input's buffer,
    /// several megabytes), its two halves in two threads: the vertices of
    /// an OBJ come before its faces, and while obj2mog reads them the next
    /// stage of a pipe has nothing to do. Reads the lines the line-by-line
    /// path's fast readers take, up to the first other one (which that path
    /// then reads and judges); returns the bytes and lines read, none when
    /// the first half stopped early (the second half's work is dropped,
    /// and no other block is tried within this buffer).
    fn vertex_block(&mut self, buf: &[u8]) -> (usize, u32) {
        // At most a buffer's worth (an input held in memory is one slice).
        let buf = &buf[..buf.len().min(READ_BYTES)];
        let whole = memchr::memrchr(b'\n', buf).map_or(0, |i| i + 1);
        // Halves at a line's end.
        let mid = match memchr::memchr(b'\n', &buf[whole / 2..whole]) {
            Some(i) => whole / 2 + i + 1,
            None => return (0, 0),
        };
        let (first, second) = buf[..whole].split_at(mid);
        let (mut pos, mut text) = (Vec::new(), VertexText::new());
        let before = self.positions.len();
        let ((used_a, lines_a), (used_b, lines_b)) = std::thread::scope(|sc| {
            let other = sc.spawn(|| vertex_lines(second, &mut pos, &mut text));
            let a = vertex_lines(first, &mut self.positions, &mut self.position_text);
            (a, other.join().unwrap_or((0, 0)))
        });
        if used_a < first.len() {
            // Keep the first half's vertices only: read again line by line.
            self.positions.truncate(before);
            self.position_text.truncate(before);
            return (0, 0);
        }
        self.positions.extend_from_slice(&pos);
        self.position_text.append(&text);
        (used_a + used_b, lines_a + lines_b)
    }

    /// [`plain_vertex_line`] into the vertex list.
    fn plain_vertex(&mut self, line: &[u8]) -> bool {
        plain_vertex_line(line, &mut self.positions, &mut self.position_text)
    }

    /// A corner with a position only: its local index, found by the stamp
    /// of the chunk that last used the vertex rather than by hashing.
    fn position_corner(&mut self, v: u32) {
        let ch = &mut self.chunk;
        let vi = v as usize;
        if self.stamp.len() <= vi {
            self.stamp.resize(self.positions.len(), 0);
            self.local.resize(self.positions.len(), 0);
        }
        let local = if self.stamp[vi] == ch.generation {
            self.local[vi]
        } else {
            let l = ch.corners.len() as u32;
            ch.corners.push((v, 0, 0));
            self.stamp[vi] = ch.generation;
            self.local[vi] = l;
            l
        };
        ch.indices.push(local);
    }

    /// Adds a face's corners to the chunk.
    fn corners(&mut self, line: &[u8], toks: &[(usize, usize)], lno: u32) -> Result<(), Error> {
        for &t in &toks[1..] {
            let (v, vt, vn) = self.reference(line, t, lno)?;
            if vt.is_none() && vn.is_none() {
                self.position_corner(v);
                continue;
            }
            let ch = &mut self.chunk;
            let local = {
                let key = (v, vt.map_or(0, |x| x + 1), vn.map_or(0, |x| x + 1));
                let next = ch.corners.len() as u32;
                let l = *ch.map.entry(key).or_insert(next);
                if l == next {
                    ch.corners.push(key);
                }
                l
            };
            ch.indices.push(local);
        }
        Ok(())
    }

    fn load_library(&mut self, name: &str, lno: u32) -> Result<(), Error> {
        let p = self.opts.base_dir.join(name);
        let shown = p.display().to_string();
        let f = match std::fs::File::open(&p) {
            Ok(f) => f,
            Err(e) => {
                self.warnings.push(Warning {
                    kind: "missing-mtl",
                    message: format!(
                        "{}:{lno}:1: cannot open material library '{name}' ({shown}): {e}; its materials keep their names without colours",
                        self.file
                    ),
                });
                return Ok(());
            }
        };
        match tobj::load_mtl_buf(&mut std::io::BufReader::new(f)) {
            Ok((mats, _)) => {
                for m in mats {
                    self.library.insert(m.name.clone(), m);
                }
                self.libraries_loaded += 1;
                Ok(())
            }
            Err(e) => Err(Error::File {
                file: shown,
                message: format!("cannot read material library: {e}"),
            }),
        }
    }

    /// Writes the chunk: object and material if they changed, the vertex
    /// table of its corners, its faces.
    fn flush(&mut self) -> Result<(), Error> {
        if self.chunk.arities.is_empty() {
            self.chunk.indices.clear();
            return Ok(());
        }
        let code = match self.material.clone() {
            // Faces before any `usemtl`: the map's `*` catches them as it
            // catches every name the map does not list.
            None => self.opts.map.fallback().unwrap_or(NO_MATERIAL).to_string(),
            Some(name) => {
                let code = self.resolver.code(&name).to_string();
                if self.described.insert(code.clone()) {
                    if name != code && mog::check_token_name("source", &name).is_err() {
                        // A name MOG cannot hold as one token: say so in a comment.
                        let c = format!(" material '{name}' of {} is written as {code}", self.file);
                        self.emit(self.material_loc.clone(), Record::Comment(c))?;
                    }
                    let def = self
                        .library
                        .get(&name)
                        .cloned()
                        .unwrap_or_else(|| tobj::Material {
                            name: name.clone(),
                            ..Default::default()
                        });
                    if let Some(mi) = matinfo(&code, &def) {
                        self.emit(self.material_loc.clone(), Record::MatInfo(mi))?;
                    }
                }
                code
            }
        };
        if self.written_object.as_deref() != Some(self.object.as_str()) {
            self.written_object = Some(self.object.clone());
            self.emit(self.object_loc.clone(), Record::Object(self.object.clone()))?;
        }
        if self.written_material.as_deref() != Some(code.as_str()) {
            self.written_material = Some(code.clone());
            self.emit(self.material_loc.clone(), Record::Material(code))?;
        }
        let ch = std::mem::take(&mut self.chunk);
        let all_n = ch.corners.iter().all(|c| c.2 > 0);
        let any_n = ch.corners.iter().any(|c| c.2 > 0);
        let all_t = ch.corners.iter().all(|c| c.1 > 0);
        let any_t = ch.corners.iter().any(|c| c.1 > 0);
        self.partial_normals += usize::from(any_n && !all_n);
        self.partial_uvs += usize::from(any_t && !all_t);
        let dv = |p: [f64; 3]| glam::DVec3::new(p[0], p[1], p[2]);
        let vt = Vertices {
            positions: ch
                .corners
                .iter()
                .map(|c| dv(self.positions[c.0 as usize]))
                .collect(),
            normals: all_n.then(|| {
                ch.corners
                    .iter()
                    .map(|c| dv(self.normals[c.2 as usize - 1]))
                    .collect()
            }),
            uvs: all_t.then(|| {
                ch.corners
                    .iter()
                    .map(|c| self.uvs[c.1 as usize - 1])
                    .collect()
            }),
        };
        let (l0, c0) = ch.lines[0];
        let table = Located {
            loc: Loc::new(self.file.clone(), l0, c0),
            record: Record::Vertices(vt),
        };
        if all_n || all_t {
            self.sink.record(table).map_err(Error::Sink)?;
        } else {
            self.chunk_text.clear();
            for c in &ch.corners {
                self.chunk_text.push_from(&self.position_text, c.0 as usize);
            }
            self.sink
                .vertices_text(&table, &self.chunk_text)
                .map_err(Error::Sink)?;
        }
        self.sink
            .faces(&self.file, &ch.indices, &ch.arities, &ch.lines)
            .map_err(Error::Sink)?;
        // Reuse the buffers: the next chunk allocates nothing new.
        let mut next = ch;
        next.corners.clear();
        next.indices.clear();
        next.arities.clear();
        next.lines.clear();
        next.map.clear();
        next.generation = next.generation.wrapping_add(1).max(1);
        if next.generation == 1 {
            // Wrapped after 4 billion chunks: old stamps could alias.
            self.stamp.iter_mut().for_each(|s| *s = 0);
        }
        self.chunk = next;
        Ok(())
    }

    fn finish(mut self) -> Report {
        let file = self.file.clone();
        let mut w = std::mem::take(&mut self.warnings);
        if self.degenerate > 0 {
            w.push(Warning {
                kind: "degenerate-face",
                message: format!(
                    "{file}: skipped {} face(s) with fewer than 3 vertices",
                    self.degenerate
                ),
            });
        }
        if !self.skipped.is_empty() {
            let what: Vec<String> = self
                .skipped
                .iter()
                .map(|(k, n)| format!("{n} {k} element{}", if *n == 1 { "" } else { "s" }))
                .collect();
            w.push(Warning {
                kind: "no-surface",
                message: format!(
                    "{file}: skipped {} (l and p have no surface)",
                    what.join(" and ")
                ),
            });
        }
        if self.weights > 0 {
            w.push(Warning {
                kind: "vertex-weight",
                message: format!(
                    "{file}: ignored the weight w != 1 of {} vertices (w weighs rational curves and surfaces; polygon vertices are x y z)",
                    self.weights
                ),
            });
        }
        for (k, n) in &self.unsupported {
            w.push(Warning {
                kind: "unsupported",
                message: format!(
                    "{file}: ignored {n} statement{} {k}",
                    if *n == 1 { "" } else { "s" }
                ),
            });
        }
        if self.libraries_loaded > 0 {
            for n in &self.used {
                if !self.library.contains_key(n) {
                    w.push(Warning {
                        kind: "undefined-material",
                        message: format!("{file}: material '{n}' is used but defined in no mtllib; its name is passed on without colours"),
                    });
                }
            }
        }
        for (n, what) in [
            (self.partial_normals, "normals"),
            (self.partial_uvs, "texture coordinates"),
        ] {
            if n > 0 {
                w.push(Warning {
                    kind: "partial-attributes",
                    message: format!("{file}: {n} group(s) give {what} for some face corners but not all; those {what} are dropped"),
                });
            }
        }
        Report {
            warnings: w,
            materials: self.resolver,
        }
    }
}

/// Keeps messages readable when the offending token is huge.
fn short(t: &str) -> String {
    if t.chars().count() <= 40 {
        t.to_string()
    } else {
        let s: String = t.chars().take(37).collect();
        format!("{s}...")
    }
}

/// Where relative `mtllib` names of a file at `path` are found.
pub fn base_dir_of(path: &Path) -> std::path::PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mtllib_names_as_blender_and_tinyobjloader_read_them() {
        assert_eq!(mtllib_names("a.mtl b.mtl"), ["a.mtl", "b.mtl"]);
        assert_eq!(
            mtllib_names("my lib.mtl other.MTL"),
            ["my lib.mtl", "other.MTL"]
        );
        assert_eq!(mtllib_names("my\\ lib x"), ["my lib", "x"]);
        assert_eq!(mtllib_names("  one.mtl  "), ["one.mtl"]);
        assert_eq!(mtllib_names("a.mtlx.mtl"), ["a.mtlx.mtl"]);
        assert!(mtllib_names("   ").is_empty());
    }

    #[test]
    fn integers() {
        assert_eq!(int(b"12"), Some(12));
        assert_eq!(int(b"-3"), Some(-3));
        assert_eq!(int(b"+3"), Some(3));
        assert_eq!(int(b"1x"), None);
        assert_eq!(int(b"-"), None);
        assert_eq!(int(b"9999999999999999999999"), None);
    }
}
