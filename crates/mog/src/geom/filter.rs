//! The streaming bodies of `mogpunch` and `mogtri`, as library functions so
//! an exporter can run them without spawning a process.
//!
//! Both read records one at a time and write each at once: memory holds one
//! record and the current vertex table (which `face` records need), never
//! the stream. Every record they do not work on passes through unchanged,
//! comments included, in order. A face that cannot be processed stops the
//! run with a located error naming the record's object; legal but lossy
//! input (a zero-area polygon or face) goes to the caller's warning sink.

use super::punch::FaceError;
use super::{keyhole, punch, triangulate_indices};
use crate::context::Context;
use crate::error::Error;
use crate::read::Reader;
use crate::record::*;
use crate::write::Writer;
use std::io::{BufRead, Write};

/// Receives a warning as (kind, message); kinds are short stable keys such
/// as `zero-area`, messages carry `file:line:col: `. Returning `Err` (e.g.
/// under `--strict`) stops the run with that message.
pub type WarnSink<'a> = &'a mut dyn FnMut(&str, &str) -> Result<(), String>;

/// What a run did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Polygon and face records read.
    pub faces_in: u64,
    /// Polygon and face records written in their place.
    pub faces_out: u64,
    /// Zero-area faces: passed through by punch, dropped by triangulate.
    pub zero_area: u64,
}

/// `file:line:col: polygon in object 'name'` (or without the object part
/// before the first `object` record).
fn subject(loc: &Loc, kind: &str, ctx: &Context) -> String {
    if ctx.object().is_empty() {
        format!("{loc}: {kind}")
    } else {
        format!("{loc}: {kind} in object '{}'", ctx.object())
    }
}

fn face_error(loc: &Loc, kind: &str, ctx: &Context, e: &FaceError) -> Error {
    Error::Invalid(format!("{}: {e}", subject(loc, kind, ctx)))
}

fn write_err(e: std::io::Error) -> Error {
    Error::Io(e)
}

/// `mogpunch`: checks each polygon's loops, assigns holes, winds outer loops
/// anticlockwise and holes clockwise ([`super::punch()`]); an island inside a
/// hole becomes a polygon of its own. With `keyhole`, each polygon with
/// holes is written as one loop joined to its holes by zero-width bridges
/// ([`super::keyhole()`]). Zero-area polygons pass through with a warning.
pub fn punch_stream<R: BufRead, W: Write>(
    reader: Reader<R>,
    out: &mut Writer<W>,
    keyhole_faces: bool,
    warn: WarnSink,
) -> Result<Counts, Error> {
    let mut ctx = Context::new();
    let mut n = Counts::default();
    for r in reader {
        let Located { loc, record } = r?;
        ctx.update(&record);
        let Record::Polygon(p) = &record else {
            out.write(&record).map_err(write_err)?;
            continue;
        };
        n.faces_in += 1;
        let polys = match punch(p) {
            Ok(v) => v,
            Err(FaceError::ZeroArea) => {
                n.zero_area += 1;
                warn(
                    "zero-area",
                    &format!("{} has zero area", subject(&loc, "polygon", &ctx)),
                )
                .map_err(Error::Invalid)?;
                out.write(&record).map_err(write_err)?;
                n.faces_out += 1;
                continue;
            }
            Err(e) => return Err(face_error(&loc, "polygon", &ctx, &e)),
        };
        for q in polys {
            let q = if keyhole_faces && !q.holes.is_empty() {
                let ring = keyhole(&q).map_err(|e| face_error(&loc, "polygon", &ctx, &e))?;
                Polygon {
                    outer: ring,
                    holes: Vec::new(),
                }
            } else {
                q
            };
            out.write(&Record::Polygon(q)).map_err(write_err)?;
            n.faces_out += 1;
        }
    }
    out.finish().map_err(write_err)?;
    Ok(n)
}

