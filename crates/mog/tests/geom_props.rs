//! Property tests of the face geometry: for random concave faces with random
//! holes, placed anywhere in 3D (also near 1e7 m), triangulation keeps the
//! area (1e-9 relative) and the orientation, uses only input vertices and
//! stays inside the face; keyholes keep the area and never cross; punch puts
//! every hole inside its face.

use glam::{DMat4, DQuat, DVec3};
use mog::geom::predicates::{segment_contact, Contact, P2};
use mog::geom::{self, Containment, Frame};
use mog::Polygon;
use proptest::prelude::*;

/// A star-shaped loop about `c` (so simple, often concave): radii in
/// `[rmin, rmax]` at increasing angles.
fn star(c: (f64, f64), rmin: f64, rmax: f64, n: usize) -> impl Strategy<Value = Vec<(f64, f64)>> {
    (
        prop::collection::vec(0.0f64..1.0, n),
        prop::collection::vec(rmin..rmax, n),
        0.0f64..1.0,
    )
        .prop_map(move |(gaps, radii, phase)| {
            // Angles from cumulative positive gaps: strictly increasing.
            // Gaps within a factor 2 of each other keep every edge of a loop
            // of >= 6 vertices at least 0.62 * rmin from its centre.
            let total: f64 = gaps.iter().map(|g| 1.0 + g).sum();
            let mut a = phase;
            gaps.iter()
                .zip(&radii)
                .map(|(g, r)| {
                    a += (1.0 + g) / total * std::f64::consts::TAU;
                    (c.0 + r * a.cos(), c.1 + r * a.sin())
                })
                .collect()
        })
}

/// A face in the unit disc: outer radius 0.5..1 (so its edges stay outside
/// radius 0.31); up to 9 holes of radius <= 0.045 on a 3x3 grid of centres
/// 0.1 apart (so they never overlap and stay inside radius 0.19), each of
/// random winding.
type Face2d = (Vec<(f64, f64)>, Vec<Vec<(f64, f64)>>);

fn face2d() -> impl Strategy<Value = Face2d> {
    let outer = (6usize..24).prop_flat_map(|n| star((0.0, 0.0), 0.5, 1.0, n));
    let holes = prop::collection::vec((any::<bool>(), any::<bool>(), 3usize..8), 9).prop_flat_map(
        |slots| {
            let mut s = Vec::new();
            for (k, (used, reverse, n)) in slots.into_iter().enumerate() {
                if used {
                    let c = (((k % 3) as f64 - 1.0) * 0.1, ((k / 3) as f64 - 1.0) * 0.1);
                    s.push(star(c, 0.02, 0.045, n).prop_map(move |mut h| {
                        if reverse {
                            h.reverse();
                        }
                        h
                    }));
                }
            }
            s
        },
    );
    (outer, holes)
}

/// A placement: rotation, uniform scale, translation (sometimes far away).
fn placement() -> impl Strategy<Value = DMat4> {
    (
        -1.0f64..1.0,
        -1.0f64..1.0,
        -1.0f64..1.0,
        0.0f64..std::f64::consts::TAU,
        prop_oneof![Just(1.0), 0.001f64..1000.0],
        prop_oneof![
            Just(DVec3::ZERO),
            Just(DVec3::new(1e7, 1e7, 30.0)),
            Just(DVec3::new(-3e6, 5e6, 1e3))
        ],
    )
        .prop_map(|(ax, ay, az, angle, s, t)| {
            let axis = DVec3::new(ax, ay, az);
            let q = if axis.length() > 1e-3 {
                DQuat::from_axis_angle(axis.normalize(), angle)
            } else {
                DQuat::IDENTITY
            };
            DMat4::from_scale_rotation_translation(DVec3::splat(s), q, t)
        })
}

fn place(m: &DMat4, l: &[(f64, f64)]) -> Vec<DVec3> {
    l.iter()
        .map(|&(x, y)| m.transform_point3(DVec3::new(x, y, 0.0)))
        .collect()
}

fn face() -> impl Strategy<Value = Polygon> {
    (face2d(), placement()).prop_map(|((o, hs), m)| Polygon {
        outer: place(&m, &o),
        holes: hs.iter().map(|h| place(&m, h)).collect(),
    })
}

