//! MOG ("My Own Geometry"): the neutral, readable text geometry format of the
//! toolchain (thesis §5.2.1), and the library every MOG tool is built on. The
//! format is specified in `docs/formats/mog.md`.
//!
//! The API in one paragraph: [`record`] holds the typed records ([`Record`],
//! [`Polygon`], [`Sphere`], ..., [`Located`] = record + [`Loc`]);
//! [`read::Reader::new(input, file_name)`](read::Reader) is a streaming
//! iterator of `Result<Located, ReadError>` that checks `mog 1` at 1:1 and
//! holds only the current record; [`ReadError`] prints as
//! `file:line:col: message`; [`write::Writer::new(out, "# provenance")`](write::Writer)
//! writes `mog 1`, the provenance line, then each record with
//! [`write()`](write::Writer::write) (numbers by [`write::fmt_f64`], shortest
//! round-trip) and refuses anything the reader would refuse;
//! [`context::Context`] follows a stream record by record (header, material,
//! object, vertex table: `ctx.update(&rec)`, `ctx.material()`,
//! `ctx.face_positions(&face)`); [`scene::Scene::read(reader)`](scene::Scene::read)
//! loads a whole stream with definitions and instances, and
//! [`Scene::expand_instances`](scene::Scene::expand_instances) places them
//! ([`scene::Flatten`] does the same while streaming, keeping only the
//! definitions); [`measure`] gives exact extents and areas; [`geom`] the
//! shared face geometry (normals, planarity as Radiance judges it, punching,
//! triangulation, transforms), pure geometry that knows no file format.
//!
//! The stages pass typed records ([`stream`]): a source is any iterator of
//! `Result<Located, ReadError>` (the text reader, or records in memory), a
//! sink is a [`stream::RecordSink`] (the text writer, or a `Vec`). The
//! filters' work lives here, over that interface, so a CAD exporter can
//! chain them in memory without spawning a process: [`filter::punch`]
//! (`mogpunch`), [`filter::triangulate`] (`mogtri`), [`share`] (`mogshare`),
//! [`split`] (`mogsplit`), [`info`] (`moginfo`), [`check`] (`mogcheck`). The
//! binaries in `src/bin/` (feature `cli`, on by default) only parse
//! arguments, wrap the stage in the text reader and writer and map errors to
//! exit codes. Errors of a stage are [`error::Error`], an enum whose
//! variants carry their location as data.
//!
//! A CAD exporter writes MOG like this:
//!
//! ```
//! use glam::DVec3;
//! use mog::write::Writer;
//! use mog::{Cylinder, Polygon, Record, Sphere, Units};
//!
//! let mut w = Writer::new(Vec::new(), "# myexporter 1.0 house.cad")?;
//! w.write(&Record::Units(Units::Millimetre))?;
//! w.write(&Record::Material("00001".into()))?;
//! w.write(&Record::Object("floor".into()))?;
//! w.write(&Record::Polygon(Polygon {
//!     outer: vec![
//!         DVec3::new(0.0, 0.0, 0.0),
//!         DVec3::new(4000.0, 0.0, 0.0),
//!         DVec3::new(4000.0, 3000.0, 0.0),
//!         DVec3::new(0.0, 3000.0, 0.0),
//!     ],
//!     holes: vec![],
//! }))?;
//! w.write(&Record::Material("00002".into()))?;
//! w.write(&Record::Object("lamp".into()))?;
//! w.write(&Record::Cylinder(Cylinder {
//!     p0: DVec3::new(2000.0, 1500.0, 2400.0),
//!     p1: DVec3::new(2000.0, 1500.0, 2200.0),
//!     radius: 10.0,
//!     capped: false,
//! }))?;
//! w.write(&Record::Sphere(Sphere { centre: DVec3::new(2000.0, 1500.0, 2100.0), radius: 100.0 }))?;
//! w.finish()?;
//! let text = String::from_utf8(w.into_inner()).unwrap();
//! assert_eq!(
//!     text,
//!     "mog 1\n# myexporter 1.0 house.cad\nunits mm\nmaterial 00001\nobject floor\n\
//!      polygon 4\n0 0 0\n4000 0 0\n4000 3000 0\n0 3000 0\n\
//!      material 00002\nobject lamp\ncylinder 2000 1500 2400 2000 1500 2200 10\n\
//!      sphere 2000 1500 2100 100\n"
//! );
//!
//! // Reading it back gives the same records, each with its location.
//! let back: Vec<_> = mog::read::Reader::new(text.as_bytes(), "house.mog").collect::<Result<_, _>>()?;
//! assert_eq!(back[0].record, Record::Comment(" myexporter 1.0 house.cad".into()));
//! assert_eq!(back.last().unwrap().loc.to_string(), "house.mog:14:1");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod check;
pub mod context;
pub mod error;
pub mod filter;
pub mod geom;
mod grammar;
pub mod import;
pub mod info;
pub mod measure;
pub mod read;
pub mod record;
pub mod scene;
pub mod share;
pub mod split;
pub mod stream;
pub mod text;
pub mod write;

pub use error::{NumberFault, ReadError, VertexOf};
pub use record::*;
