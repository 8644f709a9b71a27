//! From codes to Radiance text: each material as its definitions in
//! dependency order (picture pattern, then bump texture, then the material
//! that both modify), and the library files those definitions name.
//!
//! The text names files relative to the library root (`radlib.cal`,
//! `materials/pictures/brick.hdr`), so Radiance finds them along RAYPATH
//! exactly as it finds the `.cal` files genrad's skies use.

use crate::convert;
use crate::error::{Error, Loc};
use crate::index::{Background, Index, Kind, Material, Picture, PictureUse};
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The function file of the oriented picture and bump mappings.
pub const ORIENT_CAL: &str = "radlib.cal";
/// The function file of the sky backgrounds.
pub const SKYMAP_CAL: &str = "skymap.cal";
/// Where the index is, relative to the library root.
pub const INDEX_FILE: &str = "materials/index.toml";

/// An opened library: its root directory and checked index.
#[derive(Debug, Clone)]
pub struct Library {
    /// The library root (`libraries/`).
    pub root: PathBuf,
    /// The checked index.
    pub index: Index,
}

/// One Radiance primitive of a definition.
#[derive(Debug, Clone, PartialEq)]
pub struct Def {
    /// Its modifier (`void` or the pattern it sits on).
    pub modifier: String,
    /// Radiance type.
    pub rtype: String,
    /// Identifier.
    pub id: String,
    /// String arguments.
    pub sargs: Vec<String>,
    /// Real arguments.
    pub rargs: Vec<f64>,
}

impl Def {
    /// The primitive as Radiance scene text, numbers in shortest
    /// round-trip form.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "{} {} {}\n{}",
            self.modifier,
            self.rtype,
            self.id,
            self.sargs.len()
        );
        for a in &self.sargs {
            s.push(' ');
            s.push_str(a);
        }
        s.push_str("\n0\n");
        s.push_str(&self.rargs.len().to_string());
        for r in &self.rargs {
            let _ = write!(s, " {}", num(*r));
        }
        s.push('\n');
        s
    }
}

/// A number as Radiance reads it back exactly: shortest round trip, with
/// no `-0`.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        "0".to_string()
    } else {
        format!("{v}")
    }
}

/// What a set of codes resolves to.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// Definitions in dependency order, each with its comment header.
    pub entries: Vec<(String, Vec<Def>)>,
    /// Library files the definitions name, relative to the root, each once,
    /// in order of first use (function files first).
    pub files: Vec<String>,
}

impl Resolved {
    /// The whole Radiance text: a header naming the files needed, then every
    /// definition with its comment.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        if !self.files.is_empty() {
            s.push_str("# library files used (found along RAYPATH):");
            for f in &self.files {
                s.push(' ');
                s.push_str(f);
            }
            s.push('\n');
        }
        for (comment, defs) in &self.entries {
            s.push('\n');
            for line in comment.lines() {
                s.push_str("# ");
                s.push_str(line);
                s.push('\n');
            }
            for d in defs {
                s.push_str(&d.to_text());
            }
        }
        s
    }
}

/// The resolution (width, height) of a Radiance picture, from its header.
pub fn picture_resolution(bytes: &[u8], name: &str) -> Result<(usize, usize), Error> {
    let bad = |m: &str| Error::File {
        loc: Loc::file(name),
        message: m.to_string(),
    };
    let mut pos = 0;
    loop {
        let nl = bytes[pos..]
            .iter()
            .position(|&c| c == b'\n')
            .ok_or_else(|| bad("bad picture: the header never ends"))?;
        let empty = nl == 0;
        pos += nl + 1;
        if empty {
            break;
        }
    }
    let nl = bytes[pos..]
        .iter()
        .position(|&c| c == b'\n')
        .ok_or_else(|| bad("bad picture: no resolution line"))?;
    let line = String::from_utf8_lossy(&bytes[pos..pos + nl]);
    let w: Vec<&str> = line.split_whitespace().collect();
    match w.as_slice() {
        ["-Y", y, "+X", x] => match (x.parse(), y.parse()) {
            (Ok(x), Ok(y)) if x > 0 && y > 0 => Ok((x, y)),
            _ => Err(bad("bad picture: resolution is not two positive numbers")),
        },
        _ => Err(bad(&format!(
            "bad picture: resolution '{line}' is not the standard '-Y N +X M'"
        ))),
    }
}

