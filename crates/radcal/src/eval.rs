//! Evaluation of a compiled [`Program`].
//!
//! Function arguments are evaluated lazily and at most once per call, as in
//! Radiance's `calfunc.c` (an argument is evaluated in the caller's frame
//! when the callee first uses it), so `if` in a user function guards a
//! recursion and an unused argument costs nothing. A parameter may name a
//! function (`dot(v1,v2) : v1(1)*v2(1) + ...`); the callee then calls what
//! the caller passed. Variables are evaluated on first use and cached until
//! the next [`Program::evaluator`] (Radiance's `eclock`).

use std::cell::Cell;
use std::fmt;

use crate::builtins::{self, Lib};
use crate::parse::Op;
use crate::session::Loc;

/// The ray and primitive a program is evaluated for.
pub trait Env {
    /// Ray channel `n` (1-based, Radiance's `$n`; see [`crate::CHANNEL_NAMES`]),
    /// or `None` when there is no ray (a constant being folded).
    fn channel(&self, n: usize) -> Option<f64>;
    /// The primitive's real arguments (`arg(1)` is the first), or `None`
    /// when there is no primitive.
    fn args(&self) -> Option<&[f64]>;
}

/// A plain [`Env`]: every channel given, in pattern coordinates.
#[derive(Debug, Clone, Default)]
pub struct RayEnv {
    /// `$1..$27` in order (index 0 is `Dx`).
    pub chan: [f64; 27],
    pub args: Vec<f64>,
}

impl Env for RayEnv {
    fn channel(&self, n: usize) -> Option<f64> {
        self.chan.get(n.wrapping_sub(1)).copied()
    }
    fn args(&self) -> Option<&[f64]> {
        Some(&self.args)
    }
}

/// An error that stops evaluation (Radiance quits on these).
#[derive(Debug, Clone, PartialEq)]
pub struct EvalError {
    pub loc: Option<Loc>,
    pub message: String,
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.loc {
            Some(l) => write!(f, "{l}: {}", self.message),
            None => write!(f, "{}", self.message),
        }
    }
}

impl std::error::Error for EvalError {}

/// Internal results carry the error boxed, so the hot path moves 16 bytes.
type R<T> = Result<T, Box<EvalError>>;

#[cold]
#[inline(never)]
fn fail<T>(loc: Option<&Loc>, msg: impl Into<String>) -> R<T> {
    Err(Box::new(EvalError {
        loc: loc.cloned(),
        message: msg.into(),
    }))
}

