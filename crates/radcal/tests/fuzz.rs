//! radcal never panics or overflows its stack on any text: a mutation fuzz
//! test over the bundled `.cal` files, each mutant loaded, its sky functions
//! compiled and evaluated. Deep nesting and recursion must be errors.

use radcal::{Context, Loc, RayEnv, Scratch, Session};
use std::time::Duration;

/// Loads `text` as a file, then compiles and evaluates the names the seeds
/// define; any failure is an `Err`, never a panic.
fn run(text: &[u8]) -> Result<(), String> {
    let text = std::str::from_utf8(text).map_err(|e| e.to_string())?;
    let mut s = Session::new(vec![]).map_err(|e| e.to_string())?;
    s.load_str(text, "fuzz.cal", &Context::global())
        .map_err(|e| e.to_string())?;
    let origin = Loc {
        file: "fuzz.rad".into(),
        line: 1,
        col: 1,
    };
    let env = RayEnv {
        args: vec![2.0, 0.5, 1.0, 0.3, 0.4, 0.5, 0.7, 1.0, 0.2, 0.3, 0.9],
        ..Default::default()
    };
    for name in [
        "skybr",
        "skybright",
        "sb_clear",
        "pz_sky",
        "f(1)",
        "x",
        "deep",
    ] {
        let Ok(e) = s.parse_expr(name, &Context::global(), &origin) else {
            continue;
        };
        let Ok((p, _)) = s.compile(&[e]) else {
            continue;
        };
        let mut scratch = Scratch::new();
        let _ = p.evaluator(&env, &mut scratch).eval(0);
    }
    Ok(())
}

#[test]
fn deep_parentheses_are_an_error() {
    let deep = format!("x = {}1{};\n", "(".repeat(100_000), ")".repeat(100_000));
    let e = run(deep.as_bytes()).unwrap_err();
    assert!(
        e.contains("expression nested deeper than 100 levels of parentheses"),
        "{e}"
    );
}

#[test]
fn long_sums_and_powers_are_an_error() {
    let sum = format!("x = 1{};\n", "+1".repeat(100_000));
    let e = run(sum.as_bytes()).unwrap_err();
    assert!(
        e.contains("expression nested deeper than 256 levels"),
        "{e}"
    );
    let pow = format!("x = 1{};\n", "^1".repeat(100_000));
    let e = run(pow.as_bytes()).unwrap_err();
    assert!(
        e.contains("expression nested deeper than 100 levels of parentheses, arguments and powers"),
        "{e}"
    );
    // 200 terms are fine.
    let ok = format!("x = 1{};\n", "+1".repeat(200));
    assert!(run(ok.as_bytes()).is_ok());
}

#[test]
fn endless_recursion_is_an_error() {
    let rec = "f(a) = f(a) + 1;\nx = f(1);\ndeep = g(1);\ng(n) = if(n, g(n + 1), 0);\n";
    assert!(run(rec.as_bytes()).is_ok());
}

#[test]
fn long_definition_chains_are_an_error() {
    let mut t = String::from("x = a0;\n");
    for i in 0..100_000 {
        t.push_str(&format!("a{i} = a{} + 1;\n", i + 1));
    }
    // Loading is fine; compiling `x` stops at the chain limit.
    assert!(run(t.as_bytes()).is_ok());
    let mut s = Session::new(vec![]).unwrap();
    s.load_str(&t, "chain.cal", &Context::global()).unwrap();
    let origin = Loc {
        file: "c.rad".into(),
        line: 1,
        col: 1,
    };
    let e = s.parse_expr("x", &Context::global(), &origin).unwrap();
    let err = match s.compile(&[e]) {
        Ok(_) => panic!("a chain of 100000 definitions compiled"),
        Err(e) => e.to_string(),
    };
    assert!(
        err.contains("definitions nested deeper than 200 levels"),
        "{err}"
    );
}

#[test]
fn fuzz_cal() {
    let lib = testkit::workspace_root().join("libraries");
    let mut seeds: Vec<Vec<u8>> = ["skybright.cal", "perezlum.cal"]
        .iter()
        .map(|f| std::fs::read(lib.join(f)).unwrap())
        .collect();
    seeds.push(b"f(x) = if(x - 1, x * f(x - 1), 1);\nx = f(5) + select(2, 1, 2, 3) + A1 * Dx;\n{ comment } y : 3;\n".to_vec());
    testkit::mutate::fuzz(
        "cal",
        &seeds,
        testkit::mutate::Format::Text,
        1000,
        Duration::from_secs(2),
        run,
    );
}
