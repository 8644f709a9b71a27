//! obj2mog reads real files as the OBJ ecosystem does and never panics:
//! weights, polylines, several and blank-holding `mtllib` names, a missing
//! library, standard statements it cannot keep, line continuations, chunked
//! streaming, and a mutation fuzz test.

use mog::{Located, Record};
use obj2mog::{convert_text, import, Options};
use std::path::Path;
use std::time::Duration;

fn kinds(w: &[mog::import::Warning]) -> Vec<&str> {
    w.iter().map(|w| w.kind).collect()
}

fn faces(c: &obj2mog::Conversion) -> Vec<Vec<u32>> {
    c.records
        .iter()
        .filter_map(|l| match &l.record {
            Record::Face(f) => Some(f.indices.clone()),
            _ => None,
        })
        .collect()
}

fn positions(c: &obj2mog::Conversion) -> Vec<glam::DVec3> {
    c.records
        .iter()
        .filter_map(|l| match &l.record {
            Record::Vertices(v) => Some(v.positions.clone()),
            _ => None,
        })
        .flatten()
        .collect()
}

#[test]
fn vertex_weight_is_ignored_and_counted() {
    let c = convert_text(
        b"v 1 2 3 1\nv 4 0 0 2\nv 0 4 0 0.5\nf 1 2 3\n",
        "w.obj",
        &Options::default(),
    )
    .unwrap();
    // obj2rad's reading: x y z as written, not divided by w.
    assert_eq!(positions(&c)[1], glam::DVec3::new(4.0, 0.0, 0.0));
    assert_eq!(kinds(&c.warnings), ["vertex-weight"]);
    assert!(
        c.warnings[0].message.contains("of 2 vertices"),
        "{}",
        c.warnings[0].message
    );
}

#[test]
fn polylines_and_points_are_counted_never_faces() {
    let c = convert_text(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\nl 1 2 3 1\np 1 2 3\n",
        "l.obj",
        &Options::default(),
    )
    .unwrap();
    assert!(faces(&c).is_empty());
    assert_eq!(
        c.warnings[0].message,
        "l.obj: skipped 2 line elements and 1 point element (l and p have no surface)"
    );
}

#[test]
fn several_mtllibs_and_names_with_blanks() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.mtl"), "newmtl red\nKd 1 0 0\n").unwrap();
    std::fs::write(dir.path().join("my lib.mtl"), "newmtl blue\nKd 0 0 1\n").unwrap();
    std::fs::write(dir.path().join("esc lib.mtl"), "newmtl green\nKd 0 1 0\n").unwrap();
    let obj = b"mtllib a.mtl my lib.mtl\nmtllib esc\\ lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\nusemtl blue\nf 1 2 3\nusemtl green\nf 1 2 3\n";
    let opts = Options {
        base_dir: dir.path().to_path_buf(),
        ..Default::default()
    };
    let c = convert_text(obj, "m.obj", &opts).unwrap();
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    let colours: Vec<[f64; 3]> = c
        .records
        .iter()
        .filter_map(|l| match &l.record {
            Record::MatInfo(m) => m.colour,
            _ => None,
        })
        .collect();
    assert_eq!(colours, [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]);
}

#[test]
fn a_missing_library_is_a_warning_and_names_pass_through() {
    let c = convert_text(
        b"mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl brick wall\nf 1 2 3\n",
        "g.obj",
        &Options::default(),
    )
    .unwrap();
    assert_eq!(kinds(&c.warnings), ["missing-mtl"]);
    assert!(c
        .records
        .iter()
        .any(|l| l.record == Record::Material("brick_wall".into())));
}

#[test]
fn standard_statements_are_counted_other_text_is_an_error() {
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\ncall other.obj\ncsh echo\nbevel on\nc_interp off\nd_interp off\ntrace_obj t.obj\nshadow_obj s.obj\nvw 1\ncstype bezier\ndeg 3\nf 1 2 3\n";
    let c = convert_text(text, "s.obj", &Options::default()).unwrap();
    assert_eq!(faces(&c).len(), 1);
    assert_eq!(c.warnings.len(), 10, "{:?}", c.warnings);
    assert!(c.warnings.iter().all(|w| w.kind == "unsupported"));
    let e = convert_text(b"v 0 0 0\nhello world\n", "s.obj", &Options::default())
        .err()
        .unwrap();
    assert_eq!(e.to_string(), "s.obj:2:1: unknown OBJ statement 'hello'; expected v, vt, vn, f, g, o, usemtl, mtllib, s or a comment");
}

