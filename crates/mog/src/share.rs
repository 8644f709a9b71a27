//! `mogshare`: polygons into shared-vertex mesh blocks, and back.
//!
//! A run of hole-free polygons under one material and object becomes one
//! `vertices` table and one `face` per polygon, equal vertices welded (or,
//! with a tolerance, vertices within that distance of an earlier one). Welding
//! never moves a vertex: each weld keeps the first vertex's coordinates, bit
//! for bit, so far coordinates keep every digit; the table lists vertices in
//! first-use order and faces keep their loop order (and so their front), so
//! the output is deterministic. A run ends at any other record (comments
//! included, so they keep their place), which passes through unchanged;
//! polygons with holes pass through too (a face has no holes: triangulate or
//! keyhole them first), as do existing mesh blocks (their table is written
//! again when a new table came between it and its faces).
//!
//! Memory grows with the longest run (the table being built), not with the
//! stream; `max_vertices` bounds it.
//!
//! Unsharing writes every face as a `polygon` of its positions; vertex
//! normals and texture coordinates, which a polygon cannot carry, are lost
//! and counted.

use crate::context::Context;
use crate::error::{Error, ReadError};
use crate::record::*;
use crate::stream::RecordSink;
use glam::DVec3;
use std::collections::HashMap;

/// Settings of [`share`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShareOptions {
    /// Weld vertices closer than this (stream units); 0 welds equal ones only.
    pub tolerance: f64,
    /// Start a new table when one reaches this many vertices (0: no limit).
    pub max_vertices: usize,
}

impl Default for ShareOptions {
    fn default() -> Self {
        ShareOptions {
            tolerance: 0.0,
            max_vertices: 0,
        }
    }
}

/// What a run changed, for the binary's report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ShareStats {
    /// Hole-free polygons read.
    pub polygons_in: u64,
    /// Their vertices.
    pub vertices_in: u64,
    /// Vertices in the tables written.
    pub vertices_out: u64,
    /// Tables written.
    pub tables: u64,
    /// Polygons that welding left with fewer than 3 distinct vertices: dropped.
    pub collapsed: u64,
    /// Polygons with holes passed through unchanged.
    pub with_holes: u64,
    /// Faces whose normals or texture coordinates `--unshare` dropped.
    pub attributes_lost: u64,
}

/// The welding table of one run.
struct Table {
    positions: Vec<DVec3>,
    /// Each face with the location of the polygon it was.
    faces: Vec<(Loc, Face)>,
    /// Where the run started: the table's location.
    loc: Option<Loc>,
    exact: HashMap<[u64; 3], u32>,
    grid: HashMap<[i64; 3], Vec<u32>>,
    tol: f64,
}

fn key(p: DVec3) -> [u64; 3] {
    // +0.0 and -0.0 are the same point.
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

impl Table {
    fn new(tol: f64) -> Table {
        Table {
            positions: Vec::new(),
            faces: Vec::new(),
            loc: None,
            exact: HashMap::new(),
            grid: HashMap::new(),
            tol,
        }
    }

    fn cell(&self, p: DVec3) -> [i64; 3] {
        let c = (p / self.tol).floor();
        [c.x as i64, c.y as i64, c.z as i64]
    }

    fn index(&mut self, p: DVec3) -> u32 {
        if let Some(&i) = self.exact.get(&key(p)) {
            return i;
        }
        if self.tol > 0.0 {
            let c = self.cell(p);
            let mut best: Option<(f64, u32)> = None;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        if let Some(v) = self.grid.get(&[
                            c[0].saturating_add(dx),
                            c[1].saturating_add(dy),
                            c[2].saturating_add(dz),
                        ]) {
                            for &i in v {
                                let d = (self.positions[i as usize] - p).length();
                                // Ties go to the earlier vertex: deterministic.
                                if d <= self.tol
                                    && best.is_none_or(|(bd, bi)| d < bd || (d == bd && i < bi))
                                {
                                    best = Some((d, i));
                                }
                            }
                        }
                    }
                }
            }
            if let Some((_, i)) = best {
                self.exact.insert(key(p), i);
                return i;
            }
        }
        let i = self.positions.len() as u32;
        self.positions.push(p);
        self.exact.insert(key(p), i);
        if self.tol > 0.0 {
            let c = self.cell(p);
            self.grid.entry(c).or_default().push(i);
        }
        i
    }

    /// Adds a loop as a face; false when welding collapsed it.
    fn add(&mut self, pts: &[DVec3], loc: &Loc) -> bool {
        let mut idx: Vec<u32> = Vec::with_capacity(pts.len());
        for &p in pts {
            let i = self.index(p);
            if idx.last() != Some(&i) {
                idx.push(i);
            }
        }
        while idx.len() > 1 && idx.first() == idx.last() {
            idx.pop();
        }
        let mut distinct = idx.clone();
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() < 3 {
            return false;
        }
        if self.loc.is_none() {
            self.loc = Some(loc.clone());
        }
        self.faces.push((loc.clone(), Face { indices: idx }));
        true
    }

    /// Writes the table and its faces, if any; true when it wrote a table.
    fn flush<S: RecordSink + ?Sized>(
        &mut self,
        w: &mut S,
        loc: &Loc,
        st: &mut ShareStats,
    ) -> Result<bool, Error> {
        if self.faces.is_empty() {
            *self = Table::new(self.tol);
            return Ok(false);
        }
        st.tables += 1;
        st.vertices_out += self.positions.len() as u64;
        w.put(Located {
            loc: self.loc.take().unwrap_or_else(|| loc.clone()),
            record: Record::Vertices(Vertices {
                positions: std::mem::take(&mut self.positions),
                normals: None,
                uvs: None,
            }),
        })?;
        for (loc, f) in self.faces.drain(..) {
            w.put(Located {
                loc,
                record: Record::Face(f),
            })?;
        }
        *self = Table::new(self.tol);
        Ok(true)
    }
}

