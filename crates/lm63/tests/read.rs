//! The reader against hand-written files of every edition, every opening
//! shape, the tilt forms, and malformed input (located errors, no panics).

use lm63::{
    totals, ErrorKind, LampGeometry, PhotometricType, Photometry, Shape, Symmetry, Tilt, Units,
    Version, WarningKind,
};

/// A file with the given version line (or none), labels, tilt, header and
/// a 3 x 1 axial candela table.
fn file(version: &str, labels: &str, dims: &str) -> String {
    format!("{version}{labels}TILT=NONE\n1 1000 1 3 1 1 2 {dims}\n1 1 50\n0 45 90\n0\n100 80 0\n")
}

fn read(text: &str) -> Photometry {
    Photometry::parse(text.as_bytes(), "t.ies").unwrap_or_else(|e| panic!("{e}"))
}

fn err(text: &[u8]) -> lm63::Error {
    match Photometry::parse(text, "bad.ies") {
        Ok(_) => panic!("expected an error for {}", String::from_utf8_lossy(text)),
        Err(e) => e,
    }
}

#[test]
fn every_edition_is_recognised() {
    for (tag, v, labels) in [
        ("", Version::Lm63_1986, "ACME LIGHTING 1986 free text\n"),
        (
            "IESNA91\n",
            Version::Lm63_1991,
            "[TEST] 1\n[MANUFAC] ACME\n",
        ),
        (
            "IESNA:LM-63-1995\n",
            Version::Lm63_1995,
            "[TEST] 1\n[MANUFAC] ACME\n",
        ),
        (
            "IESNA:LM-63-2002\n",
            Version::Lm63_2002,
            "[TEST] 1\n[MANUFAC] ACME\n",
        ),
        (
            "IES:LM-63-2019\n",
            Version::Lm63_2019,
            "[TEST] 1\n[TESTLAB] L\n[ISSUEDATE] 2020-01-01\n[MANUFAC] ACME\n",
        ),
    ] {
        let p = read(&file(tag, labels, "0.5 0.5 0"));
        assert_eq!(p.version, v, "{tag}");
        assert!(p.warnings.is_empty(), "{tag}: {:?}", p.warnings);
        assert_eq!(
            p.shape().unwrap(),
            Shape::Rectangle {
                width: 0.5,
                length: 0.5
            }
        );
        assert_eq!(p.candela, vec![vec![100.0, 80.0, 0.0]]);
        if v == Version::Lm63_1986 {
            assert_eq!(p.labels[0].keyword, "");
            assert_eq!(p.labels[0].value, "ACME LIGHTING 1986 free text");
        } else {
            assert_eq!(p.keyword("MANUFAC"), Some("ACME"));
        }
    }
}

#[test]
fn missing_required_keywords_are_warnings() {
    let p = read(&file("IES:LM-63-2019\n", "[TEST] 1\n", "0 0 0"));
    let missing: Vec<_> = p
        .warnings
        .iter()
        .filter_map(|w| match w.kind {
            WarningKind::MissingKeyword(k) => Some(k),
            _ => None,
        })
        .collect();
    assert_eq!(missing, ["TESTLAB", "ISSUEDATE", "MANUFAC"]);
}

#[test]
fn shapes_of_lm63_2002_and_2019() {
    let cases: &[(&str, Shape)] = &[
        ("0 0 0", Shape::Point),
        (
            "0.6 1.2 0",
            Shape::Rectangle {
                width: 0.6,
                length: 1.2,
            },
        ),
        (
            "0.6 1.2 0.1",
            Shape::Box {
                width: 0.6,
                length: 1.2,
                height: 0.1,
            },
        ),
        ("-0.2 -0.2 0", Shape::Circle { diameter: 0.2 }),
        (
            "-0.2 -0.3 0",
            Shape::Ellipse {
                width: 0.2,
                length: 0.3,
            },
        ),
        (
            "-0.2 -0.2 0.4",
            Shape::VerticalCylinder {
                diameter: 0.2,
                height: 0.4,
            },
        ),
        (
            "-0.2 -0.3 0.4",
            Shape::VerticalEllipticalCylinder {
                width: 0.2,
                length: 0.3,
                height: 0.4,
            },
        ),
        ("-0.1 -0.1 -0.1", Shape::Sphere { diameter: 0.1 }),
        (
            "-0.1 -0.2 -0.3",
            Shape::Ellipsoid {
                width: 0.1,
                length: 0.2,
                height: 0.3,
            },
        ),
        (
            "-0.05 1.2 -0.05",
            Shape::HorizontalCylinderAlong {
                diameter: 0.05,
                length: 1.2,
            },
        ),
        (
            "1.2 -0.05 -0.05",
            Shape::HorizontalCylinderAcross {
                diameter: 0.05,
                width: 1.2,
            },
        ),
        ("-0.3 0 -0.3", Shape::VerticalCircle { diameter: 0.3 }),
        (
            "-0.3 0 -0.2",
            Shape::VerticalEllipse {
                width: 0.3,
                height: 0.2,
            },
        ),
    ];
    for tag in ["IESNA:LM-63-2002\n", "IES:LM-63-2019\n"] {
        for (dims, want) in cases {
            let p = read(&file(tag, "[TEST] 1\n[MANUFAC] A\n", dims));
            assert_eq!(p.shape().unwrap(), *want, "{tag} {dims}");
        }
    }
}

