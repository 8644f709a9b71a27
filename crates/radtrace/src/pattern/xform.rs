//! The transform arguments at the end of a pattern's string arguments
//! (`-t x y z -rx deg -ry deg -rz deg -s f -mx -my -mz -i n`), read as
//! Radiance's `xf.c` reads them. Matrices are in Radiance's row-vector
//! convention (`p' = p M`, translation in row 3), so the channel formulas
//! of `func.c` carry over unchanged.

/// A transform and its scale factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Xf {
    pub m: [[f64; 4]; 4],
    pub sca: f64,
}

impl Xf {
    pub const IDENTITY: Xf = Xf { m: IDENT, sca: 1.0 };

    pub fn is_identity(&self) -> bool {
        *self == Xf::IDENTITY
    }

    /// A direction (no translation) times the 3x3 part.
    pub fn vector(&self, v: [f64; 3]) -> [f64; 3] {
        let m = &self.m;
        [
            v[0] * m[0][0] + v[1] * m[1][0] + v[2] * m[2][0],
            v[0] * m[0][1] + v[1] * m[1][1] + v[2] * m[2][1],
            v[0] * m[0][2] + v[1] * m[1][2] + v[2] * m[2][2],
        ]
    }

    pub fn point(&self, p: [f64; 3]) -> [f64; 3] {
        let v = self.vector(p);
        [
            v[0] + self.m[3][0],
            v[1] + self.m[3][1],
            v[2] + self.m[3][2],
        ]
    }
}

const IDENT: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

fn mul(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut r = [[0.0; 4]; 4];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

fn num(args: &[String], i: usize, opt: &str, what: &str) -> Result<f64, String> {
    match args.get(i).map(|s| s.parse::<f64>()) {
        Some(Ok(v)) if v.is_finite() => Ok(v),
        Some(_) => Err(format!(
            "bad transform: expected {what} after '{opt}', found '{}'",
            args[i]
        )),
        None => Err(format!(
            "bad transform: expected {what} after '{opt}', found the end of the arguments"
        )),
    }
}

/// Parse the whole of `args` as a transform; returns (forward, inverse).
/// Every word must belong to the transform.
pub(crate) fn parse(args: &[String]) -> Result<(Xf, Xf), String> {
    let mut fwd = Xf::IDENTITY;
    let mut inv = Xf::IDENTITY;
    // The current group of operations and how often it is applied (`-i`).
    let mut gf = IDENT;
    let mut gi = IDENT;
    let mut gsca = 1.0;
    let mut count: i64 = 1;
    let flush = |fwd: &mut Xf,
                 inv: &mut Xf,
                 gf: &[[f64; 4]; 4],
                 gi: &[[f64; 4]; 4],
                 gsca: f64,
                 count: i64| {
        for _ in 0..count.max(0) {
            fwd.m = mul(&fwd.m, gf);
            inv.m = mul(gi, &inv.m);
            fwd.sca *= gsca;
            inv.sca /= gsca;
        }
    };
    let mut i = 0;
    while i < args.len() {
        let opt = args[i].as_str();
        let mut f = IDENT;
        let mut b = IDENT;
        match opt {
            "-t" => {
                for k in 0..3 {
                    let v = num(args, i + 1 + k, opt, "3 numbers")?;
                    f[3][k] = v;
                    b[3][k] = -v;
                }
                i += 3;
            }
            "-rx" | "-ry" | "-rz" => {
                let a = num(args, i + 1, opt, "an angle in degrees")?.to_radians();
                let (p, q) = match opt {
                    "-rx" => (1, 2),
                    "-ry" => (2, 0),
                    _ => (0, 1),
                };
                let rot = |m: &mut [[f64; 4]; 4], a: f64| {
                    m[p][p] = a.cos();
                    m[q][q] = a.cos();
                    m[p][q] = a.sin();
                    m[q][p] = -a.sin();
                };
                rot(&mut f, a);
                rot(&mut b, -a);
                i += 1;
            }
            "-s" => {
                let s = num(args, i + 1, opt, "a scale factor")?;
                if s == 0.0 {
                    return Err("bad transform: '-s 0' scales everything to a point".to_string());
                }
                for k in 0..3 {
                    f[k][k] = s;
                    b[k][k] = 1.0 / s;
                }
                gsca *= s;
                i += 1;
            }
            "-mx" | "-my" | "-mz" => {
                let k = match opt {
                    "-mx" => 0,
                    "-my" => 1,
                    _ => 2,
                };
                f[k][k] = -1.0;
                b[k][k] = -1.0;
                gsca *= -1.0;
            }
            "-i" => {
                let n = args.get(i + 1).and_then(|s| s.parse::<i64>().ok());
                let Some(n) = n else {
                    return Err(format!("bad transform: expected an iteration count after '-i', found '{}'", args.get(i + 1).map_or("", |s| s)));
                };
                flush(&mut fwd, &mut inv, &gf, &gi, gsca, count);
                count = n;
                gf = IDENT;
                gi = IDENT;
                gsca = 1.0;
                i += 2;
                continue;
            }
            w => return Err(format!("unexpected string argument '{w}', expected a transform option (-t, -rx, -ry, -rz, -s, -mx, -my, -mz, -i)")),
        }
        gf = mul(&gf, &f);
        gi = mul(&b, &gi);
        i += 1;
    }
    flush(&mut fwd, &mut inv, &gf, &gi, gsca, count);
    fwd.sca = fwd.sca.abs();
    inv.sca = inv.sca.abs();
    Ok((fwd, inv))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(v: &[&str]) -> Vec<String> {
        v.iter().map(|x| x.to_string()).collect()
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn inverse_undoes_forward() {
        let (f, b) = parse(&s(&[
            "-rz", "30", "-t", "1", "2", "3", "-s", "2", "-rx", "-45", "-my",
        ]))
        .unwrap();
        let p = [0.3, -0.7, 1.9];
        assert!(close(b.point(f.point(p)), p));
        assert_eq!(f.sca, 2.0);
        assert_eq!(b.sca, 0.5);
    }

    #[test]
    fn rotation_about_z_as_xform() {
        let (f, _) = parse(&s(&["-rz", "90"])).unwrap();
        assert!(close(f.point([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]));
        let (f, _) = parse(&s(&["-rx", "90"])).unwrap();
        assert!(close(f.point([0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]));
        let (f, _) = parse(&s(&["-ry", "90"])).unwrap();
        assert!(close(f.point([0.0, 0.0, 1.0]), [1.0, 0.0, 0.0]));
    }

    #[test]
    fn iteration_repeats_the_group() {
        let (f, b) = parse(&s(&["-t", "1", "0", "0", "-i", "3", "-t", "0", "1", "0"])).unwrap();
        assert!(close(f.point([0.0; 3]), [1.0, 3.0, 0.0]));
        assert!(close(b.point([1.0, 3.0, 0.0]), [0.0; 3]));
    }

    #[test]
    fn bad_transforms_say_what_was_expected() {
        assert_eq!(
            parse(&s(&["-t", "1", "2"])).unwrap_err(),
            "bad transform: expected 3 numbers after '-t', found the end of the arguments"
        );
        assert_eq!(
            parse(&s(&["-rz", "x"])).unwrap_err(),
            "bad transform: expected an angle in degrees after '-rz', found 'x'"
        );
        assert!(parse(&s(&["junk"]))
            .unwrap_err()
            .starts_with("unexpected string argument 'junk'"));
    }
}
