//! MOG ("My Own Geometry"): the neutral, readable text geometry format of the
//! toolchain, and the library every MOG tool is built on.
//!
//! The format is specified in `docs/formats/mog.md`.

pub mod record;

pub use record::*;
