//! The material index (`libraries/materials/index.toml`, format in
//! `docs/formats/material-index.md`): codes to data-sheet quantities,
//! pictures, backgrounds and sources, read into checked types.
//!
//! Reading is two steps: serde reads the TOML shape (unknown keys are
//! errors, so a misspelt quantity never silently falls back to a default),
//! then `Index::from_raw` checks every quantity against its physical
//! bounds and turns it into a [`Kind`] that can only hold valid values.

use crate::convert;
use crate::error::{Error, Loc};
use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

/// The index format version this crate reads.
pub const FORMAT: i64 = 1;

/// A checked material index.
#[derive(Debug, Clone, PartialEq)]
pub struct Index {
    /// Sources cited by entries: key to citation.
    pub sources: BTreeMap<String, String>,
    /// Pictures by name.
    pub pictures: BTreeMap<String, Picture>,
    /// Materials by code.
    pub materials: BTreeMap<String, Material>,
    /// Sky backgrounds by name.
    pub backgrounds: BTreeMap<String, Background>,
}

/// What a picture is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PictureUse {
    /// A colour picture (texture) multiplying a material's colour; its
    /// mean grey is 1, so the material keeps its data-sheet reflectance.
    Colour,
    /// A bump picture: red and green perturb the normal, 0.5 is none.
    Bump,
    /// A 360-degree sky picture (equirectangular, 2:1).
    Sky,
}

/// A picture of the library.
#[derive(Debug, Clone, PartialEq)]
pub struct Picture {
    /// Its name in the index.
    pub name: String,
    /// Path relative to the library root (`libraries/`).
    pub file: String,
    /// What it is for.
    pub usage: PictureUse,
    /// The generator recipe that makes it (`radlib generate`).
    pub recipe: String,
    /// Bump pictures: the texdata files made from it (u then v), relative
    /// to the library root.
    pub data: Vec<String>,
    /// Where the entry is.
    pub loc: Loc,
}

/// A material entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// The material code (the Radiance modifier name).
    pub code: String,
    /// A short name, e.g. `white-paint`.
    pub name: String,
    /// What it is, for people.
    pub description: String,
    /// Source keys (into [`Index::sources`]).
    pub sources: Vec<String>,
    /// The checked quantities.
    pub kind: Kind,
    /// A colour picture and its size on the surface.
    pub picture: Option<Mapping>,
    /// A bump picture, its size and strength.
    pub bump: Option<Bump>,
    /// Where the entry is.
    pub loc: Loc,
}

/// A picture mapped on a surface: one picture covers `size` metres
/// (width along the surface's horizontal, height up it).
#[derive(Debug, Clone, PartialEq)]
pub struct Mapping {
    /// Picture name.
    pub picture: String,
    /// Width and height in metres.
    pub size: [f64; 2],
}

/// A bump picture on a surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Bump {
    /// Picture name.
    pub picture: String,
    /// Width and height in metres.
    pub size: [f64; 2],
    /// The thesis's multiplier: a channel at 1 (or 0) tilts the normal by
    /// `strength` (a perturbation of that length is added to the unit normal).
    pub strength: f64,
}

