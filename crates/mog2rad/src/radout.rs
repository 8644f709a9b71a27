//! Writing Radiance primitives: `modifier type identifier`, then the string,
//! integer and real argument counts and the reals, in the layout `obj2rad`
//! and `genworm` use (one point per line), so the files read well and diff
//! well. Every value goes through [`crate::num::push_f64`]: shortest
//! round-trip text, so what Radiance reads is exactly what we computed.
//!
//! The writer keeps one reusable line buffer and counts what it wrote by
//! type; it never allocates per primitive.

use crate::num::{push_f64, push_usize};
use glam::DVec3;
use std::io::{self, Write};

/// Primitive counts by Radiance type, in the order the header lists them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PrimCounts {
    pub polygon: usize,
    pub sphere: usize,
    pub cylinder: usize,
    pub cone: usize,
    pub ring: usize,
    /// `!xform` lines placing a definition.
    pub xform: usize,
}

impl PrimCounts {
    pub fn total(&self) -> usize {
        self.polygon + self.sphere + self.cylinder + self.cone + self.ring + self.xform
    }
    pub fn add(&mut self, o: &PrimCounts) {
        self.polygon += o.polygon;
        self.sphere += o.sphere;
        self.cylinder += o.cylinder;
        self.cone += o.cone;
        self.ring += o.ring;
        self.xform += o.xform;
    }
}

/// A Radiance scene writer over any byte sink.
pub struct RadWriter<W: Write> {
    out: W,
    buf: Vec<u8>,
    pub counts: PrimCounts,
}

impl<W: Write> RadWriter<W> {
    pub fn new(out: W) -> RadWriter<W> {
        RadWriter {
            out,
            buf: Vec::with_capacity(1 << 12),
            counts: PrimCounts::default(),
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

    fn maybe_flush(&mut self) -> io::Result<()> {
        if self.buf.len() >= 1 << 15 {
            self.flush_buf()?;
        }
        Ok(())
    }

    /// A raw line (comments, `!` commands); `line` has no newline.
    pub fn line(&mut self, line: &str) -> io::Result<()> {
        self.buf.extend_from_slice(line.as_bytes());
        self.buf.push(b'\n');
        self.maybe_flush()
    }

    fn head(&mut self, modifier: &str, typ: &str, id: &[u8], nreal: usize) {
        self.buf.push(b'\n');
        self.buf.extend_from_slice(modifier.as_bytes());
        self.buf.push(b' ');
        self.buf.extend_from_slice(typ.as_bytes());
        self.buf.push(b' ');
        self.buf.extend_from_slice(id);
        self.buf.extend_from_slice(b"\n0\n0\n");
        push_usize(&mut self.buf, nreal);
    }

    fn point(&mut self, p: DVec3) {
        self.buf.extend_from_slice(b"\n\t");
        push_f64(&mut self.buf, p.x);
        self.buf.push(b' ');
        push_f64(&mut self.buf, p.y);
        self.buf.push(b' ');
        push_f64(&mut self.buf, p.z);
    }

    fn reals(&mut self, xs: &[f64]) {
        self.buf.extend_from_slice(b"\n\t");
        for (i, &x) in xs.iter().enumerate() {
            if i > 0 {
                self.buf.push(b' ');
            }
            push_f64(&mut self.buf, x);
        }
    }

    fn end(&mut self) -> io::Result<()> {
        self.buf.push(b'\n');
        self.maybe_flush()
    }

    pub fn polygon(&mut self, modifier: &str, id: &[u8], pts: &[DVec3]) -> io::Result<()> {
        self.head(modifier, "polygon", id, 3 * pts.len());
        for &p in pts {
            self.point(p);
        }
        self.counts.polygon += 1;
        self.end()
    }

    /// A polygon whose `n` points' text `point(k, buf)` appends (`x y z`).
    pub fn polygon_with(
        &mut self,
        modifier: &str,
        id: &[u8],
        n: usize,
        mut point: impl FnMut(usize, &mut Vec<u8>),
    ) -> io::Result<()> {
        self.head(modifier, "polygon", id, 3 * n);
        for k in 0..n {
            self.buf.extend_from_slice(b"\n\t");
            point(k, &mut self.buf);
        }
        self.counts.polygon += 1;
        self.end()
    }

    pub fn sphere(&mut self, modifier: &str, id: &[u8], c: DVec3, r: f64) -> io::Result<()> {
        self.head(modifier, "sphere", id, 4);
        self.buf.push(b' ');
        // genworm writes the four reals on the count's line; so do we.
        push_f64(&mut self.buf, c.x);
        self.buf.push(b' ');
        push_f64(&mut self.buf, c.y);
        self.buf.push(b' ');
        push_f64(&mut self.buf, c.z);
        self.buf.push(b' ');
        push_f64(&mut self.buf, r);
        self.counts.sphere += 1;
        self.end()
    }

    pub fn cylinder(
        &mut self,
        modifier: &str,
        id: &[u8],
        p0: DVec3,
        p1: DVec3,
        r: f64,
    ) -> io::Result<()> {
        self.head(modifier, "cylinder", id, 7);
        self.point(p0);
        self.point(p1);
        self.reals(&[r]);
        self.counts.cylinder += 1;
        self.end()
    }

    pub fn cone(
        &mut self,
        modifier: &str,
        id: &[u8],
        p0: DVec3,
        p1: DVec3,
        r0: f64,
        r1: f64,
    ) -> io::Result<()> {
        self.head(modifier, "cone", id, 8);
        self.point(p0);
        self.point(p1);
        self.reals(&[r0, r1]);
        self.counts.cone += 1;
        self.end()
    }

    pub fn ring(
        &mut self,
        modifier: &str,
        id: &[u8],
        c: DVec3,
        n: DVec3,
        r_in: f64,
        r_out: f64,
    ) -> io::Result<()> {
        self.head(modifier, "ring", id, 8);
        self.point(c);
        self.point(n);
        self.reals(&[r_in, r_out]);
        self.counts.ring += 1;
        self.end()
    }

    /// An inline command line (`!xform ...`); `cmd` has no `!` and no newline.
    pub fn command(&mut self, cmd: &str) -> io::Result<()> {
        self.buf.extend_from_slice(b"\n!");
        self.buf.extend_from_slice(cmd.as_bytes());
        self.buf.push(b'\n');
        self.counts.xform += 1;
        self.maybe_flush()
    }

    /// A modifier alias: `void alias NAME TARGET`.
    pub fn alias(&mut self, name: &str, target: &str) -> io::Result<()> {
        self.buf.extend_from_slice(b"\nvoid alias ");
        self.buf.extend_from_slice(name.as_bytes());
        self.buf.push(b' ');
        self.buf.extend_from_slice(target.as_bytes());
        self.buf.push(b'\n');
        self.maybe_flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_is_radiance_primitive_syntax() {
        let mut w = RadWriter::new(Vec::new());
        w.sphere("m", b"s.1", DVec3::new(1.0, 2.0, 3.0), 0.5)
            .unwrap();
        w.cylinder("m", b"c.2", DVec3::ZERO, DVec3::Z, 0.25)
            .unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(text, "\nm sphere s.1\n0\n0\n4 1 2 3 0.5\n\nm cylinder c.2\n0\n0\n7\n\t0 0 0\n\t0 0 1\n\t0.25\n");
    }
}
