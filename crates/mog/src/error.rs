//! The error a MOG reader reports: a location and a message, printed as
//! `file:line:col: message` so every tool shows it the same way.

use crate::record::Loc;
use std::fmt;

/// A located problem in a MOG stream (syntax, a wrong count, a bad number, an
/// I/O failure while reading). The message is lowercase, names the offending
/// token in quotes and says what was expected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadError {
    pub loc: Loc,
    pub message: String,
}

impl ReadError {
    pub fn new(loc: Loc, message: impl Into<String>) -> ReadError {
        ReadError {
            loc,
            message: message.into(),
        }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)
    }
}

impl std::error::Error for ReadError {}

/// The error of a MOG tool run: bad input (located), an I/O failure, or an
/// input that reads but cannot be processed (with its own location in the
/// message). Binaries map a broken pipe to a quiet exit and the rest to
/// exit status 1.
#[derive(Debug)]
pub enum Error {
    Read(ReadError),
    Io(std::io::Error),
    Invalid(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Read(e) => e.fmt(f),
            Error::Io(e) => e.fmt(f),
            Error::Invalid(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Read(e) => Some(e),
            Error::Io(e) => Some(e),
            Error::Invalid(_) => None,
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
}