/// The checked quantities of a material, by the Radiance type it becomes.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// Non-metal: diffuse reflectance per channel, specular reflectance
    /// (uncoloured), roughness (rms facet slope).
    Plastic {
        /// Diffuse reflectance r g b.
        diffuse: [f64; 3],
        /// Specular reflectance at normal incidence.
        specularity: f64,
        /// Roughness.
        roughness: f64,
    },
    /// Metal: total reflectance per channel, the fraction of it specular.
    Metal {
        /// Total reflectance r g b.
        reflectance: [f64; 3],
        /// Specular fraction.
        specularity: f64,
        /// Roughness.
        roughness: f64,
    },
    /// Perfect mirror of a reflectance.
    Mirror {
        /// Reflectance r g b.
        reflectance: [f64; 3],
    },
    /// Thin glass of a normal transmittance.
    Glass {
        /// Normal transmittance r g b (data sheet Tn).
        transmittance: [f64; 3],
        /// Refractive index (Radiance's default 1.52 when absent).
        index: Option<f64>,
    },
    /// Translucent: measured diffuse and specular reflection and
    /// transmission at normal incidence, and a tint of grey 1.
    Trans {
        /// Diffuse reflectance.
        diffuse: f64,
        /// Specular reflectance.
        specularity: f64,
        /// Roughness.
        roughness: f64,
        /// Diffuse transmittance.
        diffuse_transmittance: f64,
        /// Specular (regular) transmittance.
        specular_transmittance: f64,
        /// Colour that tints every part, normalised to grey 1.
        tint: [f64; 3],
    },
    /// A light source surface: radiance r g b in W/sr/m2 (Radiance units,
    /// luminance / 179).
    Light {
        /// Radiance r g b.
        radiance: [f64; 3],
    },
    /// A glowing surface, a light source only within `max_radius`.
    Glow {
        /// Radiance r g b.
        radiance: [f64; 3],
        /// Radius of influence, m (0: never a source).
        max_radius: f64,
    },
    /// A light emitting into a cone.
    Spotlight {
        /// Radiance r g b.
        radiance: [f64; 3],
        /// Full cone angle, degrees.
        angle: f64,
        /// Aim direction.
        direction: [f64; 3],
    },
}

impl Kind {
    /// The Radiance material type.
    pub fn radiance_type(&self) -> &'static str {
        match self {
            Kind::Plastic { .. } => "plastic",
            Kind::Metal { .. } => "metal",
            Kind::Mirror { .. } => "mirror",
            Kind::Glass { .. } => "glass",
            Kind::Trans { .. } => "trans",
            Kind::Light { .. } => "light",
            Kind::Glow { .. } => "glow",
            Kind::Spotlight { .. } => "spotlight",
        }
    }

    /// Whether the material emits light.
    pub fn is_emitter(&self) -> bool {
        matches!(
            self,
            Kind::Light { .. } | Kind::Glow { .. } | Kind::Spotlight { .. }
        )
    }
}

