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
//! The file is read with the workspace's Radiance scene parser
//! (`radscene`), so its syntax, quoting, `!command` lines and type names are
//! exactly those `oconv` accepts.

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

/// How a material code resolves.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Opacity {
    Opaque,
    /// Not opaque, with the Radiance type that makes it so.
    NonOpaque(String),
}

impl Materials {
    /// Reads Radiance primitives from `text`; `file` names it in messages.
    /// Surfaces in the file are allowed (a lamp's geometry) and ignored.
    pub fn parse(text: &str, file: &str) -> Result<Materials, String> {
        let prims = radscene::parse_str(text, file).map_err(|e| e.to_string())?;
        let mut m = Materials::default();
        for p in prims {
            if radscene::is_surface_type(&p.ptype) {
                continue;
            }
            let def = MaterialDef {
                modifier: p.modifier,
                typ: p.ptype,
                strings: p.sargs,
                loc: p.loc.to_string(),
            };
            m.defs.insert(p.ident, def);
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
            "x.mat:4:1: expected the number of real arguments for 'red', found 'five'"
        );
        let e = Materials::parse("void plastik red 0 0 0\n", "x.mat").unwrap_err();
        assert!(e.starts_with("x.mat:1:") && e.contains("plastik"), "{e}");
        assert!(Materials::parse("void plastic red 0 0 5 1 1\n", "x.mat").is_err());
    }
}
