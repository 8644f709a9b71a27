//! The Radiance scene writer, and the sink interface every producer of
//! primitives writes to.
//!
//! A producer (mog2rad's converter, a sky generator, a CAD exporter) hands
//! [`Primitive`]s to a [`PrimitiveSink`]: the text [`Writer`] prints them,
//! a `Vec<Primitive>` keeps them for the renderer in memory. The text is
//! laid out as `obj2rad` and `genworm` lay it out, one point per line, so
//! files read and diff well:
//!
//! ```text
//!
//! floor polygon room.1
//! 0
//! 0
//! 9
//!         0 0 0
//!         4 0 0
//!         4 3 0
//! ```
//!
//! (a blank line before each primitive, points indented by a tab; a sphere's
//! four reals and a material's reals on the count line). Every real goes
//! through [`crate::num::push_f64`], the shortest text that reads back to
//! the same f64, so what Radiance reads is exactly what was computed.
//!
//! ```
//! use radscene::write::{PrimitiveSink, Writer};
//! use radscene::{Loc, Primitive};
//!
//! let ball = Primitive {
//!     modifier: "white".into(),
//!     ptype: "sphere".into(),
//!     ident: "ball".into(),
//!     sargs: vec![],
//!     iargs: vec![],
//!     rargs: vec![0.0, 0.0, 1.0, 0.25],
//!     loc: Loc::generated(),
//! };
//! let mut w = Writer::new(Vec::new());
//! w.comment(" made by hand")?;
//! w.primitive(&ball)?;
//! let text = String::from_utf8(w.into_inner()?).unwrap();
//! assert_eq!(text, "# made by hand\n\nwhite sphere ball\n0\n0\n4 0 0 1 0.25\n");
//! // The same primitive, kept in memory for a renderer instead:
//! let mut scene: Vec<Primitive> = Vec::new();
//! scene.primitive(&ball)?;
//! assert_eq!(radscene::parse_str(&text, "ball.rad").unwrap()[0].rargs, scene[0].rargs);
//! # Ok::<(), std::io::Error>(())
//! ```

use crate::num::{push_f64, push_usize};
use crate::{Loc, Primitive};
use std::io::{self, Write};

/// Where primitives go, in scene order.
pub trait PrimitiveSink {
    /// Takes the next primitive.
    fn primitive(&mut self, p: &Primitive) -> io::Result<()>;

    /// A comment line; `text` is what follows the `#` (no newline). Sinks
    /// without text ignore it.
    fn comment(&mut self, text: &str) -> io::Result<()>;

    /// An inline command (`!xform ...`; `cmd` without the `!`), whose output
    /// Radiance reads as scene text in its place. A sink in memory cannot
    /// run it and refuses it.
    fn command(&mut self, cmd: &str, loc: &Loc) -> io::Result<()>;

    /// Ends the scene: flushes.
    fn finish(&mut self) -> io::Result<()> {
        Ok(())
    }

    /// A `modifier polygon ident` of `pts`, with no string or integer
    /// arguments: what a mesh's millions of faces become. Same as
    /// [`PrimitiveSink::primitive`] with that primitive; a text writer
    /// prints it without building one.
    fn polygon(
        &mut self,
        modifier: &str,
        ident: &str,
        pts: &[[f64; 3]],
        loc: &Loc,
    ) -> io::Result<()> {
        let p = Primitive {
            modifier: modifier.to_string(),
            ptype: "polygon".to_string(),
            ident: ident.to_string(),
            sargs: Vec::new(),
            iargs: Vec::new(),
            rargs: pts.iter().flatten().copied().collect(),
            loc: loc.clone(),
        };
        self.primitive(&p)
    }