/// A sky background: a 360-degree picture on the sky source, or a matt
/// RGB colour; either keeps genrad's brightness (`skyfunc`).
#[derive(Debug, Clone, PartialEq)]
pub struct Background {
    /// Its name.
    pub name: String,
    /// What it shows.
    pub description: String,
    /// The sky picture (a [`Picture`] of use `sky`), or none for a colour.
    pub picture: Option<String>,
    /// The matt colour (any scale; only its chromaticity is used).
    pub rgb: Option<[f64; 3]>,
    /// Where the entry is.
    pub loc: Loc,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIndex {
    format: i64,
    #[serde(default)]
    sources: BTreeMap<String, String>,
    #[serde(default)]
    pictures: BTreeMap<String, Spanned<RawPicture>>,
    #[serde(default)]
    materials: BTreeMap<String, Spanned<RawMaterial>>,
    #[serde(default)]
    backgrounds: BTreeMap<String, Spanned<RawBackground>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPicture {
    file: String,
    #[serde(rename = "use")]
    usage: PictureUse,
    recipe: String,
    #[serde(default)]
    data: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBackground {
    description: String,
    picture: Option<String>,
    rgb: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    name: String,
    description: String,
    #[serde(rename = "type")]
    typ: String,
    #[serde(default)]
    source: Vec<String>,
    reflectance: Option<f64>,
    rgb: Option<[f64; 3]>,
    colour: Option<String>,
    specularity: Option<f64>,
    roughness: Option<f64>,
    transmittance: Option<f64>,
    rgb_transmittance: Option<[f64; 3]>,
    refractive_index: Option<f64>,
    diffuse_transmittance: Option<f64>,
    specular_transmittance: Option<f64>,
    luminance: Option<f64>,
    radiance: Option<[f64; 3]>,
    max_radius: Option<f64>,
    angle: Option<f64>,
    direction: Option<[f64; 3]>,
    picture: Option<String>,
    picture_size: Option<[f64; 2]>,
    bump: Option<String>,
    bump_size: Option<[f64; 2]>,
    bump_strength: Option<f64>,
}

/// Byte offset to 1-based line and column.
pub(crate) fn loc_at(file: &str, text: &str, offset: usize) -> Loc {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(offset, |p| offset - p - 1) + 1;
    Loc {
        file: file.to_string(),
        line: line as u32,
        col: col as u32,
    }
}

impl Index {
    /// Parses and checks index text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Index, Error> {
        let raw: RawIndex = toml::from_str(text).map_err(|e| Error::Parse {
            loc: loc_at(file, text, e.span().map_or(0, |s| s.start)),
            message: e.message().trim_end_matches('\n').to_string(),
        })?;
        Index::from_raw(raw, text, file)
    }

    fn from_raw(raw: RawIndex, text: &str, file: &str) -> Result<Index, Error> {
        let at = |s: &std::ops::Range<usize>| loc_at(file, text, s.start);
        if raw.format != FORMAT {
            return Err(Error::Parse {
                loc: loc_at(file, text, text.find("format").unwrap_or(0)),
                message: format!("format {} is not known, expected {FORMAT}", raw.format),
            });
        }
        let mut pictures = BTreeMap::new();
        for (name, sp) in raw.pictures {
            let loc = at(&sp.span());
            let p = sp.into_inner();
            let want = if p.usage == PictureUse::Bump { 2 } else { 0 };
            if p.data.len() != want {
                return Err(Error::invalid(
                    &loc,
                    &name,
                    format!(
                        "a {} picture takes {want} data files, found {}",
                        use_name(p.usage),
                        p.data.len()
                    ),
                ));
            }
            pictures.insert(
                name.clone(),
                Picture {
                    name,
                    file: p.file,
                    usage: p.usage,
                    recipe: p.recipe,
                    data: p.data,
                    loc,
                },
            );
        }
        let mut materials = BTreeMap::new();
        for (code, sp) in raw.materials {
            let loc = at(&sp.span());
            let m = check_material(&code, sp.into_inner(), &loc, &pictures, &raw.sources)?;
            materials.insert(code, m);
        }
        let mut backgrounds = BTreeMap::new();
        for (name, sp) in raw.backgrounds {
            let loc = at(&sp.span());
            let b = sp.into_inner();
            match (&b.picture, &b.rgb) {
                (Some(p), None) => match pictures.get(p) {
                    Some(pic) if pic.usage == PictureUse::Sky => {}
                    Some(_) => {
                        return Err(Error::invalid(
                            &loc,
                            &name,
                            format!("picture '{p}' is not a sky picture"),
                        ))
                    }
                    None => {
                        return Err(Error::invalid(
                            &loc,
                            &name,
                            format!("no picture '{p}' in the index"),
                        ))
                    }
                },
                (None, Some(c)) => {
                    if c.iter().any(|v| !v.is_finite() || *v < 0.0) || convert::grey(*c) <= 0.0 {
                        return Err(Error::invalid(
                            &loc,
                            &name,
                            "rgb must be non-negative with a positive grey",
                        ));
                    }
                }
                _ => {
                    return Err(Error::invalid(
                        &loc,
                        &name,
                        "a background takes exactly one of 'picture' and 'rgb'",
                    ))
                }
            }
            backgrounds.insert(
                name.clone(),
                Background {
                    name,
                    description: b.description,
                    picture: b.picture,
                    rgb: b.rgb,
                    loc,
                },
            );
        }
        Ok(Index {
            sources: raw.sources,
            pictures,
            materials,
            backgrounds,
        })
    }
}

fn use_name(u: PictureUse) -> &'static str {
    match u {
        PictureUse::Colour => "colour",
        PictureUse::Bump => "bump",
        PictureUse::Sky => "sky",
    }
}

/// Which keys each type takes (besides name, description, type, source and
/// the picture keys, which every reflecting type takes).
fn allowed(typ: &str) -> Option<&'static [&'static str]> {
    Some(match typ {
        "plastic" | "metal" => &["reflectance", "rgb", "colour", "specularity", "roughness"],
        "mirror" => &["reflectance", "rgb", "colour"],
        "glass" => &["transmittance", "rgb_transmittance", "refractive_index"],
        "trans" => &[
            "reflectance",
            "rgb",
            "colour",
            "specularity",
            "roughness",
            "diffuse_transmittance",
            "specular_transmittance",
        ],
        "light" => &["luminance", "radiance", "rgb", "colour"],
        "glow" => &["luminance", "radiance", "rgb", "colour", "max_radius"],
        "spotlight" => &[
            "luminance",
            "radiance",
            "rgb",
            "colour",
            "angle",
            "direction",
        ],
        _ => return None,
    })
}

