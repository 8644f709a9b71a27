//! The seam between the tracer and the pattern module ([`crate::pattern`]:
//! Radiance's brightfunc, colorfunc, texfunc, ...data and colorpict on top of
//! the `radcal` function language). The tracer only ever hands a
//! [`HitInfo`] in and takes a [`Shading`] out, so the two halves are built
//! and tested separately; this module names the few things it uses.

pub use crate::pattern::{
    build, is_pattern_type, Files as PatternFiles, HitInfo, Pattern as Apply, PatternError, Shading,
};