fn vector_area(t: &[DVec3; 3], unit: DVec3) -> f64 {
    (t[1] - t[0]).cross(t[2] - t[0]).dot(unit) * 0.5
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, .. ProptestConfig::default() })]

    #[test]
    fn triangulation_keeps_area_orientation_and_vertices(p in face()) {
        let tris = geom::triangulate(&p).unwrap();
        let unit = geom::newell_normal(&p.outer).normalize();
        let area = geom::polygon_area(&p);
        let sum: f64 = tris.iter().map(|t| vector_area(t, unit)).sum();
        prop_assert!((sum - area).abs() <= 1e-9 * area, "area {sum} vs {area}");
        let n_in = p.outer.len() + p.holes.iter().map(|h| h.len()).sum::<usize>();
        prop_assert_eq!(tris.len(), n_in + 2 * p.holes.len() - 2);
        let all: Vec<DVec3> = p.outer.iter().chain(p.holes.iter().flatten()).copied().collect();
        for t in &tris {
            prop_assert!(vector_area(t, unit) > 0.0, "flat or flipped triangle {:?}", t);
            for v in t {
                prop_assert!(all.contains(v), "vertex {} is not an input vertex", v);
            }
            let centroid = (t[0] + t[1] + t[2]) / 3.0;
            prop_assert!(geom::point_in_polygon(&p, centroid) != Containment::Outside,
                "triangle {:?} outside its face", t);
        }
    }

    #[test]
    fn keyhole_keeps_area_and_never_crosses(p in face()) {
        let ring = geom::keyhole(&p).unwrap();
        let n_in = p.outer.len() + p.holes.iter().map(|h| h.len() + 2).sum::<usize>();
        prop_assert_eq!(ring.len(), n_in);
        let unit = geom::newell_normal(&p.outer).normalize();
        let area = geom::polygon_area(&p);
        let ka = geom::newell_normal(&ring).dot(unit) * 0.5;
        prop_assert!((ka - area).abs() <= 1e-9 * area, "area {ka} vs {area}");
        let f = Frame::new(unit, p.outer[0]);
        let q: Vec<P2> = ring.iter().map(|&v| f.project(v)).collect();
        let n = q.len();
        for i in 0..n {
            for j in i + 1..n {
                if j == i + 1 || (i == 0 && j == n - 1) {
                    continue;
                }
                let c = segment_contact(q[i], q[(i + 1) % n], q[j], q[(j + 1) % n]);
                prop_assert!(matches!(c, Contact::Apart | Contact::SharedEnd | Contact::Same),
                    "edges {} and {} meet: {:?}", i, j, c);
            }
        }
        // A keyhole is a valid face again and triangulates to the same area.
        let again = geom::triangulate(&Polygon { outer: ring, holes: vec![] }).unwrap();
        let sum: f64 = again.iter().map(|t| vector_area(t, unit)).sum();
        prop_assert!((sum - area).abs() <= 1e-9 * area);
    }

    #[test]
    fn punch_puts_holes_inside_and_winds_them(p in face()) {
        let out = geom::punch(&p).unwrap();
        prop_assert_eq!(out.len(), 1);
        let q = &out[0];
        prop_assert_eq!(&q.outer, &p.outer);
        prop_assert_eq!(q.holes.len(), p.holes.len());
        let n = geom::newell_normal(&p.outer);
        let bare = Polygon { outer: q.outer.clone(), holes: vec![] };
        for h in &q.holes {
            prop_assert!(!geom::is_anticlockwise(h, n));
            for v in h {
                prop_assert_eq!(geom::point_in_polygon(&bare, *v), Containment::Inside);
            }
        }
        // Moving a hole out of the face is an error naming it.
        if !p.holes.is_empty() {
            let mut bad = p.clone();
            let shift = 10.0 * geom::loop_area(&p.outer).sqrt();
            let dir = geom::best_fit_plane(&p.outer).unwrap().normal.any_orthonormal_vector();
            for v in &mut bad.holes[0] {
                *v += dir * shift;
            }
            prop_assert_eq!(geom::punch(&bad).unwrap_err().to_string(), "hole 1 lies outside its face");
        }
    }

    #[test]
    fn near_collinear_slivers_never_give_nan(
        n in 3usize..40,
        eps in prop_oneof![Just(0.0), 1e-300f64..1e-280, 1e-15f64..1e-9],
        far in prop_oneof![Just(0.0), Just(1e7)],
    ) {
        // Points on a parabola so flat that most corners are within rounding
        // of straight.
        let outer: Vec<DVec3> = (0..n)
            .map(|i| {
                let x = i as f64 / (n - 1) as f64;
                DVec3::new(far + x, far + eps * x * (1.0 - x), 0.0)
            })
            .collect();
        let p = Polygon { outer, holes: vec![] };
        match geom::triangulate(&p) {
            Ok(tris) => {
                for t in &tris {
                    for v in t {
                        prop_assert!(v.is_finite());
                    }
                    prop_assert!((t[1] - t[0]).cross(t[2] - t[0]).z != 0.0 || eps < 1e-200);
                }
            }
            Err(e) => prop_assert_eq!(e.to_string(), "the outer loop has zero area"),
        }
    }
}

