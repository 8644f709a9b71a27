//! Prints the illuminance at the centre of a room with a window, computed
//! entirely in memory (see the library's documentation for the stages).

fn main() -> std::process::ExitCode {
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
