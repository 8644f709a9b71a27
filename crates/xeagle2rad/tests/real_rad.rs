//! The `.rif` against real Radiance's `rad`: `rad -n -e` accepts what we
//! write without a word, and the rpict options it derives are the ones our
//! mapping gives, for every QUALITY x DETAIL x VARIABILITY x PENUMBRAS,
//! interior and exterior, with and without indirect bounces.

use std::collections::BTreeMap;
use std::fs;

use xeagle2rad::options::{Level, Options, ZoneKind};
use xeagle2rad::radmap::{settings, RadInput};
use xeagle2rad::rif::{write, RifFiles};

const SCENE: &str = "void plastic grey 0 0 5 .5 .5 .5 0 0\n\
grey polygon floor 0 0 12 0 0 0 4 0 0 4 3 0 0 3 0\n\
grey sphere ball 0 0 4 2 1.5 1 0.5\n";

/// Option name -> list of argument lists, so repeated options compare too.
fn option_map(words: &[&str]) -> BTreeMap<String, Vec<Vec<String>>> {
    let mut m: BTreeMap<String, Vec<Vec<String>>> = BTreeMap::new();
    let mut cur: Option<(String, Vec<String>)> = None;
    for w in words {
        let is_opt = w.starts_with('-')
            && w.len() > 1
            && !w[1..].starts_with(|c: char| c.is_ascii_digit() || c == '.');
        if is_opt {
            if let Some((o, a)) = cur.take() {
                m.entry(o).or_default().push(a);
            }
            cur = Some((w.to_string(), Vec::new()));
        } else if let Some((_, a)) = cur.as_mut() {
            a.push(w.to_string());
        }
    }
    if let Some((o, a)) = cur {
        m.entry(o).or_default().push(a);
    }
    m
}

#[test]
fn rad_accepts_our_rif_and_derives_our_options() {
    let Some(rad) = testkit::radiance() else {
        eprintln!("SKIPPED: real Radiance not found (run scripts/test)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("scene.rad"), SCENE).unwrap();
    let levels = [Level::Low, Level::Medium, Level::High];
    let mut checked = 0;
    for zone in [ZoneKind::Interior, ZoneKind::Exterior] {
        for quality in levels {
            for detail in levels {
                for variability in levels {
                    for penumbras in [false, true] {
                        for indirect in [0, 2] {
                            let o = Options {
                                quality,
                                detail,
                                variability,
                                penumbras,
                                indirect,
                                zone,
                                ..Options::default()
                            };
                            let zone_box = ([0.0, 0.0, 0.0], [4.0, 3.0, 2.5]);
                            let files = RifFiles {
                                scene: vec!["scene.rad".into()],
                                materials: vec![],
                                octree: "t.oct".into(),
                                ambfile: "t.amb".into(),
                                picture: "t".into(),
                                zone_box,
                            };
                            let rif = write(&o, &files, "xeagle2rad test");
                            fs::write(dir.path().join("t.rif"), &rif).unwrap();
                            let out = rad
                                .cmd("rad")
                                .args(["-n", "-e", "t.rif"])
                                .current_dir(dir.path())
                                .output()
                                .unwrap();
                            let stderr = String::from_utf8_lossy(&out.stderr);
                            assert!(
                                out.status.success() && stderr.trim().is_empty(),
                                "rad -n -e complained:\n{stderr}\n{rif}"
                            );
                            let stdout = String::from_utf8_lossy(&out.stdout);
                            let line = stdout
                                .lines()
                                .find(|l| l.contains("rpict") && l.contains("> t_v1.unf"))
                                .unwrap_or_else(|| panic!("no rpict line in:\n{stdout}"));
                            let words: Vec<&str> = line.split_whitespace().collect();
                            let theirs = option_map(&words[1..words.len() - 3]);
                            let s = settings(&RadInput {
                                quality,
                                detail,
                                variability,
                                penumbras,
                                indirect,
                                zone,
                                zone_box,
                                // getbbox of SCENE: x 0..4, y 0..3, z 0..1.5.
                                cube_size: 4.0,
                                exposure: Some(o.exposure),
                                ambfile: Some("t.amb".into()),
                                resolution: (o.xres, o.yres),
                            });
                            let ours_text = format!(
                                "{} {} -x {} -y {}",
                                s.render_string(),
                                s.picture_string(),
                                o.xres * s.mult,
                                o.yres * s.mult
                            );
                            let ours_words: Vec<&str> = ours_text.split_whitespace().collect();
                            let mut ours = option_map(&ours_words);
                            // The view options rad adds come from our view line.
                            for k in ["-vu", "-vtv", "-vp", "-vd", "-vh", "-vv"] {
                                if let Some(v) = theirs.get(k) {
                                    ours.insert(k.into(), v.clone());
                                }
                            }
                            assert_eq!(ours, theirs, "{quality:?} {detail:?} {variability:?} pen={penumbras} ab={indirect} {zone:?}\nrad: {line}");
                            let pf = stdout
                                .lines()
                                .find(|l| l.trim_start().starts_with("pfilt"))
                                .unwrap();
                            let mut want = s
                                .pfilt
                                .iter()
                                .map(|(o, a)| format!("{o} {}", a.join(" ")))
                                .collect::<Vec<_>>()
                                .join(" ");
                            if s.mult > 1 {
                                want.push_str(&format!(" -x /{m} -y /{m}", m = s.mult));
                            }
                            let pf_words: Vec<&str> = pf.split_whitespace().collect();
                            let got = pf_words[1..pf_words.len() - 3].join(" ");
                            assert_eq!(
                                got.split_whitespace().collect::<Vec<_>>(),
                                want.split_whitespace().collect::<Vec<_>>(),
                                "pfilt: {pf}"
                            );
                            checked += 1;
                        }
                    }
                }
            }
        }
    }
    assert_eq!(checked, 2 * 3 * 3 * 3 * 2 * 2);
}
