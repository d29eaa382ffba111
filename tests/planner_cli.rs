//! The navigator's offline tools: `planner turn` and `planner plan`.

use std::process::Command;
use usv_nav_tests::*;

fn planner(args: &[&str]) -> std::process::Output {
    Command::new(bin_path("planner")).args(args).output().expect("planner")
}

#[test]
fn turn_calculator_reproduces_seed_003_oxford_first_turn() {
    // Seed 003 table, row 1: aω 0.88 °/s, T1 9.61 s, T2 1.69 s, 28° turn; the
    // paper's τ = 45 s, ΔK1 = 24° (the superposition model gives 47.0 s).
    let out =
        planner(&["turn", "--a-omega", "0.88", "--t1", "9.61", "--t2", "1.69", "--turn", "28", "--speed-kn", "10"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    for key in ["dt1_s", "dt2_s", "tau_s", "dk1_deg", "dk2_deg", "advance_m", "transfer_m", "wheel_over_distance_m"] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key} missing in {v}");
    }
    let tau = v["tau_s"].as_f64().unwrap_or(f64::NAN);
    assert!((tau - 45.0).abs() / 45.0 < 0.05, "tau {tau} s vs the paper's 45 s");
    let dk1 = v["dk1_deg"].as_f64().unwrap_or(f64::NAN);
    assert!((dk1 - 24.0).abs() < 1.5, "dK1 {dk1}° vs the paper's 24°");
    let total = dk1 + v["dk2_deg"].as_f64().unwrap_or(f64::NAN);
    assert!((total - 28.0).abs() < 1e-6, "the two phases must turn the ship by the whole 28°, got {total}");
}

#[test]
fn plan_writes_json_and_chart_or_names_the_turn_that_does_not_fit() {
    let dir = test_dir("planner_cli");
    let ship = repo_root().join("nodes/planner/engine/ships/example_container_2100teu.yaml");
    let route = repo_root().join("launch-scripts/params/default/routes/odesa-gulf.csv");
    let (json, svg) = (dir.join("plan.json"), dir.join("plan.svg"));
    let out = Command::new(bin_path("planner"))
        .arg("plan")
        .arg("--route")
        .arg(&route)
        .arg("--ship")
        .arg(&ship)
        .args(["--draught", "10", "--out"])
        .arg(&json)
        .arg("--svg")
        .arg(&svg)
        .output()
        .expect("planner plan");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("valid JSON");
    assert_eq!(doc["turns"].as_array().map(Vec::len), Some(3));
    assert!(doc["points"].as_array().is_some_and(|p| p.len() > 100));
    let chart = std::fs::read_to_string(&svg).expect("svg");
    assert!(chart.starts_with("<svg") || chart.starts_with("<?xml"), "not an SVG");
    assert!(chart.contains("wheel-over") && chart.contains("nmi"), "chart lacks wheel-over marks or scale bar");

    // Seed 001 Table 3 with this 183 m ship: the turn at WP 2 does not fit.
    let chornomorsk = repo_root().join("nodes/planner/engine/tests/data/chornomorsk_table3.csv");
    let out = Command::new(bin_path("planner"))
        .arg("plan")
        .arg("--route")
        .arg(&chornomorsk)
        .arg("--ship")
        .arg(&ship)
        .args(["--draught", "10", "--out"])
        .arg(dir.join("no.json"))
        .output()
        .expect("planner plan");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("chornomorsk_table3.csv") && err.contains("WP 2") && err.contains("does not fit"), "{err}");
    assert!(!dir.join("no.json").exists(), "a plan that does not fit must not be written");
}
