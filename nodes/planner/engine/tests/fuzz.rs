//! Bad input is a value, never a panic: mutated RTZ samples, random CSV and
//! random ship files.

mod common;

use planner_engine::csv::parse_csv;
use planner_engine::rtz::{RtzOptions, parse_rtz};
use planner_engine::ship::Ship;
use proptest::prelude::*;

fn sample() -> Vec<u8> {
    std::fs::read(
        common::workspace_data()
            .join("rtz-andynibbs/SampleFiles/AllOptionalElements/RTZ1.2AllOptionalElementsAndAttributes.rtz"),
    )
    .unwrap_or_default()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn mutated_rtz_never_panics(edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0..3u8), 1..8)) {
        let mut bytes = sample();
        prop_assume!(!bytes.is_empty());
        for (at, byte, op) in edits {
            let i = at.index(bytes.len());
            match op {
                0 => bytes[i] = byte,
                1 => bytes.insert(i, byte),
                _ => { bytes.remove(i); }
            }
            if bytes.is_empty() { break; }
        }
        let _ = parse_rtz(&bytes, "x.rtz", &RtzOptions::default());
    }

    #[test]
    fn attribute_values_never_panic(v in "\\PC{0,24}") {
        // Any text in every typed attribute of a valid file.
        let text = String::from_utf8_lossy(&sample()).into_owned();
        let esc = v.replace('&', "&amp;").replace('<', "&lt;").replace('"', "&quot;");
        for attr in ["lat=\"36.4846\"", "etd=\"2020-02-18T00:00:00Z\"", "stay=\"PT2H\"", "speed=\"20.0\"", "id=\"11\"", "geometryType=\"Orthodrome\"", "radius=\"0.6\""] {
            let name = attr.split('=').next().unwrap_or("");
            let t = text.replacen(attr, &format!("{name}=\"{esc}\""), 1);
            let _ = parse_rtz(t.as_bytes(), "RTZ1.2AllOptionalElementsAndAttributes.rtz", &RtzOptions::default());
        }
    }

    #[test]
    fn random_csv_never_panics(lines in prop::collection::vec("[0-9A-Za-z .,:°′'NSEW+-]{0,40}", 0..6)) {
        let t = format!("id,lat,lon,speed_kn,deviation_m\n{}", lines.join("\n"));
        let _ = parse_csv(t.as_bytes(), "x.csv");
    }

    #[test]
    fn random_ship_values_never_panic(v in prop::collection::vec(prop_oneof![Just(f64::NAN), Just(0.0), Just(-1.0), Just(1e300), -100.0..100.0f64, 0.0..2000.0f64], 6)) {
        let text = std::fs::read_to_string(common::crate_dir().join("ships/example_container_2100teu.yaml")).unwrap_or_default();
        let f = |x: f64| if x.is_nan() { ".nan".to_owned() } else { format!("{x}") };
        let t = text
            .replacen("length_pp_m: 183.0", &format!("length_pp_m: {}", f(v[0])), 1)
            .replacen("a_omega_deg_s: 0.6435", &format!("a_omega_deg_s: {}", f(v[1])), 1)
            .replacen("t1_s: 30.81, t2_s: 6.162 }", &format!("t1_s: {}, t2_s: {} }}", f(v[2]), f(v[3])), 1)
            .replacen("advance_m: 1020.0", &format!("advance_m: {}", f(v[4])), 1)
            .replacen("distance_m: 620.0", &format!("distance_m: {}", f(v[5])), 1);
        if let Ok(ship) = Ship::from_yaml(&t, "x.yaml") {
            let _ = ship.at_draught(8.0).map(|a| a.turn_model(0.1, 4.0));
        }
    }
}
