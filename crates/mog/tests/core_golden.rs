//! Golden tests of the mogcore filters (mogsplit, moginfo, mogshare,
//! mogcheck): one folder per behaviour under `tests/golden/core_*`, holding
//! `cmd` (the command line, run in a scratch copy of the folder), the input
//! files, `stdin` if any, and the expected `expected.stdout`,
//! `expected.stderr`, `expected.status` and `expected.files/` (every file the
//! command created). `BLESS=1` rewrites the expectations (and fails).
//! Every MOG the filters write is also read back with the library reader.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn bin(name: &str) -> PathBuf {
    PathBuf::from(match name {
        "mogsplit" => env!("CARGO_BIN_EXE_mogsplit"),
        "moginfo" => env!("CARGO_BIN_EXE_moginfo"),
        "mogshare" => env!("CARGO_BIN_EXE_mogshare"),
        "mogcheck" => env!("CARGO_BIN_EXE_mogcheck"),
        other => panic!("unknown program '{other}' in a golden cmd"),
    })
}

fn is_expectation(name: &str) -> bool {
    name == "cmd" || name.starts_with("expected.")
}

fn files_under(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files_under(root, &p, out);
        } else {
            out.push(p.strip_prefix(root).unwrap().to_path_buf());
        }
    }
}

fn assert_parses(name: &str, text: &str) {
    for r in mog::read::Reader::new(text.as_bytes(), name) {
        if let Err(e) = r {
            panic!("output is not valid MOG: {e}\n{text}");
        }
    }
}

fn run_case(case: &Path) {
    let cmd = fs::read_to_string(case.join("cmd")).unwrap();
    let mut words = cmd.split_whitespace();
    let prog = words.next().expect("a program in cmd");
    let args: Vec<&str> = words.collect();
    let tmp = tempfile::tempdir().unwrap();
    let mut inputs = Vec::new();
    for e in fs::read_dir(case).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().to_string();
        if !is_expectation(&name) && e.path().is_file() {
            fs::copy(e.path(), tmp.path().join(&name)).unwrap();
            inputs.push(PathBuf::from(name));
        }
    }
    let stdin = case.join("stdin");
    let out = Command::new(bin(prog))
        .args(&args)
        .current_dir(tmp.path())
        .stdin(if stdin.exists() {
            Stdio::from(fs::File::open(&stdin).unwrap())
        } else {
            Stdio::null()
        })
        .output()
        .unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    testkit::golden(case.join("expected.stdout"), &stdout);
    testkit::golden(case.join("expected.stderr"), &stderr);
    testkit::golden(
        case.join("expected.status"),
        &format!("{}\n", out.status.code().unwrap_or(-1)),
    );
    if prog == "mogshare" && out.status.success() {
        assert_parses("stdout", &stdout);
    }
    let mut created = Vec::new();
    files_under(tmp.path(), tmp.path(), &mut created);
    created.retain(|p| !inputs.contains(p));
    created.sort();
    let listing: String = created
        .iter()
        .map(|p| format!("{}\n", p.display()))
        .collect();
    testkit::golden(case.join("expected.files.list"), &listing);
    for p in &created {
        let text = fs::read_to_string(tmp.path().join(p)).unwrap();
        if p.extension().is_some_and(|e| e == "mog") {
            assert_parses(&p.display().to_string(), &text);
        }
        testkit::golden(case.join("expected.files").join(p), &text);
    }
}

#[test]
fn golden_cases() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let mut cases: Vec<PathBuf> = fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("core_")
        })
        .collect();
    cases.sort();
    assert!(cases.len() >= 12, "golden cases missing: {cases:?}");
    let mut failed = Vec::new();
    for case in &cases {
        if let Err(e) = std::panic::catch_unwind(|| run_case(case)) {
            let msg = e.downcast_ref::<String>().cloned().unwrap_or_default();
            failed.push(format!("{}: {msg}", case.display()));
        }
    }
    assert!(
        failed.is_empty(),
        "{} golden cases failed:\n{}",
        failed.len(),
        failed.join("\n")
    );
}

/// The thesis's `eagle2mog tree.asc | mogsplit` (section 5.2.1), on what
/// eagle2mog's own golden test says it writes for examples/tree/tree.asc.
#[test]
fn thesis_tree_splits_into_the_three_thesis_files() {
    let eagle = Path::new(env!("CARGO_MANIFEST_DIR")).join("../eagle2mog/tests/golden/tree/stdout");
    let Ok(tree) = fs::read_to_string(&eagle) else {
        panic!(
            "{} is missing: eagle2mog's tree golden file is the input of this test",
            eagle.display()
        );
    };
    let tmp = tempfile::tempdir().unwrap();
    let mut child = Command::new(bin("mogsplit"))
        .current_dir(tmp.path())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(tree.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        "00001_polygons.mog\n00001_reducers.mog\n00001_spheres.mog\n"
    );
    let mut total = 0;
    for (name, kind) in [
        ("00001_polygons.mog", "polygon"),
        ("00001_reducers.mog", "reducer"),
        ("00001_spheres.mog", "sphere"),
    ] {
        let text = fs::read_to_string(tmp.path().join(name)).unwrap();
        assert!(
            text.starts_with("mog 1\n# mogsplit\n# eagle2mog "),
            "{text}"
        );
        let recs: Vec<_> = mog::read::Reader::new(text.as_bytes(), name)
            .map(|r| r.unwrap().record)
            .collect();
        let kinds: Vec<_> = recs
            .iter()
            .filter(|r| r.kind().is_some())
            .map(|r| r.keyword())
            .collect();
        assert_eq!(kinds, [kind], "{name}");
        assert!(recs.contains(&mog::Record::Material("00001".into())));
        total += kinds.len();
    }
    assert_eq!(total, 3);
}
