//! The streaming MOG reader: an iterator of records, each with its
//! `file:line:col`.
//!
//! It holds one line of look-ahead (a polygon's `hole` sub-records follow it)
//! and the record being built, so memory does not grow with the stream. Lines
//! are split into tokens at spaces and tabs; numbers are converted by
//! `f64::from_str`, which accepts exactly the format's decimal grammar (and
//! the words inf and nan, refused as non-finite) and rounds correctly, so
//! write-then-read is the identity, after an exact fast path for short
//! decimals ([`parse_number`]); nom's float grammar tells an overflow from a
//! word in messages. Every record passes [`Record::validate`] and
//! the cross-record grammar before it is yielded. After the first error the
//! iterator ends: a stream is either read whole or reported at one place.

use crate::error::{NumberFault, ReadError, VertexOf};
use crate::grammar::Grammar;
use crate::record::*;
use crate::text::VertexText;
use glam::DVec3;
use nom::number::complete::recognize_float;
use std::io::BufRead;
use std::sync::Arc;

/// Reads MOG records from any buffered input.
///
/// ```
/// let text = "mog 1\n# made by hand\nmaterial 00001\nsphere 0 0 1 0.5\n";
/// let recs: Vec<_> = mog::read::Reader::new(text.as_bytes(), "hand.mog")
///     .collect::<Result<_, _>>()
///     .unwrap();
/// assert_eq!(recs.len(), 3);
/// assert_eq!(recs[2].loc.to_string(), "hand.mog:4:1");
/// ```
pub struct Reader<R> {
    input: R,
    file: Arc<str>,
    /// The current line, valid when `have_line`.
    line: String,
    line_no: u32,
    have_line: bool,
    /// Token byte ranges of `line`.
    toks: Vec<(usize, usize)>,
    state: State,
    grammar: Grammar,
    /// Keep the text of `vertices` tables (see [`Reader::keep_vertex_text`]).
    keep_text: bool,
    vtext: VertexText,
    last_text: Option<VertexText>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Start,
    Body,
    Done,
}

type Res<T> = Result<T, ReadError>;

/// Every record keyword, the most frequent first (see [`Reader::record`]).
const KEYWORDS: &[&str] = &[
    "face", "vertices", "polygon", "material", "object", "sphere", "cylinder", "reducer", "torus",
    "disc", "matinfo", "define", "enddef", "instance", "units", "up", "north", "origin", "hole",
    "mog",
];

impl<R: BufRead> Reader<R> {
    /// A reader of `input`; `file_name` is used in locations.
    pub fn new(input: R, file_name: &str) -> Reader<R> {
        Reader {
            input,
            file: Arc::from(file_name),
            line: String::new(),
            line_no: 0,
            have_line: false,
            toks: Vec::new(),
            state: State::Start,
            grammar: Grammar::default(),
            keep_text: false,
            vtext: VertexText::new(),
            last_text: None,
        }
    }

    /// Keeps the text of each `vertices` table's positions as read (see
    /// [`crate::text`]), for a writer that copies it; off by default, when
    /// it costs nothing.
    pub fn keep_vertex_text(&mut self, on: bool) {
        self.keep_text = on;
    }

    /// The text of the last `vertices` record read, when kept; `None`
    /// once taken (take it after each `vertices` record).
    pub fn take_vertex_text(&mut self) -> Option<VertexText> {
        self.last_text.take()
    }

    /// The name used in locations.
    pub fn file_name(&self) -> &str {
        &self.file
    }

    fn loc(&self, line: u32, col: u32) -> Loc {
        Loc {
            file: self.file.clone(),
            line,
            col,
        }
    }

    /// The location of token `tok` of the current line (past the last: the
    /// end of the line).
    fn at(&self, tok: usize) -> Loc {
        let col = match self.toks.get(tok) {
            Some(&(s, _)) => self.col_of(s),
            None => self.col_of(self.line.trim_end_matches([' ', '\t']).len()),
        };
        self.loc(self.line_no, col)
    }

    /// Token `i`, shortened for a message.
    fn found(&self, i: usize) -> String {
        shorten(self.tok(i))
    }

    fn col_of(&self, byte: usize) -> u32 {
        let b = byte.min(self.line.len());
        let prefix = self.line.get(..b).unwrap_or(&self.line);
        (prefix.chars().count() + 1) as u32
    }

    fn tok(&self, i: usize) -> &str {
        let (s, e) = self.toks[i];
        &self.line[s..e]
    }

    /// Makes the next non-blank line current; false at the end of input.
    fn fill(&mut self) -> Res<bool> {
        if self.have_line {
            return Ok(true);
        }
        loop {
            // The line's buffer moves between `bytes` and `line` without
            // copying: read as bytes (so bad UTF-8 gets a column), then
            // validated in place.
            let mut bytes = std::mem::take(&mut self.line).into_bytes();
            bytes.clear();
            let n = self
                .input
                .read_until(b'\n', &mut bytes)
                .map_err(|e| ReadError::Io {
                    loc: self.loc(self.line_no + 1, 1),
                    reason: e.to_string(),
                })?;
            if n == 0 {
                return Ok(false);
            }
            self.line_no = self.line_no.saturating_add(1);
            if bytes.last() == Some(&b'\n') {
                bytes.pop();
                if bytes.last() == Some(&b'\r') {
                    bytes.pop();
                }
            }
            match String::from_utf8(bytes) {
                Ok(s) => self.line = s,
                Err(e) => {
                    let valid = e.utf8_error().valid_up_to();
                    let col = String::from_utf8_lossy(&e.as_bytes()[..valid])
                        .chars()
                        .count()
                        + 1;
                    return Err(ReadError::NotUtf8 {
                        loc: self.loc(self.line_no, col as u32),
                    });
                }
            }
            split_tokens(&self.line, &mut self.toks);
            if !self.toks.is_empty() {
                self.have_line = true;
                return Ok(true);
            }
        }
    }

    /// The line after the last one read (the end of the input).
    fn eof_loc(&self) -> Loc {
        self.loc(self.line_no + 1, 1)
    }

    fn num(&self, i: usize) -> Res<f64> {
        parse_number(self.tok(i)).map_err(|fault| ReadError::Number {
            loc: self.at(i),
            fault,
        })
    }

