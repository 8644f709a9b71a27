//! Draws a speed-against-accuracy chart (made-up numbers) to the file named
//! on the command line: `cargo run -p chart --example speed -- out.svg`.

use chart::{Axis, Chart, Colour, Format, Marker, Series};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "speed.png".into());
    let radpict = vec![(2.0, 9.0), (8.0, 4.1), (30.0, 1.9), (120.0, 0.8)];
    let rpict = vec![(3.0, 12.0), (15.0, 5.0), (60.0, 2.6), (240.0, 1.1)];
    let c = Chart::new("Block RMS error against CPU time")
        .x(Axis::new("CPU time", "s").log())
        .y(Axis::new("block RMS error", "%").log())
        .series(
            Series::line("radpict", radpict)
                .colour(Colour::BLUE)
                .marker(Marker::Circle),
        )
        .series(
            Series::line("rpict", rpict)
                .colour(Colour::ORANGE)
                .marker(Marker::Square),
        )
        .series(
            Series::line("2 % goal", vec![(1.0, 2.0), (1000.0, 2.0)])
                .colour(Colour::GREY)
                .stroke(chart::Stroke::Dashed)
                .width(1),
        )
        .legend(true);
    let bytes = c.render(Format::from_path(path.as_ref()), (800, 500))?;
    std::fs::write(&path, bytes)?;
    Ok(())
}
