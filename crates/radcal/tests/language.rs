//! The language's rules, each with a known answer, and its failures, each
//! with a located message.

use proptest::prelude::*;
use radcal::{Context, Fault, Loc, RayEnv, Scratch, Session};

fn origin() -> Loc {
    Loc {
        file: "scene.rad".into(),
        line: 7,
        col: 1,
    }
}

/// A session with no library path: the built-in prelude stands in for
/// rayinit.cal.
fn session(defs: &str) -> Session {
    let mut s = Session::new(vec![]).expect("session");
    s.load_str(defs, "test.cal", &Context::global())
        .expect("load");
    s
}

fn eval_env(defs: &str, expr: &str, env: &RayEnv) -> (f64, Vec<(Fault, u64)>) {
    let mut s = session(defs);
    let e = s
        .parse_expr(expr, &Context::global(), &origin())
        .expect("parse");
    let (p, _) = s.compile(&[e]).expect("compile");
    let mut scratch = Scratch::new();
    let v = p.evaluator(env, &mut scratch).eval(0).expect("eval");
    (v, scratch.take_faults())
}

fn eval(defs: &str, expr: &str) -> f64 {
    let (v, f) = eval_env(
        defs,
        expr,
        &RayEnv {
            args: vec![2.0, 3.0],
            ..Default::default()
        },
    );
    assert!(f.is_empty(), "{f:?}");
    v
}