    fn count_arg(&self, i: usize, what: &str) -> Res<usize> {
        let t = self.tok(i);
        if !t.bytes().all(|b| b.is_ascii_digit()) {
            return Err(ReadError::NotACount {
                loc: self.at(i),
                what: what.to_string(),
                found: shorten(t),
            });
        }
        t.parse::<u32>()
            .map(|n| n as usize)
            .map_err(|_| ReadError::CountTooLarge {
                loc: self.at(i),
                found: shorten(t),
            })
    }

    /// The numbers of tokens `from..` of the current line, exactly `n`.
    fn numbers(&self, kw: &str, from: usize, n: usize, what: &str) -> Res<Vec<f64>> {
        self.numbers_in(kw, from, self.toks.len(), n, what)
    }

    /// The numbers of tokens `from..end`, which must be exactly `n`.
    fn numbers_in(&self, kw: &str, from: usize, end: usize, n: usize, what: &str) -> Res<Vec<f64>> {
        let have = end - from;
        if have > n {
            return Err(ReadError::Unexpected {
                loc: self.at(from + n),
                found: self.found(from + n),
                after: kw.to_string(),
                expected: format!("{n} numbers ({what})"),
            });
        }
        let mut v = Vec::with_capacity(n);
        for i in from..end {
            v.push(self.num(i)?);
        }
        if have < n {
            return Err(ReadError::TooFewNumbers {
                loc: self.at(end),
                after: kw.to_string(),
                expected: n,
                what: what.to_string(),
                found: have,
            });
        }
        Ok(v)
    }

    fn no_more(&self, kw: &str, from: usize) -> Res<()> {
        if self.toks.len() > from {
            return Err(ReadError::Unexpected {
                loc: self.at(from),
                found: self.found(from),
                after: kw.to_string(),
                expected: "the end of the line".into(),
            });
        }
        Ok(())
    }

    /// `n` numbers then an optional trailing `capped`.
    fn numbers_capped(&self, kw: &str, n: usize, what: &str) -> Res<(Vec<f64>, bool)> {
        let last = self.toks.len() - 1;
        if last >= 1 && self.tok(last) == "capped" {
            return Ok((self.numbers_in(kw, 1, last, n, what)?, true));
        }
        Ok((self.numbers(kw, 1, n, &format!("{what} [capped]"))?, false))
    }

    /// Reads `n` vertex lines of `nums` numbers each, for `what` started at `start`.
    fn vertex_lines(
        &mut self,
        n: usize,
        nums: usize,
        what: &'static str,
        start: &Loc,
        text: bool,
        mut each: impl FnMut(&[f64]),
    ) -> Res<()> {
        let mut buf = [0.0f64; 8];
        let vertex = |k: usize| VertexOf {
            record: what,
            line: start.line,
            col: start.col,
            vertex: k + 1,
            of: n,
        };
        for k in 0..n {
            if self.fast_vertex(nums, &mut buf, text) {
                each(&buf[..nums]);
                continue;
            }
            if !self.fill()? {
                return Err(ReadError::EndInside {
                    loc: self.eof_loc(),
                    vertex: vertex(k),
                });
            }
            let have = self.toks.len();
            for (i, slot) in buf.iter_mut().enumerate().take(have.min(nums)) {
                match parse_number(self.tok(i)) {
                    Ok(x) => *slot = x,
                    Err(_) if i == 0 => {
                        return Err(ReadError::NotAVertex {
                            loc: self.at(0),
                            vertex: vertex(k),
                            numbers: nums,
                            found: self.found(0),
                        })
                    }
                    Err(fault) => {
                        return Err(ReadError::Number {
                            loc: self.at(i),
                            fault,
                        })
                    }
                }
            }
            if have != nums {
                return Err(ReadError::VertexNumbers {
                    loc: self.at(have.min(nums)),
                    vertex: vertex(k),
                    expected: nums,
                    found: have,
                });
            }
            if text {
                let line = self.line.as_bytes();
                let t = |i: usize| &line[self.toks[i].0..self.toks[i].1];
                self.vtext.push_tokens([t(0), t(1), t(2)]);
            }
            each(&buf[..nums]);
            self.have_line = false;
        }
        Ok(())
    }

    fn read_loop(&mut self, n: usize, what: &'static str, start: &Loc) -> Res<Vec<DVec3>> {
        let mut pts = Vec::with_capacity(n.min(1 << 12));
        self.vertex_lines(n, 3, what, start, false, |v| {
            pts.push(DVec3::new(v[0], v[1], v[2]))
        })?;
        Ok(pts)
    }

