//! xeagle2rad: one command from a CAD model to a picture and a lighting
//! report (thesis 5.4.2, 5.2.2, 7.4).
//!
//! A project is a directory with an options file (`xeagle2rad.toml`, the
//! thesis's `.rdf`: xradconvert's panels as TOML, see [`options`]) naming a
//! model. A run converts the model, copies the library materials its codes
//! name, writes genrad's sky and a `.rif` for Radiance's `rad`, renders, and
//! writes a lighting report. Each step is redone only when its inputs
//! changed ([`steps`]); the `.rif` and the bundled renderer's settings come
//! from one mapping of rad's QUALITY / DETAIL / VARIABILITY ([`radmap`]).
//!
//! ```
//! use xeagle2rad::options::{parse, Level};
//!
//! let o = parse("[detail]\nquality = \"medium\"\n", "xeagle2rad.toml").unwrap();
//! assert_eq!(o.quality, Level::Medium);
//! assert_eq!((o.xres, o.yres), (192, 144)); // the thesis's defaults
//!
//! let e = parse("[daylight]\nlatitude = 95\n", "xeagle2rad.toml").unwrap_err();
//! assert_eq!(e.to_string(), "daylight.latitude: 95 is out of range, allowed -90 to 90 degrees, south negative");
//! assert_eq!((e.loc.line, e.loc.col), (2, 12));
//! ```
#![warn(missing_docs)]

pub mod dryrun;
pub mod form;
pub mod options;
pub mod radmap;
pub mod report;
pub mod rif;
pub mod run;
#[cfg(feature = "serve")]
pub mod serve;
pub mod skyview;
pub mod stages;
pub mod steps;

use options::{Lens, Options, View, ZoneKind};

/// The options file's name in a project directory.
pub const OPTIONS_FILE: &str = "xeagle2rad.toml";

/// The kinds of model file xeagle2rad reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelFormat {
    /// EAGLE ASCII export (`EAGLE ASCII 1` first line).
    Eagle,
    /// Wavefront OBJ.
    Obj,
    /// glTF 2.0 JSON.
    Gltf,
    /// Binary glTF (`glTF` magic).
    Glb,
    /// MOG (`mog 1` first line).
    Mog,
}

impl ModelFormat {
    /// The name users know the format by.
    pub fn name(self) -> &'static str {
        match self {
            ModelFormat::Eagle => "EAGLE ASCII",
            ModelFormat::Obj => "Wavefront OBJ",
            ModelFormat::Gltf => "glTF",
            ModelFormat::Glb => "binary glTF",
            ModelFormat::Mog => "MOG",
        }
    }
    /// The program of the toolchain that imports it.
    pub fn importer(self) -> &'static str {
        match self {
            ModelFormat::Eagle => "eagle2mog",
            ModelFormat::Obj => "obj2mog",
            ModelFormat::Gltf | ModelFormat::Glb => "gltf2mog",
            ModelFormat::Mog => "cat",
        }
    }
}

/// Tells a model's format by its content; the extension only breaks ties
/// (an OBJ file has no magic, so a file that is none of the others and
/// reads as OBJ statements is OBJ).
pub fn detect_format(bytes: &[u8], file_name: &str) -> Option<ModelFormat> {
    if bytes.starts_with(b"glTF") {
        return Some(ModelFormat::Glb);
    }
    let text = std::str::from_utf8(&bytes[..bytes.len().min(4096)])
        .ok()
        .or_else(|| {
            // A cut in the middle of a UTF-8 sequence: take what is whole.
            let head = &bytes[..bytes.len().min(4096)];
            let e = std::str::from_utf8(head).err()?;
            std::str::from_utf8(&head[..e.valid_up_to()]).ok()
        })?;
    let text = text.trim_start_matches('\u{feff}');
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("");
    if first.eq_ignore_ascii_case("EAGLE ASCII 1")
        || first.to_ascii_uppercase().starts_with("EAGLE ASCII ")
    {
        return Some(ModelFormat::Eagle);
    }
    if first == "mog 1" || first.starts_with("mog ") {
        return Some(ModelFormat::Mog);
    }
    if first.starts_with('{') {
        return Some(ModelFormat::Gltf);
    }
    let obj_words = [
        "v", "vt", "vn", "vp", "f", "l", "p", "g", "o", "s", "usemtl", "mtllib", "cstype", "deg",
        "curv", "surf",
    ];
    let mut statements = 0;
    for line in text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .take(50)
    {
        let word = line.split_whitespace().next().unwrap_or("");
        if obj_words.contains(&word) {
            statements += 1;
        } else {
            return None;
        }
    }
    let lower = file_name.to_ascii_lowercase();
    if statements > 0 || lower.ends_with(".obj") {
        Some(ModelFormat::Obj)
    } else {
        None
    }
}

