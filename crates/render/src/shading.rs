//! The seam between the tracer and the pattern module ([`crate::pattern`]:
//! Radiance's brightfunc, colorfunc, texfunc, ...data and colorpict on top of
//! the `radcal` function language). The tracer only ever hands a
//! [`HitInfo`] in and takes a [`Shading`] out, so the two halves are built
//! and tested separately; this module names the few things it uses.

pub use crate::pattern::{
    is_pattern_type, Files as PatternFiles, HitInfo, Pattern as Apply, PatternError, Shading,
};

/// Builds the pattern for one primitive; the error is located.
pub fn build(prim: &radscene::Primitive, files: &PatternFiles) -> Result<Box<dyn Apply>, String> {
    crate::pattern::build(prim, files).map_err(|e| {
        let m = e.to_string();
        // Every scene error names the primitive's place; add it if the
        // pattern module did not.
        if m.starts_with(&*prim.loc.file) || starts_located(&m) {
            m
        } else {
            format!("{}: {m}", prim.loc)
        }
    })
}

/// Does a message already start with `file:line:col:`?
fn starts_located(m: &str) -> bool {
    let Some(head) = m.split(": ").next() else {
        return false;
    };
    let parts: Vec<&str> = head.rsplitn(3, ':').collect();
    parts.len() == 3
        && parts[0].parse::<u32>().is_ok()
        && parts[1].parse::<u32>().is_ok()
        && !parts[2].is_empty()
}
