//! The thesis's `texpict` (5.3.1) for real Radiance, which has none: a
//! picture's red and green channels perturb the normal (0.5 is none),
//! with the thesis's four real arguments, written as the equivalent
//! `texdata` and its two data files.
//!
//! ```text
//! void texpict water_bump                 void texdata water_bump
//! 5 red grn blue water.hdr texpict.cal    9 rl_bx rl_by rl_bz water_bump-u.dat water_bump-v.dat
//! 0                              ==>        water_bump-u.dat radlib.cal rl_ty rl_tx
//! 4 1 0.5 0.5 0.75                        0
//!                                         7 0.5 0.5 1 1 0.75 128 128
//! ```
//!
//! The arguments are the thesis's: A1 the tile's height / width, A2 the
//! x scale (the tile's width on the surface), A3 the y scale (its height;
//! A2 when absent), A4 the multiplier (1 when absent). Radiance pictures
//! carry their own aspect, so A1 must agree with the picture's to 1 %.
//! The mapping follows the surface (radlib.cal), as the thesis's did.

use crate::error::{Error, Loc};
use crate::picture::texdata_files;
use crate::resolve::{picture_extent, Def, ORIENT_CAL};
use std::path::Path;

/// A texdata equivalent of a texpict: the primitive and its two data
/// files (name, text), red then green.
#[derive(Debug, Clone, PartialEq)]
pub struct Texdata {
    /// The texdata primitive.
    pub def: Def,
    /// The data files: (file name as the primitive names it, contents).
    pub data: [(String, String); 2],
}

/// Builds the texdata of a texpict: `picture` is the picture file
/// (Radiance HDR, PNG or JPEG, as `colorpict` reads), `args` the texpict's real arguments (1 to 4), `data_prefix`
/// the path the data files get (`DIR/ID` gives `DIR/ID-u.dat`).
pub fn texpict(
    modifier: &str,
    id: &str,
    picture: &Path,
    args: &[f64],
    data_prefix: &str,
) -> Result<Texdata, Error> {
    let name = &picture.display().to_string();
    let bad = |m: String| Error::Invalid {
        loc: Loc::file(name),
        entry: id.to_string(),
        message: m,
    };
    if args.is_empty() || args.len() > 4 || args.iter().any(|a| !a.is_finite()) {
        return Err(bad(format!(
            "texpict takes 1 to 4 real arguments (aspect, x scale, y scale, multiplier), found {}",
            args.len()
        )));
    }
    let aspect = args[0];
    let xs = args.get(1).copied().unwrap_or(1.0);
    let ys = args.get(2).copied().unwrap_or(xs);
    let mult = args.get(3).copied().unwrap_or(1.0);
    if aspect <= 0.0 || xs <= 0.0 || ys <= 0.0 || mult <= 0.0 {
        return Err(bad("texpict arguments must be positive".into()));
    }
    let pict = radcal::picture::read_picture(picture).map_err(|e| Error::File {
        loc: Loc::file(name),
        message: e.to_string(),
    })?;
    if pict.dims.len() != 2 {
        return Err(bad("not a picture".into()));
    }
    let (h, w) = (pict.dims[0].ne, pict.dims[1].ne);
    let own = h as f64 / w as f64;
    if (own - aspect).abs() > 0.01 * aspect.max(own) {
        return Err(bad(format!(
            "tile aspect {aspect} does not match the picture's height / width {own}"
        )));
    }
    let [u, v] = texdata_files(&pict)?;
    let (xe, ye) = picture_extent(w, h);
    let (fu, fv) = (
        format!("{data_prefix}-u.dat"),
        format!("{data_prefix}-v.dat"),
    );
    let def = Def {
        modifier: modifier.to_string(),
        rtype: "texdata".into(),
        id: id.to_string(),
        sargs: vec![
            "rl_bx".into(),
            "rl_by".into(),
            "rl_bz".into(),
            fu.clone(),
            fv.clone(),
            fu.clone(),
            ORIENT_CAL.into(),
            "rl_ty".into(),
            "rl_tx".into(),
        ],
        rargs: vec![xs, ys, xe, ye, mult, w as f64, h as f64],
    };
    Ok(Texdata {
        def,
        data: [(fu, u), (fv, v)],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texpict_becomes_texdata() {
        let im = crate::picture::generate("water-bump").unwrap();
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("water.hdr");
        std::fs::write(&f, im.to_hdr().unwrap()).unwrap();
        let t = texpict("void", "water", &f, &[1.0, 0.5, 0.5, 0.75], "bumps/water").unwrap();
        assert_eq!(t.def.to_text(), "void texdata water\n9 rl_bx rl_by rl_bz bumps/water-u.dat bumps/water-v.dat bumps/water-u.dat radlib.cal rl_ty rl_tx\n0\n7 0.5 0.5 1 1 0.75 128 128\n");
        assert_eq!(t.data[0].0, "bumps/water-u.dat");
        assert!(t.data[1].1.starts_with("2\n0.00390625 1.00390625 129\n"));
        let e = texpict("void", "w", &f, &[0.5, 1.0], "w").unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "{}: material 'w': tile aspect 0.5 does not match the picture's height / width 1",
                f.display()
            )
        );
    }
}
