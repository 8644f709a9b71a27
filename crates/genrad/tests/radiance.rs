//! Our sky generators against real gensky and gendaylit (pyradiance), and
//! our `.cal` files rendered by real rtrace.
//!
//! Tolerance: the real tools print `%.3e` (4 significant digits, so half a
//! unit is at most 5e-4 relative) and `%f` (6 decimals, 5e-7 absolute);
//! numbers are equal when within 6e-4 relative or 1e-6 absolute.

use genrad::sky::{self, CieInput, CieSky, PerezInput, PerezUnits};
use testkit::{numeric_diff, Tol};

const TOL: Tol = Tol::new(6e-4, 1e-6);

fn ours(s: &sky::Sky) -> String {
    let mut t = String::new();
    sky::write_sky(s, None, false, &mut t, "W/m2");
    t
}

fn f(s: &str) -> f64 {
    s.parse().unwrap()
}

#[test]
fn cie_skies_equal_real_gensky() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    // alt az R B flag: the thesis's example, a low sun, the 87-degree clamp,
    // each sky type, a sunless clear sky that still lights the ground.
    let cases = [
        ["57.707", "-135.591", "841.474", "101.689", "+s"],
        ["20", "30", "300", "80", "+s"],
        ["88.5", "10", "900", "100", "+s"],
        ["35", "-60", "0.000", "120", "-c"],
        ["35", "-60", "0.000", "120", "-u"],
        ["42", "100", "0.000", "95", "-i"],
        ["42", "100", "500", "95", "+i"],
        ["5", "100", "50", "30", "-s"],
        ["62", "175", "800", "110", "-g"],
    ];
    for c in cases {
        let mut args = vec!["-ang", c[0], c[1], "-R", c[2], "-B", c[3]];
        let (sky_type, sun) = match c[4] {
            "+s" | "-g" => (CieSky::Clear, true),
            "-s" => (CieSky::Clear, false),
            "-c" => (CieSky::Overcast, false),
            "-u" => (CieSky::Uniform, false),
            "-i" => (CieSky::Intermediate, false),
            _ => (CieSky::Intermediate, true),
        };
        let g = if c[4] == "-g" { 0.35 } else { 0.2 };
        if c[4] == "-g" {
            args.extend(["-g", "0.35"]);
        } else {
            args.push(c[4]);
        }
        let real = rad.run("gensky", &args, None);
        let mine = sky::cie_sky(&CieInput {
            altitude: f(c[0]).to_radians(),
            azimuth: f(c[1]).to_radians(),
            sky: sky_type,
            sun,
            direct_horizontal: f(c[2]),
            diffuse_horizontal: f(c[3]),
            ground_reflectance: g,
            exact_norm: false,
        });
        if let Some(d) = numeric_diff(&real, &ours(&mine), TOL, true) {
            panic!(
                "gensky {args:?}: {d}\n--- real ---\n{real}\n--- ours ---\n{}",
                ours(&mine)
            );
        }
        // gensky's "# Ground ambient level" (one decimal) agrees too.
        let line = real
            .lines()
            .find(|l| l.starts_with("# Ground ambient level:"))
            .unwrap();
        let level: f64 = line.rsplit(' ').next().unwrap().parse().unwrap();
        assert!(
            (level - mine.ground_ambient.unwrap()).abs() <= 0.05 + 1e-9,
            "{line} vs {:?}",
            mine.ground_ambient
        );
    }
}

fn perez(
    alt: &str,
    az: &str,
    dn: &str,
    dif: &str,
    units: PerezUnits,
    flag: &str,
    ecc: f64,
) -> sky::Sky {
    sky::perez_sky(&PerezInput {
        altitude: f(alt).to_radians(),
        azimuth: f(az).to_radians(),
        direct_normal: f(dn),
        diffuse_horizontal: f(dif),
        eccentricity: ecc,
        units,
        sun: flag.is_empty(),
        cloudy: flag == "-c",
        ground_reflectance: 0.2,
        exact_norm: false,
    })
}

const UNITS: [PerezUnits; 3] = [
    PerezUnits::Visible,
    PerezUnits::Solar,
    PerezUnits::Luminance,
];