#[test]
fn collinear_midpoints_are_kept_or_dropped_without_flat_triangles() {
    // A square with three exact midpoints on one side and one on another.
    let pts = [
        (0.0, 0.0),
        (0.25, 0.0),
        (0.5, 0.0),
        (0.75, 0.0),
        (1.0, 0.0),
        (1.0, 0.5),
        (1.0, 1.0),
        (0.0, 1.0),
    ];
    let p = Polygon {
        outer: place(&DMat4::IDENTITY, &pts),
        holes: vec![],
    };
    let tris = geom::triangulate(&p).unwrap();
    let sum: f64 = tris.iter().map(|t| vector_area(t, DVec3::Z)).sum();
    assert_eq!(sum, 1.0);
    assert!(tris.iter().all(|t| vector_area(t, DVec3::Z) > 0.0));
    assert_eq!(tris.len(), 6);
}

/// A loop on the integer grid 0..=8: grid points sorted by angle about a
/// centre off the grid (one per angle), so collinear runs, axis-parallel
/// edges and exact degeneracies are everywhere.
fn grid_star() -> impl Strategy<Value = Vec<(f64, f64)>> {
    prop::collection::vec((0i32..=8, 0i32..=8), 3..30).prop_map(|pts| {
        let c = (4.1, 3.9);
        let mut v: Vec<(f64, f64, f64)> = pts
            .into_iter()
            .map(|(x, y)| {
                let (x, y) = (x as f64, y as f64);
                ((y - c.1).atan2(x - c.0), x, y)
            })
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v.dedup_by(|a, b| a.0 == b.0);
        v.into_iter().map(|(_, x, y)| (x, y)).collect()
    })
}

