//! Illuminance read off a hemispherical fisheye picture.
//!
//! A `-vth` lens is the orthographic projection of the unit hemisphere onto
//! the picture plane, and the projected area of a patch of directions is
//! exactly its solid angle times the cosine to the view direction. So the
//! irradiance on a plane facing `-vd`, the sum of L cos(theta) d(omega) over
//! the pixels, is the sum of the pixels' radiance times their area in the
//! projection plane: a plain sum over the disc, no per-pixel weights.

use crate::view::{Camera, Lens};
use radimage::Image;

/// Why a picture cannot give an illuminance.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FisheyeError {
    /// Only the hemispherical lens (`-vth`) projects with the cosine.
    NotHemispherical,
    /// The picture's size is not the one the camera was set up for.
    Size,
}

impl std::fmt::Display for FisheyeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FisheyeError::NotHemispherical => {
                "illuminance needs a hemispherical fisheye picture (-vth)"
            }
            FisheyeError::Size => "the picture is empty",
        })
    }
}

impl std::error::Error for FisheyeError {}

/// Irradiance (RGB, W/m2) on the plane at `-vp` facing `-vd`, from a
/// radiance picture taken with a hemispherical fisheye. Pixels whose centre
/// lies outside the disc count zero. Take [`radimage::luminance`]
/// of the result, or use [`illuminance`], for lux.
pub fn irradiance(img: &Image, cam: &Camera) -> Result<[f64; 3], FisheyeError> {
    if cam.view.lens != Lens::Hemispherical {
        return Err(FisheyeError::NotHemispherical);
    }
    if img.width == 0 || img.height == 0 {
        return Err(FisheyeError::Size);
    }
    let v = &cam.view;
    // the picture spans 2 sin(vh/2) by 2 sin(vv/2) of the projection plane
    let hw = 2.0 * (v.vh.to_radians() / 2.0).sin();
    let vw = 2.0 * (v.vv.to_radians() / 2.0).sin();
    let da = hw / img.width as f64 * vw / img.height as f64;
    let mut e = [0.0f64; 3];
    for row in 0..img.height {
        for col in 0..img.width {
            let x = (col as f64 + 0.5) / img.width as f64;
            let y = 1.0 - (row as f64 + 0.5) / img.height as f64;
            if cam.ray(x, y).is_none() {
                continue;
            }
            let p = img.get(col, row);
            for c in 0..3 {
                e[c] += p[c] as f64 * da;
            }
        }
    }
    Ok(e)
}

/// Illuminance in lux (179 lm/W, Radiance's RGB weights) from a
/// hemispherical fisheye radiance picture; see [`irradiance`].
pub fn illuminance(img: &Image, cam: &Camera) -> Result<f64, FisheyeError> {
    let e = irradiance(img, cam)?;
    Ok(radimage::luminance([e[0] as f32, e[1] as f32, e[2] as f32]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::View;

    #[test]
    fn a_uniform_sky_gives_pi_l() {
        // L = 1 everywhere: E = pi L; the disc's pixel sum converges to pi
        let cam = View::parse("-vth -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180")
            .unwrap()
            .setup()
            .unwrap();
        let mut img = Image::new(400, 400);
        img.pixels.iter_mut().for_each(|p| *p = [1.0; 3]);
        let e = irradiance(&img, &cam).unwrap();
        assert!((e[0] / std::f64::consts::PI - 1.0).abs() < 2e-3, "{e:?}");
        assert!((illuminance(&img, &cam).unwrap() - 179.0 * e[0]).abs() < 1e-3 * e[0] * 179.0);
    }

    #[test]
    fn a_tilted_cap_gives_its_form_factor() {
        // L = 1 on the directions within 30 degrees of a direction 40 degrees
        // off the axis (entirely above the plane): E = pi sin^2(30) cos(40)
        let cam = View::parse("-vth -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180")
            .unwrap()
            .setup()
            .unwrap();
        let n = 800;
        let axis = glam::DVec3::new(40f64.to_radians().sin(), 0.0, 40f64.to_radians().cos());
        let mut img = Image::new(n, n);
        for row in 0..n {
            for col in 0..n {
                let x = (col as f64 + 0.5) / n as f64;
                let y = 1.0 - (row as f64 + 0.5) / n as f64;
                if let Some(r) = cam.ray(x, y) {
                    if r.dir.dot(axis) > 30f64.to_radians().cos() {
                        img.set(col, row, [1.0; 3]);
                    }
                }
            }
        }
        let e = irradiance(&img, &cam).unwrap()[0];
        let want = std::f64::consts::PI * 0.25 * 40f64.to_radians().cos();
        assert!((e / want - 1.0).abs() < 5e-3, "{e} {want}");
    }

    #[test]
    fn other_lenses_are_refused() {
        let cam = View::default().setup().unwrap();
        assert_eq!(
            irradiance(&Image::new(2, 2), &cam),
            Err(FisheyeError::NotHemispherical)
        );
    }
}
