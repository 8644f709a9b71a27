//! radpict's located errors and usage errors, one folder per case
//! (testkit's golden layout; `BLESS=1` rewrites the expectations).

#[test]
fn golden_cases() {
    testkit::golden_cases(
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden"),
        env!("CARGO_BIN_EXE_radpict"),
        7,
    );
}
