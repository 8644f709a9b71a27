//! The streaming bodies of `mogpunch` and `mogtri`, as library functions
//! over a record source and a [`RecordSink`], so an exporter can run them in
//! memory without spawning a process (see [`crate::stream`]).
//!
//! Both read records one at a time and write each at once: memory holds one
//! record and the current vertex table (which `face` records need), never
//! the stream. Every record they do not work on passes through unchanged,
//! comments included, in order. A face that cannot be processed stops the
//! run with a located error naming the record's object; legal but lossy
//! input (a zero-area polygon or face) goes to the caller's warning sink.

use crate::context::Context;
use crate::error::{Error, ReadError, WarnSink, Warning};
use crate::geom::{self, keyhole, triangulate_indices, FaceError};
use crate::record::*;
use crate::stream::RecordSink;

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

fn face_error(loc: &Loc, what: &'static str, ctx: &Context, error: FaceError) -> Error {
    Error::Face {
        loc: loc.clone(),
        what,
        object: ctx.object().to_string(),
        error: Box::new(error),
    }
}

fn zero_area(loc: &Loc, what: &str, ctx: &Context, warn: WarnSink) -> Result<(), Error> {
    let message = if ctx.object().is_empty() {
        format!("{what} has zero area")
    } else {
        format!("{what} in object '{}' has zero area", ctx.object())
    };
    let w = Warning {
        loc: loc.clone(),
        kind: "zero-area",
        message,
    };
    warn(&w).map_err(|()| Error::Refused(w))
}

/// `mogpunch`: checks each polygon's loops, assigns holes, winds outer loops
/// anticlockwise and holes clockwise ([`geom::punch()`]); an island inside a
/// hole becomes a polygon of its own. With `keyhole_faces`, each polygon with
/// holes is written as one loop joined to its holes by zero-width bridges
/// ([`geom::keyhole()`]). Zero-area polygons pass through with a warning.
/// Every record made keeps the location of the polygon it came from.
pub fn punch<I, S>(
    source: I,
    out: &mut S,
    keyhole_faces: bool,
    warn: WarnSink,
) -> Result<Counts, Error>
where
    I: IntoIterator<Item = Result<Located, ReadError>>,
    S: RecordSink + ?Sized,
{
    let mut ctx = Context::new();
    let mut n = Counts::default();
    for r in source {
        let rec = r?;
        ctx.update(&rec.record);
        let Record::Polygon(p) = &rec.record else {
            out.put(rec)?;
            continue;
        };
        n.faces_in += 1;
        let polys = match geom::punch(p) {
            Ok(v) => v,
            Err(FaceError::ZeroArea) => {
                n.zero_area += 1;
                zero_area(&rec.loc, "polygon", &ctx, warn)?;
                out.put(rec)?;
                n.faces_out += 1;
                continue;
            }
            Err(e) => return Err(face_error(&rec.loc, "polygon", &ctx, e)),
        };
        for q in polys {
            let q = if keyhole_faces && !q.holes.is_empty() {
                let ring = keyhole(&q).map_err(|e| face_error(&rec.loc, "polygon", &ctx, e))?;
                Polygon {
                    outer: ring,
                    holes: Vec::new(),
                }
            } else {
                q
            };
            out.put_at(&rec.loc, Record::Polygon(q))?;
            n.faces_out += 1;
        }
    }
    out.finish()?;
    Ok(n)
}