    /// [`PrimitiveSink::polygon`] with the text of each point where it is
    /// known: `text[i]` is `x y z` of `pts[i]` exactly as this crate's
    /// writer prints it (the canonical text of `numtext`), e.g. copied
    /// from the input, as a [`PointWindow`]. A text writer copies it; the
    /// default ignores it.
    fn polygon_text(
        &mut self,
        modifier: &str,
        ident: &str,
        pts: &[[f64; 3]],
        text: &[Option<PointWindow<'_>>],
        loc: &Loc,
    ) -> io::Result<()> {
        let _ = text;
        self.polygon(modifier, ident, pts, loc)
    }
}

/// In memory, for the renderer: comments are dropped, commands refused.
impl PrimitiveSink for Vec<Primitive> {
    fn primitive(&mut self, p: &Primitive) -> io::Result<()> {
        self.push(p.clone());
        Ok(())
    }

    fn comment(&mut self, _text: &str) -> io::Result<()> {
        Ok(())
    }

    fn command(&mut self, cmd: &str, loc: &Loc) -> io::Result<()> {
        Err(io::Error::new(
            io::ErrorKind::Unsupported,
            format!("{loc}: '!{cmd}' cannot run in a scene held in memory; expand the instances instead"),
        ))
    }
}

impl<S: PrimitiveSink + ?Sized> PrimitiveSink for &mut S {
    fn primitive(&mut self, p: &Primitive) -> io::Result<()> {
        (**self).primitive(p)
    }
    fn comment(&mut self, text: &str) -> io::Result<()> {
        (**self).comment(text)
    }
    fn command(&mut self, cmd: &str, loc: &Loc) -> io::Result<()> {
        (**self).command(cmd, loc)
    }
    fn finish(&mut self) -> io::Result<()> {
        (**self).finish()
    }
    fn polygon(
        &mut self,
        modifier: &str,
        ident: &str,
        pts: &[[f64; 3]],
        loc: &Loc,
    ) -> io::Result<()> {
        (**self).polygon(modifier, ident, pts, loc)
    }
    fn polygon_text(
        &mut self,
        modifier: &str,
        ident: &str,
        pts: &[[f64; 3]],
        text: &[Option<PointWindow<'_>>],
        loc: &Loc,
    ) -> io::Result<()> {
        (**self).polygon_text(modifier, ident, pts, text, loc)
    }
}

/// The text of recently written points, so a mesh vertex shared by six
/// triangles is printed once: a direct-mapped cache keyed by the bits of
/// the point. Printing floats is most of a writer's time.
struct PointText {
    slots: Vec<Slot>,
}

/// One cached point: key, text and length in one cache line, so a lookup
/// touches one line of memory.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Slot {
    key: [u64; 3],
    /// Length of the text; 0 = empty.
    len: u8,
    text: [u8; SLOT_BYTES],
}

/// 2^14 slots of 64 bytes: 1 MiB, a mesh's last few thousand vertices (a
/// row of a heightfield or a strip of a scan is seen again a row later).
const SLOT_BITS: u32 = 14;
const SLOTS: usize = 1 << SLOT_BITS;
/// What is left of the line for the text: `x y z` of up to 39 bytes (three
/// numbers of six places around 100 m); a longer text is printed each time.
const SLOT_BYTES: usize = 64 - 24 - 1;

impl PointText {
    fn new() -> PointText {
        PointText {
            slots: vec![
                Slot {
                    key: [0; 3],
                    len: 0,
                    text: [0; SLOT_BYTES],
                };
                SLOTS
            ],
        }
    }

    /// Appends `x y z` to `out`.
    #[inline]
    fn append(&mut self, p: [f64; 3], out: &mut Vec<u8>) {
        let key = [p[0].to_bits(), p[1].to_bits(), p[2].to_bits()];
        let h = (key[0] ^ key[1].rotate_left(21) ^ key[2].rotate_left(42))
            .wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let slot = &mut self.slots[(h >> (64 - SLOT_BITS)) as usize];
        let n = slot.len as usize;
        if n > 0 && slot.key == key {
            // The whole slot, then cut: a copy of a constant length is a few
            // vector moves, one of the text's length a call to memcpy.
            let start = out.len();
            out.extend_from_slice(&slot.text);
            out.truncate(start + n);
            return;
        }
        let start = out.len();
        push_f64(out, p[0]);
        out.push(b' ');
        push_f64(out, p[1]);
        out.push(b' ');
        push_f64(out, p[2]);
        let len = out.len() - start;
        if len <= SLOT_BYTES {
            slot.key = key;
            slot.len = len as u8;
            slot.text[..len].copy_from_slice(&out[start..]);
        }
    }
}

/// The text of a point for [`PrimitiveSink::polygon_text`]: its first
/// `.1` bytes of the window `.0`. A copy of a constant length is a few
/// vector moves, one of the text's own length a call to `memcpy`, and a
/// mesh copies three texts a face.
pub type PointWindow<'a> = (&'a [u8; POINT_WINDOW], usize);

