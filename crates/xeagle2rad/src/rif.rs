//! The controlling `.rif` for Radiance's `rad` (thesis 5.4.2; rad(1)).
//!
//! Written so that real `rad -n -e` accepts it without a word: every
//! variable rad knows, spelt as rad spells it, file names relative to the
//! project directory (where rad runs).

use crate::options::{num, Level, Options, ZoneKind};

/// The files and values a `.rif` names beyond the options.
#[derive(Debug, Clone, PartialEq)]
pub struct RifFiles {
    /// `scene=`: sky first, then geometry, relative to the project dir.
    pub scene: Vec<String>,
    /// `materials=`: the material files.
    pub materials: Vec<String>,
    /// `OCTREE=`.
    pub octree: String,
    /// `AMBFILE=`.
    pub ambfile: String,
    /// `PICTURE=`: the picture root (rad appends `_VIEW.hdr`).
    pub picture: String,
    /// ZONE's box, min and max (from the options or the model).
    pub zone_box: ([f64; 3], [f64; 3]),
}

fn level(l: Level) -> &'static str {
    l.rif_word()
}

/// The `.rif` text. `command` is the provenance line's command.
pub fn write(o: &Options, files: &RifFiles, command: &str) -> String {
    let mut s = String::new();
    s.push_str(&format!("# {command}\n"));
    s.push_str("# the controlling file for Radiance's rad (rad -n -e shows what it runs)\n");
    let (lo, hi) = files.zone_box;
    let zone = match o.zone {
        ZoneKind::Interior => "Interior",
        ZoneKind::Exterior => "Exterior",
    };
    s.push_str(&format!(
        "ZONE= {zone} {} {} {} {} {} {}\n",
        num(lo[0]),
        num(hi[0]),
        num(lo[1]),
        num(hi[1]),
        num(lo[2]),
        num(hi[2])
    ));
    s.push_str("UP= Z\n");
    if !files.materials.is_empty() {
        s.push_str(&format!("materials= {}\n", files.materials.join(" ")));
    }
    s.push_str(&format!("scene= {}\n", files.scene.join(" ")));
    s.push_str(&format!("QUALITY= {}\n", level(o.quality)));
    s.push_str(&format!("DETAIL= {}\n", level(o.detail)));
    s.push_str(&format!("VARIABILITY= {}\n", level(o.variability)));
    s.push_str(&format!("INDIRECT= {}\n", o.indirect));
    s.push_str(&format!(
        "PENUMBRAS= {}\n",
        if o.penumbras { "True" } else { "False" }
    ));
    s.push_str(&format!("EXPOSURE= {}\n", num(o.exposure)));
    s.push_str(&format!("RESOLUTION= {} {}\n", o.xres, o.yres));
    s.push_str(&format!("OCTREE= {}\n", files.octree));
    s.push_str(&format!("AMBFILE= {}\n", files.ambfile));
    s.push_str(&format!("PICTURE= {}\n", files.picture));
    for v in crate::views(o, files.zone_box) {
        s.push_str(&format!("view= {} {}\n", v.name, v.radiance_options()));
    }
    if !o.radiance_options.trim().is_empty() {
        s.push_str(&format!("render= {}\n", o.radiance_options.trim()));
    }
    s
}
