//! From solar irradiance to light: luminous efficacy, illuminance, and the
//! visible watts Radiance's sky generators take.
//!
//! Chapter 3's model gives irradiance in W/m² over the whole solar
//! spectrum. Radiance counts light in its own "visible watts", where one
//! watt is 179 lm ([`WHTEFFICACY`]); `gensky -R -B` reads its numbers in
//! those units. Handing it solar W/m² unchanged (as the thesis did) makes
//! the sky 179 lm/W bright where real daylight is about 90 to 130 lm/W: the
//! tree example then reads 166 klx on open ground, above the 115 klx that
//! even the sun outside the atmosphere would give. So the irradiance is
//! turned into illuminance by a luminous efficacy model first, and the
//! illuminance into visible watts (lux / 179).
//!
//! The default model is Perez et al. (1990), the one gendaylit applies to
//! its `-W` input: efficacies of the direct normal and the diffuse
//! horizontal parts from the sky's clearness ε and brightness Δ (Perez et
//! al. 1990, with gendaylit's bins, range limits and 2 cm of precipitable
//! water). So genrad's gensky and gendaylit routes of one case carry the
//! same light and differ only by their skies' luminance distributions. A
//! fixed efficacy is the simple alternative; [`Efficacy::Thesis`] keeps the
//! thesis's unconverted numbers, to reproduce its worked examples.
//!
//! [`LUMINOUS_SOLAR_CONSTANT`] bounds every answer: no sky can light a
//! horizontal surface more than the sun outside the atmosphere would.

use crate::model::Irradiance;
use crate::sky::{self, WHTEFFICACY};

/// The luminous solar constant, lx: the sun's illuminance at the mean
/// sun-earth distance outside the atmosphere (Darula, Kittler and Gueymard
/// 2005, 133.334 klx), the bound of every horizontal illuminance.
pub const LUMINOUS_SOLAR_CONSTANT: f64 = 133_334.0;

/// The range a fixed efficacy may take, lm/W: above zero, and never beyond
/// 683 lm/W, the efficacy of light at the peak of the eye's sensitivity.
pub const FIXED_EFFICACY_RANGE: (f64, f64) = (1.0, 683.0);

/// How solar irradiance becomes light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Efficacy {
    /// Perez et al. (1990) direct and diffuse efficacies (the default).
    Perez,
    /// One efficacy (lm/W) for direct and diffuse alike.
    Fixed(f64),
    /// The thesis's command line: W/m² handed on as Radiance watts, i.e.
    /// 179 lm/W, physically too bright. For reproducing the thesis only.
    Thesis,
}

impl Efficacy {
    /// Checks a fixed efficacy is within [`FIXED_EFFICACY_RANGE`].
    pub fn check(self) -> Result<(), String> {
        if let Efficacy::Fixed(k) = self {
            let (lo, hi) = FIXED_EFFICACY_RANGE;
            if !k.is_finite() || !(lo..=hi).contains(&k) {
                return Err(format!(
                    "luminous efficacy '{}' lm/W out of range, expected {lo} to {hi}",
                    crate::model::shown(k)
                ));
            }
        }
        Ok(())
    }

    /// Its name as the sky comments and `--json` give it.
    pub fn name(self) -> &'static str {
        match self {
            Efficacy::Perez => "perez",
            Efficacy::Fixed(_) => "fixed",
            Efficacy::Thesis => "thesis",
        }
    }
}

/// The light of one evaluation: efficacies (lm/W) and illuminances (lx).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Daylight {
    /// The model used.
    pub model: Efficacy,
    /// Perez's sky clearness ε and brightness Δ (after gendaylit's range
    /// limits), when the Perez model was used on a sun above the horizon.
    pub clearness_brightness: Option<(f64, f64)>,
    /// Efficacy of the direct beam, lm/W.
    pub direct_efficacy: f64,
    /// Efficacy of the diffuse sky, lm/W.
    pub diffuse_efficacy: f64,
    /// Direct normal illuminance, lx.
    pub direct_normal: f64,
    /// Direct horizontal illuminance, lx.
    pub direct_horizontal: f64,
    /// Diffuse horizontal illuminance, lx.
    pub diffuse_horizontal: f64,
    /// Extraterrestrial horizontal illuminance, lx: the physical bound on
    /// the global horizontal value.
    pub extraterrestrial_horizontal: f64,
    /// Direct horizontal value in Radiance's visible watts (W/m², 179 lm
    /// per W): gensky's `-R`. Exactly the irradiance under `Thesis`.
    pub direct_horizontal_visible: f64,
    /// Diffuse horizontal value in Radiance's visible watts: gensky's `-B`.
    pub diffuse_horizontal_visible: f64,
}

impl Daylight {
    /// Global horizontal illuminance, lx: what an unobstructed horizontal
    /// sensor under the sky reads.
    pub fn global_horizontal(&self) -> f64 {
        self.direct_horizontal + self.diffuse_horizontal
    }

    /// True when the global horizontal illuminance is above the
    /// extraterrestrial bound (never for Perez or a fixed efficacy in
    /// range; the thesis's numbers can be).
    pub fn exceeds_bound(&self) -> bool {
        self.global_horizontal() > self.extraterrestrial_horizontal
    }
}

