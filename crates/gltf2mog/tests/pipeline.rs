//! gltf2mog through the MOG library: public sample models land where they
//! should, kept instances equal expanded meshes, and any node transform
//! (mirrors included) keeps faces turned the way their normals say.

use glam::{DMat4, DQuat, DVec3};
use gltf2mog::{convert_bytes, convert_path, Options};
use mog::Record;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn info(recs: &[Record]) -> mog::info::Info {
    let mut w = mog::write::Writer::new(Vec::new(), "# test").unwrap();
    for r in recs {
        w.write(r).unwrap();
    }
    w.finish().unwrap();
    let bytes = w.into_inner();
    mog::info::info(mog::read::Reader::new(&bytes[..], "t.mog")).unwrap()
}

fn both(path: &Path) -> (mog::info::Info, mog::info::Info) {
    let e = convert_path(path, &Options::default()).unwrap();
    let k = convert_path(
        path,
        &Options {
            keep_instances: true,
            ..Default::default()
        },
    )
    .unwrap();
    (info(&e.records), info(&k.records))
}

fn same_scene(a: &mog::info::Info, b: &mog::info::Info) {
    assert_eq!(a.surfaces, b.surfaces);
    assert!(
        (a.area - b.area).abs() <= 1e-12 * a.area.max(1.0),
        "{} vs {}",
        a.area,
        b.area
    );
    assert!((a.bbox.min - b.bbox.min).abs().max_element() < 1e-12);
    assert!((a.bbox.max - b.bbox.max).abs().max_element() < 1e-12);
}

#[test]
fn box_is_the_unit_cube_in_gltf_and_glb() {
    let (a, b) = both(&data("Box.gltf"));
    same_scene(&a, &b);
    assert_eq!(a.surfaces, 12);
    assert!((a.area - 6.0).abs() < 1e-12);
    assert_eq!(
        (a.bbox.min, a.bbox.max),
        (DVec3::splat(-0.5), DVec3::splat(0.5))
    );
    let gltf = convert_path(&data("Box.gltf"), &Options::default())
        .unwrap()
        .records;
    let glb = convert_path(&data("Box.glb"), &Options::default())
        .unwrap()
        .records;
    assert_eq!(gltf, glb);
}

/// The Box's root node turns Z-up into Y-up; with our Y-up-to-Z-up turn the
/// two cancel, so every face's winding must agree with its stored normal.
#[test]
fn faces_turn_the_way_their_normals_say() {
    for f in ["Box.gltf", "features.gltf", "SimpleMeshes.gltf"] {
        let recs = convert_path(&data(f), &Options::default()).unwrap().records;
        let mut checked = 0;
        let mut table: Option<&mog::Vertices> = None;
        for r in &recs {
            match r {
                Record::Vertices(v) => table = Some(v),
                Record::Face(face) => {
                    let v = table.unwrap();
                    let Some(ns) = &v.normals else { continue };
                    let p: Vec<DVec3> = face
                        .indices
                        .iter()
                        .map(|&i| v.positions[i as usize])
                        .collect();
                    let n = mog::geom::newell_normal(&p);
                    for &i in &face.indices {
                        assert!(
                            n.dot(ns[i as usize]) > 0.0,
                            "{f}: face {:?} winds against its normal",
                            face.indices
                        );
                    }
                    checked += 1;
                }
                _ => {}
            }
        }
        assert!(checked > 0, "{f}");
    }
}

#[test]
fn a_mesh_used_twice_is_one_definition_placed_twice() {
    let (a, b) = both(&data("SimpleMeshes.gltf"));
    same_scene(&a, &b);
    assert_eq!(b.counts["definitions"], 1);
    assert_eq!(b.counts["instances"], 2);
    assert_eq!(
        (a.bbox.min, a.bbox.max),
        (DVec3::ZERO, DVec3::new(2.0, 0.0, 1.0))
    );
    let (a, b) = both(&data("features.gltf"));
    same_scene(&a, &b);
}