#[test]
fn shapes_of_older_editions() {
    let p = read(&file("IESNA:LM-63-1995\n", "[TEST] 1\n", "-0.1 0 -0.1"));
    assert_eq!(p.shape().unwrap(), Shape::Sphere { diameter: 0.1 });
    let p = read(&file("IESNA:LM-63-1995\n", "", "-0.3 0 0"));
    assert_eq!(p.shape().unwrap(), Shape::Circle { diameter: 0.3 });
    let p = read(&file("IESNA91\n", "", "-0.3 0 0.5"));
    assert_eq!(
        p.shape().unwrap(),
        Shape::VerticalCylinder {
            diameter: 0.3,
            height: 0.5
        }
    );
    // feet become metres exactly
    let text = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 1 -1 -1 0\n1 1 1\n0 90\n0\n1 0\n";
    let p = read(text);
    assert_eq!(p.units.value, Units::Feet);
    assert_eq!(p.shape().unwrap(), Shape::Circle { diameter: 0.3048 });
    // a sign pattern no edition defines is a located error
    let p = read(&file("IESNA:LM-63-2002\n", "", "0 -1 0"));
    let e = p.shape().unwrap_err();
    assert_eq!((e.loc.line, e.loc.col), (3, 18));
}

#[test]
fn keywords_more_vendor_and_latin1() {
    let mut text = b"IESNA:LM-63-2002\n[TEST] 42\n[MANUFAC] Lumi\xe8re S.A.\n[LUMINAIRE] long\n[MORE] description\n[_VENDOR] x\n".to_vec();
    text.extend_from_slice(b"TILT=NONE\n1 -1 2 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n10 5 0\n");
    let p = Photometry::parse(&text, "l.ies").unwrap();
    assert_eq!(p.keyword("MANUFAC"), Some("Lumière S.A."));
    assert_eq!(p.keyword("LUMINAIRE"), Some("long\ndescription"));
    let vendor: Vec<_> = p.labels.iter().filter(|l| l.is_vendor()).collect();
    assert_eq!(vendor.len(), 1);
    assert_eq!(vendor[0].value, "x");
    assert!(p.is_absolute());
    assert_eq!(p.candela_factor(), 2.0);
}

#[test]
fn values_wrap_across_lines_and_commas_separate() {
    let text = "IESNA:LM-63-2002\n[TEST] 1\n[MANUFAC] A\nTILT=NONE\r\n1 1000 1\r\n5 3 1 2 0 0 0 1 1 10\r\n0, 22.5 ,45\n67.5 90\n0 90\n180\n1 2 3\n4 5\n6 7 8 9 10\n11 12 13 14 15\n";
    let p = read(text);
    assert_eq!(p.vertical, [0.0, 22.5, 45.0, 67.5, 90.0]);
    assert_eq!(p.horizontal, [0.0, 90.0, 180.0]);
    assert_eq!(p.candela[2], [11.0, 12.0, 13.0, 14.0, 15.0]);
    assert_eq!(p.symmetry(), Symmetry::Bilateral0To180);
}

