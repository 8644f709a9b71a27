//! The conventions every program of the toolchain follows, in one place so
//! that no binary re-invents them:
//!
//! * diagnostics on stderr as `prog: file:line:col: message`;
//! * exit status 0 on success, 1 for bad input, 2 for bad usage (clap's own
//!   usage errors already exit 2);
//! * `-o FILE` written to a temporary in the same directory and renamed on
//!   success, so a failed run never leaves half a file nor clobbers a good one;
//!   the file gets the mode a shell redirection would give it (0666 less the
//!   umask for a new file, the old file's mode for a replaced one);
//! * usage errors start with `prog: ` like every other message, and every
//!   program answers `--version` ([`parse_args`]);
//! * a broken pipe (`tool big.mog | head`) ends the program quietly with 0;
//! * the provenance line `# <command line>` that starts every MOG or Radiance
//!   output, so a file says how it was made.
//!
//! Only binaries use this crate: libraries return typed errors and never
//! print or exit.
//!
//! ```
//! use std::ffi::OsString;
//! // The provenance line quotes what a shell would need quoted.
//! let args = ["-o", "out file.mog", "in.mog"].map(OsString::from);
//! assert_eq!(
//!     cliutil::command_line_from("mogtri", args),
//!     "mogtri -o 'out file.mog' in.mog"
//! );
//! // Failures map to the exit codes every program shares.
//! let f = cliutil::usage_error("month '13' out of range, expected 1 to 12");
//! assert!(matches!(f, cliutil::Failure::Usage(_)));
//! ```

#![warn(missing_docs)]

mod background;
pub use background::{Background, BACKGROUND_BYTES};

use std::ffi::OsString;
use std::fmt;
use std::fs::File;
use std::io::{self, BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exit status for a run that read bad input (or failed on I/O).
pub const EXIT_BAD_INPUT: u8 = 1;
/// Exit status for bad usage: wrong options or arguments.
pub const EXIT_USAGE: u8 = 2;

/// How a program failed. The message is printed after `prog: `.
#[derive(Debug)]
pub enum Failure {
    /// The input was wrong: exit 1. The message carries `file:line:col: ` itself.
    Input(String),
    /// The command line was wrong: exit 2.
    Usage(String),
    /// The output went away (reader of a pipe closed): exit 0, print nothing.
    BrokenPipe,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Input(m) | Failure::Usage(m) => f.write_str(m),
            Failure::BrokenPipe => f.write_str("broken pipe"),
        }
    }
}

impl From<io::Error> for Failure {
    fn from(e: io::Error) -> Self {
        if e.kind() == io::ErrorKind::BrokenPipe {
            Failure::BrokenPipe
        } else {
            Failure::Input(e.to_string())
        }
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        // Walk the chain as ripgrep does: a broken pipe anywhere is a quiet end.
        for cause in e.chain() {
            if let Some(io) = cause.downcast_ref::<io::Error>() {
                if io.kind() == io::ErrorKind::BrokenPipe {
                    return Failure::BrokenPipe;
                }
            }
        }
        Failure::Input(format!("{e:#}"))
    }
}

/// Shorthand for a bad-input failure.
pub fn input_error(msg: impl Into<String>) -> Failure {
    Failure::Input(msg.into())
}

/// Shorthand for a bad-usage failure.
pub fn usage_error(msg: impl Into<String>) -> Failure {
    Failure::Usage(msg.into())
}

/// Runs a program body and turns its result into the process exit status,
/// printing the diagnostic as `prog: message`.
///
/// ```no_run
/// fn main() -> std::process::ExitCode {
///     cliutil::run("mytool", || { Ok(()) })
/// }
/// ```
pub fn run(prog: &str, body: impl FnOnce() -> Result<(), Failure>) -> ExitCode {
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::BrokenPipe) => ExitCode::SUCCESS,
        Err(Failure::Input(m)) => {
            let _ = writeln!(io::stderr(), "{prog}: {m}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
        Err(Failure::Usage(m)) => {
            let _ = writeln!(io::stderr(), "{prog}: {m}");
            ExitCode::from(EXIT_USAGE)
        }
    }
}