/// Arithmetic faults that Radiance reports as warnings and replaces by 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Fault {
    DivisionByZero,
    IllegalPower,
    /// A library function returned NaN (`sqrt(-1)`, `acos(2)`, ...).
    Domain(&'static str),
    /// A library function returned an infinity (`log(0)`, `exp(1000)`).
    Range(&'static str),
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fault::DivisionByZero => write!(f, "division by zero"),
            Fault::IllegalPower => write!(f, "illegal power"),
            Fault::Domain(n) => write!(f, "{n}(): domain error"),
            Fault::Range(n) => write!(f, "{n}(): range error"),
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Target {
    User(u32),
    Lib(Lib),
}

#[derive(Debug, Clone)]
pub(crate) enum Code {
    Num(f64),
    Chan(u8),
    Var(u32),
    Param(u16),
    /// A function named as an argument; only meaningful to a callee that
    /// calls its parameter.
    FuncRef(Target, u32),
    Neg(Box<Code>),
    Bin(Op, Box<(Code, Code)>),
    Call(Target, Box<[Code]>, u32),
    CallParam(u16, Box<[Code]>, u32),
    /// `if(c, a, b)`, the commonest call, without the library dispatch.
    If(Box<(Code, Code, Code)>),
    /// A one-argument library function of numbers (`sqrt`, `exp`, ...).
    Math(Lib, Box<Code>),
    /// `arg(n)` with a constant n (0 for the count).
    Arg(u32),
}

#[derive(Debug)]
pub(crate) struct VarCode {
    /// For debugging dumps of a program.
    #[allow(dead_code)]
    pub name: String,
    pub body: Code,
}

#[derive(Debug)]
pub(crate) struct FnCode {
    pub name: String,
    pub nparams: usize,
    pub body: Code,
}

#[derive(Debug)]
pub(crate) enum EntryCode {
    Expr(Code),
    Func(Target),
}

/// Compiled definitions and the entries a primitive evaluates. Immutable;
/// share it between threads and give each thread its own [`Scratch`].
#[derive(Debug)]
pub struct Program {
    pub(crate) vars: Vec<VarCode>,
    pub(crate) funcs: Vec<FnCode>,
    pub(crate) entries: Vec<EntryCode>,
    /// Source places referred to by code (for runtime errors).
    pub(crate) locs: Vec<Loc>,
}

/// Per-thread working memory: cached variable values and fault counts.
#[derive(Debug, Default, Clone)]
pub struct Scratch {
    clock: u64,
    stamp: Vec<u64>,
    val: Vec<f64>,
    faults: Vec<(Fault, u64)>,
}

impl Scratch {
    pub fn new() -> Scratch {
        Scratch::default()
    }

    /// Faults since the last [`Scratch::take_faults`], with counts.
    pub fn faults(&self) -> &[(Fault, u64)] {
        &self.faults
    }

    /// The faults so far, clearing them.
    pub fn take_faults(&mut self) -> Vec<(Fault, u64)> {
        std::mem::take(&mut self.faults)
    }

    fn fault(&mut self, f: Fault) {
        match self.faults.iter_mut().find(|(k, _)| *k == f) {
            Some((_, n)) => *n += 1,
            None => self.faults.push((f, 1)),
        }
    }
}

const MEMO: usize = 10;
/// Nesting of user calls and variables beyond which evaluation stops: deep
/// enough for any recursion a `.cal` file does on purpose (turbulence
/// recurses ~10 levels), shallow enough for a 2 MB thread stack.
const MAX_DEPTH: u32 = 200;

enum Args<'a> {
    Code(&'a [Code]),
    Values(&'a [f64]),
}

struct Frame<'a> {
    func: u32,
    args: Args<'a>,
    caller: Option<&'a Frame<'a>>,
    memo: [Cell<f64>; MEMO],
    known: Cell<u16>,
}

impl<'a> Frame<'a> {
    fn new(func: u32, args: Args<'a>, caller: Option<&'a Frame<'a>>) -> Frame<'a> {
        Frame {
            func,
            args,
            caller,
            memo: Default::default(),
            known: Cell::new(0),
        }
    }
}

/// Evaluates a program's entries for one ray. Variable values are shared by
/// all entries evaluated through the same evaluator.
pub struct Evaluator<'p, 's> {
    prog: &'p Program,
    env: &'s dyn Env,
    s: &'s mut Scratch,
    depth: u32,
    error: Option<Box<EvalError>>,
}

impl Program {
    /// Start an evaluation: cached variable values from earlier
    /// evaluations are forgotten.
    pub fn evaluator<'p, 's>(
        &'p self,
        env: &'s dyn Env,
        scratch: &'s mut Scratch,
    ) -> Evaluator<'p, 's> {
        scratch.clock += 1;
        if scratch.stamp.len() < self.vars.len() {
            scratch.stamp.resize(self.vars.len(), 0);
            scratch.val.resize(self.vars.len(), 0.0);
        }
        Evaluator {
            prog: self,
            env,
            s: scratch,
            depth: 0,
            error: None,
        }
    }

    /// Number of entries compiled.
    pub fn entries(&self) -> usize {
        self.entries.len()
    }

    /// For an [`crate::Entry::Func`] entry: the number of parameters of
    /// the function (library functions: the arguments they need).
    pub fn arity(&self, entry: usize) -> usize {
        match &self.entries[entry] {
            EntryCode::Func(Target::User(f)) => self.funcs[*f as usize].nparams,
            EntryCode::Func(Target::Lib(l)) => l.min_args(),
            EntryCode::Expr(_) => 0,
        }
    }

    /// True if an expression entry compiled to a constant.
    pub fn constant_value(&self, entry: usize) -> Option<f64> {
        match &self.entries[entry] {
            EntryCode::Expr(Code::Num(v)) => Some(*v),
            _ => None,
        }
    }
}

impl Evaluator<'_, '_> {
    /// Value of an expression entry.
    pub fn eval(&mut self, entry: usize) -> Result<f64, EvalError> {
        let prog = self.prog;
        let v = match &prog.entries[entry] {
            EntryCode::Expr(c) => self.ev(c, None),
            EntryCode::Func(_) => {
                let r = fail(
                    None,
                    "internal: a function entry evaluated as an expression",
                );
                self.check(r)
            }
        };
        self.result(v)
    }

    /// Once an evaluation has failed, every later value from this
    /// evaluator is that failure (its cached variables may be wrong).
    fn result(&self, v: f64) -> Result<f64, EvalError> {
        match &self.error {
            None => Ok(v),
            Some(e) => Err((**e).clone()),
        }
    }

    /// Value of a function entry called with numbers (Radiance's
    /// `funvalue`).
    pub fn call(&mut self, entry: usize, args: &[f64]) -> Result<f64, EvalError> {
        let prog = self.prog;
        let v = match &prog.entries[entry] {
            EntryCode::Func(Target::User(f)) => {
                let frame = Frame::new(*f, Args::Values(args), None);
                self.ev(&prog.funcs[*f as usize].body, Some(&frame))
            }
            EntryCode::Func(Target::Lib(l)) => {
                let r = self.lib(*l, LibArgs::Values(args), None);
                self.check(r)
            }
            EntryCode::Expr(_) => {
                let r = fail(None, "internal: an expression entry called as a function");
                self.check(r)
            }
        };
        self.result(v)
    }

    fn loc(&self, i: u32) -> Option<&Loc> {
        self.prog.locs.get(i as usize)
    }

    /// Record the first error of this evaluation; the value returned in its
    /// place is never used (see [`Evaluator::eval`]).
    #[cold]
    #[inline(never)]
    fn poison(&mut self, e: Box<EvalError>) -> f64 {
        if self.error.is_none() {
            self.error = Some(e);
        }
        0.0
    }

    fn check(&mut self, r: R<f64>) -> f64 {
        match r {
            Ok(v) => v,
            Err(e) => self.poison(e),
        }
    }

    // The hot path returns plain numbers; errors go to `self.error`, so the
    // tree walk does not test a Result after every node.
    fn ev(&mut self, c: &Code, f: Option<&Frame>) -> f64 {
        match c {
            Code::Num(v) => *v,
            Code::Chan(n) => match self.env.channel(usize::from(*n)) {
                Some(v) => v,
                None => {
                    let r = fail(
                        None,
                        format!(
                            "ray variable '{}' used where there is no ray (in a constant?)",
                            crate::CHANNEL_NAMES[usize::from(*n) - 1]
                        ),
                    );
                    self.check(r)
                }
            },
            Code::Var(slot) => self.var(*slot),
            Code::Param(k) => self.param(*k, f),
            Code::FuncRef(t, at) => {
                let name = self.target_name(*t).to_string();
                let r = fail(
                    self.loc(*at),
                    format!("'{name}' is a function, used here as a variable"),
                );
                self.check(r)
            }
            Code::Neg(a) => -self.ev(a, f),
            Code::Bin(op, ab) => {
                let a = self.ev(&ab.0, f);
                let b = self.ev(&ab.1, f);
                match op {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b,
                    Op::Div => {
                        if b == 0.0 {
                            self.s.fault(Fault::DivisionByZero);
                            0.0
                        } else {
                            a / b
                        }
                    }
                    Op::Pow => {
                        let r = pow(a, b);
                        if r.is_finite() {
                            r
                        } else {
                            self.s.fault(Fault::IllegalPower);
                            0.0
                        }
                    }
                }
            }
            Code::Call(t, args, at) => self.call_target(*t, args, f, *at),
            Code::If(abc) => {
                if self.ev(&abc.0, f) > 0.0 {
                    self.ev(&abc.1, f)
                } else {
                    self.ev(&abc.2, f)
                }
            }
            Code::Math(l, a) => {
                let x = self.ev(a, f);
                let v = math1(*l, x);
                if v.is_finite() {
                    v
                } else {
                    let r = self.math_fault(*l, v);
                    self.check(r)
                }
            }
            Code::Arg(k) => {
                let env = self.env;
                match env.args() {
                    Some(a) if *k == 0 => a.len() as f64,
                    Some(a) => match a.get(*k as usize - 1) {
                        Some(v) => *v,
                        None => {
                            let r = fail(
                                None,
                                format!("missing real argument {k}: the primitive has {}", a.len()),
                            );
                            self.check(r)
                        }
                    },
                    None => {
                        let r = fail(
                            None,
                            "arg(n) used where there is no primitive (in a constant?)",
                        );
                        self.check(r)
                    }
                }
            }
            Code::CallParam(k, args, at) => match self.resolve_param_fn(*k, f, *at) {
                Ok(t) => self.call_target(t, args, f, *at),
                Err(e) => self.poison(e),
            },
        }
    }

    fn target_name(&self, t: Target) -> &str {
        match t {
            Target::User(i) => &self.prog.funcs[i as usize].name,
            Target::Lib(l) => l.name(),
        }
    }

    #[inline(never)]
    fn var(&mut self, slot: u32) -> f64 {
        let i = slot as usize;
        if self.s.stamp[i] == self.s.clock {
            return self.s.val[i];
        }
        if !self.enter(None) {
            return 0.0;
        }
        let prog = self.prog;
        let v = self.ev(&prog.vars[i].body, None);
        self.depth -= 1;
        self.s.stamp[i] = self.s.clock;
        self.s.val[i] = v;
        v
    }

    /// One level deeper; false (with the error recorded) when too deep or
    /// when the evaluation has already failed, which also ends a recursion.
    fn enter(&mut self, at: Option<u32>) -> bool {
        if self.error.is_some() {
            return false;
        }
        if self.depth >= MAX_DEPTH {
            let r = fail(
                at.and_then(|a| self.loc(a)),
                format!("evaluation nested deeper than {MAX_DEPTH} calls (endless recursion?)"),
            );
            self.check(r);
            return false;
        }
        self.depth += 1;
        true
    }

    #[inline(never)]
    fn param(&mut self, k: u16, f: Option<&Frame>) -> f64 {
        let Some(fr) = f else {
            let r = fail(None, "internal: parameter outside a function");
            return self.check(r);
        };
        let ku = usize::from(k);
        if ku < MEMO && fr.known.get() & (1 << ku) != 0 {
            return fr.memo[ku].get();
        }
        let v = match fr.args {
            Args::Values(v) => match v.get(ku) {
                Some(x) => *x,
                None => {
                    let r = self.too_few(fr);
                    return self.check(r);
                }
            },
            Args::Code(a) => match a.get(ku) {
                Some(c) => self.ev(c, fr.caller),
                None => {
                    let r = self.too_few(fr);
                    return self.check(r);
                }
            },
        };
        if ku < MEMO {
            fr.memo[ku].set(v);
            fr.known.set(fr.known.get() | (1 << ku));
        }
        v
    }

    fn too_few<T>(&self, fr: &Frame) -> R<T> {
        fail(
            None,
            format!(
                "{}(): too few arguments",
                self.prog.funcs[fr.func as usize].name
            ),
        )
    }

    /// The function a parameter names, following parameters passed on
    /// through several calls (Radiance's `eargf`).
    fn resolve_param_fn(&self, k: u16, f: Option<&Frame>, at: u32) -> R<Target> {
        let mut fr = f;
        let mut k = usize::from(k);
        while let Some(frame) = fr {
            match frame.args {
                Args::Code(a) => match a.get(k) {
                    Some(Code::FuncRef(t, _)) => return Ok(*t),
                    Some(Code::Param(j)) => {
                        k = usize::from(*j);
                        fr = frame.caller;
                    }
                    Some(_) => break,
                    None => return self.too_few(frame),
                },
                Args::Values(_) => break,
            }
        }
        fail(
            self.loc(at),
            "argument used as a function is not a function name",
        )
    }

    #[inline(never)]
    fn call_target(&mut self, t: Target, args: &[Code], f: Option<&Frame>, at: u32) -> f64 {
        match t {
            Target::Lib(l) => {
                let r = self.lib(l, LibArgs::Code(args), f);
                self.check(r)
            }
            Target::User(u) => {
                if !self.enter(Some(at)) {
                    return 0.0;
                }
                let prog = self.prog;
                let frame = Frame::new(u, Args::Code(args), f);
                let r = self.ev(&prog.funcs[u as usize].body, Some(&frame));
                self.depth -= 1;
                r
            }
        }
    }

    fn arg(&mut self, a: &LibArgs, i: usize, f: Option<&Frame>, l: Lib) -> R<f64> {
        match a {
            LibArgs::Code(c) => match c.get(i) {
                Some(c) => Ok(self.ev(c, f)),
                None => fail(None, format!("{}(): too few arguments", l.name())),
            },
            LibArgs::Values(v) => match v.get(i) {
                Some(x) => Ok(*x),
                None => fail(None, format!("{}(): too few arguments", l.name())),
            },
        }
    }

    #[inline(never)]
    fn lib(&mut self, l: Lib, a: LibArgs, f: Option<&Frame>) -> R<f64> {
        let n = a.len();
        let v = match l {
            Lib::If => {
                if self.arg(&a, 0, f, l)? > 0.0 {
                    self.arg(&a, 1, f, l)?
                } else {
                    self.arg(&a, 2, f, l)?
                }
            }
            Lib::Select => {
                let a1 = self.arg(&a, 0, f, l)?;
                let k = (a1 + 0.5) as i64;
                if a1 < -0.5 || k >= n as i64 {
                    f64::NAN
                } else if k == 0 {
                    (n - 1) as f64
                } else {
                    self.arg(&a, k as usize, f, l)?
                }
            }
            Lib::Max | Lib::Min => {
                let mut best = self.arg(&a, 0, f, l)?;
                for i in (1..n).rev() {
                    let v = self.arg(&a, i, f, l)?;
                    if (l == Lib::Max && best < v) || (l == Lib::Min && best > v) {
                        best = v;
                    }
                }
                best
            }
            Lib::Arg => {
                let env = self.env;
                let Some(args) = env.args() else {
                    return fail(
                        None,
                        "arg(n) used where there is no primitive (in a constant?)",
                    );
                };
                let k = (self.arg(&a, 0, f, l)? + 0.5) as i64;
                if k < 1 {
                    args.len() as f64
                } else if k as usize > args.len() {
                    return fail(
                        None,
                        format!(
                            "missing real argument {k}: the primitive has {}",
                            args.len()
                        ),
                    );
                } else {
                    args[k as usize - 1]
                }
            }
            Lib::SourceCorr => self.source_corr(&a, f)?,
            Lib::SourceTheta => {
                let dz = self.chan(3)?;
                if dz >= 1.0 {
                    0.0
                } else if dz <= -1.0 {
                    180.0
                } else {
                    dz.acos().to_degrees()
                }
            }
            Lib::SourcePhi => {
                let (dx, dy) = (self.chan(1)?, self.chan(2)?);
                let mut ang = (-dy).atan2(-dx).to_degrees();
                if ang < 0.0 {
                    ang += 360.0;
                }
                match (self.arg(&a, 0, f, l)? + 0.5) as i64 {
                    90 => {
                        if ang >= 180.0 {
                            ang -= 180.0;
                        }
                        if ang < 90.0 {
                            ang
                        } else {
                            180.0 - ang
                        }
                    }
                    180 => {
                        if ang < 180.0 {
                            ang
                        } else {
                            360.0 - ang
                        }
                    }
                    360 => ang,
                    s => {
                        return fail(
                            None,
                            format!("source_phi({s}): expected symmetry 90, 180 or 360"),
                        )
                    }
                }
            }
            Lib::Noise3 | Lib::Noise3x | Lib::Noise3y | Lib::Noise3z | Lib::Fnoise3 => {
                let x = [
                    self.arg(&a, 0, f, l)?,
                    self.arg(&a, 1, f, l)?,
                    self.arg(&a, 2, f, l)?,
                ];
                match l {
                    Lib::Noise3 => builtins::noise3(x, 3),
                    Lib::Noise3x => builtins::noise3(x, 0),
                    Lib::Noise3y => builtins::noise3(x, 1),
                    Lib::Noise3z => builtins::noise3(x, 2),
                    _ => builtins::fnoise3(x),
                }
            }
            Lib::Atan2 => {
                let y = self.arg(&a, 0, f, l)?;
                y.atan2(self.arg(&a, 1, f, l)?)
            }
            _ if is_math1(l) => math1(l, self.arg(&a, 0, f, l)?),
            _ => unreachable_lib(l)?,
        };
        if v.is_finite() {
            Ok(v)
        } else {
            self.math_fault(l, v)
        }
    }

    #[cold]
    #[inline(never)]
    fn math_fault(&mut self, l: Lib, v: f64) -> R<f64> {
        self.s.fault(if v.is_nan() {
            Fault::Domain(l.name())
        } else {
            Fault::Range(l.name())
        });
        Ok(0.0)
    }

    fn chan(&self, n: usize) -> R<f64> {
        match self.env.channel(n) {
            Some(v) => Ok(v),
            None => fail(
                None,
                "a source function used where there is no ray (in a constant?)",
            ),
        }
    }

    /// Radiance's `source_corr(v, type)`: photometric corrections for
    /// `ies2rad` sources (0 none, 1 flat, 2 box, 3 local box, 4 cylinder),
    /// sizes from the primitive's real arguments 2..4.
    #[inline(never)]
    fn source_corr(&mut self, a: &LibArgs, f: Option<&Frame>) -> R<f64> {
        let l = Lib::SourceCorr;
        let env = self.env;
        let Some(args) = env.args() else {
            return fail(
                None,
                "source_corr() used where there is no primitive (in a constant?)",
            );
        };
        let mut adj = self.arg(a, 0, f, l)?;
        if args.len() > 1 {
            adj *= args[0];
        }
        if adj <= 0.0 {
            return Ok(0.0);
        }
        let need = |n: usize| -> R<()> {
            if args.len() < n {
                fail(None, "source_corr(): missing real argument(s)")
            } else {
                Ok(())
            }
        };
        let r = |i: usize| args[i - 1];
        let kind = (self.arg(a, 1, f, l)? + 0.5) as i64;
        let (dx, dy, dz) = (self.chan(1)?, self.chan(2)?, self.chan(3)?);
        Ok(match kind {
            0 => adj,
            1 => adj / self.chan(11)?,
            2 => {
                need(4)?;
                adj / (dx.abs() * r(3) * r(4) + dy.abs() * r(2) * r(4) + dz.abs() * r(2) * r(3))
            }
            3 => {
                need(4)?;
                let ts = self.chan(25)?;
                let (px, py, pz) = (self.chan(7)?, self.chan(8)?, self.chan(9)?);
                let mut den = 0.0;
                let d = (px - dx * ts).abs() - r(2) * 0.5;
                if d > 0.0 {
                    den += d * r(3) * r(4);
                }
                let d = (py - dy * ts).abs() - r(3) * 0.5;
                if d > 0.0 {
                    den += d * r(2) * r(4);
                }
                let d = (pz - dz * ts).abs() - r(4) * 0.5;
                if d > 0.0 {
                    den += d * r(2) * r(3);
                }
                adj * ts / den
            }
            4 => {
                need(3)?;
                let d = if dz >= 1.0 { 1.0 - 1e-7 } else { dz };
                adj / (r(2) * r(3) * (1.0 - d * d).sqrt()
                    + 0.25 * std::f64::consts::PI * r(2) * r(2) * d.abs())
            }
            k => {
                return fail(
                    None,
                    format!("source_corr(): illegal second argument {k}, expected 0 to 4"),
                )
            }
        })
    }
}

/// `a^b`; small integral exponents by multiplication (the sky functions'
/// `(Dz+1.01)^10`), within a few ulps of `pow` and several times faster.
#[inline]
pub(crate) fn pow(a: f64, b: f64) -> f64 {
    if b == b.trunc() && b.abs() <= 16.0 {
        a.powi(b as i32)
    } else {
        a.powf(b)
    }
}

/// True for the library functions that are a plain function of one number.
pub(crate) fn is_math1(l: Lib) -> bool {
    matches!(
        l,
        Lib::Acos
            | Lib::Asin
            | Lib::Atan
            | Lib::Ceil
            | Lib::Cos
            | Lib::Erf
            | Lib::Erfc
            | Lib::Exp
            | Lib::Floor
            | Lib::Log
            | Lib::Log10
            | Lib::Rand
            | Lib::Sin
            | Lib::Sqrt
            | Lib::Tan
    )
}

#[inline]
pub(crate) fn math1(l: Lib, x: f64) -> f64 {
    match l {
        Lib::Acos => x.acos(),
        Lib::Asin => x.asin(),
        Lib::Atan => x.atan(),
        Lib::Ceil => x.ceil(),
        Lib::Cos => x.cos(),
        Lib::Erf => builtins::erf(x),
        Lib::Erfc => builtins::erfc(x),
        Lib::Exp => x.exp(),
        Lib::Floor => x.floor(),
        Lib::Log => x.ln(),
        Lib::Log10 => x.log10(),
        Lib::Rand => builtins::rand(x),
        Lib::Sin => x.sin(),
        Lib::Sqrt => x.sqrt(),
        Lib::Tan => x.tan(),
        _ => f64::NAN,
    }
}

#[cold]
fn unreachable_lib(l: Lib) -> R<f64> {
    fail(
        None,
        format!("internal: library function '{}' not dispatched", l.name()),
    )
}

enum LibArgs<'a> {
    Code(&'a [Code]),
    Values(&'a [f64]),
}

impl LibArgs<'_> {
    fn len(&self) -> usize {
        match self {
            LibArgs::Code(c) => c.len(),
            LibArgs::Values(v) => v.len(),
        }
    }
}