#[test]
fn tilt_include_and_file() {
    let text = "IESNA:LM-63-2002\n[TEST] 1\n[MANUFAC] A\nTILT=INCLUDE\n1\n7\n0 15 30 45 60 75 90\n1.0 .95 .94 .90 .88 .87 .94\n1 1000 1 2 1 1 2 0 0 0 1 1 100\n0 90\n0\n100 0\n";
    let p = read(text);
    let Tilt::Include(t) = &p.tilt else {
        panic!("{:?}", p.tilt)
    };
    assert_eq!(t.geometry, LampGeometry::Vertical);
    assert_eq!(t.angles.len(), 7);
    assert_eq!(t.factors[6], 0.94);
    let text = "IESNA:LM-63-1995\n[TEST] 1\n[MANUFAC] A\nTILT=lamp.tlt\n1 1000 1 2 1 1 2 0 0 0 1 1 100\n0 90\n0\n100 0\n";
    let mut p = read(text);
    assert!(matches!(&p.tilt, Tilt::File { name, data: None } if name == "lamp.tlt"));
    let e = p.tilt_data().unwrap_err();
    assert_eq!((e.loc.line, e.loc.col), (4, 6));
    p.resolve_tilt(b"3\n2\n0 90\n1 0.5\n", "lamp.tlt").unwrap();
    let t = p.tilt_data().unwrap().unwrap();
    assert_eq!(t.geometry, LampGeometry::HorizontalTilts);
    assert_eq!(t.factors, [1.0, 0.5]);
    let e = p.resolve_tilt(b"3\n2\n0 90\n1\n", "lamp.tlt").unwrap_err();
    assert_eq!(
        e.to_string(),
        "lamp.tlt:4:2: unexpected end of file, expected a tilt multiplying factor"
    );
}

#[test]
fn photometric_types_a_and_b() {
    let text = "IESNA:LM-63-2002\n[TEST] 1\n[MANUFAC] A\nTILT=NONE\n1 -1 1 3 2 2 2 0.3 0.3 0\n1 1 100\n-90 0 90\n0 90\n100 100 100\n100 100 100\n";
    let p = read(text);
    assert_eq!(p.photometric_type.value, PhotometricType::B);
    assert_eq!(p.symmetry(), Symmetry::Lateral);
    // 100 cd over a hemisphere: 2 pi 100 lm, exactly for a constant table
    let t = totals(&p);
    assert!(
        (t.lumens - 200.0 * std::f64::consts::PI).abs() < 1e-9,
        "{}",
        t.lumens
    );
    let text = text.replace("1 3 2 2 2", "1 3 2 3 2");
    let p = read(&text);
    assert_eq!(p.photometric_type.value, PhotometricType::A);
}

/// A type C table sampled from `f(theta)` (cd), axially symmetric.
fn sampled(step: f64, top: f64, f: impl Fn(f64) -> f64) -> Photometry {
    let n = (top / step).round() as usize + 1;
    let v: Vec<f64> = (0..n).map(|i| i as f64 * step).collect();
    let c: Vec<String> = v
        .iter()
        .map(|&t| format!("{}", f(t.to_radians())))
        .collect();
    let vs: Vec<String> = v.iter().map(|t| t.to_string()).collect();
    let text = format!(
        "IESNA:LM-63-2002\n[TEST] 1\n[MANUFAC] A\nTILT=NONE\n1 -1 1 {n} 1 1 2 0 0 0\n1 1 10\n{}\n0\n{}\n",
        vs.join(" "),
        c.join(" ")
    );
    read(&text)
}

#[test]
fn lumens_of_analytic_distributions() {
    use std::f64::consts::PI;
    // uniform 100 cd sphere: 400 pi lm, exact for a constant table
    let t = totals(&sampled(5.0, 180.0, |_| 100.0));
    assert!((t.lumens - 400.0 * PI).abs() < 1e-9);
    assert!((t.lumens_down - 200.0 * PI).abs() < 1e-9);
    // Lambertian (cosine) downlight I0 cos(theta): pi I0; linear
    // interpolation of cos on 5 degree steps errs by well under 0.1 %
    let t = totals(&sampled(5.0, 90.0, |t| 1000.0 * t.cos()));
    assert!(
        (t.lumens / (1000.0 * PI) - 1.0).abs() < 1e-3,
        "{}",
        t.lumens
    );
    // cos^n spot: 2 pi I0 / (n + 1)
    let n = 20.0;
    let t = totals(&sampled(1.0, 90.0, |t| 5000.0 * t.cos().powf(n)));
    assert!((t.lumens / (2.0 * PI * 5000.0 / (n + 1.0)) - 1.0).abs() < 2e-3);
    // its beam angle: cos^n = 1/2 at theta = acos(2^(-1/n)), both sides
    let beam = 2.0 * 0.5f64.powf(1.0 / n).acos().to_degrees();
    let field = 2.0 * 0.1f64.powf(1.0 / n).acos().to_degrees();
    for s in &t.spreads {
        assert!((s.beam.unwrap() - beam).abs() < 0.05, "{s:?} vs {beam}");
        assert!((s.field.unwrap() - field).abs() < 0.05, "{s:?} vs {field}");
    }
    assert_eq!(t.peak_candela, 5000.0);
}