/// Bytes asked for a pipe on standard input or output (Linux's default is
/// 64 KiB): with a larger pipe the two stages of `obj2mog | mog2rad` wake
/// each other, a context switch each time, a sixteenth as often.
#[cfg(target_os = "linux")]
const PIPE_BYTES: usize = 1 << 20;

/// Grows a pipe on standard input or output to 1 MiB, for the stages of a
/// pipeline that move hundreds of megabytes. Refused for what is not a
/// pipe, or above /proc/sys/fs/pipe-max-size: then the pipe keeps its size,
/// which is only slower.
pub fn grow_pipes() {
    #[cfg(target_os = "linux")]
    {
        let (i, o) = (std::io::stdin(), std::io::stdout());
        for fd in [std::os::fd::AsFd::as_fd(&i), std::os::fd::AsFd::as_fd(&o)] {
            let _ = rustix::pipe::fcntl_setpipe_size(fd, PIPE_BYTES);
        }
    }
}

/// The display name of an input path: `-` (or none) is standard input.
pub fn input_name(path: Option<&Path>) -> String {
    match path {
        None => "<stdin>".to_string(),
        Some(p) if p.as_os_str() == "-" => "<stdin>".to_string(),
        Some(p) => p.display().to_string(),
    }
}

/// Opens FILE, or standard input for `-` or no file. Returns the name to use
/// in diagnostics with the reader.
pub fn open_input(path: Option<&Path>) -> Result<(String, Box<dyn BufRead>), Failure> {
    let name = input_name(path);
    match path {
        Some(p) if p.as_os_str() != "-" => {
            let f =
                File::open(p).map_err(|e| Failure::Input(format!("{name}: cannot open: {e}")))?;
            Ok((name, Box::new(BufReader::with_capacity(1 << 16, f))))
        }
        _ => Ok((
            name,
            Box::new(BufReader::with_capacity(1 << 16, io::stdin())),
        )),
    }
}

/// Standard output, or `-o FILE` written atomically.
///
/// Writes go to a temporary file beside the target; [`Output::finish`]
/// flushes and renames it into place. Dropping an unfinished `Output`
/// removes the temporary, so a failed run leaves the old file untouched.
pub struct Output {
    inner: OutputInner,
}

enum OutputInner {
    Stdout(BufWriter<io::Stdout>),
    File {
        writer: BufWriter<tempfile::NamedTempFile>,
        target: PathBuf,
    },
}