#[test]
fn a_byte_order_mark_and_crlf_are_read() {
    let c = convert_text(
        b"\xEF\xBB\xBFv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n",
        "b.obj",
        &Options::default(),
    )
    .unwrap();
    assert_eq!(faces(&c), [vec![0, 1, 2]]);
}

#[test]
fn line_continuations_are_joined() {
    let c = convert_text(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 \\\n 4 \\\n3\nf 1 2 3\n",
        "c.obj",
        &Options::default(),
    )
    .unwrap();
    assert_eq!(faces(&c), [vec![0, 1, 2, 3], vec![0, 1, 3]]);
    // The face after the continued one is located at its own line.
    let locs: Vec<String> = c
        .records
        .iter()
        .filter(|l| matches!(l.record, Record::Face(_)))
        .map(|l| l.loc.to_string())
        .collect();
    assert_eq!(locs, ["c.obj:5:1", "c.obj:8:1"]);
}

#[test]
fn a_large_group_streams_in_chunks_with_the_same_faces() {
    let n = obj2mog::stream::CHUNK_FACES + 10;
    let mut text = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n");
    for i in 0..n {
        text.push_str(if i % 2 == 0 { "f 1 2 3\n" } else { "f 2 4 3\n" });
    }
    let mut recs: Vec<Located> = Vec::new();
    import(text.as_bytes(), "big.obj", &Options::default(), &mut recs).unwrap();
    let tables = recs
        .iter()
        .filter(|l| matches!(l.record, Record::Vertices(_)))
        .count();
    let nf = recs
        .iter()
        .filter(|l| matches!(l.record, Record::Face(_)))
        .count();
    assert_eq!((tables, nf), (2, n));
    // One object and one material record: the chunks continue the group.
    assert_eq!(
        recs.iter()
            .filter(|l| matches!(l.record, Record::Object(_)))
            .count(),
        1
    );
}

/// Vertex lines are read in blocks of megabytes, two halves at once: the
/// values and the line numbers after them are those of reading line by
/// line, whatever the spellings, and a block stops at the first other
/// statement.
#[test]
fn vertex_blocks_read_every_value_and_keep_the_line_count() {
    let spell = |i: usize| -> String {
        let x = i as f64 * 0.001 - 7.0;
        match i % 7 {
            0 => format!("{x:.6}"),
            1 => format!("{:e}", (i % 1000) as f64 * 0.25),
            2 => format!("{:.6}", -0.0000001 * i as f64), // "-0.000000" mostly
            3 => format!("{:?}", i as f64 * 0.5),
            // A spelling only the general reader takes, once: the block
            // stops there, and the rest is read line by line.
            4 if i == 250_001 => format!("+{}", i),
            4 => format!("{x:.2}"),
            5 => format!("{x:.3}\t"),
            _ => format!("{x:.9}"),
        }
    };
    // 300,000 vertices, over 9 MB: blocks of 4 MiB and their halves.
    let n = 300_000;
    let mut text = String::new();
    let mut want = Vec::with_capacity(n);
    for i in 0..n {
        let (a, b, c) = (spell(i), spell(i + 1), spell(i + 2));
        let p = [a.trim(), b.trim(), c.trim()].map(|t| t.parse::<f64>().unwrap());
        want.push(glam::DVec3::from_array(p));
        text.push_str(&format!("v {a} {b}  {c}\n"));
        if i == n / 2 {
            // Another statement in the run: a block stops and resumes.
            text.push_str("vn 0 0 1\n");
        }
    }
    text.push_str(&format!("f 1 2 {n}\nf 1 2 0\n"));
    let mut recs: Vec<Located> = Vec::new();
    let e = import(
        text.as_bytes(),
        "blocks.obj",
        &Options::default(),
        &mut recs,
    )
    .unwrap_err();
    // n vertex lines, the normal, the good face: the bad face is line n + 3.
    assert!(
        e.to_string().starts_with(&format!("blocks.obj:{}:", n + 3)),
        "{e}"
    );
    let text = text.replace("f 1 2 0\n", "");
    let mut recs: Vec<Located> = Vec::new();
    import(
        text.as_bytes(),
        "blocks.obj",
        &Options::default(),
        &mut recs,
    )
    .unwrap();
    let table = recs
        .iter()
        .find_map(|l| match &l.record {
            Record::Vertices(v) => Some(v.positions.clone()),
            _ => None,
        })
        .unwrap();
    assert_eq!(table, [want[0], want[1], want[n - 1]]);
    // Every value, through a face each.
    let mut text2 = text.clone();
    for i in (0..n - 2).step_by(997) {
        text2.push_str(&format!("f {} {} {}\n", i + 1, i + 2, i + 3));
    }
    let mut recs: Vec<Located> = Vec::new();
    import(
        text2.as_bytes(),
        "blocks.obj",
        &Options::default(),
        &mut recs,
    )
    .unwrap();
    let mut ctx = mog::context::Context::new();
    let mut got = Vec::new();
    for l in &recs {
        ctx.update(&l.record);
        if let Record::Face(f) = &l.record {
            got.push(ctx.face_positions(f).unwrap());
        }
    }
    let mut expect = vec![vec![want[0], want[1], want[n - 1]]];
    for i in (0..n - 2).step_by(997) {
        expect.push(want[i..i + 3].to_vec());
    }
    assert_eq!(got, expect);
}