#[test]
fn errors_are_located() {
    let cases: &[(&[u8], (u32, u32), &str)] = &[
        (b"hello\nworld\n", (1, 1), "no 'TILT=' line"),
        (
            b"IESNA:LM-63-2001\nTILT=NONE\n",
            (1, 1),
            "unknown version tag 'IESNA:LM-63-2001'",
        ),
        (
            b"IESNA:LM-63-2002\n[TEST 1\nTILT=NONE\n",
            (2, 1),
            "no closing ']'",
        ),
        (
            b"IESNA:LM-63-2002\n[MORE] x\nTILT=NONE\n",
            (2, 1),
            "'[MORE]' continues no keyword",
        ),
        (b"IESNA:LM-63-2002\nTILT=\n", (2, 6), "found nothing"),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0\n",
            (3, 21),
            "the luminous opening height",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1 1000 x 3",
            (3, 8),
            "expected the candela multiplier (a number), found 'x'",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1.5 1000 1 3",
            (3, 1),
            "expected the number of lamps (a whole number), found '1.5'",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 4 2 0 0 0 1 1 1\n",
            (3, 14),
            "photometric type '4'",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1 0 1 3 1 1 2 0 0 0 1 1 1\n",
            (3, 3),
            "lumens per lamp '0'",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0 0 0 1 1 1\n0 50 40\n",
            (4, 6),
            "vertical angle 40 does not follow 50",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0 1 1 1\n0 200\n",
            (4, 3),
            "vertical angle '200' is out of range",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0 1 1 1\n0 90\n0\n5 -1\n",
            (6, 3),
            "candela value '-1'",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0 1 1 1\n0 90\n0\n5",
            (6, 2),
            "expected a candela value",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=INCLUDE\n4 1 0 1\n",
            (3, 1),
            "lamp-to-luminaire geometry '4'",
        ),
        (
            b"IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0 1 1 nan\n",
            (3, 26),
            "found 'nan'",
        ),
    ];
    for (text, (line, col), msg) in cases {
        let e = err(text);
        assert_eq!(
            (e.loc.line, e.loc.col),
            (*line, *col),
            "{}: {e}",
            String::from_utf8_lossy(text)
        );
        assert!(e.to_string().contains(msg), "{e} lacks {msg}");
        assert!(e
            .to_string()
            .starts_with(&format!("bad.ies:{line}:{col}: ")));
    }
    assert!(matches!(err(b"x\n").kind, ErrorKind::NoTilt));
}

#[test]
fn trailing_data_is_a_warning() {
    let p = read(&(file("IESNA:LM-63-2002\n", "[TEST] 1\n[MANUFAC] A\n", "0 0 0") + "END\n"));
    assert!(
        matches!(&p.warnings[..], [w] if matches!(&w.kind, WarningKind::TrailingData(t) if t == "END"))
    );
}

/// xorshift64*: a fixed seed, so a failure repeats.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

#[test]
fn mutated_files_never_panic() {
    let base = "IESNA:LM-63-2002\n[TEST] 1\n[MANUFAC] A\n[MORE] b\nTILT=INCLUDE\n1\n3\n0 45 90\n1 .9 .8\n1 -1 1 5 3 1 2 -0.2 -0.2 0\n1 1 10\n0 22.5 45 67.5 90\n0 45 90\n800 700 500 200 0\n800 650 420 150 0\n800 600 400 100 0\n";
    let alphabet = b"0123456789-.,eE []\n\r\t\xe9TILT=NOE";
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut parsed = 0;
    for _ in 0..3000 {
        let mut b = base.as_bytes().to_vec();
        for _ in 0..1 + rng.next() % 4 {
            let i = (rng.next() as usize) % b.len();
            match rng.next() % 3 {
                0 => b[i] = alphabet[(rng.next() as usize) % alphabet.len()],
                1 => {
                    b.remove(i);
                }
                _ => b.insert(i, alphabet[(rng.next() as usize) % alphabet.len()]),
            }
        }
        let cut = (rng.next() as usize) % (b.len() + 1);
        if rng.next() & 7 == 0 {
            b.truncate(cut);
        }
        match Photometry::parse(&b, "f.ies") {
            Ok(p) => {
                parsed += 1;
                let _ = p.shape();
                let t = totals(&p);
                assert!(t.lumens.is_finite() && t.lumens >= 0.0, "{t:?}");
            }
            Err(e) => {
                assert!(e.loc.line >= 1 && e.loc.col >= 1);
                let _ = e.to_string();
            }
        }
    }
    assert!(parsed > 100, "only {parsed} mutated files parsed");
}
