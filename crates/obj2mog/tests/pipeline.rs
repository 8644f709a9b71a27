//! obj2mog against real Radiance and through the MOG library: area and box
//! equal obj2rad's, non-planar faces triangulate, real files keep their
//! faces and materials, and coordinates survive exactly.

use glam::DVec3;
use mog::Record;
use obj2mog::{convert_path, convert_text, Options};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn opts_for(path: &Path) -> Options {
    Options {
        base_dir: path.parent().unwrap().to_path_buf(),
        ..Default::default()
    }
}

fn mog_bytes(path: &Path) -> Vec<u8> {
    let conv = convert_path(path, &opts_for(path)).unwrap();
    let mut w = mog::write::Writer::new(Vec::new(), "# obj2mog test").unwrap();
    conv.for_each_record(|r| w.write(r)).unwrap();
    w.finish().unwrap();
    w.into_inner()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

/// The check: `obj2mog FILE | moginfo --json` gives the same area and
/// bounding box as real obj2rad then getbbox (area summed from the polygons
/// obj2rad writes), within 1e-9 relative. The summary is moginfo's own
/// library code (`mog::info`), the JSON exactly what `moginfo --json` prints.
#[test]
fn area_and_bbox_equal_real_obj2rad() {
    let Some(rad) = testkit::radiance() else {
        eprintln!("skipped: real Radiance not installed (CI=true makes this a failure)");
        return;
    };
    let path = data("planar_house.obj");
    let bytes = mog_bytes(&path);
    let info = mog::info::info(mog::read::Reader::new(&bytes[..], "planar_house.mog")).unwrap();
    let json = info.to_json();
    let area = json["area"].as_f64().unwrap();
    let bmin: Vec<f64> = json["bbox"]["min"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let bmax: Vec<f64> = json["bbox"]["max"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();

    let radtext = rad.run("obj2rad", &[path.to_str().unwrap()], None);
    // Sum the polygons' areas (Newell) from obj2rad's own output.
    let toks: Vec<&str> = radtext
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .flat_map(|l| l.split_whitespace())
        .collect();
    let mut i = 0;
    let mut rad_area = 0.0;
    let mut polygons = 0;
    let (mut vmin, mut vmax) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    while i + 2 < toks.len() {
        // modifier type name, then the string, integer and real argument lists.
        let kind = toks[i + 1];
        let mut j = i + 3;
        let n0: usize = toks[j].parse().unwrap();
        j += 1 + n0;
        let n1: usize = toks[j].parse().unwrap();
        j += 1 + n1;
        let n2: usize = toks[j].parse().unwrap();
        let reals: Vec<f64> = toks[j + 1..j + 1 + n2]
            .iter()
            .map(|t| t.parse().unwrap())
            .collect();
        if kind == "polygon" {
            let pts: Vec<DVec3> = reals
                .chunks(3)
                .map(|c| DVec3::new(c[0], c[1], c[2]))
                .collect();
            rad_area += mog::geom::loop_area(&pts);
            for p in &pts {
                vmin = vmin.min(*p);
                vmax = vmax.max(*p);
            }
            polygons += 1;
        } else {
            assert!(
                matches!(kind, "texfunc" | "colorfunc"),
                "unexpected obj2rad primitive '{kind}'"
            );
        }
        i = j + 1 + n2;
    }
    assert!(polygons >= 10, "obj2rad wrote {polygons} polygons");
    assert!(
        close(area, rad_area, 1e-9),
        "area: obj2mog {area} vs obj2rad {rad_area}"
    );
    // getbbox prints 6 significant digits (`%g`), so it can confirm the box
    // only to 1e-5 relative; the 1e-9 check is against the extent of
    // obj2rad's own vertices, which it prints to 12 digits.
    let bb = rad.run("getbbox", &["-h"], Some(radtext.as_bytes()));
    let v: Vec<f64> = bb.split_whitespace().map(|t| t.parse().unwrap()).collect();
    let (gmin, gmax) = ([v[0], v[2], v[4]], [v[1], v[3], v[5]]);
    for k in 0..3 {
        assert!(
            close(bmin[k], vmin[k], 1e-9),
            "bbox min {k}: {} vs obj2rad {}",
            bmin[k],
            vmin[k]
        );
        assert!(
            close(bmax[k], vmax[k], 1e-9),
            "bbox max {k}: {} vs obj2rad {}",
            bmax[k],
            vmax[k]
        );
        assert!(
            close(bmin[k], gmin[k], 1e-5),
            "bbox min {k}: {} vs getbbox {}",
            bmin[k],
            gmin[k]
        );
        assert!(
            close(bmax[k], gmax[k], 1e-5),
            "bbox max {k}: {} vs getbbox {}",
            bmax[k],
            gmax[k]
        );
    }
}

/// Badly non-planar n-gons (a twisted quad, a saddle hexagon, a warped star)
/// go through obj2mog and MOG's triangulation without error or NaN.
#[test]
fn non_planar_faces_triangulate() {
    let bytes = mog_bytes(&data("nonplanar.obj"));
    let mut ctx = mog::context::Context::new();
    let mut faces = 0;
    for rec in mog::read::Reader::new(&bytes[..], "nonplanar.mog") {
        let rec = rec.unwrap().record;
        ctx.update(&rec);
        if let Record::Face(f) = &rec {
            let pts = ctx.face_positions(f).unwrap();
            let n = pts.len();
            let tris = mog::geom::triangulate(&mog::Polygon {
                outer: pts,
                holes: vec![],
            })
            .unwrap_or_else(|e| panic!("face {faces}: {e:?}"));
            assert_eq!(tris.len(), n - 2);
            assert!(tris
                .iter()
                .flatten()
                .flat_map(|p| p.to_array())
                .all(f64::is_finite));
            assert!(tris.iter().all(|t| mog::geom::loop_area(t) > 0.0));
            faces += 1;
        }
    }
    assert_eq!(faces, 3);
}

/// The Cornell box from tobj's own tests (public): quads, negative indices,
/// two mtllibs, five materials of which four are used, one object without
/// faces (its face is commented out), a name repeated by `usemtl` twice.
#[test]
fn cornell_box_keeps_every_face_and_material() {
    let path = data("cornell_box.obj");
    let conv = convert_path(&path, &opts_for(&path)).unwrap();
    assert!(conv.warnings.is_empty(), "{:?}", conv.warnings);
    let recs: Vec<&Record> = conv.records.iter().map(|l| &l.record).collect();
    let faces: Vec<&mog::Face> = recs
        .iter()
        .filter_map(|r| match r {
            Record::Face(f) => Some(f),
            _ => None,
        })
        .collect();
    assert_eq!(faces.len(), 18);
    assert!(faces.iter().all(|f| f.indices.len() == 4));
    let used: Vec<&str> = conv.resolver.seen().iter().map(|s| s.0.as_str()).collect();
    assert_eq!(used, ["white", "light", "green", "red"]);
    let objects: Vec<&str> = recs
        .iter()
        .filter_map(|r| match r {
            Record::Object(o) => Some(o.as_str()),
            _ => None,
        })
        .collect();
    assert!(objects.contains(&"tall_block") && !objects.contains(&"front_wall"));
    // `f -4 -3 -2 -1` after the light's four vertices is the light itself.
    let at = recs
        .iter()
        .position(|r| matches!(r, Record::Object(o) if o == "light"))
        .unwrap();
    let Some(Record::Vertices(v)) = recs[at..].iter().find(|r| matches!(r, Record::Vertices(_)))
    else {
        panic!("no vertex table after object light")
    };
    assert_eq!(v.positions[0], DVec3::new(343.0, 548.0, 227.0));
    let Some(Record::Face(f)) = recs[at..].iter().find(|r| matches!(r, Record::Face(_))) else {
        panic!()
    };
    assert_eq!(f.indices, [0, 1, 2, 3]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any finite coordinates, written as OBJ text by Rust's shortest
    /// round-trip formatting, come out of obj2mog and back through the MOG
    /// reader bit for bit, in face order, with negative indices resolved.
    #[test]
    fn coordinates_survive_exactly(
        pts in prop::collection::vec(prop::array::uniform3(-1e7f64..1e7), 3..12),
        neg in any::<bool>(),
    ) {
        let mut text = String::new();
        for p in &pts {
            text.push_str(&format!("v {:?} {:?} {:?}\n", p[0], p[1], p[2]));
        }
        let n = pts.len() as i64;
        let idx: Vec<String> = (0..n).map(|i| if neg { (i - n).to_string() } else { (i + 1).to_string() }).collect();
        text.push_str(&format!("f {}\n", idx.join(" ")));
        let conv = convert_text(text.as_bytes(), "p.obj", &Options::default()).unwrap();
        let mut w = mog::write::Writer::new(Vec::new(), "# p").unwrap();
        conv.for_each_record(|r| w.write(r)).unwrap();
        let bytes = w.into_inner();
        let mut ctx = mog::context::Context::new();
        let mut got = None;
        for rec in mog::read::Reader::new(&bytes[..], "p.mog") {
            let rec = rec.unwrap().record;
            ctx.update(&rec);
            if let Record::Face(f) = &rec {
                got = Some(ctx.face_positions(f).unwrap());
            }
        }
        let want: Vec<DVec3> = pts.iter().map(|p| DVec3::from_array(*p)).collect();
        prop_assert_eq!(got.unwrap(), want);
    }
}

/// An OBJ of random spellings: every coordinate form testkit's meshgen
/// makes, faces of three or more corners (some with normals, whose tables
/// take the record path), groups and materials.
fn random_obj() -> impl Strategy<Value = String> {
    let group = (
        prop::collection::vec(
            (
                testkit::meshgen::coordinate(),
                testkit::meshgen::coordinate(),
                testkit::meshgen::coordinate(),
            ),
            3..10,
        ),
        prop::collection::vec(prop::collection::vec(0usize..100, 3..5), 1..12),
        any::<bool>(),
        0u8..3,
    );
    prop::collection::vec(group, 1..4).prop_map(|groups| {
        let mut t = String::new();
        let mut base = 0;
        for (k, (verts, faces, normals, extra)) in groups.into_iter().enumerate() {
            match extra {
                0 => t.push_str(&format!("g part{k}\n")),
                1 => t.push_str(&format!("usemtl m{k}\n")),
                _ => {}
            }
            for (x, y, z) in &verts {
                t.push_str(&format!("v {x} {y} {z}\n"));
            }
            if normals {
                t.push_str("vn 0 0 1\n");
            }
            for f in faces {
                let c: Vec<String> = f
                    .iter()
                    .map(|i| {
                        let v = base + i % verts.len() + 1;
                        if normals {
                            format!("{v}//1")
                        } else {
                            v.to_string()
                        }
                    })
                    .collect();
                t.push_str(&format!("f {}\n", c.join(" ")));
            }
            base += verts.len();
        }
        t
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The program streams vertex tables as copied text and faces in runs
    /// (`Writer::write_vertices_text`, `write_faces`); its output is the
    /// library's records written one by one, to the byte.
    #[test]
    fn the_streaming_program_writes_what_the_records_say(obj in random_obj()) {
        use std::io::Write as _;
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_obj2mog"))
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        child.stdin.take().unwrap().write_all(obj.as_bytes()).unwrap();
        let out = child.wait_with_output().unwrap();
        let conv = convert_text(obj.as_bytes(), "-", &Options::default());
        match conv {
            Ok(conv) => {
                prop_assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
                let mut w = mog::write::Writer::new(Vec::new(), "# obj2mog -").unwrap();
                conv.for_each_record(|r| w.write(r)).unwrap();
                w.finish().unwrap();
                let want = String::from_utf8(w.into_inner()).unwrap();
                let got = String::from_utf8(out.stdout).unwrap();
                // After the provenance line, which names the command.
                let body = |s: &str| s.splitn(3, '\n').nth(2).unwrap_or("").to_string();
                prop_assert_eq!(body(&got), body(&want));
            }
            Err(_) => prop_assert_eq!(out.status.code(), Some(1)),
        }
    }
}
