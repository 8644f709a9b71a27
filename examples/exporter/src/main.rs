//! Prints the illuminance at the centre of a room with a window, computed
//! entirely in memory (see the library's documentation for the stages).
//! An example needs no command line: it takes none, beyond `--help` and the
//! hidden `--generate-man` every program of the workspace answers.

const MAN: &str = r#".TH exporter 1 "" "exporter 0.1.0"
.SH NAME
exporter \- the toolchain as a library: a room lit by a genrad sky, in memory
.SH SYNOPSIS
\fBexporter\fR
.SH DESCRIPTION
Builds a 4 x 4 x 3 m room with a 2 x 2 m south window as MOG records, punches,
triangulates and shares them, converts them to Radiance primitives, adds a
genrad sky (Perth, 4 March, 11:00) and prints the illuminance at the room's
centre, 0.85 m up, from the bundled renderer (-ab 2 -ad 256), in lux: all in
memory, without text or a process. Its test checks the number equals the same
scene through mogpunch | mogtri | mogshare | mog2rad, genrad and radtrace to
the last bit. Read examples/exporter/src/lib.rs.
.SH "EXIT STATUS"
0 on success, 1 when a stage fails.
.SH "SEE ALSO"
\fBmogpunch\fR(1), \fBmogtri\fR(1), \fBmogshare\fR(1), \fBmog2rad\fR(1), \fBgenrad\fR(1), \fBradtrace\fR(1)
"#;

fn main() -> std::process::ExitCode {
    match std::env::args().nth(1).as_deref() {
        Some("--generate-man") => {
            print!("{MAN}");
            return std::process::ExitCode::SUCCESS;
        }
        Some("-h" | "--help") => {
            println!("exporter: prints the illuminance at the centre of a room made in memory (no arguments)");
            return std::process::ExitCode::SUCCESS;
        }
        Some(other) => {
            eprintln!("exporter: unexpected argument '{other}'; expected none");
            return std::process::ExitCode::from(2);
        }
        None => {}
    }
    match exporter::centre_illuminance(&exporter::Settings::default()) {
        Ok(lux) => {
            let (o, _) = exporter::SENSOR;
            println!(
                "illuminance at {} {} {} m, facing up: {} lux",
                o[0],
                o[1],
                o[2],
                radscene::format_real(lux)
            );
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("exporter: {e}");
            std::process::ExitCode::from(1)
        }
    }
}
