//! Placing a fixture: for any rotation and translation, the surfaces land
//! where the matrix puts them and the distribution's transform arguments
//! are the same rotation, so light and geometry never part.

use ies2lum::library::{bundled_dir, Library};
use proptest::prelude::*;

type M3 = [[f64; 3]; 3];

fn mul(a: M3, b: M3) -> M3 {
    let mut o = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            o[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    o
}

fn rot(axis: usize, deg: f64) -> M3 {
    let (s, c) = deg.to_radians().sin_cos();
    let mut m = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
    m[i][i] = c;
    m[j][j] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m
}

/// The rotation Radiance's `-rx a -ry b -rz c` (in that order) means.
fn from_args(args: &[String]) -> (M3, [f64; 3]) {
    let mut r = rot(0, 0.0);
    let mut t = [0.0; 3];
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "-rx" | "-ry" | "-rz" => {
                let axis = (args[i].as_bytes()[2] - b'x') as usize;
                r = mul(rot(axis, args[i + 1].parse().unwrap()), r);
                i += 2;
            }
            "-t" => {
                for k in 0..3 {
                    t[k] = args[i + 1 + k].parse().unwrap();
                }
                i += 4;
            }
            _ => i += 1,
        }
    }
    (r, t)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn placed_fixture_moves_as_its_matrix(
        q in prop::array::uniform4(-1.0f64..1.0),
        t in prop::array::uniform3(-50.0f64..50.0),
    ) {
        let n = (q.iter().map(|x| x * x).sum::<f64>()).sqrt();
        prop_assume!(n > 0.1);
        let [w, x, y, z] = q.map(|v| v / n);
        let r: M3 = [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
            [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
            [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
        ];
        let mut m = [0.0; 12];
        for i in 0..3 {
            for j in 0..3 {
                m[i * 4 + j] = r[i][j];
            }
            m[i * 4 + 3] = t[i];
        }
        let lib = Library::open(bundled_dir()).unwrap();
        let at_origin = radscene::parse_str(&lib.fixture("downlight-cosine").unwrap().rad, "o").unwrap();
        let placed = radscene::parse_str(&lib.place("downlight-cosine", "p", &m).unwrap(), "p").unwrap();
        prop_assert_eq!(placed.len(), at_origin.len());
        for (a, b) in at_origin.iter().zip(&placed) {
            prop_assert_eq!(format!("p.{}", a.ident), b.ident.clone());
            if a.ptype == "polygon" {
                for (pa, pb) in a.rargs.chunks(3).zip(b.rargs.chunks(3)) {
                    for i in 0..3 {
                        let want = r[i][0] * pa[0] + r[i][1] * pa[1] + r[i][2] * pa[2] + t[i];
                        prop_assert!((pb[i] - want).abs() < 1e-9);
                    }
                }
            }
            if a.ptype == "brightdata" {
                let extra = &b.sargs[a.sargs.len()..];
                let (rr, tt) = from_args(extra);
                for i in 0..3 {
                    prop_assert!((tt[i] - t[i]).abs() < 1e-9);
                    for j in 0..3 {
                        prop_assert!((rr[i][j] - r[i][j]).abs() < 1e-9, "{:?} vs {:?}", rr, r);
                    }
                }
            }
        }
    }
}
