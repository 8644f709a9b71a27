//! From definitions to a [`Program`]: only what the entries reach, names
//! turned into slots, constants folded.
//!
//! Folding follows Radiance's `E_RCONST` rules closely enough that values
//! agree: numbers combine, a variable whose body is a number becomes that
//! number, a constant library function (`sin`, `sqrt`, ...; not `arg`) of
//! numbers is evaluated once, and a division by a constant is a
//! multiplication by its reciprocal. A division by a constant zero, or a
//! constant expression that faults, is an error here as it is in Radiance.

use std::collections::{HashMap, HashSet};

use crate::builtins::Lib;
use crate::eval::{is_math1, Code, EntryCode, Env, FnCode, Program, Scratch, Target, VarCode};
use crate::parse::{Callee, Expr, Op, SymId};
use crate::session::{Entry, Error, Loc, Session, Warning};

struct NoRay;

impl Env for NoRay {
    fn channel(&self, _: usize) -> Option<f64> {
        None
    }
    fn args(&self) -> Option<&[f64]> {
        None
    }
}

struct Compiler<'s> {
    sess: &'s Session,
    /// The primitive's real arguments, when known at compile time.
    args: Option<Vec<f64>>,
    var_slot: HashMap<SymId, u32>,
    fn_slot: HashMap<SymId, u32>,
    const_val: HashMap<SymId, f64>,
    in_progress: HashSet<SymId>,
    /// Functions whose bodies are being compiled (recursive calls to them
    /// are never inlined).
    fn_in_progress: HashSet<u32>,
    vars: Vec<VarCode>,
    funcs: Vec<FnCode>,
    locs: Vec<Loc>,
    warnings: Vec<Warning>,
    /// Definitions being compiled inside each other (x uses y uses z ...).
    chain: u32,
}

/// Longest chain of definitions using each other that is compiled: the
/// compiler recurses once per link, and the evaluator would refuse deeper
/// nesting anyway (its limit is 200 calls and variables).
const MAX_CHAIN: u32 = 200;

impl Session {
    /// Compile the given entries (from [`Session::parse_expr`] and
    /// [`Session::func_entry`]) into a program whose entry `i` is
    /// `entries[i]`. Warnings (an argument too many) are returned beside it.
    pub fn compile(&self, entries: &[Entry]) -> Result<(Program, Vec<Warning>), Error> {
        self.compile_with(entries, None)
    }

    /// As [`Session::compile`], for one primitive whose real arguments are
    /// known: `arg(n)` (and so `A1`..) become those numbers and everything
    /// that depends only on them folds (`select(A1, ...)` picks its branch
    /// now). The program must then be evaluated with the same arguments.
    pub fn compile_for_args(
        &self,
        entries: &[Entry],
        args: &[f64],
    ) -> Result<(Program, Vec<Warning>), Error> {
        self.compile_with(entries, Some(args))
    }

    fn compile_with(
        &self,
        entries: &[Entry],
        args: Option<&[f64]>,
    ) -> Result<(Program, Vec<Warning>), Error> {
        let mut c = Compiler {
            sess: self,
            args: args.map(<[f64]>::to_vec),
            var_slot: HashMap::new(),
            fn_slot: HashMap::new(),
            const_val: HashMap::new(),
            in_progress: HashSet::new(),
            fn_in_progress: HashSet::new(),
            vars: Vec::new(),
            funcs: Vec::new(),
            locs: Vec::new(),
            warnings: Vec::new(),
            chain: 0,
        };
        let mut codes = Vec::with_capacity(entries.len());
        for e in entries {
            codes.push(match *e {
                Entry::Expr(i) => {
                    let expr = self
                        .exprs
                        .get(i)
                        .ok_or_else(|| Error::new(None, "internal: unknown expression entry"))?;
                    EntryCode::Expr(c.expr(expr)?)
                }
                Entry::Func(i) => {
                    let (sym, loc) = self
                        .funcs
                        .get(i)
                        .ok_or_else(|| Error::new(None, "internal: unknown function entry"))?;
                    EntryCode::Func(c.func_target(*sym, loc)?)
                }
            });
        }
        let prog = Program {
            vars: c.vars,
            funcs: c.funcs,
            entries: codes,
            locs: c.locs,
        };
        Ok((prog, c.warnings))
    }
}

