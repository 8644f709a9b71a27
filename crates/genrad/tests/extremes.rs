//! Extremes of date, place and sky, the hemisphere closure of every sky
//! type, and a property sweep of the whole model.

use genrad::model::{self, Site, SunPosition};
use genrad::sky::{self, PerezUnits};
use genrad::{evaluate, Generator, Request, SkyType, Timing};
use proptest::prelude::*;

fn angles(alt: f64, az: f64, t: f64, sky: SkyType, generator: Generator) -> Request {
    let mut r = Request::perth(1, 1, 12.0);
    r.timing = Timing::Angles {
        altitude: alt,
        azimuth: az,
        date: Some((3, 4)),
    };
    r.turbidity = t;
    r.sky = sky;
    r.generator = generator;
    r
}

#[test]
fn hemisphere_closure() {
    let visible = Generator::Gendaylit(PerezUnits::Visible);
    // Worst |integrated / asked - 1| of: gensky clear and intermediate,
    // gensky overcast and uniform, gendaylit, and every sky with --exact-norm.
    let mut worst = [0.0f64; 4];
    for alt in [5.0, 15.0, 30.0, 60.0, 85.0] {
        for az in [-120.0, 45.0] {
            let cases = [
                (0, angles(alt, az, 3.1, SkyType::Sunny, Generator::Gensky)),
                (
                    0,
                    angles(alt, az, 3.1, SkyType::IntermediateSun, Generator::Gensky),
                ),
                (
                    1,
                    angles(alt, az, -1.2, SkyType::Overcast, Generator::Gensky),
                ),
                (
                    1,
                    angles(alt, az, -1.2, SkyType::Uniform, Generator::Gensky),
                ),
                (2, angles(alt, az, 3.1, SkyType::Sunny, visible)),
                (2, angles(alt, az, -1.2, SkyType::Overcast, visible)),
                (
                    2,
                    angles(
                        alt,
                        az,
                        5.0,
                        SkyType::ClearNoSun,
                        Generator::Gendaylit(PerezUnits::Solar),
                    ),
                ),
            ];
            for (kind, mut req) in cases {
                let ev = evaluate(&req).unwrap();
                let (text, c) = genrad::emit(&req, &ev, false).unwrap();
                assert!(
                    text.contains("# hemisphere check: horizontal diffuse"),
                    "{text}"
                );
                worst[kind] = worst[kind].max(c.error().abs());
                req.exact_norm = true;
                let s = genrad::sky_for(&req, &ev).unwrap();
                // Checked by an independent, finer quadrature than the one
                // the normalisation itself used.
                if az == 45.0 && (alt == 5.0 || alt == 85.0) {
                    let e = sky::horizontal_irradiance(&s.function, (360, 1440)) / s.target - 1.0;
                    worst[3] = worst[3].max(e.abs());
                }
            }
        }
    }
    eprintln!("worst closure: gensky clear/intermediate {:.4} overcast/uniform {:.4} gendaylit {:.4} exact {:.2e}", worst[0], worst[1], worst[2], worst[3]);
    // gensky's polynomial normalisation: 0.2 % for mid-height suns (the
    // thesis's example), 1.4 % for a low clear sun, 5 % for an
    // intermediate sky near the zenith.
    assert!(
        worst[0] < 0.055 && worst[0] > 0.01,
        "gensky clear/intermediate closes to {}",
        worst[0]
    );
    assert!(
        worst[1] < 0.006,
        "gensky overcast/uniform closes to {}",
        worst[1]
    );
    assert!(
        worst[2] < 0.03 && worst[2] > 0.005,
        "gendaylit's 145 points close to {}",
        worst[2]
    );
    assert!(worst[3] < 0.001, "--exact-norm closes to {}", worst[3]);
}

#[test]
fn through_sunrise_no_nan_no_jump_no_sun_below() {
    // Perth, 21 June, clock time from 6:30 to 8:00 (sunrise 7:15) in 10-second steps.
    let site = Site::PERTH;
    let j = model::julian_day(6, 21, None);
    let mut last: Option<(f64, f64)> = None;
    let mut crossed = false;
    for k in 0..540 {
        let hour = 6.5 + f64::from(k) / 360.0;
        let r = model::evaluate(&site, j, hour, false, 0.0, 3.1, true);
        for v in [
            r.air_mass,
            r.extinction,
            r.direct_normal,
            r.direct_horizontal,
            r.diffuse_horizontal,
        ] {
            assert!(v.is_finite(), "{hour}: {r:?}");
        }
        if r.sun.altitude <= 0.0 {
            assert_eq!(
                (r.direct_horizontal, r.diffuse_horizontal, r.direct_normal),
                (0.0, 0.0, 0.0)
            );
        } else {
            crossed = true;
        }
        if let Some((d, f)) = last {
            // 10 s of sunrise changes either by well under 1 W/m².
            assert!(
                (r.direct_horizontal - d).abs() < 1.0 && (r.diffuse_horizontal - f).abs() < 1.0,
                "jump at {hour}"
            );
        }
        last = Some((r.direct_horizontal, r.diffuse_horizontal));
    }
    assert!(crossed);
    // Below the horizon the emitted sky has no sun and no light, in both generators.
    for generator in [Generator::Gensky, Generator::Gendaylit(PerezUnits::Visible)] {
        let req = angles(-3.0, 10.0, 3.1, SkyType::Sunny, generator);
        let ev = evaluate(&req).unwrap();
        assert!(ev.warnings.iter().any(|w| w.contains("below the horizon")));
        let (text, c) = genrad::emit(&req, &ev, true).unwrap();
        assert!(!text.contains("solar source sun"), "{text}");
        assert_eq!(c.integrated, 0.0);
    }
    // At Eq. 16's singular altitude itself.
    let r = model::irradiance_at(
        SunPosition {
            altitude: (-6.07995f64).to_radians(),
            azimuth: 0.0,
        },
        Some(1.0),
        0.06,
        3.0,
        true,
    );
    assert!(r.air_mass.is_finite() && r.diffuse_horizontal == 0.0);
}

