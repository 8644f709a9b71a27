//! mog2rad: MOG geometry to a Radiance scene description (thesis §5.4.1).
//!
//! Every MOG surface becomes the Radiance primitive that is the same shape,
//! where Radiance has one: `polygon` (a face with holes as one keyhole
//! polygon; a face Radiance would call non-planar as triangles), `sphere`,
//! `cylinder` (+ `ring` caps), `cone`, `ring`. Radiance has no torus, so a
//! curved pipe becomes genworm's chain of cylinders joined by spheres when
//! its material is opaque, and a faceted surface without overlaps when it is
//! not (see [`torus`]). Instances are placed with `!xform` of one file per
//! definition when the transform is a similarity, else expanded.
//!
//! Shape: [`convert::Converter`] turns located MOG records into typed
//! Radiance primitives ([`radscene::Primitive`], each with the location of
//! the record it came from) one at a time and hands them to a
//! [`radscene::write::PrimitiveSink`]: the text writer for a `.rad` file, or
//! a `Vec<Primitive>` that the bundled renderer builds its scene from, with
//! no text in between. [`convert()`] runs a whole record source into a sink;
//! [`convert_text`] is the `mog2rad` program's text-to-text form. The
//! header (units, up axis, north) comes before the first primitive and the
//! counts in a trailer after the last, so nothing is held back: the output
//! streams as the input does. The output format is described in
//! `docs/formats/radiance-output.md`.
//!
//! ```
//! use mog::stream::located;
//! use mog::{Record, Sphere};
//! use glam::DVec3;
//!
//! let records = [
//!     Record::Units(mog::Units::Millimetre),
//!     Record::Material("white".into()),
//!     Record::Sphere(Sphere { centre: DVec3::new(0.0, 0.0, 1000.0), radius: 250.0 }),
//! ];
//! let mut scene: Vec<radscene::Primitive> = Vec::new();
//! let opts = mog2rad::Options::default();
//! let report = mog2rad::convert(located("ball", records), &mut scene, &opts, None, &mut |_| Ok(()))?;
//! assert_eq!(report.prims.sphere, 1);
//! assert_eq!(scene[0].ptype, "sphere");
//! assert_eq!(scene[0].rargs, vec![0.0, 0.0, 1.0, 0.25]); // metres
//! assert_eq!(scene[0].loc.to_string(), "ball:3:1");
//! # Ok::<(), mog2rad::Error>(())
//! ```

#![warn(missing_docs)]

pub mod convert;
pub mod luminaires;
pub mod materials;
pub mod torus;

pub use convert::{
    Converter, DefsDir, Error, MaterialProblem, Options, PrimCounts, Report, UnitsMode, UpMode,
    WarnSink, Warning,
};
pub use ies2lum::library::{LibError, Library};
pub use materials::{MaterialError, Materials, Opacity};
pub use torus::Segmentation;

use radscene::write::{PrimitiveSink, Writer};
use std::io::{BufRead, Write};

/// Converts a whole record source into `sink`: `provenance` (a whole
/// `# mog2rad args...` line) first when given, then the upstream `#` lines,
/// the header, the primitives and the trailer. `warn` gets every counted
/// warning and may stop the run.
pub fn convert<I, S>(
    source: I,
    sink: &mut S,
    opts: &Options,
    provenance: Option<&str>,
    warn: WarnSink,
) -> Result<Report, Error>
where
    I: IntoIterator<Item = Result<mog::Located, mog::ReadError>>,
    S: PrimitiveSink,
{
    let mut conv = Converter::new(opts, sink, provenance, warn);
    for rec in source {
        conv.record(&rec?)?;
    }
    conv.finish()
}

/// Most faces read and converted as one run.
const FACE_RUN: usize = 4096;

/// The `mog2rad` program's work: MOG text in, Radiance text out.
pub fn convert_text<R: BufRead, W: Write>(
    input: R,
    input_name: &str,
    out: W,
    opts: &Options,
    provenance: &str,
    warn: WarnSink,
) -> Result<Report, Error> {
    // The writer buffers itself: no BufWriter between it and `out`.
    let mut w = Writer::new(out);
    let mut reader = mog::read::Reader::new(input, input_name);
    let mut conv = Converter::new(opts, &mut w, Some(provenance), warn);
    // One record slot for the whole stream: faces are read into it in place.
    let mut slot = mog::Located {
        loc: mog::Loc::new(std::sync::Arc::from(input_name), 0, 0),
        record: mog::Record::Face(mog::Face::default()),
    };
    reader.keep_vertex_text(true);
    let file: std::sync::Arc<str> = std::sync::Arc::from(input_name);
    let (mut indices, mut arities) = (Vec::new(), Vec::new());
    loop {
        // A mesh's faces in runs, the rest a record at a time.
        let (first, n) = reader.next_faces(&mut indices, &mut arities, FACE_RUN);
        if n > 0 {
            conv.faces(&file, first, &indices, &arities)?;
            continue;
        }
        let Some(r) = reader.next_into(&mut slot) else {
            break;
        };
        r?;
        if let mog::Record::Vertices(_) = slot.record {
            conv.record_with_text(&slot, reader.take_vertex_text())?;
        } else {
            conv.record(&slot)?;
        }
    }
    let report = conv.finish()?;
    w.into_inner()?;
    Ok(report)
}