    /// Parses the record starting on the current line.
    fn record(&mut self) -> Res<Located> {
        let (s0, _) = self.toks[0];
        let loc = self.loc(self.line_no, self.col_of(s0));
        if self.line[s0..].starts_with('#') {
            let text = self.line[s0 + 1..].to_string();
            self.have_line = false;
            return Ok(Located {
                loc,
                record: Record::Comment(text),
            });
        }
        // The keyword is matched against the static names so that the common
        // records need no copy of it (the line buffer is reused below).
        let unknown;
        let kw: &str = match KEYWORDS.iter().find(|k| **k == self.tok(0)) {
            Some(k) => k,
            None => {
                unknown = self.tok(0).to_string();
                &unknown
            }
        };
        if kw != "object" {
            if let Some(i) = (1..self.toks.len()).find(|&i| self.tok(i).starts_with('#')) {
                return Err(ReadError::CommentAfter {
                    loc: self.at(i),
                    after: kw.to_string(),
                });
            }
        }
        let rec = match kw {
            "units" => {
                self.need_args(kw, 1, "a unit: m, mm, cm, ft or in")?;
                let t = self.tok(1);
                let u = Units::from_token(t).ok_or_else(|| ReadError::UnknownWord {
                    loc: self.at(1),
                    what: "unit",
                    found: shorten(t),
                    expected: "m, mm, cm, ft or in",
                })?;
                Record::Units(u)
            }
            "up" => {
                self.need_args(kw, 1, "an axis: z or y")?;
                let t = self.tok(1);
                let a = UpAxis::from_token(t).ok_or_else(|| ReadError::UnknownWord {
                    loc: self.at(1),
                    what: "up axis",
                    found: shorten(t),
                    expected: "z or y",
                })?;
                Record::Up(a)
            }
            "north" => Record::North(self.numbers(kw, 1, 1, "degrees")?[0]),
            "origin" => {
                let v = self.numbers(kw, 1, 3, "x y z")?;
                Record::Origin(DVec3::new(v[0], v[1], v[2]))
            }
            "material" => {
                self.need_args(kw, 1, "a material code")?;
                Record::Material(self.tok(1).to_string())
            }
            "object" => {
                let (_, e) = self.toks[0];
                Record::Object(self.line[e..].trim_matches([' ', '\t']).to_string())
            }
            "matinfo" => self.matinfo()?,
            "polygon" => {
                self.need_args(kw, 1, "a vertex count")?;
                let n = self.count_arg(1, "vertices")?;
                if n < 3 {
                    return Err(ReadError::TooFewVertices {
                        loc: self.at(1),
                        record: "polygon",
                        found: n,
                    });
                }
                self.have_line = false;
                let outer = self.read_loop(n, "polygon", &loc)?;
                let mut holes = Vec::new();
                while self.fill()? && self.tok(0) == "hole" {
                    let hloc = self.loc(self.line_no, self.col_of(self.toks[0].0));
                    self.need_args("hole", 1, "a vertex count")?;
                    let m = self.count_arg(1, "vertices")?;
                    if m < 3 {
                        return Err(ReadError::TooFewVertices {
                            loc: self.at(1),
                            record: "hole",
                            found: m,
                        });
                    }
                    self.have_line = false;
                    holes.push(self.read_loop(m, "hole", &hloc)?);
                }
                return self.finish_record(loc, Record::Polygon(Polygon { outer, holes }));
            }
            "hole" => return Err(ReadError::HoleOutside { loc: self.at(0) }),
            "sphere" => {
                let v = self.numbers(kw, 1, 4, "cx cy cz r")?;
                Record::Sphere(Sphere {
                    centre: DVec3::new(v[0], v[1], v[2]),
                    radius: v[3],
                })
            }
            "cylinder" => {
                let (v, capped) = self.numbers_capped(kw, 7, "x0 y0 z0 x1 y1 z1 r")?;
                Record::Cylinder(Cylinder {
                    p0: DVec3::new(v[0], v[1], v[2]),
                    p1: DVec3::new(v[3], v[4], v[5]),
                    radius: v[6],
                    capped,
                })
            }
            "reducer" => {
                let (v, capped) = self.numbers_capped(kw, 8, "x0 y0 z0 r0 x1 y1 z1 r1")?;
                Record::Reducer(Reducer {
                    p0: DVec3::new(v[0], v[1], v[2]),
                    r0: v[3],
                    p1: DVec3::new(v[4], v[5], v[6]),
                    r1: v[7],
                    capped,
                })
            }
            "torus" => {
                let (v, capped) =
                    self.numbers_capped(kw, 12, "cx cy cz ax ay az sx sy sz R r sweep")?;
                Record::Torus(Torus {
                    centre: DVec3::new(v[0], v[1], v[2]),
                    axis: DVec3::new(v[3], v[4], v[5]),
                    start: DVec3::new(v[6], v[7], v[8]),
                    bend_radius: v[9],
                    pipe_radius: v[10],
                    sweep_deg: v[11],
                    capped,
                })
            }
            "disc" => {
                let n = if self.toks.len() == 9 { 8 } else { 7 };
                let v = self.numbers(
                    kw,
                    1,
                    n,
                    if n == 8 {
                        "cx cy cz nx ny nz r rinner"
                    } else {
                        "cx cy cz nx ny nz r [rinner]"
                    },
                )?;
                Record::Disc(Disc {
                    centre: DVec3::new(v[0], v[1], v[2]),
                    normal: DVec3::new(v[3], v[4], v[5]),
                    radius: v[6],
                    inner_radius: if n == 8 { v[7] } else { 0.0 },
                })
            }
            "vertices" => {
                self.need_args_min(kw, 1, "a vertex count")?;
                let n = self.count_arg(1, "vertices")?;
                let (mut normals, mut uv) = (false, false);
                for i in 2..self.toks.len() {
                    match self.tok(i) {
                        "normals" if !normals && !uv => normals = true,
                        "uv" if !uv => uv = true,
                        t => {
                            return Err(ReadError::Unexpected {
                                loc: self.at(i),
                                found: shorten(t),
                                after: format!("vertices {n}"),
                                expected: "'normals' then 'uv', each at most once".into(),
                            })
                        }
                    }
                }
                self.have_line = false;
                let nums = 3 + if normals { 3 } else { 0 } + if uv { 2 } else { 0 };
                let cap = n.min(1 << 12);
                let mut v = Vertices {
                    positions: Vec::with_capacity(cap),
                    normals: normals.then(|| Vec::with_capacity(cap)),
                    uvs: uv.then(|| Vec::with_capacity(cap)),
                };
                let text = self.keep_text;
                self.vtext.clear();
                self.vertex_lines(n, nums, "vertices", &loc, text, |x| {
                    v.positions.push(DVec3::new(x[0], x[1], x[2]));
                    let mut k = 3;
                    if let Some(ns) = &mut v.normals {
                        ns.push(DVec3::new(x[3], x[4], x[5]));
                        k = 6;
                    }
                    if let Some(uvs) = &mut v.uvs {
                        uvs.push([x[k], x[k + 1]]);
                    }
                })?;
                if text {
                    self.last_text = Some(std::mem::take(&mut self.vtext));
                }
                return self.finish_record(loc, Record::Vertices(v));
            }
            "face" => {
                let mut indices = Vec::with_capacity(self.toks.len() - 1);
                self.face_indices(&mut indices)?;
                Record::Face(Face { indices })
            }
            "define" => {
                self.need_args(kw, 1, "a definition name")?;
                Record::Define(self.tok(1).to_string())
            }
            "enddef" => {
                self.no_more(kw, 1)?;
                Record::EndDef
            }
            "instance" => {
                if self.toks.len() < 2 {
                    return Err(ReadError::Missing {
                        loc: self.at(1),
                        expected: "a definition name and 12 numbers".into(),
                        after: "instance".into(),
                    });
                }
                let name = self.tok(1).to_string();
                let v = self.numbers(kw, 2, 12, "NAME and the 3x4 matrix rows")?;
                let mut matrix = [0.0; 12];
                matrix.copy_from_slice(&v);
                Record::Instance(Instance { name, matrix })
            }
            "mog" => return Err(ReadError::SecondVersion { loc: self.at(0) }),
            other => {
                return Err(ReadError::UnknownRecord {
                    loc: self.at(0),
                    found: shorten(other),
                })
            }
        };
        self.have_line = false;
        self.finish_record(loc, rec)
    }

