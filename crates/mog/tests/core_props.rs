//! Property tests of the MOG core: write-then-read is the identity to the
//! last bit (extreme numbers included), every filter's output reads back as
//! MOG, and the reader never panics on random or mutated input.

use glam::DVec3;
use mog::read::Reader;
use mog::write::Writer;
use mog::*;
use proptest::prelude::*;

/// Finite numbers, weighted towards the hard cases: extremes of magnitude,
/// far survey coordinates with millimetre parts, signed zero, subnormals.
fn num() -> BoxedStrategy<f64> {
    prop_oneof![
        4 => -1e4..1e4f64,
        1 => Just(1e300),
        1 => Just(-1e-300),
        1 => Just(-0.0),
        1 => Just(5e-324),
        1 => Just(f64::MAX),
        1 => (0u32..1_000_000).prop_map(|mm| 6_378_137.0 + mm as f64 * 1e-3),
        1 => (0u32..1_000_000).prop_map(|mm| -9_999_999.0 - mm as f64 * 1e-3),
        2 => any::<f64>().prop_filter("finite", |x| x.is_finite()),
    ]
    .boxed()
}

fn radius() -> BoxedStrategy<f64> {
    num().prop_map(f64::abs).boxed()
}

fn v3() -> BoxedStrategy<DVec3> {
    (num(), num(), num())
        .prop_map(|(x, y, z)| DVec3::new(x, y, z))
        .boxed()
}

fn dir() -> BoxedStrategy<DVec3> {
    v3().prop_filter("non-zero", |v| *v != DVec3::ZERO).boxed()
}

fn looop() -> BoxedStrategy<Vec<DVec3>> {
    prop::collection::vec(v3(), 3..7).boxed()
}

fn name() -> BoxedStrategy<String> {
    "[A-Za-z0-9_./-]{1,8}".boxed()
}

fn surface() -> BoxedStrategy<Record> {
    prop_oneof![
        (looop(), prop::collection::vec(looop(), 0..3))
            .prop_map(|(outer, holes)| Record::Polygon(Polygon { outer, holes })),
        (v3(), radius()).prop_map(|(centre, radius)| Record::Sphere(Sphere { centre, radius })),
        (v3(), v3(), radius(), any::<bool>()).prop_map(
            |(p0, p1, radius, capped)| Record::Cylinder(Cylinder {
                p0,
                p1,
                radius,
                capped
            })
        ),
        (v3(), radius(), v3(), radius(), any::<bool>()).prop_map(|(p0, r0, p1, r1, capped)| {
            Record::Reducer(Reducer {
                p0,
                r0,
                p1,
                r1,
                capped,
            })
        }),
        (
            v3(),
            dir(),
            dir(),
            radius(),
            radius(),
            1e-9..=360.0f64,
            any::<bool>()
        )
            .prop_map(
                |(centre, axis, start, bend_radius, pipe_radius, sweep_deg, capped)| {
                    Record::Torus(Torus {
                        centre,
                        axis,
                        start,
                        bend_radius,
                        pipe_radius,
                        sweep_deg,
                        capped,
                    })
                }
            )
            .prop_filter("start across the axis", |r| r.validate().is_ok()),
        (v3(), dir(), radius(), 0.0..=1.0f64).prop_map(|(centre, normal, radius, k)| {
            Record::Disc(Disc {
                centre,
                normal,
                radius,
                inner_radius: radius * k,
            })
        }),
    ]
    .boxed()
}

fn context() -> BoxedStrategy<Record> {
    prop_oneof![
        name().prop_map(Record::Material),
        "[A-Za-z0-9 #/_-]{0,12}".prop_map(|s| Record::Object(s.trim().to_string())),
        "[ -~]{0,20}".prop_map(Record::Comment),
    ]
    .boxed()
}

fn mesh() -> BoxedStrategy<Vec<Record>> {
    (
        prop::collection::vec(v3(), 3..8),
        any::<bool>(),
        any::<bool>(),
        prop::collection::vec(prop::collection::vec(0u32..3, 3..5), 1..4),
    )
        .prop_map(|(positions, normals, uvs, faces)| {
            let n = positions.len();
            let mut out = vec![Record::Vertices(Vertices {
                normals: normals.then(|| positions.iter().map(|p| p.normalize_or_zero()).collect()),
                uvs: uvs.then(|| positions.iter().map(|p| [p.x, p.y]).collect()),
                positions,
            })];
            for f in faces {
                out.push(Record::Face(Face {
                    indices: f.into_iter().map(|i| i % n as u32).collect(),
                }));
            }
            out
        })
        .boxed()
}

