//! Our pictures read by real Radiance: `getinfo` sees our header, `pvalue`
//! and `pfilt` read the pixels back (flat and run-length encoded) within
//! RGBE precision; our human tone mapping against `pcond -s`.

use radimage::hdr::{self, Encoding};
use radimage::{Header, Image};

/// A picture with long runs (the RLE path) and ramps (literal stretches),
/// values over six decades.
fn sample() -> Image {
    let (w, h) = (37, 11);
    let mut img = Image::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let c = if x < 12 {
                [0.5, 0.25, 0.125]
            } else {
                let t = (y * w + x) as f32 / (w * h) as f32;
                let v = 1e-3 * 10f32.powf(6.0 * t);
                [v, v * 0.7, v * 0.3 + 0.01]
            };
            img.set(x, y, c);
        }
    }
    img
}

fn write(img: &Image, enc: Encoding, dir: &std::path::Path, name: &str) -> std::path::PathBuf {
    let h = Header {
        commands: vec!["radpict -vp 0 0 0 test.rad".into()],
        software: Some("radimage test".into()),
        view: Some("-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 30".into()),
        exposure: None,
        pixel_aspect: None,
        primaries: Some(radimage::STD_PRIMARIES),
    };
    let mut bytes = Vec::new();
    hdr::write(&mut bytes, img, &h, enc).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// pvalue -h -H -o -d: one `r g b` line per pixel, top row first.
fn pvalue(rad: &testkit::Radiance, p: &std::path::Path) -> Vec<[f64; 3]> {
    let out = rad.run(
        "pvalue",
        &["-h", "-H", "-d", "-o", p.to_str().unwrap()],
        None,
    );
    out.lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

fn close(a: [f64; 3], b: [f32; 3], what: &str) {
    // RGBE keeps 8 bits of mantissa relative to the largest component
    let m = b.iter().cloned().fold(0.0f32, f32::max) as f64;
    for c in 0..3 {
        assert!(
            (a[c] - b[c] as f64).abs() <= m / 128.0 + 1e-12,
            "{what}: {a:?} against {b:?}"
        );
    }
}

#[test]
fn radiance_reads_our_pictures() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let img = sample();
    for enc in [Encoding::Flat, Encoding::Rle] {
        let p = write(&img, enc, dir.path(), &format!("{enc:?}.hdr"));
        let info = rad.run("getinfo", &[p.to_str().unwrap()], None);
        assert!(info.contains("radpict -vp 0 0 0 test.rad"), "{info}");
        assert!(info.contains("FORMAT=32-bit_rle_rgbe"), "{info}");
        assert!(info.contains("VIEW= -vtv -vp 0 0 0"), "{info}");
        let dims = rad.run("getinfo", &["-d", p.to_str().unwrap()], None);
        assert!(dims.contains("-Y 11 +X 37"), "{dims}");
        let v = pvalue(&rad, &p);
        assert_eq!(v.len(), img.pixels.len());
        for (a, b) in v.iter().zip(&img.pixels) {
            close(*a, *b, &format!("pvalue {enc:?}"));
        }
        // pfilt -1 -e 2 (RLE on its output), read back by us: exposure is
        // recorded, values are ours times 2.
        let bytes = testkit::run_with_stdin(
            rad.cmd("pfilt")
                .args(["-1", "-e", "2", p.to_str().unwrap()]),
            None,
        )
        .stdout;
        let (back, h) = hdr::read(&bytes[..], "pfilt").unwrap();
        assert_eq!(h.exposure, Some(2.0));
        assert_eq!((back.width, back.height), (37, 11));
        for (a, b) in back.pixels.iter().zip(&img.pixels) {
            let want = [2.0 * b[0], 2.0 * b[1], 2.0 * b[2]];
            // two RGBE roundings
            close([a[0] as f64, a[1] as f64, a[2] as f64], want, "pfilt");
            let m = want.iter().cloned().fold(0.0f32, f32::max);
            for c in 0..3 {
                assert!((a[c] - want[c]).abs() <= m / 64.0 + 1e-12);
            }
        }
    }
}

#[test]
fn we_read_rpict_and_pfilt_pictures() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // pfilt writes RLE for wide scanlines; -x 20 -y 9 of our 37x11 sample
    let p = write(&sample(), Encoding::Flat, dir.path(), "s.hdr");
    let bytes = testkit::run_with_stdin(
        rad.cmd("pfilt")
            .args(["-1", "-x", "20", "-y", "9", "-p", "1"])
            .arg(&p),
        None,
    )
    .stdout;
    let (img, _) = hdr::read(&bytes[..], "pfilt").unwrap();
    let fp = dir.path().join("small.hdr");
    std::fs::write(&fp, &bytes).unwrap();
    let v = pvalue(&rad, &fp);
    assert_eq!(v.len(), img.width * img.height);
    for (a, b) in v.iter().zip(&img.pixels) {
        close(*a, *b, "pfilt output");
    }
}

#[test]
fn human_tone_mapping_follows_pcond() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    // six decades of luminance, 0.01 to 10^4 cd/m2: more than a display
    // shows, so both map by histogram adjustment
    let n = 64;
    let mut img = Image::new(n, n);
    for i in 0..n * n {
        let l = 0.01 * 10f32.powf(6.0 * i as f32 / (n * n) as f32);
        let v = l / 179.0;
        img.set(i % n, i / n, [v, v, v]);
    }
    let dir = tempfile::tempdir().unwrap();
    let p = write(&img, Encoding::Rle, dir.path(), "ramp.hdr");
    let out = testkit::run_with_stdin(rad.cmd("pcond").arg("-s").arg(&p), None).stdout;
    let (theirs, h) = hdr::read(&out[..], "pcond").unwrap();
    assert_eq!(h.exposure, None, "pcond took its linear path");
    let ours = radimage::tone::map(&img, 1.0, radimage::tone::Operator::HUMAN);
    let (mut worst, mut sum, mut n): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for (a, b) in ours.iter().zip(&theirs.pixels) {
        if b[1] > 0.01 {
            let d = (a[1] as f64 / b[1] as f64 - 1.0).abs();
            worst = worst.max(d);
            sum += d;
            n += 1.0;
        }
    }
    assert!(sum / n < 0.03, "mean relative difference {}", sum / n);
    // pcond builds its histogram from a foveal (1 degree) image, we from
    // every pixel: the curves agree to 3 % on average, 10 % at worst
    assert!(worst < 0.10, "worst relative difference {worst}");
}
