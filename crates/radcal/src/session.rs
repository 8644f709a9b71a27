//! The definition table: every definition read so far, under its name
//! qualified by context, as Radiance's `caldefn.c` keeps it.
//!
//! A context is the name of the file a definition came from (`skybright`
//! for `skybright.cal`); inside it, `x` first means ``x`skybright`` and then
//! the global `x`. ``name` `` (a trailing mark) is explicitly global and
//! `` `name`` explicitly local. Names are linked to symbols when parsed, so
//! a reference reaches whatever that symbol holds when the program is
//! compiled, including definitions that come later in the same file.

use std::collections::{HashMap, HashSet};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::builtins::Lib;
use crate::parse::{Expr, Parser, Resolver, SymId};
use crate::prelude::PRELUDE;

/// A place in a `.cal` file or in a scene file's string argument.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Loc {
    pub file: Arc<str>,
    pub line: u32,
    pub col: u32,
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

/// A located error: displays as `file:line:col: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    pub loc: Option<Loc>,
    pub message: String,
}

impl Error {
    pub(crate) fn new(loc: Option<Loc>, message: impl Into<String>) -> Error {
        Error {
            loc,
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.loc {
            Some(l) => write!(f, "{l}: {}", self.message),
            None => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for Error {}

/// Something legal but suspicious (a redefinition, a definition hiding a
/// library function, an argument too many), for the caller to count.
pub type Warning = Error;

/// A context path as Radiance writes it: empty (global) or `` `name``.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct Context(pub(crate) String);

impl Context {
    /// The global context.
    pub fn global() -> Context {
        Context(String::new())
    }

    /// The context for a function file named as in a primitive: the name
    /// without a `.cal` suffix, characters that cannot be in a name made `_`.
    pub fn for_file(file: &str) -> Context {
        let mut base = file;
        if base.len() > 4 && base[base.len() - 4..].eq_ignore_ascii_case(".cal") {
            base = &base[..base.len() - 4];
        }
        let base = base.trim_start_matches('`');
        if base.is_empty() {
            return Context::global();
        }
        let mut s = String::from("`");
        for c in base.chars() {
            s.push(
                if c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '`') {
                    c
                } else {
                    '_'
                },
            );
        }
        while s.ends_with('`') {
            s.pop();
        }
        Context(s)
    }
}

#[derive(Debug, Clone)]
pub(crate) struct Def {
    /// `Some(n)` for a function of `n` parameters.
    pub nparams: Option<usize>,
    pub constant: bool,
    pub body: Expr,
    pub loc: Loc,
}

#[derive(Debug, Clone)]
pub(crate) struct Symbol {
    /// The name qualified by its context, as the table keys it (kept for
    /// debugging dumps; lookups go through the index).
    #[allow(dead_code)]
    pub name: String,
    /// The name as first written, for messages.
    pub written: String,
    pub def: Option<Def>,
    pub lib: Option<Lib>,
}

/// What a primitive needs evaluated: an expression, or a function called
/// with numbers (Radiance's `funvalue`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Entry {
    Expr(usize),
    Func(usize),
}

/// Every definition read so far. Not shared between threads while loading;
/// compile the [`crate::Program`]s needed, then share those.
#[derive(Debug)]
pub struct Session {
    pub(crate) syms: Vec<Symbol>,
    index: HashMap<String, SymId>,
    loaded: HashSet<Context>,
    path: Vec<PathBuf>,
    pub(crate) exprs: Vec<Expr>,
    /// Function entries: the symbol and where it was asked for.
    pub(crate) funcs: Vec<(SymId, Loc)>,
    warnings: Vec<Warning>,
}

/// Radiance's `qualname`: the name as looked up at context level `lvl`
/// (0 = the full context), or `None` past the global level.
fn qualname(name: &str, ctx: &str, lvl: usize) -> Option<String> {
    if let Some(rest) = name.strip_prefix('`') {
        if lvl > 0 {
            return None;
        }
        return Some(format!("{rest}{ctx}"));
    }
    if let Some(global) = name.strip_suffix('`') {
        if lvl > 0 {
            return None;
        }
        return Some(global.to_string());
    }
    let mut rest = ctx;
    for _ in 0..lvl {
        if rest.is_empty() {
            return None;
        }
        rest = match rest[1..].find('`') {
            Some(i) => &rest[i + 1..],
            None => "",
        };
    }
    Some(format!("{name}{rest}"))
}

struct Linker<'s> {
    sess: &'s mut Session,
    ctx: &'s str,
}

impl Resolver for Linker<'_> {
    fn resolve(&mut self, name: &str) -> SymId {
        self.sess.link(name, self.ctx)
    }
}

