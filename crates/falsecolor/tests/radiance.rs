//! Against real Radiance: an irradiance picture from `rpict -i` reads, pixel
//! by pixel, as the illuminance `rtrace -I` computes at the floor point the
//! pixel sees (orientation, RGBE decoding and the 179 lm/W luminous
//! combination all agree). The lamp stands off the view centre, so a
//! flipped or mirrored reading fails.

#[test]
fn rpict_irradiance_pixels_are_rtrace_lux() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(
        d.join("s.rad"),
        "void light bulb 0 0 3 1000 1000 1000\n\
         bulb sphere lamp 0 0 4 1.6 2.1 2.5 0.1\n\
         void plastic floor 0 0 5 .5 .5 .5 0 0\n\
         floor polygon ground 0 0 12 -2 -2 0  4 -2 0  4 4 0  -2 4 0\n",
    )
    .unwrap();
    let status = rad
        .cmd("oconv")
        .arg(d.join("s.rad"))
        .stdout(std::fs::File::create(d.join("s.oct")).unwrap())
        .status()
        .unwrap();
    assert!(status.success());
    // A parallel view straight down over x -1..3, y -1..3: 40 x 40 pixels of
    // 0.1 m, pixel (col, row from the top) centred on
    // x = -1 + 0.1 (col + 0.5), y = 3 - 0.1 (row + 0.5).
    let pic = rad
        .cmd("rpict")
        .args([
            "-i", "-vtl", "-vp", "1", "1", "6", "-vd", "0", "0", "-1", "-vu", "0", "1", "0", "-vh",
            "4", "-vv", "4", "-x", "40", "-y", "40", "-ps", "1", "-pj", "0", "-ab", "0",
        ])
        .arg(d.join("s.oct"))
        .output()
        .unwrap();
    assert!(
        pic.status.success(),
        "{}",
        String::from_utf8_lossy(&pic.stderr)
    );
    let p = falsecolor::picture::read(&pic.stdout, "rpict", 179.0).unwrap();
    assert_eq!((p.width, p.height), (40, 40));
    let pixels = [(5usize, 35usize), (30, 30), (2, 8), (35, 5), (25, 20)];
    let mut input = String::new();
    for (c, r) in pixels {
        let x = -1.0 + 0.1 * (c as f64 + 0.5);
        let y = 3.0 - 0.1 * (r as f64 + 0.5);
        input.push_str(&format!("{x} {y} 0 0 0 1\n"));
    }
    let out = rad.run(
        "rtrace",
        &["-I", "-h", "-ab", "0", d.join("s.oct").to_str().unwrap()],
        Some(input.as_bytes()),
    );
    for ((c, r), line) in pixels.iter().zip(out.lines()) {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect();
        let want = 179.0 * (0.265 * v[0] + 0.670 * v[1] + 0.065 * v[2]);
        let got = p.values[r * p.width + c];
        // RGBE keeps 8 bits of mantissa: within 1 %.
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "pixel ({c}, {r}): {got} lux, rtrace {want} lux"
        );
    }
}
