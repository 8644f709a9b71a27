//! The MOG writer. It prints every number as the shortest text that reads
//! back to the same f64 ([`fmt_f64`]) and refuses, with an
//! `InvalidInput` error, any record or sequence the reader would refuse, so
//! a written stream always reads back to the same records.

use crate::grammar::Grammar;
use crate::record::*;
use crate::text::VertexText;
use glam::DVec3;
use std::fmt::Write as _;
use std::io::{self, Write};

/// The shortest decimal text that reads back to exactly `x`: plain notation
/// for 1e-5 <= |x| < 1e16 (and 0), else exponent form (`1e300`, `2.5e-7`).
/// Non-finite values have no MOG text; callers must not pass them (the
/// [`Writer`] checks).
pub fn fmt_f64(x: f64) -> String {
    let mut s = String::new();
    push_f64(&mut s, x);
    s
}

/// [`fmt_f64`] appended to a string, without allocating.
///
/// The text is byte for byte what Rust's `{}` (plain range) or `{:e}`
/// (outside it) prints, but made by `zmij` (Schubfach): printing numbers is
/// most of a writer's time and `core::fmt` is several times slower. Both
/// produce the shortest digits that read back, nearest to the exact value;
/// zmij's own notation differs only in spelling, which is undone here: it
/// switches to exponent form at the same bounds (decimal exponent -5..=15),
/// ends whole numbers in `.0` and writes `e+16` for `e16`. The test
/// `zmij_text_is_rusts_text` checks the identity on random bit patterns.
pub fn push_f64(s: &mut String, x: f64) {
    if x == 0.0 {
        // zmij would write `0.0`; Rust writes `0` and `-0`.
        s.push_str(if x.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    if !x.is_finite() {
        // Not MOG text (the Writer refuses it); keep Rust's spelling.
        let _ = write!(s, "{x}");
        return;
    }
    let mut tmp = [0u8; 24];
    if let Some(n) = numtext::short_decimal(x, &mut tmp) {
        push_ascii(s, &tmp[..n]);
        return;
    }
    let mut buf = zmij::Buffer::new();
    let t = buf.format_finite(x);
    if significant_digits(t) > 15 {
        // With 16 or 17 digits two shortest candidates can be equally near
        // x, and zmij breaks that tie to even where Rust rounds up
        // (1873421296123345.25: zmij `.2`, Rust `.3`). With at most 15 the
        // rounding interval (at most one ulp, x * 2^-52 wide) holds only one
        // 15-digit decimal, so both must agree. Longer numbers take Rust's
        // path so that the text stays Rust's to the byte.
        let a = x.abs();
        if (1e-5..1e16).contains(&a) {
            let _ = write!(s, "{x}");
        } else {
            let _ = write!(s, "{x:e}");
        }
        return;
    }
    // A byte search, not `str::split_once("e+")`: a substring searcher is
    // set up per call, which showed in profiles of mogtri.
    let b = t.as_bytes();
    if let Some(whole) = t.strip_suffix(".0") {
        s.push_str(whole);
    } else if let Some(e) = b
        .iter()
        .position(|&c| c == b'e')
        .filter(|&e| b.get(e + 1) == Some(&b'+'))
    {
        s.push_str(&t[..=e]);
        s.push_str(&t[e + 2..]);
    } else {
        s.push_str(t);
    }
}

/// The number of significant digits in zmij's text (`-12340000000.0`: 4,
/// `0.00125`: 3, `1.5e-7`: 2). The shortest digits never end in 0, so
/// trailing zeros are the notation's padding.
fn significant_digits(t: &str) -> usize {
    let mant = t.split_once('e').map_or(t, |(m, _)| m).as_bytes();
    let first = mant.iter().position(|&c| (b'1'..=b'9').contains(&c));
    let last = mant.iter().rposition(|&c| (b'1'..=b'9').contains(&c));
    match (first, last) {
        (Some(f), Some(l)) => mant[f..=l].iter().filter(|c| c.is_ascii_digit()).count(),
        _ => 0,
    }
}

/// Appends a vertex index or count without going through `core::fmt`.
fn push_u64(s: &mut String, mut n: u64) {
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
    push_ascii(s, &tmp[i..]);
}

/// Appends ASCII bytes (digits, `-`, `.`) without a UTF-8 check: a check
/// is a call per number, several million in a mesh.
#[inline]
fn push_ascii(s: &mut String, b: &[u8]) {
    s.extend(b.iter().map(|&c| char::from(c)));
}

/// Writes records as MOG text.
///
/// ```
/// use mog::{Record, Sphere};
/// let mut w = mog::write::Writer::new(Vec::new(), "# my exporter v1").unwrap();
/// w.write(&Record::Material("00001".into())).unwrap();
/// w.write(&Record::Sphere(Sphere { centre: glam::DVec3::new(0.0, 0.0, 1.5), radius: 0.25 })).unwrap();
/// let text = String::from_utf8(w.into_inner()).unwrap();
/// assert_eq!(text, "mog 1\n# my exporter v1\nmaterial 00001\nsphere 0 0 1.5 0.25\n");
/// ```
pub struct Writer<W: Write> {
    out: W,
    grammar: Grammar,
    buf: String,
    /// Copied vertex text, gathered for one write.
    raw: Vec<u8>,
}

/// Text gathered by the copying paths before one write: at least a
/// `BufWriter`'s usual capacity, so that one around the output passes it
/// through instead of copying it again.
const RAW_BYTES: usize = 1 << 18;

fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, msg)
}

