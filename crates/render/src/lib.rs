//! The bundled renderer: Radiance scene files in, light out, with no
//! Radiance installed, and numbers that mean what `rtrace`'s mean.
//!
//! Code map, in the order a ray meets it:
//! * [`run`]: what `radtrace` does: load, then stream rays in chunks over
//!   all cores, one random stream per ray (thread-count independent).
//! * `radscene` (its own crate): the scene language, located primitives.
//! * [`scene`]: modifiers and aliases resolved, each used material and
//!   pattern built once, light sources listed, the BVH built.
//! * [`geom`] and [`bvh`]: Radiance's surfaces; closest-hit and any-hit.
//! * [`trace`]: rtrace's light transport and material models.
//! * [`shading`] and [`pattern`]: patterns (brightfunc, colorpict, ...) on
//!   the `radcal` function language, behind a two-type seam.
//! * [`rng`]: the per-ray random stream.

// `!(x > 0.0)` is meant: it is also true for NaN, which must be refused too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod bvh;
pub mod geom;
pub mod pattern;
pub mod rng;
pub mod run;
pub mod scene;
pub mod shading;
pub mod trace;
