//! `vessel-sim`: the shell around `vessel_sim::Simulator`. Reads the
//! scenario, paces the simulation at `--rate` times real time (a timer of
//! 0.1 s of simulated time; the real elapsed time since start times the rate
//! is the simulation time, so a late tick makes a longer step rather than a
//! slower ship; without a `start_utc` the start waits for the next whole
//! second of UTC), publishes that time on `/clock` every tick (nodes started
//! with `use_sim_time` follow it), sends every NMEA line as its own UDP
//! datagram to the scenario's output, subscribes `control/rudder_order` and
//! `control/heading_order`, publishes /diagnostics once a second of simulated
//! time, and stops at the scenario's duration or on SIGINT/SIGTERM.

use clap::Parser;
use futures::{FutureExt, StreamExt};
use std::net::{IpAddr, SocketAddr, ToSocketAddrs, UdpSocket};
use std::path::PathBuf;
use std::time::{Duration, Instant};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use usv_msgs::rosgraph_msgs::Clock;
use usv_msgs::topics;
use usv_msgs::usv::ControlStatus;
use usv_navmath::units::KNOT_MPS;
use usv_node::{DiagnosticsPublisher, NodeHandle, StartError, clock};
use vessel_sim::scenario::{OutputTarget, Scenario};
use vessel_sim::steering::OrderState;
use vessel_sim::{SimInputs, SimStatus, Simulator};

const NODE_NAME: &str = "vessel_sim";
/// Simulation step from the timer \[s of simulated time\].
const TICK: Duration = Duration::from_millis(100);
/// Beyond this the loop through DDS (a few ms per hop) is no longer small
/// against the ship's time constants, and the nodes' work per real second
/// outgrows a small vessel computer.
const MAX_RATE: f64 = 100.0;
const DIAGNOSTICS_PERIOD: Duration = Duration::from_secs(1);

#[derive(Parser)]
#[command(
    name = "vessel-sim",
    about = "Simulated ship: a scenario in, NMEA 0183 over UDP out, steered by control/rudder_order \
             or control/heading_order"
)]
struct Args {
    /// Scenario file (YAML; `--print-example` shows every key).
    #[arg(long, value_name = "FILE", required_unless_present_any = ["print_example", "interface"])]
    scenario: Option<PathBuf>,

    /// Where the NMEA goes, instead of the scenario's `output`.
    #[arg(long, value_name = "udp://HOST:PORT")]
    output: Option<String>,

    /// Stop after this much simulated time [s], instead of the scenario's `duration_s`.
    #[arg(long, value_name = "S")]
    duration: Option<f64>,

    /// Simulated seconds per real second. Above 1 the nodes must run on
    /// simulated time (`--use-sim-time`, or USV_USE_SIM_TIME=1), which this
    /// simulator publishes on `/clock` at every step.
    #[arg(long, value_name = "X", default_value_t = 1.0)]
    rate: f64,

    /// Run in real time until the track controller reports track mode on
    /// control/status, then at --rate: the ship does not drift for minutes
    /// of simulated time while the shore post is still engaging it.
    #[arg(long)]
    real_time_until_track: bool,

    /// Print an annotated example scenario with every key, and exit.
    #[arg(long)]
    print_example: bool,

    /// Print the topics this node publishes and subscribes, and exit.
    #[arg(long)]
    interface: bool,

    /// Vessel namespace; topics without a leading `/` live under it.
    #[arg(long, default_value = usv_node::cli::DEFAULT_NAMESPACE, env = "USV_NAMESPACE")]
    namespace: String,

    /// Only these local addresses are used for DDS (repeatable, or
    /// comma-separated in USV_DDS_INTERFACES); empty means every interface.
    #[arg(long = "dds-interface", value_name = "ADDR", env = "USV_DDS_INTERFACES", value_delimiter = ',')]
    dds_interfaces: Vec<IpAddr>,

    /// DDS Security keystore (as every node's `--keystore`; test equipment
    /// has its enclave, /<namespace>/vessel_sim, made by make-keystore.sh).
    #[arg(long, value_name = "DIR")]
    keystore: Option<PathBuf>,

    /// The enclave in the keystore (default /<namespace>/vessel_sim).
    #[arg(long, value_name = "PATH")]
    enclave: Option<String>,
}

fn main() {
    let args = Args::parse();
    usv_node::main_of(NODE_NAME, || run(&args));
}

fn other(e: impl ToString) -> StartError {
    StartError::Other(e.to_string())
}

/// The scenario with the command line's overrides.
fn scenario_of(args: &Args, path: &std::path::Path) -> Result<Scenario, StartError> {
    let mut scenario = Scenario::load(path).map_err(other)?;
    if let Some(uri) = &args.output {
        scenario.output = OutputTarget::parse(uri).map_err(|e| other(format!("--output: {e}")))?;
    }
    if let Some(d) = args.duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(other(format!("--duration {d}: must be a positive number of seconds")));
        }
        scenario.duration_s = Some(d);
    }
    Ok(scenario)
}