fn check_material(
    code: &str,
    m: RawMaterial,
    loc: &Loc,
    pictures: &BTreeMap<String, Picture>,
    sources: &BTreeMap<String, String>,
) -> Result<Material, Error> {
    let bad = |msg: String| Error::invalid(loc, code, msg);
    if !code
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "_.-+".contains(c))
        || code.is_empty()
    {
        return Err(bad(format!(
            "'{code}' is not a valid code (letters, digits and _ . - + only)"
        )));
    }
    let Some(keys) = allowed(&m.typ) else {
        return Err(bad(format!(
            "type '{}' is not known, expected plastic, metal, mirror, glass, trans, light, glow or spotlight",
            m.typ
        )));
    };
    let given: Vec<(&str, bool)> = vec![
        ("reflectance", m.reflectance.is_some()),
        ("rgb", m.rgb.is_some()),
        ("colour", m.colour.is_some()),
        ("specularity", m.specularity.is_some()),
        ("roughness", m.roughness.is_some()),
        ("transmittance", m.transmittance.is_some()),
        ("rgb_transmittance", m.rgb_transmittance.is_some()),
        ("refractive_index", m.refractive_index.is_some()),
        ("diffuse_transmittance", m.diffuse_transmittance.is_some()),
        ("specular_transmittance", m.specular_transmittance.is_some()),
        ("luminance", m.luminance.is_some()),
        ("radiance", m.radiance.is_some()),
        ("max_radius", m.max_radius.is_some()),
        ("angle", m.angle.is_some()),
        ("direction", m.direction.is_some()),
    ];
    for (k, present) in given {
        if present && !keys.contains(&k) {
            return Err(bad(format!("'{k}' does not apply to type '{}'", m.typ)));
        }
    }
    for s in &m.source {
        if !sources.contains_key(s) {
            return Err(bad(format!("source '{s}' is not in [sources]")));
        }
    }
    let unit = |k: &str, v: f64| -> Result<f64, Error> {
        if v.is_finite() && (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(bad(format!("{k} {v} is outside 0..1")))
        }
    };
    let unit3 = |k: &str, v: [f64; 3]| -> Result<[f64; 3], Error> {
        for c in v {
            unit(k, c)?;
        }
        Ok(v)
    };
    // The colour: rgb, or a named colour (scaled to `reflectance` when both
    // are given), or a grey reflectance.
    let colour = |what: &str| -> Result<Option<[f64; 3]>, Error> {
        let c = match (&m.rgb, &m.colour, m.reflectance) {
            (Some(_), Some(_), _) => return Err(bad("give 'rgb' or 'colour', not both".into())),
            (Some(_), None, Some(_)) => {
                return Err(bad("give 'rgb' or 'reflectance', not both".into()))
            }
            (Some(c), None, None) => Some(*c),
            (None, Some(name), r) => {
                let Some(c) = convert::named_colour(name) else {
                    let near = nearest(name, convert::NAMED_COLOURS.iter().map(|(n, _)| *n));
                    return Err(bad(format!(
                        "colour '{name}' is not known (closest: {})",
                        near.join(", ")
                    )));
                };
                match r {
                    Some(r) => {
                        let g = convert::grey(c);
                        Some(c.map(|v| v * r / g))
                    }
                    None => Some(c),
                }
            }
            (None, None, Some(r)) => Some([r; 3]),
            (None, None, None) => None,
        };
        match c {
            Some(c) => Ok(Some(unit3(what, c)?)),
            None => Ok(None),
        }
    };
    let spec = unit("specularity", m.specularity.unwrap_or(0.0))?;
    let rough = m.roughness.unwrap_or(0.0);
    if !rough.is_finite() || !(0.0..=1.0).contains(&rough) {
        return Err(bad(format!("roughness {rough} is outside 0..1")));
    }
    let need = |c: Option<[f64; 3]>, what: &str| {
        c.ok_or_else(|| bad(format!("type '{}' needs {what}", m.typ)))
    };
    let emitted = |m: &RawMaterial| -> Result<[f64; 3], Error> {
        let tint = match (&m.rgb, &m.colour) {
            (Some(c), None) => *c,
            (None, Some(name)) => convert::named_colour(name)
                .ok_or_else(|| bad(format!("colour '{name}' is not known")))?,
            (None, None) => [1.0; 3],
            _ => return Err(bad("give 'rgb' or 'colour', not both".into())),
        };
        let g = convert::grey(tint);
        if tint.iter().any(|v| !v.is_finite() || *v < 0.0) || g <= 0.0 {
            return Err(bad(
                "the light's colour must be non-negative with a positive grey".into(),
            ));
        }
        let rad = match (m.luminance, m.radiance) {
            (Some(l), None) if l.is_finite() && l > 0.0 => {
                tint.map(|v| v / g * l / convert::EFFICACY)
            }
            (None, Some(r))
                if r.iter().all(|v| v.is_finite() && *v >= 0.0) && r.iter().any(|v| *v > 0.0) =>
            {
                if m.rgb.is_some() || m.colour.is_some() {
                    return Err(bad(
                        "'radiance' is r g b already: no 'rgb' or 'colour' with it".into(),
                    ));
                }
                r
            }
            (None, None) => {
                return Err(bad(format!(
                    "type '{}' needs 'luminance' (cd/m2) or 'radiance' (W/sr/m2)",
                    m.typ
                )))
            }
            (Some(_), Some(_)) => {
                return Err(bad("give 'luminance' or 'radiance', not both".into()))
            }
            _ => return Err(bad("the emitted quantity must be positive".into())),
        };
        Ok(rad)
    };
    let kind = match m.typ.as_str() {
        "plastic" => {
            let diffuse = need(
                colour("diffuse reflectance")?,
                "'reflectance', 'rgb' or 'colour'",
            )?;
            if diffuse.iter().any(|d| d + spec > 1.0 + 1e-12) {
                return Err(bad(format!(
                    "diffuse reflectance plus specularity {spec} exceeds 1"
                )));
            }
            Kind::Plastic {
                diffuse,
                specularity: spec,
                roughness: rough,
            }
        }
        "metal" => Kind::Metal {
            reflectance: need(colour("reflectance")?, "'reflectance', 'rgb' or 'colour'")?,
            specularity: spec,
            roughness: rough,
        },
        "mirror" => Kind::Mirror {
            reflectance: need(colour("reflectance")?, "'reflectance', 'rgb' or 'colour'")?,
        },
        "glass" => {
            let t = match (m.transmittance, m.rgb_transmittance) {
                (Some(t), None) => [t; 3],
                (None, Some(t)) => t,
                _ => {
                    return Err(bad(
                        "type 'glass' needs one of 'transmittance' and 'rgb_transmittance'".into(),
                    ))
                }
            };
            for c in t {
                if !(c.is_finite() && c > 0.0 && c < 1.0) {
                    return Err(bad(format!("transmittance {c} is outside (0, 1)")));
                }
                // Radiance's glass cannot transmit more than a clear pane.
                if convert::glass_transmissivity(c) > 1.0 {
                    return Err(bad(format!(
                        "transmittance {c} is more than a clear pane of index 1.52 transmits ({:.4})",
                        convert::glass_transmittance(1.0)
                    )));
                }
            }
            if let Some(n) = m.refractive_index {
                if !(n.is_finite() && n > 1.0 && n < 3.0) {
                    return Err(bad(format!("refractive index {n} is outside (1, 3)")));
                }
            }
            Kind::Glass {
                transmittance: t,
                index: m.refractive_index,
            }
        }
        "trans" => {
            let c = need(
                colour("reflectance")?,
                "'reflectance', 'rgb' or 'colour' (the diffuse reflectance)",
            )?;
            let diffuse = convert::grey(c);
            let tint = if diffuse > 0.0 {
                c.map(|v| v / diffuse)
            } else {
                [1.0; 3]
            };
            let td = unit(
                "diffuse_transmittance",
                m.diffuse_transmittance.unwrap_or(0.0),
            )?;
            let ts = unit(
                "specular_transmittance",
                m.specular_transmittance.unwrap_or(0.0),
            )?;
            if convert::trans_params(diffuse, spec, td, ts).is_none() {
                return Err(bad(format!(
                    "reflectance {diffuse} + specularity {spec} + transmittances {td} + {ts} must be positive and at most 1"
                )));
            }
            if td + ts <= 0.0 {
                return Err(bad(
                    "type 'trans' needs a diffuse or specular transmittance".into(),
                ));
            }
            Kind::Trans {
                diffuse,
                specularity: spec,
                roughness: rough,
                diffuse_transmittance: td,
                specular_transmittance: ts,
                tint,
            }
        }
        "light" => Kind::Light {
            radiance: emitted(&m)?,
        },
        "glow" => {
            let r = m.max_radius.unwrap_or(0.0);
            if !(r.is_finite() && r >= 0.0) {
                return Err(bad(format!("max_radius {r} must be 0 or more")));
            }
            Kind::Glow {
                radiance: emitted(&m)?,
                max_radius: r,
            }
        }
        "spotlight" => {
            let a = m
                .angle
                .ok_or_else(|| bad("type 'spotlight' needs 'angle' (degrees)".into()))?;
            if !(a.is_finite() && a > 0.0 && a <= 360.0) {
                return Err(bad(format!("angle {a} is outside (0, 360]")));
            }
            let d = m
                .direction
                .ok_or_else(|| bad("type 'spotlight' needs 'direction'".into()))?;
            if !d.iter().all(|v| v.is_finite()) || d.iter().all(|v| *v == 0.0) {
                return Err(bad("direction must be a non-zero vector".into()));
            }
            Kind::Spotlight {
                radiance: emitted(&m)?,
                angle: a,
                direction: d,
            }
        }
        _ => unreachable!("checked by allowed()"),
    };
    let size = |k: &str, s: Option<[f64; 2]>| -> Result<[f64; 2], Error> {
        let s = s.ok_or_else(|| {
            bad(format!(
                "'{k}' (width and height in metres) is needed with the picture"
            ))
        })?;
        if s.iter().all(|v| v.is_finite() && *v > 0.0) {
            Ok(s)
        } else {
            Err(bad(format!("'{k}' must be two positive lengths")))
        }
    };
    let pic = |name: &str, want: PictureUse| -> Result<(), Error> {
        match pictures.get(name) {
            Some(p) if p.usage == want => Ok(()),
            Some(p) => Err(bad(format!(
                "picture '{name}' is a {} picture, expected {}",
                use_name(p.usage),
                use_name(want)
            ))),
            None => Err(bad(format!("no picture '{name}' in the index"))),
        }
    };
    let reflects = matches!(m.typ.as_str(), "plastic" | "metal" | "trans");
    let picture = match m.picture {
        Some(p) => {
            if !reflects {
                return Err(bad(format!("a picture does not apply to type '{}'", m.typ)));
            }
            pic(&p, PictureUse::Colour)?;
            Some(Mapping {
                picture: p,
                size: size("picture_size", m.picture_size)?,
            })
        }
        None if m.picture_size.is_some() => {
            return Err(bad("'picture_size' without 'picture'".into()))
        }
        None => None,
    };
    let bump = match m.bump {
        Some(p) => {
            if kind.is_emitter() {
                return Err(bad(format!(
                    "a bump picture does not apply to type '{}'",
                    m.typ
                )));
            }
            pic(&p, PictureUse::Bump)?;
            let strength = m.bump_strength.unwrap_or(1.0);
            if !(strength.is_finite() && strength > 0.0 && strength <= 10.0) {
                return Err(bad(format!("bump_strength {strength} is outside (0, 10]")));
            }
            Some(Bump {
                picture: p,
                size: size("bump_size", m.bump_size)?,
                strength,
            })
        }
        None if m.bump_size.is_some() || m.bump_strength.is_some() => {
            return Err(bad("'bump_size' or 'bump_strength' without 'bump'".into()))
        }
        None => None,
    };
    Ok(Material {
        code: code.to_string(),
        name: m.name,
        description: m.description,
        sources: m.source,
        kind,
        picture,
        bump,
        loc: loc.clone(),
    })
}

