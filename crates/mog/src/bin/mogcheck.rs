use clap::Parser;
use cliutil::Failure;
use std::io::Write;
use std::path::PathBuf;

mod common;

/// Lint a MOG stream with the rules Radiance applies, and a few more.
///
/// Prints one diagnostic a line on standard output,
/// `file:line:col: error: message [rule] (object 'name')`, and a count on
/// standard error; exits 1 when it found an error (with --strict, also a
/// warning). Errors: zero area; non-planar beyond Radiance's tolerance (1e-5,
/// relative to the plane's offset, as Radiance's getface measures it);
/// self-crossing or touching loops, holes outside or off their face;
/// radii or lengths Radiance drops (at most 1e-6 m); self-intersecting torus
/// sections; coordinates beyond 1e12 m; instances that cannot be placed.
/// Warnings: duplicate vertices, collinear (redundant) vertices, slivers.
/// Runs in constant memory (definitions aside): any size of file.
#[derive(Parser, Debug)]
#[command(
    name = "mogcheck",
    version,
    after_help = "EXAMPLES:
  mogcheck model.mog
  eagle2mog tree.asc | mogcheck && echo clean
  mogcheck --strict scene.mog -o lint.txt || less lint.txt"
)]
struct Args {
    /// MOG file; `-` or none reads standard input.
    file: Option<PathBuf>,
    /// Write the diagnostics to FILE (atomically) instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Treat warnings as errors for the exit status.
    #[arg(long)]
    strict: bool,
}

const PROG: &str = "mogcheck";

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run(PROG, || run(&args))
}

fn run(args: &Args) -> Result<(), Failure> {
    let (name, input) = cliutil::open_input(args.file.as_deref())?;
    let mut out = cliutil::Output::create(args.output.as_deref())?;
    let sum = mog::check::check(mog::read::Reader::new(input, &name), |d| {
        writeln!(out, "{d}").map_err(mog::error::Error::Io)
    })
    .map_err(common::failure)?;
    out.finish()?;
    let plural = |n: u64, w: &str| format!("{n} {w}{}", if n == 1 { "" } else { "s" });
    let failed = sum.errors > 0 || (args.strict && sum.warnings > 0);
    if sum.errors + sum.warnings > 0 {
        let msg = format!(
            "{name}: {}, {} in {}",
            plural(sum.errors, "error"),
            plural(sum.warnings, "warning"),
            plural(sum.records, "record")
        );
        if failed {
            return Err(Failure::Input(msg));
        }
        let _ = writeln!(std::io::stderr(), "{PROG}: {msg}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn verify_cli() {
        Args::command().debug_assert();
    }
}
