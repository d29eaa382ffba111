//! Plans made by the real planner for the example ship, and the messages a
//! ship's sensors would send, for the controller tests.
#![allow(dead_code)]

use planner_engine::geometry::LegGeometry;
use planner_engine::plan::{PlanSettings, plan};
use planner_engine::route::{LegSpec, Route, Waypoint};
use planner_engine::{Ship, wire};
use track_controller_engine::{Engine, Input, Output, Params, WaveFilterParams};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    CgState, ControlCommand, ControlStatus, CurrentEstimate, Heading, HeadingOrder, RudderOrder, Trajectory, WaterSpeed,
};
use usv_navmath::rhumb::rhumb_direct;
use usv_navmath::{Ellipsoid, GeoPoint};
use vessel_sim_model::ShipParams;

/// Engine time 0 [s since epoch]; plans start then.
pub const T0: f64 = 1_700_000_000.0;

pub fn time(t: f64) -> Time {
    Time::from_secs_f64(T0 + t)
}

/// Control period of the closed-loop tests [s].
pub const DT: f64 = 0.2;

/// The example ship's reference speed (15.9 kn) and length.
pub const SPEED: f64 = 15.9 * 1852.0 / 3600.0;
pub const LENGTH: f64 = 183.0;

/// The simulator's ship for the closed-loop tests: vessel-sim-model's
/// second-order Nomoto with Norrbin's term fitted to the planner's turning
/// rows of the example ship (see closed_loop.rs).
pub fn sim_ship() -> ShipParams {
    let ship = example_ship();
    let at = ship.at_draught(10.0).expect("draught");
    let (d5, d10, d15) = (5f64.to_radians(), 10f64.to_radians(), 15f64.to_radians());
    let m5 = at.turn_model(d5, SPEED).expect("5° row");
    let m15 = at.turn_model(d15, SPEED).expect("15° row");
    let r10 = at.turn_model(d10, SPEED).expect("10° row").a_omega_rad_s;
    // K and α from r + α·r³ = K·δ at 5° and 15°, T1/T2 from 5°, T3 = 0, and
    // the speed loss in the turn the planner assumes (steady speed ratio at
    // 10°): the fit vessel-sim uses for a planner ship file.
    use vessel_sim_model::{SteadyTurn, TurnSpeedLoss, TurningRow};
    let mut p = ShipParams::from_turning_rows(
        LENGTH,
        SPEED,
        TurningRow { rudder_rad: d5, steady_rate_radps: m5.a_omega_rad_s, t1_s: m5.t1_s, t2_s: m5.t2_s },
        SteadyTurn { rudder_rad: d15, steady_rate_radps: m15.a_omega_rad_s },
        TurnSpeedLoss { rudder_rad: d10, steady_rate_radps: r10, speed_ratio: at.steady_speed_ratio(d10) },
    )
    .expect("turning rows fit");
    p.name = "example 2100 TEU (Nomoto fitted to the ship file)".into();
    p
}

/// Controller parameters for this ship: first-order Nomoto K, T for the PID.
pub fn controller_params() -> Params {
    let s = sim_ship();
    Params {
        nomoto_gain_per_s: s.nomoto.k_per_s,
        nomoto_time_constant_s: s.nomoto.t1_s + s.nomoto.t2_s - s.nomoto.t3_s,
        // Look-ahead U·Δt_obs (245 m, 1.3 L) rather than the default floor.
        min_lookahead_m: 200.0,
        // A heading loop of 63 s period: the track loop (Δ/U = 30 s) needs
        // an inner loop quicker than the default 0.05 rad/s gives.
        heading_natural_frequency_radps: 0.1,
        // The wave filter's model answers the rudder through the ship's T2 too.
        wave_filter: WaveFilterParams {
            rudder_lag_ratio: s.nomoto.t2_s / (s.nomoto.t1_s + s.nomoto.t2_s - s.nomoto.t3_s),
            ..WaveFilterParams::default()
        },
        ..Params::default()
    }
}

pub fn example_ship() -> Ship {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../planner/engine/ships/example_container_2100teu.yaml");
    Ship::load(&path).expect("example ship file")
}

/// Start of every test route: off Odesa.
pub fn origin() -> GeoPoint {
    GeoPoint::from_degrees(46.30, 30.90, 0.0)
}

/// A route from `origin()` by legs of (course [deg], length [m]), planned
/// for the example ship at `speed_mps`, no braking, limits `xtd_m` both sides.
pub fn planned(legs: &[(f64, f64)], speed_mps: f64, xtd_m: f64) -> Trajectory {
    planned_for(&example_ship(), 10.0, legs, speed_mps, xtd_m)
}

