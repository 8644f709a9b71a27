//! `moginfo`: what a MOG stream holds. Counts by record kind, surfaces by
//! material, the bounding box and the total surface area, with every length
//! converted to metres.
//!
//! Streams through [`crate::scene::Flatten`]-style expansion: only definitions are kept,
//! so a file of any size can be summarised. Counts are of the records in the
//! stream as written; materials, box and area are of the placed scene
//! (instances expanded), which is what a renderer sees and what a `.rif`
//! ZONE must enclose.

use crate::error::{Error, ReadError};
use crate::measure::{self, Bbox};
use crate::record::*;
use crate::scene::{Builder, Item};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The summary of a stream.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Info {
    /// The input's name (of the first record's location).
    pub file: String,
    /// The header directives.
    pub header: Header,
    /// Records in the stream by kind name (`polygons`, ..., `meshes` = vertex
    /// tables, `faces`, `instances`, `definitions`, `holes`, `comments`).
    pub counts: BTreeMap<&'static str, u64>,
    /// Placed surfaces by material code.
    pub materials: BTreeMap<String, u64>,
    /// Placed surfaces in all.
    pub surfaces: u64,
    /// Extent of every placed surface, in metres (empty for no surfaces).
    pub bbox: Bbox,
    /// Total area of the placed surfaces, m², polygons and faces by their
    /// Newell normals: a non-planar face counts the area of its projection
    /// on its best-fit plane ([`measure::area`]).
    pub area: f64,
    /// The same total with every non-planar polygon and face triangulated
    /// first (the sum of its triangles' areas, [`measure::triangulated_area`]),
    /// m²; equal to `area` when every face is planar, larger otherwise.
    pub area_triangulated: f64,
}

const COUNT_KEYS: [&str; 12] = [
    "polygons",
    "holes",
    "spheres",
    "cylinders",
    "reducers",
    "tori",
    "discs",
    "meshes",
    "faces",
    "instances",
    "definitions",
    "comments",
];

/// Reads a whole stream and summarises it; [`Info::file`] is the file of
/// the first record's location.
pub fn info<I>(source: I) -> Result<Info, Error>
where
    I: IntoIterator<Item = Result<Located, ReadError>>,
{
    let mut inf = Info {
        bbox: Bbox::EMPTY,
        ..Info::default()
    };
    for k in COUNT_KEYS {
        inf.counts.insert(k, 0);
    }
    let mut b = Builder::new();
    let mut placed = Vec::new();
    // Lengths are converted once the header is known (it precedes geometry).
    let mut metres = 1.0;
    for r in source {
        let rec = r?;
        if inf.file.is_empty() {
            inf.file = rec.loc.file.to_string();
        }
        let key = match &rec.record {
            Record::Polygon(p) => {
                *inf.counts.get_mut("holes").expect("key") += p.holes.len() as u64;
                Some("polygons")
            }
            Record::Sphere(_) => Some("spheres"),
            Record::Cylinder(_) => Some("cylinders"),
            Record::Reducer(_) => Some("reducers"),
            Record::Torus(_) => Some("tori"),
            Record::Disc(_) => Some("discs"),
            Record::Vertices(_) => Some("meshes"),
            Record::Face(_) => Some("faces"),
            Record::Instance(_) => Some("instances"),
            Record::Define(_) => Some("definitions"),
            Record::Comment(_) => Some("comments"),
            Record::Units(u) => {
                metres = u.metres();
                None
            }
            _ => None,
        };
        if let Some(k) = key {
            *inf.counts.get_mut(k).expect("key") += 1;
        }
        match b.push(rec)? {
            Some(Item::Placement(p)) => {
                placed.clear();
                b.expand(&p, &mut placed)?;
                for it in &placed {
                    add(&mut inf, it, metres)?;
                }
            }
            Some(it) => add(&mut inf, &it, metres)?,
            None => {}
        }
    }
    inf.header = b.context().header().clone();
    Ok(inf)
}