/// Bytes of a [`PointWindow`].
pub const POINT_WINDOW: usize = 64;

/// True when `t` is what the writer prints for `p` (debug checks).
fn text_is(t: &[u8], p: [f64; 3]) -> bool {
    let mut v = Vec::new();
    for (i, &x) in p.iter().enumerate() {
        if i > 0 {
            v.push(b' ');
        }
        push_f64(&mut v, x);
    }
    v == t
}

/// Writes primitives as Radiance scene text over any byte sink. It keeps
/// one reusable buffer and never allocates per primitive.
pub struct Writer<W: Write> {
    out: W,
    buf: Vec<u8>,
    points: Option<Box<PointText>>,
}

/// Bytes gathered before one write: large writes into a pipe mean fewer
/// wake-ups of the reader at its other end (each is a context switch).
const FLUSH_AT: usize = 1 << 18;

/// The bytes that make a word need quotes: ASCII white space and quotes
/// (a table: one load a byte, for every identifier of every primitive).
const QUOTE: [bool; 256] = {
    let mut t = [false; 256];
    let mut c = 0;
    while c < 256 {
        let b = c as u8;
        t[c] = b.is_ascii_whitespace() || b == b'"' || b == b'\'';
        c += 1;
    }
    t
};

fn needs_quotes(s: &str) -> bool {
    let b = s.as_bytes();
    if b.is_empty() {
        return true;
    }
    // Every byte that needs quotes is below b'(' (0x28): eight bytes at a
    // time, a word without any byte below it (Mycroft's test) passes
    // without looking each byte up; one with such a byte is looked up.
    const ONES: u64 = 0x0101_0101_0101_0101;
    let mut chunks = b.chunks_exact(8);
    for c in &mut chunks {
        let w = u64::from_le_bytes(<[u8; 8]>::try_from(c).unwrap_or([0; 8]));
        if w.wrapping_sub(ONES * 0x28) & !w & (ONES * 0x80) != 0 {
            return b.iter().any(|&c| QUOTE[c as usize]);
        }
    }
    chunks.remainder().iter().any(|&c| QUOTE[c as usize])
}

impl<W: Write> Writer<W> {
    /// A writer over `out` (it buffers itself: no `BufWriter` needed).
    pub fn new(out: W) -> Writer<W> {
        Writer {
            out,
            buf: Vec::with_capacity(FLUSH_AT + (1 << 12)),
            points: None,
        }
    }

    /// The sink, flushed.
    pub fn into_inner(mut self) -> io::Result<W> {
        self.flush_buf()?;
        self.out.flush()?;
        Ok(self.out)
    }

    fn flush_buf(&mut self) -> io::Result<()> {
        if !self.buf.is_empty() {
            self.out.write_all(&self.buf)?;
            self.buf.clear();
        }
        Ok(())
    }

    #[inline]
    fn maybe_flush(&mut self) -> io::Result<()> {
        if self.buf.len() >= FLUSH_AT {
            self.flush_buf()?;
        }
        Ok(())
    }

    fn word(&mut self, s: &str) {
        if needs_quotes(s) {
            let q = if s.contains('"') { b'\'' } else { b'"' };
            self.buf.push(q);
            self.buf.extend_from_slice(s.as_bytes());
            self.buf.push(q);
        } else {
            self.buf.extend_from_slice(s.as_bytes());
        }
    }