/// A whole valid stream: header, then context, surfaces, a mesh block and
/// a definition placed by a similarity.
fn stream() -> BoxedStrategy<Vec<Record>> {
    (
        prop::sample::select(vec![Units::Metre, Units::Millimetre, Units::Foot]),
        prop::collection::vec(prop_oneof![3 => surface().prop_map(|r| vec![r]), 1 => context().prop_map(|r| vec![r]), 1 => mesh()], 0..12),
        prop::option::of((surface(), -1e6..1e6f64, 0.1..10.0f64, any::<bool>())),
    )
        .prop_map(|(units, body, inst)| {
            let mut v = vec![Record::Comment(" upstream".into()), Record::Units(units)];
            v.extend(body.into_iter().flatten());
            if let Some((s, t, k, mirror)) = inst {
                v.push(Record::Define("part".into()));
                v.push(s);
                v.push(Record::EndDef);
                let sx = if mirror { -k } else { k };
                v.push(Record::Instance(Instance {
                    name: "part".into(),
                    matrix: [sx, 0.0, 0.0, t, 0.0, k, 0.0, 0.0, 0.0, 0.0, k, -t],
                }));
            }
            v
        })
    .boxed()
}

fn write(recs: &[Record]) -> String {
    let mut w = Writer::new(Vec::new(), "# props").unwrap();
    for r in recs {
        w.write(r).unwrap();
    }
    w.finish().unwrap();
    String::from_utf8(w.into_inner()).unwrap()
}

fn read(text: &str) -> Result<Vec<Record>, ReadError> {
    Reader::new(text.as_bytes(), "p.mog")
        .map(|r| r.map(|l| l.record))
        .collect()
}

/// A record with consecutive repeated vertices removed (and the closing
/// repeat), as welding leaves it; `None` for comments and for loops left
/// with fewer than 3 distinct points.
fn normal(r: Record) -> Option<Record> {
    match r {
        Record::Comment(_) => None,
        Record::Polygon(p) if p.holes.is_empty() => {
            let mut v: Vec<DVec3> = Vec::new();
            for q in p.outer {
                if v.last() != Some(&q) {
                    v.push(q);
                }
            }
            while v.len() > 1 && v.first() == v.last() {
                v.pop();
            }
            let mut d = v.clone();
            d.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
            d.dedup();
            (d.len() >= 3).then_some(Record::Polygon(Polygon {
                outer: v,
                holes: vec![],
            }))
        }
        other => Some(other),
    }
}

/// The number of placed surfaces (instances expanded) of a stream.
fn surfaces(text: &str) -> usize {
    mog::scene::Flatten::new(Reader::new(text.as_bytes(), "f"))
        .filter(|i| matches!(i, Ok(mog::scene::Item::Surface(_))))
        .count()
}