    /// The indices of the current `face` line, appended to `out`.
    fn face_indices(&self, out: &mut Vec<u32>) -> Res<()> {
        for i in 1..self.toks.len() {
            // Bytes, not `&str`: no char-boundary checks on the hot path.
            let (s, e) = self.toks[i];
            let t = &self.line.as_bytes()[s..e];
            // Up to 9 digits cannot overflow a u32: no general parser.
            if !t.is_empty() && t.len() <= 9 && t.iter().all(u8::is_ascii_digit) {
                out.push(t.iter().fold(0u32, |v, &d| v * 10 + u32::from(d - b'0')));
                continue;
            }
            let t = self.tok(i);
            if !t.bytes().all(|b| b.is_ascii_digit()) {
                return Err(ReadError::NotAnIndex {
                    loc: self.at(i),
                    found: shorten(t),
                });
            }
            let ix = t.parse::<u32>().map_err(|_| ReadError::IndexTooLarge {
                loc: self.at(i),
                found: shorten(t),
            })?;
            out.push(ix);
        }
        if out.len() < 3 {
            return Err(ReadError::TooFewIndices {
                loc: self.at(self.toks.len()),
                found: out.len(),
            });
        }
        Ok(())
    }

    /// A `face` line read into `slot`, whose record is a face already: its
    /// index list and file name are reused. The same checks, in the same
    /// order, as [`Reader::record`] and [`Reader::finish_record`].
    fn face_into(&mut self, slot: &mut Located) -> Res<()> {
        if !matches!(slot.record, Record::Face(_)) {
            return self.record().map(|l| *slot = l);
        }
        let (s0, _) = self.toks[0];
        let col = self.col_of(s0);
        if !Arc::ptr_eq(&slot.loc.file, &self.file) {
            slot.loc.file = self.file.clone();
        }
        slot.loc.line = self.line_no;
        slot.loc.col = col;
        if let Some(i) =
            (1..self.toks.len()).find(|&i| self.line.as_bytes()[self.toks[i].0] == b'#')
        {
            return Err(ReadError::CommentAfter {
                loc: self.at(i),
                after: "face".into(),
            });
        }
        let Record::Face(face) = &mut slot.record else {
            return self.record().map(|l| *slot = l);
        };
        face.indices.clear();
        self.face_indices(&mut face.indices)?;
        self.have_line = false;
        let loc = &slot.loc;
        let record = &slot.record;
        record.validate().map_err(|reason| ReadError::Invalid {
            loc: loc.clone(),
            reason,
        })?;
        self.grammar
            .accept(record)
            .map_err(|reason| ReadError::Order {
                loc: loc.clone(),
                reason,
            })
    }

    /// The next record into `slot`, `None` at the end: the records and
    /// errors of [`Iterator::next`], but a face read into a slot that holds
    /// a face reuses its allocations (a mesh is mostly faces, and a fresh
    /// index list and file-name reference per face is most of their cost).
    pub fn next_into(&mut self, slot: &mut Located) -> Option<Res<()>> {
        if self.state == State::Done {
            return None;
        }
        let fast = if self.state == State::Body {
            self.fast_face(slot)
        } else {
            None
        };
        let r = match fast {
            Some(r) => Some(r),
            None => self.next_general(slot),
        };
        if matches!(r, Some(Err(_))) {
            self.state = State::Done;
        }
        r
    }

    /// A face line of the common form (`face` and three or more indices of
    /// at most 9 digits, blanks between, `\n` at the end) read straight from
    /// the input's buffer into `slot`, without copying the line, checking it
    /// as UTF-8 or splitting it; `None`, with nothing consumed, for any other
    /// line, which the general path then reads and judges.
    fn fast_face(&mut self, slot: &mut Located) -> Option<Res<()>> {
        if self.have_line {
            return None;
        }
        let Record::Face(face) = &mut slot.record else {
            return None;
        };
        let buf = self.input.fill_buf().ok()?;
        face.indices.clear();
        let len = face_line(buf, usize::MAX, &mut face.indices)?;
        self.input.consume(len);
        self.line_no = self.line_no.saturating_add(1);
        if !Arc::ptr_eq(&slot.loc.file, &self.file) {
            slot.loc.file = self.file.clone();
        }
        slot.loc.line = self.line_no;
        slot.loc.col = 1;
        // Three or more indices pass Record::validate; the grammar checks
        // them against the vertex table.
        Some(
            self.grammar
                .accept(&slot.record)
                .map_err(|reason| ReadError::Order {
                    loc: slot.loc.clone(),
                    reason,
                }),
        )
    }

    /// A run of face lines of the common form (as [`Reader::next_into`]
    /// reads one) whose indices are all in the current vertex table, at
    /// most `max`: their indices one after another into `indices`, the
    /// number of each face's into `arities` (both cleared first). Returns
    /// the first face's line and the number of faces; 0 when the next line
    /// is no such face, or an index is out of range, which
    /// [`Reader::next_into`] then reads and judges. For a converter of
    /// large meshes, which spares a record per face.
    pub fn next_faces(
        &mut self,
        indices: &mut Vec<u32>,
        arities: &mut Vec<u32>,
        max: usize,
    ) -> (u32, usize) {
        indices.clear();
        arities.clear();
        let first = self.line_no.saturating_add(1);
        let table = match self.grammar.vertex_count() {
            Some(n) if self.state == State::Body && !self.have_line => n,
            _ => return (first, 0),
        };
        let mut count = 0;
        // Buffer by buffer: the line that ends one run may be split between
        // two, and is read whole after the refill.
        while count < max {
            let Ok(buf) = self.input.fill_buf() else {
                break;
            };
            let mut used = 0;
            while count < max {
                let before = indices.len();
                match face_line(&buf[used..], table, indices) {
                    Some(len) => {
                        arities.push((indices.len() - before) as u32);
                        used += len;
                        count += 1;
                    }
                    None => break,
                }
            }
            if used == 0 {
                break;
            }
            self.input.consume(used);
        }
        self.line_no = self.line_no.saturating_add(count as u32);
        (first, count)
    }

