//! Named Linke turbidities: Table 3-1 (Kittler 1982a, by site and climate)
//! and Table 3-2 (Kittler 1981b, by cloud type and cover).
//!
//! `-t` takes a number or one of these names, so a user who knows the sky
//! but not its turbidity can say so. Table 3-1's six columns run from the
//! driest desert to the most humid tropical climate; the thesis groups them
//! as two desert, three temperate and one tropical column, and the names
//! follow that grouping. Table 3-2's first group (cirrus, cirrostratus and
//! cirrocumulus) and cumulus/cumulonimbus share one entry each per cover,
//! as the table does; cover is in tenths of the sky.

/// One named turbidity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset {
    /// The name `-t` accepts.
    pub name: &'static str,
    /// Linke turbidity.
    pub turbidity: f64,
    /// Whether the table gives it for a sky without sunshine (Table 3-2).
    pub cloudy: bool,
    /// What it describes, for `--list-presets`.
    pub description: &'static str,
}

const fn p(name: &'static str, turbidity: f64, cloudy: bool, description: &'static str) -> Preset {
    Preset {
        name,
        turbidity,
        cloudy,
        description,
    }
}

/// Table 3-1 then Table 3-2, in the thesis's order.
pub const PRESETS: &[Preset] = &[
    p(
        "rural-desert-dry",
        2.5,
        false,
        "Table 3-1 rural, desert climate (first column)",
    ),
    p(
        "rural-desert",
        2.8,
        false,
        "Table 3-1 rural, desert climate (second column)",
    ),
    p(
        "rural-temperate-dry",
        3.1,
        false,
        "Table 3-1 rural, temperate climate (first column)",
    ),
    p(
        "rural-temperate",
        3.2,
        false,
        "Table 3-1 rural, temperate climate (second column)",
    ),
    p(
        "rural-temperate-humid",
        3.3,
        false,
        "Table 3-1 rural, temperate climate (third column)",
    ),
    p(
        "rural-tropical",
        3.4,
        false,
        "Table 3-1 rural, tropical climate",
    ),
    p(
        "urban-desert-dry",
        3.3,
        false,
        "Table 3-1 urban, desert climate (first column)",
    ),
    p(
        "urban-desert",
        3.6,
        false,
        "Table 3-1 urban, desert climate (second column)",
    ),
    p(
        "urban-temperate-dry",
        3.9,
        false,
        "Table 3-1 urban, temperate climate (first column)",
    ),
    p(
        "urban-temperate",
        4.0,
        false,
        "Table 3-1 urban, temperate climate (second column)",
    ),
    p(
        "urban-temperate-humid",
        4.1,
        false,
        "Table 3-1 urban, temperate climate (third column)",
    ),
    p(
        "urban-tropical",
        4.3,
        false,
        "Table 3-1 urban, tropical climate",
    ),
    p(
        "industrial-desert-dry",
        4.9,
        false,
        "Table 3-1 industrial, desert climate (first column)",
    ),
    p(
        "industrial-desert",
        5.2,
        false,
        "Table 3-1 industrial, desert climate (second column)",
    ),
    p(
        "industrial-temperate-dry",
        5.6,
        false,
        "Table 3-1 industrial, temperate climate (first column)",
    ),
    p(
        "industrial-temperate",
        5.7,
        false,
        "Table 3-1 industrial, temperate climate (second column)",
    ),
    p(
        "industrial-temperate-humid",
        5.8,
        false,
        "Table 3-1 industrial, temperate climate (third column)",
    ),
    p(
        "industrial-tropical",
        6.0,
        false,
        "Table 3-1 industrial, tropical climate",
    ),
    p(
        "cirrus:1-4",
        6.5,
        true,
        "Table 3-2 cirrus, cirrostratus, cirrocumulus, cover 1-4 (St 0)",
    ),
    p(
        "cirrus:4-6",
        7.6,
        true,
        "Table 3-2 cirrus, cirrostratus, cirrocumulus, cover 4-6 (St -1)",
    ),
    p(
        "cirrus:6-9",
        8.7,
        true,
        "Table 3-2 cirrus, cirrostratus, cirrocumulus, cover 6-9 (St -2)",
    ),
    p(
        "cirrus:9-10",
        10.9,
        true,
        "Table 3-2 cirrus, cirrostratus, cirrocumulus, cover 9-10 (St -4)",
    ),
    p(
        "altocumulus:1-4",
        -1.2,
        true,
        "Table 3-2 altocumulus, cover 1-4 (St 7)",
    ),
    p(
        "altocumulus:4-6",
        1.0,
        true,
        "Table 3-2 altocumulus, cover 4-6 (St 5)",
    ),
    p(
        "altocumulus:6-9",
        2.65,
        true,
        "Table 3-2 altocumulus, cover 6-9 (St 3.5)",
    ),
    p(
        "altocumulus:9-10",
        3.75,
        true,
        "Table 3-2 altocumulus, cover 9-10 (St 2.5)",
    ),
    p(
        "stratocumulus:1-4",
        -3.4,
        true,
        "Table 3-2 stratocumulus, cover 1-4 (St 9)",
    ),
    p(
        "stratocumulus:4-6",
        -1.2,
        true,
        "Table 3-2 stratocumulus, cover 4-6 (St 7)",
    ),
    p(
        "stratocumulus:6-9",
        1.0,
        true,
        "Table 3-2 stratocumulus, cover 6-9 (St 5)",
    ),
    p(
        "stratocumulus:9-10",
        1.0,
        true,
        "Table 3-2 stratocumulus, cover 9-10 (St 5)",
    ),
    p(
        "cumulus:1-4",
        -1.75,
        true,
        "Table 3-2 cumulus, cumulonimbus, cover 1-4 (St 7.5)",
    ),
    p(
        "cumulus:4-6",
        -1.2,
        true,
        "Table 3-2 cumulus, cumulonimbus, cover 4-6 (St 7)",
    ),
    p(
        "cumulus:6-9",
        -1.2,
        true,
        "Table 3-2 cumulus, cumulonimbus, cover 6-9 (St 7)",
    ),
    p(
        "cumulus:9-10",
        -1.2,
        true,
        "Table 3-2 cumulus, cumulonimbus, cover 9-10 (St 7)",
    ),
    p(
        "altostratus:9-10",
        6.5,
        true,
        "Table 3-2 altostratus, cover 9-10 (St 0)",
    ),
    p(
        "nimbostratus:9-10",
        -2.3,
        true,
        "Table 3-2 nimbostratus, cover 9-10 (St 8)",
    ),
    p(
        "stratus:9-10",
        -4.5,
        true,
        "Table 3-2 stratus, cover 9-10 (St 10, the CIE overcast sky)",
    ),
];