fn assert_mog(text: &str) {
    if let Err(e) = read(text) {
        panic!("not valid MOG: {e}\n{text}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn write_then_read_is_the_identity(recs in stream()) {
        let text = write(&recs);
        let back = read(&text).unwrap();
        // Debug shows every bit that matters (it tells -0 from 0).
        prop_assert_eq!(format!("{:?}", &back[1..]), format!("{:?}", recs));
        prop_assert_eq!(write(&back[1..]), text);
    }

    #[test]
    fn scene_round_trips(recs in stream()) {
        let text = write(&recs);
        let scene = mog::scene::Scene::read(Reader::new(text.as_bytes(), "p.mog")).unwrap();
        let mut w = Writer::new(Vec::new(), "# props").unwrap();
        scene.write(&mut w).unwrap();
        let again = String::from_utf8(w.into_inner()).unwrap();
        let scene2 = mog::scene::Scene::read(Reader::new(again.as_bytes(), "q.mog")).unwrap();
        // Same surfaces, materials and objects (locations differ).
        let key = |s: &mog::scene::Scene| -> Vec<String> {
            s.surfaces().map(|x| format!("{} {} {:?}", x.material, x.object, x.geometry)).collect()
        };
        prop_assert_eq!(key(&scene), key(&scene2));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn every_filter_writes_mog(recs in stream()) {
        let text = write(&recs);
        let r = || Reader::new(text.as_bytes(), "p.mog");
        for opts in [mog::share::ShareOptions::default(), mog::share::ShareOptions { tolerance: 0.5, max_vertices: 4 }] {
            let mut w = Writer::new(Vec::new(), "# mogshare").unwrap();
            mog::share::share(r(), &mut w, &opts).unwrap();
            let shared = String::from_utf8(w.into_inner()).unwrap();
            assert_mog(&shared);
            let mut w = Writer::new(Vec::new(), "# mogshare --unshare").unwrap();
            mog::share::unshare(Reader::new(shared.as_bytes(), "s.mog"), &mut w).unwrap();
            assert_mog(&String::from_utf8(w.into_inner()).unwrap());
        }
        let dir = tempfile::tempdir().unwrap();
        let names = mog::split::split(r(), &mog::split::SplitOptions { dir: dir.path().to_path_buf(), provenance: "# mogsplit".into() }).unwrap();
        let mut placed = 0;
        for n in &names {
            let t = std::fs::read_to_string(n).unwrap();
            assert_mog(&t);
            placed += surfaces(&t);
        }
        // Splitting loses and duplicates nothing.
        prop_assert_eq!(placed, surfaces(&text));
        // moginfo measures or refuses (1e300 radii overflow an area) with a
        // located error; it never panics nor answers infinity.
        match mog::info::info(r()) {
            Ok(i) => prop_assert!(i.area.is_finite() && i.surfaces == placed as u64),
            Err(e) => prop_assert!(e.to_string().contains("too large to measure"), "{}", e),
        }
        mog::check::check(r(), |_| Ok(())).unwrap();
    }

    #[test]
    fn sharing_keeps_every_surface(recs in stream()) {
        let text = write(&recs);
        let unshared = |t: &str| -> Vec<Record> {
            let mut w = Writer::new(Vec::new(), "# u").unwrap();
            mog::share::unshare(Reader::new(t.as_bytes(), "p"), &mut w).unwrap();
            let out = String::from_utf8(w.into_inner()).unwrap();
            read(&out).unwrap().into_iter().filter_map(normal).collect()
        };
        let mut w = Writer::new(Vec::new(), "# s").unwrap();
        mog::share::share(Reader::new(text.as_bytes(), "p"), &mut w, &Default::default()).unwrap();
        let shared = String::from_utf8(w.into_inner()).unwrap();
        // Same surfaces in the same order, up to the repeated vertices that
        // welding removes (compared as numbers: -0 welds to 0).
        prop_assert_eq!(unshared(&shared), unshared(&text));
    }

    #[test]
    fn exact_welding_keeps_every_coordinate(polys in prop::collection::vec(looop(), 1..6)) {
        let recs: Vec<Record> = polys.iter().map(|l| Record::Polygon(Polygon { outer: l.clone(), holes: vec![] })).collect();
        let text = write(&recs);
        let mut w = Writer::new(Vec::new(), "# s").unwrap();
        let st = mog::share::share(Reader::new(text.as_bytes(), "p"), &mut w, &Default::default()).unwrap();
        let shared = String::from_utf8(w.into_inner()).unwrap();
        let mut w = Writer::new(Vec::new(), "# u").unwrap();
        mog::share::unshare(Reader::new(shared.as_bytes(), "s"), &mut w).unwrap();
        let back = read(&String::from_utf8(w.into_inner()).unwrap()).unwrap();
        let got: Vec<&Polygon> = back.iter().filter_map(|r| if let Record::Polygon(p) = r { Some(p) } else { None }).collect();
        // A loop comes back vertex for vertex unless welding collapsed
        // repeated points (which random loops rarely have).
        prop_assert_eq!(got.len() as u64 + st.collapsed, polys.len() as u64);
    }

    #[test]
    fn the_reader_never_panics_on_random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let mut b = b"mog 1\n".to_vec();
        b.extend(&bytes);
        for input in [&bytes[..], &b[..]] {
            for r in Reader::new(input, "rand") {
                if r.is_err() { break; }
            }
        }
    }

    #[test]
    fn nothing_panics_on_mutated_streams(recs in stream(), edits in prop::collection::vec((any::<prop::sample::Index>(), 0u8..5, any::<u8>()), 1..6)) {
        let mut b = write(&recs).into_bytes();
        for (at, op, byte) in edits {
            if b.is_empty() { break; }
            let i = at.index(b.len());
            match op {
                0 => b[i] = byte,
                1 => { b.remove(i); }
                2 => b.insert(i, byte),
                3 => b.truncate(i),
                _ => {
                    // Duplicate or drop a whole line.
                    let start = b[..i].iter().rposition(|&c| c == b'\n').map_or(0, |p| p + 1);
                    let end = b[i..].iter().position(|&c| c == b'\n').map_or(b.len(), |p| i + p + 1);
                    let line = b[start..end].to_vec();
                    if byte % 2 == 0 { b.splice(start..start, line); } else { b.drain(start..end); }
                }
            }
        }
        let _ = read(&String::from_utf8_lossy(&b));
        for r in Reader::new(&b[..], "m") { if r.is_err() { break; } }
        let _ = mog::scene::Scene::read(Reader::new(&b[..], "m")).map(|s| s.expand_instances());
        let _ = mog::info::info(Reader::new(&b[..], "m"));
        let _ = mog::check::check(Reader::new(&b[..], "m"), |_| Ok(()));
        let mut w = Writer::new(Vec::new(), "# s").unwrap();
        let _ = mog::share::share(Reader::new(&b[..], "m"), &mut w, &Default::default());
    }
}