#[test]
fn features_keep_strips_fans_sparse_and_materials() {
    let c = convert_path(&data("features.gltf"), &Options::default()).unwrap();
    let faces = c
        .records
        .iter()
        .filter(|r| matches!(r, Record::Face(_)))
        .count();
    // slab 2 x 2 nodes, strip 3, fan 6, sparse 1
    assert_eq!(faces, 4 + 3 + 6 + 1);
    // The sparse triangle (0 0 0, 0 2 0, 0 1 0) is collinear: counted.
    let kinds: Vec<&str> = c.warnings.iter().map(|w| w.kind).collect();
    assert_eq!(kinds, ["no-surface", "zero-area"]);
    let codes: Vec<&str> = c.resolver.seen().iter().map(|s| s.1.as_str()).collect();
    assert_eq!(codes, ["Brushed_Steel", "Glass", "material2"]);
    let views: Vec<&Record> = c
        .records
        .iter()
        .filter(|r| matches!(r, Record::Comment(t) if t.starts_with(" view ")))
        .collect();
    assert_eq!(views.len(), 1);
}

fn b64(bytes: &[u8]) -> String {
    const A: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// A one-triangle glTF with a normal, placed by a TRS node under a parent
/// with a matrix.
fn triangle_gltf(t: [f32; 3], q: [f32; 4], s: [f32; 3], parent: [f32; 16]) -> String {
    let mut buf = Vec::new();
    for v in [
        0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0,
    ] {
        buf.extend_from_slice(&v.to_le_bytes());
    }
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
"nodes":[{{"matrix":{parent:?},"children":[1]}},{{"mesh":0,"translation":{t:?},"rotation":{q:?},"scale":{s:?}}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1}}}}]}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
{{"bufferView":0,"byteOffset":36,"componentType":5126,"count":3,"type":"VEC3"}}],
"bufferViews":[{{"buffer":0,"byteLength":72}}],
"buffers":[{{"byteLength":72,"uri":"data:application/octet-stream;base64,{}"}}]}}"#,
        b64(&buf)
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn any_node_transform_places_and_orients_the_triangle(
        t in prop::array::uniform3(-50.0f32..50.0),
        axis in prop::array::uniform3(-1.0f32..1.0),
        angle in -3.0f32..3.0,
        s in prop::array::uniform3(0.2f32..4.0),
        flip in 0usize..4,
        pt in prop::array::uniform3(-10.0f32..10.0),
    ) {
        let a = glam::Vec3::from_array(axis);
        prop_assume!(a.length() > 0.1);
        let q = glam::Quat::from_axis_angle(a.normalize(), angle).to_array();
        let mut s = s;
        if flip < 3 { s[flip] = -s[flip]; }
        let parent = [1.0f32, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, pt[0], pt[1], pt[2], 1.0];
        let text = triangle_gltf(t, q, s, parent);
        let c = convert_bytes(text.as_bytes(), "t.gltf", None, &Options::default()).unwrap();
        let Some(Record::Vertices(v)) = c.records.iter().find(|r| matches!(r, Record::Vertices(_))) else { panic!() };
        let Some(Record::Face(f)) = c.records.iter().find(|r| matches!(r, Record::Face(_))) else { panic!() };
        let w = |x: f32| gltf2mog::widen(x);
        let m = gltf2mog::y_up_to_z_up()
            * DMat4::from_translation(DVec3::new(w(pt[0]), w(pt[1]), w(pt[2])))
            * DMat4::from_scale_rotation_translation(
                DVec3::new(w(s[0]), w(s[1]), w(s[2])),
                DQuat::from_xyzw(w(q[0]), w(q[1]), w(q[2]), w(q[3])).normalize(),
                DVec3::new(w(t[0]), w(t[1]), w(t[2])),
            );
        for (i, p) in [DVec3::ZERO, DVec3::X, DVec3::Y].iter().enumerate() {
            let want = m.transform_point3(*p);
            prop_assert!((v.positions[i] - want).length() <= 1e-9 * (1.0 + want.length()), "{:?} vs {want:?}", v.positions[i]);
        }
        let p: Vec<DVec3> = f.indices.iter().map(|&i| v.positions[i as usize]).collect();
        let n = mog::geom::newell_normal(&p);
        let vn = v.normals.as_ref().unwrap()[0];
        prop_assert!((vn.length() - 1.0).abs() < 1e-12);
        prop_assert!(n.normalize().dot(vn) > 1.0 - 1e-9, "face normal {n:?} vs vertex normal {vn:?}");
    }
}