impl Output {
    /// Standard output for `None` or `-`, else a temporary beside `path`.
    pub fn create(path: Option<&Path>) -> Result<Output, Failure> {
        match path {
            Some(p) if p.as_os_str() != "-" => {
                let dir = match p.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                    _ => PathBuf::from("."),
                };
                let mut builder = tempfile::Builder::new();
                builder.prefix(".tmp-");
                // tempfile's own 0600 would survive the rename; 0666 here is
                // what `>` asks of open(2), which then takes off the umask.
                #[cfg(unix)]
                {
                    use std::os::unix::fs::PermissionsExt;
                    builder.permissions(std::fs::Permissions::from_mode(0o666));
                }
                let tmp = builder.tempfile_in(&dir).map_err(|e| {
                    Failure::Input(format!("{}: cannot create output: {e}", p.display()))
                })?;
                Ok(Output {
                    inner: OutputInner::File {
                        writer: BufWriter::with_capacity(1 << 16, tmp),
                        target: p.to_path_buf(),
                    },
                })
            }
            _ => Ok(Output {
                inner: OutputInner::Stdout(BufWriter::with_capacity(1 << 16, io::stdout())),
            }),
        }
    }

    /// Flushes and, for a file, renames the temporary onto the target.
    pub fn finish(self) -> Result<(), Failure> {
        match self.inner {
            OutputInner::Stdout(mut w) => {
                w.flush()?;
                Ok(())
            }
            OutputInner::File { writer, target } => {
                let tmp = writer
                    .into_inner()
                    .map_err(|e| Failure::from(e.into_error()))?;
                tmp.as_file().sync_all().ok();
                // `>` onto an existing file keeps that file's mode.
                if let Ok(meta) = std::fs::metadata(&target) {
                    let _ = tmp.as_file().set_permissions(meta.permissions());
                }
                tmp.persist(&target).map_err(|e| {
                    Failure::Input(format!(
                        "{}: cannot write output: {}",
                        target.display(),
                        e.error
                    ))
                })?;
                Ok(())
            }
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.inner {
            OutputInner::Stdout(w) => w.write(buf),
            OutputInner::File { writer, .. } => writer.write(buf),
        }
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        match &mut self.inner {
            OutputInner::Stdout(w) => w.write_all(buf),
            OutputInner::File { writer, .. } => writer.write_all(buf),
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match &mut self.inner {
            OutputInner::Stdout(w) => w.flush(),
            OutputInner::File { writer, .. } => writer.flush(),
        }
    }
}

/// The command line as a shell would accept it back, without the leading
/// `# `: the program's base name followed by its arguments, quoted where
/// needed. Deterministic: it is exactly what the user typed.
pub fn command_line_from<I: IntoIterator<Item = OsString>>(prog: &str, args: I) -> String {
    let mut s = String::from(prog);
    for a in args {
        s.push(' ');
        s.push_str(&shell_quote(&a.to_string_lossy()));
    }
    s
}

/// `command_line_from` for this process's own arguments.
pub fn command_line(prog: &str) -> String {
    command_line_from(prog, std::env::args_os().skip(1))
}

/// The provenance line every MOG or Radiance output carries: `# prog args...`.
pub fn provenance_line(prog: &str) -> String {
    format!("# {}", command_line(prog))
}

/// Quotes one argument for a POSIX shell when it needs it.
pub fn shell_quote(a: &str) -> String {
    let safe = !a.is_empty()
        && a.chars().all(|c| {
            c.is_ascii_alphanumeric()
                || matches!(c, '-' | '_' | '.' | '/' | '+' | ',' | ':' | '=' | '@' | '%')
        });
    if safe {
        a.to_string()
    } else {
        format!("'{}'", a.replace('\'', r"'\''"))
    }
}

/// Counts warnings and collapses repeats: the first few of each kind are
/// printed, the rest summed up as `... and N more like this` at the end.
/// With `strict`, the first warning becomes an error instead.
pub struct Warnings {
    prog: String,
    strict: bool,
    shown_per_kind: usize,
    kinds: Vec<(String, usize)>,
}

impl Warnings {
    /// A counter for `prog`; `strict` turns warnings into errors.
    pub fn new(prog: &str, strict: bool) -> Warnings {
        Warnings {
            prog: prog.to_string(),
            strict,
            shown_per_kind: 3,
            kinds: Vec::new(),
        }
    }

    /// Reports a warning of a kind (a short stable key such as `zero-area`).
    /// Returns an error under `--strict`.
    pub fn warn(&mut self, kind: &str, message: &str) -> Result<(), Failure> {
        if self.strict {
            return Err(Failure::Input(format!("{message} (--strict)")));
        }
        let idx = match self.kinds.iter().position(|(k, _)| k == kind) {
            Some(i) => i,
            None => {
                self.kinds.push((kind.to_string(), 0));
                self.kinds.len() - 1
            }
        };
        self.kinds[idx].1 += 1;
        if self.kinds[idx].1 <= self.shown_per_kind {
            let _ = writeln!(io::stderr(), "{}: warning: {message}", self.prog);
        }
        Ok(())
    }

    /// Total number of warnings reported.
    pub fn total(&self) -> usize {
        self.kinds.iter().map(|(_, n)| n).sum()
    }

    /// Prints the collapsed repeats; call once at the end of a run.
    pub fn summarize(&self) {
        for (kind, n) in &self.kinds {
            if *n > self.shown_per_kind {
                let _ = writeln!(
                    io::stderr(),
                    "{}: warning: ... and {} more like this ({kind})",
                    self.prog,
                    n - self.shown_per_kind
                );
            }
        }
    }
}

/// Parses the command line into `A`, as every program does.
///
/// `--help` and `--version` print to standard output and exit 0; a usage
/// error prints `prog: <clap's message>` and exits 2. One hidden extra:
/// `PROG --generate-man` prints the program's man page (roff) and exits 0;
/// `scripts/gen-man` uses it to keep `docs/man/` fresh, so the pages always
/// match the clap definitions.
pub fn parse_args<A: clap::Parser>() -> A {
    parse_args_from(std::env::args_os())
}

/// [`parse_args`] over given arguments (the program name first), for
/// programs that rewrite their command line first (genrad's `+s`, rtrace's
/// `-ab`).
pub fn parse_args_from<A, I, T>(args: I) -> A
where
    A: clap::Parser,
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let mut cmd = command_of::<A>();
    if args.len() == 2 && args[1] == "--generate-man" {
        match man_page(cmd) {
            Ok(page) => {
                let _ = io::stdout().write_all(&page);
                std::process::exit(0);
            }
            Err(e) => {
                let _ = writeln!(io::stderr(), "cannot render man page: {e}");
                std::process::exit(1);
            }
        }
    }
    let prog = cmd.get_name().to_string();
    let parsed = cmd
        .try_get_matches_from_mut(args)
        .and_then(|m| A::from_arg_matches(&m));
    match parsed {
        Ok(a) => a,
        Err(e) => exit_on(&prog, e.with_cmd(&cmd)),
    }
}

