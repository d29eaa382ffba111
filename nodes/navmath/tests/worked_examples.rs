//! The numbers of methods.md §2 and §7 and a meridional-parts table, checked
//! against values computed independently (mpmath at 40 digits).

use usv_navmath::angle::{format_lat_dm, format_lon_dm};
use usv_navmath::rhumb::{rhumb_direct, rhumb_inverse, seed_meridional_parts_minutes, seed_rhumb_inverse_minutes};
use usv_navmath::{Ellipsoid, GeoPoint};

/// Degrees and minutes to radians, positive north/east.
fn dm(deg: f64, min: f64) -> f64 {
    (deg + min / 60.0).to_radians()
}

/// Meridional parts [minutes] from
/// `ln(tan(π/4 + φ/2)·((1 − e sin φ)/(1 + e sin φ))^(e/2))·10800/π` in mpmath at
/// 40 digits (the latitude is the f64 nearest to the degrees shown).
const MP_TABLE: [(f64, f64, f64); 10] = [
    // (latitude °, WGS 84 ′, Krasovsky 1940 ′)
    (0.0, 0.0, 0.0),
    (10.0, 599.0730436863, 599.0736158687),
    (30.0, 1876.86220657, 1876.8638557225),
    (45.0, 3013.647949003, 3013.6502838676),
    (46.3155, 3126.2127392713, 3126.2151273694),
    (60.0, 4507.4039535614, 4507.4068163822),
    (70.0, 5944.2494134656, 5944.2525216642),
    (80.0, 8352.4838081599, 8352.487066856),
    (85.0, 10741.6440578526, 10741.6473545621),
    (89.0, 16276.4947744632, 16276.49808337),
];

#[test]
fn meridional_parts_table_both_hemispheres() {
    for (lat_deg, wgs, kras) in MP_TABLE {
        for sign in [1.0, -1.0] {
            let phi = sign * f64::to_radians(lat_deg);
            let w = Ellipsoid::WGS84.meridional_parts_minutes(phi);
            let k = Ellipsoid::KRASOVSKY_1940.meridional_parts_minutes(phi);
            // 1e-9′ is 2 µm of Mercator ordinate: f64 rounding only.
            assert!((w - sign * wgs).abs() < 1e-9, "WGS 84 {}: {w} vs {}", sign * lat_deg, sign * wgs);
            assert!((k - sign * kras).abs() < 1e-9, "Krasovsky {}: {k} vs {}", sign * lat_deg, sign * kras);
            // The seed's rounded constant 3437.7468 (for 10800/π = 3437.74677…)
            // is off by 8.5e-9 relative: 1.4e-4′ at 89°, 4e-5′ at 60°.
            let seed = seed_meridional_parts_minutes(&Ellipsoid::KRASOVSKY_1940, phi);
            assert!((seed - k).abs() <= 8.6e-9 * k.abs() + 1e-12, "{lat_deg}: {seed} vs {k}");
        }
    }
}

/// methods.md §2 worked example (seed 001, Table 2), Krasovsky ellipsoid:
/// planned point 20°14.6000′S 5°22.7000′W, observed CG 20°14.6050′S 5°22.7030′W.
#[test]
fn deviation_worked_example_seed_001_table_2() {
    let k = Ellipsoid::KRASOVSKY_1940;
    let plan = GeoPoint::new(-dm(20.0, 14.6), -dm(5.0, 22.7), 0.0);
    let obs = GeoPoint::new(-dm(20.0, 14.605), -dm(5.0, 22.703), 0.0);
    assert_eq!(format_lat_dm(plan.lat_rad), "20°14.600′S");
    assert_eq!(format_lon_dm(obs.lon_rad), "5°22.703′W");

    // e = 0.0818133 as the digest says.
    assert!((k.e() - 0.081_813_3).abs() < 5e-8, "e = {}", k.e());

    // Meridional parts to 1e-4′, with either constant.
    let mp_plan = k.meridional_parts_minutes(plan.lat_rad);
    let mp_obs = k.meridional_parts_minutes(obs.lat_rad);
    println!("MP(plan) = {mp_plan:.7}′, MP(obs) = {mp_obs:.7}′");
    assert!((mp_plan - -1232.7243).abs() < 1e-4, "{mp_plan}");
    assert!((mp_obs - -1232.7296).abs() < 1e-4, "{mp_obs}");

    let seed = seed_rhumb_inverse_minutes(&k, &plan, &obs);
    assert!((seed.mp_from_min - -1232.7243).abs() < 1e-4, "{}", seed.mp_from_min);
    assert!((seed.mp_to_min - -1232.7296).abs() < 1e-4, "{}", seed.mp_to_min);
    // RD 0.003′ to the W, RSh 0.005′ to the S, RMP 0.0053′ (the seed's table
    // divides by RSh = 0.005 instead, hence its 210°53′).
    assert!((seed.rd_min - -0.003).abs() < 1e-9, "{}", seed.rd_min);
    assert!((seed.rsh_min - -0.005).abs() < 1e-9, "{}", seed.rsh_min);
    assert!((seed.rmp_min - -0.005_297_8).abs() < 1e-7, "{}", seed.rmp_min);

    // Direction plan → observed 209.5°; 10.60 m with the meridian arc.
    let leg = rhumb_inverse(&k, &plan, &obs);
    let course_deg = leg.course_rad.to_degrees();
    println!(
        "course {course_deg:.4}°, d = {:.4} m (meridian arc), seed d = {:.4} m (1′ = 1852 m), seed course {:.4}°",
        leg.distance_m,
        seed.distance_m,
        seed.course_rad.to_degrees()
    );
    assert!((course_deg - 209.5).abs() < 0.1, "{course_deg}");
    assert!((leg.distance_m - 10.60).abs() < 0.01, "{}", leg.distance_m);
    assert!((seed.distance_m - 10.64).abs() < 0.01, "{}", seed.distance_m);
    assert!((seed.course_rad - leg.course_rad).abs() < 1e-6);
    // d > d_allowed = 10 m: the alarm is raised, as the original concludes.
    assert!(leg.distance_m > 10.0);
    // The seed's printed 9.3 m is RSh alone (0.005′ × 1852 m = 9.26 m).
    assert!((seed.rsh_min.abs() * 1852.0 - 9.26).abs() < 1e-9);
}

