//! Converts a Radiance picture to PNG with either operator, to look at
//! pictures from any renderer: `hdr2png IN.hdr OUT.png [human|E]`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        return Err("usage: hdr2png IN.hdr OUT.png [human|EXPOSURE]".into());
    }
    let f = std::io::BufReader::new(std::fs::File::open(&args[1])?);
    let (img, h) = radimage::hdr::read(f, &args[1])?;
    let op = match args.get(3).map(String::as_str) {
        Some("human") => radimage::tone::Operator::HUMAN,
        Some(e) => radimage::tone::Operator::Exposure(radimage::tone::parse_exposure(e)),
        None => radimage::tone::Operator::Exposure(None),
    };
    let png = radimage::tone::encode_png(&img, h.exposure.unwrap_or(1.0), op)?;
    std::fs::write(&args[2], png)?;
    Ok(())
}