/// Picture coordinates' extent as Radiance's `getpict` gives them: the
/// shorter side spans 0..1 (square pixels).
pub fn picture_extent(w: usize, h: usize) -> (f64, f64) {
    if w <= h {
        (1.0, h as f64 / w as f64)
    } else {
        (w as f64 / h as f64, 1.0)
    }
}

impl Library {
    /// Opens the library at `root` (reads and checks `materials/index.toml`).
    pub fn open(root: impl Into<PathBuf>) -> Result<Library, Error> {
        let root = root.into();
        let path = root.join(INDEX_FILE);
        let name = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| Error::File {
            loc: Loc::file(&name),
            message: format!("cannot read the index: {e}"),
        })?;
        Ok(Library {
            index: Index::parse(&text, &name)?,
            root,
        })
    }

    /// A library from index text already read (the files it names are
    /// looked for under `root`).
    pub fn from_text(root: impl Into<PathBuf>, text: &str, name: &str) -> Result<Library, Error> {
        Ok(Library {
            index: Index::parse(text, name)?,
            root: root.into(),
        })
    }

    /// The absolute path of a library file.
    pub fn path(&self, rel: &str) -> PathBuf {
        self.root.join(rel)
    }

    fn picture(&self, name: &str) -> Result<&Picture, Error> {
        // Checked when the index is read; an index built by hand may still lack it.
        self.index.pictures.get(name).ok_or_else(|| Error::File {
            loc: Loc::file(INDEX_FILE),
            message: format!("no picture '{name}' in the index"),
        })
    }

    /// The picture's coordinate extent (xsiz, ysiz) and resolution, read
    /// from its header.
    pub fn picture_geometry(&self, pic: &Picture) -> Result<(f64, f64, usize, usize), Error> {
        let path = self.path(&pic.file);
        let name = path.display().to_string();
        let bytes = std::fs::read(&path).map_err(|e| Error::File {
            loc: Loc::file(&name),
            message: format!("cannot read picture '{}': {e}", pic.name),
        })?;
        let (w, h) = picture_resolution(&bytes, &name)?;
        let (xs, ys) = picture_extent(w, h);
        Ok((xs, ys, w, h))
    }

    /// Resolves codes (in the order given; repeats once) to definitions.
    /// Unknown codes are an error naming the first unknown code and the
    /// closest known ones.
    pub fn resolve<S: AsRef<str>>(&self, codes: &[S]) -> Result<Resolved, Error> {
        self.resolve_at(codes.iter().map(|c| (c.as_ref(), None)))
    }

    /// As [`Library::resolve`], each code with where the model uses it (for
    /// the error).
    pub fn resolve_at<'a>(
        &self,
        codes: impl Iterator<Item = (&'a str, Option<Loc>)>,
    ) -> Result<Resolved, Error> {
        let mut seen = BTreeSet::new();
        let mut out = Resolved {
            entries: Vec::new(),
            files: Vec::new(),
        };
        for (code, at) in codes {
            if !seen.insert(code.to_string()) {
                continue;
            }
            let Some(m) = self.index.materials.get(code) else {
                return Err(Error::UnknownCode {
                    at,
                    code: code.to_string(),
                    nearest: crate::index::nearest(
                        code,
                        self.index.materials.keys().map(String::as_str),
                    ),
                });
            };
            let (defs, files) = self.definitions(m)?;
            for f in files {
                if !out.files.contains(&f) {
                    out.files.push(f);
                }
            }
            out.entries.push((self.comment(m), defs));
        }
        Ok(out)
    }

    fn comment(&self, m: &Material) -> String {
        let mut c = format!("{} {}: {}", m.code, m.name, m.description);
        for s in &m.sources {
            let _ = write!(
                c,
                "\nsource: {}",
                self.index.sources.get(s).map_or(s.as_str(), String::as_str)
            );
        }
        c
    }

    /// The definitions of one material in dependency order and the library
    /// files they name.
    pub fn definitions(&self, m: &Material) -> Result<(Vec<Def>, Vec<String>), Error> {
        let mut defs = Vec::new();
        let mut files = Vec::new();
        let mut modifier = "void".to_string();
        if let Some(map) = &m.picture {
            let pic = self.picture(&map.picture)?;
            let (xs, ys, _, _) = self.picture_geometry(pic)?;
            let id = format!("{}.pict", m.code);
            defs.push(Def {
                modifier: modifier.clone(),
                rtype: "colorpict".into(),
                id: id.clone(),
                sargs: vec![
                    "rl_pr".into(),
                    "rl_pg".into(),
                    "rl_pb".into(),
                    pic.file.clone(),
                    ORIENT_CAL.into(),
                    "rl_px".into(),
                    "rl_py".into(),
                ],
                rargs: vec![map.size[0], map.size[1], xs, ys],
            });
            files.push(ORIENT_CAL.to_string());
            files.push(pic.file.clone());
            modifier = id;
        }
        if let Some(b) = &m.bump {
            let pic = self.picture(&b.picture)?;
            let (xs, ys, w, h) = self.picture_geometry(pic)?;
            let id = format!("{}.bump", m.code);
            defs.push(Def {
                modifier: modifier.clone(),
                rtype: "texdata".into(),
                id: id.clone(),
                sargs: vec![
                    "rl_bx".into(),
                    "rl_by".into(),
                    "rl_bz".into(),
                    pic.data[0].clone(),
                    pic.data[1].clone(),
                    pic.data[0].clone(),
                    ORIENT_CAL.into(),
                    "rl_ty".into(),
                    "rl_tx".into(),
                ],
                rargs: vec![b.size[0], b.size[1], xs, ys, b.strength, w as f64, h as f64],
            });
            files.push(ORIENT_CAL.to_string());
            files.extend(pic.data.iter().cloned());
            modifier = id;
        }
        files.dedup();
        defs.push(Def {
            modifier,
            rtype: m.kind.radiance_type().into(),
            id: m.code.clone(),
            sargs: vec![],
            rargs: material_args(&m.kind),
        });
        Ok((defs, files))
    }

    /// A sky background: `skyfunc` (genrad's brightness, from
    /// `genrad --emit` without `--scene`) coloured by the picture's
    /// chromaticity or the matt colour, on the sky and ground glows.
    pub fn background(&self, name: &str) -> Result<Resolved, Error> {
        let Some(bg) = self.index.backgrounds.get(name) else {
            return Err(Error::UnknownBackground {
                name: name.to_string(),
                nearest: crate::index::nearest(
                    name,
                    self.index.backgrounds.keys().map(String::as_str),
                ),
            });
        };
        self.background_defs(bg)
    }

    /// A matt background of colour `rgb` (xradconvert's Background
    /// panel): genrad's brightness, this chromaticity.
    pub fn matt_background(&self, rgb: [f64; 3]) -> Result<Resolved, Error> {
        if rgb.iter().any(|v| !v.is_finite() || *v < 0.0) || convert::grey(rgb) <= 0.0 {
            return Err(Error::Invalid {
                loc: Loc::file("--rgb"),
                entry: "matt".into(),
                message: "the colour must be non-negative with a positive grey".into(),
            });
        }
        self.background_defs(&Background {
            name: "matt".into(),
            description: format!(
                "matt, colour {} {} {}",
                num(rgb[0]),
                num(rgb[1]),
                num(rgb[2])
            ),
            picture: None,
            rgb: Some(rgb),
            loc: Loc::file("--rgb"),
        })
    }

    fn background_defs(&self, bg: &Background) -> Result<Resolved, Error> {
        let id = format!("{}_sky", bg.name);
        let mut files = vec![];
        let pattern = match (&bg.picture, &bg.rgb) {
            (Some(p), _) => {
                let pic = self.picture(p)?;
                files.push(SKYMAP_CAL.to_string());
                files.push(pic.file.clone());
                Def {
                    modifier: "skyfunc".into(),
                    rtype: "colorpict".into(),
                    id: id.clone(),
                    sargs: vec![
                        "illred".into(),
                        "illgrn".into(),
                        "illblu".into(),
                        pic.file.clone(),
                        SKYMAP_CAL.into(),
                        "map_u".into(),
                        "map_v".into(),
                    ],
                    rargs: vec![0.5],
                }
            }
            (None, rgb) => {
                let c = rgb.unwrap_or([1.0; 3]);
                let g = convert::grey(c);
                Def {
                    modifier: "skyfunc".into(),
                    rtype: "colorfunc".into(),
                    id: id.clone(),
                    sargs: vec!["A1".into(), "A2".into(), "A3".into(), ".".into()],
                    rargs: c.map(|v| v / g).to_vec(),
                }
            }
        };
        let glow = |gid: &str| Def {
            modifier: id.clone(),
            rtype: "glow".into(),
            id: gid.into(),
            sargs: vec![],
            rargs: vec![1.0, 1.0, 1.0, 0.0],
        };
        let source = |m: &str, sid: &str, z: f64| Def {
            modifier: m.into(),
            rtype: "source".into(),
            id: sid.into(),
            sargs: vec![],
            rargs: vec![0.0, 0.0, z, 180.0],
        };
        let comment = format!(
            "background {}: {}\nput after `genrad ... --emit` (without --scene): its skyfunc gives the brightness, this the colour",
            bg.name, bg.description
        );
        Ok(Resolved {
            entries: vec![(
                comment,
                vec![
                    pattern,
                    glow("skyglow"),
                    source("skyglow", "sky", 1.0),
                    glow("groundglow"),
                    source("groundglow", "ground", -1.0),
                ],
            )],
            files,
        })
    }

    /// Every library file the index names (function files, pictures, data),
    /// each once, sorted.
    pub fn all_files(&self) -> Vec<String> {
        let mut s: BTreeSet<String> = [ORIENT_CAL, SKYMAP_CAL]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for p in self.index.pictures.values() {
            s.insert(p.file.clone());
            s.extend(p.data.iter().cloned());
        }
        s.into_iter().collect()
    }

    /// The root as given.
    pub fn root(&self) -> &Path {
        &self.root
    }
}