impl Compiler<'_> {
    fn loc_index(&mut self, loc: &Loc) -> u32 {
        self.locs.push(loc.clone());
        (self.locs.len() - 1) as u32
    }

    fn func_target(&mut self, sym: SymId, loc: &Loc) -> Result<Target, Error> {
        let s = &self.sess.syms[sym as usize];
        match (&s.def, s.lib) {
            (Some(d), _) if d.nparams.is_some() => Ok(Target::User(self.fn_ref(sym)?)),
            (_, Some(l)) => Ok(Target::Lib(l)),
            (Some(_), None) => Err(Error::new(
                Some(loc.clone()),
                format!("'{}' is a variable, expected a function", s.written),
            )),
            (None, None) => Err(Error::new(
                Some(loc.clone()),
                format!("undefined function '{}'", s.written),
            )),
        }
    }

    fn fn_ref(&mut self, sym: SymId) -> Result<u32, Error> {
        if let Some(&slot) = self.fn_slot.get(&sym) {
            return Ok(slot);
        }
        let s = &self.sess.syms[sym as usize];
        let def = s
            .def
            .as_ref()
            .ok_or_else(|| Error::new(None, "internal: function without definition"))?;
        let slot = self.funcs.len() as u32;
        let nparams = def.nparams.unwrap_or(0);
        self.funcs.push(FnCode {
            name: s.written.clone(),
            nparams,
            body: Code::Num(0.0),
        });
        self.fn_slot.insert(sym, slot);
        self.fn_in_progress.insert(slot);
        self.chain += 1;
        let body = if self.chain > MAX_CHAIN {
            Err(Error::new(
                None,
                format!(
                    "definitions nested deeper than {MAX_CHAIN} levels (function '{}')",
                    s.written
                ),
            ))
        } else {
            self.expr(&def.body)
        };
        self.chain -= 1;
        self.fn_in_progress.remove(&slot);
        self.funcs[slot as usize].body = body?;
        Ok(slot)
    }

    fn var_ref(&mut self, sym: SymId, loc: &Loc) -> Result<Code, Error> {
        if let Some(&v) = self.const_val.get(&sym) {
            return Ok(Code::Num(v));
        }
        if let Some(&slot) = self.var_slot.get(&sym) {
            return Ok(Code::Var(slot));
        }
        let s = &self.sess.syms[sym as usize];
        let name = s.written.clone();
        if self.in_progress.contains(&sym) {
            // A cycle: give it a slot now; the outer visit fills the body.
            let slot = self.vars.len() as u32;
            self.vars.push(VarCode {
                name,
                body: Code::Num(0.0),
            });
            self.var_slot.insert(sym, slot);
            return Ok(Code::Var(slot));
        }
        let Some(def) = s.def.as_ref() else {
            return Err(Error::new(
                Some(loc.clone()),
                format!("undefined variable '{}'", name),
            ));
        };
        self.in_progress.insert(sym);
        self.chain += 1;
        let body = if self.chain > MAX_CHAIN {
            Err(Error::new(
                Some(loc.clone()),
                format!("definitions nested deeper than {MAX_CHAIN} levels (variable '{name}')"),
            ))
        } else {
            self.expr(&def.body)
        };
        self.chain -= 1;
        self.in_progress.remove(&sym);
        let body = body?;
        if let Some(&slot) = self.var_slot.get(&sym) {
            self.vars[slot as usize].body = body;
            return Ok(Code::Var(slot));
        }
        if let Code::Chan(_) = body {
            // `Dx = $1` and the like: read the channel directly.
            return Ok(body);
        }
        if let Code::Num(v) = body {
            // Nothing assigns variables at run time, so a numeric body is
            // its value for good (Radiance folds only ':' ones; same values).
            self.const_val.insert(sym, v);
            return Ok(Code::Num(v));
        }
        let slot = self.vars.len() as u32;
        self.vars.push(VarCode { name, body });
        self.var_slot.insert(sym, slot);
        Ok(Code::Var(slot))
    }

    fn expr(&mut self, e: &Expr) -> Result<Code, Error> {
        Ok(match e {
            Expr::Num(v) => Code::Num(*v),
            Expr::Chan(n, loc) => {
                if !(1..=27).contains(n) {
                    return Err(Error::new(
                        Some(loc.clone()),
                        format!("illegal channel '${n}', expected $1 to $27"),
                    ));
                }
                Code::Chan(*n as u8)
            }
            Expr::Param(i) => Code::Param(*i),
            Expr::Name(sym, loc) => {
                let s = &self.sess.syms[*sym as usize];
                match (&s.def, s.lib) {
                    (Some(d), _) if d.nparams.is_some() => {
                        let slot = self.fn_ref(*sym)?;
                        let at = self.loc_index(loc);
                        Code::FuncRef(Target::User(slot), at)
                    }
                    (Some(_), _) => self.var_ref(*sym, loc)?,
                    (None, Some(l)) => {
                        let at = self.loc_index(loc);
                        Code::FuncRef(Target::Lib(l), at)
                    }
                    (None, None) => self.var_ref(*sym, loc)?,
                }
            }
            Expr::Neg(a) => match self.expr(a)? {
                Code::Num(v) => Code::Num(-v),
                c => Code::Neg(Box::new(c)),
            },
            Expr::Bin(op, a, b, loc) => {
                let a = self.expr(a)?;
                let b = self.expr(b)?;
                self.binary(*op, a, b, loc)?
            }
            Expr::Call(callee, args, loc) => {
                let mut codes = Vec::with_capacity(args.len());
                for a in args {
                    codes.push(self.expr(a)?);
                }
                let at = self.loc_index(loc);
                match callee {
                    Callee::Param(k) => Code::CallParam(*k, codes.into_boxed_slice(), at),
                    Callee::Sym(sym) => self.call(*sym, codes, loc, at)?,
                }
            }
        })
    }

    fn binary(&mut self, op: Op, a: Code, b: Code, loc: &Loc) -> Result<Code, Error> {
        if let (Code::Num(x), Code::Num(y)) = (&a, &b) {
            let (x, y) = (*x, *y);
            return Ok(Code::Num(match op {
                Op::Add => x + y,
                Op::Sub => x - y,
                Op::Mul => x * y,
                Op::Div => {
                    if y == 0.0 {
                        return Err(Error::new(Some(loc.clone()), "division by a constant zero"));
                    }
                    x / y
                }
                Op::Pow => {
                    let r = crate::eval::pow(x, y);
                    if !r.is_finite() {
                        return Err(Error::new(
                            Some(loc.clone()),
                            format!("illegal power {x}^{y} in a constant expression"),
                        ));
                    }
                    r
                }
            }));
        }
        if op == Op::Div {
            if let Code::Num(y) = b {
                if y == 0.0 {
                    return Err(Error::new(Some(loc.clone()), "division by a constant zero"));
                }
                return Ok(Code::Bin(Op::Mul, Box::new((a, Code::Num(1.0 / y)))));
            }
        }
        Ok(Code::Bin(op, Box::new((a, b))))
    }

    fn call(&mut self, sym: SymId, args: Vec<Code>, loc: &Loc, at: u32) -> Result<Code, Error> {
        let s = &self.sess.syms[sym as usize];
        let name = s.written.clone();
        if let Some(d) = &s.def {
            if let Some(n) = d.nparams {
                if args.len() < n {
                    return Err(Error::new(
                        Some(loc.clone()),
                        format!(
                            "'{}' takes {n} argument{}, found {}",
                            name,
                            if n == 1 { "" } else { "s" },
                            args.len()
                        ),
                    ));
                }
                if args.len() > n {
                    self.warnings.push(Error::new(
                        Some(loc.clone()),
                        format!(
                            "'{}' takes {n} argument{}, found {}: the rest are ignored",
                            name,
                            if n == 1 { "" } else { "s" },
                            args.len()
                        ),
                    ));
                }
                let slot = self.fn_ref(sym)?;
                if !self.fn_in_progress.contains(&slot) {
                    if let Some(c) = inline(&self.funcs[slot as usize].body, &args) {
                        return Ok(fold(c));
                    }
                }
                return Ok(Code::Call(Target::User(slot), args.into_boxed_slice(), at));
            }
        }
        let Some(l) = s.lib else {
            return Err(Error::new(
                Some(loc.clone()),
                if s.def.is_some() {
                    format!("'{}' is a variable, expected a function", name)
                } else {
                    format!("undefined function '{}'", name)
                },
            ));
        };
        if args.len() < l.min_args() {
            return Err(Error::new(
                Some(loc.clone()),
                format!(
                    "'{}' takes {} argument{}, found {}",
                    l.name(),
                    l.min_args(),
                    if l.min_args() == 1 { "" } else { "s" },
                    args.len()
                ),
            ));
        }
        if let Some(max) = l.max_args() {
            if args.len() > max {
                self.warnings.push(Error::new(
                    Some(loc.clone()),
                    format!(
                        "'{}' takes {max} argument{}, found {}: the rest are ignored",
                        l.name(),
                        if max == 1 { "" } else { "s" },
                        args.len()
                    ),
                ));
            }
        }
        if l.is_constant() && args.iter().all(|a| matches!(a, Code::Num(_))) {
            if let Some(v) = fold_lib(l, &args, loc)? {
                return Ok(Code::Num(v));
            }
        }
        let mut args = args;
        if l == Lib::If {
            args.truncate(3);
            let c = args.pop();
            let b = args.pop();
            let a = args.pop();
            if let (Some(a), Some(b), Some(c)) = (a, b, c) {
                return Ok(match a {
                    // a constant condition picks its branch now
                    Code::Num(v) if v > 0.0 => b,
                    Code::Num(_) => c,
                    a => Code::If(Box::new((a, b, c))),
                });
            }
            return Err(Error::new(
                Some(loc.clone()),
                "internal: if() without 3 arguments",
            ));
        }
        if is_math1(l) {
            if let Some(a) = args.into_iter().next() {
                return Ok(Code::Math(l, Box::new(a)));
            }
            return Err(Error::new(
                Some(loc.clone()),
                "internal: math function without argument",
            ));
        }
        if l == Lib::Arg {
            if let Some(Code::Num(v)) = args.first() {
                let k = (v + 0.5).floor();
                let k = if k < 1.0 { 0 } else { k.min(1e6) as u32 };
                if let Some(a) = &self.args {
                    match k {
                        0 => return Ok(Code::Num(a.len() as f64)),
                        k if (k as usize) <= a.len() => return Ok(Code::Num(a[k as usize - 1])),
                        // missing: an error if it is ever evaluated, as in Radiance
                        _ => {}
                    }
                }
                return Ok(Code::Arg(k));
            }
        }
        if l == Lib::Select {
            if let Some(Code::Num(a1)) = args.first() {
                let (a1, n) = (*a1, args.len());
                let k = (a1 + 0.5) as i64;
                if a1 >= -0.5 && k < n as i64 {
                    if k == 0 {
                        return Ok(Code::Num((n - 1) as f64));
                    }
                    return Ok(args.swap_remove(k as usize));
                }
            }
        }
        Ok(Code::Call(Target::Lib(l), args.into_boxed_slice(), at))
    }
}