/// The known names closest to `name` by edit distance (up to three, all
/// those at the smallest distance first), for "did you mean" messages.
pub fn nearest<'a>(name: &str, known: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut d: Vec<(usize, &str)> = known
        .map(|k| (convert::edit_distance(name, k), k))
        .collect();
    d.sort();
    d.into_iter().take(3).map(|(_, k)| k.to_string()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "format = 1\n[sources]\nt = \"the thesis\"\n";

    fn one(body: &str) -> Result<Index, Error> {
        Index::parse(
            &format!("{HEAD}[materials.00001]\nname = \"w\"\ndescription = \"d\"\n{body}"),
            "i.toml",
        )
    }

    #[test]
    fn plastic_reads_its_quantities() {
        let i =
            one("type = \"plastic\"\nreflectance = 0.5\nspecularity = 0.02\nsource = [\"t\"]\n")
                .unwrap();
        let m = &i.materials["00001"];
        assert_eq!(
            m.kind,
            Kind::Plastic {
                diffuse: [0.5; 3],
                specularity: 0.02,
                roughness: 0.0
            }
        );
        assert_eq!((m.loc.line, m.loc.col), (4, 1));
    }

    #[test]
    fn errors_are_located_and_say_what_is_wrong() {
        let cases = [
            ("type = \"plastic\"\nreflectance = 1.5\n", "i.toml:4:1: material '00001': diffuse reflectance 1.5 is outside 0..1"),
            ("type = \"plastik\"\nreflectance = 0.5\n", "i.toml:4:1: material '00001': type 'plastik' is not known, expected plastic, metal, mirror, glass, trans, light, glow or spotlight"),
            ("type = \"glass\"\nreflectance = 0.5\n", "i.toml:4:1: material '00001': 'reflectance' does not apply to type 'glass'"),
            ("type = \"plastic\"\ncolour = \"fliage\"\n", "i.toml:4:1: material '00001': colour 'fliage' is not known (closest: foliage, black, blue)"),
            ("type = \"plastic\"\nreflectance = 0.5\nsource = [\"x\"]\n", "i.toml:4:1: material '00001': source 'x' is not in [sources]"),
            ("type = \"trans\"\nreflectance = 0.5\ndiffuse_transmittance = 0.6\n", "i.toml:4:1: material '00001': reflectance 0.5 + specularity 0 + transmittances 0.6 + 0 must be positive and at most 1"),
            ("type = \"plastic\"\nreflectance = 0.5\nspecularty = 0.1\n", "i.toml:9:1: unknown field `specularty`, expected one of"),
        ];
        for (body, want) in cases {
            let e = one(body).unwrap_err().to_string();
            assert!(e.starts_with(want), "{body:?}:\n got  {e}\n want {want}");
        }
    }

    #[test]
    fn nearest_names_come_by_edit_distance() {
        let known = ["00001", "00002", "00010", "00100", "12345"];
        assert_eq!(
            nearest("00011", known.into_iter()),
            vec!["00001", "00010", "00002"]
        );
    }
}