#[test]
fn every_regression_file_gives_records_or_a_located_error() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/regress");
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if let Err(e) = obj2mog::convert_path(&p, &Options::default()) {
            assert!(e.to_string().starts_with(&p.display().to_string()), "{e}");
        }
    }
}

#[test]
fn fuzz_obj() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let seeds: Vec<Vec<u8>> = [
        "data/cornell_box.obj",
        "data/nonplanar.obj",
        "data/planar_house.obj",
        "golden/ngons-normals-uvs/shapes.obj",
    ]
    .iter()
    .map(|f| std::fs::read(root.join(f)).unwrap())
    .collect();
    // mtllib names are looked up in an empty directory: no file system
    // state leaks into the run.
    let dir = tempfile::tempdir().unwrap();
    let opts = Options {
        base_dir: dir.path().to_path_buf(),
        ..Default::default()
    };
    testkit::mutate::fuzz(
        "obj",
        &seeds,
        testkit::mutate::Format::Text,
        2000,
        Duration::from_secs(2),
        |b| import(b, "fuzz.obj", &opts, &mut |_: Located| Ok(())).map(|_| ()),
    );
}

#[test]
fn map_fallback_catches_faces_without_usemtl() {
    let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl oak\nf 1 3 2\nusemtl tile\nf 2 3 1\n";
    let materials = |c: &obj2mog::Conversion| -> Vec<String> {
        c.records
            .iter()
            .filter_map(|l| match &l.record {
                Record::Material(m) => Some(m.clone()),
                _ => None,
            })
            .collect()
    };
    let map = obj2mog::MaterialMap::parse("oak wood_oak\n* plaster\n", "m.map").unwrap();
    let opts = Options {
        map,
        ..Options::default()
    };
    let c = convert_text(obj, "d.obj", &opts).unwrap();
    // The face before any usemtl and the unlisted `tile` both get `*`'s code.
    assert_eq!(materials(&c), ["plaster", "wood_oak", "plaster"]);
    // Without a `*` line they keep `default` and their own name.
    let map = obj2mog::MaterialMap::parse("oak wood_oak\n", "m.map").unwrap();
    let opts = Options {
        map,
        ..Options::default()
    };
    let c = convert_text(obj, "d.obj", &opts).unwrap();
    assert_eq!(materials(&c), ["default", "wood_oak", "tile"]);
}
