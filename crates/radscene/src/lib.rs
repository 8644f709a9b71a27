//! A reader for the Radiance scene language (the `.rad` files that `oconv`
//! and `rtrace` read), kept at the level of syntax: every primitive comes
//! back as modifier, type, identifier and its three argument lists, with the
//! place in the input it came from.
//!
//! The rules are those of Radiance's `readobj.c`, `readfargs.c` and
//! `fgetword.c`:
//!
//! * words are separated by white space; a word may be quoted with `"` or
//!   `'` (the quotes are removed, so a quoted word may hold blanks);
//! * between primitives, `#` starts a comment to the end of the line and `!`
//!   starts a command line (a backslash before the newline continues it),
//!   run through `sh -c`, whose output is read as scene text in its place;
//! * a primitive is `modifier type identifier`, then a count and that many
//!   strings, a count and that many integers, a count and that many reals;
//! * `modifier alias identifier reference` takes no argument lists; the
//!   modifier `inherit` keeps the referenced primitive's modifier.
//!
//! Resolving modifiers (is `red` defined before it is used?) is not syntax,
//! so it lives in [`check_modifiers`], which the renderer and converters call
//! when they need it. Types are checked against Radiance's own list, so a
//! misspelt type is an error here, at its line, as it is in `oconv`.
//!
//! Nothing here prints, exits or panics on bad input: every failure is a
//! [`ParseError`] that displays as `file:line:col: message`.
//!
//! [`Primitive`] is the toolchain's one model of a Radiance primitive: the
//! parser makes it from text, converters such as mog2rad make it from
//! geometry, the bundled renderer builds its scene from a slice of them, and
//! [`write::Writer`] prints them (fast, shortest round-trip reals). Producers
//! hand primitives to a [`write::PrimitiveSink`], so the same code writes a
//! `.rad` file or fills a `Vec<Primitive>` for rendering in memory:
//!
//! ```
//! let text = "void plastic white\n0\n0\n5 .8 .8 .8 0 0\n\nwhite sphere ball\n0\n0\n4 0 0 1 .25\n";
//! let prims = radscene::parse_str(text, "ball.rad")?;
//! assert_eq!(prims[1].ptype, "sphere");
//! assert_eq!(prims[1].loc.to_string(), "ball.rad:6:1");
//! radscene::check_modifiers(&prims)?;
//! // And back to text, in the writer's layout.
//! let mut w = radscene::write::Writer::new(Vec::new());
//! for p in &prims {
//!     radscene::write::PrimitiveSink::primitive(&mut w, p)?;
//! }
//! let again = String::from_utf8(w.into_inner()?).unwrap();
//! assert!(again.ends_with("\nwhite sphere ball\n0\n0\n4 0 0 1 0.25\n"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod num;
pub mod write;

use std::collections::HashMap;
use std::fmt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::Arc;

/// Where a primitive (or an error) is in the input. `line` and `col` count
/// from 1; `line == 0` means the whole file (an I/O error, say).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Loc {
    /// The file name as given, or `!command` for a command's output, or
    /// `<stdin>`.
    pub file: Arc<str>,
    /// Line, from 1; 0 for the whole file or a primitive made in code.
    pub line: u32,
    /// Column, from 1.
    pub col: u32,
}

impl Loc {
    /// A location `file:line:col`.
    pub fn new(file: impl Into<Arc<str>>, line: u32, col: u32) -> Loc {
        Loc {
            file: file.into(),
            line,
            col,
        }
    }

    /// The location of a primitive made in code rather than read.
    pub fn generated() -> Loc {
        Loc::new("<generated>", 0, 0)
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

/// One scene primitive, exactly as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    /// The modifier's name: `void`, `inherit` (aliases only) or an identifier.
    pub modifier: String,
    /// The type (`polygon`, `plastic`, ..., or `alias`).
    pub ptype: String,
    /// The identifier (the name a modifier is referred to by).
    pub ident: String,
    /// String arguments; for an `alias`, the one referenced identifier.
    pub sargs: Vec<String>,
    /// Integer arguments.
    pub iargs: Vec<i64>,
    /// Real arguments.
    pub rargs: Vec<f64>,
    /// Where the modifier word starts.
    pub loc: Loc,
}

impl Primitive {
    /// A primitive a program makes (no integer arguments, a generated
    /// location), as Radiance's generators write one. Reals are as the
    /// writer prints them (no `-0`), so a scene handed over in memory and
    /// the same scene as text are the same to the bit.
    pub fn generated(
        modifier: &str,
        ptype: &str,
        ident: &str,
        sargs: &[&str],
        rargs: &[f64],
    ) -> Primitive {
        Primitive {
            modifier: modifier.into(),
            ptype: ptype.into(),
            ident: ident.into(),
            sargs: sargs.iter().map(|s| s.to_string()).collect(),
            iargs: Vec::new(),
            rargs: rargs.iter().map(|x| x + 0.0).collect(),
            loc: Loc::generated(),
        }
    }