fn add(inf: &mut Info, item: &Item, metres: f64) -> Result<(), Error> {
    let Item::Surface(s) = item else {
        return Ok(());
    };
    inf.surfaces += 1;
    match inf.materials.get_mut(&s.material) {
        Some(n) => *n += 1,
        None => {
            inf.materials.insert(s.material.clone(), 1);
        }
    }
    let e = measure::extent(&s.geometry);
    let newell = measure::area(&s.geometry);
    let area = newell * metres * metres;
    let area_tri = measure::triangulated_area_given(&s.geometry, newell) * metres * metres;
    let (lo, hi) = (e.min * metres, e.max * metres);
    // (NaN extents come from infinite radii; compare with the empty box
    // rather than trust ordering tests on them.)
    if !area.is_finite()
        || !area_tri.is_finite()
        || (e != Bbox::EMPTY && !(lo.is_finite() && hi.is_finite()))
    {
        // Legal MOG (1e300 reads back exactly) but beyond what f64 can
        // measure: an error rather than an infinite or null answer.
        return Err(Error::Invalid {
            loc: s.loc.clone(),
            message: format!(
                "'{}' is too large to measure: its extent or area overflows f64; \
                 expected model coordinates and radii (mogcheck reports them)",
                s.geometry.to_record().keyword()
            ),
        });
    }
    if !e.is_empty() {
        inf.bbox.add_box(&Bbox { min: lo, max: hi });
    }
    inf.area += area;
    inf.area_triangulated += area_tri;
    Ok(())
}

impl Info {
    /// One JSON object: `file`, `units`, `up`, `north`, `origin` (metres),
    /// `counts`, `materials`, `surfaces`, `bbox` (`{"min":[x,y,z],"max":[x,y,z]}`
    /// in metres, or null without surfaces), `area` (m², Newell projected
    /// area: `area_method` says so), `area_triangulated` (m², non-planar
    /// faces as the sum of their triangles). Keys sorted.
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::{json, Map, Value};
        let counts: Map<String, Value> = self
            .counts
            .iter()
            .map(|(k, v)| (k.to_string(), json!(v)))
            .collect();
        let materials: Map<String, Value> = self
            .materials
            .iter()
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect();
        let m = self.header.units.metres();
        let o = self.header.origin * m;
        json!({
            "file": self.file,
            "units": self.header.units.token(),
            "up": self.header.up.token(),
            "north": self.header.north,
            "origin": [o.x, o.y, o.z],
            "counts": counts,
            "materials": materials,
            "surfaces": self.surfaces,
            "bbox": if self.bbox.is_empty() { Value::Null } else {
                json!({"min": self.bbox.min.to_array(), "max": self.bbox.max.to_array()})
            },
            "area": self.area,
            "area_method": "newell",
            "area_triangulated": self.area_triangulated,
        })
    }

    /// The human-readable report.
    pub fn to_text(&self) -> String {
        use crate::write::fmt_f64 as f;
        let mut s = String::new();
        let h = &self.header;
        let _ = writeln!(s, "file       {}", self.file);
        let _ = writeln!(
            s,
            "units      {} ({} m)",
            h.units.token(),
            f(h.units.metres())
        );
        let _ = writeln!(s, "up         {}", h.up.token());
        let _ = writeln!(s, "north      {} degrees", f(h.north));
        let o = h.origin * h.units.metres();
        let _ = writeln!(s, "origin     {} {} {} m", f(o.x), f(o.y), f(o.z));
        let _ = writeln!(s, "records");
        for (k, v) in &self.counts {
            if *v > 0 {
                let _ = writeln!(s, "  {k:<12} {v}");
            }
        }
        let _ = writeln!(s, "surfaces   {} placed", self.surfaces);
        for (k, v) in &self.materials {
            let _ = writeln!(s, "  {k:<12} {v}");
        }
        if self.bbox.is_empty() {
            let _ = writeln!(s, "bbox       none");
        } else {
            let (a, b) = (self.bbox.min, self.bbox.max);
            let _ = writeln!(s, "bbox min   {} {} {} m", f(a.x), f(a.y), f(a.z));
            let _ = writeln!(s, "bbox max   {} {} {} m", f(b.x), f(b.y), f(b.z));
            let d = b - a;
            let _ = writeln!(s, "size       {} {} {} m", f(d.x), f(d.y), f(d.z));
        }
        let _ = writeln!(
            s,
            "area       {} m2 (Newell: a non-planar face projected on its plane)",
            f(self.area)
        );
        let _ = writeln!(
            s,
            "area tri   {} m2 (non-planar faces triangulated)",
            f(self.area_triangulated)
        );
        s
    }
}