/// Evaluate a constant library call now; `None` if it needs more than
/// numbers (it cannot, for constant functions, but stay safe).
fn fold_lib(l: Lib, args: &[Code], loc: &Loc) -> Result<Option<f64>, Error> {
    let vals: Vec<f64> = args
        .iter()
        .map(|a| if let Code::Num(v) = a { *v } else { 0.0 })
        .collect();
    let prog = Program {
        vars: Vec::new(),
        funcs: Vec::new(),
        entries: vec![EntryCode::Func(Target::Lib(l))],
        locs: Vec::new(),
    };
    let mut s = Scratch::new();
    let r = prog.evaluator(&NoRay, &mut s).call(0, &vals);
    match r {
        Ok(v) => {
            if let Some((f, _)) = s.faults().first() {
                return Err(Error::new(
                    Some(loc.clone()),
                    format!("bad constant expression: {f}"),
                ));
            }
            Ok(Some(v))
        }
        Err(_) => Ok(None),
    }
}

/// Most nodes a function body may have to be inlined at its calls.
const INLINE_MAX: usize = 48;

fn size(c: &Code) -> usize {
    match c {
        Code::Num(_)
        | Code::Chan(_)
        | Code::Var(_)
        | Code::Param(_)
        | Code::FuncRef(..)
        | Code::Arg(_) => 1,
        Code::Neg(a) | Code::Math(_, a) => 1 + size(a),
        Code::Bin(_, ab) => 1 + size(&ab.0) + size(&ab.1),
        Code::If(abc) => 1 + size(&abc.0) + size(&abc.1) + size(&abc.2),
        Code::Call(_, args, _) | Code::CallParam(_, args, _) => {
            1 + args.iter().map(size).sum::<usize>()
        }
    }
}