/// Rewrites polygons as mesh blocks (see the module docs). Each face keeps
/// its polygon's location, each table the location of its first polygon.
pub fn share<I, S>(source: I, w: &mut S, opts: &ShareOptions) -> Result<ShareStats, Error>
where
    I: IntoIterator<Item = Result<Located, ReadError>>,
    S: RecordSink + ?Sized,
{
    let mut st = ShareStats::default();
    let mut table = Table::new(opts.tolerance);
    // The input's own vertex table, and whether the output's current table
    // is still it: a table this filter writes replaces it for the reader, so
    // the input's faces after one need their table written again.
    let mut input_table: Option<Located> = None;
    let mut output_has_it = false;
    let mut outer: Option<(Option<Located>, bool)> = None;
    let mut last = Loc::generated();
    for r in source {
        let rec = r?;
        if let Record::Polygon(p) = &rec.record {
            if p.holes.is_empty() {
                st.polygons_in += 1;
                st.vertices_in += p.outer.len() as u64;
                if opts.max_vertices > 0
                    && table.positions.len() + p.outer.len() > opts.max_vertices
                    && table.flush(w, &rec.loc, &mut st)?
                {
                    output_has_it = false;
                }
                if !table.add(&p.outer, &rec.loc) {
                    st.collapsed += 1;
                }
                last = rec.loc;
                continue;
            }
            st.with_holes += 1;
        }
        if table.flush(w, &rec.loc, &mut st)? {
            output_has_it = false;
        }
        match &rec.record {
            Record::Vertices(_) => {
                input_table = Some(rec.clone());
                output_has_it = true;
            }
            Record::Face(_) if !output_has_it => {
                if let Some(v) = &input_table {
                    w.put(v.clone())?;
                    output_has_it = true;
                }
            }
            // Tables are local to a definition.
            Record::Define(_) => {
                outer = Some((
                    input_table.take(),
                    std::mem::replace(&mut output_has_it, false),
                ))
            }
            Record::EndDef => (input_table, output_has_it) = outer.take().unwrap_or((None, false)),
            _ => {}
        }
        last = rec.loc.clone();
        w.put(rec)?;
    }
    table.flush(w, &last, &mut st)?;
    w.finish()?;
    Ok(st)
}

/// Writes every mesh face as a polygon (keeping the face's location);
/// drops the vertex tables.
pub fn unshare<I, S>(source: I, w: &mut S) -> Result<ShareStats, Error>
where
    I: IntoIterator<Item = Result<Located, ReadError>>,
    S: RecordSink + ?Sized,
{
    let mut st = ShareStats::default();
    let mut ctx = Context::new();
    for r in source {
        let rec = r?;
        ctx.update(&rec.record);
        match &rec.record {
            Record::Vertices(v) => st.vertices_in += v.positions.len() as u64,
            Record::Face(f) => {
                let outer = ctx.face_positions(f).map_err(|message| Error::Invalid {
                    loc: rec.loc.clone(),
                    message,
                })?;
                if ctx
                    .vertices()
                    .is_some_and(|v| v.normals.is_some() || v.uvs.is_some())
                {
                    st.attributes_lost += 1;
                }
                st.polygons_in += 1;
                w.put(Located {
                    loc: rec.loc,
                    record: Record::Polygon(Polygon {
                        outer,
                        holes: Vec::new(),
                    }),
                })?;
            }
            _ => w.put(rec)?,
        }
    }
    w.finish()?;
    Ok(st)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::read::Reader;
    use crate::write::Writer;

    fn run(text: &str, opts: ShareOptions) -> String {
        let mut w = Writer::new(Vec::new(), "# t").unwrap();
        share(Reader::new(text.as_bytes(), "t"), &mut w, &opts).unwrap();
        String::from_utf8(w.into_inner()).unwrap()
    }

    #[test]
    fn two_triangles_share_an_edge() {
        let t = "mog 1\npolygon 3\n0 0 0\n1 0 0\n1 1 0\npolygon 3\n0 0 0\n1 1 0\n-0 1 0\n";
        assert_eq!(
            run(t, ShareOptions::default()),
            "mog 1\n# t\nvertices 4\n0 0 0\n1 0 0\n1 1 0\n-0 1 0\nface 0 1 2\nface 0 2 3\n"
        );
    }

    #[test]
    fn input_faces_keep_their_table_across_a_new_one() {
        let t = "mog 1\nvertices 3\n0 0 0\n1 0 0\n0 1 0\nface 0 1 2\npolygon 3\n5 5 5\n6 5 5\n5 6 5\nface 2 1 0\n";
        let out = run(t, ShareOptions::default());
        assert_eq!(
            out,
            "mog 1\n# t\nvertices 3\n0 0 0\n1 0 0\n0 1 0\nface 0 1 2\nvertices 3\n5 5 5\n6 5 5\n5 6 5\nface 0 1 2\n\
             vertices 3\n0 0 0\n1 0 0\n0 1 0\nface 2 1 0\n"
        );
    }

    #[test]
    fn tolerance_welds_to_the_first_vertex_and_drops_collapsed_faces() {
        let t = "mog 1\npolygon 3\n0 0 0\n1 0 0\n1 1 0\npolygon 3\n0.0001 0 0\n1 1.00005 0\n0 1 0\npolygon 3\n0 0 0\n0.00001 0 0\n1 0 0\n";
        let out = run(
            t,
            ShareOptions {
                tolerance: 0.001,
                max_vertices: 0,
            },
        );
        assert_eq!(
            out,
            "mog 1\n# t\nvertices 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\nface 0 1 2\nface 0 2 3\n"
        );
    }
}
