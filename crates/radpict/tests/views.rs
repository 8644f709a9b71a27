//! Our view maths against real Radiance: every lens's rays against
//! `vwrays`, the resolution rule against `vwrays -d` and the size of the
//! pictures `rpict` writes.

use radpict::view::View;

const VIEWS: &[&str] = &[
    "-vtv -vp 1 2 3 -vd 0.3 1 -0.2 -vu 0 0 1 -vh 60 -vv 40",
    "-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45 -vs 0.2 -vl -0.1 -vo 0.5",
    "-vtl -vp 0 -5 1 -vd 0 1 0 -vu 0 0 1 -vh 4 -vv 3",
    "-vta -vp 2 2 1 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180",
    "-vta -vp 2 2 1 -vd 1 0 0 -vu 0 0 1 -vh 360 -vv 360 -vo 0.1",
    "-vth -vp 2 2 0.85 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180",
    "-vth -vp 0 0 0 -vd 1 1 0 -vu 0 0 1 -vh 120 -vv 90 -vs 0.1",
    "-vts -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 200 -vv 150",
    "-vtc -vp 0 0 1.6 -vd 0 1 0 -vu 0 0 1 -vh 360 -vv 80",
    "-vtc -vp 0 0 1.6 -vd 1 1 0 -vu 0 0 1 -vh 180 -vv 60 -vl 0.2",
];

/// vwrays -fd: binary doubles, origin then direction, top row first; a
/// direction of 0 0 0 marks a pixel with no ray.
fn vwrays(rad: &testkit::Radiance, view: &str, x: u32, y: u32) -> Vec<[f64; 6]> {
    let mut args: Vec<String> = [
        "-fd",
        "-pa",
        "0",
        "-x",
        &x.to_string(),
        "-y",
        &y.to_string(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.extend(view.split_whitespace().map(String::from));
    let out = testkit::run_with_stdin(rad.cmd("vwrays").args(&args), None);
    assert!(
        out.status.success(),
        "vwrays {view}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
        .chunks_exact(48)
        .map(|c| {
            let mut r = [0.0; 6];
            for (i, v) in r.iter_mut().enumerate() {
                *v = f64::from_le_bytes(c[i * 8..i * 8 + 8].try_into().unwrap());
            }
            r
        })
        .collect()
}

#[test]
fn every_lens_matches_vwrays() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let (w, h) = (23u32, 17u32);
    for view in VIEWS {
        let cam = View::parse(view).unwrap().setup().unwrap();
        let theirs = vwrays(&rad, view, w, h);
        assert_eq!(theirs.len(), (w * h) as usize, "{view}");
        let mut rays = 0;
        for (k, t) in theirs.iter().enumerate() {
            let (col, row) = (k as u32 % w, k as u32 / w);
            let x = (col as f64 + 0.5) / w as f64;
            let y = 1.0 - (row as f64 + 0.5) / h as f64;
            let ours = cam.ray(x, y);
            let none = t[3] == 0.0 && t[4] == 0.0 && t[5] == 0.0;
            match ours {
                None => assert!(none, "{view}: pixel ({col}, {row}) has a ray in vwrays"),
                Some(r) => {
                    assert!(!none, "{view}: pixel ({col}, {row}) has no ray in vwrays");
                    for i in 0..3 {
                        assert!(
                            (r.org[i] - t[i]).abs() < 1e-9,
                            "{view} ({col},{row}) org {:?} {t:?}",
                            r.org
                        );
                        assert!(
                            (r.dir[i] - t[3 + i]).abs() < 1e-9,
                            "{view} ({col},{row}) dir {:?} {t:?}",
                            r.dir
                        );
                    }
                    rays += 1;
                }
            }
        }
        assert!(rays > (w * h) as usize / 2, "{view}: only {rays} rays");
    }
}

#[test]
fn resolution_rule_matches_vwrays() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    for view in VIEWS {
        let cam = View::parse(view).unwrap().setup().unwrap();
        for (x, y, pa) in [
            (512, 512, 1.0),
            (640, 480, 1.0),
            (300, 800, 1.0),
            (400, 300, 0.5),
            (1000, 10, 2.0),
        ] {
            let mut args: Vec<String> = vec![
                "-d".into(),
                "-x".into(),
                x.to_string(),
                "-y".into(),
                y.to_string(),
                "-pa".into(),
                pa.to_string(),
            ];
            args.extend(view.split_whitespace().map(String::from));
            let out = rad.run(
                "vwrays",
                &args.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
                None,
            );
            let w: Vec<&str> = out.split_whitespace().collect();
            let theirs: (u32, u32) = (w[1].parse().unwrap(), w[3].parse().unwrap());
            let (ox, oy, _) = cam.resolution(x, y, pa);
            assert_eq!((ox, oy), theirs, "{view} -x {x} -y {y} -pa {pa}");
        }
    }
}

#[test]
fn resolution_rule_matches_rpict() {
    let Some(rad) = testkit::radiance() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.rad");
    std::fs::write(
        &scene,
        "void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey sphere ball 0 0 4 0 3 0 1\n",
    )
    .unwrap();
    let oct = testkit::run_with_stdin(rad.cmd("oconv").arg(&scene), None).stdout;
    let octp = dir.path().join("s.oct");
    std::fs::write(&octp, oct).unwrap();
    for (view, x, y, pa) in [
        ("-vtv -vh 60 -vv 40", 16, 16, 1.0),
        ("-vtv -vh 45 -vv 45", 16, 12, 1.0),
        ("-vth -vh 180 -vv 180", 20, 9, 1.0),
        ("-vtc -vh 360 -vv 60", 30, 30, 1.0),
        ("-vtl -vh 2 -vv 3", 12, 12, 0.5),
    ] {
        let mut c = rad.cmd("rpict");
        c.args([
            "-x",
            &x.to_string(),
            "-y",
            &y.to_string(),
            "-pa",
            &pa.to_string(),
            "-ab",
            "0",
        ]);
        c.args([
            "-vp", "0", "0", "0", "-vd", "0", "1", "0", "-vu", "0", "0", "1",
        ]);
        c.args(view.split_whitespace());
        c.arg(&octp);
        let out = testkit::run_with_stdin(&mut c, None);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let (img, _) = radimage::hdr::read(&out.stdout[..], "rpict").unwrap();
        let cam = View::parse(&format!("-vp 0 0 0 -vd 0 1 0 -vu 0 0 1 {view}"))
            .unwrap()
            .setup()
            .unwrap();
        let (ox, oy, _) = cam.resolution(x, y, pa);
        assert_eq!(
            (ox as usize, oy as usize),
            (img.width, img.height),
            "{view} -x {x} -y {y} -pa {pa}"
        );
    }
}
