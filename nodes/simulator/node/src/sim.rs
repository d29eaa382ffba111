//! The simulator: `step(inputs, now_s) -> outputs`, no clock, no I/O.
//!
//! Each sentence type has its own schedule of epochs k/rate (k = 0, 1, …)
//! in simulation time. `step` advances the ship to every epoch that falls in
//! (last step, `now_s`], reads the instruments there (one reading per epoch,
//! shared by all sentences of that epoch, so GGA, RMC and VTG of an epoch
//! agree) and formats the sentences due, with UTC times of the epoch; then it
//! advances the ship to `now_s`. So sentence times are whole epochs
//! (hhmmss.00, .20, …) as receivers send them, whatever the caller's step,
//! and a position is the ship's at its time stamp. Epochs more than
//! [`MAX_CATCH_UP_S`] behind `now_s` (the process was stopped) are skipped,
//! not sent in a burst.
//!
//! Within an epoch the sentences come in the order a bridge needs: ZDA, GST
//! (the fix's σ, before the fix), GGA, RMC, VTG, ROT (merged into the next
//! heading), HDT, VHW, VBW, MWV, RSA, DPT. Talkers: GP (GNSS), HE (gyro), TI
//! (rate-of-turn indicator), VW (log), WI (anemometer), RC (rudder), SD (sounder).
//!
//! Orders are applied at the start of the step in which they arrive and held
//! over it; the steering gear (servo rate limit) is the model's.
//!
//! AIS targets ([`crate::traffic`]) report on schedules of their own, at
//! the moments their transponders would (not on a rate grid); their `!AIVDM`
//! lines (talker AI, the own ship's AIS receiver) are sent in time order
//! with the sentences, after the sentences of an epoch at the same moment.
//! The target's state in a report is its state at that moment, and its time
//! stamp the UTC second then. Each target alternates channels A and B per
//! transmission; the first target reports at 0 s, the next 0.3 s later and so
//! on (0.3 s·(index mod 10)), so that a crowd does not report in one burst.
//!
//! The sounder reads the scenario's sea bed under the transducer at each
//! epoch ([`crate::scenario::Sounder`]); `bottom_lost` sends DPT with an
//! empty depth; a false echo replaces the first DPT reading at or after a
//! random moment of each window with one `shallower_m` shallower.

use crate::ais_out;
use crate::nmea_out::{self as nmea, FixQuality, Utc};
use crate::scenario::{Fault, FaultKind, Scenario, SensorGroup, Steering};
use crate::steering::{Autopilot, HeadingTarget, OrderGate, OrderState, valid_heading_order, valid_rudder_order};
use crate::traffic::{AisClass, STATIC_INTERVAL_S, Target, TargetState, Track};
use nalgebra::Vector3;
use nmea_0183_rs::ais::transmit::AisChannel;
use std::sync::Arc;
use usv_msgs::usv::{HeadingOrder, RudderOrder};
use usv_navmath::geodetic::offset_ned;
use usv_navmath::{Ellipsoid, GeoPoint};
use vessel_sim_model::rng::SplitMix64;
use vessel_sim_model::{
    Current, Environment, Inputs, ParamError, SensorReadings, Sensors, SetDrift, ShipParams, StepError, TrueWind,
    Vessel, VesselState, WaveYaw, Wind,
};

/// Sentence epochs further behind than this \[s\] are skipped.
pub const MAX_CATCH_UP_S: f64 = 1.0;

/// Two times closer than this \[s\] are the same epoch (k/rate against the
/// caller's sums of 0.1 s).
const SAME_TIME_S: f64 = 1e-6;

/// GGA's fix quality (autonomous GNSS), satellites and HDOP.
pub const FIX_QUALITY: FixQuality = FixQuality { quality: 1, satellites: 12, hdop: 0.8 };

/// The sentence types, in the order they are sent within an epoch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Sentence {
    Zda,
    Gst,
    Gga,
    Rmc,
    Vtg,
    Rot,
    Hdt,
    Vhw,
    Vbw,
    Mwv,
    Rsa,
    Dpt,
}

impl Sentence {
    pub const ALL: [Sentence; 12] = [
        Sentence::Zda,
        Sentence::Gst,
        Sentence::Gga,
        Sentence::Rmc,
        Sentence::Vtg,
        Sentence::Rot,
        Sentence::Hdt,
        Sentence::Vhw,
        Sentence::Vbw,
        Sentence::Mwv,
        Sentence::Rsa,
        Sentence::Dpt,
    ];