impl<W: Write> Writer<W> {
    /// Starts a stream: writes `mog 1` and the provenance line, which must be
    /// a full `# ...` comment line (e.g. from `cliutil::provenance_line`).
    pub fn new(mut out: W, provenance: &str) -> io::Result<Writer<W>> {
        let text = provenance.strip_prefix('#').ok_or_else(|| {
            invalid(format!(
                "provenance line {provenance:?} does not start with '#'"
            ))
        })?;
        Record::Comment(text.to_string())
            .validate()
            .map_err(invalid)?;
        out.write_all(b"mog 1\n")?;
        out.write_all(provenance.as_bytes())?;
        out.write_all(b"\n")?;
        Ok(Writer {
            out,
            grammar: Grammar::default(),
            buf: String::with_capacity(256),
            raw: Vec::new(),
        })
    }

    /// Writes one record; an invalid record or one out of place (a header
    /// directive after geometry, a face outside its vertex table, ...) is an
    /// `InvalidInput` error and nothing is written.
    pub fn write(&mut self, rec: &Record) -> io::Result<()> {
        rec.validate().map_err(invalid)?;
        self.grammar.accept(rec).map_err(invalid)?;
        self.buf.clear();
        format_record(&mut self.buf, rec);
        self.out.write_all(self.buf.as_bytes())
    }

    /// Writes a `vertices` record whose positions have the text `text`
    /// (see [`crate::text`]): the text is copied, only vertices without
    /// one are printed. The bytes are those of [`Writer::write`]. Any other
    /// record, a table with normals or uvs, or text of another length takes
    /// [`Writer::write`].
    pub fn write_vertices_text(&mut self, rec: &Record, text: &VertexText) -> io::Result<()> {
        let Record::Vertices(v) = rec else {
            return self.write(rec);
        };
        if v.normals.is_some() || v.uvs.is_some() || text.len() != v.positions.len() {
            return self.write(rec);
        }
        debug_assert!(
            text.agrees_with(&v.positions),
            "vertex text differs from its positions"
        );
        rec.validate().map_err(invalid)?;
        self.grammar.accept(rec).map_err(invalid)?;
        self.buf.clear();
        let _ = write!(self.buf, "vertices {}", v.positions.len());
        self.out.write_all(self.buf.as_bytes())?;
        self.raw.clear();
        for (i, &p) in v.positions.iter().enumerate() {
            self.raw.push(b'\n');
            match text.window(i) {
                // The whole window, then cut: constant-length copies.
                Some((w, n)) => {
                    let start = self.raw.len();
                    self.raw.extend_from_slice(w);
                    self.raw.truncate(start + n);
                }
                None => {
                    self.buf.clear();
                    vertex_line(&mut self.buf, p);
                    self.raw.extend_from_slice(self.buf.as_bytes());
                }
            }
            if self.raw.len() >= RAW_BYTES {
                self.out.write_all(&self.raw)?;
                self.raw.clear();
            }
        }
        self.raw.push(b'\n');
        self.out.write_all(&self.raw)
    }