    /// A line of reals, indented.
    fn reals_line(&mut self, xs: &[f64]) {
        self.buf.extend_from_slice(b"\n\t");
        for (i, &x) in xs.iter().enumerate() {
            if i > 0 {
                self.buf.push(b' ');
            }
            push_f64(&mut self.buf, x);
        }
    }

    fn point_line(&mut self, p: &[f64]) {
        if let [x, y, z] = *p {
            self.buf.extend_from_slice(b"\n\t");
            let cache = self
                .points
                .get_or_insert_with(|| Box::new(PointText::new()));
            cache.append([x, y, z], &mut self.buf);
        } else {
            self.reals_line(p);
        }
    }

    fn write_primitive(&mut self, p: &Primitive) {
        self.buf.push(b'\n');
        self.word(&p.modifier);
        self.buf.push(b' ');
        self.buf.extend_from_slice(p.ptype.as_bytes());
        self.buf.push(b' ');
        self.word(&p.ident);
        if p.is_alias() {
            self.buf.push(b' ');
            self.word(p.alias_target().unwrap_or(""));
            self.buf.push(b'\n');
            return;
        }
        self.buf.push(b'\n');
        push_usize(&mut self.buf, p.sargs.len());
        for s in &p.sargs {
            self.buf.push(b' ');
            self.word(s);
        }
        self.buf.push(b'\n');
        push_usize(&mut self.buf, p.iargs.len());
        for &i in &p.iargs {
            self.buf.push(b' ');
            if i < 0 {
                self.buf.push(b'-');
            }
            push_usize(&mut self.buf, i.unsigned_abs() as usize);
        }
        self.buf.push(b'\n');
        push_usize(&mut self.buf, p.rargs.len());
        let r = &p.rargs[..];
        match p.ptype.as_str() {
            "polygon" => {
                for pt in r.chunks(3) {
                    self.point_line(pt);
                }
            }
            // Two points, then the radii.
            "cylinder" | "tube" | "cone" | "cup" | "ring" if r.len() >= 6 => {
                self.reals_line(&r[..3]);
                self.reals_line(&r[3..6]);
                if r.len() > 6 {
                    self.reals_line(&r[6..]);
                }
            }
            // Spheres (as genworm writes them) and materials: on the count line.
            _ => {
                for &x in r {
                    self.buf.push(b' ');
                    push_f64(&mut self.buf, x);
                }
            }
        }
        self.buf.push(b'\n');
    }
}

impl<W: Write> PrimitiveSink for Writer<W> {
    fn primitive(&mut self, p: &Primitive) -> io::Result<()> {
        self.write_primitive(p);
        self.maybe_flush()
    }

    fn polygon(
        &mut self,
        modifier: &str,
        ident: &str,
        pts: &[[f64; 3]],
        _loc: &Loc,
    ) -> io::Result<()> {
        // The text write_primitive makes of the same polygon.
        self.buf.push(b'\n');
        self.word(modifier);
        self.buf.extend_from_slice(b" polygon ");
        self.word(ident);
        self.buf.extend_from_slice(b"\n0\n0\n");
        push_usize(&mut self.buf, 3 * pts.len());
        let cache = self
            .points
            .get_or_insert_with(|| Box::new(PointText::new()));
        for &p in pts {
            self.buf.extend_from_slice(b"\n\t");
            cache.append(p, &mut self.buf);
        }
        self.buf.push(b'\n');
        self.maybe_flush()
    }