fn count_param(c: &Code, k: u16) -> usize {
    match c {
        Code::Param(j) => usize::from(*j == k),
        Code::Num(_) | Code::Chan(_) | Code::Var(_) | Code::FuncRef(..) | Code::Arg(_) => 0,
        Code::Neg(a) | Code::Math(_, a) => count_param(a, k),
        Code::Bin(_, ab) => count_param(&ab.0, k) + count_param(&ab.1, k),
        Code::If(abc) => count_param(&abc.0, k) + count_param(&abc.1, k) + count_param(&abc.2, k),
        Code::Call(_, args, _) => args.iter().map(|a| count_param(a, k)).sum(),
        Code::CallParam(j, args, _) => {
            usize::from(*j == k) + args.iter().map(|a| count_param(a, k)).sum::<usize>()
        }
    }
}

/// Cheap to evaluate twice: reading a number, channel, cached variable or
/// (memoised) parameter.
fn trivial(c: &Code) -> bool {
    matches!(
        c,
        Code::Num(_)
            | Code::Chan(_)
            | Code::Var(_)
            | Code::Param(_)
            | Code::Arg(_)
            | Code::FuncRef(..)
    )
}

/// The body of a small function with its parameters replaced by the call's
/// arguments, when that cannot change what is computed: the language is
/// pure, so only the amount of work could change, and an argument used more
/// than once must be trivial to re-evaluate.
fn inline(body: &Code, args: &[Code]) -> Option<Code> {
    if size(body) > INLINE_MAX {
        return None;
    }
    for (k, a) in args.iter().enumerate() {
        if !trivial(a) && count_param(body, k as u16) > 1 {
            return None;
        }
    }
    subst(body, args)
}