    /// The `nums` numbers of a vertex line of the common form (short
    /// decimals [`fast_decimal`] reads, blanks between, `\n` at the end)
    /// straight from the input's buffer into `out`; false, with nothing
    /// consumed, for any other line.
    fn fast_vertex(&mut self, nums: usize, out: &mut [f64; 8], text: bool) -> bool {
        if self.have_line {
            return false;
        }
        let Ok(buf) = self.input.fill_buf() else {
            return false;
        };
        if nums == 3 && text {
            if let Some(len) = text_position(buf, out, &mut self.vtext) {
                self.input.consume(len);
                self.line_no = self.line_no.saturating_add(1);
                return true;
            }
        }
        let Some(nl) = memchr::memchr(b'\n', buf) else {
            return false;
        };
        let mut k = 0;
        // The positions' text, when kept and every one has it.
        let mut xyz: [&[u8]; 3] = [&[]; 3];
        let mut texts = text;
        for t in buf[..nl].split(|&c| c == b' ' || c == b'\t') {
            if t.is_empty() {
                continue;
            }
            if k == nums {
                return false;
            }
            // Text and value in one pass where the text is wanted.
            match (k < 3 && texts)
                .then(|| numtext::canonical_decimal(t))
                .flatten()
            {
                Some((c, x)) => {
                    out[k] = x;
                    xyz[k] = c;
                }
                None => {
                    texts &= k >= 3;
                    match fast_decimal(t) {
                        Some(x) => out[k] = x,
                        None => return false,
                    }
                }
            }
            k += 1;
        }
        if k != nums {
            return false;
        }
        if texts {
            self.vtext.push_canonical(xyz);
        } else if text {
            self.vtext.push_none();
        }
        self.input.consume(nl + 1);
        self.line_no = self.line_no.saturating_add(1);
        true
    }

    /// [`Reader::next_into`] by the general path.
    fn next_general(&mut self, slot: &mut Located) -> Option<Res<()>> {
        match self.begin() {
            Err(e) => Some(Err(e)),
            Ok(false) => self.end().map(Err),
            Ok(true) if self.tok(0) == "face" => Some(self.face_into(slot)),
            Ok(true) => Some(self.record().map(|l| *slot = l)),
        }
    }

    /// Checks the version line first, then makes the next line current.
    fn begin(&mut self) -> Res<bool> {
        if self.state == State::Start {
            self.check_version()?;
            self.state = State::Body;
        }
        self.fill()
    }

    /// The end of the input: the grammar's last check.
    fn end(&mut self) -> Option<ReadError> {
        self.state = State::Done;
        self.grammar.finish().err().map(|reason| ReadError::Order {
            loc: self.eof_loc(),
            reason,
        })
    }

    /// Exactly one argument token after the keyword.
    fn need_args(&self, kw: &str, n: usize, what: &str) -> Res<()> {
        if self.toks.len() < 1 + n {
            return Err(ReadError::Missing {
                loc: self.at(self.toks.len()),
                expected: what.to_string(),
                after: kw.to_string(),
            });
        }
        self.no_more(kw, 1 + n)
    }

    fn matinfo(&self) -> Res<Record> {
        self.need_args_min("matinfo", 1, "a material code")?;
        let mut mi = MatInfo {
            code: self.tok(1).to_string(),
            ..MatInfo::default()
        };
        let mut i = 2;
        while i < self.toks.len() {
            let key = self.tok(i);
            let n = match key {
                "colour" | "edgecolour" => 3,
                "metallic" | "roughness" | "specular" | "transmission" => 1,
                "source" => {
                    if i + 1 >= self.toks.len() {
                        return Err(ReadError::Missing {
                            loc: self.at(i + 1),
                            expected: "a name".into(),
                            after: "source".into(),
                        });
                    }
                    if mi.source.is_some() {
                        return Err(ReadError::RepeatedKey {
                            loc: self.at(i),
                            key: "source".into(),
                        });
                    }
                    mi.source = Some(self.tok(i + 1).to_string());
                    i += 2;
                    continue;
                }
                _ => return Err(ReadError::UnknownWord {
                    loc: self.at(i),
                    what: "matinfo key",
                    found: shorten(key),
                    expected:
                        "colour, edgecolour, metallic, roughness, specular, transmission or source",
                }),
            };
            let mut v = [0.0; 3];
            #[allow(clippy::needless_range_loop)] // k is also the count in the message
            for k in 0..n {
                if i + 1 + k >= self.toks.len() {
                    return Err(ReadError::KeyNumbers {
                        loc: self.at(i + 1 + k),
                        key: key.to_string(),
                        expected: n,
                        found: k,
                    });
                }
                v[k] = self.num(i + 1 + k)?;
            }
            let dup = match key {
                "colour" => mi.colour.replace(v).is_some(),
                "edgecolour" => mi.edge_colour.replace(v).is_some(),
                "metallic" => mi.metallic.replace(v[0]).is_some(),
                "roughness" => mi.roughness.replace(v[0]).is_some(),
                "specular" => mi.specular.replace(v[0]).is_some(),
                _ => mi.transmission.replace(v[0]).is_some(),
            };
            if dup {
                return Err(ReadError::RepeatedKey {
                    loc: self.at(i),
                    key: key.to_string(),
                });
            }
            i += 1 + n;
        }
        Ok(Record::MatInfo(mi))
    }

    fn need_args_min(&self, kw: &str, n: usize, what: &str) -> Res<()> {
        if self.toks.len() < 1 + n {
            return Err(ReadError::Missing {
                loc: self.at(self.toks.len()),
                expected: what.to_string(),
                after: kw.to_string(),
            });
        }
        Ok(())
    }

    fn finish_record(&mut self, loc: Loc, record: Record) -> Res<Located> {
        if let Err(reason) = record.validate() {
            return Err(ReadError::Invalid { loc, reason });
        }
        if let Err(reason) = self.grammar.accept(&record) {
            return Err(ReadError::Order { loc, reason });
        }
        Ok(Located { loc, record })
    }

    fn check_version(&mut self) -> Res<()> {
        let got = self.fill()?;
        if !got || self.line_no != 1 {
            let loc = self.loc(1, 1);
            return Err(if got || self.line_no > 0 {
                ReadError::BlankFirstLine { loc }
            } else {
                ReadError::Empty { loc }
            });
        }
        if self.tok(0) != "mog" {
            return Err(ReadError::NotMog {
                loc: self.at(0),
                found: self.found(0),
            });
        }
        if self.toks.len() < 2 {
            return Err(ReadError::NoVersion { loc: self.at(1) });
        }
        if self.tok(1) != "1" {
            return Err(ReadError::Version {
                loc: self.at(1),
                found: self.found(1),
            });
        }
        self.no_more("mog 1", 2)?;
        self.have_line = false;
        Ok(())
    }

