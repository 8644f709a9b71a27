//! A model places library fixtures by name, end to end: an EAGLE model
//! pastes the library's SUBMODEL blocks and INSTANCEs them (a spot turned
//! to aim along +Y, a globe), eagle2mog keeps the instances, and the
//! conversion step replaces each `lum.NAME` instance by
//! `Library::place`, copying each fixture's data files once. Real rtrace
//! then gives the inverse square law's illuminance at both sensors.

use ies2lum::library::{bundled_dir, Library};
use mog::record::Record;
use std::collections::BTreeMap;

#[test]
fn eagle_model_with_library_fixtures_renders_as_placed() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let lib = Library::open(bundled_dir()).unwrap();
    let mut asc = String::from("EAGLE ASCII 1\nUNITS M\n");
    asc += &lib.eagle_submodel("spot-narrow").unwrap();
    asc += &lib.eagle_submodel("globe-60w").unwrap();
    asc += "MODEL room\nINSTANCE lum.spot-narrow\n  NAME spot1\n  ROTATE X 90\n  TRANSLATE 0 0 3\nEND\n";
    asc += "INSTANCE lum.globe-60w\n  NAME bulb1\n  TRANSLATE 5 0 2\nEND\nENDMODEL\n";
    let conv = eagle2mog::convert(
        asc.as_bytes(),
        "room.asc",
        &eagle2mog::Options {
            keep_instances: true,
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    // the conversion step: lum.* instances become placed fixtures
    let mut scene = String::new();
    let mut data: BTreeMap<String, String> = BTreeMap::new();
    let mut n = 0;
    for r in &conv.records {
        if let Record::Instance(i) = r {
            if i.name.starts_with("lum.") {
                n += 1;
                scene += &lib.place(&i.name, &format!("f{n}"), &i.matrix).unwrap();
                for (f, text) in lib.fixture(&i.name).unwrap().data_files {
                    data.insert(f, text);
                }
            }
        }
    }
    assert_eq!(n, 2);
    let dir = tempfile::tempdir().unwrap();
    for (f, text) in &data {
        std::fs::write(dir.path().join(f), text).unwrap();
    }
    std::fs::write(dir.path().join("scene.rad"), &scene).unwrap();
    let oct = rad
        .cmd("oconv")
        .current_dir(dir.path())
        .arg("scene.rad")
        .output()
        .unwrap();
    assert!(
        oct.status.success() && oct.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&oct.stderr)
    );
    std::fs::write(dir.path().join("s.oct"), &oct.stdout).unwrap();
    let rays = "0 6 3 0 -1 0\n5 0 -3 0 0 1\n";
    let out = testkit::run_with_stdin(
        rad.cmd("rtrace")
            .current_dir(dir.path())
            .args(["-h", "-I", "-ab", "0", "-ov", "s.oct"]),
        Some(rays.as_bytes()),
    );
    let lux: Vec<f64> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            179.0 * (0.265 * v[0] + 0.670 * v[1] + 0.065 * v[2])
        })
        .collect();
    let spot = lib
        .photometry(lib.entry("spot-narrow").unwrap())
        .unwrap()
        .unwrap();
    let i_globe = 806.0 / (4.0 * std::f64::consts::PI);
    // sensor 1: the spot's axis 6 m ahead, plus the globe at (5, 0, 2)
    let d = [5.0f64, -6.0, -1.0];
    let r2: f64 = d.iter().map(|x| x * x).sum();
    let want1 = spot.candela[0][0] / 36.0 + i_globe * (6.0 / r2.sqrt()) / r2;
    // sensor 2: 5 m under the globe; the spot aims away
    let want2 = i_globe / 25.0;
    assert!(
        (lux[0] / want1 - 1.0).abs() < 0.01,
        "{} lx, expected {want1}",
        lux[0]
    );
    assert!(
        (lux[1] / want2 - 1.0).abs() < 0.01,
        "{} lx, expected {want2}",
        lux[1]
    );
}
