//! eagle2mog never panics and stays bounded: hostile sub-model expansion,
//! nesting and recursion fail fast, every kept regression file gives
//! records or a located error, and a mutation fuzz test over the examples.

use eagle2mog::{import, Options};
use mog::Located;
use std::path::Path;
use std::time::{Duration, Instant};

fn golden(case: &str) -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/golden")
            .join(case)
            .join("bad.asc"),
    )
    .unwrap()
}

#[test]
fn hostile_sub_models_fail_within_a_second() {
    // Debug builds on a shared machine get five (the bound is for release).
    let limit = Duration::from_secs(if cfg!(debug_assertions) { 5 } else { 1 });
    for (case, keep, want) in [
        (
            "err-expansion",
            false,
            "expands to 16777216 placed elements",
        ),
        ("err-nesting", false, "nests sub-models 257 deep"),
        (
            "err-recursion",
            false,
            "it is the sub-model being defined (recursion)",
        ),
    ] {
        let text = golden(case);
        let t = Instant::now();
        let opts = Options {
            keep_instances: keep,
        };
        let e = import(&text[..], "bad.asc", &opts, &mut Vec::<Located>::new()).unwrap_err();
        assert!(t.elapsed() < limit, "{case}: {:?}", t.elapsed());
        assert!(e.to_string().contains(want), "{case}: {e}");
        assert!(e.loc().is_some(), "{case}: {e} has no location");
    }
}

#[test]
fn every_regression_file_gives_records_or_a_located_error() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/regress");
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read(&p).unwrap();
        for keep in [false, true] {
            if let Err(e) = import(
                &text[..],
                "r.asc",
                &Options {
                    keep_instances: keep,
                },
                &mut Vec::<Located>::new(),
            ) {
                assert!(e.loc().is_some(), "{}: {e}", p.display());
            }
        }
    }
}

#[test]
fn fuzz_eagle() {
    let root = testkit::workspace_root().join("examples");
    let seeds: Vec<Vec<u8>> = [
        "tree/tree.asc",
        "testroom/testroom.asc",
        "reception/reception.asc",
    ]
    .iter()
    .map(|f| std::fs::read(root.join(f)).unwrap())
    .chain(std::iter::once(
        std::fs::read(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/solids-and-curves/solids.asc"),
        )
        .unwrap(),
    ))
    .collect();
    testkit::mutate::fuzz(
        "eagle",
        &seeds,
        testkit::mutate::Format::Text,
        1500,
        Duration::from_secs(2),
        |b| {
            // Half the mutants with sub-models kept, half expanded.
            let opts = Options {
                keep_instances: b.len() % 2 == 0,
            };
            import(b, "fuzz.asc", &opts, &mut Vec::<Located>::new()).map(|_| ())
        },
    );
}
