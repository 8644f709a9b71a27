//! radcal: Radiance's function language (`.cal` files), compiled once and
//! evaluated many times.
//!
//! The language is the one `rtrace` reads for `brightfunc`, `colorfunc`,
//! `texfunc`, `*data` and `colorpict` primitives (Radiance's `calexpr.c`,
//! `caldefn.c`, `calfunc.c`, `rt/func.c`); `docs/formats/cal.md` describes it
//! as implemented here. The work is split in three stages so that the costly
//! part (names, files, contexts) happens once per scene and the part that runs
//! per ray is a small tree walk over numbers and slots:
//!
//! 1. [`Session`] holds every definition read so far, keyed by its name
//!    qualified with its *context* (the file it came from), exactly as
//!    Radiance's definition table is: a file is read once, in its own
//!    context, and names resolve to the most qualified definition when they
//!    are parsed. `rayinit.cal` is read first, along the library path.
//! 2. [`Session::compile`] turns the expressions one primitive needs into a
//!    [`Program`]: only the definitions they reach, every name resolved to a
//!    slot, constants folded. A name that is not defined anywhere it could be
//!    reached is an error here, located at its use, not a surprise per ray.
//! 3. [`Program::evaluator`] evaluates with the ray variables an [`Env`]
//!    supplies and a per-thread [`Scratch`] that caches variable values for
//!    one evaluation (Radiance's `eclock`). A `Program` is immutable, so
//!    threads share it.
//!
//! Arithmetic faults behave as in Radiance: a division by zero, a domain or
//! range error in a library function or an illegal power gives 0 and is
//! counted in the scratch ([`Scratch::faults`]), never a NaN.
//!
//! [`data`] and [`picture`] read what the `*data` and `colorpict` patterns
//! interpolate (`.dat` grids, Radiance HDR, PNG and JPEG pictures), so the
//! renderer needs nothing but this crate to evaluate a pattern.

mod builtins;
mod compile;
pub mod data;
mod eval;
mod parse;
pub mod picture;
mod prelude;
mod session;

pub use eval::{Env, EvalError, Evaluator, Fault, Program, RayEnv, Scratch};
pub use session::{find_on_path, Context, Entry, Error, Loc, Session, Warning};

/// Names of Radiance's ray channels `$1`..`$27`, in order: the ray
/// variables a `.cal` file may use (`rayinit.cal` documents them).
pub const CHANNEL_NAMES: [&str; 27] = [
    "Dx", "Dy", "Dz", "Nx", "Ny", "Nz", "Px", "Py", "Pz", "T", "Rdot", "S", "Tx", "Ty", "Tz", "Ix",
    "Iy", "Iz", "Jx", "Jy", "Jz", "Kx", "Ky", "Kz", "Ts", "Lu", "Lv",
];
