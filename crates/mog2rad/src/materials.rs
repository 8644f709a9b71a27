//! The materials given with `-M FILE`: which codes are defined, and which of
//! them are *opaque*, i.e. safe for overlapping primitives.
//!
//! Overlaps are only right for surfaces that merely reflect: a ray can never
//! see the hidden half of a sphere inside an opaque cylinder. A light source
//! (`light`, `glow`, `illum`, `spotlight`) counts its overlapping area twice;
//! a transmitting surface (`glass`, `trans`, `dielectric`, `interface`,
//! `mist`, the `*func`/`*data` variants that transmit, BSDF materials,
//! prisms) shows the buried parts through itself; `antimatter` changes
//! meaning with overlap. So the opaque types are exactly the reflectors:
//! `plastic`, `metal`, `plastic2`, `metal2`, `plasfunc`, `metfunc`,
//! `plasdata`, `metdata`, `ashik2` and `mirror`. An `alias` is resolved to
//! what it names; a mixture (`mixfunc`, ...) is opaque only when both of its
//! materials are.
//!
//! This is a small reader of Radiance primitive syntax of our own: the
//! shared scene parser (`radscene`) was still being written when this was,
//! and a material table needs only names, types and string arguments.

use std::collections::BTreeMap;

/// One modifier definition from the material file.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialDef {
    pub modifier: String,
    pub typ: String,
    pub strings: Vec<String>,
    /// `file:line:col` of the definition.
    pub loc: String,
}

/// The material table of a `-M` file.
#[derive(Debug, Clone, Default)]
pub struct Materials {
    defs: BTreeMap<String, MaterialDef>,
}

const OPAQUE: &[&str] = &[
    "plastic", "metal", "plastic2", "metal2", "plasfunc", "metfunc", "plasdata", "metdata",
    "ashik2", "mirror",
];
const NON_OPAQUE: &[&str] = &[
    "glass",
    "trans",
    "trans2",
    "transfunc",
    "transdata",
    "dielectric",
    "interface",
    "mist",
    "light",
    "glow",
    "illum",
    "spotlight",
    "BRTDfunc",
    "BSDF",
    "aBSDF",
    "WGMDfunc",
    "prism1",
    "prism2",
    "antimatter",
    "direct1",
    "direct2",
];
const MIXTURES: &[&str] = &["mixfunc", "mixdata", "mixtext", "mixpict"];
const MODIFIERS_NOT_MATERIALS: &[&str] = &[
    "texfunc",
    "texdata",
    "brightfunc",
    "brightdata",
    "brighttext",
    "colorpict",
    "colorfunc",
    "colordata",
    "colortext",
    "spectrum",
    "specfile",
    "specfunc",
    "specdata",
    "specpict",
];
const SURFACES: &[&str] = &[
    "polygon", "cone", "sphere", "ring", "cylinder", "instance", "cup", "bubble", "tube", "mesh",
    "source",
];

/// How a material code resolves.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Opacity {
    Opaque,
    /// Not opaque, with the Radiance type that makes it so.
    NonOpaque(String),
}

impl Materials {
    /// Reads Radiance primitives from `text`; `file` names it in messages.
    pub fn parse(text: &str, file: &str) -> Result<Materials, String> {
        let toks = tokens(text, file)?;
        let mut m = Materials::default();
        let mut i = 0;
        let take = |i: &mut usize, what: &str| -> Result<(String, u32, u32), String> {
            let t = toks
                .get(*i)
                .cloned()
                .ok_or_else(|| format!("{file}: unexpected end of file; expected {what}"))?;
            *i += 1;
            Ok(t)
        };
        let count = |i: &mut usize, what: &str| -> Result<usize, String> {
            let (t, l, c) = take(i, what)?;
            t.parse::<usize>()
                .map_err(|_| format!("{file}:{l}:{c}: expected {what}, found '{t}'"))
        };
        while i < toks.len() {
            let (modifier, l, c) = take(&mut i, "a modifier")?;
            let (typ, tl, tc) = take(&mut i, "a type")?;
            let (name, _, _) = take(&mut i, "an identifier")?;
            let loc = format!("{file}:{l}:{c}");
            if typ == "alias" {
                let (target, _, _) = take(&mut i, "the aliased modifier")?;
                m.defs.insert(
                    name,
                    MaterialDef {
                        modifier,
                        typ,
                        strings: vec![target],
                        loc,
                    },
                );
                continue;
            }
            let known = OPAQUE.contains(&typ.as_str())
                || NON_OPAQUE.contains(&typ.as_str())
                || MIXTURES.contains(&typ.as_str())
                || MODIFIERS_NOT_MATERIALS.contains(&typ.as_str())
                || SURFACES.contains(&typ.as_str());
            if !known {
                return Err(format!(
                    "{file}:{tl}:{tc}: unknown Radiance type '{typ}'; expected a primitive type"
                ));
            }
            let ns = count(&mut i, "the number of string arguments")?;
            let mut strings = Vec::with_capacity(ns);
            for _ in 0..ns {
                strings.push(take(&mut i, "a string argument")?.0);
            }
            let ni = count(&mut i, "the number of integer arguments")?;
            for _ in 0..ni {
                take(&mut i, "an integer argument")?;
            }
            let nr = count(&mut i, "the number of real arguments")?;
            for _ in 0..nr {
                let (t, l, c) = take(&mut i, "a real argument")?;
                t.parse::<f64>().map_err(|_| {
                    format!("{file}:{l}:{c}: expected a real argument, found '{t}'")
                })?;
            }
            if !SURFACES.contains(&typ.as_str()) {
                m.defs.insert(
                    name,
                    MaterialDef {
                        modifier,
                        typ,
                        strings,
                        loc,
                    },
                );
            }
        }
        Ok(m)
    }