/// The clap command of `A`, with the workspace's version when it names none.
fn command_of<A: clap::CommandFactory>() -> clap::Command {
    let cmd = A::command();
    if cmd.get_version().is_some() {
        cmd
    } else {
        cmd.version(env!("CARGO_PKG_VERSION"))
    }
}

/// Ends the program for a clap error: help and version to stdout with 0,
/// anything else as `prog: message` on stderr with [`EXIT_USAGE`].
fn exit_on(prog: &str, e: clap::Error) -> ! {
    if !e.use_stderr() {
        e.exit();
    }
    let _ = io::stderr().write_all(usage_message(prog, &e.render().to_string()).as_bytes());
    std::process::exit(i32::from(EXIT_USAGE));
}

/// clap's `error: ...` message as `prog: ...`.
fn usage_message(prog: &str, rendered: &str) -> String {
    let body = rendered.strip_prefix("error: ").unwrap_or(rendered);
    format!("{prog}: {body}")
}

/// Renders a man page (roff) for a clap command; used by the man-page
/// generator and the freshness check in CI.
///
/// clap_mangen files the `after_help` text under EXTRA; every program's
/// after_help is its EXAMPLES, so the section is named so. EXIT STATUS and
/// SEE ALSO are the same for every program and added here, so no program
/// can forget them.
pub fn man_page(cmd: clap::Command) -> Result<Vec<u8>, io::Error> {
    let cmd = if cmd.get_version().is_some() {
        cmd
    } else {
        cmd.version(env!("CARGO_PKG_VERSION"))
    };
    let name = cmd.get_name().to_string();
    let mut out = Vec::new();
    clap_mangen::Man::new(cmd).render(&mut out)?;
    let text = String::from_utf8(out).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?;
    let text = text
        .replace(".SH EXTRA\nEXAMPLES:\n", ".SH EXAMPLES\n")
        .replace(".SH EXTRA\n", ".SH EXAMPLES\n");
    let mut page = String::with_capacity(text.len() + 1024);
    let tail = match text.find(".SH VERSION") {
        Some(i) => {
            page.push_str(&text[..i]);
            &text[i..]
        }
        None => {
            page.push_str(&text);
            ""
        }
    };
    page.push_str(".SH \"EXIT STATUS\"\n");
    page.push_str("0 on success (a closed output pipe counts as success), 1 for bad input, 2 for bad usage.\n");
    page.push_str("Diagnostics go to standard error as \\fIprog\\fR: \\fIfile\\fR:\\fIline\\fR:\\fIcol\\fR: \\fImessage\\fR.\n");
    page.push_str(".SH \"SEE ALSO\"\n");
    let see: Vec<String> = PROGRAMS
        .iter()
        .filter(|p| **p != name)
        .map(|p| format!("\\fB{p}\\fR(1)"))
        .collect();
    page.push_str(&see.join(", "));
    page.push_str(",\n\\fBoconv\\fR(1), \\fBrtrace\\fR(1), \\fBgensky\\fR(1), \\fBgendaylit\\fR(1), \\fBgenworm\\fR(1), \\fBobj2rad\\fR(1)\n");
    page.push_str(tail);
    Ok(page.into_bytes())
}