#[test]
fn polar_day_and_night() {
    // Svalbard (78.2 N): midnight sun at the June solstice, none in December.
    let site = Site {
        latitude: 78.2,
        longitude: -15.6,
        meridian: -15.0,
        height: 0.01,
    };
    let summer = model::evaluate(
        &site,
        model::julian_day(6, 21, None),
        0.0,
        false,
        0.0,
        3.1,
        true,
    );
    assert!(
        summer.sun.altitude > 0.0 && summer.direct_horizontal > 0.0,
        "{summer:?}"
    );
    for hour in [0.0, 6.0, 12.0, 18.0, 24.0] {
        let winter = model::evaluate(
            &site,
            model::julian_day(12, 21, None),
            hour,
            false,
            0.0,
            3.1,
            true,
        );
        assert!(winter.sun.altitude < 0.0);
        assert_eq!(
            (winter.direct_horizontal, winter.diffuse_horizontal),
            (0.0, 0.0)
        );
    }
    // The poles themselves.
    for lat in [90.0, -90.0] {
        let s = Site {
            latitude: lat,
            ..site
        };
        let r = model::evaluate(&s, 172, 12.0, false, 0.0, 3.1, true);
        assert!(r.sun.azimuth.is_finite() && r.diffuse_horizontal.is_finite());
        assert_eq!(r.sun.altitude > 0.0, lat > 0.0);
    }
}

#[test]
fn hours_0_and_24_and_29_february() {
    let mut r = Request::perth(3, 4, 0.0);
    assert!(evaluate(&r).unwrap().irradiance.sun.altitude < 0.0);
    r.timing = Timing::Date {
        month: 3,
        day: 4,
        hour: 24.0,
        solar: false,
    };
    let h24 = evaluate(&r).unwrap();
    // Hour 24 is midnight at the end of the day: same clock as hour 0 of the 5th.
    r.timing = Timing::Date {
        month: 3,
        day: 5,
        hour: 0.0,
        solar: false,
    };
    let h0 = evaluate(&r).unwrap();
    assert!((h24.irradiance.sun.altitude - h0.irradiance.sun.altitude).abs() < 0.01);
    r.timing = Timing::Date {
        month: 3,
        day: 4,
        hour: 24.5,
        solar: false,
    };
    assert!(matches!(evaluate(&r), Err(genrad::Error::Usage(ref m)) if m.contains("'24.5'")));
    // 29 February needs a leap year.
    r.timing = Timing::Date {
        month: 2,
        day: 29,
        hour: 12.0,
        solar: false,
    };
    assert!(matches!(evaluate(&r), Err(genrad::Error::Usage(ref m)) if m.contains("-y YEAR")));
    r.year = Some(2023);
    assert!(evaluate(&r).is_err());
    r.year = Some(2024);
    let feb29 = evaluate(&r).unwrap();
    assert_eq!(feb29.day_of_year, Some(60));
    // With the leap day counted, 1 March 2024 is day 61.
    r.timing = Timing::Date {
        month: 3,
        day: 1,
        hour: 12.0,
        solar: false,
    };
    assert_eq!(evaluate(&r).unwrap().day_of_year, Some(61));
}