/// The output's address and a socket to send from (of the same family): the
/// first address of the host this machine can open a socket for (`localhost`
/// may name ::1 first on a machine without IPv6).
fn open_output(target: &OutputTarget) -> Result<(UdpSocket, SocketAddr), StartError> {
    let addrs =
        (target.host.as_str(), target.port).to_socket_addrs().map_err(|e| other(format!("output {target}: {e}")))?;
    let mut last_error = String::from("no address");
    for addr in addrs {
        let local: SocketAddr = if addr.is_ipv4() { ([0, 0, 0, 0], 0).into() } else { ([0u16; 8], 0).into() };
        match UdpSocket::bind(local) {
            Ok(socket) => return Ok((socket, addr)),
            Err(e) => last_error = format!("cannot open a UDP socket for {addr}: {e}"),
        }
    }
    Err(other(format!("output {target}: {last_error}")))
}

fn level_of(s: &SimStatus, send_failures: u64) -> u8 {
    if s.order_state == OrderState::Stale || !s.active_faults.is_empty() || send_failures > 0 {
        DiagnosticStatus::WARN
    } else {
        DiagnosticStatus::OK
    }
}

fn diagnostic_values(sim: &Simulator, s: &SimStatus, output: &OutputTarget, sent: u64, failures: u64) -> Vec<KeyValue> {
    let v = sim.state();
    let mut values = vec![
        KeyValue::new("sim_time_s", format!("{:.1}", s.time_s)),
        KeyValue::new("latitude_deg", format!("{:.6}", v.position.lat_rad.to_degrees())),
        KeyValue::new("longitude_deg", format!("{:.6}", v.position.lon_rad.to_degrees())),
        KeyValue::new("heading_deg", format!("{:.2}", v.heading_rad.to_degrees())),
        KeyValue::new("rate_of_turn_deg_s", format!("{:.3}", v.yaw_rate_radps.to_degrees())),
        KeyValue::new("speed_through_water_kn", format!("{:.2}", v.water_speed_mps() / KNOT_MPS)),
        KeyValue::new("speed_over_ground_kn", format!("{:.2}", v.speed_over_ground_mps() / KNOT_MPS)),
        KeyValue::new("rudder_deg", format!("{:.2}", v.rudder_rad.to_degrees())),
        KeyValue::new("rudder_order_deg", format!("{:.2}", s.rudder_order_rad.to_degrees())),
        KeyValue::new("steering", s.steering.name()),
        KeyValue::new("order_state", s.order_state.name()),
        KeyValue::new("order_age_s", s.order_age_s.map_or("-".into(), |a| format!("{a:.1}"))),
        KeyValue::new("orders_accepted", s.orders_accepted),
        KeyValue::new("orders_rejected", s.orders_rejected),
        KeyValue::new(
            "faults_active",
            if s.active_faults.is_empty() { "none".into() } else { s.active_faults.join(", ") },
        ),
        KeyValue::new("ais_targets", sim.scenario().targets.len()),
        KeyValue::new("lines_sent", sent),
        KeyValue::new("send_failures", failures),
        KeyValue::new("output", output),
    ];
    if let Some(h) = s.heading_target_rad {
        values.push(KeyValue::new("heading_order_deg", format!("{:.2}", h.to_degrees())));
    }
    values
}

