//! What the mogcore binaries share: mapping library errors to exit statuses.
//! (A directory module, so cargo does not take it for a binary.)

use cliutil::Failure;

/// A library error as the run's failure: a broken pipe ends quietly, the
/// rest are bad input (exit 1) with their `file:line:col:` location.
pub fn failure(e: mog::error::Error) -> Failure {
    if e.is_broken_pipe() {
        Failure::BrokenPipe
    } else {
        Failure::Input(e.to_string())
    }
}

/// The body every MOG-in, MOG-out filter shares: FILE or stdin in, our
/// provenance line first, warnings counted (`--strict` makes them errors)
/// and summarised, `-o` renamed into place only when `body` succeeded.
/// `body` gets the reader, the writer, the warnings and the input's name.
#[allow(dead_code)] // not every binary that shares this module is a filter
pub fn filter(
    prog: &str,
    file: Option<&std::path::Path>,
    output: Option<&std::path::Path>,
    strict: bool,
    body: impl FnOnce(
        mog::read::Reader<Box<dyn std::io::BufRead>>,
        &mut mog::write::Writer<cliutil::Output>,
        &mut cliutil::Warnings,
        &str,
    ) -> Result<(), Failure>,
) -> Result<(), Failure> {
    let (name, input) = cliutil::open_input(file)?;
    let reader = mog::read::Reader::new(input, &name);
    let out = cliutil::Output::create(output)?;
    let mut writer = mog::write::Writer::new(out, &cliutil::provenance_line(prog))?;
    let mut warnings = cliutil::Warnings::new(prog, strict);
    body(reader, &mut writer, &mut warnings, &name)?;
    warnings.summarize();
    writer.into_inner().finish()
}