    fn step(&mut self) -> Option<Res<Located>> {
        match self.begin() {
            Err(e) => Some(Err(e)),
            Ok(false) => self.end().map(Err),
            Ok(true) => Some(self.record()),
        }
    }
}

impl<R: BufRead> Iterator for Reader<R> {
    type Item = Result<Located, ReadError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.state == State::Done {
            return None;
        }
        let r = self.step();
        if matches!(r, Some(Err(_))) {
            self.state = State::Done;
        }
        r
    }
}

/// Splits a line into the byte ranges of its blank-separated tokens (blanks
/// are spaces and tabs only). A plain loop over the line's bytes: both
/// separators are ASCII, so no UTF-8 decoding is needed on this path, which
/// every line of every stream takes.
fn split_tokens(line: &str, out: &mut Vec<(usize, usize)>) {
    out.clear();
    let b = line.as_bytes();
    let blank = |c: u8| c == b' ' || c == b'\t';
    let mut i = 0;
    while i < b.len() {
        if blank(b[i]) {
            i += 1;
            continue;
        }
        let s = i;
        while i < b.len() && !blank(b[i]) {
            i += 1;
        }
        out.push((s, i));
    }
}

/// Parses one number token as the format defines numbers: decimal floating
/// point, finite. The fault names the token and why it is refused.
pub fn parse_number(t: &str) -> Result<f64, NumberFault> {
    if let Some(x) = fast_decimal(t.as_bytes()) {
        return Ok(x);
    }
    // `f64::from_str` accepts exactly the format's decimal grammar plus the
    // words inf, infinity and nan (which give non-finite values), and it is
    // correctly rounded, so it decides everything the fast path leaves.
    // nom's float grammar only classifies the failures.
    match t.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) if matches!(recognize_float::<_, ()>(t), Ok(("", _))) => {
            Err(NumberFault::Overflow { found: shorten(t) })
        }
        Ok(_) => Err(NumberFault::NotFinite { found: shorten(t) }),
        Err(_) => Err(NumberFault::NotANumber { found: shorten(t) }),
    }
}

/// A position line of three canonical decimals
/// ([`numtext::canonical_decimal_prefix`]) at the start of `buf`, blanks
/// between, `\n` at the end, read in one pass: the values into `out`, the
/// text into `text`. Returns the line's length with its newline; `None`,
/// with nothing changed, for any other line, which the general reading
/// takes.
#[inline]
fn text_position(buf: &[u8], out: &mut [f64; 8], text: &mut VertexText) -> Option<usize> {
    let mut xyz: [&[u8]; 3] = [&[]; 3];
    let mut i = 0;
    for k in 0..3 {
        while let Some(b' ' | b'\t') = buf.get(i) {
            i += 1;
        }
        let (t, x, n) = numtext::canonical_decimal_prefix(&buf[i..])?;
        i += n;
        if !matches!(buf.get(i), Some(b' ' | b'\t' | b'\n')) {
            return None;
        }
        (xyz[k], out[k]) = (t, x);
    }
    while let Some(b' ' | b'\t') = buf.get(i) {
        i += 1;
    }
    if buf.get(i) != Some(&b'\n') {
        return None;
    }
    text.push_canonical(xyz);
    Some(i + 1)
}

/// The common face line at the start of `buf`: `face` and three or more
/// indices below `table` of at most 9 digits, blanks between, `\n` at the
/// end. Pushes the indices and returns the line's length with its newline;
/// `None`, with `out` as it was, for any other line (including one that
/// does not end within `buf`), which the general path reads and judges.
#[inline]
fn face_line(buf: &[u8], table: usize, out: &mut Vec<u32>) -> Option<usize> {
    let rest = buf.strip_prefix(b"face")?;
    if !rest.first().is_some_and(|&c| c == b' ' || c == b'\t') {
        return None;
    }
    let start = out.len();
    // Blanks, then an index's digits, to the newline.
    let mut i = 1;
    loop {
        while let Some(b' ' | b'\t') = rest.get(i) {
            i += 1;
        }
        match rest.get(i) {
            Some(b'\n') => break,
            Some(b'0'..=b'9') => {}
            _ => {
                out.truncate(start);
                return None;
            }
        }
        let (v, n) = numtext::leading_digits(&rest[i..]);
        i += n;
        // An index of at most 9 digits ends at a blank or the newline.
        if n > 9 || !matches!(rest.get(i), Some(b' ' | b'\t' | b'\n')) || v as usize >= table {
            out.truncate(start);
            return None;
        }
        out.push(v as u32);
    }
    if out.len() - start < 3 {
        out.truncate(start);
        return None;
    }
    let nl = i;
    Some(4 + nl + 1)
}

/// The number of a token's bytes when it is one of the common decimals
/// (`-12.345678`, `0.5`, `2.5e-7`) that [`parse_number`] reads by its fast
/// path, with the same value; `None` for any other token (which may still
/// be a number: ask [`parse_number`]). For readers that hold bytes, not
/// text, and need no UTF-8 check for such a token.
pub fn parse_common_number(b: &[u8]) -> Option<f64> {
    fast_decimal(b)
}