fn run(args: &Args) -> Result<(), StartError> {
    let subscribes = [topics::CONTROL_RUDDER_ORDER.info(), topics::CONTROL_HEADING_ORDER.info()];
    let publishes = [topics::CLOCK.info(), topics::DIAGNOSTICS.info()];
    if args.print_example {
        print!("{}", vessel_sim::scenario::EXAMPLE);
        return Ok(());
    }
    if args.interface {
        print!("{}", usv_node::cli::interface_text(NODE_NAME, &subscribes, &publishes));
        return Ok(());
    }
    let Some(path) = &args.scenario else { return Err(other("--scenario FILE is needed")) };
    let rate = args.rate;
    if !(rate.is_finite() && rate > 0.0 && rate <= MAX_RATE) {
        return Err(other(format!("--rate {rate}: must be above 0 and at most {MAX_RATE}")));
    }
    let scenario = scenario_of(args, path)?;
    let (socket, to) = open_output(&scenario.output)?;
    let output = scenario.output.clone();
    // NMEA times: the scenario's start UTC, else the wall clock's next whole
    // second — the simulation then starts at that second, so that the GNSS
    // epochs fall on whole UTC fractions (.00, .20, …) as a receiver's do.
    let (start_utc, wait) = match scenario.start_utc_unix_s {
        Some(t) => (t, Duration::ZERO),
        None => {
            let now = clock::now().as_secs_f64();
            (now.ceil(), Duration::from_secs_f64((now.ceil() - now).clamp(0.0, 1.0)))
        }
    };
    let rates: Vec<String> =
        scenario.rates_hz.all().iter().filter(|(_, r)| *r > 0.0).map(|(k, r)| format!("{k} {r} Hz")).collect();
    tracing::info!(
        scenario = %path.display(),
        ship = %scenario.ship.name,
        steering = scenario.steering.name(),
        output = %output,
        duration_s = ?scenario.duration_s,
        faults = scenario.faults.len(),
        ais_targets = scenario.targets.len(),
        sounder = scenario.sounder.as_ref().map_or("none", |s| match s.bottom {
            vessel_sim::scenario::Bottom::BelowTransducer(_) => "constant depth",
            vessel_sim::scenario::Bottom::Chart { .. } => "chart",
        }),
        rates = %rates.join(", "),
        "scenario loaded"
    );
    let sim = Simulator::new(scenario, start_utc).map_err(other)?;

    let common = usv_node::CommonArgs {
        params_file: None,
        namespace: args.namespace.clone(),
        dds_interfaces: args.dds_interfaces.clone(),
        use_sim_time: false,
        print_defaults: false,
        interface: false,
        keystore: args.keystore.clone(),
        enclave: args.enclave.clone(),
    };
    let mut node = NodeHandle::new(NODE_NAME, &common)?;
    let rudder_orders = node.subscription(&topics::CONTROL_RUDDER_ORDER)?;
    let statuses = node.subscription(&topics::CONTROL_STATUS)?;
    let heading_orders = node.subscription(&topics::CONTROL_HEADING_ORDER)?;
    let clock_pub = node.publisher(&topics::CLOCK)?;
    let diagnostics = DiagnosticsPublisher::new(&mut node)?;
    let spinner = node.spinner()?;
    let executor = smol::Executor::new();
    let spin_task = executor.spawn(spinner);

    let mut shell = Shell {
        sim,
        socket,
        to,
        output,
        inputs: SimInputs::default(),
        sent: 0,
        failures: 0,
        last_faults: Vec::new(),
        last_order: OrderState::None,
    };
    smol::block_on(executor.run(async {
        smol::Timer::after(wait).await;
        let mut pace = Pace::new(if args.real_time_until_track { 1.0 } else { rate });
        let stamp = |t_s: f64| Time::from_secs_f64(start_utc + t_s);
        tracing::info!(rate = pace.rate, "simulation started");
        let mut outcome: Result<(), StartError> = Ok(());
        {
            let mut rudders = rudder_orders.stream().fuse();
            let mut headings = heading_orders.stream().fuse();
            let mut statuses = statuses.stream().fuse();
            let mut tick = StreamExt::fuse(smol::Timer::interval(TICK.div_f64(pace.rate)));
            let mut diag = StreamExt::fuse(smol::Timer::interval(DIAGNOSTICS_PERIOD.div_f64(pace.rate)));
            let mut stop = Box::pin(usv_node::shutdown::signal().fuse());
            loop {
                futures::select! {
                    r = rudders.next() => shell.inputs.rudder_orders.extend(r),
                    h = headings.next() => shell.inputs.heading_orders.extend(h),
                    s = statuses.next() => {
                        if let Some(s) = s
                            && s.mode == ControlStatus::MODE_TRACK
                            && pace.rate != rate
                        {
                            pace.change(rate);
                            tick = StreamExt::fuse(smol::Timer::interval(TICK.div_f64(rate)));
                            diag = StreamExt::fuse(smol::Timer::interval(DIAGNOSTICS_PERIOD.div_f64(rate)));
                            tracing::info!(t_s = format!("{:.1}", pace.now_s()), rate, "track control engaged: pace changed");
                        }
                    }
                    _ = tick.next() => {
                        let t_s = pace.now_s();
                        let result = shell.tick(t_s);
                        // After the step: a node that reads this time finds the lines of it already sent.
                        clock_pub.publish(Clock { clock: stamp(t_s) });
                        match result {
                        Ok(false) => {}
                        Ok(true) => break,
                        Err(e) => {
                            let status = diagnostics.status(DiagnosticStatus::ERROR, "simulation", &e, vec![]);
                            diagnostics.publish(stamp(t_s), vec![status]);
                            outcome = Err(other(format!("simulation stopped: {e}")));
                            break;
                        }
                        }
                    }
                    _ = diag.next() => {
                        let t_s = pace.now_s();
                        let (level, message, values) = shell.diagnostics(t_s);
                        let status = diagnostics.status(level, "simulation", message, values);
                        diagnostics.publish(stamp(t_s), vec![status]);
                    }
                    _ = stop => break,
                }
            }
        }
        drop((rudder_orders, heading_orders, statuses, clock_pub, diagnostics));
        usv_node::dds::leave(node, spin_task).await;
        outcome
    }))
}

