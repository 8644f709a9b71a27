//! The library's errors: typed, with their location as data.

use std::fmt;

/// A place in a file: 1-based line and column (0 when the whole file).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Loc {
    /// File name as given.
    pub file: String,
    /// Line, from 1 (0: not known).
    pub line: u32,
    /// Column, from 1.
    pub col: u32,
}

impl Loc {
    /// A whole file.
    pub fn file(name: impl Into<String>) -> Loc {
        Loc {
            file: name.into(),
            line: 0,
            col: 0,
        }
    }
}

impl fmt::Display for Loc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.file)
        } else {
            write!(f, "{}:{}:{}", self.file, self.line, self.col)
        }
    }
}

/// Everything that can go wrong in the library.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// The index is not valid TOML of the index's shape.
    Parse {
        /// Where.
        loc: Loc,
        /// What was expected.
        message: String,
    },
    /// An entry's quantities are out of bounds or inconsistent.
    Invalid {
        /// The entry.
        loc: Loc,
        /// Its code or name.
        entry: String,
        /// What is wrong.
        message: String,
    },
    /// A code the model uses is not in the index.
    UnknownCode {
        /// Where the model uses it, when known.
        at: Option<Loc>,
        /// The code.
        code: String,
        /// The closest known codes by edit distance.
        nearest: Vec<String>,
    },
    /// A background name is not in the index.
    UnknownBackground {
        /// The name.
        name: String,
        /// The closest known names.
        nearest: Vec<String>,
    },
    /// A file of the library cannot be read or is malformed.
    File {
        /// The file (and position when known).
        loc: Loc,
        /// What is wrong.
        message: String,
    },
}

impl Error {
    pub(crate) fn invalid(loc: &Loc, entry: &str, message: impl Into<String>) -> Error {
        Error::Invalid {
            loc: loc.clone(),
            entry: entry.to_string(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parse { loc, message } => write!(f, "{loc}: {message}"),
            Error::Invalid {
                loc,
                entry,
                message,
            } => write!(f, "{loc}: material '{entry}': {message}"),
            Error::UnknownCode { at, code, nearest } => {
                if let Some(at) = at {
                    write!(f, "{at}: ")?;
                }
                write!(f, "material code '{code}' is not in the library")?;
                if !nearest.is_empty() {
                    write!(f, " (closest: {})", nearest.join(", "))?;
                }
                Ok(())
            }
            Error::UnknownBackground { name, nearest } => {
                write!(f, "background '{name}' is not in the library")?;
                if !nearest.is_empty() {
                    write!(f, " (closest: {})", nearest.join(", "))?;
                }
                Ok(())
            }
            Error::File { loc, message } => write!(f, "{loc}: {message}"),
        }
    }
}

impl std::error::Error for Error {}