    pub fn group(self) -> SensorGroup {
        match self {
            Sentence::Zda | Sentence::Gst | Sentence::Gga | Sentence::Rmc | Sentence::Vtg => SensorGroup::Gnss,
            Sentence::Rot | Sentence::Hdt => SensorGroup::Gyro,
            Sentence::Vhw | Sentence::Vbw => SensorGroup::Log,
            Sentence::Mwv => SensorGroup::Wind,
            Sentence::Rsa => SensorGroup::Rudder,
            Sentence::Dpt => SensorGroup::Depth,
        }
    }

    pub fn talker(self) -> &'static str {
        match self.group() {
            SensorGroup::Gnss => "GP",
            SensorGroup::Gyro if self == Sentence::Rot => "TI",
            SensorGroup::Gyro => "HE",
            SensorGroup::Log => "VW",
            SensorGroup::Wind => "WI",
            SensorGroup::Rudder => "RC",
            SensorGroup::Depth => "SD",
            SensorGroup::Ais => "AI",
        }
    }

    fn rate_hz(self, s: &Scenario) -> f64 {
        let r = &s.rates_hz;
        match self {
            Sentence::Zda => r.zda,
            Sentence::Gst => r.gst,
            Sentence::Gga => r.gga,
            Sentence::Rmc => r.rmc,
            Sentence::Vtg => r.vtg,
            Sentence::Rot => r.rot,
            Sentence::Hdt => r.hdt,
            Sentence::Vhw => r.vhw,
            Sentence::Vbw => r.vbw,
            Sentence::Mwv => r.mwv,
            Sentence::Rsa => r.rsa,
            // No sounder, no DPT.
            Sentence::Dpt if s.sounder.is_none() => 0.0,
            Sentence::Dpt => r.dpt,
        }
    }
}

/// What arrived on DDS since the last step, oldest first.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimInputs {
    pub rudder_orders: Vec<RudderOrder>,
    pub heading_orders: Vec<HeadingOrder>,
}

/// The simulator's state for /diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct SimStatus {
    pub time_s: f64,
    pub steering: Steering,
    /// The rudder order the gear follows \[rad\].
    pub rudder_order_rad: f64,
    /// The order in force (rudder or heading, as steered): fresh, stale (held) or none yet.
    pub order_state: OrderState,
    /// Seconds since the last valid order.
    pub order_age_s: Option<f64>,
    pub orders_accepted: u64,
    /// Orders ignored: NaN, out of range, not valid, or of the mode not steered.
    pub orders_rejected: u64,
    /// The autopilot's heading target \[rad\] (heading_order steering).
    pub heading_target_rad: Option<f64>,
    /// Labels of the faults active now.
    pub active_faults: Vec<String>,
    /// Sentences and garbage lines produced so far.
    pub lines: u64,
    /// The scenario's duration is reached.
    pub finished: bool,
}

/// One AIS transmission of a target, with the truth it reported.
#[derive(Debug, Clone, PartialEq)]
pub struct AisReport {
    pub mmsi: u32,
    /// ITU-R M.1371 message id: 1, 5, 18 or 24.
    pub message_type: u8,
    /// The target then (its state at the moment of the transmission).
    pub state: TargetState,
    /// The `!AIVDM` sentences of this transmission (also in `SimOutputs::lines`;
    /// empty when the AIS receiver is silenced by a fault).
    pub lines: Vec<String>,
}

/// One step's output.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOutputs {
    /// NMEA lines in sending order, without CR/LF.
    pub lines: Vec<String>,
    /// The ship at `now_s` (or at the scenario's end).
    pub truth: VesselState,
    /// The AIS transmissions of this step, in time order.
    pub ais: Vec<AisReport>,
    pub status: SimStatus,
}

