//! The `.cal` grammar, read the way Radiance's `calexpr.c` reads it: one
//! character of look-ahead, white space and `{...}` comments (which nest)
//! skipped between characters, so `a b` is not one name but `a` followed by
//! an unexpected `b`.
//!
//! ```text
//! statement := ';' | defn (';' | EOF)
//! defn      := NAME ('=' | ':') E1  |  NAME '(' NAME (',' NAME)* ')' ('=' | ':') E1
//! E1        := E2 (('+' | '-') E2)*          left associative
//! E2        := E3 (('*' | '/') E3)*          left associative
//! E3        := E4 ('^' E3)?                  right associative
//! E4        := '-' E5 | '+'? E5              so -x^2 is (-x)^2, as in Radiance
//! E5        := '(' E1 ')' | '$' INT | NUMBER | NAME ('(' E1 (',' E1)* ')')?
//! ```
//!
//! Names are resolved while parsing, as Radiance links them (`varinsert`):
//! the parser asks its [`Resolver`] for a symbol, so a name means the most
//! qualified definition that exists when it is read.

use std::sync::Arc;

use crate::session::{Error, Loc};

pub(crate) type SymId = u32;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Op {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

#[derive(Debug, Clone)]
pub(crate) enum Expr {
    Num(f64),
    /// `$n`: a ray channel.
    Chan(u32, Loc),
    /// A name outside any parameter list: a variable, or a function named as
    /// an argument.
    Name(SymId, Loc),
    /// The n-th (0-based) parameter of the function being defined.
    Param(u16),
    Neg(Box<Expr>),
    Bin(Op, Box<Expr>, Box<Expr>, Loc),
    Call(Callee, Vec<Expr>, Loc),
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Callee {
    Sym(SymId),
    Param(u16),
}

/// A definition statement as parsed.
pub(crate) struct Statement {
    pub name: String,
    /// `Some` for a function definition.
    pub params: Option<Vec<String>>,
    pub constant: bool,
    pub body: Expr,
    pub loc: Loc,
}

/// Name lookup during parsing (Radiance's `varinsert`).
pub(crate) trait Resolver {
    fn resolve(&mut self, name: &str) -> SymId;
}

pub(crate) struct Parser<'a> {
    src: &'a [u8],
    pos: usize,
    line: u32,
    col: u32,
    file: Arc<str>,
    /// The look-ahead character and where it is (`None` at end of input).
    next: Option<u8>,
    next_line: u32,
    next_col: u32,
    params: Vec<String>,
    /// Offsets added to reported positions (an expression inside a scene
    /// file's string argument reports the primitive's place).
    base: Option<Loc>,
    /// Open recursions of the expression grammar (parentheses, call
    /// arguments, unary minus, `^`).
    nest: u32,
    /// Depth of the expression tree last returned by an `e*` function.
    depth: u32,
}

/// Deepest expression accepted, in grammar recursion and in tree depth: the
/// parser, the compiler and the evaluator all recurse over the tree, so a
/// hostile `((((...))))` or `1+1+...+1` of 100 000 levels would overflow
/// the stack. Real `.cal` expressions nest a few tens of levels.
pub(crate) const MAX_EXPR_DEPTH: u32 = 256;

/// Deepest grammar recursion (parentheses, arguments, unary minus, `^`)
/// accepted: each level is five parser frames, so this is what keeps a
/// debug build on a 2 MB thread stack.
pub(crate) const MAX_NEST: u32 = 100;

fn is_id(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_' || c == b'.' || c == b'`'
}

const MAX_WORD: usize = 127;

impl<'a> Parser<'a> {
    pub fn new(src: &'a str, file: Arc<str>, base: Option<Loc>) -> Result<Self, Error> {
        let mut p = Parser {
            src: src.as_bytes(),
            pos: 0,
            line: 1,
            col: 1,
            file,
            next: None,
            next_line: 1,
            next_col: 1,
            params: Vec::new(),
            base,
            nest: 0,
            depth: 0,
        };
        p.scan()?;
        Ok(p)
    }

    pub fn at_end(&self) -> bool {
        self.next.is_none()
    }

    pub fn loc(&self) -> Loc {
        match &self.base {
            Some(b) => b.clone(),
            None => Loc {
                file: self.file.clone(),
                line: self.next_line,
                col: self.next_col,
            },
        }
    }

    fn err<T>(&self, msg: impl Into<String>) -> Result<T, Error> {
        Err(Error::new(Some(self.loc()), msg))
    }

    fn raw(&mut self) -> Option<u8> {
        let c = *self.src.get(self.pos)?;
        self.pos += 1;
        if c == b'\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        Some(c)
    }

    /// Advance to the next significant character; returns the first raw
    /// character read (Radiance's `escan`): names and numbers continue only
    /// while that literal character belongs to them, so white space or a
    /// comment ends a word.
    fn scan(&mut self) -> Result<Option<u8>, Error> {
        let mut first = None;
        let mut started = false;
        loop {
            let (l, c) = (self.line, self.col);
            let ch = self.raw();
            if !started {
                first = ch;
                started = true;
            }
            self.next = ch;
            self.next_line = l;
            self.next_col = c;
            match ch {
                Some(b'{') => self.skip_comment(l, c)?,
                Some(c) if c.is_ascii_whitespace() => {}
                _ => return Ok(first),
            }
        }
    }

    /// Take the current character into a word and advance; true if the
    /// next literal character may continue the word.
    fn take(&mut self, s: &mut String, ok: impl Fn(u8) -> bool) -> Result<bool, Error> {
        if let Some(c) = self.next {
            if s.len() < MAX_WORD {
                s.push(c as char);
            }
        }
        let lit = self.scan()?;
        Ok(matches!(lit, Some(c) if ok(c)))
    }

    /// Skip a comment whose `{` has just been read; comments nest.
    fn skip_comment(&mut self, line: u32, col: u32) -> Result<(), Error> {
        let mut depth = 1;
        while depth > 0 {
            match self.raw() {
                Some(b'{') => depth += 1,
                Some(b'}') => depth -= 1,
                Some(_) => {}
                None => {
                    let loc = match &self.base {
                        Some(b) => b.clone(),
                        None => Loc {
                            file: self.file.clone(),
                            line,
                            col,
                        },
                    };
                    return Err(Error::new(
                        Some(loc),
                        "comment '{' is never closed, expected '}'",
                    ));
                }
            }
        }
        Ok(())
    }

    /// Names are built from consecutive significant characters, as in
    /// Radiance (white space between them is skipped, so `a b` reads `a`
    /// then `b` only because `b` is not an operator).
    fn name(&mut self) -> Result<String, Error> {
        let mut s = String::new();
        if matches!(self.next, Some(c) if is_id(c)) {
            while self.take(&mut s, is_id)? {}
        }
        Ok(s)
    }

    fn number(&mut self) -> Result<f64, Error> {
        let loc = self.loc();
        let digit = |c: u8| c.is_ascii_digit();
        let mut s = String::new();
        // `more` says whether the literal character after the last one taken
        // continues the number (white space ends it, as in Radiance).
        let mut more = true;
        while more && matches!(self.next, Some(c) if digit(c)) {
            more = self.take(&mut s, |c| digit(c) || c == b'.' || c == b'e' || c == b'E')?;
        }
        if more && self.next == Some(b'.') {
            more = self.take(&mut s, |c| digit(c) || c == b'e' || c == b'E')?;
            if s == "." && !(more && matches!(self.next, Some(c) if digit(c))) {
                return Err(Error::new(
                    Some(loc),
                    "badly formed number: expected a digit after '.'",
                ));
            }
            while more && matches!(self.next, Some(c) if digit(c)) {
                more = self.take(&mut s, |c| digit(c) || c == b'e' || c == b'E')?;
            }
        }
        if more && matches!(self.next, Some(b'e' | b'E')) {
            more = self.take(&mut s, |c| digit(c) || c == b'-' || c == b'+')?;
            if more && matches!(self.next, Some(b'-' | b'+')) {
                more = self.take(&mut s, digit)?;
            }
            if !(more && matches!(self.next, Some(c) if digit(c))) {
                return self.err("missing exponent: expected a digit after 'e'");
            }
            while more && matches!(self.next, Some(c) if digit(c)) {
                more = self.take(&mut s, digit)?;
            }
        }
        s.parse::<f64>()
            .map_err(|_| Error::new(Some(loc), format!("badly formed number '{s}'")))
    }

    fn found(&self) -> String {
        match self.next {
            None => "end of input".to_string(),
            Some(c) if c.is_ascii_graphic() => format!("'{}'", c as char),
            Some(c) => format!("character {c:#04x}"),
        }
    }

    fn expect(&mut self, c: u8, what: &str) -> Result<(), Error> {
        if self.next != Some(c) {
            return self.err(format!(
                "expected '{}' {what}, found {}",
                c as char,
                self.found()
            ));
        }
        self.scan()?;
        Ok(())
    }

    /// One statement; `None` for an empty one.
    pub fn statement(&mut self, r: &mut dyn Resolver) -> Result<Option<Statement>, Error> {
        if self.next == Some(b';') {
            self.scan()?;
            return Ok(None);
        }
        let loc = self.loc();
        match self.next {
            Some(c) if c.is_ascii_alphabetic() || c == b'`' => {}
            Some(b'$') => {
                return self.err(
                    "channel assignments ('$n = ...') are for rcalc, not for rtrace .cal files",
                )
            }
            _ => {
                return self.err(format!(
                    "expected a variable or function name, found {}",
                    self.found()
                ))
            }
        }
        let name = self.name()?;
        let mut params = None;
        if self.next == Some(b'(') {
            let mut ps: Vec<String> = Vec::new();
            loop {
                self.scan()?;
                if !matches!(self.next, Some(c) if c.is_ascii_alphabetic()) {
                    return self.err(format!("expected a parameter name, found {}", self.found()));
                }
                let ploc = self.loc();
                let p = self.name()?;
                if p.contains('`') {
                    return Err(Error::new(
                        Some(ploc),
                        format!("parameter name '{p}' may not hold a context mark '`'"),
                    ));
                }
                ps.push(p);
                if self.next != Some(b',') {
                    break;
                }
            }
            self.expect(b')', "after the parameter list")?;
            params = Some(ps);
        }
        let constant = match self.next {
            Some(b'=') => false,
            Some(b':') => true,
            _ => {
                return self.err(format!(
                    "expected '=' or ':' after '{name}', found {}",
                    self.found()
                ))
            }
        };
        self.scan()?;
        self.params = params.clone().unwrap_or_default();
        let body = self.e1(r);
        self.params.clear();
        let body = body?;
        if !self.at_end() {
            if self.next != Some(b';') {
                return self.err(format!(
                    "expected ';' after the definition of '{name}', found {}",
                    self.found()
                ));
            }
            self.scan()?;
        }
        Ok(Some(Statement {
            name,
            params,
            constant,
            body,
            loc,
        }))
    }

    /// A whole expression (a string argument of a primitive).
    pub fn expression(&mut self, r: &mut dyn Resolver) -> Result<Expr, Error> {
        let e = self.e1(r)?;
        if !self.at_end() {
            return self.err(format!("unexpected {} after the expression", self.found()));
        }
        Ok(e)
    }

    /// One grammar recursion deeper; an error past [`MAX_EXPR_DEPTH`].
    fn enter(&mut self) -> Result<(), Error> {
        self.nest += 1;
        if self.nest > MAX_NEST {
            return self.err(format!(
                "expression nested deeper than {MAX_NEST} levels of parentheses, arguments and powers"
            ));
        }
        Ok(())
    }

    /// Records the depth of a node whose children have depths `a` and `b`;
    /// an error past [`MAX_EXPR_DEPTH`].
    fn node(&mut self, a: u32, b: u32) -> Result<(), Error> {
        self.depth = a.max(b) + 1;
        if self.depth > MAX_EXPR_DEPTH {
            return self.err(format!(
                "expression nested deeper than {MAX_EXPR_DEPTH} levels"
            ));
        }
        Ok(())
    }

    fn e1(&mut self, r: &mut dyn Resolver) -> Result<Expr, Error> {
        self.enter()?;
        let mut a = self.e2(r)?;
        while let Some(c @ (b'+' | b'-')) = self.next {
            let da = self.depth;
            let loc = self.loc();
            self.scan()?;
            let b = self.e2(r)?;
            self.node(da, self.depth)?;
            let op = if c == b'+' { Op::Add } else { Op::Sub };
            a = Expr::Bin(op, Box::new(a), Box::new(b), loc);
        }
        self.nest -= 1;
        Ok(a)
    }

    fn e2(&mut self, r: &mut dyn Resolver) -> Result<Expr, Error> {
        let mut a = self.e3(r)?;
        while let Some(c @ (b'*' | b'/')) = self.next {
            let da = self.depth;
            let loc = self.loc();
            self.scan()?;
            let b = self.e3(r)?;
            self.node(da, self.depth)?;
            let op = if c == b'*' { Op::Mul } else { Op::Div };
            a = Expr::Bin(op, Box::new(a), Box::new(b), loc);
        }
        Ok(a)
    }

    fn e3(&mut self, r: &mut dyn Resolver) -> Result<Expr, Error> {
        let a = self.e4(r)?;
        if self.next != Some(b'^') {
            return Ok(a);
        }
        let da = self.depth;
        let loc = self.loc();
        self.scan()?;
        self.enter()?;
        let b = self.e3(r)?;
        self.nest -= 1;
        self.node(da, self.depth)?;
        Ok(Expr::Bin(Op::Pow, Box::new(a), Box::new(b), loc))
    }

    fn e4(&mut self, r: &mut dyn Resolver) -> Result<Expr, Error> {
        match self.next {
            Some(b'-') => {
                self.scan()?;
                let e = self.e5(r)?;
                self.node(self.depth, 0)?;
                Ok(match e {
                    Expr::Num(v) => Expr::Num(-v),
                    Expr::Neg(e) => *e,
                    e => Expr::Neg(Box::new(e)),
                })
            }
            Some(b'+') => {
                self.scan()?;
                self.e5(r)
            }
            _ => self.e5(r),
        }
    }

    fn e5(&mut self, r: &mut dyn Resolver) -> Result<Expr, Error> {
        let loc = self.loc();
        // Leaves have depth 1; '(' keeps its contents' depth; a call is one
        // more than its deepest argument.
        self.depth = 1;
        match self.next {
            Some(b'(') => {
                self.scan()?;
                let e = self.e1(r)?;
                self.expect(b')', "to close '('")?;
                Ok(e)
            }
            Some(b'$') => {
                self.scan()?;
                let mut n: u32 = 0;
                if !matches!(self.next, Some(b'0'..=b'9')) {
                    return self.err(format!(
                        "expected a channel number after '$', found {}",
                        self.found()
                    ));
                }
                let mut more = true;
                while let (true, Some(c @ b'0'..=b'9')) = (more, self.next) {
                    n = n.saturating_mul(10).saturating_add(u32::from(c - b'0'));
                    more = matches!(self.scan()?, Some(b'0'..=b'9'));
                }
                Ok(Expr::Chan(n, loc))
            }
            Some(c) if c.is_ascii_alphabetic() || c == b'`' => {
                let name = self.name()?;
                let param = self
                    .params
                    .iter()
                    .position(|p| *p == name)
                    .map(|i| i as u16);
                if self.next == Some(b'(') {
                    let callee = match param {
                        Some(i) => Callee::Param(i),
                        None => Callee::Sym(r.resolve(&name)),
                    };
                    let mut args = Vec::new();
                    let mut deepest = 0;
                    loop {
                        self.scan()?;
                        args.push(self.e1(r)?);
                        deepest = deepest.max(self.depth);
                        if self.next != Some(b',') {
                            break;
                        }
                    }
                    self.expect(b')', &format!("to close the arguments of '{name}'"))?;
                    self.node(deepest, 0)?;
                    Ok(Expr::Call(callee, args, loc))
                } else {
                    self.depth = 1;
                    Ok(match param {
                        Some(i) => Expr::Param(i),
                        None => Expr::Name(r.resolve(&name), loc),
                    })
                }
            }
            Some(b'0'..=b'9' | b'.') => {
                let v = self.number()?;
                self.depth = 1;
                Ok(Expr::Num(v))
            }
            _ => self.err(format!(
                "expected a number, name or '(', found {}",
                self.found()
            )),
        }
    }
}
