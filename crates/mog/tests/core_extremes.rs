//! Survey coordinates: a model near 1e7 m with millimetre features passes
//! every mogcore filter unchanged to the last digit, and what is measured of
//! it keeps the millimetres.

use mog::read::Reader;
use mog::write::Writer;
use mog::*;

/// A 1 mm square and a 2 mm triangle sharing an edge, 9,999,999 m out, plus
/// a 0.5 mm sphere; every coordinate has a millimetre part.
const FAR: &str = "mog 1
# survey
material 00007
object kerb
polygon 4
9999999.001 6378137.002 123.003
9999999.002 6378137.002 123.003
9999999.002 6378137.003 123.003
9999999.001 6378137.003 123.003
polygon 3
9999999.002 6378137.002 123.003
9999999.004 6378137.002 123.003
9999999.002 6378137.003 123.003
sphere 9999999.0015 6378137.0025 123.0035 0.0005
";

fn records(text: &str) -> Vec<Record> {
    Reader::new(text.as_bytes(), "far.mog")
        .map(|r| r.unwrap().record)
        .filter(|r| !matches!(r, Record::Comment(_)))
        .collect()
}

fn bits(recs: &[Record]) -> String {
    format!("{recs:?}")
}

#[test]
fn split_keeps_every_digit() {
    let dir = tempfile::tempdir().unwrap();
    let names = split::split(
        Reader::new(FAR.as_bytes(), "far.mog"),
        &split::SplitOptions {
            dir: dir.path().to_path_buf(),
            provenance: "# mogsplit".into(),
        },
    )
    .unwrap();
    let mut all = Vec::new();
    for n in &names {
        let recs = records(&std::fs::read_to_string(n).unwrap());
        all.extend(
            recs.into_iter()
                .filter(|r| !matches!(r, Record::Material(_) | Record::Object(_))),
        );
    }
    let mut want: Vec<Record> = records(FAR)
        .into_iter()
        .filter(|r| r.kind().is_some())
        .collect();
    // Files come back sorted by name: polygons before spheres, as here.
    want.sort_by_key(|r| r.kind());
    assert_eq!(bits(&all), bits(&want));
    assert!(std::fs::read_to_string(&names[0])
        .unwrap()
        .contains("\n9999999.001 6378137.002 123.003\n"));
}

#[test]
fn share_and_unshare_keep_every_digit() {
    let mut w = Writer::new(Vec::new(), "# mogshare").unwrap();
    share::share(
        Reader::new(FAR.as_bytes(), "far.mog"),
        &mut w,
        &Default::default(),
    )
    .unwrap();
    let shared = String::from_utf8(w.into_inner()).unwrap();
    // The shared edge is welded: 5 distinct vertices, not 7.
    assert!(shared.contains("vertices 5\n"), "{shared}");
    let mut w = Writer::new(Vec::new(), "# mogshare --unshare").unwrap();
    share::unshare(Reader::new(shared.as_bytes(), "s.mog"), &mut w).unwrap();
    let back = String::from_utf8(w.into_inner()).unwrap();
    assert_eq!(bits(&records(&back)), bits(&records(FAR)));
    // Welding with a tolerance far below a millimetre changes nothing either.
    let mut w = Writer::new(Vec::new(), "# mogshare -t").unwrap();
    share::share(
        Reader::new(FAR.as_bytes(), "far.mog"),
        &mut w,
        &share::ShareOptions {
            tolerance: 1e-5,
            max_vertices: 0,
        },
    )
    .unwrap();
    assert_eq!(
        String::from_utf8(w.into_inner())
            .unwrap()
            .replace("# mogshare -t", "# mogshare"),
        shared
    );
}

#[test]
fn check_finds_nothing_wrong_far_out() {
    let mut found = Vec::new();
    check::check(Reader::new(FAR.as_bytes(), "far.mog"), |d| {
        found.push(d.to_string());
        Ok(())
    })
    .unwrap();
    assert!(found.is_empty(), "{found:?}");
}

#[test]
fn info_measures_millimetres_far_out() {
    let inf = info::info(Reader::new(FAR.as_bytes(), "far.mog")).unwrap();
    // The box is exactly the extreme coordinates (the sphere lies inside).
    assert_eq!(inf.bbox.min.to_array(), [9999999.001, 6378137.002, 123.003]);
    // The sphere's top is c + r rounded once: within an ulp (1e-9 m here).
    let max = inf.bbox.max.to_array();
    for (got, want) in max.iter().zip([9999999.004, 6378137.003, 123.004]) {
        assert!((got - want).abs() <= 2e-9, "{max:?}");
    }
    assert_eq!(max[0], 9999999.004);
    // About 1 mm² + 1 mm² + the sphere's 4π(0.5 mm)². The stored f64
    // coordinates are 1.9e-9 m apart out here, so the true edge lengths are
    // their exact differences (Sterbenz), not 1 mm; the areas must match those
    // to 1e-9 relative: computed about each face's first vertex, the 1e7
    // offset costs no digits.
    let (x1, x2, x4) = (9999999.001f64, 9999999.002f64, 9999999.004f64);
    let (y2, y3) = (6378137.002f64, 6378137.003f64);
    let want = (x2 - x1) * (y3 - y2)
        + 0.5 * (x4 - x2) * (y3 - y2)
        + 4.0 * std::f64::consts::PI * 0.0005f64.powi(2);
    assert!((want - 5.1415926e-6).abs() < 1e-11);
    assert!(
        (inf.area - want).abs() <= 1e-9 * want + 1e-15,
        "{} vs {want}",
        inf.area
    );
}