/// Small grid triangles and rectangles as holes; they may touch the outer
/// loop or each other at vertices (which is valid), or be invalid (which the
/// test skips).
fn grid_holes() -> impl Strategy<Value = Vec<Vec<(f64, f64)>>> {
    prop::collection::vec((1i32..8, 1i32..8, 1i32..3, 1i32..3, any::<bool>()), 0..5).prop_map(
        |hs| {
            hs.into_iter()
                .map(|(x, y, w, h, tri)| {
                    let (x, y, w, h) = (x as f64, y as f64, w as f64, h as f64);
                    if tri {
                        vec![(x, y), (x + w, y), (x, y + h)]
                    } else {
                        vec![(x, y), (x + w, y), (x + w, y + h), (x, y + h)]
                    }
                })
                .collect()
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, max_global_rejects: 50_000, .. ProptestConfig::default() })]

    #[test]
    fn degenerate_grid_faces_triangulate_exactly(o in grid_star(), hs in grid_holes(), m in placement()) {
        let flat = Polygon { outer: place(&DMat4::IDENTITY, &o), holes: hs.iter().map(|h| place(&DMat4::IDENTITY, h)).collect() };
        // Only faces that are valid (checked in the exact grid plane).
        prop_assume!(geom::punch(&flat).map(|v| v.len() == 1).unwrap_or(false));
        for p in [flat.clone(), Polygon { outer: place(&m, &o), holes: hs.iter().map(|h| place(&m, h)).collect() }] {
            let exact = p == flat;
            let tris = match geom::triangulate(&p) {
                Ok(t) => t,
                // Placing may round a touching hole across its face: reported,
                // never triangulated wrongly.
                Err(e) if !exact => { prop_assert!(!e.to_string().contains("triangulation failed"), "{}", e); continue }
                Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
            };
            let n = geom::newell_normal(&p.outer);
            let unit = n / n.length(); // exact for grid faces, unlike normalize()
            let area = geom::polygon_area(&p);
            let sum: f64 = tris.iter().map(|t| vector_area(t, unit)).sum();
            prop_assert!((sum - area).abs() <= 1e-9 * area, "area {} vs {}", sum, area);
            for t in &tris {
                prop_assert!(vector_area(t, unit) > 0.0, "flat or flipped triangle {:?}", t);
            }
            if exact {
                for t in &tris {
                    let centroid = (t[0] + t[1] + t[2]) / 3.0;
                    prop_assert_eq!(geom::point_in_polygon(&p, centroid), Containment::Inside, "{:?}", t);
                }
                let ring = geom::keyhole(&p).unwrap();
                let ka = geom::newell_normal(&ring).dot(unit) * 0.5;
                prop_assert_eq!(ka, area);
            }
        }
    }
}

/// Runs a stream filter over MOG text, returning its output text.
fn filter(text: &str, keyhole: Option<bool>) -> String {
    let mut w = mog::write::Writer::new(Vec::new(), "# props").unwrap();
    let r = mog::read::Reader::new(text.as_bytes(), "p.mog");
    let mut sink = |_: &mog::error::Warning| Err(());
    match keyhole {
        None => mog::filter::triangulate(r, &mut w, &mut sink).unwrap(),
        Some(k) => mog::filter::punch(r, &mut w, k, &mut sink).unwrap(),
    };
    String::from_utf8(w.into_inner()).unwrap()
}

fn polygons(text: &str) -> Vec<Polygon> {
    mog::read::Reader::new(text.as_bytes(), "out.mog")
        .filter_map(|r| match r.expect("output parses as MOG").record {
            mog::Record::Polygon(p) => Some(p),
            _ => None,
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 100, .. ProptestConfig::default() })]

    /// The filters as the pipeline runs them: MOG text in, MOG text out.
    #[test]
    fn filters_keep_area_orientation_and_parse(p in face()) {
        let mut w = mog::write::Writer::new(Vec::new(), "# gen").unwrap();
        w.write(&mog::Record::Polygon(p.clone())).unwrap();
        let text = String::from_utf8(w.into_inner()).unwrap();
        let n = geom::newell_normal(&p.outer);
        let unit = n / n.length();
        let area = geom::polygon_area(&p);
        let tris = polygons(&filter(&text, None));
        let sum: f64 = tris.iter().map(|t| vector_area(&[t.outer[0], t.outer[1], t.outer[2]], unit)).sum();
        prop_assert!((sum - area).abs() <= 1e-9 * area);
        prop_assert!(tris.iter().all(|t| t.outer.len() == 3 && t.holes.is_empty()
            && vector_area(&[t.outer[0], t.outer[1], t.outer[2]], unit) > 0.0));
        let keyholed = filter(&text, Some(true));
        let k = polygons(&keyholed);
        prop_assert_eq!(k.len(), 1);
        prop_assert!(k[0].holes.is_empty());
        let ka = geom::newell_normal(&k[0].outer).dot(unit) * 0.5;
        prop_assert!((ka - area).abs() <= 1e-9 * area);
        // And the keyhole triangulates to the same area again.
        let again = polygons(&filter(&keyholed, None));
        let sum2: f64 = again.iter().map(|t| vector_area(&[t.outer[0], t.outer[1], t.outer[2]], unit)).sum();
        prop_assert!((sum2 - area).abs() <= 1e-9 * area);
    }
}