/// Turns the model's irradiance into light. `eccentricity` is (R0/R)² for
/// Perez's sky brightness (1 for the mean sun-earth distance).
pub fn daylight(irr: &Irradiance, eccentricity: f64, model: Efficacy) -> Daylight {
    let altitude = irr.sun.altitude;
    let sin_alt = altitude.sin().max(0.0);
    // Eq. 13 with the IES solar constant: its ratio is the sun-earth
    // distance correction of the day.
    let ecc13 = irr.extraterrestrial / crate::model::SOLAR_CONSTANT;
    let bound = LUMINOUS_SOLAR_CONSTANT * ecc13 * sin_alt;
    let (kd, kf, indices) = match model {
        Efficacy::Thesis => (WHTEFFICACY, WHTEFFICACY, None),
        Efficacy::Fixed(k) => (k, k, None),
        Efficacy::Perez if altitude > 0.0 => {
            let zenith_deg = 90.0 - altitude.to_degrees();
            let (eps, delta) = sky::perez_indices(
                zenith_deg,
                irr.direct_normal.max(0.0),
                irr.diffuse_horizontal.max(0.0),
                eccentricity,
            );
            (
                sky::direct_efficacy(eps, delta, zenith_deg),
                sky::diffuse_efficacy(eps, delta, zenith_deg),
                Some((eps, delta)),
            )
        }
        // No sun, no light: efficacies of the overcast bin at the horizon
        // would multiply zeros.
        Efficacy::Perez => (0.0, 0.0, None),
    };
    Daylight {
        model,
        clearness_brightness: indices,
        direct_efficacy: kd,
        diffuse_efficacy: kf,
        direct_normal: irr.direct_normal * kd,
        direct_horizontal: irr.direct_horizontal * kd,
        diffuse_horizontal: irr.diffuse_horizontal * kf,
        extraterrestrial_horizontal: bound,
        // k / 179 is exactly 1 for the thesis's numbers, which pass unchanged.
        direct_horizontal_visible: irr.direct_horizontal * (kd / WHTEFFICACY),
        diffuse_horizontal_visible: irr.diffuse_horizontal * (kf / WHTEFFICACY),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{irradiance_at, SunPosition};

    fn thesis_irradiance() -> Irradiance {
        // Section 4.3.2: 4 March 11:00 at Perth, T = 2.75.
        let r = crate::Request {
            turbidity: 2.75,
            ..crate::Request::perth(3, 4, 11.0)
        };
        crate::evaluate(&r).unwrap().irradiance
    }

    #[test]
    fn perez_efficacies_of_the_thesis_example() {
        let irr = thesis_irradiance();
        let d = daylight(&irr, sky::eccentricity(63.0), Efficacy::Perez);
        // A clear sky (ε in the top bin): about 100 lm/W for the beam and
        // 130 for the sky, as Perez et al. (1990) Table 4 gives.
        let (eps, _) = d.clearness_brightness.unwrap();
        assert!(eps > 6.2, "{eps}");
        assert!((95.0..110.0).contains(&d.direct_efficacy), "{d:?}");
        assert!((110.0..150.0).contains(&d.diffuse_efficacy), "{d:?}");
        let e = d.global_horizontal();
        assert!((95_000.0..105_000.0).contains(&e), "{e}");
        // 115 klx outside the atmosphere at 57.7 degrees on 4 March.
        assert!((d.extraterrestrial_horizontal - 114_900.0).abs() < 500.0);
        assert!(!d.exceeds_bound());
    }

    #[test]
    fn thesis_numbers_are_179_lm_per_watt_and_too_bright() {
        let irr = thesis_irradiance();
        let d = daylight(&irr, 1.0, Efficacy::Thesis);
        assert_eq!(d.direct_horizontal_visible, irr.direct_horizontal);
        assert_eq!(d.diffuse_horizontal_visible, irr.diffuse_horizontal);
        assert!(d.exceeds_bound(), "{d:?}");
    }

    #[test]
    fn fixed_efficacy_scales_both_parts() {
        let irr = thesis_irradiance();
        let d = daylight(&irr, 1.0, Efficacy::Fixed(110.0));
        assert_eq!(d.direct_horizontal, irr.direct_horizontal * 110.0);
        assert_eq!(d.diffuse_horizontal, irr.diffuse_horizontal * 110.0);
        assert!(Efficacy::Fixed(0.0).check().is_err());
        assert!(Efficacy::Fixed(700.0).check().is_err());
        assert!(Efficacy::Fixed(f64::NAN).check().is_err());
        assert!(Efficacy::Fixed(93.0).check().is_ok());
    }

    #[test]
    fn no_sun_no_light() {
        let irr = irradiance_at(
            SunPosition {
                altitude: -0.1,
                azimuth: 0.0,
            },
            Some(80.0),
            0.0,
            3.0,
            true,
        );
        let d = daylight(&irr, 1.0, Efficacy::Perez);
        assert_eq!(d.global_horizontal(), 0.0);
        assert_eq!(d.extraterrestrial_horizontal, 0.0);
    }
}