fn compile_error(defs: &str, expr: &str) -> String {
    let mut s = Session::new(vec![]).expect("session");
    if let Err(e) = s.load_str(defs, "test.cal", &Context::global()) {
        return e.to_string();
    }
    let e = match s.parse_expr(expr, &Context::global(), &origin()) {
        Ok(e) => e,
        Err(e) => return e.to_string(),
    };
    match s.compile(&[e]) {
        Ok(_) => panic!("'{expr}' compiled"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn precedence_and_associativity_as_radiance() {
    assert_eq!(eval("", "1-2-3"), -4.0);
    assert_eq!(eval("", "8/2/2"), 2.0);
    assert_eq!(eval("", "2^3^2"), 512.0);
    // unary minus binds tighter than ^ in Radiance
    assert_eq!(eval("", "-2^2"), 4.0);
    assert_eq!(eval("", "2^-1"), 0.5);
    assert_eq!(eval("", "2*-3+1"), -5.0);
    assert_eq!(eval("", "1+2*3^2"), 19.0);
    assert_eq!(eval("", "+(4)"), 4.0);
}

#[test]
fn numbers_comments_and_statements() {
    assert_eq!(
        eval(
            "a = 1.5e-3; b = .25 { a {nested} comment }; c = 2.;",
            "a+b+c"
        ),
        2.2515
    );
    assert_eq!(eval("x = 3", "x"), 3.0); // last ';' may be omitted
    assert_eq!(eval(";; y : 4;;", "y"), 4.0);
}

#[test]
fn names_hold_dots_and_end_at_white_space() {
    assert_eq!(eval("a.b_c = 5;", "a.b_c"), 5.0);
    let e = compile_error("a b = 5;", "1");
    assert!(
        e.starts_with("test.cal:1:3: expected '=' or ':' after 'a', found 'b'"),
        "{e}"
    );
}

#[test]
fn functions_recursion_and_lazy_arguments() {
    assert_eq!(eval("fact(n) = if(n-1, n*fact(n-1), 1);", "fact(5)"), 120.0);
    // the unused argument would divide by zero: lazy arguments never evaluate it
    let (v, f) = eval_env("first(a,b) = a;", "first(7, 1/Dx)", &RayEnv::default());
    assert_eq!((v, f.len()), (7.0, 0));
    assert_eq!(eval("f(x) = x*x; g(h, y) = h(y) + 1;", "g(f, 3)"), 10.0);
    // a parameter naming a function, passed on through another call
    assert_eq!(
        eval(
            "f(x) = x*x; g(h, y) = h(y); k(h2, y) = g(h2, y);",
            "k(f, 4)"
        ),
        16.0
    );
    assert_eq!(eval("", "dot(P, N)"), 0.0);
}

#[test]
fn library_functions() {
    assert_eq!(eval("", "select(0, 10, 20, 30)"), 3.0);
    assert_eq!(eval("", "select(2, 10, 20, 30)"), 20.0);
    assert_eq!(eval("", "max(1, 5, 3)") + eval("", "min(4, -2, 8)"), 3.0);
    assert_eq!(eval("", "floor(-1.5) + ceil(1.2)"), 0.0);
    assert!((eval("", "atan2(1, 1)") - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    assert!((eval("", "log10(1000) + log(exp(1))") - 4.0).abs() < 1e-15);
    assert_eq!(eval("", "if(0, 1, 2) + if(-1, 1, 2) + if(.1, 1, 2)"), 5.0);
    assert_eq!(
        eval("", "and(1, -1) + or(-1, 1) + not(1) + abs(-3)"),
        1.0 + 1.0 - 1.0 + 3.0 - 2.0
    );
    // Radiance's rand(): a fixed hash into [0,1)
    let r = eval("", "rand(0.5)");
    assert!((0.0..1.0).contains(&r));
    assert_eq!(r, eval("", "rand(0.5)"));
}

#[test]
fn arguments_of_the_primitive() {
    assert_eq!(eval("", "arg(0) + arg(1)*10 + A2*100"), 2.0 + 20.0 + 300.0);
    assert_eq!(eval("", "AC"), 2.0);
    let mut s = session("");
    let e = s.parse_expr("A5", &Context::global(), &origin()).unwrap();
    let (p, _) = s.compile(&[e]).unwrap();
    let env = RayEnv {
        args: vec![1.0],
        ..Default::default()
    };
    let err = p.evaluator(&env, &mut Scratch::new()).eval(0).unwrap_err();
    assert_eq!(
        err.to_string(),
        "missing real argument 5: the primitive has 1"
    );
}

#[test]
fn faults_give_zero_and_are_counted() {
    let env = RayEnv::default();
    let (v, f) = eval_env("", "1/Dx + 2", &env);
    assert_eq!((v, f), (2.0, vec![(Fault::DivisionByZero, 1)]));
    let (v, f) = eval_env("", "sqrt(Dx-1)", &env);
    assert_eq!((v, f), (0.0, vec![(Fault::Domain("sqrt"), 1)]));
    let (v, f) = eval_env("", "log(Dx)", &env);
    assert_eq!((v, f), (0.0, vec![(Fault::Range("log"), 1)]));
    let (v, f) = eval_env("", "(Dx-1)^.5", &env);
    assert_eq!((v, f), (0.0, vec![(Fault::IllegalPower, 1)]));
    let (v, f) = eval_env("", "select(Dx+9, 1, 2)", &env);
    assert_eq!((v, f), (0.0, vec![(Fault::Domain("select"), 1)]));
}

#[test]
fn errors_are_located() {
    assert_eq!(
        compile_error("x = 1 +;", "x"),
        "test.cal:1:8: expected a number, name or '(', found ';'"
    );
    assert_eq!(
        compile_error("x = y*2;", "x"),
        "test.cal:1:5: undefined variable 'y'"
    );
    assert_eq!(
        compile_error("x = 2*nosuch(1);", "x"),
        "test.cal:1:7: undefined function 'nosuch'"
    );
    assert_eq!(
        compile_error("x = 1/(2-2);", "x"),
        "test.cal:1:6: division by a constant zero"
    );
    assert_eq!(
        compile_error("f(a,b) = a+b;", "f(1)"),
        "scene.rad:7:1: 'f' takes 2 arguments, found 1"
    );
    assert_eq!(
        compile_error("", "atan2(1)"),
        "scene.rad:7:1: 'atan2' takes 2 arguments, found 1"
    );
    assert_eq!(
        compile_error("", "Dx +"),
        "scene.rad:7:1: in expression 'Dx +': expected a number, name or '(', found end of input"
    );
    assert_eq!(
        compile_error("x = 1; { open", "x"),
        "test.cal:1:8: comment '{' is never closed, expected '}'"
    );
    assert_eq!(
        compile_error("x = $30;", "x"),
        "test.cal:1:5: illegal channel '$30', expected $1 to $27"
    );
    assert_eq!(
        compile_error("", "sqrt(-1)"),
        "scene.rad:7:1: bad constant expression: sqrt(): domain error"
    );
}

#[test]
fn endless_recursion_is_an_error_not_a_crash() {
    let mut s = session("f(x) = f(x) + 1; a = b; b = a;");
    let e1 = s.parse_expr("f(1)", &Context::global(), &origin()).unwrap();
    let e2 = s.parse_expr("a", &Context::global(), &origin()).unwrap();
    let (p, _) = s.compile(&[e1, e2]).unwrap();
    let env = RayEnv::default();
    let mut scratch = Scratch::new();
    let err = p.evaluator(&env, &mut scratch).eval(0).unwrap_err();
    assert!(err.to_string().contains("nested deeper than"), "{err}");
    let err = p.evaluator(&env, &mut scratch).eval(1).unwrap_err();
    assert!(err.to_string().contains("nested deeper than"), "{err}");
}

#[test]
fn contexts_keep_files_apart() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("one.cal"), "k = 1; v = k*10; w = shared;").unwrap();
    std::fs::write(dir.path().join("two.cal"), "k = 2; v = k*10;").unwrap();
    let mut s = Session::new(vec![dir.path().to_path_buf()]).unwrap();
    s.load_str("shared = 5;", "globals", &Context::global())
        .unwrap();
    let c1 = s.use_file("one.cal").unwrap();
    let c2 = s.use_file("two.cal").unwrap();
    let e1 = s.parse_expr("v", &c1, &origin()).unwrap();
    let e2 = s.parse_expr("v", &c2, &origin()).unwrap();
    // an explicit context reaches another file's definition
    let e3 = s.parse_expr("k`one + shared", &c2, &origin()).unwrap();
    let e4 = s.parse_expr("w", &c1, &origin()).unwrap();
    let (p, _) = s.compile(&[e1, e2, e3, e4]).unwrap();
    let env = RayEnv::default();
    let mut scratch = Scratch::new();
    let mut ev = p.evaluator(&env, &mut scratch);
    let got: Vec<f64> = (0..4).map(|i| ev.eval(i).unwrap()).collect();
    assert_eq!(got, [10.0, 20.0, 6.0, 5.0]);
    // `w` is defined only in one.cal
    let e5 = s.parse_expr("w", &c2, &origin()).unwrap();
    assert_eq!(
        s.compile(&[e5]).unwrap_err().to_string(),
        "scene.rad:7:1: undefined variable 'w'"
    );
}

#[test]
fn missing_function_file_is_an_error() {
    let mut s = Session::new(vec!["/nonexistent".into()]).unwrap();
    let e = s.use_file("nosuch.cal").unwrap_err().to_string();
    assert_eq!(
        e,
        "cannot find function file 'nosuch.cal' along the library path '/nonexistent'"
    );
}

#[test]
fn function_entries_call_with_numbers() {
    let mut s = session("scale(v) = v*A1;");
    let f = s.func_entry("scale", &Context::global(), &origin());
    let g = s.func_entry("sqrt", &Context::global(), &origin());
    let (p, _) = s.compile(&[f, g]).unwrap();
    assert_eq!((p.arity(0), p.arity(1)), (1, 1));
    let env = RayEnv {
        args: vec![3.0],
        ..Default::default()
    };
    let mut scratch = Scratch::new();
    let mut ev = p.evaluator(&env, &mut scratch);
    assert_eq!(ev.call(0, &[2.0]).unwrap(), 6.0);
    assert_eq!(ev.call(1, &[16.0]).unwrap(), 4.0);
    let mut s = session("notfn = 1;");
    let f = s.func_entry("notfn", &Context::global(), &origin());
    assert_eq!(
        s.compile(&[f]).unwrap_err().to_string(),
        "scene.rad:7:1: 'notfn' is a variable, expected a function"
    );
}

#[test]
fn variables_are_cached_per_evaluation_only() {
    let mut s = session("x = Dx*2;");
    let e = s
        .parse_expr("x + x", &Context::global(), &origin())
        .unwrap();
    let (p, _) = s.compile(&[e]).unwrap();
    let mut scratch = Scratch::new();
    let mut env = RayEnv::default();
    env.chan[0] = 1.0;
    assert_eq!(p.evaluator(&env, &mut scratch).eval(0).unwrap(), 4.0);
    env.chan[0] = 3.0;
    assert_eq!(p.evaluator(&env, &mut scratch).eval(0).unwrap(), 12.0);
}

proptest! {
    #[test]
    fn parser_never_panics(src in "[-+*/^(),;:=$a-z0-9. {}`]{0,40}") {
        let mut s = Session::new(vec![]).unwrap();
        let _ = s.load_str(&src, "fuzz.cal", &Context::global());
        if let Ok(e) = s.parse_expr(&src, &Context::global(), &origin()) {
            if let Ok((p, _)) = s.compile(&[e]) {
                let env = RayEnv::default();
                let v = p.evaluator(&env, &mut Scratch::new()).eval(0);
                if let Ok(v) = v { prop_assert!(!v.is_nan()); }
            }
        }
    }
}

#[test]
fn known_arguments_fold_at_compile_time() {
    let mut s = session("pick = select(A1, 10, 20, Dx); c = Acos(A2)*2;");
    let e1 = s.parse_expr("pick", &Context::global(), &origin()).unwrap();
    let e2 = s.parse_expr("c", &Context::global(), &origin()).unwrap();
    let e3 = s.parse_expr("A3", &Context::global(), &origin()).unwrap();
    let (p, _) = s.compile_for_args(&[e1, e2, e3], &[2.0, 0.5]).unwrap();
    assert_eq!(p.constant_value(0), Some(20.0));
    assert_eq!(p.constant_value(1), Some(0.5f64.acos() * 2.0));
    // a missing argument is still an error, but only when evaluated
    assert_eq!(p.constant_value(2), None);
    let env = RayEnv {
        args: vec![2.0, 0.5],
        ..Default::default()
    };
    let err = p.evaluator(&env, &mut Scratch::new()).eval(2).unwrap_err();
    assert_eq!(
        err.to_string(),
        "missing real argument 3: the primitive has 2"
    );
}

#[test]
fn programs_are_shared_between_threads() {
    fn shared<T: Send + Sync>() {}
    fn sent<T: Send>() {}
    shared::<radcal::Program>();
    sent::<Session>();
    sent::<Scratch>();
}