/// The toolchain's programs, for SEE ALSO.
const PROGRAMS: &[&str] = &[
    "eagle2mog",
    "obj2mog",
    "gltf2mog",
    "mogsplit",
    "mogpunch",
    "mogtri",
    "mogshare",
    "moginfo",
    "mogcheck",
    "mog2rad",
    "genrad",
    "radtrace",
    "radlib",
    "ies2lum",
    "radfalse",
    "isolux",
    "xeagle2rad",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_round_trips_through_a_shell() {
        assert_eq!(shell_quote("tree.asc"), "tree.asc");
        assert_eq!(shell_quote("-0.5"), "-0.5");
        assert_eq!(shell_quote("sin((1-t)*PI/2)*5"), "'sin((1-t)*PI/2)*5'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote(""), "''");
    }

    #[test]
    fn command_line_names_program_and_args() {
        let args = ["-o", "out file.mog", "in.mog"].map(OsString::from);
        assert_eq!(
            command_line_from("mogtri", args),
            "mogtri -o 'out file.mog' in.mog"
        );
    }

    #[test]
    fn atomic_output_never_clobbers_on_failure() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("good.mog");
        std::fs::write(&target, "old\n").unwrap();
        {
            let mut o = Output::create(Some(&target)).unwrap();
            o.write_all(b"half").unwrap();
            // dropped without finish: a failed run
        }
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old\n");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "temporary left behind"
        );
        let mut o = Output::create(Some(&target)).unwrap();
        o.write_all(b"new\n").unwrap();
        o.finish().unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new\n");
    }

    #[cfg(unix)]
    #[test]
    fn output_files_get_the_mode_a_redirection_gives() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        // std creates files as `>` does (0666 less the umask): the reference.
        let reference = dir.path().join("redirected");
        File::create(&reference).unwrap();
        let want = std::fs::metadata(&reference).unwrap().permissions().mode() & 0o777;
        let target = dir.path().join("out.mog");
        let mut o = Output::create(Some(&target)).unwrap();
        o.write_all(b"x\n").unwrap();
        o.finish().unwrap();
        let got = std::fs::metadata(&target).unwrap().permissions().mode() & 0o777;
        assert_eq!(got, want, "mode {got:o}, a redirection gives {want:o}");
        assert_ne!(got, 0o600, "the temporary's 0600 survived the rename");
        // Replacing a file keeps its mode, as `>` onto it does.
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
        let mut o = Output::create(Some(&target)).unwrap();
        o.write_all(b"y\n").unwrap();
        o.finish().unwrap();
        let kept = std::fs::metadata(&target).unwrap().permissions().mode() & 0o777;
        assert_eq!(kept, 0o640);
    }

    #[derive(clap::Parser, Debug)]
    #[command(name = "tool")]
    struct Demo {
        #[arg(long)]
        n: u32,
    }

    #[test]
    fn usage_errors_start_with_the_program_name() {
        use clap::CommandFactory;
        let mut cmd = command_of::<Demo>();
        assert_eq!(cmd.get_version(), Some(env!("CARGO_PKG_VERSION")));
        let e = cmd
            .try_get_matches_from_mut(["tool", "--n", "x"])
            .unwrap_err();
        assert!(e.use_stderr());
        let m = usage_message("tool", &e.render().to_string());
        assert!(
            m.starts_with("tool: invalid value 'x' for '--n <N>'"),
            "{m}"
        );
        let v = command_of::<Demo>()
            .try_get_matches_from(["tool", "--version"])
            .unwrap_err();
        assert!(!v.use_stderr(), "--version goes to stdout with 0");
        assert_eq!(
            v.render().to_string(),
            format!("tool {}\n", env!("CARGO_PKG_VERSION"))
        );
        let _ = Demo::command();
    }

    #[test]
    fn broken_pipe_anywhere_in_chain_is_quiet() {
        let e = anyhow::Error::new(io::Error::from(io::ErrorKind::BrokenPipe)).context("writing");
        assert!(matches!(Failure::from(e), Failure::BrokenPipe));
        let e = anyhow::anyhow!("x.mog:1:1: expected 'mog 1'");
        assert!(matches!(Failure::from(e), Failure::Input(_)));
    }

    #[test]
    fn warnings_collapse_and_strict_fails() {
        let mut w = Warnings::new("t", false);
        for _ in 0..10 {
            w.warn("zero-area", "zero-area polygon").unwrap();
        }
        assert_eq!(w.total(), 10);
        let mut s = Warnings::new("t", true);
        assert!(s.warn("k", "m").is_err());
    }
}
