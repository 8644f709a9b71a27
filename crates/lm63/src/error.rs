//! Located errors and warnings: every problem carries `file:line:col` as
//! data, so a caller can point at the input without parsing a message back.

use std::fmt;

/// A place in an LM-63 file: 1-based line and column (in characters).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Loc {
    /// The name of the file, as the caller gave it (`-` or `<stdin>` for a pipe).
    pub file: String,
    /// 1-based line number.
    pub line: u32,
    /// 1-based column (character, not byte); one past the end of the line
    /// for something missing at its end.
    pub col: u32,
}

impl fmt::Display for Loc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.col)
    }
}

/// What is wrong with a file.
#[derive(Debug, Clone, PartialEq)]
pub enum ErrorKind {
    /// The file has no `TILT=` line: it is not an LM-63 file.
    NoTilt,
    /// A first line that looks like a version tag but names no known version.
    UnknownVersion(String),
    /// `TILT=` with nothing after it.
    EmptyTilt,
    /// The data ended where a value was expected.
    UnexpectedEnd {
        /// What was expected, e.g. `"the number of vertical angles"`.
        expected: &'static str,
    },
    /// A token that is not a number where a number was expected.
    NotANumber {
        /// What was expected.
        expected: &'static str,
        /// The token found.
        found: String,
    },
    /// A number where a whole number was expected.
    NotAnInteger {
        /// What was expected.
        expected: &'static str,
        /// The token found.
        found: String,
    },
    /// A value outside the range the standard allows.
    OutOfRange {
        /// What the value is.
        what: &'static str,
        /// The value as written.
        found: String,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// Angles that do not increase.
    AnglesNotIncreasing {
        /// `"vertical"`, `"horizontal"` or `"tilt"`.
        which: &'static str,
        /// The previous angle.
        previous: f64,
        /// The offending angle.
        angle: f64,
    },
    /// A `[MORE]` line with no keyword before it to continue.
    OrphanMore,
    /// A keyword line `[...` without its closing bracket.
    UnclosedKeyword,
    /// A keyword with characters the standard does not allow.
    BadKeyword(String),
    /// The file's tilt data lives in another file that the caller did not
    /// (or could not) supply; see [`crate::Photometry::resolve_tilt`].
    TiltFile(String),
}

/// A located error: where, and what.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    /// Where the problem is.
    pub loc: Loc,
    /// What the problem is.
    pub kind: ErrorKind,
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ErrorKind::NoTilt => f.write_str(
                "no 'TILT=' line: expected the label lines to end with TILT=NONE, TILT=INCLUDE or TILT=<file>; is this an IES LM-63 file?",
            ),
            ErrorKind::UnknownVersion(t) => write!(
                f,
                "unknown version tag '{t}': expected IESNA91, IESNA:LM-63-1995, IESNA:LM-63-2002 or IES:LM-63-2019"
            ),
            ErrorKind::EmptyTilt => {
                f.write_str("expected NONE, INCLUDE or a file name after 'TILT=', found nothing")
            }
            ErrorKind::UnexpectedEnd { expected } => {
                write!(f, "unexpected end of file, expected {expected}")
            }
            ErrorKind::NotANumber { expected, found } => {
                write!(f, "expected {expected} (a number), found '{found}'")
            }
            ErrorKind::NotAnInteger { expected, found } => {
                write!(f, "expected {expected} (a whole number), found '{found}'")
            }
            ErrorKind::OutOfRange {
                what,
                found,
                allowed,
            } => write!(f, "{what} '{found}' is out of range: expected {allowed}"),
            ErrorKind::AnglesNotIncreasing {
                which,
                previous,
                angle,
            } => write!(
                f,
                "{which} angle {angle} does not follow {previous}: expected increasing angles"
            ),
            ErrorKind::OrphanMore => {
                f.write_str("'[MORE]' continues no keyword: expected a keyword line before it")
            }
            ErrorKind::UnclosedKeyword => {
                f.write_str("keyword has no closing ']': expected '[KEYWORD] value'")
            }
            ErrorKind::BadKeyword(k) => write!(
                f,
                "keyword '[{k}]' has characters LM-63 does not allow: expected A-Z, 0-9, '_' or '-'"
            ),
            ErrorKind::TiltFile(name) => write!(
                f,
                "tilt data is in the file '{name}', which was not read: expected its contents"
            ),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, self.kind)
    }
}

impl std::error::Error for Error {}

/// Something legal but worth a designer's attention.
#[derive(Debug, Clone, PartialEq)]
pub enum WarningKind {
    /// A keyword the file's version requires is missing.
    MissingKeyword(&'static str),
    /// `TILT=<file>` in a 2019 file, which no longer allows it.
    TiltFileIn2019,
    /// Data after the last candela value (older files could hold more than
    /// one luminaire; only the first is read).
    TrailingData(String),
    /// A horizontal-angle range that none of LM-63's symmetries names.
    OddHorizontalRange {
        /// First horizontal angle.
        first: f64,
        /// Last horizontal angle.
        last: f64,
    },
    /// A label line without a keyword in a file whose version uses keywords.
    UnkeyedLabel,
}

/// A located warning.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// Where.
    pub loc: Loc,
    /// What.
    pub kind: WarningKind,
}

impl fmt::Display for WarningKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WarningKind::MissingKeyword(k) => {
                write!(f, "required keyword '[{k}]' is missing")
            }
            WarningKind::TiltFileIn2019 => {
                f.write_str("LM-63-2019 no longer allows TILT=<file>; read anyway")
            }
            WarningKind::TrailingData(t) => write!(
                f,
                "data after the last candela value ('{t}' ...) ignored: only the first luminaire is read"
            ),
            WarningKind::OddHorizontalRange { first, last } => write!(
                f,
                "horizontal angles {first} to {last} match no LM-63 symmetry (0, 0-90, 0-180, 90-270, 0-360)"
            ),
            WarningKind::UnkeyedLabel => {
                f.write_str("label line without a '[KEYWORD]' kept as free text")
            }
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, self.kind)
    }
}
