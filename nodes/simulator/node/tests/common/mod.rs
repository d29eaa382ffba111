//! Shared helpers of the simulator's tests: scenarios from text, running
//! the simulator on a 0.1 s grid, and the stack's own bridge as the judge.

#![allow(dead_code)]

use sensor_bridge_engine::{BridgeConfig, Input, Output, SensorBridge, SourceId};
use std::path::Path;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::RudderOrder;
use vessel_sim::{Scenario, SimInputs, SimOutputs, Simulator};

/// 2025-06-01T06:00:00Z.
pub const START_UTC: f64 = 1_748_757_600.0;

pub const NO_NOISE: &str = "noise: { gnss_horizontal_m: 0, gnss_vertical_m: 0, gnss_correlation_s: 0, \
     gnss_velocity_kn: 0, heading_deg: 0, rate_of_turn_deg_s: 0, water_speed_kn: 0, wind_angle_deg: 0, \
     wind_speed_kn: 0, rudder_deg: 0, depth_m: 0 }\n";

pub fn scenario(text: &str) -> Scenario {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    Scenario::from_yaml(text, &dir.join("test.yaml")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

pub fn simulator(text: &str) -> Simulator {
    Simulator::new(scenario(text), START_UTC).unwrap_or_else(|e| panic!("{e}"))
}

pub fn rudder(rad: f64) -> RudderOrder {
    RudderOrder { rudder_rad: rad, ..RudderOrder::default() }
}

/// One step to `now_s`.
pub fn step(sim: &mut Simulator, inputs: &SimInputs, now_s: f64) -> SimOutputs {
    sim.step(inputs, now_s).unwrap_or_else(|e| panic!("step to {now_s}: {e}"))
}

/// Runs from the simulator's time to `until_s` in steps of 0.1 s (on the
/// grid n·0.1), giving `order` (when set) at every step, and returns every step's output.
pub fn run(sim: &mut Simulator, until_s: f64, order: Option<f64>) -> Vec<SimOutputs> {
    let mut out = Vec::new();
    let mut n = (sim.state().time_s * 10.0).round() as u64;
    loop {
        let now = n as f64 * 0.1;
        if now > until_s + 1e-9 {
            break;
        }
        let inputs = SimInputs { rudder_orders: order.map(rudder).into_iter().collect(), ..SimInputs::default() };
        out.push(step(sim, &inputs, now));
        n += 1;
    }
    out
}

/// The sentence type (`GGA`, `HDT`, …) of a line, if it looks like one.
pub fn kind(line: &str) -> &str {
    line.get(3..6).unwrap_or("")
}

pub fn count(outs: &[SimOutputs], ty: &str) -> usize {
    outs.iter().flat_map(|o| o.lines.iter()).filter(|l| l.starts_with('$') && kind(l) == ty).count()
}

/// The stack's sensor bridge with one UDP input, fed one datagram per line.
pub struct Bridge {
    pub bridge: SensorBridge,
    source: SourceId,
}

impl Bridge {
    pub fn new() -> Bridge {
        let mut bridge = SensorBridge::new(BridgeConfig::default()).unwrap_or_else(|e| panic!("{e:?}"));
        let source = bridge.add_source("udp://127.0.0.1:10110");
        Bridge { bridge, source }
    }

    /// Outputs for `line` (CR/LF added, one datagram) received at `t_s` after the start.
    pub fn feed(&mut self, line: &str, t_s: f64) -> Vec<Output> {
        let bytes = format!("{line}\r\n");
        let now = Time::from_secs_f64(START_UTC + t_s);
        self.bridge.step(Input::Datagram { source: self.source, bytes: bytes.as_bytes() }, now)
    }
}