#[test]
fn both_hemispheres_the_equator_and_the_date_line() {
    // Noon sun is north of Perth and south of 40 N; overhead-ish at the equator in March.
    let perth = model::evaluate(&Site::PERTH, 172, 12.0, true, 0.0, 3.1, true);
    assert!(perth.sun.azimuth.abs() > 179.0f64.to_radians());
    let north = model::evaluate(
        &Site {
            latitude: 40.0,
            ..Site::PERTH
        },
        172,
        12.0,
        true,
        0.0,
        3.1,
        true,
    );
    assert!(north.sun.azimuth.abs() < 1e-9);
    let eq = model::evaluate(
        &Site {
            latitude: 0.0,
            ..Site::PERTH
        },
        81,
        12.0,
        true,
        0.0,
        3.1,
        true,
    );
    assert!(eq.sun.altitude.to_degrees() > 89.9);
    // 179.5 W on meridian 180 E equals 179.5 W on meridian 180 W.
    let a = model::evaluate(
        &Site {
            latitude: -17.0,
            longitude: 179.5,
            meridian: -180.0,
            height: 0.0,
        },
        100,
        9.0,
        false,
        0.0,
        3.1,
        true,
    );
    let b = model::evaluate(
        &Site {
            latitude: -17.0,
            longitude: 179.5,
            meridian: 180.0,
            height: 0.0,
        },
        100,
        9.0,
        false,
        0.0,
        3.1,
        true,
    );
    assert!(
        (a.sun.altitude - b.sun.altitude).abs() < 1e-12
            && (a.sun.azimuth - b.sun.azimuth).abs() < 1e-12
    );
    assert!(a.sun.altitude > 0.3, "9:00 local is daytime: {:?}", a.sun);
}

#[test]
fn turbidity_at_and_beyond_kittlers_limits() {
    let mut r = Request::perth(3, 4, 11.0);
    for (t, sky, ok) in [
        (1.0, SkyType::Sunny, true),
        (10.0, SkyType::Sunny, true),
        (0.5, SkyType::Sunny, false),
        (10.5, SkyType::Sunny, false),
        (-4.5, SkyType::Overcast, true),
        (-4.5, SkyType::Sunny, false),
        (-5.0, SkyType::Overcast, false),
        (10.9, SkyType::Overcast, true),
        (11.5, SkyType::Overcast, false),
    ] {
        r.turbidity = t;
        r.sky = sky;
        let e = evaluate(&r);
        assert_eq!(e.is_ok(), ok, "T = {t} {sky:?}: {e:?}");
        if t == 10.9 {
            assert_eq!(
                e.unwrap().warnings.len(),
                1,
                "10.9 is beyond Eq. 19: warned"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn every_output_is_sound(
        lat in -90.0f64..=90.0,
        lon in -180.0f64..=180.0,
        mer_off in -30.0f64..=30.0,
        month in 1u32..=12,
        day in 1u32..=28,
        hour in 0.0f64..=24.0,
        height in 0.0f64..=8.0,
        t_clear in 1.0f64..=10.0,
        t_cloudy in -4.5f64..=10.0,
        sunshine: bool,
    ) {
        let site = Site { latitude: lat, longitude: lon, meridian: lon + mer_off, height };
        let t = if sunshine { t_clear } else { t_cloudy };
        let r = model::evaluate(&site, model::julian_day(month, day, None), hour, false, 0.0, t, sunshine);
        for v in [r.sun.altitude, r.sun.azimuth, r.extraterrestrial, r.pressure_ratio, r.air_mass, r.extinction,
                  r.direct_normal, r.direct_horizontal, r.diffuse_horizontal, r.solar_time.unwrap(), r.declination.unwrap()] {
            prop_assert!(v.is_finite(), "{:?}", r);
        }
        prop_assert!(r.direct_horizontal <= r.extraterrestrial * r.sun.altitude.sin().max(0.0) + 1e-9, "{:?}", r);
        prop_assert!(r.diffuse_horizontal >= 0.0 && r.direct_horizontal >= 0.0 && r.direct_normal >= 0.0);
        prop_assert!(r.direct_normal <= r.extraterrestrial);
        if !sunshine { prop_assert_eq!(r.direct_normal, 0.0); }
        // The sky it describes is finite too (gensky port; the check is too slow for every case).
        let s = sky::cie_sky(&sky::CieInput {
            altitude: r.sun.altitude, azimuth: r.sun.azimuth, sky: sky::CieSky::Clear, sun: sunshine,
            direct_horizontal: r.direct_horizontal, diffuse_horizontal: r.diffuse_horizontal, ground_reflectance: 0.2,
            exact_norm: false,
        });
        if let sky::SkyFunction::Cie { zenith, ground, f2, .. } = s.function {
            prop_assert!(zenith.is_finite() && ground.is_finite() && f2.is_finite());
        }
        prop_assert_eq!(s.solar_radiance.is_some(), sunshine && r.sun.altitude > 0.0 && r.direct_horizontal > 0.0);
    }
}

#[test]
fn spa_refuses_years_outside_its_fit() {
    let mut r = Request::perth(3, 4, 11.0);
    r.solar_position = genrad::SolarPosition::Spa;
    for ok in [-2000, 2001, 6000] {
        r.year = Some(ok);
        let ev = evaluate(&r).unwrap_or_else(|e| panic!("year {ok}: {e}"));
        assert!(ev.irradiance.sun.altitude.is_finite());
    }
    for bad in [-2001, 6001, 99999, i32::MAX, i32::MIN] {
        r.year = Some(bad);
        assert!(
            matches!(evaluate(&r), Err(genrad::Error::Usage(ref m)) if m.contains("-2000 to 6000")),
            "year {bad}"
        );
    }
}