/// methods.md §7 (seed 001, Table 3): the Chornomorsk approach of
/// "Safmarine Nuba". Rhumb courses from the printed, rounded coordinates.
#[test]
fn chornomorsk_legs() {
    let w = Ellipsoid::WGS84;
    let wp = [
        GeoPoint::new(dm(46.0, 18.93), dm(30.0, 41.58), 0.0),
        GeoPoint::new(dm(46.0, 19.30), dm(30.0, 39.95), 0.0),
        GeoPoint::new(dm(46.0, 19.71), dm(30.0, 39.80), 0.0),
        GeoPoint::new(dm(46.0, 19.83), dm(30.0, 39.86), 0.0),
    ];
    // (course °, distance m) on WGS 84. Courses as methods.md §7 prints them;
    // distances from pygeodesy RhumbAux(exact=True): 2201.733160, 783.595659,
    // 235.273297 m (courses 288.139563°, 345.777433°, 19.104269°).
    let expected = [(288.1, 2_201.733_160), (345.8, 783.595_659), (19.1, 235.273_297)];
    let reference_courses_deg = [288.139_562_865_476, 345.777_433_148_198, 19.104_268_974_771];
    for (i, (c, d)) in expected.iter().enumerate() {
        let leg = rhumb_inverse(&w, &wp[i], &wp[i + 1]);
        let seed = seed_rhumb_inverse_minutes(&w, &wp[i], &wp[i + 1]);
        let course_deg = leg.course_rad.to_degrees();
        println!(
            "WP{i}→WP{}: course {course_deg:.3}°, {:.2} m ({:.3} cables); seed method {:.2} m",
            i + 1,
            leg.distance_m,
            leg.distance_m / usv_navmath::units::CABLE_M,
            seed.distance_m
        );
        assert!((course_deg - c).abs() < 0.1, "leg {i}: {course_deg}");
        assert!((course_deg - reference_courses_deg[i]).abs().to_radians() < 1e-9, "leg {i}: {course_deg}");
        assert!((leg.distance_m - d).abs() < 1e-5, "leg {i}: {}", leg.distance_m);
        // At 46°N a minute of latitude is 1852.63 m, so the seed's 1′ = 1852 m
        // makes every leg 0.034 % short (0.74 m on the first).
        assert!((seed.distance_m / leg.distance_m - 1852.0 / 1852.63).abs() < 5e-5);
        let back = rhumb_direct(&w, &wp[i], leg.course_rad, leg.distance_m);
        assert!(
            matches!(back, Ok(p) if (p.lat_rad - wp[i + 1].lat_rad).abs() < 1e-14 && (p.lon_rad - wp[i + 1].lon_rad).abs() < 1e-14)
        );
    }
    // Krasovsky changes the courses by less than 0.001°.
    for i in 0..3 {
        let a = rhumb_inverse(&w, &wp[i], &wp[i + 1]).course_rad;
        let b = rhumb_inverse(&Ellipsoid::KRASOVSKY_1940, &wp[i], &wp[i + 1]).course_rad;
        assert!((a - b).abs().to_degrees() < 1e-3);
    }
}