#[test]
fn perez_skies_equal_real_gendaylit_under_ang() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    // alt az direct-normal diffuse units flag: the thesis's two Perez
    // examples, then clear, intermediate and overcast bins in all units.
    let cases = [
        ("57.707", "-135.591", "995.439", "101.689", 0, ""),
        ("57.707", "-135.591", "0.000", "159.569", 0, "-c"),
        ("30", "45", "700", "90", 1, ""),
        ("15", "-100", "400", "150", 2, ""),
        ("70", "170", "200", "250", 0, "-s"),
        ("45", "0", "850", "60", 0, ""),
        ("10", "80", "50", "100", 0, ""),
        ("25", "-30", "120", "200", 2, ""),
        ("88", "20", "900", "90", 1, ""),
    ];
    for (alt, az, dn, dif, o, flag) in cases {
        let os = o.to_string();
        let mut args = vec!["-ang", alt, az, "-W", dn, dif, "-O", &os];
        if !flag.is_empty() {
            args.push(flag);
        }
        let real = rad.run("gendaylit", &args, None);
        // Real gendaylit under -ang leaves its day number at 0.
        let mine = perez(alt, az, dn, dif, UNITS[o], flag, sky::eccentricity(0.0));
        if let Some(d) = numeric_diff(&real, &ours(&mine), TOL, true) {
            panic!(
                "gendaylit {args:?}: {d}\n--- real ---\n{real}\n--- ours ---\n{}",
                ours(&mine)
            );
        }
        // Its epsilon and delta comment agrees too (4 decimals).
        let real_ed = real.lines().find(|l| l.starts_with("# epsilon")).unwrap();
        let mine_ed = mine
            .notes
            .iter()
            .find(|l| l.starts_with("epsilon"))
            .unwrap();
        assert!(
            numeric_diff(
                real_ed.trim_start_matches("# "),
                // Ours names the units gendaylit leaves out.
                mine_ed.trim_end_matches(" (clearness, brightness, cm)"),
                Tol::new(0.0, 5.1e-5),
                false
            )
            .is_none(),
            "{real_ed} vs {mine_ed}"
        );
    }
}

/// sun.c's position as pyradiance's gendaylit computes it for a date
/// (declination period 365 days, IES equation of time).
fn sun_c(month: u32, day: u32, hour: f64, lat: f64, lon: f64, mer: f64) -> (f64, f64, f64) {
    use std::f64::consts::PI;
    let jd = f64::from(genrad::model::julian_day(month, day, None));
    let sd = 0.4093 * ((2.0 * PI / 365.0) * (jd - 81.0)).sin();
    let st = hour + 0.170 * ((4.0 * PI / 373.0) * (jd - 80.0)).sin()
        - 0.129 * ((2.0 * PI / 355.0) * (jd - 8.0)).sin()
        + (12.0 / PI) * (mer - lon).to_radians();
    let (l, h) = (lat.to_radians(), st * PI / 12.0);
    let alt = (l.sin() * sd.sin() - l.cos() * sd.cos() * h.cos()).asin();
    let az = -(sd.cos() * h.sin()).atan2(-l.cos() * sd.sin() - l.sin() * sd.cos() * h.cos());
    (alt, az, jd)
}

#[test]
fn gendaylit_ang_defect_is_exactly_the_day_of_year() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    // Given a date, real gendaylit uses its true day number: our port with
    // the true day's eccentricity equals it.
    let (alt, az, jd) = sun_c(3, 4, 11.0, -31.95, -115.85, -120.0);
    let real = rad.run(
        "gendaylit",
        &[
            "3", "4", "11", "-a", "-31.95", "-o", "-115.85", "-m", "-120", "-W", "995.439",
            "101.689", "-O", "0",
        ],
        None,
    );
    let mine = sky::perez_sky(&PerezInput {
        altitude: alt,
        azimuth: az,
        direct_normal: 995.439,
        diffuse_horizontal: 101.689,
        eccentricity: sky::eccentricity(jd),
        units: PerezUnits::Visible,
        sun: true,
        cloudy: false,
        ground_reflectance: 0.2,
        exact_norm: false,
    });
    if let Some(d) = numeric_diff(&real, &ours(&mine), TOL, true) {
        panic!(
            "date mode: {d}\n--- real ---\n{real}\n--- ours ---\n{}",
            ours(&mine)
        );
    }
    // Under -ang the only difference between real gendaylit (day 0) and
    // ours (true day) is the eccentricity in Perez's brightness: epsilon is
    // the same, delta scales by E0(0)/E0(J), and with E0 forced equal the
    // two skies are identical.
    let day0 = perez(
        "57.707",
        "-135.591",
        "995.439",
        "101.689",
        PerezUnits::Visible,
        "",
        sky::eccentricity(0.0),
    );
    let true_day = perez(
        "57.707",
        "-135.591",
        "995.439",
        "101.689",
        PerezUnits::Visible,
        "",
        sky::eccentricity(63.0),
    );
    let ed = |s: &sky::Sky| -> (f64, f64) {
        let n = s.notes.iter().find(|l| l.starts_with("epsilon")).unwrap();
        let v: Vec<f64> = n
            .split_whitespace()
            .filter_map(|t| t.parse().ok())
            .collect();
        (v[0], v[1])
    };
    assert_eq!(ed(&day0).0, ed(&true_day).0);
    let ratio = ed(&day0).1 / ed(&true_day).1;
    let expect = sky::eccentricity(63.0) / sky::eccentricity(0.0);
    assert!(
        (ratio - expect).abs() < 2e-3,
        "delta ratio {ratio} vs {expect} (4-decimal print)"
    );
    assert_ne!(
        ours(&day0),
        ours(&true_day),
        "the defect makes a visible difference"
    );
    let real_ang = rad.run(
        "gendaylit",
        &[
            "-ang", "57.707", "-135.591", "-W", "995.439", "101.689", "-O", "0",
        ],
        None,
    );
    assert!(numeric_diff(&real_ang, &ours(&day0), TOL, true).is_none());
    assert!(numeric_diff(&real_ang, &ours(&true_day), TOL, true).is_some());
}

