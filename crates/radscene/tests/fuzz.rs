//! The Radiance scene parser never panics and never hangs on any text, and
//! what it accepts the writer writes back to the same primitives: a
//! mutation fuzz test over scene files of the repository (testkit's
//! seeded, structure-aware mutator). Mutants with a `!` are refused before
//! parsing: a mutated command line would be run by the shell.
//! `FUZZ_ITERS=100000 cargo test --release -p radscene --test fuzz` for a
//! longer run (`scripts/fuzz` runs every parser's).

use radscene::write::{PrimitiveSink, Writer};
use std::path::Path;
use std::time::Duration;

fn round_trip(bytes: &[u8]) -> Result<(), String> {
    let text = std::str::from_utf8(bytes).map_err(|e| e.to_string())?;
    if text.contains('!') {
        return Err("a command line: not run".into());
    }
    let prims = radscene::parse_str(text, "fuzz.rad").map_err(|e| e.to_string())?;
    let _ = radscene::check_modifiers(&prims);
    let mut w = Writer::new(Vec::new());
    for p in &prims {
        w.primitive(p).map_err(|e| e.to_string())?;
    }
    let again = String::from_utf8(w.into_inner().map_err(|e| e.to_string())?).unwrap();
    let back = radscene::parse_str(&again, "again.rad")
        .unwrap_or_else(|e| panic!("written text does not parse: {e}\n{again}"));
    assert_eq!(back.len(), prims.len());
    for (a, b) in prims.iter().zip(&back) {
        assert_eq!(
            (&a.modifier, &a.ptype, &a.ident, &a.sargs, &a.iargs),
            (&b.modifier, &b.ptype, &b.ident, &b.sargs, &b.iargs)
        );
        let same = a.rargs.len() == b.rargs.len()
            && a.rargs
                .iter()
                .zip(&b.rargs)
                .all(|(x, y)| x == y || (x.is_nan() && y.is_nan()));
        assert!(same, "{:?} written back as {:?}", a.rargs, b.rargs);
    }
    Ok(())
}

#[test]
fn fuzz_radscene() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut seeds: Vec<Vec<u8>> = [
        "crates/render/tests/data/testroom.rad",
        "crates/render/tests/data/sunroom.rad",
        "examples/materials.rad",
        "crates/mog2rad/tests/golden/torus-worm/stdout",
        "crates/mog2rad/tests/golden/polygon-holes/stdout",
    ]
    .iter()
    .filter_map(|f| std::fs::read_to_string(root.join(f)).ok())
    .map(|t| {
        // No command lines in the seeds either.
        t.lines()
            .filter(|l| !l.trim_start().starts_with('!'))
            .collect::<Vec<_>>()
            .join("\n")
            .into_bytes()
    })
    .collect();
    seeds.push(
        b"void plastic \"quoted name\"\n0\n0\n5 .5 .5 .5 0 0\n\n'quoted name' sphere s 0 0 4 0 0 0 1\nvoid alias a 'quoted name'\n"
            .to_vec(),
    );
    assert!(seeds.len() >= 4, "seed files missing");
    let c = testkit::mutate::fuzz(
        "radscene",
        &seeds,
        testkit::mutate::Format::Text,
        1500,
        Duration::from_secs(2),
        round_trip,
    );
    assert!(c.ok > 0 && c.err > 0, "{c:?}");
}
