//! IES LM-63 photometry to Radiance luminaires, and the luminaire library.
//!
//! * [`convert`]: what Radiance's `ies2rad` writes for a photometric file
//!   (a `brightdata` distribution over `source.cal`, a `light`, the
//!   emitting surfaces) and the candela data file, as text.
//! * [`lamps`]: lamp colours from a table in the layout of Radiance's
//!   `lamp.tab`, matched against the file's lamp keywords as ies2rad does.
//! * [`report`]: the totals a designer checks, as JSON.
//! * [`library`]: the luminaire library of `libraries/luminaires/`, by
//!   name: a model-conversion step asks it for the Radiance text of the
//!   fixtures a scene uses.
//!
//! ```
//! let ies = b"IESNA:LM-63-2002
//! [TEST] doc
//! [MANUFAC] example
//! TILT=NONE
//! 1 -1 1 3 1 1 2 0.5 0.5 0
//! 1 1 40
//! 0 45 90
//! 0
//! 1000 700 0
//! ";
//! let p = lm63::Photometry::parse(ies, "panel.ies").unwrap();
//! let opts = ies2lum::convert::Options { name: "panel".into(), ..Default::default() };
//! let lum = ies2lum::convert::convert(&p, &opts).unwrap();
//! assert!(lum.rad.contains("'void' brightdata 'panel_dist'"));
//! assert!(lum.rad.contains("'panel_light' polygon 'panel.d'"));
//! // the data file holds candela / 179 (Radiance's white efficacy)
//! assert!(lum.dat.ends_with("\t5.58659217877095\t3.910614525139665\t0\n"));
//! ```
#![warn(missing_docs)]

pub mod convert;
pub mod lamps;
pub mod library;
pub mod report;
