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
use std::fmt;

/// One modifier definition from the material file.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialDef {
    /// Its own modifier.
    pub modifier: String,
    /// Its Radiance type.
    pub typ: String,
    /// Its string arguments.
    pub strings: Vec<String>,
    /// Where the definition is.
    pub loc: radscene::Loc,
}

/// Why a code has no opacity.
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialError {
    /// Aliases naming each other.
    AliasLoop {
        /// A code on the loop.
        code: String,
    },
    /// The code is not defined in the file.
    Undefined {
        /// The code.
        code: String,
    },
    /// The code names a pattern, texture or other non-material.
    NotAMaterial {
        /// The code.
        code: String,
        /// Its Radiance type.
        typ: String,
        /// Where it is defined.
        loc: radscene::Loc,
    },
}

impl fmt::Display for MaterialError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MaterialError::AliasLoop { code } => write!(f, "alias loop through '{code}'"),
            MaterialError::Undefined { code } => write!(f, "material '{code}' is not defined"),
            MaterialError::NotAMaterial { code, typ, loc } => {
                write!(f, "'{code}' ({loc}) is a '{typ}', not a material")
            }
        }
    }
}

impl std::error::Error for MaterialError {}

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
    /// Only reflects: overlaps are invisible.
    Opaque,
    /// Not opaque, with the Radiance type that makes it so.
    NonOpaque(String),
}

impl Materials {
    /// Reads Radiance primitives from `text`; `file` names it in messages.
    /// Surfaces in the file are allowed (a lamp's geometry) and ignored.
    pub fn parse(text: &str, file: &str) -> Result<Materials, radscene::ParseError> {
        let prims = radscene::parse_str(text, file)?;
        let mut m = Materials::default();
        for p in prims {
            if radscene::is_surface_type(&p.ptype) {
                continue;
            }
            let def = MaterialDef {
                modifier: p.modifier,
                typ: p.ptype,
                strings: p.sargs,
                loc: p.loc,
            };
            m.defs.insert(p.ident, def);
        }
        Ok(m)
    }

    /// True when the file defines `code`.
    pub fn is_defined(&self, code: &str) -> bool {
        self.defs.contains_key(code)
    }

    /// Every defined modifier name, sorted.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.defs.keys().map(String::as_str)
    }

    /// Whether surfaces of `code` may overlap. `Err` when `code` is not a
    /// material (undefined, or a pattern or texture).
    pub fn opacity(&self, code: &str) -> Result<Opacity, MaterialError> {
        self.opacity_depth(code, 0)
    }

    fn opacity_depth(&self, code: &str, depth: usize) -> Result<Opacity, MaterialError> {
        if depth > 64 {
            return Err(MaterialError::AliasLoop { code: code.into() });
        }
        let d = self
            .defs
            .get(code)
            .ok_or_else(|| MaterialError::Undefined { code: code.into() })?;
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
        Err(MaterialError::NotAMaterial {
            code: code.into(),
            typ: t.into(),
            loc: d.loc.clone(),
        })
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
        let e = m.opacity("pat").unwrap_err();
        assert!(
            matches!(&e, MaterialError::NotAMaterial { typ, loc, .. } if typ == "brightfunc" && loc.line == 15)
        );
        assert_eq!(
            e.to_string(),
            "'pat' (lib.mat:15:1) is a 'brightfunc', not a material"
        );
        assert_eq!(
            m.opacity("nothing"),
            Err(MaterialError::Undefined {
                code: "nothing".into()
            })
        );
        assert!(!m.is_defined("p"), "surfaces are not materials");
        assert_eq!(m.names().count(), 8);
    }

    #[test]
    fn bad_files_are_located() {
        let e = Materials::parse("void plastic red\n0\n0\nfive 1 2 3 4 5\n", "x.mat").unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.mat:4:1: expected the number of real arguments for 'red', found 'five'"
        );
        assert_eq!((e.loc.line, e.loc.col), (4, 1));
        let e = Materials::parse("void plastik red 0 0 0\n", "x.mat").unwrap_err();
        assert!(e.loc.line == 1 && e.message.contains("plastik"), "{e}");
        assert!(Materials::parse("void plastic red 0 0 5 1 1\n", "x.mat").is_err());
    }
}