fn count_list<'a>(items: impl IntoIterator<Item = (&'a str, usize)>) -> String {
    let v: Vec<String> = items
        .into_iter()
        .filter(|(_, n)| *n > 0)
        .map(|(k, n)| format!("{n} {k}"))
        .collect();
    if v.is_empty() {
        "none".to_string()
    } else {
        v.join(", ")
    }
}

/// The header comment lines (each ` mog2rad: ...`, the text after the
/// `#`): what the input's header said and what was assumed, known before
/// the first primitive.
pub fn header_lines(r: &Report, opts: &Options) -> Vec<String> {
    use radscene::num::fmt_f64;
    let mut h = Vec::new();
    let unit = match opts.units {
        UnitsMode::Metres => "m".to_string(),
        UnitsMode::Keep => r.input_units.token().to_string(),
    };
    h.push(match opts.units {
        UnitsMode::Metres if r.scale != 1.0 => {
            format!(
                "units: m (input {}, coordinates scaled by {})",
                r.input_units.token(),
                fmt_f64(r.scale)
            )
        }
        UnitsMode::Metres => "units: m (input m)".to_string(),
        UnitsMode::Keep => format!("units: {unit} (kept as in the input)"),
    });
    h.push(match (opts.up, r.input_up) {
        (UpMode::Z, mog::UpAxis::Y) => "up: +z (input up y turned: x y z -> x -z y)".to_string(),
        (UpMode::Keep, a) => format!("up: +{} (kept as in the input)", a.token()),
        (UpMode::Z, _) => "up: +z (input up z)".to_string(),
    });
    if r.north != 0.0 || r.origin != glam::DVec3::ZERO {
        h.push(format!(
            "north: {} degrees clockwise from +y; origin {} {} {} (input units) not added",
            fmt_f64(r.north),
            fmt_f64(r.origin.x),
            fmt_f64(r.origin.y),
            fmt_f64(r.origin.z)
        ));
    }
    if opts.materials.is_none() {
        h.push("materials: not given (no -M): every material assumed opaque".to_string());
    }
    h.into_iter().map(|l| format!(" mog2rad: {l}")).collect()
}

/// The trailer comment lines (each ` mog2rad: ...`) of a finished run:
/// the materials used and what was written, dropped, split and placed.
pub fn trailer_lines(r: &Report, opts: &Options) -> Vec<String> {
    use radscene::num::fmt_f64;
    let mut h = Vec::new();
    let unit = match opts.units {
        UnitsMode::Metres => "m".to_string(),
        UnitsMode::Keep => r.input_units.token().to_string(),
    };
    if opts.materials.is_some() {
        let non: Vec<String> = r
            .non_opaque
            .iter()
            .map(|(c, t)| format!("{c} ({t})"))
            .collect();
        h.push(format!(
            "materials: from {}; {} used, non-opaque: {}",
            opts.materials_name,
            r.used.len(),
            if non.is_empty() {
                "none".to_string()
            } else {
                non.join(", ")
            }
        ));
        if !r.unused.is_empty() {
            h.push(format!("materials unused: {}", r.unused.join(" ")));
        }
    }
    h.push(format!(
        "records: {}",
        count_list(r.records.iter().map(|(k, n)| (*k, *n)))
    ));
    let p = &r.prims;
    h.push(format!(
        "primitives: {}",
        count_list([
            ("polygon", p.polygon),
            ("sphere", p.sphere),
            ("cylinder", p.cylinder),
            ("cone", p.cone),
            ("ring", p.ring),
            ("!xform", p.xform),
        ])
    ));
    h.push(format!(
        "dropped: {}",
        count_list(r.dropped.iter().map(|(k, n)| (k.as_str(), *n)))
    ));
    if r.split > 0 || r.keyholed > 0 {
        h.push(format!(
            "faces: {} keyholed (holes), {} split into triangles (non-planar)",
            r.keyholed, r.split
        ));
    }
    if r.worms + r.faceted > 0 {
        let how = match opts.torus {
            Segmentation::Step(d) => format!("one segment per {} degrees", fmt_f64(d)),
            Segmentation::Tolerance(t) => format!("tolerance {} {unit}", fmt_f64(t)),
        };
        h.push(format!(
            "tori: {} as genworm worms ({} segments), {} faceted ({} polygons); {how}; largest deviation {} {unit}",
            r.worms,
            r.worm_segments,
            r.faceted,
            r.facets,
            fmt_f64(r.max_deviation)
        ));
    }
    if r.placed > 0 || !r.expanded.is_empty() {
        let exp: Vec<String> = r
            .expanded
            .iter()
            .map(|(why, n)| format!("{n} expanded ({why})"))
            .collect();
        let mut line = format!("instances: {} placed with !xform", r.placed);
        if !exp.is_empty() {
            line.push_str(", ");
            line.push_str(&exp.join(", "));
        }
        h.push(line);
        for (name, path) in &r.def_files {
            h.push(format!("definition {name}: {path}"));
        }
    }
    if !r.luminaires.is_empty() {
        let placed: Vec<String> = r
            .luminaires
            .iter()
            .map(|(n, k)| format!("{k} {n}"))
            .collect();
        let files: Vec<&str> = r.data_files.keys().map(String::as_str).collect();
        h.push(format!(
            "luminaires: {} from the library; data files: {}",
            placed.join(", "),
            if files.is_empty() {
                "none".to_string()
            } else {
                files.join(" ")
            }
        ));
    }
    h.into_iter().map(|l| format!(" mog2rad: {l}")).collect()
}