impl Session {
    /// A session whose files are found along `path` (in order, as
    /// Radiance's RAYPATH). Reads `rayinit.cal` from the path as `rtrace`
    /// does; if the path has none, an equivalent built-in prelude is used so
    /// that the standard definitions (`A1`, `PI`, `and`, `Acos`, ...) exist.
    pub fn new(path: Vec<PathBuf>) -> Result<Session, Error> {
        let mut s = Session {
            syms: Vec::new(),
            index: HashMap::new(),
            loaded: HashSet::new(),
            path,
            exprs: Vec::new(),
            funcs: Vec::new(),
            warnings: Vec::new(),
        };
        let origin: Arc<str> = Arc::from("<ray channels>");
        for (i, name) in crate::CHANNEL_NAMES.iter().enumerate() {
            let loc = Loc {
                file: origin.clone(),
                line: 0,
                col: 0,
            };
            let id = s.link(name, "");
            s.syms[id as usize].def = Some(Def {
                nparams: None,
                constant: false,
                body: Expr::Chan(i as u32 + 1, loc.clone()),
                loc,
            });
        }
        match s.find("rayinit.cal") {
            Some(p) => s.load_path(&p, &Context::global())?,
            None => s.load_str(PRELUDE, "<built-in rayinit.cal>", &Context::global())?,
        }
        s.loaded.insert(Context::global());
        // Redefinitions inside rayinit are Radiance's business, not the user's.
        s.warnings.clear();
        Ok(s)
    }

    /// The library path in use.
    pub fn path(&self) -> &[PathBuf] {
        &self.path
    }

    /// Radiance's `getpath`: a name with a directory part (absolute, `./`,
    /// `../`) is used as given, anything else is searched along the path.
    pub fn find(&self, name: &str) -> Option<PathBuf> {
        find_on_path(&self.path, name)
    }

    /// Warnings gathered while loading (redefinitions and the like).
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// The warnings gathered since the last call, clearing them (so each
    /// primitive can report what loading its file said).
    pub fn take_warnings(&mut self) -> Vec<Warning> {
        std::mem::take(&mut self.warnings)
    }

    /// Radiance's `varinsert`: link a name to a symbol, creating it (local
    /// to the context, or global for a library function) if none exists.
    pub(crate) fn link(&mut self, name: &str, ctx: &str) -> SymId {
        if let Some(id) = self.lookup(name, ctx) {
            return id;
        }
        let lib = Lib::lookup(name);
        let qname = if lib.is_some() {
            name.to_string()
        } else {
            qualname(name, ctx, 0).unwrap_or_else(|| name.to_string())
        };
        let id = self.syms.len() as SymId;
        self.syms.push(Symbol {
            name: qname.clone(),
            written: name.to_string(),
            def: None,
            lib,
        });
        self.index.insert(qname, id);
        id
    }

    /// Radiance's `varlookup`: the most qualified existing symbol.
    pub(crate) fn lookup(&self, name: &str, ctx: &str) -> Option<SymId> {
        let mut lvl = 0;
        while let Some(q) = qualname(name, ctx, lvl) {
            if let Some(&id) = self.index.get(&q) {
                return Some(id);
            }
            lvl += 1;
        }
        None
    }

    /// Make the definitions of a function file available, reading it (once)
    /// in its own context; `.` means no file. Returns the context in which
    /// the primitive's expressions are to be parsed.
    pub fn use_file(&mut self, file: &str) -> Result<Context, Error> {
        if file == "." {
            return Ok(Context::global());
        }
        let ctx = Context::for_file(file);
        if self.loaded.contains(&ctx) {
            return Ok(ctx);
        }
        let path = self.find(file).ok_or_else(|| {
            Error::new(
                None,
                format!(
                    "cannot find function file '{file}' along the library path {}",
                    show_path(&self.path)
                ),
            )
        })?;
        self.load_path(&path, &ctx)?;
        self.loaded.insert(ctx.clone());
        Ok(ctx)
    }

    fn load_path(&mut self, path: &Path, ctx: &Context) -> Result<(), Error> {
        let name: Arc<str> = Arc::from(path.display().to_string());
        let text = std::fs::read(path).map_err(|e| {
            Error::new(
                Some(Loc {
                    file: name.clone(),
                    line: 0,
                    col: 0,
                }),
                format!("cannot read function file: {e}"),
            )
        })?;
        let text = String::from_utf8_lossy(&text);
        self.load_named(&text, name, ctx)
    }