/// The real arguments of the material primitive.
pub fn material_args(k: &Kind) -> Vec<f64> {
    match k {
        Kind::Plastic {
            diffuse,
            specularity,
            roughness,
        } => {
            // Radiance reflects (1 - spec) of the colour diffusely.
            let c = diffuse.map(|d| d / (1.0 - specularity));
            vec![c[0], c[1], c[2], *specularity, *roughness]
        }
        Kind::Metal {
            reflectance: r,
            specularity,
            roughness,
        } => vec![r[0], r[1], r[2], *specularity, *roughness],
        Kind::Mirror { reflectance: r } => r.to_vec(),
        Kind::Glass {
            transmittance,
            index,
        } => {
            let mut v: Vec<f64> = transmittance.map(convert::glass_transmissivity).to_vec();
            if let Some(n) = index {
                v.push(*n);
            }
            v
        }
        Kind::Trans {
            diffuse,
            specularity,
            roughness,
            diffuse_transmittance,
            specular_transmittance,
            tint,
        } => {
            let (c, s, t, ts) = convert::trans_params(
                *diffuse,
                *specularity,
                *diffuse_transmittance,
                *specular_transmittance,
            )
            .unwrap_or((0.0, 0.0, 0.0, 0.0));
            vec![c * tint[0], c * tint[1], c * tint[2], s, *roughness, t, ts]
        }
        Kind::Light { radiance } => radiance.to_vec(),
        Kind::Glow {
            radiance,
            max_radius,
        } => vec![radiance[0], radiance[1], radiance[2], *max_radius],
        Kind::Spotlight {
            radiance,
            angle,
            direction,
        } => {
            vec![
                radiance[0],
                radiance[1],
                radiance[2],
                *angle,
                direction[0],
                direction[1],
                direction[2],
            ]
        }
    }
}

/// Whether a picture file is a sky picture (for listing).
pub fn is_sky(p: &Picture) -> bool {
    p.usage == PictureUse::Sky
}

/// The material codes a MOG stream uses (`material CODE` records), each
/// with where it is first used, in order of first use.
pub fn codes_in_mog(text: &str, file: &str) -> Vec<(String, Option<Loc>)> {
    let mut out: Vec<(String, Option<Loc>)> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        let mut w = t.split_whitespace();
        if w.next() == Some("material") {
            if let Some(code) = w.next() {
                if !out.iter().any(|(c, _)| c == code) {
                    let col = line.len() - t.len() + t.find(code).unwrap_or(0) + 1;
                    out.push((
                        code.to_string(),
                        Some(Loc {
                            file: file.to_string(),
                            line: i as u32 + 1,
                            col: col as u32,
                        }),
                    ));
                }
            }
        }
    }
    out
}