/// The views to render: the options' own, or one default perspective
/// view, from inside the zone near its south-west corner at eye height for
/// an interior, from outside above the south-west for an exterior.
pub fn views(o: &Options, zone_box: ([f64; 3], [f64; 3])) -> Vec<View> {
    if !o.views.is_empty() {
        return o.views.clone();
    }
    let (lo, hi) = zone_box;
    let size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let centre = [
        (lo[0] + hi[0]) / 2.0,
        (lo[1] + hi[1]) / 2.0,
        (lo[2] + hi[2]) / 2.0,
    ];
    let (eye, focus) = match o.zone {
        ZoneKind::Interior => {
            let z = lo[2] + (0.5 * size[2]).min(1.6_f64.max(0.4 * size[2]));
            (
                [lo[0] + 0.1 * size[0], lo[1] + 0.1 * size[1], z],
                [centre[0], centre[1], z],
            )
        }
        ZoneKind::Exterior => {
            let m = size[0].max(size[1]).max(size[2]);
            (
                [centre[0] - 1.2 * m, centre[1] - 1.2 * m, lo[2] + 0.8 * m],
                centre,
            )
        }
    };
    vec![View {
        name: "v1".into(),
        lens: Lens::Pers,
        eye,
        focus,
        up: [0.0, 0.0, 1.0],
        xvista: 60.0,
        yvista: 40.0,
    }]
}

/// The model's exact extent (metres), read and imported now: the Misc
/// panel's "from the model" button when nothing was converted yet.
pub fn model_bbox(
    dir: &std::path::Path,
    model: &str,
) -> Result<([f64; 3], [f64; 3]), run::RunError> {
    let path = dir.join(model);
    let bytes = std::fs::read(&path).map_err(|error| run::RunError::Io {
        path: path.clone(),
        error,
    })?;
    let format = detect_format(&bytes, model).ok_or_else(|| {
        run::RunError::Stage(stages::StageError {
            stage: "import",
            message: format!(
                "{model}: not a model file: expected EAGLE ASCII, Wavefront OBJ, glTF or MOG"
            ),
        })
    })?;
    let (mog, _) = stages::import(&bytes, &path, format, None)?;
    let info = mog::info::info(mog::read::Reader::new(&mog[..], model)).map_err(|e| {
        run::RunError::Stage(stages::StageError {
            stage: "import",
            message: e.to_string(),
        })
    })?;
    Ok((info.bbox.min.to_array(), info.bbox.max.to_array()))
}

/// `--dry-run`: the pipeline of small programs a run stands for.
pub fn dry_run(
    dir: &std::path::Path,
    settings: &run::RunSettings,
) -> Result<String, run::RunError> {
    let opath = dir.join(OPTIONS_FILE);
    let text = std::fs::read_to_string(&opath).map_err(|error| run::RunError::Io {
        path: opath.clone(),
        error,
    })?;
    let o = options::parse(&text, &opath.display().to_string()).map_err(run::RunError::Options)?;
    let model = o.model.clone().unwrap_or_default();
    let format = std::fs::read(dir.join(&model))
        .ok()
        .and_then(|b| detect_format(&b, &model))
        .unwrap_or(ModelFormat::Eagle);
    let when = if o.use_today {
        settings.now.unwrap_or_else(|| run::site_now(o.meridian))
    } else {
        (o.month, o.day, o.hour, o.minute)
    };
    let zone = o.bbox.unwrap_or(([0.0; 3], [1.0; 3]));
    let s = radmap::settings(&radmap::RadInput {
        quality: o.quality,
        detail: o.detail,
        variability: o.variability,
        penumbras: o.penumbras,
        indirect: o.indirect,
        zone: o.zone,
        zone_box: zone,
        cube_size: (0..3).map(|i| zone.1[i] - zone.0[i]).fold(0.0, f64::max),
        exposure: Some(o.exposure),
        ambfile: None,
        resolution: (o.xres, o.yres),
    });
    Ok(dryrun::pipeline(
        &o,
        settings.mode,
        format,
        when,
        &s.render_string(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_content() {
        assert_eq!(
            detect_format(b"EAGLE ASCII 1\nUNITS M\n", "x.txt"),
            Some(ModelFormat::Eagle)
        );
        assert_eq!(
            detect_format(b"mog 1\n# made\n", "x.asc"),
            Some(ModelFormat::Mog)
        );
        assert_eq!(
            detect_format(b"  {\"asset\":{}}", "x.bin"),
            Some(ModelFormat::Gltf)
        );
        assert_eq!(
            detect_format(b"glTF\x02\0\0\0", "x.gltf"),
            Some(ModelFormat::Glb)
        );
        assert_eq!(
            detect_format(b"# cube\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "x.dat"),
            Some(ModelFormat::Obj)
        );
        assert_eq!(detect_format(b"hello world\n", "x.obj"), None);
        assert_eq!(detect_format(b"", "x.obj"), Some(ModelFormat::Obj));
        assert_eq!(detect_format(b"", "x.txt"), None);
    }

    #[test]
    fn default_view_looks_into_the_room() {
        let o = Options::default();
        let v = &views(&o, ([0.0, 0.0, 0.0], [4.0, 4.0, 2.7]))[0];
        assert_eq!(v.lens, Lens::Pers);
        assert!((v.eye[2] - 1.35).abs() < 1e-12, "{:?}", v.eye);
        assert_eq!(v.focus, [2.0, 2.0, v.eye[2]]);
    }
}
