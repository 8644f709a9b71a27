//! Light in the right units: every sky genrad writes, by either route,
//! stays below the sun outside the atmosphere, and the gensky and gendaylit
//! routes of one case carry the same light.
//!
//! A sky's horizontal illuminance here is what an unobstructed horizontal
//! sensor under it reads: the sun's disc (its radiance times its solid
//! angle times the sine of its altitude) plus the sky dome integrated over
//! the upper hemisphere, both in lux (Radiance visible watts times 179).

use genrad::light::Efficacy;
use genrad::model::Site;
use genrad::sky::{self, PerezUnits, Sky, WHTEFFICACY};
use genrad::{evaluate, sky_for, Generator, Request, SkyType, Timing};
use std::f64::consts::PI;

/// Sun and dome on a horizontal surface, in the sky's own units.
fn horizontal(s: &Sky, res: sky::Resolution) -> (f64, f64) {
    let sun = s.solar_radiance.map_or(0.0, |r| {
        let half = (s.sun_angle / 2.0).to_radians();
        r * 2.0 * PI * (1.0 - half.cos()) * s.sun_dir[2].max(0.0)
    });
    (sun, sky::horizontal_irradiance(&s.function, res))
}

/// The same in lux, for the routes whose skies are light.
fn lux(req: &Request, s: &Sky, res: sky::Resolution) -> f64 {
    let (sun, dome) = horizontal(s, res);
    let k = match req.generator {
        Generator::Gendaylit(PerezUnits::Luminance) => 1.0,
        _ => WHTEFFICACY,
    };
    k * (sun + dome)
}

fn case(month: u32, day: u32, hour: f64, lat: f64, t: f64, sky: SkyType, g: Generator) -> Request {
    let mut r = Request::perth(month, day, hour);
    r.site = Site {
        latitude: lat,
        longitude: 0.0,
        meridian: 0.0,
        height: 0.0,
    };
    r.turbidity = t;
    r.sky = sky;
    r.generator = g;
    r
}

#[test]
fn no_sky_is_brighter_than_the_sun_outside_the_atmosphere() {
    // Latitudes pole to pole, the solstices and equinoxes, morning to noon,
    // the cleanest and haziest turbidities, every route that makes light.
    let gensky_types = [
        (SkyType::Sunny, 1.0),
        (SkyType::Sunny, 2.75),
        (SkyType::Sunny, 10.0),
        (SkyType::IntermediateSun, 1.0),
        (SkyType::IntermediateSun, 6.0),
        (SkyType::ClearNoSun, 1.0),
        (SkyType::Intermediate, 4.0),
        (SkyType::Overcast, -4.5),
        (SkyType::Overcast, 10.0),
        (SkyType::Uniform, 10.0),
    ];
    let daylit_types = [
        (SkyType::Sunny, 1.0),
        (SkyType::Sunny, 2.75),
        (SkyType::Sunny, 10.0),
        (SkyType::ClearNoSun, 1.0),
        (SkyType::Overcast, -4.5),
        (SkyType::Overcast, 10.0),
    ];
    let mut routes: Vec<(SkyType, f64, Generator)> = gensky_types
        .iter()
        .map(|&(s, t)| (s, t, Generator::Gensky))
        .collect();
    for u in [PerezUnits::Visible, PerezUnits::Luminance] {
        routes.extend(
            daylit_types
                .iter()
                .map(|&(s, t)| (s, t, Generator::Gendaylit(u))),
        );
    }
    let (mut n, mut worst_model, mut worst_sky) = (0, 0.0f64, 0.0f64);
    for lat in [-90.0, -60.0, -31.95, 0.0, 23.44, 51.5, 78.0] {
        for (m, d) in [(1, 3), (3, 20), (6, 21), (9, 23), (12, 21)] {
            for hour in [7.0, 9.5, 12.0] {
                for &(sky_type, t, g) in &routes {
                    let req = case(m, d, hour, lat, t, sky_type, g);
                    let ev = evaluate(&req).unwrap();
                    let l = &ev.light;
                    let bound = l.extraterrestrial_horizontal;
                    if bound <= 0.0 {
                        assert_eq!(l.global_horizontal(), 0.0, "{req:?}");
                        continue;
                    }
                    n += 1;
                    worst_model = worst_model.max(l.global_horizontal() / bound);
                    let s = sky_for(&req, &ev).unwrap();
                    let e = lux(&req, &s, (60, 240));
                    worst_sky = worst_sky.max(e / bound);
                    assert!(
                        e <= bound && l.global_horizontal() <= bound,
                        "{req:?}: sky {e:.0} lux, model {:.0} lux, bound {bound:.0} lux",
                        l.global_horizontal()
                    );
                }
            }
        }
    }
    eprintln!(
        "{n} skies: model at most {:.3}, emitted sky at most {:.3} of the extraterrestrial bound",
        worst_model, worst_sky
    );
    assert!(n > 1000, "{n} skies with the sun up");
    // The cleanest air (T = 1, sea level, sun near the zenith) comes
    // within 1 to 2 % of the bound; nothing passes it.
    assert!(worst_model > 0.97 && worst_model <= 1.0, "{worst_model}");
}