/// Why the simulation cannot start or go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("{0}")]
    Params(#[from] ParamError),
    #[error("{0}")]
    Step(#[from] StepError),
    #[error("start UTC {0} s is not a time NMEA can write (1970…9999)")]
    Epoch(f64),
    #[error("AIS target {mmsi}: {reason}")]
    Target { mmsi: u32, reason: String },
}

/// The own ship's velocity over ground at the start \[m/s\] (north, east):
/// through the water, plus the current and the leeway at t = 0 — what an
/// encounter is placed against.
pub fn start_ground_velocity(
    ship: &ShipParams,
    start: &vessel_sim_model::InitialState,
    current: &[(f64, SetDrift)],
    wind: &[(f64, TrueWind)],
) -> Result<(f64, f64), ParamError> {
    // Waves do not move the CG (superposition), so they play no part here.
    let env = Environment { current: current_of(current), wind: wind_of(wind), waves: None };
    let s = *Vessel::new(ship.clone(), *start, env)?.state();
    Ok((s.ground_north_mps, s.ground_east_mps))
}

/// A target's transponder: its track, what is due next, its channel.
#[derive(Debug, Clone)]
struct Transponder {
    target: Target,
    track: Track,
    next_position_s: f64,
    next_static_s: f64,
    channel: AisChannel,
}

impl Transponder {
    fn next_due_s(&self) -> f64 {
        self.next_position_s.min(self.next_static_s)
    }

    /// This transmission's channel; the next goes on the other.
    fn take_channel(&mut self) -> AisChannel {
        let c = self.channel;
        self.channel = if c == AisChannel::A { AisChannel::B } else { AisChannel::A };
        c
    }
}

/// The state of the false echoes: when the next one is due.
#[derive(Debug, Clone)]
struct FalseEchoes {
    shallower_m: f64,
    every_s: f64,
    next_s: f64,
    rng: SplitMix64,
}

impl FalseEchoes {
    /// The random moment of window `k` (from k·every to (k + 1)·every).
    fn schedule(&mut self, window: f64) {
        self.next_s = (window + self.rng.next_f64()) * self.every_s;
    }
}

#[derive(Debug, Clone)]
struct Schedule {
    sentence: Sentence,
    rate_hz: f64,
    next_k: u64,
}

impl Schedule {
    fn due_s(&self) -> f64 {
        self.next_k as f64 / self.rate_hz
    }
}

/// Runtime state of one fault.
#[derive(Debug, Clone)]
struct FaultState {
    fault: Fault,
    /// frozen_heading: the heading reading held.
    frozen_rad: Option<f64>,
    /// garbage: lines emitted so far, and the generator.
    garbage_sent: u64,
    rng: SplitMix64,
}

/// The simulated ship with its instruments, faults and orders.
#[derive(Debug, Clone)]
pub struct Simulator {
    scenario: Scenario,
    vessel: Vessel,
    sensors: Sensors,
    epoch: Utc,
    schedules: Vec<Schedule>,
    faults: Vec<FaultState>,
    rudder_gate: OrderGate<f64>,
    heading_gate: OrderGate<HeadingTarget>,
    autopilot: Autopilot,
    /// The rudder order the gear is given \[rad\].
    rudder_order_rad: f64,
    lines: u64,
    transponders: Vec<Transponder>,
    /// The AIS receiver's sequential message id of multi-sentence messages (0–9).
    ais_sequence: u8,
    false_echoes: Option<FalseEchoes>,
}

fn current_of(list: &[(f64, SetDrift)]) -> Current {
    match list {
        [] => Current::None,
        [(_, c)] => Current::Constant { set_rad: c.set_rad, drift_mps: c.drift_mps },
        _ => {
            let list = list.to_vec();
            Current::Field(Arc::new(move |t, _| {
                list.iter().rev().find(|(at, _)| t >= *at).map_or((0.0, 0.0), |(_, c)| c.north_east())
            }))
        }
    }
}

fn wind_of(list: &[(f64, TrueWind)]) -> Wind {
    match list {
        [] => Wind::None,
        [(_, w)] => Wind::Constant { from_rad: w.from_rad, speed_mps: w.speed_mps },
        _ => {
            let list = list.to_vec();
            Wind::Field(Arc::new(move |t, _| {
                list.iter().rev().find(|(at, _)| t >= *at).map_or(TrueWind::default(), |(_, w)| *w)
            }))
        }
    }
}

impl Simulator {
    /// The scenario's ship at its start; NMEA times count from
    /// `start_utc_unix_s` (the scenario's `start_utc`, or the caller's clock).
    pub fn new(scenario: Scenario, start_utc_unix_s: f64) -> Result<Simulator, SimError> {
        let epoch = Utc::from_unix_s(start_utc_unix_s).ok_or(SimError::Epoch(start_utc_unix_s))?;
        let waves = scenario.waves.map(WaveYaw::new).transpose()?;
        let env = Environment { current: current_of(&scenario.current), wind: wind_of(&scenario.wind), waves };
        let vessel = Vessel::new(scenario.ship.clone(), scenario.start, env)?;
        let sensors = Sensors::new(scenario.sensors)?;
        let schedules = Sentence::ALL
            .iter()
            .map(|&s| Schedule { sentence: s, rate_hz: s.rate_hz(&scenario), next_k: 0 })
            .filter(|s| s.rate_hz > 0.0)
            .collect();
        let faults = scenario
            .faults
            .iter()
            .enumerate()
            // Stream 100 + i of the seed: apart from the model's sensor channels (0…12).
            .map(|(i, f)| FaultState {
                fault: *f,
                frozen_rad: None,
                garbage_sent: 0,
                rng: SplitMix64::derive(scenario.seed, 100 + i as u64),
            })
            .collect();
        let timeout = scenario.order_timeout_s;
        let autopilot = Autopilot::new(scenario.autopilot);
        let mut transponders = Vec::with_capacity(scenario.targets.len());
        for (i, target) in scenario.targets.iter().enumerate() {
            let track =
                Track::new(target).map_err(|e| SimError::Target { mmsi: target.mmsi, reason: e.to_string() })?;
            let first_s = 0.3 * (i % 10) as f64;
            transponders.push(Transponder {
                target: target.clone(),
                track,
                next_position_s: first_s,
                next_static_s: first_s,
                channel: AisChannel::A,
            });
        }
        // Stream 200 of the seed: apart from the sensor channels and the faults'.
        let false_echoes = scenario.sounder.as_ref().and_then(|s| s.false_echo).map(|f| {
            let mut e = FalseEchoes {
                shallower_m: f.shallower_m,
                every_s: f.every_s,
                next_s: 0.0,
                rng: SplitMix64::derive(scenario.seed, 200),
            };
            e.schedule(0.0);
            e
        });
        Ok(Simulator {
            vessel,
            sensors,
            epoch,
            schedules,
            faults,
            rudder_gate: OrderGate::new(timeout),
            heading_gate: OrderGate::new(timeout),
            autopilot,
            rudder_order_rad: scenario.start.rudder_rad,
            lines: 0,
            transponders,
            ais_sequence: 0,
            false_echoes,
            scenario,
        })
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    pub fn ship(&self) -> &ShipParams {
        self.vessel.params()
    }

    pub fn state(&self) -> &VesselState {
        self.vessel.state()
    }

    /// The end of the scenario \[s\], if it has one.
    pub fn end_s(&self) -> Option<f64> {
        self.scenario.duration_s
    }

    /// Advances to simulation time `now_s` (seconds since the start; the
    /// binary passes real elapsed time). The first call (at any `now_s` ≥ 0)
    /// sends the epoch-0 sentences; a `now_s` before the last one, or past
    /// the end, produces nothing new.
    pub fn step(&mut self, inputs: &SimInputs, now_s: f64) -> Result<SimOutputs, SimError> {
        let t0 = self.vessel.state().time_s;
        let end = self.scenario.duration_s.unwrap_or(f64::INFINITY);
        let now = if now_s.is_finite() { now_s.min(end) } else { t0 };
        self.take_orders(inputs, now.max(t0));
        let mut lines = Vec::new();
        let mut ais = Vec::new();
        if now >= t0 {
            for s in &mut self.schedules {
                if s.due_s() < now - MAX_CATCH_UP_S {
                    s.next_k = ((now - MAX_CATCH_UP_S) * s.rate_hz).ceil().max(0.0) as u64;
                }
            }
            for x in &mut self.transponders {
                // Reports more than the catch-up behind are skipped, not sent in a burst.
                while x.next_position_s < now - MAX_CATCH_UP_S {
                    x.next_position_s = x.track.next_report_s(x.next_position_s);
                }
                while x.next_static_s < now - MAX_CATCH_UP_S {
                    x.next_static_s += STATIC_INTERVAL_S;
                }
            }
            if now > t0 {
                self.steer(now - t0);
            }
            loop {
                let due = self.schedules.iter().map(Schedule::due_s).fold(f64::INFINITY, f64::min);
                let due_ais = self.transponders.iter().map(Transponder::next_due_s).fold(f64::INFINITY, f64::min);
                if due.min(due_ais) > now + SAME_TIME_S {
                    break;
                }
                if due_ais + SAME_TIME_S < due {
                    self.emit_ais(due_ais, &mut lines, &mut ais)?;
                    continue;
                }
                let te = due.clamp(self.vessel.state().time_s, now);
                self.advance_to(te)?;
                let state = *self.vessel.state();
                let depth =
                    self.scenario.sounder.as_ref().map(|s| s.below_transducer_m(&state.position, state.heading_rad));
                let reading = self.sensors.read_at_depth(&state, depth);
                self.emit_epoch(te, &reading, &mut lines);
            }
            self.advance_to(now)?;
            self.garbage(t0, now, &mut lines);
        }
        self.lines += lines.len() as u64;
        Ok(SimOutputs { lines, truth: *self.vessel.state(), ais, status: self.status(now.max(t0)) })
    }

    /// Status at simulation time `now_s` (for /diagnostics between steps).
    pub fn status(&self, now_s: f64) -> SimStatus {
        let (state, age, accepted, rejected, target) = match self.scenario.steering {
            Steering::RudderOrder => (
                self.rudder_gate.state(now_s),
                self.rudder_gate.age_s(now_s),
                self.rudder_gate.accepted(),
                self.rudder_gate.rejected() + self.heading_gate.rejected(),
                None,
            ),
            Steering::HeadingOrder => (
                self.heading_gate.state(now_s),
                self.heading_gate.age_s(now_s),
                self.heading_gate.accepted(),
                self.heading_gate.rejected() + self.rudder_gate.rejected(),
                Some(self.heading_target().heading_rad),
            ),
        };
        let t = self.vessel.state().time_s;
        SimStatus {
            time_s: t,
            steering: self.scenario.steering,
            rudder_order_rad: self.rudder_order_rad,
            order_state: state,
            order_age_s: age,
            orders_accepted: accepted,
            orders_rejected: rejected,
            heading_target_rad: target,
            active_faults: self.faults.iter().filter(|f| f.fault.active(t)).map(|f| f.fault.label()).collect(),
            lines: self.lines,
            finished: self.scenario.duration_s.is_some_and(|d| t >= d),
        }
    }

    fn take_orders(&mut self, inputs: &SimInputs, now_s: f64) {
        let ship = self.vessel.params().clone();
        // Orders of the mode not steered are counted as rejected (the gate of the other mode sees them).
        for o in &inputs.rudder_orders {
            let valid = valid_rudder_order(o.rudder_rad, &ship);
            self.rudder_gate.offer(valid.filter(|_| self.scenario.steering == Steering::RudderOrder), now_s);
        }
        for o in &inputs.heading_orders {
            let valid = valid_heading_order(o, &ship);
            self.heading_gate.offer(valid.filter(|_| self.scenario.steering == Steering::HeadingOrder), now_s);
        }
    }

    /// The autopilot's target: the last valid heading order, else the start heading.
    fn heading_target(&self) -> HeadingTarget {
        self.heading_gate.order().unwrap_or(HeadingTarget {
            heading_rad: self.scenario.start.heading_rad,
            rate_of_turn_radps: 0.0,
            rudder_limit_rad: self.vessel.params().rudder.max_angle_rad,
        })
    }

    /// Sets the rudder order for the coming step of `dt_s`.
    fn steer(&mut self, dt_s: f64) {
        self.rudder_order_rad = match self.scenario.steering {
            // Held when stale; amidships before the first order.
            Steering::RudderOrder => self.rudder_gate.order().unwrap_or(0.0),
            Steering::HeadingOrder => {
                let target = self.heading_target();
                let state = *self.vessel.state();
                let ship = self.vessel.params().clone();
                self.autopilot.rudder(&target, &state, &ship, dt_s)
            }
        };
    }

    fn advance_to(&mut self, t_s: f64) -> Result<(), SimError> {
        let dt = t_s - self.vessel.state().time_s;
        if dt > 1e-9 {
            self.vessel.step(&Inputs::rudder(self.rudder_order_rad), dt)?;
        }
        Ok(())
    }

    /// The sentences due at epoch `te` (advancing their schedules).
    fn emit_epoch(&mut self, te: f64, r: &SensorReadings, lines: &mut Vec<String>) {
        let utc = Utc::from_unix_s(self.epoch.unix_s() + te).unwrap_or(self.epoch);
        let active: Vec<Fault> = self.faults.iter().map(|f| f.fault).filter(|f| f.active(te)).collect();
        // frozen_heading holds the reading of its first epoch; released when it ends.
        for f in &mut self.faults {
            if f.fault.kind == FaultKind::FrozenHeading {
                f.frozen_rad = if f.fault.active(te) { Some(f.frozen_rad.unwrap_or(r.heading_rad)) } else { None };
            }
        }
        let frozen = self.faults.iter().find_map(|f| f.frozen_rad);
        let silent = |g: SensorGroup| active.iter().any(|f| f.kind == FaultKind::Silent(g));
        let dropout = active.iter().any(|f| f.kind == FaultKind::GnssDropout);
        let jump_m: f64 =
            active.iter().map(|f| if let FaultKind::PositionJump { jump_m } = f.kind { jump_m } else { 0.0 }).sum();
        let position = if jump_m != 0.0 {
            offset_ned(&Ellipsoid::WGS84, &r.gnss.position, &Vector3::new(jump_m, 0.0, 0.0))
        } else {
            r.gnss.position
        };
        let heading = frozen.unwrap_or(r.heading_rad);
        let rate = if frozen.is_some() { 0.0 } else { r.rate_of_turn_radps };
        let bottom_lost = active.iter().any(|f| f.kind == FaultKind::BottomLost);
        let offset_m = self.scenario.sounder.as_ref().map_or(0.0, |s| s.offset_m);
        let dpt_due = self.schedules.iter().any(|s| s.sentence == Sentence::Dpt && s.due_s() <= te + SAME_TIME_S);
        let mut depth = r.depth_m;
        if dpt_due
            && let Some(e) = &mut self.false_echoes
            && te >= e.next_s
        {
            depth = depth.map(|d| (d - e.shallower_m).max(0.0));
            // One per window: the next in the window after this one's.
            let window = (e.next_s / e.every_s).floor() + 1.0;
            e.schedule(window.max((te / e.every_s).floor()));
        }
        let depth = if bottom_lost { None } else { depth };
        let sigma = self.scenario.sensors.noise;
        for s in &mut self.schedules {
            if s.due_s() > te + SAME_TIME_S {
                continue;
            }
            s.next_k += 1;
            let sentence = s.sentence;
            if silent(sentence.group())
                || (dropout && matches!(sentence, Sentence::Gst | Sentence::Gga | Sentence::Rmc | Sentence::Vtg))
            {
                continue;
            }
            let talker = sentence.talker();
            lines.push(match sentence {
                Sentence::Zda => nmea::zda(talker, utc),
                // A receiver never reports a zero σ; 1 cm is an RTK fix.
                Sentence::Gst => {
                    nmea::gst(talker, utc, sigma.gnss_horizontal_m.max(0.01), sigma.gnss_vertical_m.max(0.01))
                }
                Sentence::Gga => nmea::gga(talker, utc, &position, FIX_QUALITY, position.alt_m, 0.0),
                Sentence::Rmc => nmea::rmc(talker, utc, &position, r.gnss.sog_mps, r.gnss.cog_rad),
                Sentence::Vtg => nmea::vtg(talker, r.gnss.sog_mps, r.gnss.cog_rad),
                Sentence::Rot => nmea::rot(talker, rate),
                Sentence::Hdt => nmea::hdt(talker, heading),
                Sentence::Vhw => nmea::vhw(talker, Some(heading), r.water_speed_longitudinal_mps),
                Sentence::Vbw => nmea::vbw(talker, r.water_speed_longitudinal_mps, r.water_speed_transverse_mps),
                Sentence::Mwv => nmea::mwv(talker, r.apparent_wind_angle_rad, r.apparent_wind_speed_mps),
                Sentence::Rsa => nmea::rsa(talker, r.rudder_angle_rad),
                Sentence::Dpt => nmea::dpt(talker, depth, offset_m),
            });
        }
    }

    /// The AIS transmissions due at `t_s`: each target's position report,
    /// then its static data.
    fn emit_ais(&mut self, t_s: f64, lines: &mut Vec<String>, reports: &mut Vec<AisReport>) -> Result<(), SimError> {
        let utc = Utc::from_unix_s(self.epoch.unix_s() + t_s).unwrap_or(self.epoch);
        let receiver_off =
            self.faults.iter().any(|f| f.fault.kind == FaultKind::Silent(SensorGroup::Ais) && f.fault.active(t_s));
        for x in &mut self.transponders {
            let position_due = x.next_position_s <= t_s + SAME_TIME_S;
            let static_due = x.next_static_s <= t_s + SAME_TIME_S;
            if !(position_due || static_due) {
                continue;
            }
            if x.target.silent_from_s.is_some_and(|s| t_s >= s) {
                // The transponder is off for good.
                (x.next_position_s, x.next_static_s) = (f64::INFINITY, f64::INFINITY);
                continue;
            }
            let mmsi = x.target.mmsi;
            let fail = |reason: String| SimError::Target { mmsi, reason };
            let state = x.track.at(t_s).map_err(|e| fail(e.to_string()))?;
            let mut messages = Vec::new();
            if position_due {
                let message_type = if x.target.class == AisClass::A { 1 } else { 18 };
                messages.push((message_type, ais_out::position_report(&x.target, &state, utc.second())));
                x.next_position_s = x.track.next_report_s(t_s);
            }
            if static_due {
                let message_type = if x.target.class == AisClass::A { 5 } else { 24 };
                messages.extend(ais_out::static_reports(&x.target).into_iter().map(|m| (message_type, m)));
                x.next_static_s = t_s + STATIC_INTERVAL_S;
            }
            for (message_type, message) in messages {
                let channel = x.take_channel();
                let sentences = ais_out::sentences(message.as_ref(), channel, self.ais_sequence)
                    .map_err(|e| fail(e.to_string()))?;
                if sentences.len() > 1 {
                    self.ais_sequence = (self.ais_sequence + 1) % 10;
                }
                let sentences = if receiver_off { Vec::new() } else { sentences };
                lines.extend(sentences.iter().cloned());
                reports.push(AisReport { mmsi, message_type, state, lines: sentences });
            }
        }
        Ok(())
    }

    /// Garbage lines of the active garbage faults over (t0, t1]: by time t a
    /// fault has produced ⌊rate·(t − at)⌋ lines.
    fn garbage(&mut self, t0: f64, t1: f64, lines: &mut Vec<String>) {
        let heading = self.vessel.state().heading_rad;
        for f in &mut self.faults {
            let FaultKind::Garbage { lines_per_s } = f.fault.kind else { continue };
            let (start, end) = (f.fault.at_s, f.fault.at_s + f.fault.duration_s);
            if t1 < start || t0 >= end {
                continue;
            }
            // Until the end of the fault (exclusive): the line due exactly at the end is not sent.
            let upto = t1.min(end - SAME_TIME_S);
            let due = ((upto - start).max(0.0) * lines_per_s + SAME_TIME_S).floor() as u64 + u64::from(upto >= start);
            while f.garbage_sent < due {
                lines.push(garbage_line(&mut f.rng, heading));
                f.garbage_sent += 1;
            }
        }
    }
}

/// One line a bridge must refuse: a real-looking sentence with a wrong
/// checksum, one cut before its checksum, printable noise that is not a
/// sentence, or bytes that are not ASCII (a baud-rate mismatch).
pub fn garbage_line(rng: &mut SplitMix64, heading_rad: f64) -> String {
    let good = nmea::hdt("HE", heading_rad);
    match rng.next_u64() % 4 {
        0 => {
            let (body, sum) = good.split_at(good.len() - 2);
            let wrong = u8::from_str_radix(sum, 16).unwrap_or(0) ^ (1 + (rng.next_u64() % 255) as u8);
            format!("{body}{wrong:02X}")
        }
        1 => good[..good.len() - 3 - (rng.next_u64() % 4) as usize].to_owned(),
        2 => {
            const CHARS: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789 ,.";
            let n = 10 + (rng.next_u64() % 50) as usize;
            // Starts with a letter: not a comment ('#'), not a sentence ('$', '!'), not a TAG block ('\').
            let mut s = String::from("X");
            s.extend((1..n).map(|_| char::from(CHARS[(rng.next_u64() % CHARS.len() as u64) as usize])));
            s
        }
        _ => {
            let n = 5 + (rng.next_u64() % 30) as usize;
            (0..n).map(|_| char::from_u32(0xA0 + (rng.next_u64() % 0x5F) as u32).unwrap_or('\u{FFFD}')).collect()
        }
    }
}

/// The antenna position of `state` with the scenario's lever arm (for tests
/// and for comparing the GGA position with the truth).
pub fn antenna_position(scenario: &Scenario, state: &VesselState) -> GeoPoint {
    vessel_sim_model::sensors::antenna_position(state, &scenario.sensors.lever_arm_body())
}
