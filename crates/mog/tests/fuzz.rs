//! The MOG reader and the stages after it never panic and never hang on
//! any bytes: a mutation fuzz test over the golden inputs (testkit's
//! structure-aware mutator, seeded, so a failure reproduces). Each mutant is
//! read; what reads is summarised, linted, punched, triangulated and shared
//! in memory, so geometry that only a mutant could make (huge, NaN-free but
//! degenerate, self-crossing) meets the same code real files do.
//! `FUZZ_ITERS=100000 cargo test --release -p mog --test fuzz` for a longer
//! run (`scripts/fuzz` runs every parser's).

use mog::stream::from_records;
use mog::Located;
use std::path::Path;
use std::time::Duration;

fn stages(bytes: &[u8]) -> Result<(), mog::error::Error> {
    let recs: Vec<Located> = mog::read::Reader::new(bytes, "fuzz.mog").collect::<Result<_, _>>()?;
    mog::info::info(from_records(recs.clone()))?;
    mog::check::check(from_records(recs.clone()), |_| Ok(()))?;
    let mut ok = |_: &mog::error::Warning| Ok(());
    let mut punched: Vec<Located> = Vec::new();
    mog::filter::punch(from_records(recs.clone()), &mut punched, true, &mut ok)?;
    let mut tris: Vec<Located> = Vec::new();
    mog::filter::triangulate(from_records(recs), &mut tris, &mut ok)?;
    let mut shared: Vec<Located> = Vec::new();
    mog::share::share(from_records(tris), &mut shared, &Default::default())?;
    Ok(())
}

#[test]
fn fuzz_mog() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let mut seeds: Vec<Vec<u8>> = Vec::new();
    let mut dirs: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    dirs.sort();
    for d in dirs {
        let mut files: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "mog"))
            .collect();
        files.sort();
        for f in files {
            seeds.push(std::fs::read(f).unwrap());
        }
    }
    assert!(seeds.len() >= 8, "seed files missing");
    let c = testkit::mutate::fuzz(
        "mog",
        &seeds,
        testkit::mutate::Format::Text,
        1500,
        Duration::from_secs(2),
        stages,
    );
    // Mutants are mostly almost valid: both outcomes must be common, or the
    // mutator is not reaching the stages behind the reader.
    assert!(c.ok > 0 && c.err > 0, "{c:?}");
}
