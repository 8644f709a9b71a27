//! `convert_text`, which reads faces in runs and copies coordinates' text,
//! writes the scene that converting record by record writes (the reader's
//! iterator into `convert`, every number printed): same bytes, same
//! report, same warnings, for every spelling of a coordinate, any frame
//! (units, up axis), degenerate faces and definitions placed by instances.

use proptest::prelude::*;
use radscene::write::Writer;

/// The scene text, the report and the warnings, or the error (a random
/// quad may cross itself, which both paths must refuse alike).
type Outcome = Result<(String, String), String>;

fn by_records(text: &str, opts: &mog2rad::Options) -> (Outcome, Vec<String>) {
    let mut warnings = Vec::new();
    let mut w = Writer::new(Vec::new());
    let mut warn = |x: &mog2rad::Warning| {
        warnings.push(x.to_string());
        Ok(())
    };
    let reader = mog::read::Reader::new(text.as_bytes(), "t.mog");
    let r = mog2rad::convert(reader, &mut w, opts, Some("# t"), &mut warn)
        .map(|report| {
            let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
            (text, format!("{report:?}"))
        })
        .map_err(|e| e.to_string());
    (r, warnings)
}

fn by_runs(text: &str, opts: &mog2rad::Options) -> (Outcome, Vec<String>) {
    let mut warnings = Vec::new();
    let mut out = Vec::new();
    let mut warn = |x: &mog2rad::Warning| {
        warnings.push(x.to_string());
        Ok(())
    };
    let r = mog2rad::convert_text(text.as_bytes(), "t.mog", &mut out, opts, "# t", &mut warn)
        .map(|report| (String::from_utf8(out).unwrap(), format!("{report:?}")))
        .map_err(|e| e.to_string());
    (r, warnings)
}

fn same(text: &str, opts: &mog2rad::Options) -> Result<(), TestCaseError> {
    let (a, wa) = by_records(text, opts);
    let (b, wb) = by_runs(text, opts);
    prop_assert_eq!(b, a);
    prop_assert_eq!(wb, wa);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn runs_and_copied_text_write_the_scene_records_write(
        text in testkit::meshgen::mog_mesh(),
        keep in any::<bool>(),
    ) {
        let mut opts = mog2rad::Options::default();
        if keep {
            // The input's frame: the text is copied wherever it exists.
            opts.units = mog2rad::UnitsMode::Keep;
            opts.up = mog2rad::UpMode::Keep;
        }
        same(&text, &opts)?;
    }

    #[test]
    fn inside_a_definition_faces_move_with_their_instance(
        text in testkit::meshgen::mog_mesh(),
    ) {
        // The mesh's body inside `define`, placed twice (once turned).
        let body = text.split_once("up z\n").or_else(|| text.split_once("up y\n")).unwrap().1;
        let t = format!(
            "mog 1\nunits m\nup z\ndefine part\n{body}enddef\ninstance part 1 0 0 0 0 1 0 0 0 0 1 0\ninstance part 0 -1 0 5 1 0 0 0 0 0 1 2\n{body}"
        );
        let opts = mog2rad::Options {
            units: mog2rad::UnitsMode::Keep,
            up: mog2rad::UpMode::Keep,
            ..Default::default()
        };
        same(&t, &opts)?;
    }
}
