//! The errors of the MOG library, each carrying its location as data.
//!
//! [`ReadError`] is a problem in a MOG stream; [`Error`] is the error of a
//! stage (a filter, the summary, the lint, the split), which is a read error,
//! an I/O failure, a face the geometry cannot process, or a warning that the
//! caller's sink refused. Every variant displays as `file:line:col: message`
//! (or `path: message` for a file the stage could not write), which is how
//! the binaries print them; code that needs the place reads the fields,
//! never the text.

use crate::geom::FaceError;
use crate::record::Loc;
use std::fmt;
use std::path::PathBuf;

/// The instance whose placement made a bad record: a definition's record
/// that only fails once transformed is reported at the definition's line,
/// with the instance that placed it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlacedBy {
    /// The definition's name.
    pub name: String,
    /// Where the `instance` record is.
    pub loc: Loc,
}

/// A located problem in a MOG stream (syntax, a wrong count, a bad number, an
/// I/O failure while reading). The message is lowercase, names the offending
/// token in quotes and says what was expected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadError {
    /// Where the problem is.
    pub loc: Loc,
    /// What is wrong, without the location.
    pub message: String,
    /// The instance that placed the record, when the problem appeared only
    /// when a definition was placed.
    pub placed_by: Option<Box<PlacedBy>>,
}

impl ReadError {
    /// A problem at `loc`.
    pub fn new(loc: Loc, message: impl Into<String>) -> ReadError {
        ReadError {
            loc,
            message: message.into(),
            placed_by: None,
        }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)?;
        if let Some(p) = &self.placed_by {
            write!(f, " (in instance of '{}' at {})", p.name, p.loc)?;
        }
        Ok(())
    }
}

impl std::error::Error for ReadError {}

/// A lossy-but-legal input a stage met (a zero-area polygon, say): the
/// caller counts it, prints it or, under `--strict`, refuses it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Where the record is.
    pub loc: Loc,
    /// A short stable key, e.g. `zero-area`, for counting repeats.
    pub kind: &'static str,
    /// What was found, without the location.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)
    }
}

/// Where a stage's warnings go. Returning `Err(())` (e.g. under `--strict`)
/// stops the run with [`Error::Refused`].
pub type WarnSink<'a> = &'a mut dyn FnMut(&Warning) -> Result<(), ()>;

/// The error of a MOG stage run.
#[derive(Debug)]
pub enum Error {
    /// The input is not valid MOG.
    Read(ReadError),
    /// Writing (or reading) failed; a broken pipe among them.
    Io(std::io::Error),
    /// A polygon or face the geometry cannot process (crossing loops, a
    /// hole outside its face, ...).
    Face {
        /// Where the record is.
        loc: Loc,
        /// `polygon` or `face`.
        what: &'static str,
        /// The object in force (empty before the first `object`).
        object: String,
        /// What is wrong with it.
        error: Box<FaceError>,
    },
    /// A record that reads but that this stage cannot process.
    Invalid {
        /// Where the record is.
        loc: Loc,
        /// What is wrong, without the location.
        message: String,
    },
    /// A file or directory the stage could not create or write.
    Path {
        /// The file or directory.
        path: PathBuf,
        /// What failed, e.g. `cannot create: permission denied`.
        message: String,
    },
    /// The caller's warning sink refused a warning (`--strict`).
    Refused(Warning),
}

/// `polygon in object 'name'`, or `polygon` before the first object.
fn subject(f: &mut fmt::Formatter<'_>, what: &str, object: &str) -> fmt::Result {
    if object.is_empty() {
        f.write_str(what)
    } else {
        write!(f, "{what} in object '{object}'")
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Read(e) => e.fmt(f),
            Error::Io(e) => e.fmt(f),
            Error::Face {
                loc,
                what,
                object,
                error,
            } => {
                write!(f, "{loc}: ")?;
                subject(f, what, object)?;
                write!(f, ": {error}")
            }
            Error::Invalid { loc, message } => write!(f, "{loc}: {message}"),
            Error::Path { path, message } => write!(f, "{}: {message}", path.display()),
            Error::Refused(w) => write!(f, "{w} (--strict)"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Read(e) => Some(e),
            Error::Io(e) => Some(e),
            Error::Face { error, .. } => Some(&**error),
            _ => None,
        }
    }
}

impl From<ReadError> for Error {
    fn from(e: ReadError) -> Self {
        Error::Read(e)
    }
}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Io(e)
    }
}

impl Error {
    /// True when the output went away (`tool | head`): not a failure.
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, Error::Io(e) if e.kind() == std::io::ErrorKind::BrokenPipe)
    }

    /// The input location the error is at, if it has one.
    pub fn loc(&self) -> Option<&Loc> {
        match self {
            Error::Read(e) => Some(&e.loc),
            Error::Face { loc, .. } | Error::Invalid { loc, .. } => Some(loc),
            Error::Refused(w) => Some(&w.loc),
            Error::Io(_) | Error::Path { .. } => None,
        }
    }
}