/// Looks a preset up by name (case-insensitive).
pub fn preset(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name.eq_ignore_ascii_case(name))
}

/// A turbidity from `-t`: a number, or a preset name.
pub fn parse_turbidity(s: &str) -> Result<f64, String> {
    if let Ok(v) = s.parse::<f64>() {
        if v.is_finite() {
            return Ok(v);
        }
    }
    preset(s).map(|p| p.turbidity).ok_or_else(|| {
        format!("turbidity '{s}' is neither a number nor a preset, expected e.g. 3.1 or 'rural-temperate-dry' (see --list-presets)")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_as_printed() {
        // Spot checks against the thesis's two tables.
        assert_eq!(preset("rural-temperate-dry").unwrap().turbidity, 3.1);
        assert_eq!(preset("Industrial-Tropical").unwrap().turbidity, 6.0);
        assert_eq!(preset("stratus:9-10").unwrap().turbidity, -4.5);
        assert_eq!(preset("altocumulus:6-9").unwrap().turbidity, 2.65);
        assert_eq!(preset("cirrus:9-10").unwrap().turbidity, 10.9);
        assert_eq!(PRESETS.iter().filter(|p| !p.cloudy).count(), 18);
        assert_eq!(PRESETS.iter().filter(|p| p.cloudy).count(), 19);
        let mut names: Vec<_> = PRESETS.iter().map(|p| p.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), PRESETS.len(), "preset names are unique");
    }

    #[test]
    fn parse() {
        assert_eq!(parse_turbidity("-4.5"), Ok(-4.5));
        assert_eq!(parse_turbidity("rural-tropical"), Ok(3.4));
        let e = parse_turbidity("foggy").unwrap_err();
        assert!(e.contains("'foggy'"), "{e}");
        assert!(parse_turbidity("nan").is_err());
    }
}