    /// True for `mod alias ident ref`.
    pub fn is_alias(&self) -> bool {
        self.ptype == ALIAS_KEY
    }

    /// For an alias, the identifier it refers to.
    pub fn alias_target(&self) -> Option<&str> {
        if self.is_alias() {
            self.sargs.first().map(String::as_str)
        } else {
            None
        }
    }
}

/// Writes the primitive in [`write::Writer`]'s layout (the one Radiance
/// text writer), without the blank line before it and the newline after;
/// reading the text again gives the same primitive (reals are printed
/// shortest-round-trip).
impl fmt::Display for Primitive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut w = write::Writer::new(Vec::new());
        write::PrimitiveSink::primitive(&mut w, self).map_err(|_| fmt::Error)?;
        let bytes = w.into_inner().map_err(|_| fmt::Error)?;
        let text = String::from_utf8_lossy(&bytes);
        f.write_str(text.trim_start_matches('\n').trim_end_matches('\n'))
    }
}

/// A real written so that it reads back exactly, in exponent form when very
/// small or very large (as the workspace standard asks).
pub fn format_real(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A located error: displays as `file:line:col: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError {
    /// Where the problem is.
    pub loc: Loc,
    /// Lowercase, no trailing period, offending token quoted.
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)
    }
}

impl std::error::Error for ParseError {}

/// The keyword in type position that makes an alias.
pub const ALIAS_KEY: &str = "alias";
/// The alias modifier that keeps the referenced primitive's modifier.
pub const INHERIT_MOD: &str = "inherit";
/// The null modifier.
pub const VOID_ID: &str = "void";

/// Radiance's primitive types (`src/common/otypes.h`), the set `oconv`
/// accepts. Kept sorted for the binary search.
pub const KNOWN_TYPES: &[&str] = &[
    "BRTDfunc",
    "BSDF",
    "WGMDfunc",
    "aBSDF",
    "antimatter",
    "ashik2",
    "brightdata",
    "brightfunc",
    "brighttext",
    "bubble",
    "colordata",
    "colorfunc",
    "colorpict",
    "colortext",
    "cone",
    "cup",
    "cylinder",
    "dielectric",
    "glass",
    "glow",
    "illum",
    "instance",
    "interface",
    "light",
    "mesh",
    "metal",
    "metal2",
    "metdata",
    "metfunc",
    "mirror",
    "mist",
    "mixdata",
    "mixfunc",
    "mixpict",
    "mixtext",
    "plasdata",
    "plasfunc",
    "plastic",
    "plastic2",
    "polygon",
    "prism1",
    "prism2",
    "ring",
    "source",
    "specdata",
    "specfile",
    "specfunc",
    "specpict",
    "spectrum",
    "sphere",
    "spotlight",
    "texdata",
    "texfunc",
    "texpict",
    "trans",
    "trans2",
    "transdata",
    "transfunc",
    "tube",
];

/// Is `t` one of Radiance's primitive types (not counting `alias`)?
pub fn is_known_type(t: &str) -> bool {
    KNOWN_TYPES.binary_search(&t).is_ok()
}

/// Surface types: these take a modifier but are never one.
pub fn is_surface_type(t: &str) -> bool {
    matches!(
        t,
        "polygon"
            | "cone"
            | "sphere"
            | "ring"
            | "cylinder"
            | "instance"
            | "cup"
            | "bubble"
            | "tube"
            | "mesh"
            | "source"
    )
}

/// How deep `!command` output may itself run commands before we call it a loop.
const MAX_COMMAND_DEPTH: usize = 16;

/// Parses scene text. `file_name` is used in locations only; `!command`
/// lines are run with the process's working directory, as `oconv` does.
pub fn parse_str(text: &str, file_name: &str) -> Result<Vec<Primitive>, ParseError> {
    let mut out = Vec::new();
    parse_into(text, Arc::from(file_name), 0, &mut out)?;
    Ok(out)
}

/// Parses one scene file (`-` reads standard input, named `<stdin>`).
pub fn parse_file(path: impl AsRef<Path>) -> Result<Vec<Primitive>, ParseError> {
    let mut out = Vec::new();
    parse_file_into(path.as_ref(), &mut out)?;
    Ok(out)
}

/// Parses several files in order, as `oconv a.rad b.rad` reads them; a
/// later file may use modifiers an earlier one defined.
pub fn parse_files<P: AsRef<Path>>(paths: &[P]) -> Result<Vec<Primitive>, ParseError> {
    let mut out = Vec::new();
    for p in paths {
        parse_file_into(p.as_ref(), &mut out)?;
    }
    Ok(out)
}

fn parse_file_into(path: &Path, out: &mut Vec<Primitive>) -> Result<(), ParseError> {
    let (name, text) = if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut s).map_err(|e| ParseError {
            loc: whole_file("<stdin>"),
            message: format!("cannot read: {e}"),
        })?;
        ("<stdin>".to_string(), s)
    } else {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| ParseError {
            loc: whole_file(&name),
            message: format!("cannot open scene file: {}", io_reason(&e)),
        })?;
        let text = String::from_utf8(bytes)
            .unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned());
        (name, text)
    };
    parse_into(&text, Arc::from(name.as_str()), 0, out)
}

fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".to_string(),
        std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
        _ => e.to_string().to_lowercase(),
    }
}

fn whole_file(name: &str) -> Loc {
    Loc {
        file: Arc::from(name),
        line: 0,
        col: 0,
    }
}

/// A cursor over the text that knows its line and column.
struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    line: u32,
    col: u32,
    file: Arc<str>,
    /// Just after the last word read: where an end-of-file error points.
    end: Loc,
}

struct Word {
    text: String,
    loc: Loc,
}

impl<'a> Lexer<'a> {
    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        Some(c)
    }

    fn here(&self) -> Loc {
        Loc {
            file: self.file.clone(),
            line: self.line,
            col: self.col,
        }
    }

    fn skip_space(&mut self) {
        while let Some(c) = self.peek() {
            if c.is_whitespace() {
                self.bump();
            } else {
                break;
            }
        }
    }

    /// The next (possibly quoted) word, as `fgetword` reads it; `None` at
    /// the end of the text.
    fn word(&mut self) -> Option<Word> {
        self.skip_space();
        let loc = self.here();
        let mut quote: Option<char> = None;
        let mut s = String::new();
        let mut any = false;
        while let Some(c) = self.peek() {
            if Some(c) == quote {
                quote = None;
            } else if quote.is_none() && (c == '"' || c == '\'') {
                quote = Some(c);
            } else if quote.is_none() && c.is_whitespace() {
                break;
            } else {
                s.push(c);
            }
            any = true;
            self.bump();
        }
        if any {
            self.end = self.here();
            Some(Word { text: s, loc })
        } else {
            None
        }
    }

    /// The rest of the line, continued over backslash-newline (`fgetline`).
    fn command_line(&mut self) -> String {
        let mut s = String::new();
        while let Some(c) = self.peek() {
            if c == '\n' && !s.ends_with('\\') {
                break;
            }
            self.bump();
            if c != '\r' {
                s.push(c);
            }
        }
        s
    }

    fn rest_of_line(&mut self) {
        while let Some(c) = self.bump() {
            if c == '\n' {
                break;
            }
        }
    }
}

fn err(loc: Loc, message: impl Into<String>) -> ParseError {
    ParseError {
        loc,
        message: message.into(),
    }
}

fn parse_into(
    text: &str,
    file: Arc<str>,
    depth: usize,
    out: &mut Vec<Primitive>,
) -> Result<(), ParseError> {
    let end = Loc {
        file: file.clone(),
        line: 1,
        col: 1,
    };
    let mut lx = Lexer {
        text,
        pos: 0,
        line: 1,
        col: 1,
        file,
        end,
    };
    loop {
        lx.skip_space();
        let Some(c) = lx.peek() else { return Ok(()) };
        if c == '#' {
            lx.rest_of_line();
        } else if c == '!' {
            let loc = lx.here();
            lx.bump();
            let cmd = lx.command_line();
            run_command(&cmd, &loc, depth, out)?;
        } else {
            out.push(primitive(&mut lx)?);
        }
    }
}

fn run_command(
    cmd: &str,
    loc: &Loc,
    depth: usize,
    out: &mut Vec<Primitive>,
) -> Result<(), ParseError> {
    if depth >= MAX_COMMAND_DEPTH {
        return Err(err(
            loc.clone(),
            format!(
                "commands nested more than {MAX_COMMAND_DEPTH} deep at '!{}'",
                cmd.trim()
            ),
        ));
    }
    let output = Command::new("sh")
        .arg("-c")
        .arg(cmd)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .output()
        .map_err(|e| {
            err(
                loc.clone(),
                format!("cannot execute '!{}': {e}", cmd.trim()),
            )
        })?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let first = stderr
            .lines()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("")
            .trim();
        let status = match output.status.code() {
            Some(c) => format!("status {c}"),
            None => "a signal".to_string(),
        };
        let mut message = format!("command '!{}' failed with {status}", cmd.trim());
        if !first.is_empty() {
            message.push_str(": ");
            message.push_str(first);
        }
        return Err(err(loc.clone(), message));
    }
    let text = String::from_utf8(output.stdout)
        .unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned());
    // Radiance names a command's stream by the command itself; so do we,
    // so an error inside gensky's output says which command made it.
    let name = format!("!{}", cmd.trim());
    parse_into(&text, Arc::from(name.as_str()), depth + 1, out)
}

fn primitive(lx: &mut Lexer) -> Result<Primitive, ParseError> {
    let m = lx.word().expect("caller saw a non-blank character");
    let loc = m.loc.clone();
    let t = lx.word().ok_or_else(|| {
        err(
            lx.end.clone(),
            format!(
                "expected a type after modifier '{}', found end of file",
                m.text
            ),
        )
    })?;
    let is_alias = t.text == ALIAS_KEY;
    if !is_alias && !is_known_type(&t.text) {
        return Err(err(t.loc, format!("unknown type '{}'", t.text)));
    }
    if m.text == INHERIT_MOD && !is_alias {
        return Err(err(
            m.loc,
            format!(
                "modifier '{INHERIT_MOD}' is only for aliases, found it on '{}'",
                t.text
            ),
        ));
    }
    let id = lx.word().ok_or_else(|| {
        err(
            lx.end.clone(),
            format!(
                "expected an identifier after '{} {}', found end of file",
                m.text, t.text
            ),
        )
    })?;
    if !is_surface_type(&t.text) && (id.text == VOID_ID || id.text == INHERIT_MOD) {
        return Err(err(id.loc, format!("illegal modifier name '{}'", id.text)));
    }
    let mut p = Primitive {
        modifier: m.text,
        ptype: t.text,
        ident: id.text,
        sargs: Vec::new(),
        iargs: Vec::new(),
        rargs: Vec::new(),
        loc,
    };
    if is_alias {
        let r = lx.word().ok_or_else(|| {
            err(
                lx.end.clone(),
                format!(
                    "expected the aliased identifier after 'alias {}', found end of file",
                    p.ident
                ),
            )
        })?;
        p.sargs.push(r.text);
        return Ok(p);
    }
    let ns = count(lx, &p, "string")?;
    for i in 0..ns {
        let w = lx.word().ok_or_else(|| missing(lx, &p, "string", i, ns))?;
        p.sargs.push(w.text);
    }
    let ni = count(lx, &p, "integer")?;
    for i in 0..ni {
        let w = lx.word().ok_or_else(|| missing(lx, &p, "integer", i, ni))?;
        let v = parse_int(&w.text).ok_or_else(|| {
            err(
                w.loc.clone(),
                format!(
                    "expected integer argument {} of {ni} for '{}', found '{}'",
                    i + 1,
                    p.ident,
                    w.text
                ),
            )
        })?;
        p.iargs.push(v);
    }
    let nr = count(lx, &p, "real")?;
    for i in 0..nr {
        let w = lx.word().ok_or_else(|| missing(lx, &p, "real", i, nr))?;
        let v = parse_real(&w.text).ok_or_else(|| {
            err(
                w.loc.clone(),
                format!(
                    "expected real argument {} of {nr} for '{}', found '{}'",
                    i + 1,
                    p.ident,
                    w.text
                ),
            )
        })?;
        p.rargs.push(v);
    }
    Ok(p)
}

fn count(lx: &mut Lexer, p: &Primitive, kind: &str) -> Result<usize, ParseError> {
    let w = lx.word().ok_or_else(|| {
        err(
            lx.end.clone(),
            format!(
                "expected the number of {kind} arguments for '{}', found end of file",
                p.ident
            ),
        )
    })?;
    match parse_int(&w.text) {
        Some(n) if (0..=1_000_000_000).contains(&n) => Ok(n as usize),
        _ => Err(err(
            w.loc,
            format!(
                "expected the number of {kind} arguments for '{}', found '{}'",
                p.ident, w.text
            ),
        )),
    }
}

fn missing(lx: &Lexer, p: &Primitive, kind: &str, i: usize, n: usize) -> ParseError {
    err(
        lx.end.clone(),
        format!(
            "expected {kind} argument {} of {n} for '{}', found end of file",
            i + 1,
            p.ident
        ),
    )
}

/// An integer as Radiance's `isint` accepts it: optional sign, digits.
pub fn parse_int(s: &str) -> Option<i64> {
    let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}

/// A real as Radiance's `isflt` accepts it: `[+-]` digits with an optional
/// point and exponent (`1`, `.5`, `2.`, `1e-3`), and nothing else (no `inf`,
/// no `nan`, no hexadecimal).
pub fn parse_real(s: &str) -> Option<f64> {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let mut mantissa = 0;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
        mantissa += 1;
    }
    if i < b.len() && b[i] == b'.' {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
            mantissa += 1;
        }
    }
    if mantissa == 0 {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == start {
            return None;
        }
    }
    if i != b.len() {
        return None;
    }
    s.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Checks that every modifier is `void` or defined earlier (by a primitive
/// that can be a modifier, or an alias), and that aliases refer to something
/// defined, as `oconv` does while reading. Later definitions of a name
/// replace earlier ones for what follows, as in Radiance.
pub fn check_modifiers(prims: &[Primitive]) -> Result<(), ParseError> {
    let mut defined: HashMap<&str, ()> = HashMap::new();
    for p in prims {
        if p.modifier != VOID_ID
            && !(p.is_alias() && p.modifier == INHERIT_MOD)
            && !defined.contains_key(p.modifier.as_str())
        {
            return Err(err(
                p.loc.clone(),
                format!("undefined modifier '{}' for '{}'", p.modifier, p.ident),
            ));
        }
        if let Some(t) = p.alias_target() {
            if !defined.contains_key(t) {
                return Err(err(
                    p.loc.clone(),
                    format!("alias '{}' refers to undefined '{}'", p.ident, t),
                ));
            }
        }
        if !is_surface_type(&p.ptype) {
            defined.insert(p.ident.as_str(), ());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(text: &str) -> Primitive {
        let v = parse_str(text, "t.rad").unwrap();
        assert_eq!(v.len(), 1, "{v:?}");
        v.into_iter().next().unwrap()
    }

    fn fails(text: &str) -> String {
        parse_str(text, "t.rad").unwrap_err().to_string()
    }

    #[test]
    fn reads_a_material_and_a_surface() {
        let v = parse_str(
            "# comment\nvoid plastic red\n0\n0\n5 .5 .1 .1 0 0\n\nred polygon floor\n0 0 12\n 0 0 0  1 0 0  1 1 0  0 1 0\n",
            "room.rad",
        )
        .unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[0].modifier, "void");
        assert_eq!(v[0].ptype, "plastic");
        assert_eq!(v[0].ident, "red");
        assert_eq!(v[0].rargs, vec![0.5, 0.1, 0.1, 0.0, 0.0]);
        assert_eq!(v[0].loc.to_string(), "room.rad:2:1");
        assert_eq!(v[1].loc.to_string(), "room.rad:7:1");
        assert_eq!(v[1].rargs.len(), 12);
        assert_eq!(v[1].rargs[4], 0.0);
        check_modifiers(&v).unwrap();
    }

    #[test]
    fn reads_strings_integers_and_quotes() {
        let p = one("void brightfunc skyfunc 4 skybr skybright.cal \"a b\" 'c\"d' 2 -3 +4 1 2.5e1");
        assert_eq!(p.sargs, vec!["skybr", "skybright.cal", "a b", "c\"d"]);
        assert_eq!(p.iargs, vec![-3, 4]);
        assert_eq!(p.rargs, vec![25.0]);
    }

    #[test]
    fn hash_inside_a_primitive_is_a_word_as_in_radiance() {
        let p = one("void texfunc t 1 #x 0 0");
        assert_eq!(p.sargs, vec!["#x"]);
    }

    #[test]
    fn reads_aliases() {
        let v = parse_str(
            "void plastic a 0 0 5 1 1 1 0 0\nvoid alias b a\ninherit alias c b\n",
            "t",
        )
        .unwrap();
        assert!(v[1].is_alias());
        assert_eq!(v[1].alias_target(), Some("a"));
        assert_eq!(v[2].modifier, "inherit");
        check_modifiers(&v).unwrap();
    }

    #[test]
    fn runs_commands_and_names_their_output() {
        let v = parse_str(
            "!echo 'void glow g 0 0 4 1 1 1 0'\ng source s 0 0 4 0 0 1 180\n",
            "sky.rad",
        )
        .unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[0].ptype, "glow");
        assert_eq!(&*v[0].loc.file, "!echo 'void glow g 0 0 4 1 1 1 0'");
        assert_eq!(v[1].loc.to_string(), "sky.rad:2:1");
    }

    #[test]
    fn command_lines_continue_over_backslash_newline() {
        let v = parse_str("!echo void glow g 0 0 \\\n 4 1 1 1 0\n", "t").unwrap();
        assert_eq!(v[0].rargs, vec![1.0, 1.0, 1.0, 0.0]);
    }

    #[test]
    fn a_failing_command_is_an_error() {
        let e = fails("\n  !exit 3\n");
        assert!(
            e.starts_with("t.rad:2:3: command '!exit 3' failed with status 3"),
            "{e}"
        );
    }

    #[test]
    fn an_error_in_command_output_names_the_command() {
        let e = fails("!echo void plastic p 0 0 2 1\n");
        assert!(
            e.starts_with("!echo void plastic p 0 0 2 1:1:23: expected real argument 2 of 2"),
            "{e}"
        );
    }

    #[test]
    fn errors_are_located_and_say_what_was_expected() {
        assert_eq!(
            fails("void plastic red 0 0 5 .5 .5 x 0 0"),
            "t.rad:1:30: expected real argument 3 of 5 for 'red', found 'x'"
        );
        assert_eq!(
            fails("void plastic red 0 0 5 .5 .5 .5 0"),
            "t.rad:1:34: expected real argument 5 of 5 for 'red', found end of file"
        );
        assert_eq!(
            fails("void plastic red 0 0 5 .5 .5 .5 0\nvoid plastic"),
            "t.rad:2:1: expected real argument 5 of 5 for 'red', found 'void'"
        );
        assert_eq!(
            fails("void plastik red 0 0 0"),
            "t.rad:1:6: unknown type 'plastik'"
        );
        assert_eq!(
            fails("void plastic red 0 1.5 0"),
            "t.rad:1:20: expected the number of integer arguments for 'red', found '1.5'"
        );
        assert_eq!(
            fails("void plastic red 0 -1 0"),
            "t.rad:1:20: expected the number of integer arguments for 'red', found '-1'"
        );
        assert_eq!(
            fails("void plastic void 0 0 0"),
            "t.rad:1:14: illegal modifier name 'void'"
        );
        assert_eq!(
            fails("void"),
            "t.rad:1:5: expected a type after modifier 'void', found end of file"
        );
        assert_eq!(
            fails("void texfunc t 1 2 0 1 inf"),
            "t.rad:1:24: expected real argument 1 of 1 for 't', found 'inf'"
        );
    }

    #[test]
    fn undefined_modifiers_are_reported_where_used() {
        let v = parse_str(
            "void plastic a 0 0 5 1 1 1 0 0\n\nb sphere s 0 0 4 0 0 0 1\n",
            "t",
        )
        .unwrap();
        assert_eq!(
            check_modifiers(&v).unwrap_err().to_string(),
            "t:3:1: undefined modifier 'b' for 's'"
        );
        let v = parse_str("void alias b nothing\n", "t").unwrap();
        assert_eq!(
            check_modifiers(&v).unwrap_err().to_string(),
            "t:1:1: alias 'b' refers to undefined 'nothing'"
        );
    }

    #[test]
    fn missing_files_say_so() {
        let e = parse_file("/nonexistent/x.rad").unwrap_err().to_string();
        assert_eq!(
            e,
            "/nonexistent/x.rad: cannot open scene file: no such file"
        );
    }

    #[test]
    fn several_files_in_order() {
        let dir = std::env::temp_dir().join(format!("radscene-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let a = dir.join("a.rad");
        let b = dir.join("b.rad");
        std::fs::write(&a, "void plastic m 0 0 5 1 1 1 0 0\n").unwrap();
        std::fs::write(&b, "m sphere s 0 0 4 0 0 0 1\n").unwrap();
        let v = parse_files(&[&a, &b]).unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[1].loc.to_string(), format!("{}:1:1", b.display()));
        check_modifiers(&v).unwrap();
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn numbers_are_radiance_numbers() {
        for (s, v) in [
            ("1", 1.0),
            ("-.5", -0.5),
            ("2.", 2.0),
            ("1e3", 1000.0),
            ("+1.5E-2", 0.015),
        ] {
            assert_eq!(parse_real(s), Some(v), "{s}");
        }
        for s in ["", ".", "e3", "1e", "nan", "inf", "0x10", "1.2.3", "--1"] {
            assert_eq!(parse_real(s), None, "{s}");
        }
        assert_eq!(parse_int("+7"), Some(7));
        assert_eq!(parse_int("7.0"), None);
    }

    #[test]
    fn display_reads_back_as_the_same_primitive() {
        let text = "void colorpict p 3 \"my pic.hdr\" a.cal u 2 1 -2 4 1e-7 3e20 0.25 -0\nvoid alias q p\n";
        let v = parse_str(text, "t").unwrap();
        let again: String = v.iter().map(|p| format!("{p}\n")).collect();
        let w = parse_str(&again, "t").unwrap();
        for (a, b) in v.iter().zip(&w) {
            assert_eq!(
                (&a.modifier, &a.ptype, &a.ident, &a.sargs, &a.iargs),
                (&b.modifier, &b.ptype, &b.ident, &b.sargs, &b.iargs)
            );
            assert_eq!(a.rargs, b.rargs);
        }
        assert!(again.contains("1e-7"), "{again}");
    }

    #[test]
    fn known_types_are_sorted_for_the_search() {
        assert!(KNOWN_TYPES.windows(2).all(|w| w[0] < w[1]));
        assert!(is_known_type("polygon") && is_known_type("BSDF") && !is_known_type("alias"));
    }
}

#[cfg(test)]
mod props {
    use super::*;
    use proptest::prelude::*;

    fn word() -> impl Strategy<Value = String> {
        "[A-Za-z_][A-Za-z0-9_.]{0,8}( [a-z]{1,3})?"
    }

    proptest! {
        // Writing a primitive and reading it back is the identity.
        #[test]
        fn display_then_parse_is_identity(
            m in word(), id in word(),
            sargs in proptest::collection::vec(word(), 0..4),
            iargs in proptest::collection::vec(any::<i32>(), 0..3),
            rargs in proptest::collection::vec(any::<f64>().prop_filter("finite", |x| x.is_finite()), 0..6),
        ) {
            let m = if m.contains(' ') || m == "inherit" { "void".to_string() } else { m };
            let id = if id == "void" || id == "inherit" { "x".to_string() } else { id };
            let p = Primitive {
                modifier: m, ptype: "texfunc".into(), ident: id, sargs,
                iargs: iargs.into_iter().map(i64::from).collect(), rargs,
                loc: Loc { file: Arc::from("t"), line: 1, col: 1 },
            };
            let back = parse_str(&p.to_string(), "t").unwrap();
            prop_assert_eq!(back.len(), 1);
            let q = &back[0];
            prop_assert_eq!(&q.modifier, &p.modifier);
            prop_assert_eq!(&q.ident, &p.ident);
            prop_assert_eq!(&q.sargs, &p.sargs);
            prop_assert_eq!(&q.iargs, &p.iargs);
            prop_assert_eq!(&q.rargs, &p.rargs);
        }
    }
}
