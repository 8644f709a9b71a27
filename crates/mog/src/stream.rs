//! Record sources and sinks: how the stages pass typed records, in memory
//! or as text.
//!
//! A *source* is any `IntoIterator<Item = Result<Located, ReadError>>`: the
//! text [`Reader`](crate::read::Reader), a `Vec<Located>` made in memory
//! (through [`from_records`] or [`located`]), or another stage's output.
//! A *sink* is a [`RecordSink`]: the text [`Writer`] (which checks the
//! grammar and prints), a `Vec<Located>` (which keeps every record with
//! its location, for the next stage in memory) or a `Vec<Record>`.
//! Every filter of the toolchain ([`crate::filter`], [`crate::share`]) takes
//! a source and a sink, so the same code runs in a pipe of processes and
//! inside a CAD exporter:
//!
//! ```
//! use mog::stream::{located, RecordSink};
//! use mog::{Polygon, Record};
//! use glam::DVec3;
//!
//! let l = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)];
//! let square = Polygon {
//!     outer: l.iter().map(|&(x, y)| DVec3::new(x, y, 0.0)).collect(),
//!     holes: vec![],
//! };
//! let mut tris: Vec<mog::Located> = Vec::new();
//! let counts = mog::filter::triangulate(
//!     located("plan", [Record::Polygon(square)]),
//!     &mut tris,
//!     &mut |_| Ok(()),
//! )?;
//! assert_eq!((counts.faces_in, counts.faces_out), (1, 4));
//! // Each triangle keeps the location of the polygon it came from.
//! assert_eq!(tris[3].loc.to_string(), "plan:1:1");
//! # Ok::<(), mog::error::Error>(())
//! ```

use crate::error::ReadError;
use crate::record::{Loc, Located, Record};
use crate::write::Writer;
use std::io::{self, Write};
use std::sync::Arc;

/// Where a stage puts the records it makes, in order.
pub trait RecordSink {
    /// Takes the next record (with the location of the input it came from).
    fn put(&mut self, rec: Located) -> io::Result<()>;

    /// Takes a record made from the one at `loc` (a triangle of a polygon):
    /// the same as [`RecordSink::put`], but a sink that keeps no locations
    /// (the text writer) does not copy it.
    fn put_at(&mut self, loc: &Loc, record: Record) -> io::Result<()> {
        self.put(Located {
            loc: loc.clone(),
            record,
        })
    }

    /// Ends the stream: checks it is complete and flushes. A stage calls
    /// it once, after the last record.
    fn finish(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Text out: each record is checked against the grammar and printed.
impl<W: Write> RecordSink for Writer<W> {
    fn put(&mut self, rec: Located) -> io::Result<()> {
        self.write(&rec.record)
    }

    fn put_at(&mut self, _loc: &Loc, record: Record) -> io::Result<()> {
        self.write(&record)
    }

    fn finish(&mut self) -> io::Result<()> {
        Writer::finish(self)
    }
}

/// In memory, with locations: the source of the next stage.
impl RecordSink for Vec<Located> {
    fn put(&mut self, rec: Located) -> io::Result<()> {
        self.push(rec);
        Ok(())
    }
}

/// In memory, records only.
impl RecordSink for Vec<Record> {
    fn put(&mut self, rec: Located) -> io::Result<()> {
        self.push(rec.record);
        Ok(())
    }
}

impl<S: RecordSink + ?Sized> RecordSink for &mut S {
    fn put(&mut self, rec: Located) -> io::Result<()> {
        (**self).put(rec)
    }

    fn put_at(&mut self, loc: &Loc, record: Record) -> io::Result<()> {
        (**self).put_at(loc, record)
    }

    fn finish(&mut self) -> io::Result<()> {
        (**self).finish()
    }
}

/// Located records (e.g. a stage's `Vec<Located>` output) as a source.
pub fn from_records<I>(records: I) -> impl Iterator<Item = Result<Located, ReadError>>
where
    I: IntoIterator<Item = Located>,
{
    records.into_iter().map(Ok)
}

/// Records made in code as a source: record `i` (from 0) is located at
/// `name:i+1:1`, so an error names the record that caused it.
pub fn located<I>(name: &str, records: I) -> impl Iterator<Item = Result<Located, ReadError>>
where
    I: IntoIterator<Item = Record>,
{
    let file: Arc<str> = Arc::from(name);
    records.into_iter().enumerate().map(move |(i, record)| {
        Ok(Located {
            loc: Loc {
                file: file.clone(),
                line: u32::try_from(i + 1).unwrap_or(u32::MAX),
                col: 1,
            },
            record,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Sphere;
    use glam::DVec3;

    #[test]
    fn writer_sink_prints_and_vec_sink_keeps_locations() {
        let s = Record::Sphere(Sphere {
            centre: DVec3::ZERO,
            radius: 1.0,
        });
        let recs: Vec<Located> = located("mem", [Record::Material("m".into()), s.clone()])
            .collect::<Result<_, _>>()
            .unwrap();
        let mut w = Writer::new(Vec::new(), "# t").unwrap();
        let mut v: Vec<Located> = Vec::new();
        for r in &recs {
            w.put(r.clone()).unwrap();
            v.put(r.clone()).unwrap();
        }
        RecordSink::finish(&mut w).unwrap();
        assert_eq!(
            String::from_utf8(w.into_inner()).unwrap(),
            "mog 1\n# t\nmaterial m\nsphere 0 0 0 1\n"
        );
        assert_eq!(v[1].loc.to_string(), "mem:2:1");
        assert_eq!(v[1].record, s);
    }

    #[test]
    fn the_writer_sink_refuses_what_the_reader_would() {
        let mut w = Writer::new(Vec::new(), "# t").unwrap();
        let face = Located {
            loc: Loc::generated(),
            record: Record::Face(crate::Face {
                indices: vec![0, 1, 2],
            }),
        };
        let e = w.put(face).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
    }
}
