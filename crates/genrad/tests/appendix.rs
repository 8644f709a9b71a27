//! Appendix A (the modified genrad's monthly averages) and appendix B (the
//! Perth measurements) against our tables.

use genrad::model::Site;
use genrad::table::{self, Averaging, Row};

fn root() -> std::path::PathBuf {
    testkit::workspace_root()
}

fn read(path: &std::path::Path) -> Vec<Row> {
    let text = std::fs::read_to_string(path).unwrap();
    table::read_csv(&text, &path.display().to_string()).unwrap()
}

fn perth() -> Site {
    Site::PERTH
}

#[test]
fn appendix_a_is_days_over_n_plus_one_truncated() {
    let printed = read(&root().join("crates/genrad/tests/data/appendix-a-genrad.csv"));
    assert_eq!(printed.len(), 12 * 16);
    let mut mismatches = Vec::new();
    for r in &printed {
        let (d, f) = table::monthly_average(
            &perth(),
            3.1,
            None,
            r.month,
            f64::from(r.hour),
            Averaging::Thesis,
        );
        if Some(d) != r.direct {
            mismatches.push(format!(
                "{}/{}h direct {} printed {:?}",
                r.month, r.hour, d, r.direct
            ));
        }
        if Some(f) != r.diffuse {
            mismatches.push(format!(
                "{}/{}h diffuse {} printed {:?}",
                r.month, r.hour, f, r.diffuse
            ));
        }
    }
    // 383 of the 384 printed figures match exactly. The one that does not,
    // September 06:00 direct printed as 2, cannot come from the model: the
    // sun rises at that hour only on the 30th, giving a direct of 7e-4 W/m²
    // beside a diffuse of 2.2 (and the table's own diffuse there is 0).
    assert_eq!(
        mismatches,
        vec!["9/6h direct 0 printed Some(2.0)".to_string()]
    );
}

#[test]
fn the_mean_over_n_is_not_appendix_a_but_scales_to_it() {
    let printed = read(&root().join("crates/genrad/tests/data/appendix-a-genrad.csv"));
    let mut differ = 0;
    for r in &printed {
        let n = f64::from(genrad::model::days_in_month(r.month, None));
        let (d, f) = table::monthly_average(
            &perth(),
            3.1,
            None,
            r.month,
            f64::from(r.hour),
            Averaging::Mean,
        );
        // Every figure of 40 W/m² or more is off by at least one unit.
        for (ours, printed) in [(d, r.direct.unwrap()), (f, r.diffuse.unwrap())] {
            if printed >= 40.0 {
                assert_ne!(ours.trunc(), printed, "month {} hour {}", r.month, r.hour);
                differ += 1;
            }
        }
        // Ours times N/(N+1), truncated, is the thesis's figure again.
        let (td, tf) = table::monthly_average(
            &perth(),
            3.1,
            None,
            r.month,
            f64::from(r.hour),
            Averaging::Thesis,
        );
        assert_eq!(
            ((d * n / (n + 1.0)).trunc(), (f * n / (n + 1.0)).trunc()),
            (td, tf)
        );
    }
    assert!(differ > 200, "only {differ} daytime figures compared");
    // For example January noon: the mean is about 31/32 of the way above.
    let (mean, _) = table::monthly_average(&perth(), 3.1, None, 1, 12.0, Averaging::Mean);
    assert_eq!(mean.trunc(), 993.0);
    let (thesis, _) = table::monthly_average(&perth(), 3.1, None, 1, 12.0, Averaging::Thesis);
    assert_eq!(thesis, 962.0);
}

#[test]
fn appendix_b_transcription_adds_up_to_its_totals() {
    let measured = read(&root().join("examples/perth/measured.csv"));
    assert_eq!(measured.len(), 12 * 16);
    let totals =
        std::fs::read_to_string(root().join("examples/perth/measured-totals.csv")).unwrap();
    let mut checked = 0;
    for line in totals
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("month"))
    {
        let v: Vec<f64> = line.split(',').map(|t| t.parse().unwrap()).collect();
        let m = v[0] as u32;
        let sum = |pick: fn(&Row) -> Option<f64>| {
            measured
                .iter()
                .filter(|r| r.month == m)
                .filter_map(pick)
                .sum::<f64>()
        };
        assert_eq!(sum(|r| r.direct), v[1], "direct total of month {m}");
        assert_eq!(sum(|r| r.diffuse), v[2], "diffuse total of month {m}");
        checked += 1;
    }
    assert_eq!(checked, 12);
}

#[test]
fn validation_doc_is_current() {
    let rows = table::monthly_table(&perth(), 3.1, None, Averaging::Mean);
    let measured = read(&root().join("examples/perth/measured.csv"));
    let md = table::validation_markdown(&rows, &measured);
    let doc = std::fs::read_to_string(root().join("docs/genrad-validation.md")).unwrap();
    assert!(doc.contains(&md), "docs/genrad-validation.md is stale; regenerate its table with\n  genrad --table -t 3.1 --measured examples/perth/measured.csv --validate\n{md}");
}
