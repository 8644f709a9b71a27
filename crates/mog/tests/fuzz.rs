//! The MOG reader and the stages after it never panic and never hang on
//! any bytes: a mutation fuzz test over the golden inputs (testkit's
//! structure-aware mutator, seeded, so a failure reproduces). Each mutant is
//! read; what reads is summarised, linted, punched, triangulated and shared
//! in memory, so geometry that only a mutant could make (huge, NaN-free but
//! degenerate, self-crossing) meets the same code real files do. The
//! reading by runs of faces with kept vertex text (mog2rad's) must give the
//! same records or the same error.
//! `FUZZ_ITERS=100000 cargo test --release -p mog --test fuzz` for a longer
//! run (`scripts/fuzz` runs every parser's).

use mog::stream::from_records;
use mog::Located;
use std::path::Path;
use std::time::Duration;

/// The records (or the first error) read by runs of faces with the
/// vertex text kept, as mog2rad reads: each copied text is checked against
/// its numbers.
fn by_runs(bytes: &[u8]) -> Result<Vec<Located>, String> {
    let mut r = mog::read::Reader::new(std::io::BufReader::with_capacity(97, bytes), "fuzz.mog");
    r.keep_vertex_text(true);
    let file: std::sync::Arc<str> = std::sync::Arc::from("fuzz.mog");
    let mut slot = Located {
        loc: mog::Loc::new(file.clone(), 0, 0),
        record: mog::Record::Face(mog::Face::default()),
    };
    let (mut idx, mut ar, mut out) = (Vec::new(), Vec::new(), Vec::new());
    loop {
        let (first, n) = r.next_faces(&mut idx, &mut ar, 5);
        let mut at = 0;
        for (k, &a) in ar.iter().enumerate().take(n) {
            out.push(Located {
                loc: mog::Loc::new(file.clone(), first + k as u32, 1),
                record: mog::Record::Face(mog::Face {
                    indices: idx[at..at + a as usize].to_vec(),
                }),
            });
            at += a as usize;
        }
        if n > 0 {
            continue;
        }
        match r.next_into(&mut slot) {
            None => return Ok(out),
            Some(Err(e)) => return Err(e.to_string()),
            Some(Ok(())) => {}
        }
        if let mog::Record::Vertices(v) = &slot.record {
            let t = r.take_vertex_text().expect("text kept");
            assert!(
                t.agrees_with(&v.positions),
                "copied text is not the numbers'"
            );
        }
        out.push(slot.clone());
    }
}

fn stages(bytes: &[u8]) -> Result<(), mog::error::Error> {
    // The run reader reads what the record reader reads, or fails alike.
    let plain: Result<Vec<Located>, String> = mog::read::Reader::new(bytes, "fuzz.mog")
        .collect::<Result<_, _>>()
        .map_err(|e: mog::ReadError| e.to_string());
    assert_eq!(by_runs(bytes), plain, "runs and records differ");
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