    /// Writes a run of faces of the current vertex table: face k has
    /// `arities[k]` indices, the faces' indices one after another in
    /// `indices`. The bytes are those of [`Writer::write`] for each face,
    /// gathered into large writes; a face of fewer than 3 indices, an
    /// index outside the table or arities that do not add up to
    /// `indices.len()` is an `InvalidInput` error and nothing is written.
    pub fn write_faces(&mut self, indices: &[u32], arities: &[u32]) -> io::Result<()> {
        if arities.iter().map(|&a| a as usize).sum::<usize>() != indices.len() {
            return Err(invalid(
                "face arities do not add up to the indices given".into(),
            ));
        }
        if arities.iter().any(|&a| a < 3) {
            return Err(invalid(
                "face with fewer than 3 indices; expected at least 3".into(),
            ));
        }
        self.grammar.face_indices(indices).map_err(invalid)?;
        self.raw.clear();
        let mut at = 0;
        for &a in arities {
            let face = &indices[at..at + a as usize];
            at += a as usize;
            if let [i, j, k] = *face {
                // A triangle's line in a stack buffer, appended whole and
                // cut: constant-length copies, not a memcpy call per index.
                let mut line = [0u8; 48];
                line[..4].copy_from_slice(b"face");
                let mut n = 4;
                for x in [i, j, k] {
                    line[n] = b' ';
                    n += 1 + put_u32(&mut line[n + 1..], x);
                }
                line[n] = b'\n';
                let start = self.raw.len();
                self.raw.extend_from_slice(&line);
                self.raw.truncate(start + n + 1);
            } else {
                let mut line = [0u8; 11];
                self.raw.extend_from_slice(b"face");
                for &i in face {
                    line[0] = b' ';
                    let n = 1 + put_u32(&mut line[1..], i);
                    self.raw.extend_from_slice(&line[..n]);
                }
                self.raw.push(b'\n');
            }
            if self.raw.len() >= RAW_BYTES {
                self.out.write_all(&self.raw)?;
                self.raw.clear();
            }
        }
        self.out.write_all(&self.raw)
    }

    /// Checks the stream is complete (no open `define`) and flushes.
    pub fn finish(&mut self) -> io::Result<()> {
        self.grammar.finish().map_err(invalid)?;
        self.out.flush()
    }

    /// The underlying output (not flushed: call [`Writer::finish`] first to
    /// check the stream is complete).
    pub fn into_inner(self) -> W {
        self.out
    }

    /// The underlying output, e.g. to write raw text.
    pub fn get_mut(&mut self) -> &mut W {
        &mut self.out
    }
}

fn nums(s: &mut String, xs: &[f64]) {
    for &x in xs {
        s.push(' ');
        push_f64(s, x);
    }
}

fn v3(s: &mut String, v: DVec3) {
    nums(s, &[v.x, v.y, v.z]);
}

fn vertex_line(s: &mut String, v: DVec3) {
    // The common case (three short decimals) into one stack line and one
    // append; any other number takes push_f64 for the whole line.
    let mut line = [0u8; 80];
    let mut n = 0;
    for (i, x) in [v.x, v.y, v.z].into_iter().enumerate() {
        if i > 0 {
            line[n] = b' ';
            n += 1;
        }
        let mut tmp = [0u8; 24];
        if x == 0.0 && x.is_sign_positive() {
            line[n] = b'0';
            n += 1;
        } else if let Some(k) = numtext::short_decimal(x, &mut tmp) {
            // A constant-length copy, then the length kept: no memcpy call.
            line[n..n + 24].copy_from_slice(&tmp);
            n += k;
        } else {
            push_f64(s, v.x);
            s.push(' ');
            push_f64(s, v.y);
            s.push(' ');
            push_f64(s, v.z);
            return;
        }
    }
    s.push_str(std::str::from_utf8(&line[..n]).unwrap_or_default());
}

/// Writes `i` in decimal at the start of `out` (at least 10 bytes); returns
/// the number of digits.
#[inline]
fn put_u32(out: &mut [u8], i: u32) -> usize {
    let len = 1 + [
        9,
        99,
        999,
        9_999,
        99_999,
        999_999,
        9_999_999,
        99_999_999,
        999_999_999,
    ]
    .iter()
    .filter(|&&b| i > b)
    .count();
    let mut w = i;
    for c in out[..len].iter_mut().rev() {
        *c = b'0' + (w % 10) as u8;
        w /= 10;
    }
    len
}

fn capped(s: &mut String, c: bool) {
    if c {
        s.push_str(" capped");
    }
}