/// Exact powers of ten: every one up to 1e22 is an f64 without rounding.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The common case of MOG numbers (`-12.345678`, `0.5`, `2.5e-7`), decoded
/// without the general algorithm: when the decimal significand `m` is at most
/// 2^53 and the decimal exponent `e` is within 22, both `m` and `10^|e|` are
/// exact f64s, so the one IEEE multiplication or division below is correctly
/// rounded, the same value `f64::from_str` gives (Clinger's fast path). Any
/// other text, including every malformed or unusual one (`1.`, `.5`, a
/// leading `+`, long significands, big exponents), returns `None` and goes
/// to `f64::from_str`, which stays the definition of what is accepted.
fn fast_decimal(b: &[u8]) -> Option<f64> {
    let (neg, mut i) = match b.first() {
        Some(b'-') => (true, 1),
        _ => (false, 0),
    };
    let mut m: u64 = 0;
    let mut digits = 0u32; // significand digits taken, leading zeros too
    let int_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        m = m.wrapping_mul(10).wrapping_add(u64::from(b[i] - b'0'));
        digits += 1;
        i += 1;
    }
    if i == int_start {
        return None;
    }
    let mut e: i32 = 0;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let frac_start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            m = m.wrapping_mul(10).wrapping_add(u64::from(b[i] - b'0'));
            digits += 1;
            i += 1;
        }
        if i == frac_start {
            return None;
        }
        e = -((i - frac_start) as i32);
    }
    // 19 digits cannot overflow u64; the 2^53 test below does the rest.
    if digits > 19 {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        let eneg = match b.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let exp_start = i;
        let mut x: i32 = 0;
        while i < b.len() && b[i].is_ascii_digit() && i - exp_start < 4 {
            x = x * 10 + i32::from(b[i] - b'0');
            i += 1;
        }
        if i == exp_start {
            return None;
        }
        e += if eneg { -x } else { x };
    }
    if i != b.len() || m > 1 << 53 {
        return None;
    }
    let v = m as f64;
    let v = match e {
        0 => v,
        1..=22 => v * POW10[e as usize],
        -22..=-1 => v / POW10[(-e) as usize],
        _ => return None,
    };
    Some(if neg { -v } else { v })
}