/// [`planned`] with the turning model of another ship file, at a draught.
pub fn planned_for(ship: &Ship, draught_m: f64, legs: &[(f64, f64)], speed_mps: f64, xtd_m: f64) -> Trajectory {
    let ell = Ellipsoid::WGS84;
    let mut p = origin();
    let leg = LegSpec {
        geometry: LegGeometry::Loxodrome,
        planned_speed_mps: Some(speed_mps),
        xtd_port_m: Some(xtd_m),
        xtd_starboard_m: Some(xtd_m),
        ..LegSpec::default()
    };
    let wp = |k: usize, p: GeoPoint| Waypoint {
        id: format!("WP{k}"),
        name: None,
        position: p,
        turn_radius_m: None,
        leg: leg.clone(),
        line: None,
    };
    let mut waypoints = vec![wp(0, p)];
    for (k, (course_deg, length_m)) in legs.iter().enumerate() {
        p = rhumb_direct(&ell, &p, course_deg.to_radians(), *length_m).expect("leg");
        waypoints.push(wp(k + 1, p));
    }
    let route = Route { name: "test".into(), source: "test".into(), waypoints, warnings: vec![] };
    let settings = PlanSettings {
        draught_m: Some(draught_m),
        default_speed_mps: Some(speed_mps),
        default_xtd_m: xtd_m,
        braking: None,
        ..PlanSettings::default()
    };
    let made = plan(&route, ship, &settings).expect("the test route plans");
    wire::trajectory_msg(&made, &route, "test-plan", 1, time(0.0))
}

pub fn header(at: Time) -> Header {
    Header { stamp: at, frame_id: String::new() }
}

/// A CG state as the reducer publishes it.
pub fn cg(at: Time, pos: &GeoPoint, heading_rad: f64, rate_radps: f64, cog_rad: f64, sog_mps: f64) -> CgState {
    CgState {
        header: header(at),
        latitude_rad: pos.lat_rad,
        longitude_rad: pos.lon_rad,
        fix_status: 0,
        heading_rad,
        heading_age_s: 0.0,
        rate_of_turn_radps: rate_radps,
        rate_of_turn_valid: true,
        course_over_ground_rad: cog_rad,
        speed_over_ground_mps: sog_mps,
        velocity_valid: true,
        ..CgState::default()
    }
}

pub fn gyro(at: Time, heading_rad: f64, rate_radps: f64) -> Heading {
    Heading {
        header: header(at),
        heading_rad,
        raw_heading_rad: heading_rad,
        rate_of_turn_radps: rate_radps,
        rate_of_turn_valid: true,
        ..Heading::default()
    }
}

pub fn log(at: Time, longitudinal_mps: f64, transverse_mps: Option<f64>) -> WaterSpeed {
    WaterSpeed {
        header: header(at),
        longitudinal_mps,
        transverse_mps: transverse_mps.unwrap_or(0.0),
        transverse_valid: transverse_mps.is_some(),
        source_sentence: if transverse_mps.is_some() { WaterSpeed::SOURCE_VBW } else { WaterSpeed::SOURCE_VHW },
        ..WaterSpeed::default()
    }
}

pub fn drift(at: Time, north_mps: f64, east_mps: f64, leeway_rad: f64) -> CurrentEstimate {
    CurrentEstimate {
        header: header(at),
        initialised: true,
        observable: true,
        current_north_mps: north_mps,
        current_east_mps: east_mps,
        set_rad: east_mps.atan2(north_mps).rem_euclid(std::f64::consts::TAU),
        drift_mps: north_mps.hypot(east_mps),
        leeway_rad,
        leeway_valid: true,
        ..CurrentEstimate::default()
    }
}

pub fn command(mode: u8) -> ControlCommand {
    ControlCommand { post_id: "test post".into(), mode, heading_rad: f64::NAN, ..ControlCommand::default() }
}

/// The orders and the status among an engine's outputs.
#[derive(Debug, Default, Clone)]
pub struct Orders {
    pub heading: Option<HeadingOrder>,
    pub rudder: Option<RudderOrder>,
    pub status: Option<ControlStatus>,
    pub events: Vec<String>,
    pub rejected: Vec<String>,
}

pub fn sort(out: Vec<Output>) -> Orders {
    let mut o = Orders::default();
    for x in out {
        match x {
            Output::HeadingOrder(h) => o.heading = Some(h),
            Output::RudderOrder(r) => o.rudder = Some(r),
            Output::Status(s) => o.status = Some(*s),
            Output::Event { level, text } => o.events.push(format!("{level:?}: {text}")),
            Output::Rejected { what, reason } => o.rejected.push(format!("{what}: {reason}")),
        }
    }
    o
}

pub fn engine(params: Params) -> Engine {
    Engine::new(params).expect("valid parameters")
}

/// Feeds one input and returns the sorted outputs.
pub fn feed(e: &mut Engine, input: Input, t: f64) -> Orders {
    sort(e.step(input, time(t)))
}
