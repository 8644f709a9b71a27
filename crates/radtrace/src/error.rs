//! The renderer's errors: an enum whose input variants carry their
//! location (`file:line:col`) as data, so a caller never parses a message
//! to learn where the fault is.

use crate::scene::SceneError;
use crate::shading::PatternError;
use radscene::Loc;
use std::fmt;
use std::io;

/// Everything that can stop a render.
#[derive(Debug)]
pub enum Error {
    /// The scene text is not valid Radiance.
    Parse(radscene::ParseError),
    /// A primitive the renderer cannot use, or a pattern whose files are
    /// wrong, located at the primitive or in the function file.
    Scene(SceneError),
    /// A pattern failed while a ray was traced (located at the pattern or
    /// the material).
    Pattern(PatternError),
    /// A line of ray input is not `x y z dx dy dz`.
    Ray {
        /// The input's name, line and column of the bad word.
        loc: Loc,
        /// What was expected and what was found.
        message: String,
    },
    /// The value computed for a ray is not finite (a scene or pattern
    /// value overflowed); `ray` counts from 1 in input order.
    NotFinite {
        /// The ray's number, from 1.
        ray: u64,
    },
    /// The worker threads could not be started.
    Threads(String),
    /// Reading rays or writing values failed.
    Io(io::Error),
}

impl Error {
    /// Where in the input the fault is, when it is in the input.
    pub fn loc(&self) -> Option<&Loc> {
        match self {
            Error::Parse(e) => Some(&e.loc),
            Error::Scene(e) => Some(&e.loc),
            Error::Pattern(e) => Some(&e.loc),
            Error::Ray { loc, .. } => Some(loc),
            Error::NotFinite { .. } | Error::Threads(_) | Error::Io(_) => None,
        }
    }

    /// Is this a fault of the input (scene, patterns, rays), rather than of
    /// the system (I/O, threads)?
    pub fn is_input(&self) -> bool {
        !matches!(self, Error::Io(_) | Error::Threads(_))
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parse(e) => write!(f, "{e}"),
            Error::Scene(e) => write!(f, "{e}"),
            Error::Pattern(e) => write!(f, "{e}"),
            Error::Ray { loc, message } => write!(f, "{loc}: {message}"),
            Error::NotFinite { ray } => write!(
                f,
                "ray {ray}: the computed value is not finite (a scene or pattern value overflowed)"
            ),
            Error::Threads(e) => write!(f, "cannot start worker threads: {e}"),
            Error::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io(e) => Some(e),
            _ => None,
        }
    }
}

impl From<io::Error> for Error {
    fn from(e: io::Error) -> Self {
        Error::Io(e)
    }
}

impl From<radscene::ParseError> for Error {
    fn from(e: radscene::ParseError) -> Self {
        Error::Parse(e)
    }
}

impl From<SceneError> for Error {
    fn from(e: SceneError) -> Self {
        Error::Scene(e)
    }
}

impl From<PatternError> for Error {
    fn from(e: PatternError) -> Self {
        Error::Pattern(e)
    }
}