/// Keeps messages readable when the offending token is huge (random bytes).
fn shorten(t: &str) -> String {
    if t.chars().count() <= 40 {
        t.to_string()
    } else {
        let s: String = t.chars().take(37).collect();
        format!("{s}...")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Vec<Record>, String> {
        Reader::new(text.as_bytes(), "t.mog")
            .map(|r| r.map(|l| l.record).map_err(|e| e.to_string()))
            .collect()
    }

    #[test]
    fn next_into_reads_what_the_iterator_reads() {
        // Lines the fast paths take and lines they leave to the general one
        // (tabs, CRLF, a comment, a 10-digit index, a blank line, no final
        // newline), and errors found either way.
        let streams = [
            "mog 1\nvertices 3\n0 0 0\n1\t0 0\n0 1 0.5\nface 0 1 2\nface\t2 1 0 \nface 0 1 2\r\n\nface 0 2 1",
            "mog 1\nvertices 3 uv\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\nface 0 1 2\n# note\nface 0000000001 2 0\n",
            "mog 1\nvertices 3\n0 0 0\n1 0 0\n0 1 0\nface 0 1 3\n",
            "mog 1\nvertices 3\n0 0 0\n1 0 0\n0 1 0\nface 0 1\n",
            "mog 1\nvertices 3\n0 0 0\n1 0 x\n0 1 0\n",
            "mog 1\nface 0 1 2\n",
        ];
        for text in streams {
            let want: Vec<Result<Located, ReadError>> =
                Reader::new(text.as_bytes(), "a.mog").collect();
            let mut r = Reader::new(text.as_bytes(), "a.mog");
            let mut slot = Located {
                loc: Loc::new("other", 0, 0),
                record: Record::Face(Face::default()),
            };
            let mut got = Vec::new();
            while let Some(x) = r.next_into(&mut slot) {
                got.push(x.map(|()| slot.clone()));
            }
            assert_eq!(got, want, "{text:?}");
        }
    }

    #[test]
    fn errors_carry_the_place_and_the_fault_as_data() {
        let first_error = |t: &str| {
            Reader::new(t.as_bytes(), "s.mog")
                .find_map(Result::err)
                .expect("an error")
        };
        assert_eq!(
            first_error("mog 1\nsphere 0 0 x 1\n"),
            ReadError::Number {
                loc: Loc::new("s.mog", 2, 12),
                fault: NumberFault::NotANumber { found: "x".into() },
            }
        );
        assert_eq!(
            first_error("mog 1\nface 1 2\n"),
            ReadError::TooFewIndices {
                loc: Loc::new("s.mog", 2, 9),
                found: 2,
            }
        );
        let e = first_error("mog 1\npolygon 3\n0 0 0\n1 0\n");
        assert_eq!(
            e,
            ReadError::VertexNumbers {
                loc: Loc::new("s.mog", 4, 4),
                vertex: VertexOf {
                    record: "polygon",
                    line: 2,
                    col: 1,
                    vertex: 2,
                    of: 3
                },
                expected: 3,
                found: 2,
            }
        );
        assert_eq!(
            e.to_string(),
            "s.mog:4:4: expected 3 numbers for vertex 2 of 3 of 'polygon', found 2"
        );
    }

    #[test]
    fn numbers_follow_the_format() {
        assert_eq!(parse_number("1"), Ok(1.0));
        assert_eq!(parse_number("-0.5"), Ok(-0.5));
        assert_eq!(parse_number("2.5E+07"), Ok(2.5e7));
        let found = |t: &str| t.to_string();
        assert_eq!(
            parse_number("nan"),
            Err(NumberFault::NotFinite {
                found: found("nan")
            })
        );
        assert_eq!(
            parse_number("-inf"),
            Err(NumberFault::NotFinite {
                found: found("-inf")
            })
        );
        assert_eq!(
            parse_number("1e400"),
            Err(NumberFault::Overflow {
                found: found("1e400")
            })
        );
        let e = parse_number("1,5").unwrap_err();
        assert_eq!(e.to_string(), "expected a number, found '1,5'");
        assert!(parse_number("0x10").is_err());
    }

    /// The fast path must give `f64::from_str`'s value, bit for bit, or
    /// decline.
    fn agrees(t: &str) {
        let want = t.parse::<f64>().ok().filter(|x| x.is_finite());
        let got = parse_number(t).ok();
        assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{t:?}");
    }

    #[test]
    fn fast_numbers_are_exactly_from_str() {
        for t in [
            "0",
            "-0",
            "00",
            "0.0",
            "-0.0",
            "1.",
            ".5",
            "-.5",
            "+1",
            "1e",
            "1e+",
            "e5",
            "1.5e-7",
            "2.5E+07",
            "9007199254740992",
            "9007199254740993",
            "9007199254740993.0",
            "1234567890123456789",
            "12345678901234567890",
            "0.1",
            "0.30000000000000004",
            "1e22",
            "1e23",
            "1e-22",
            "1e-23",
            "123456.789e-20",
            "1e0400",
            "1e00001",
            "--1",
            "1..2",
            "1.2.3",
            "1e5e5",
            "6378137.123",
            "-0.000001",
            "4.9e-324",
            "1x",
        ] {
            agrees(t);
        }
    }

    proptest::proptest! {
        #[test]
        fn fast_path_agrees_with_from_str(m in proptest::prelude::any::<i64>(), point in 0usize..21, e in proptest::option::of(-40i32..40)) {
            let digits = m.unsigned_abs().to_string();
            let p = point.min(digits.len());
            let mut t = String::new();
            if m < 0 {
                t.push('-');
            }
            t.push_str(&digits[..digits.len() - p]);
            if p > 0 {
                if p == digits.len() {
                    t.push('0');
                }
                t.push('.');
                t.push_str(&digits[digits.len() - p..]);
            }
            if let Some(e) = e {
                t.push_str(&format!("e{e}"));
            }
            agrees(&t);
        }

        #[test]
        fn written_numbers_read_back(bits in proptest::prelude::any::<u64>()) {
            let x = f64::from_bits(bits);
            let x = if x.is_finite() { x } else { f64::from_bits(bits & !(0x7ff << 52)) };
            let bits = x.to_bits();
            let t = crate::write::fmt_f64(x);
            proptest::prop_assert_eq!(parse_number(&t).map(f64::to_bits), Ok(bits));
        }
    }

    #[test]
    fn version_line_is_checked_at_1_1() {
        assert_eq!(
            read("").unwrap_err(),
            "t.mog:1:1: empty input; expected a MOG stream starting with 'mog 1'"
        );
        assert_eq!(
            read("void plastic red\n").unwrap_err(),
            "t.mog:1:1: not a MOG stream: expected 'mog 1' on line 1, found 'void'"
        );
        assert_eq!(
            read("mog 2\n").unwrap_err(),
            "t.mog:1:5: unsupported MOG version '2'; this reader reads 'mog 1'"
        );
        assert_eq!(
            read("\nmog 1\n").unwrap_err(),
            "t.mog:1:1: expected 'mog 1' on line 1, found a blank line"
        );
    }

    #[test]
    fn polygon_with_holes_and_trailing_records() {
        let r = read("mog 1\npolygon 3\n0 0 0\n1 0 0\n0 1 0\nhole 3\n 0.1 0.1 0\n0.1 0.2 0\n0.2 0.1 0\nsphere 0 0 0 1\n").unwrap();
        assert_eq!(r.len(), 2);
        match &r[0] {
            Record::Polygon(p) => {
                assert_eq!(p.outer.len(), 3);
                assert_eq!(p.holes.len(), 1);
                assert_eq!(p.holes[0][0], DVec3::new(0.1, 0.1, 0.0));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn errors_are_located_and_say_what_was_expected() {
        let e = |t: &str| read(&format!("mog 1\n{t}")).unwrap_err();
        assert_eq!(
            e("sphere 0 0 1\n"),
            "t.mog:2:13: expected 4 numbers after 'sphere' (cx cy cz r), found 3"
        );
        assert_eq!(
            e("sphere 0 0 x 1\n"),
            "t.mog:2:12: expected a number, found 'x'"
        );
        assert_eq!(
            e("sphere 0 0 nan 1\n"),
            "t.mog:2:12: 'nan' is not allowed; expected a finite number"
        );
        assert_eq!(
            e("sphere 0 0 0 1 # c\n"),
            "t.mog:2:16: unexpected '#' after 'sphere'; comments must be on a line of their own"
        );
        assert_eq!(
            e("polygon 3\n0 0 0\n1 0 0\n"),
            "t.mog:5:1: file ends inside 'polygon' of 2:1; expected vertex 3 of 3"
        );
        assert_eq!(
            e("polygon 3\n0 0 0\n1 0\n"),
            "t.mog:4:4: expected 3 numbers for vertex 2 of 3 of 'polygon', found 2"
        );
        assert_eq!(
            e("polygon 0\n"),
            "t.mog:2:9: polygon with 0 vertices; expected at least 3"
        );
        assert_eq!(
            e("polygon 4\n0 0 0\n1 0 0\n1 1 0\nsphere 0 0 0 1\n"),
            "t.mog:6:1: expected vertex 4 of 4 of 'polygon' at 2:1 (3 numbers), found 'sphere'"
        );
        assert_eq!(e("bogus 1\n"), read("mog 1\nbogus 1\n").unwrap_err());
        assert!(e("bogus 1\n").starts_with("t.mog:2:1: unknown record 'bogus'"));
        assert_eq!(
            e("face 0 1 2\n"),
            "t.mog:2:1: 'face' without a 'vertices' table before it"
        );
        assert_eq!(
            e("vertices 3\n0 0 0\n1 0 0\n0 1 0\nface 0 1 3\n"),
            "t.mog:6:1: face index '3' out of range; the vertex table has 3 vertices (0..2)"
        );
        assert_eq!(e("sphere 0 0 0 1\nunits mm\n"), "t.mog:3:1: header directive 'units' after the first context or geometry record; expected header directives before any other record");
        assert_eq!(e("instance a 1 0 0 0 0 1 0 0 0 0 1 0\n"), "t.mog:2:1: instance of unknown definition 'a'; expected a 'define a' ... 'enddef' before it");
        assert_eq!(
            e("define a\nsphere 0 0 0 1\n"),
            "t.mog:4:1: definition 'a' not closed; expected 'enddef' before the end"
        );
        assert_eq!(
            e("sphere 0 0 0 -1\n"),
            "t.mog:2:1: negative radius '-1' in 'sphere'; expected a radius >= 0"
        );
        assert_eq!(
            e("units km\n"),
            "t.mog:2:7: unknown unit 'km'; expected m, mm, cm, ft or in"
        );
    }

    #[test]
    fn stops_after_the_first_error() {
        let mut r = Reader::new("mog 1\nbogus\nsphere 0 0 0 1\n".as_bytes(), "t.mog");
        assert!(r.next().unwrap().is_err());
        assert!(r.next().is_none());
    }

    #[test]
    fn object_takes_the_rest_of_the_line_and_comments_are_kept() {
        let r = read("mog 1\n#  two spaces\r\nobject  Part #3 of 4 \n").unwrap();
        assert_eq!(r[0], Record::Comment("  two spaces".into()));
        assert_eq!(r[1], Record::Object("Part #3 of 4".into()));
    }
}
