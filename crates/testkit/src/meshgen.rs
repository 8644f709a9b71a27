//! Random MOG mesh text for property tests of the paths that copy vertex
//! text and read faces in runs (`mog::text`, `Reader::next_faces`): every
//! spelling of a coordinate a reader takes (trailing zeros, exponents,
//! signs, leading zeros, a negative zero), uneven blanks, faces of three to
//! five corners, degenerate ones, and other records between the tables.

use proptest::prelude::*;

/// One coordinate's text, in one of the spellings files hold.
pub fn coordinate() -> impl Strategy<Value = String> {
    prop_oneof![
        // `%.Nf`, as exporters write: trailing zeros.
        4 => (-2_000_000i64..2_000_000, 0usize..8)
            .prop_map(|(k, p)| format!("{:.*}", p, k as f64 / 10f64.powi(3))),
        // Shortest round-trip text of any size.
        2 => (-1e7f64..1e7).prop_map(|x| format!("{x:?}")),
        1 => (-999i32..999, -9i32..9).prop_map(|(m, e)| format!("{m}e{e}")),
        1 => prop::sample::select(vec![
            "-0.000", "0", "007.250", "+3.5", "0.0000001", "0.00001", "-12.5000", "1e-7",
            "123456789.123456", "-0.5", "00.50",
        ])
        .prop_map(str::to_string),
    ]
}

fn blank() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![" ", " ", " ", "  ", "\t", " \t "])
}

/// A random MOG stream: header, then tables of vertices each followed by
/// faces, with materials, objects, comments and polygons between; valid,
/// so every reader takes it. `units` and `up` vary the frame.
pub fn mog_mesh() -> impl Strategy<Value = String> {
    let table = (
        prop::collection::vec((coordinate(), coordinate(), coordinate(), blank()), 3..12),
        prop::collection::vec(
            (
                // Mostly triangles: a random quad is seldom planar, and a
                // crossed one is refused downstream.
                prop_oneof![
                    8 => prop::collection::vec(0usize..1000, 3),
                    1 => prop::collection::vec(0usize..1000, 4..6),
                ],
                blank(),
                prop::bool::weighted(0.1),
            ),
            0..20,
        ),
        0u8..6,
    );
    (
        prop::sample::select(vec!["m", "mm", "cm"]),
        prop::sample::select(vec!["z", "y"]),
        prop::collection::vec(table, 1..5),
    )
        .prop_map(|(units, up, tables)| {
            let mut t = format!("mog 1\n# meshgen\nunits {units}\nup {up}\n");
            for (k, (verts, faces, extra)) in tables.into_iter().enumerate() {
                match extra {
                    0 => t.push_str(&format!("object part{k}\n")),
                    1 => t.push_str(&format!("material m{k}\n")),
                    2 => t.push_str("# between tables\n"),
                    3 => t.push_str("polygon 3\n0 0 0\n1 0 0\n0 1 0\n"),
                    _ => {}
                }
                t.push_str(&format!("vertices {}\n", verts.len()));
                for (x, y, z, b) in &verts {
                    t.push_str(&format!("{x}{b}{y}{b}{z}\n"));
                }
                let n = verts.len();
                for (idx, b, repeat) in faces {
                    let mut idx: Vec<usize> = idx.into_iter().map(|i| i % n).collect();
                    if repeat {
                        // A repeated corner: degenerate, dropped downstream.
                        idx[1] = idx[0];
                    }
                    let s: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
                    t.push_str(&format!("face{b}{}\n", s.join(b)));
                }
            }
            t
        })
}
