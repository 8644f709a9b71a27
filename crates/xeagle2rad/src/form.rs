//! The options as the web page's form: JSON one way, validated options the
//! other. The page never validates on its own: what it sends is written as
//! an options file and read by [`crate::options::parse`], so a field shows
//! exactly the error text the file would give.

use serde_json::{json, Map, Value};

use crate::options::{self, num, Background, Options, OptionsError, ZoneKind};

/// The options as the page's form: one object per panel, `view` a list.
pub fn to_json(o: &Options) -> Value {
    let (bmin, bmax) = match o.bbox {
        Some((lo, hi)) => (json!(lo), json!(hi)),
        None => (Value::Null, Value::Null),
    };
    let (kind, rgb, skymap) = match &o.background {
        Background::Matt(rgb) => ("matt", json!(rgb), Value::Null),
        Background::SkyMap(n) => ("skymap", Value::Null, json!(n)),
    };
    json!({
        "files": {"model": o.model, "name": o.name, "materials": o.materials, "material_map": o.material_map},
        "image": {"xres": o.xres, "yres": o.yres, "exposure": o.exposure, "indirect": o.indirect},
        "daylight": {
            "use_daylight": o.use_daylight, "sun": o.sun, "use_today": o.use_today,
            "month": o.month, "day": o.day, "hour": o.hour, "minute": o.minute,
            "sky": o.sky.word(), "latitude": o.latitude, "longitude": o.longitude,
            "meridian": o.meridian, "elevation": o.elevation, "turbidity": o.turbidity
        },
        "detail": {"detail": o.detail.word(), "variability": o.variability.word(), "quality": o.quality.word(), "penumbras": o.penumbras},
        "background": {"kind": kind, "rgb": rgb, "skymap": skymap},
        "misc": {
            "zone": match o.zone { ZoneKind::Interior => "interior", ZoneKind::Exterior => "exterior" },
            "bbox_min": bmin, "bbox_max": bmax,
            "radiance_options": o.radiance_options, "conversion_options": o.conversion_options
        },
        "report": {"height": o.workplane_height, "spacing": o.grid_spacing, "bounces": o.report_bounces, "sensors": o.sensors},
        "view": o.views.iter().map(|v| json!({
            "name": v.name, "lens": v.lens.word(), "eye": v.eye, "focus": v.focus, "up": v.up,
            "xvista": v.xvista, "yvista": v.yvista
        })).collect::<Vec<_>>()
    })
}

/// A form that is not even shaped like the options (not the user's error:
/// the page's).
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeError(pub String);

fn literal(v: &Value) -> Result<Option<String>, ShapeError> {
    Ok(Some(match v {
        Value::Null => return Ok(None),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.to_string(),
            // TOML reads "2" as an integer; a float field takes both.
            (None, Some(f)) => num(f),
            _ => return Err(ShapeError(format!("number {n} out of range"))),
        },
        Value::String(s) => options::toml_string(s),
        Value::Array(items) => {
            let mut parts = Vec::new();
            for i in items {
                match literal(i)? {
                    Some(t) => parts.push(t),
                    None => return Err(ShapeError("a list holds an empty value".into())),
                }
            }
            format!("[{}]", parts.join(", "))
        }
        Value::Object(_) => return Err(ShapeError("a table inside a field".into())),
    }))
}

fn table(name: &str, fields: &Map<String, Value>, out: &mut String) -> Result<(), ShapeError> {
    out.push_str(&format!("[{name}]\n"));
    for (k, v) in fields {
        if !k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(ShapeError(format!("field name '{k}'")));
        }
        // An empty text box is a field left out: its default applies.
        if matches!(v, Value::String(s) if s.trim().is_empty())
            && k != "radiance_options"
            && k != "conversion_options"
        {
            continue;
        }
        if let Some(t) = literal(v)? {
            out.push_str(&format!("{k} = {t}\n"));
        }
    }
    out.push('\n');
    Ok(())
}

/// The form as an options file's text.
pub fn to_toml(form: &Value) -> Result<String, ShapeError> {
    let Value::Object(panels) = form else {
        return Err(ShapeError("the form is not an object".into()));
    };
    let mut out = String::new();
    for (name, v) in panels {
        match (name.as_str(), v) {
            ("view", Value::Array(views)) => {
                for view in views {
                    let Value::Object(f) = view else {
                        return Err(ShapeError("a view is not an object".into()));
                    };
                    out.push_str("[[view]]\n");
                    let mut t = String::new();
                    table("x", f, &mut t)?;
                    out.push_str(t.trim_start_matches("[x]\n"));
                }
            }
            (_, Value::Object(f)) => table(name, f, &mut out)?,
            _ => return Err(ShapeError(format!("panel '{name}' is not an object"))),
        }
    }
    Ok(out)
}

/// What the page is told of a form.
#[derive(Debug, Clone, PartialEq)]
pub enum Checked {
    /// Valid: the options, and the options file to save.
    Valid(Box<Options>, String),
    /// A field is wrong: its name and the options file's error text.
    Invalid(OptionsError),
}

/// Validates a form as the options file would be.
pub fn check(form: &Value) -> Result<Checked, ShapeError> {
    let text = to_toml(form)?;
    match options::parse(&text, crate::OPTIONS_FILE) {
        // Saved in the file's own commented layout, not the form's.
        Ok(o) => {
            let saved = o.to_toml();
            Ok(Checked::Valid(Box::new(o), saved))
        }
        Err(e) => Ok(Checked::Invalid(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_form_of_the_defaults_checks_back_to_the_defaults() {
        let o = Options::default();
        match check(&to_json(&o)).unwrap() {
            Checked::Valid(back, _) => assert_eq!(*back, o),
            Checked::Invalid(e) => panic!("{e}"),
        }
    }

    #[test]
    fn a_bad_field_gets_the_files_error_text() {
        let mut f = to_json(&Options::default());
        f["daylight"]["latitude"] = json!(95);
        let Checked::Invalid(e) = check(&f).unwrap() else {
            panic!()
        };
        assert_eq!(e.field, "daylight.latitude");
        assert_eq!(
            e.to_string(),
            "daylight.latitude: 95 is out of range, allowed -90 to 90 degrees, south negative"
        );
        f["daylight"]["latitude"] = json!("north");
        let Checked::Invalid(e) = check(&f).unwrap() else {
            panic!()
        };
        assert_eq!(
            e.to_string(),
            "daylight.latitude: expected a number, found a string"
        );
    }

    #[test]
    fn views_and_lists_survive() {
        let mut o = Options::default();
        o.views.push(options::View {
            name: "desk".into(),
            lens: options::Lens::HemFish,
            eye: [1.0, 2.0, 0.85],
            focus: [1.0, 2.0, 1.85],
            up: [0.0, 1.0, 0.0],
            xvista: 180.0,
            yvista: 180.0,
        });
        o.bbox = Some(([0.0, 0.0, 0.0], [4.0, 4.0, 3.0]));
        o.materials = vec!["a \"b\".rad".into()];
        let Checked::Valid(back, _) = check(&to_json(&o)).unwrap() else {
            panic!()
        };
        assert_eq!(*back, o);
    }

    #[test]
    fn malformed_forms_are_shape_errors() {
        assert!(check(&json!([1])).is_err());
        assert!(check(&json!({"image": 3})).is_err());
        assert!(check(&json!({"image": {"x res": 3}})).is_err());
    }
}