    /// Read definitions from text (a file's contents) into a context.
    pub fn load_str(&mut self, text: &str, file: &str, ctx: &Context) -> Result<(), Error> {
        self.load_named(text, Arc::from(file), ctx)
    }

    fn load_named(&mut self, text: &str, file: Arc<str>, ctx: &Context) -> Result<(), Error> {
        let mut p = Parser::new(text, file, None)?;
        while !p.at_end() {
            let st = {
                let mut linker = Linker {
                    sess: self,
                    ctx: &ctx.0,
                };
                p.statement(&mut linker)?
            };
            let Some(st) = st else { continue };
            let qname = qualname(&st.name, &ctx.0, 0).unwrap_or_else(|| st.name.clone());
            let id = match self.index.get(&qname) {
                Some(&id) => id,
                None => {
                    let id = self.syms.len() as SymId;
                    self.syms.push(Symbol {
                        name: qname.clone(),
                        written: st.name.clone(),
                        def: None,
                        lib: None,
                    });
                    self.index.insert(qname.clone(), id);
                    id
                }
            };
            let sym = &mut self.syms[id as usize];
            if let Some(old) = &sym.def {
                let what = if old.constant {
                    "constant"
                } else {
                    "definition"
                };
                self.warnings.push(Error::new(
                    Some(st.loc.clone()),
                    format!(
                        "'{}' redefined (the earlier {what} is at {})",
                        st.name, old.loc
                    ),
                ));
            } else if st.params.is_some() && Lib::lookup(&st.name).is_some() {
                self.warnings.push(Error::new(
                    Some(st.loc.clone()),
                    format!("definition of '{}' hides the library function", st.name),
                ));
            }
            sym.def = Some(Def {
                nparams: st.params.map(|p| p.len()),
                constant: st.constant,
                body: st.body,
                loc: st.loc,
            });
        }
        Ok(())
    }

    /// Parse an expression given as a primitive's string argument, in the
    /// context of its function file. `origin` is the primitive's place,
    /// used for errors. Returns the entry to compile.
    pub fn parse_expr(&mut self, text: &str, ctx: &Context, origin: &Loc) -> Result<Entry, Error> {
        let mut p = Parser::new(text, origin.file.clone(), Some(origin.clone()))
            .map_err(|e| in_arg(e, text))?;
        let e = {
            let mut linker = Linker {
                sess: self,
                ctx: &ctx.0,
            };
            p.expression(&mut linker).map_err(|e| in_arg(e, text))?
        };
        self.exprs.push(e);
        Ok(Entry::Expr(self.exprs.len() - 1))
    }

    /// A function named in a primitive (`funvalue`): looked up in the
    /// context; it must be a user or library function when compiled.
    pub fn func_entry(&mut self, name: &str, ctx: &Context, origin: &Loc) -> Entry {
        let id = self.link(name, &ctx.0);
        self.funcs.push((id, origin.clone()));
        Entry::Func(self.funcs.len() - 1)
    }

    /// Number of parameters of the function `name` as seen from `ctx`
    /// (Radiance's `fundefined`): 0 if it is not a function.
    pub fn function_arity(&self, name: &str, ctx: &Context) -> usize {
        let sym = match self.lookup(name, &ctx.0) {
            Some(id) => &self.syms[id as usize],
            None => return Lib::lookup(name).map_or(0, |l| l.min_args()),
        };
        match &sym.def {
            Some(Def {
                nparams: Some(n), ..
            }) => *n,
            _ => sym.lib.map_or(0, |l| l.min_args()),
        }
    }
}

fn in_arg(mut e: Error, text: &str) -> Error {
    e.message = format!("in expression '{text}': {}", e.message);
    e
}

pub(crate) fn show_path(path: &[PathBuf]) -> String {
    let v: Vec<String> = path.iter().map(|p| p.display().to_string()).collect();
    format!("'{}'", v.join(":"))
}

/// Radiance's `getpath` for reading: names with a directory part are used
/// as they are; others are tried in each directory of the path in turn.
pub fn find_on_path(path: &[PathBuf], name: &str) -> Option<PathBuf> {
    let p = Path::new(name);
    if p.is_absolute() || name.starts_with("./") || name.starts_with("../") {
        return p.is_file().then(|| p.to_path_buf());
    }
    for dir in path {
        let cand = if dir.as_os_str().is_empty() {
            PathBuf::from(name)
        } else {
            dir.join(name)
        };
        if cand.is_file() {
            return Some(cand);
        }
    }
    None
}