/// Appends the text of one record (with its final newline) to `s`. No
/// checks: use [`Writer`] unless the record is known valid.
pub fn format_record(s: &mut String, rec: &Record) {
    match rec {
        Record::Comment(t) => {
            s.push('#');
            s.push_str(t);
        }
        Record::Units(u) => {
            s.push_str("units ");
            s.push_str(u.token());
        }
        Record::Up(a) => {
            s.push_str("up ");
            s.push_str(a.token());
        }
        Record::North(d) => {
            s.push_str("north");
            nums(s, &[*d]);
        }
        Record::Origin(o) => {
            s.push_str("origin");
            v3(s, *o);
        }
        Record::Material(m) => {
            s.push_str("material ");
            s.push_str(m);
        }
        Record::Object(o) => {
            s.push_str("object");
            if !o.is_empty() {
                s.push(' ');
                s.push_str(o);
            }
        }
        Record::MatInfo(mi) => {
            s.push_str("matinfo ");
            s.push_str(&mi.code);
            if let Some(c) = mi.colour {
                s.push_str(" colour");
                nums(s, &c);
            }
            if let Some(c) = mi.edge_colour {
                s.push_str(" edgecolour");
                nums(s, &c);
            }
            for (k, v) in [
                ("metallic", mi.metallic),
                ("roughness", mi.roughness),
                ("specular", mi.specular),
                ("transmission", mi.transmission),
            ] {
                if let Some(v) = v {
                    s.push(' ');
                    s.push_str(k);
                    nums(s, &[v]);
                }
            }
            if let Some(src) = &mi.source {
                s.push_str(" source ");
                s.push_str(src);
            }
        }
        Record::Polygon(p) => {
            let _ = write!(s, "polygon {}", p.outer.len());
            for &v in &p.outer {
                s.push('\n');
                vertex_line(s, v);
            }
            for h in &p.holes {
                let _ = write!(s, "\nhole {}", h.len());
                for &v in h {
                    s.push('\n');
                    vertex_line(s, v);
                }
            }
        }
        Record::Sphere(sp) => {
            s.push_str("sphere");
            v3(s, sp.centre);
            nums(s, &[sp.radius]);
        }
        Record::Cylinder(c) => {
            s.push_str("cylinder");
            v3(s, c.p0);
            v3(s, c.p1);
            nums(s, &[c.radius]);
            capped(s, c.capped);
        }
        Record::Reducer(r) => {
            s.push_str("reducer");
            v3(s, r.p0);
            nums(s, &[r.r0]);
            v3(s, r.p1);
            nums(s, &[r.r1]);
            capped(s, r.capped);
        }
        Record::Torus(t) => {
            s.push_str("torus");
            v3(s, t.centre);
            v3(s, t.axis);
            v3(s, t.start);
            nums(s, &[t.bend_radius, t.pipe_radius, t.sweep_deg]);
            capped(s, t.capped);
        }
        Record::Disc(d) => {
            s.push_str("disc");
            v3(s, d.centre);
            v3(s, d.normal);
            nums(s, &[d.radius]);
            if d.inner_radius != 0.0 {
                nums(s, &[d.inner_radius]);
            }
        }
        Record::Vertices(v) => {
            let _ = write!(s, "vertices {}", v.positions.len());
            if v.normals.is_some() {
                s.push_str(" normals");
            }
            if v.uvs.is_some() {
                s.push_str(" uv");
            }
            for (i, &p) in v.positions.iter().enumerate() {
                s.push('\n');
                vertex_line(s, p);
                if let Some(n) = &v.normals {
                    v3(s, n[i]);
                }
                if let Some(uv) = &v.uvs {
                    nums(s, &uv[i]);
                }
            }
        }
        Record::Face(f) if f.indices.len() <= 8 => {
            // Most faces: one stack line, one append.
            let mut line = [0u8; 4 + 11 * 8];
            line[..4].copy_from_slice(b"face");
            let mut n = 4;
            for &i in &f.indices {
                line[n] = b' ';
                n += 1 + put_u32(&mut line[n + 1..], i);
            }
            s.push_str(std::str::from_utf8(&line[..n]).unwrap_or_default());
        }
        Record::Face(f) => {
            s.push_str("face");
            for &i in &f.indices {
                s.push(' ');
                push_u64(s, u64::from(i));
            }
        }
        Record::Define(n) => {
            s.push_str("define ");
            s.push_str(n);
        }
        Record::EndDef => s.push_str("enddef"),
        Record::Instance(i) => {
            s.push_str("instance ");
            s.push_str(&i.name);
            nums(s, &i.matrix);
        }
    }
    s.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_shortest_round_trip() {
        for (x, t) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0, "1"),
            (0.1, "0.1"),
            (1e-5, "0.00001"),
            (9.99e-6, "9.99e-6"),
            (1e16, "1e16"),
            (9999999999999998.0, "9999999999999998"),
            (1e300, "1e300"),
            (1e-300, "1e-300"),
            (6378137.123, "6378137.123"),
        ] {
            assert_eq!(fmt_f64(x), t);
            assert_eq!(t.parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
    }

    /// The reference spelling: what `push_f64` printed before it used zmij.
    fn std_text(x: f64) -> String {
        let a = x.abs();
        if a == 0.0 || (1e-5..1e16).contains(&a) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    }

    proptest::proptest! {
        #[test]
        fn zmij_text_is_rusts_text(bits in proptest::prelude::any::<u64>()) {
            // Non-finite patterns become finite ones (clearing the exponent)
            // rather than rejects, so millions of cases can run.
            let x = f64::from_bits(bits);
            let x = if x.is_finite() { x } else { f64::from_bits(bits & !(0x7ff << 52)) };
            proptest::prop_assert_eq!(fmt_f64(x), std_text(x));
        }

        #[test]
        fn short_decimals_are_rusts_text(k in -999_999_999_999_999i64..999_999_999_999_999, places in 0u32..=8) {
            // Up to 15 digits and up to 8 places: short_decimal's domain and
            // both sides of it (7 and 8 places fall to the general printer).
            let x = k as f64 / 10f64.powi(places as i32);
            proptest::prop_assert_eq!(fmt_f64(x), std_text(x));
        }

        #[test]
        fn zmij_text_is_rusts_text_for_short_decimals(m in -99_999_999i64..99_999_999, e in -30i32..30) {
            // CAD coordinates: few digits, near the notation bounds too.
            let x: f64 = format!("{m}e{e}").parse().unwrap();
            proptest::prop_assert_eq!(fmt_f64(x), std_text(x));
        }
    }

    proptest::proptest! {
        #[test]
        fn zmij_text_is_rusts_text_for_15_digits(m in 100_000_000_000_000i64..999_999_999_999_999, e in -320i32..290) {
            let x: f64 = format!("{m}e{e}").parse().unwrap();
            proptest::prop_assume!(x.is_finite() && x != 0.0);
            proptest::prop_assert_eq!(fmt_f64(x), std_text(x));
        }

        #[test]
        fn zmij_text_is_rusts_text_for_binary_fractions(k in 1u64..(1 << 53), shift in 0i32..60) {
            // Few fraction bits: where exact decimal ties can occur.
            let x = k as f64 * 2f64.powi(shift - 30);
            proptest::prop_assert_eq!(fmt_f64(x), std_text(x));
        }
    }

    #[test]
    fn zmij_text_at_the_notation_bounds() {
        for x in [
            // A tie between two 17-digit candidates (found by the proptest).
            f64::from_bits(14058724522580440901),
            1e-5,
            9.999999999999999e-6,
            1e16,
            9999999999999998.0,
            1e15,
            123456789012345680.0,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            1e22,
            1e23,
            0.3,
            2.0f64.powi(60),
        ] {
            assert_eq!(fmt_f64(x), std_text(x), "{x:e}");
            assert_eq!(fmt_f64(-x), std_text(-x), "{x:e}");
        }
        let mut s = String::new();
        push_u64(&mut s, 0);
        push_u64(&mut s, 4294967295);
        assert_eq!(s, "04294967295");
    }

    #[test]
    fn refuses_what_the_reader_would_refuse() {
        let mut w = Writer::new(Vec::new(), "# t").unwrap();
        let s = |r| {
            Record::Sphere(Sphere {
                centre: DVec3::ZERO,
                radius: r,
            })
        };
        assert!(w.write(&s(f64::NAN)).is_err());
        assert!(w
            .write(&Record::Face(Face {
                indices: vec![0, 1, 2]
            }))
            .is_err());
        w.write(&s(1.0)).unwrap();
        assert!(w.write(&Record::Units(Units::Millimetre)).is_err());
        assert!(w.write(&Record::Material("a b".into())).is_err());
        assert_eq!(
            String::from_utf8(w.into_inner()).unwrap(),
            "mog 1\n# t\nsphere 0 0 0 1\n"
        );
        assert!(Writer::new(Vec::new(), "no hash").is_err());
    }
}