/// Simulated time from the real elapsed time at a rate that can change.
struct Pace {
    rate: f64,
    since: Instant,
    at_s: f64,
}

impl Pace {
    fn new(rate: f64) -> Pace {
        Pace { rate, since: Instant::now(), at_s: 0.0 }
    }

    fn now_s(&self) -> f64 {
        self.at_s + self.since.elapsed().as_secs_f64() * self.rate
    }

    fn change(&mut self, rate: f64) {
        self.at_s = self.now_s();
        self.since = Instant::now();
        self.rate = rate;
    }
}

/// The simulator with its output socket and what the loop keeps between ticks.
struct Shell {
    sim: Simulator,
    socket: UdpSocket,
    to: SocketAddr,
    output: OutputTarget,
    /// Orders received since the last tick.
    inputs: SimInputs,
    sent: u64,
    failures: u64,
    last_faults: Vec<String>,
    last_order: OrderState,
}

impl Shell {
    /// One simulation step to `now_s` and its lines sent, one datagram each.
    /// `Ok(true)` when the scenario is over; `Err` when the simulation cannot go on.
    fn tick(&mut self, now_s: f64) -> Result<bool, String> {
        let out = self.sim.step(&std::mem::take(&mut self.inputs), now_s).map_err(|e| {
            tracing::error!(error = %e, "the simulation cannot go on");
            e.to_string()
        })?;
        for line in &out.lines {
            match self.socket.send_to(format!("{line}\r\n").as_bytes(), self.to) {
                Ok(_) => self.sent += 1,
                Err(e) => {
                    self.failures += 1;
                    // The first failure and then every 100th: without a listener every send can fail.
                    if self.failures % 100 == 1 {
                        tracing::warn!(error = %e, failures = self.failures, output = %self.output, "send failed");
                    }
                }
            }
        }
        let s = &out.status;
        let t_s = format!("{:.1}", s.time_s);
        if s.active_faults != self.last_faults {
            tracing::info!(t_s, faults = ?s.active_faults, "faults active");
            self.last_faults = s.active_faults.clone();
        }
        if s.order_state != self.last_order {
            tracing::info!(t_s, order = s.order_state.name(), steering = s.steering.name(), "order");
            self.last_order = s.order_state;
        }
        if s.finished {
            tracing::info!(t_s, lines_sent = self.sent, "scenario finished");
        }
        Ok(s.finished)
    }

    /// Level, message and values of the /diagnostics status at `now_s`.
    fn diagnostics(&self, now_s: f64) -> (u8, String, Vec<KeyValue>) {
        let s = self.sim.status(now_s);
        let mut message = format!("t = {:.0} s, order {}", s.time_s, s.order_state.name());
        if !s.active_faults.is_empty() {
            message.push_str(&format!(", faults: {}", s.active_faults.join(", ")));
        }
        let values = diagnostic_values(&self.sim, &s, &self.output, self.sent, self.failures);
        (level_of(&s, self.failures), message, values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn calm() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../launch-scripts/scenarios/calm.yaml")
    }

    #[test]
    fn the_command_line_overrides_output_and_duration() {
        let path = calm();
        let p = path.to_string_lossy().into_owned();
        let args =
            Args::parse_from(["vessel-sim", "--scenario", &p, "--output", "udp://10.0.0.7:4000", "--duration", "9"]);
        let s = scenario_of(&args, &path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.output, OutputTarget { host: "10.0.0.7".into(), port: 4000 });
        assert_eq!(s.duration_s, Some(9.0));
        let args = Args::parse_from(["vessel-sim", "--scenario", &p]);
        let s = scenario_of(&args, &path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.output.to_string(), "udp://127.0.0.1:10110");
        for bad in ["--output=tcp://x:1", "--duration=-1", "--duration=NaN", "--duration=0"] {
            let args = Args::parse_from(["vessel-sim", "--scenario", &p, bad]);
            assert!(scenario_of(&args, &path).is_err(), "{bad:?}");
        }
        assert!(Args::try_parse_from(["vessel-sim"]).is_err(), "--scenario is required");
        assert!(Args::try_parse_from(["vessel-sim", "--print-example"]).is_ok());
    }

    #[test]
    fn the_output_opens_by_address_and_by_name() {
        for uri in ["udp://127.0.0.1:10110", "udp://localhost:10110"] {
            let target = OutputTarget::parse(uri).unwrap_or_else(|e| panic!("{e}"));
            assert!(open_output(&target).is_ok(), "{uri}");
        }
    }
}