#[test]
fn the_thesis_numbers_are_too_bright_and_perez_is_not() {
    let mut req = Request::perth(3, 4, 11.0);
    req.turbidity = 2.75;
    let ev = evaluate(&req).unwrap();
    let perez = lux(&req, &sky_for(&req, &ev).unwrap(), sky::FINE);
    req.efficacy = Efficacy::Thesis;
    let ev_t = evaluate(&req).unwrap();
    let thesis = lux(&req, &sky_for(&req, &ev_t).unwrap(), sky::FINE);
    let bound = ev.light.extraterrestrial_horizontal;
    // The figures: 114.6 klx bound, 169 klx unconverted, 100.7 klx
    // through Perez's efficacy (gendaylit's route reads the same).
    assert!((bound - 114_618.0).abs() < 1.0, "{bound}");
    assert!((thesis - 168_850.0).abs() < 200.0, "{thesis}");
    assert!(thesis > bound);
    assert!((perez - 100_690.0).abs() < 100.0, "{perez}");
    assert!(
        (perez / ev.light.global_horizontal() - 1.0).abs() < 0.001,
        "{perez} vs {}",
        ev.light.global_horizontal()
    );
}

#[test]
fn a_fixed_efficacy_above_the_bound_is_an_error() {
    let mut req = Request::perth(1, 1, 12.0);
    req.site.latitude = -23.0;
    req.turbidity = 1.0;
    req.efficacy = Efficacy::Fixed(160.0);
    let e = evaluate(&req).unwrap_err();
    assert!(e.to_string().contains("above the"), "{e}");
    req.efficacy = Efficacy::Fixed(100.0);
    assert!(evaluate(&req).is_ok());
}

/// The gensky and gendaylit routes of one genrad case: the same light by
/// construction (one efficacy model, applied by genrad for gensky and by
/// gendaylit itself), so their horizontal illuminance differs only by how
/// each sky normalises its dome: gensky's polynomial fit and gendaylit's
/// 145-point sum (see `hemisphere_closure` in extremes.rs). On the skies
/// below (clear, hazy and overcast, sun from 15 to 75 degrees) the two
/// routes agree within 0.65 % (asserted: 1 %), and each comes within 1.1 %
/// of the model's global horizontal illuminance (asserted: 1.5 %).
#[test]
fn gensky_and_gendaylit_routes_carry_the_same_light() {
    let visible = Generator::Gendaylit(PerezUnits::Visible);
    let (mut worst_pair, mut worst_model) = (0.0f64, 0.0f64);
    for (sky_type, t) in [
        (SkyType::Sunny, 2.75),
        (SkyType::Sunny, 6.0),
        (SkyType::ClearNoSun, 3.0),
        (SkyType::Overcast, -4.5),
        (SkyType::Overcast, 5.0),
    ] {
        for alt in [15.0, 35.0, 57.7, 75.0] {
            let mut a = case(3, 4, 12.0, -31.95, t, sky_type, Generator::Gensky);
            a.timing = Timing::Angles {
                altitude: alt,
                azimuth: -40.0,
                date: Some((3, 4)),
            };
            let b = Request {
                generator: visible,
                ..a.clone()
            };
            let (ea, eb) = (evaluate(&a).unwrap(), evaluate(&b).unwrap());
            assert_eq!(ea.light, eb.light, "one model for both routes");
            let la = lux(&a, &sky_for(&a, &ea).unwrap(), sky::FINE);
            let lb = lux(&b, &sky_for(&b, &eb).unwrap(), sky::FINE);
            let model = ea.light.global_horizontal();
            worst_pair = worst_pair.max((la / lb - 1.0).abs());
            worst_model = worst_model
                .max((la / model - 1.0).abs())
                .max((lb / model - 1.0).abs());
        }
    }
    eprintln!(
        "gensky vs gendaylit route: {:.4}; either vs the model: {:.4}",
        worst_pair, worst_model
    );
    assert!(worst_pair < 0.01, "routes differ by {worst_pair}");
    assert!(
        worst_model < 0.015,
        "a route differs from the model by {worst_model}"
    );
}
