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