    fn polygon_text(
        &mut self,
        modifier: &str,
        ident: &str,
        pts: &[[f64; 3]],
        text: &[Option<PointWindow<'_>>],
        _loc: &Loc,
    ) -> io::Result<()> {
        debug_assert_eq!(pts.len(), text.len());
        self.buf.push(b'\n');
        self.word(modifier);
        self.buf.extend_from_slice(b" polygon ");
        self.word(ident);
        if pts.len() == 3 {
            self.buf.extend_from_slice(b"\n0\n0\n9");
        } else {
            self.buf.extend_from_slice(b"\n0\n0\n");
            push_usize(&mut self.buf, 3 * pts.len());
        }
        for (&p, t) in pts.iter().zip(text) {
            self.buf.extend_from_slice(b"\n\t");
            match *t {
                Some((w, n)) => {
                    debug_assert!(text_is(&w[..n], p), "point text {:?} is not {p:?}", &w[..n]);
                    // The whole window, then cut (see PointWindow).
                    let start = self.buf.len();
                    self.buf.extend_from_slice(w);
                    self.buf.truncate(start + n);
                }
                None => self
                    .points
                    .get_or_insert_with(|| Box::new(PointText::new()))
                    .append(p, &mut self.buf),
            }
        }
        self.buf.push(b'\n');
        self.maybe_flush()
    }

    fn comment(&mut self, text: &str) -> io::Result<()> {
        self.buf.push(b'#');
        self.buf.extend_from_slice(text.as_bytes());
        self.buf.push(b'\n');
        self.maybe_flush()
    }

    fn command(&mut self, cmd: &str, _loc: &Loc) -> io::Result<()> {
        self.buf.extend_from_slice(b"\n!");
        self.buf.extend_from_slice(cmd.as_bytes());
        self.buf.push(b'\n');
        self.maybe_flush()
    }

    fn finish(&mut self) -> io::Result<()> {
        self.flush_buf()?;
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prim(m: &str, t: &str, id: &str, s: &[&str], r: &[f64]) -> Primitive {
        Primitive {
            modifier: m.into(),
            ptype: t.into(),
            ident: id.into(),
            sargs: s.iter().map(|x| x.to_string()).collect(),
            iargs: vec![],
            rargs: r.to_vec(),
            loc: Loc::generated(),
        }
    }

    fn text(ps: &[Primitive]) -> String {
        let mut w = Writer::new(Vec::new());
        for p in ps {
            w.primitive(p).unwrap();
        }
        String::from_utf8(w.into_inner().unwrap()).unwrap()
    }

    #[test]
    fn words_are_quoted_for_blanks_and_quotes_only() {
        for c in 0u8..128 {
            for pre in ["", "abcdefg", "abcdefgh", "abcdefghijklmnopq"] {
                let s = format!("{pre}{}x", c as char);
                let want = c.is_ascii_whitespace() || c == b'"' || c == b'\'';
                assert_eq!(needs_quotes(&s), want, "{s:?}");
            }
        }
        assert!(needs_quotes(""));
        assert!(!needs_quotes("band0_0.123456789-é"));
    }

    #[test]
    fn polygon_text_is_the_polygon_it_copies() {
        // Points with and without text, a triangle and a quad, quoted words.
        let pts = [
            [0.0, 0.0, 0.0],
            [1.5, -0.25, 1e-7],
            [0.3, 2.0, 3.0],
            [-4.0, 0.5, 1e9],
        ];
        let mut windows = Vec::new();
        for p in &pts {
            let mut v = Vec::new();
            for (i, &x) in p.iter().enumerate() {
                if i > 0 {
                    v.push(b' ');
                }
                push_f64(&mut v, x);
            }
            let mut w = [b'#'; POINT_WINDOW];
            w[..v.len()].copy_from_slice(&v);
            windows.push((w, v.len()));
        }
        for n in [3, 4] {
            for with in [[true, true, true, true], [true, false, true, false]] {
                let text: Vec<Option<PointWindow>> = (0..n)
                    .map(|i| with[i].then(|| (&windows[i].0, windows[i].1)))
                    .collect();
                let mut a = Writer::new(Vec::new());
                a.polygon_text("my mat", "wall.7", &pts[..n], &text, &Loc::generated())
                    .unwrap();
                let mut b = Writer::new(Vec::new());
                b.polygon("my mat", "wall.7", &pts[..n], &Loc::generated())
                    .unwrap();
                assert_eq!(
                    String::from_utf8(a.into_inner().unwrap()).unwrap(),
                    String::from_utf8(b.into_inner().unwrap()).unwrap()
                );
            }
        }
    }

    #[test]
    fn polygon_is_the_primitive_it_stands_for() {
        let pts = [[0.0, 0.0, 0.0], [1.5, -0.25, 1e-7], [0.1 + 0.2, 2.0, 3.0]];
        let flat: Vec<f64> = pts.iter().flatten().copied().collect();
        for (m, id) in [("mat0", "wall.12"), ("my mat", "a'b.3")] {
            let p = prim(m, "polygon", id, &[], &flat);
            // Twice, so the second takes the points from the cache.
            let mut w = Writer::new(Vec::new());
            for _ in 0..2 {
                w.polygon(m, id, &pts, &p.loc).unwrap();
            }
            let got = String::from_utf8(w.into_inner().unwrap()).unwrap();
            assert_eq!(got, text(&[p.clone(), p.clone()]));
            // The default method, as a sink in memory takes it.
            let mut v: Vec<Primitive> = Vec::new();
            v.polygon(m, id, &pts, &p.loc).unwrap();
            assert_eq!(v, vec![p]);
        }
    }

    #[test]
    fn layout_is_obj2rad_and_genworms() {
        let t = text(&[
            prim("m", "sphere", "s.1", &[], &[1.0, 2.0, 3.0, 0.5]),
            prim(
                "m",
                "cylinder",
                "c.2",
                &[],
                &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.25],
            ),
            prim(
                "m",
                "polygon",
                "p.3",
                &[],
                &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            ),
            prim("void", "alias", "a", &["m"], &[]),
            prim(
                "void",
                "brightfunc",
                "sky",
                &["skybr", "skybright.cal"],
                &[3.0, 1e-7],
            ),
        ]);
        assert_eq!(
            t,
            "\nm sphere s.1\n0\n0\n4 1 2 3 0.5\n\nm cylinder c.2\n0\n0\n7\n\t0 0 0\n\t0 0 1\n\t0.25\n\
             \nm polygon p.3\n0\n0\n9\n\t0 0 0\n\t1 0 0\n\t0 1 0\n\nvoid alias a m\n\
             \nvoid brightfunc sky\n2 skybr skybright.cal\n0\n2 3 1e-7\n"
        );
    }

    #[test]
    fn written_text_parses_back_to_the_same_primitives() {
        let mut ps = vec![
            prim(
                "a b",
                "plastic",
                "it's",
                &["x y"],
                &[0.1 + 0.2, -0.0, 1e300],
            ),
            prim(
                "m",
                "ring",
                "r",
                &[],
                &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0],
            ),
        ];
        ps[0].iargs = vec![-3, 7];
        // The same point many times comes from the cache.
        for i in 0..20 {
            let x = f64::from(i % 3) * 0.1;
            ps.push(prim(
                "m",
                "polygon",
                "p",
                &[],
                &[x, 1.0, 2.0, 3.0, x, 5.0, 6.0, 7.0, x],
            ));
        }
        let t = text(&ps);
        let back = crate::parse_str(&t, "t.rad").unwrap();
        assert_eq!(back.len(), ps.len());
        for (a, b) in back.iter().zip(&ps) {
            assert_eq!(
                (&a.modifier, &a.ptype, &a.ident),
                (&b.modifier, &b.ptype, &b.ident)
            );
            assert_eq!((&a.sargs, &a.iargs), (&b.sargs, &b.iargs));
            let bits = |v: &[f64]| v.iter().map(|x| (x + 0.0).to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a.rargs), bits(&b.rargs));
        }
    }

    #[test]
    fn memory_refuses_commands_and_keeps_primitives() {
        let mut v: Vec<Primitive> = Vec::new();
        v.comment(" dropped").unwrap();
        v.primitive(&prim("m", "sphere", "s", &[], &[0.0, 0.0, 0.0, 1.0]))
            .unwrap();
        let e = v
            .command("xform -t 1 0 0 a.rad", &Loc::generated())
            .unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::Unsupported);
        assert_eq!(v.len(), 1);
    }
}