/// Radiance of the sky in each direction, by real rtrace with RAYPATH as given.
fn rtrace_sky(rad: &testkit::Radiance, scene: &str, raypath: &str, dirs: &[[f64; 3]]) -> Vec<f64> {
    let dir = tempfile::tempdir().unwrap();
    let rad_file = dir.path().join("sky.rad");
    std::fs::write(&rad_file, scene).unwrap();
    let oct = testkit::run_with_stdin(
        rad.cmd("oconv").env("RAYPATH", raypath).arg(&rad_file),
        None,
    );
    assert!(
        oct.status.success(),
        "oconv: {}",
        String::from_utf8_lossy(&oct.stderr)
    );
    let oct_file = dir.path().join("sky.oct");
    std::fs::write(&oct_file, &oct.stdout).unwrap();
    let rays: String = dirs
        .iter()
        .map(|d| format!("0 0 0 {} {} {}\n", d[0], d[1], d[2]))
        .collect();
    let out = testkit::run_with_stdin(
        rad.cmd("rtrace")
            .env("RAYPATH", raypath)
            .args(["-h", "-ab", "0", "-ov"])
            .arg(&oct_file),
        Some(rays.as_bytes()),
    );
    assert!(
        out.status.success(),
        "rtrace: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            assert_eq!(v.len(), 3, "{l}");
            v[0]
        })
        .collect()
}

#[test]
fn real_rtrace_renders_our_emit_with_our_cal_files() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    // RAYPATH holding only our .cal files and rtrace's own rayinit.cal, so
    // Radiance's skybright.cal and perezlum.cal cannot be picked up.
    let ours_lib = testkit::workspace_root().join("libraries");
    let only_ours = tempfile::tempdir().unwrap();
    for f in ["skybright.cal", "perezlum.cal"] {
        std::fs::copy(ours_lib.join(f), only_ours.path().join(f)).unwrap();
    }
    std::fs::copy(
        rad.lib.join("rayinit.cal"),
        only_ours.path().join("rayinit.cal"),
    )
    .unwrap();
    let ours_first = only_ours.path().display().to_string();
    let real_only = format!(".:{}", rad.lib.display());
    let dirs: Vec<[f64; 3]> = [
        [0.0, 0.0, 1.0],
        [0.6, 0.0, 0.8],
        [-0.3, 0.9, 0.3162],
        [0.0, -0.995, 0.0999],
        [0.7, 0.7, 0.005],
        [0.0, 0.6, -0.8],
    ]
    .iter()
    .map(|d: &[f64; 3]| {
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        [d[0] / n, d[1] / n, d[2] / n]
    })
    .collect();
    let mk = |sky: genrad::SkyType, units: Option<PerezUnits>| {
        let mut r = genrad::Request::perth(3, 4, 11.0);
        r.turbidity = if sky == genrad::SkyType::Sunny || sky == genrad::SkyType::IntermediateSun {
            2.75
        } else {
            -1.2
        };
        r.sky = sky;
        r.generator = units.map_or(genrad::Generator::Gensky, genrad::Generator::Gendaylit);
        r
    };
    for req in [
        mk(genrad::SkyType::Sunny, None),
        mk(genrad::SkyType::Overcast, None),
        mk(genrad::SkyType::IntermediateSun, None),
        mk(genrad::SkyType::Uniform, None),
        mk(genrad::SkyType::Sunny, Some(PerezUnits::Visible)),
        mk(genrad::SkyType::Overcast, Some(PerezUnits::Luminance)),
    ] {
        let ev = genrad::evaluate(&req).unwrap();
        let (text, _) = genrad::emit(&req, &ev, true).unwrap();
        let s = genrad::sky_for(&req, &ev).unwrap();
        let with_ours = rtrace_sky(&rad, &text, &ours_first, &dirs);
        let with_real = rtrace_sky(&rad, &text, &real_only, &dirs);
        for (k, d) in dirs.iter().enumerate() {
            let v = sky::sky_value(&s.function, *d);
            // rtrace prints 6 significant digits.
            let tol = 2e-5 * v.abs().max(1e-6);
            assert!(
                (with_ours[k] - v).abs() <= tol,
                "{req:?} dir {d:?}: rtrace with our .cal {} vs {v}",
                with_ours[k]
            );
            assert!(
                (with_real[k] - v).abs() <= tol,
                "{req:?} dir {d:?}: rtrace with Radiance's .cal {} vs {v}",
                with_real[k]
            );
        }
    }
}
