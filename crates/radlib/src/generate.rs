//! Every generated file of the library, as bytes: each picture of the
//! index made from its recipe, and each bump picture's texdata files made
//! from the picture as written (so the data hold exactly the picture's
//! RGBE values). `radlib generate` writes them; a test holds the
//! committed files to them.

use crate::error::Error;
use crate::index::PictureUse;
use crate::picture;
use crate::resolve::Library;

/// (path relative to the library root, contents), sorted by path.
pub fn library_files(lib: &Library) -> Result<Vec<(String, Vec<u8>)>, Error> {
    let mut out = Vec::new();
    for p in lib.index.pictures.values() {
        let Some(im) = picture::generate(&p.recipe) else {
            return Err(Error::invalid(
                &p.loc,
                &p.name,
                format!(
                    "recipe '{}' is not known, expected one of {}",
                    p.recipe,
                    picture::RECIPES.join(", ")
                ),
            ));
        };
        let bytes = im.to_hdr()?;
        if p.usage == PictureUse::Bump {
            let decoded = radcal::picture::parse_hdr(&bytes, &p.file).map_err(|e| Error::File {
                loc: crate::Loc::file(&p.file),
                message: e.to_string(),
            })?;
            let [u, v] = picture::texdata_files(&decoded)?;
            out.push((p.data[0].clone(), u.into_bytes()));
            out.push((p.data[1].clone(), v.into_bytes()));
        }
        out.push((p.file.clone(), bytes));
    }
    out.sort();
    Ok(out)
}
