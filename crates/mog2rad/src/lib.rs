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
//! Shape: [`convert::Converter`] turns records into primitives one at a
//! time (streaming); [`convert()`] wraps it for a whole stream and puts the
//! header first, which needs the counts, so the body is spooled to a
//! temporary file and copied after the header. The output format is
//! described in `docs/formats/radiance-output.md`.

pub mod convert;
pub mod materials;
pub mod num;
pub mod radout;
pub mod torus;

pub use convert::{Converter, DefsDir, Error, Options, Report, UnitsMode, UpMode};
pub use materials::{Materials, Opacity};
pub use torus::Segmentation;

use std::io::{self, BufRead, Read, Seek, Write};

/// Converts a whole MOG stream: `provenance` (`# mog2rad args...`) first,
/// then the upstream `#` lines, the header and the primitives. `warn(kind,
/// message)` gets every counted warning and may stop the run.
pub fn convert<R: BufRead>(
    input: R,
    input_name: &str,
    out: &mut dyn Write,
    opts: &Options,
    provenance: &str,
    warn: &mut dyn FnMut(&str, &str) -> Result<(), String>,
) -> Result<Report, Error> {
    let spool = tempfile::tempfile()?;
    // The writer buffers 32 KiB itself: no BufWriter between it and the file.
    let mut conv = Converter::new(opts, spool, warn);
    for rec in mog::read::Reader::new(input, input_name) {
        let rec = rec.map_err(|e| Error::Input(e.to_string()))?;
        conv.record(&rec)?;
    }
    let leading = conv.leading_comments().to_vec();
    let (report, spool) = conv.finish()?;
    let mut spool = spool;
    let mut head = String::new();
    head.push_str(provenance);
    head.push('\n');
    for c in &leading {
        head.push_str(c);
        head.push('\n');
    }
    for l in header_lines(&report, opts) {
        head.push_str(&l);
        head.push('\n');
    }
    out.write_all(head.as_bytes())?;
    spool.seek(io::SeekFrom::Start(0))?;
    // Chunks larger than any BufWriter in `out` go straight through it.
    let mut chunk = vec![0u8; 1 << 20];
    loop {
        let n = match spool.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e.into()),
        };
        out.write_all(&chunk[..n])?;
    }
    out.flush()?;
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

/// The header comment lines (each starting `# mog2rad: `) for a finished run.
pub fn header_lines(r: &Report, opts: &Options) -> Vec<String> {
    use num::fmt_f64;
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
    match &opts.materials {
        None => h.push("materials: not given (no -M): every material assumed opaque".to_string()),
        Some(_) => {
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
    h.into_iter().map(|l| format!("# mog2rad: {l}")).collect()
}
