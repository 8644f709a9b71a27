//! CLI golden cases: one folder per behaviour under `tests/golden/`, holding
//! `cmd` (the arguments, one per line, run in that folder), any input files,
//! and the expected `stdout`, `stderr` and `status` (see
//! `testkit::golden_cases`; `BLESS=1` rewrites them and fails).

use std::path::Path;

#[test]
fn golden_cases() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    testkit::golden_cases(root, env!("CARGO_BIN_EXE_ies2lum"), 20);
}