fn subst(c: &Code, args: &[Code]) -> Option<Code> {
    Some(match c {
        Code::Param(k) => args.get(usize::from(*k))?.clone(),
        Code::Num(_) | Code::Chan(_) | Code::Var(_) | Code::FuncRef(..) | Code::Arg(_) => c.clone(),
        Code::Neg(a) => Code::Neg(Box::new(subst(a, args)?)),
        Code::Math(l, a) => Code::Math(*l, Box::new(subst(a, args)?)),
        Code::Bin(op, ab) => Code::Bin(*op, Box::new((subst(&ab.0, args)?, subst(&ab.1, args)?))),
        Code::If(abc) => Code::If(Box::new((
            subst(&abc.0, args)?,
            subst(&abc.1, args)?,
            subst(&abc.2, args)?,
        ))),
        Code::Call(t, a, at) => Code::Call(
            *t,
            a.iter()
                .map(|x| subst(x, args))
                .collect::<Option<Vec<_>>>()?
                .into_boxed_slice(),
            *at,
        ),
        Code::CallParam(k, a, at) => {
            let a = a
                .iter()
                .map(|x| subst(x, args))
                .collect::<Option<Vec<_>>>()?
                .into_boxed_slice();
            match args.get(usize::from(*k))? {
                Code::FuncRef(t, _) => Code::Call(*t, a, *at),
                Code::Param(j) => Code::CallParam(*j, a, *at),
                _ => return None,
            }
        }
    })
}

/// Fold what became constant after inlining (`Acos(0.8)` of a constant).
/// Only total operations fold here; anything that would fault is left for
/// run time, where it is counted as usual.
fn fold(c: Code) -> Code {
    match c {
        Code::Neg(a) => match fold(*a) {
            Code::Num(v) => Code::Num(-v),
            a => Code::Neg(Box::new(a)),
        },
        Code::Bin(op, ab) => {
            let (a, b) = *ab;
            let (a, b) = (fold(a), fold(b));
            if let (Code::Num(x), Code::Num(y)) = (&a, &b) {
                let v = match op {
                    Op::Add => Some(x + y),
                    Op::Sub => Some(x - y),
                    Op::Mul => Some(x * y),
                    Op::Div if *y != 0.0 => Some(x / y),
                    Op::Pow => Some(crate::eval::pow(*x, *y)).filter(|r| r.is_finite()),
                    Op::Div => None,
                };
                if let Some(v) = v {
                    return Code::Num(v);
                }
            }
            Code::Bin(op, Box::new((a, b)))
        }
        Code::If(abc) => {
            let (a, b, c) = *abc;
            match fold(a) {
                Code::Num(v) if v > 0.0 => fold(b),
                Code::Num(_) => fold(c),
                a => Code::If(Box::new((a, fold(b), fold(c)))),
            }
        }
        Code::Math(l, a) => match fold(*a) {
            Code::Num(x) => {
                let v = crate::eval::math1(l, x);
                if v.is_finite() {
                    Code::Num(v)
                } else {
                    Code::Math(l, Box::new(Code::Num(x)))
                }
            }
            a => Code::Math(l, Box::new(a)),
        },
        c => c,
    }
}