/// `mogtri`: writes each polygon as triangles (3-vertex polygons, input
/// vertices only, [`super::triangulate()`]) and each mesh `face` of more than
/// three vertices as 3-index faces of the same vertex table. Triangles
/// pass through as written; zero-area polygons and faces are dropped with a
/// warning.
pub fn triangulate_stream<R: BufRead, W: Write>(
    reader: Reader<R>,
    out: &mut Writer<W>,
    warn: WarnSink,
) -> Result<Counts, Error> {
    let mut ctx = Context::new();
    let mut n = Counts::default();
    for r in reader {
        let Located { loc, record } = r?;
        ctx.update(&record);
        match &record {
            Record::Polygon(p) => {
                n.faces_in += 1;
                let all: Vec<glam::DVec3> = p
                    .outer
                    .iter()
                    .chain(p.holes.iter().flatten())
                    .copied()
                    .collect();
                match triangulate_indices(p) {
                    // A triangle stays as it was written (its first vertex first).
                    Ok(tris) if tris.len() == 1 && all.len() == 3 => {
                        out.write(&record).map_err(write_err)?;
                        n.faces_out += 1;
                    }
                    Ok(tris) => {
                        for [a, b, c] in tris {
                            let t = Polygon {
                                outer: vec![all[a], all[b], all[c]],
                                holes: Vec::new(),
                            };
                            out.write(&Record::Polygon(t)).map_err(write_err)?;
                            n.faces_out += 1;
                        }
                    }
                    Err(FaceError::ZeroArea) => {
                        n.zero_area += 1;
                        warn(
                            "zero-area",
                            &format!("{} has zero area", subject(&loc, "polygon", &ctx)),
                        )
                        .map_err(Error::Invalid)?;
                    }
                    Err(e) => return Err(face_error(&loc, "polygon", &ctx, &e)),
                }
            }
            Record::Face(f) => {
                n.faces_in += 1;
                let pos = ctx
                    .face_positions(f)
                    .map_err(|m| Error::Invalid(format!("{}: {m}", subject(&loc, "face", &ctx))))?;
                match triangulate_indices(&Polygon {
                    outer: pos,
                    holes: Vec::new(),
                }) {
                    Ok(tris) if tris.len() == 1 && f.indices.len() == 3 => {
                        out.write(&record).map_err(write_err)?;
                        n.faces_out += 1;
                    }
                    Ok(tris) => {
                        for [a, b, c] in tris {
                            let t = Face {
                                indices: vec![f.indices[a], f.indices[b], f.indices[c]],
                            };
                            out.write(&Record::Face(t)).map_err(write_err)?;
                            n.faces_out += 1;
                        }
                    }
                    Err(FaceError::ZeroArea) => {
                        n.zero_area += 1;
                        warn(
                            "zero-area",
                            &format!("{} has zero area", subject(&loc, "face", &ctx)),
                        )
                        .map_err(Error::Invalid)?;
                    }
                    Err(e) => return Err(face_error(&loc, "face", &ctx, &e)),
                }
            }
            _ => out.write(&record).map_err(write_err)?,
        }
    }
    out.finish().map_err(write_err)?;
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(
        f: impl Fn(Reader<&[u8]>, &mut Writer<Vec<u8>>, WarnSink) -> Result<Counts, Error>,
        text: &str,
    ) -> (String, Vec<String>, Result<Counts, Error>) {
        let mut w = Writer::new(Vec::new(), "# test").unwrap();
        let mut warnings = Vec::new();
        let res = f(
            Reader::new(text.as_bytes(), "t.mog"),
            &mut w,
            &mut |_, m| {
                warnings.push(m.to_string());
                Ok(())
            },
        );
        (String::from_utf8(w.into_inner()).unwrap(), warnings, res)
    }

    const SQUARE_WITH_HOLE: &str = "mog 1\n# upstream\nobject wall\npolygon 4\n0 0 0\n4 0 0\n4 4 0\n0 4 0\nhole 4\n1 1 0\n2 1 0\n2 2 0\n1 2 0\n";

    #[test]
    fn punch_rewinds_holes_and_keeps_comments() {
        let (out, w, res) = run(|r, o, s| punch_stream(r, o, false, s), SQUARE_WITH_HOLE);
        assert_eq!(
            res.unwrap(),
            Counts {
                faces_in: 1,
                faces_out: 1,
                zero_area: 0
            }
        );
        assert!(w.is_empty());
        assert_eq!(
            out,
            "mog 1\n# test\n# upstream\nobject wall\npolygon 4\n0 0 0\n4 0 0\n4 4 0\n0 4 0\nhole 4\n1 1 0\n1 2 0\n2 2 0\n2 1 0\n"
        );
    }

    #[test]
    fn triangulate_faces_of_a_mesh_by_index() {
        let text =
            "mog 1\nvertices 5\n0 0 0\n2 0 0\n2 2 0\n1 3 0\n0 2 0\nface 0 1 2 3 4\nface 0 1 2\n";
        let (out, _, res) = run(|r, o, s| triangulate_stream(r, o, s), text);
        assert_eq!(
            res.unwrap(),
            Counts {
                faces_in: 2,
                faces_out: 4,
                zero_area: 0
            }
        );
        let faces: Vec<&str> = out.lines().filter(|l| l.starts_with("face")).collect();
        assert_eq!(faces.len(), 4);
        assert_eq!(faces[3], "face 0 1 2");
    }

    #[test]
    fn errors_name_place_and_object() {
        let text =
            "mog 1\nobject roof\npolygon 3\n0 0 0\n1 0 0\n0 1 0\nhole 3\n5 5 0\n6 5 0\n5 6 0\n";
        let (_, _, res) = run(|r, o, s| triangulate_stream(r, o, s), text);
        assert_eq!(
            res.unwrap_err().to_string(),
            "t.mog:3:1: polygon in object 'roof': hole 1 lies outside its face"
        );
        let (_, w, res) = run(
            |r, o, s| triangulate_stream(r, o, s),
            "mog 1\npolygon 3\n0 0 0\n1 1 1\n2 2 2\n",
        );
        assert_eq!(res.unwrap().zero_area, 1);
        assert_eq!(w, vec!["t.mog:2:1: polygon has zero area".to_string()]);
    }
}