/// `mogtri`: writes each polygon as triangles (3-vertex polygons, input
/// vertices only, [`geom::triangulate()`]) and each mesh `face` of more than
/// three vertices as 3-index faces of the same vertex table. Triangles
/// pass through as written; zero-area polygons and faces are dropped with a
/// warning. Every triangle keeps the location of the face it came from.
pub fn triangulate<I, S>(source: I, out: &mut S, warn: WarnSink) -> Result<Counts, Error>
where
    I: IntoIterator<Item = Result<Located, ReadError>>,
    S: RecordSink + ?Sized,
{
    let mut ctx = Context::new();
    let mut n = Counts::default();
    for r in source {
        let rec = r?;
        ctx.update(&rec.record);
        match &rec.record {
            Record::Polygon(p) => {
                n.faces_in += 1;
                match triangulate_indices(p) {
                    // A triangle stays as it was written (its first vertex first).
                    Ok(tris) if tris.len() == 1 && p.holes.is_empty() && p.outer.len() == 3 => {
                        out.put(rec)?;
                        n.faces_out += 1;
                    }
                    Ok(tris) => {
                        let all: Vec<glam::DVec3> = p
                            .outer
                            .iter()
                            .chain(p.holes.iter().flatten())
                            .copied()
                            .collect();
                        for [a, b, c] in tris {
                            let t = Polygon {
                                outer: vec![all[a], all[b], all[c]],
                                holes: Vec::new(),
                            };
                            out.put_at(&rec.loc, Record::Polygon(t))?;
                            n.faces_out += 1;
                        }
                    }
                    Err(FaceError::ZeroArea) => {
                        n.zero_area += 1;
                        zero_area(&rec.loc, "polygon", &ctx, warn)?;
                    }
                    Err(e) => return Err(face_error(&rec.loc, "polygon", &ctx, e)),
                }
            }
            Record::Face(f) => {
                n.faces_in += 1;
                let pos = ctx
                    .face_positions(f)
                    .map_err(|m| face_invalid(&rec.loc, &ctx, m))?;
                match triangulate_indices(&Polygon {
                    outer: pos,
                    holes: Vec::new(),
                }) {
                    Ok(tris) if tris.len() == 1 && f.indices.len() == 3 => {
                        out.put(rec)?;
                        n.faces_out += 1;
                    }
                    Ok(tris) => {
                        for [a, b, c] in tris {
                            let t = Face {
                                indices: vec![f.indices[a], f.indices[b], f.indices[c]],
                            };
                            out.put_at(&rec.loc, Record::Face(t))?;
                            n.faces_out += 1;
                        }
                    }
                    Err(FaceError::ZeroArea) => {
                        n.zero_area += 1;
                        zero_area(&rec.loc, "face", &ctx, warn)?;
                    }
                    Err(e) => return Err(face_error(&rec.loc, "face", &ctx, e)),
                }
            }
            _ => out.put(rec)?,
        }
    }
    out.finish()?;
    Ok(n)
}

/// A face whose indices do not fit its table.
fn face_invalid(loc: &Loc, ctx: &Context, m: String) -> Error {
    let message = if ctx.object().is_empty() {
        format!("face: {m}")
    } else {
        format!("face in object '{}': {m}", ctx.object())
    };
    Error::Invalid {
        loc: loc.clone(),
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::read::Reader;
    use crate::write::Writer;

    type Stage = dyn Fn(Reader<&[u8]>, &mut Writer<Vec<u8>>, WarnSink) -> Result<Counts, Error>;

    fn run(f: &Stage, text: &str) -> (String, Vec<String>, Result<Counts, Error>) {
        let mut w = Writer::new(Vec::new(), "# test").unwrap();
        let mut warnings = Vec::new();
        let res = f(
            Reader::new(text.as_bytes(), "t.mog"),
            &mut w,
            &mut |m: &Warning| {
                warnings.push(m.to_string());
                Ok(())
            },
        );
        (String::from_utf8(w.into_inner()).unwrap(), warnings, res)
    }

    const SQUARE_WITH_HOLE: &str = "mog 1\n# upstream\nobject wall\npolygon 4\n0 0 0\n4 0 0\n4 4 0\n0 4 0\nhole 4\n1 1 0\n2 1 0\n2 2 0\n1 2 0\n";

    #[test]
    fn punch_rewinds_holes_and_keeps_comments() {
        let (out, w, res) = run(&|r, o, s| punch(r, o, false, s), SQUARE_WITH_HOLE);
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
        let (out, _, res) = run(&|r, o, s| triangulate(r, o, s), text);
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
        let (_, _, res) = run(&|r, o, s| triangulate(r, o, s), text);
        assert_eq!(
            res.unwrap_err().to_string(),
            "t.mog:3:1: polygon in object 'roof': hole 1 lies outside its face"
        );
        let (_, w, res) = run(
            &|r, o, s| triangulate(r, o, s),
            "mog 1\npolygon 3\n0 0 0\n1 1 1\n2 2 2\n",
        );
        assert_eq!(res.unwrap().zero_area, 1);
        assert_eq!(w, vec!["t.mog:2:1: polygon has zero area".to_string()]);
    }
}