    pub fn is_defined(&self, code: &str) -> bool {
        self.defs.contains_key(code)
    }

    /// Every defined modifier name, sorted.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.defs.keys().map(String::as_str)
    }

    /// Whether surfaces of `code` may overlap. `Err` when `code` is not a
    /// material (undefined, or a pattern or texture).
    pub fn opacity(&self, code: &str) -> Result<Opacity, String> {
        self.opacity_depth(code, 0)
    }

    fn opacity_depth(&self, code: &str, depth: usize) -> Result<Opacity, String> {
        if depth > 64 {
            return Err(format!("alias loop through '{code}'"));
        }
        let d = self
            .defs
            .get(code)
            .ok_or_else(|| format!("material '{code}' is not defined"))?;
        let t = d.typ.as_str();
        if t == "alias" {
            return self.opacity_depth(&d.strings[0], depth + 1);
        }
        if OPAQUE.contains(&t) {
            return Ok(Opacity::Opaque);
        }
        if NON_OPAQUE.contains(&t) {
            return Ok(Opacity::NonOpaque(t.to_string()));
        }
        if MIXTURES.contains(&t) {
            for s in d.strings.iter().take(2) {
                if s == "void" {
                    return Ok(Opacity::NonOpaque(format!("{t} with void")));
                }
                if let Opacity::NonOpaque(why) = self.opacity_depth(s, depth + 1)? {
                    return Ok(Opacity::NonOpaque(why));
                }
            }
            return Ok(Opacity::Opaque);
        }
        Err(format!("'{code}' ({}) is a '{t}', not a material", d.loc))
    }
}

/// Radiance's word splitting: white space, `#` comments to the end of the
/// line (at the start of a primitive), and double-quoted words.
fn tokens(text: &str, file: &str) -> Result<Vec<(String, u32, u32)>, String> {
    let mut out = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let ln = ln as u32 + 1;
        let trimmed = line.trim_start();
        if trimmed.starts_with('#') {
            continue;
        }
        if trimmed.starts_with('!') {
            let col = (line.len() - trimmed.len()) as u32 + 1;
            return Err(format!(
                "{file}:{ln}:{col}: command '{trimmed}' in a material file; expected plain primitives (expand it first, e.g. with xform -e)"
            ));
        }
        let b = line.as_bytes();
        let mut k = 0;
        while k < b.len() {
            if b[k].is_ascii_whitespace() {
                k += 1;
                continue;
            }
            let start = k;
            if b[k] == b'"' {
                k += 1;
                while k < b.len() && b[k] != b'"' {
                    k += 1;
                }
                out.push((line[start + 1..k].to_string(), ln, start as u32 + 1));
                k += 1;
            } else {
                while k < b.len() && !b[k].is_ascii_whitespace() {
                    k += 1;
                }
                out.push((line[start..k].to_string(), ln, start as u32 + 1));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIB: &str = "# materials\nvoid plastic red\n0\n0\n5 .5 .1 .1 0 0\n\nvoid glass pane\n0 0 3 .9 .9 .9\n\
void light lamp 0 0 3 10 10 10\nvoid alias brick red\nvoid alias window pane\n\
void mixfunc mixed 4 red pane m .\n0 0\nvoid mixfunc solid 4 red red m . 0 0\nvoid brightfunc pat 2 f x.cal 0 0\n\
red polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n";

    #[test]
    fn classifies_by_radiance_type() {
        let m = Materials::parse(LIB, "lib.mat").unwrap();
        assert_eq!(m.opacity("red"), Ok(Opacity::Opaque));
        assert_eq!(m.opacity("brick"), Ok(Opacity::Opaque));
        assert_eq!(m.opacity("pane"), Ok(Opacity::NonOpaque("glass".into())));
        assert_eq!(m.opacity("window"), Ok(Opacity::NonOpaque("glass".into())));
        assert_eq!(m.opacity("lamp"), Ok(Opacity::NonOpaque("light".into())));
        assert_eq!(m.opacity("mixed"), Ok(Opacity::NonOpaque("glass".into())));
        assert_eq!(m.opacity("solid"), Ok(Opacity::Opaque));
        assert!(m.opacity("pat").unwrap_err().contains("not a material"));
        assert!(m.opacity("nothing").unwrap_err().contains("not defined"));
        assert!(!m.is_defined("p"), "surfaces are not materials");
        assert_eq!(m.names().count(), 8);
    }

    #[test]
    fn bad_files_are_located() {
        let e = Materials::parse("void plastic red\n0\n0\nfive 1 2 3 4 5\n", "x.mat").unwrap_err();
        assert_eq!(
            e,
            "x.mat:4:1: expected the number of real arguments, found 'five'"
        );
        let e = Materials::parse("void plastik red 0 0 0\n", "x.mat").unwrap_err();
        assert!(
            e.starts_with("x.mat:1:6: unknown Radiance type 'plastik'"),
            "{e}"
        );
        let e = Materials::parse("  !genbox a b 1 1 1\n", "x.mat").unwrap_err();
        assert!(e.starts_with("x.mat:1:3: command"), "{e}");
        assert!(Materials::parse("void plastic red 0 0 5 1 1\n", "x.mat")
            .unwrap_err()
            .contains("end of file"));
    }
}
