//! The wave filter alone, fed a known low-frequency heading plus the
//! simulator's wave yaw (vessel-sim-model's spectrum) and gyro noise: the
//! frequency estimate converges to the encounter frequency, the low-frequency
//! heading follows a turn and a heading-loop-frequency sinusoid with little
//! lag, and bad readings are refused or start the observer again.
//!
//! Run with `--nocapture` for the measured figures.

use std::f64::consts::TAU;
use track_controller_engine::WaveFilterParams;
use track_controller_engine::wave_filter::{Measurement, Note, WaveFilter};
use usv_navmath::angle::{ssa, wrap_2pi};
use vessel_sim_model::rng::{Gaussian, SplitMix64};
use vessel_sim_model::{WaveYaw, WaveYawSpec};

const DT: f64 = 0.2;
/// The closed-loop tests' ship: first-order Nomoto fitted to the example
/// container ship (K, T = T1 + T2) — the filter's model.
const K: f64 = 0.0743;
const T: f64 = 36.0;
/// Its second time constant: the filter's `rudder_lag_ratio` is T2 / T.
const T2: f64 = 6.0;

fn sea(rms_deg: f64, period_s: f64) -> WaveYaw {
    WaveYaw::new(WaveYawSpec { rms_rad: rms_deg.to_radians(), peak_period_s: period_s, damping: 0.1, seed: 17 })
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Gyro noise as the closed-loop tests have it: 0.1°, 0.01°/s.
struct Gyro {
    heading: Gaussian,
    rate: Gaussian,
}

impl Gyro {
    fn new() -> Gyro {
        Gyro { heading: Gaussian::new(SplitMix64::derive(3, 0)), rate: Gaussian::new(SplitMix64::derive(3, 1)) }
    }

    fn read(&mut self, t: f64, heading_rad: f64, rate_radps: f64) -> Measurement {
        Measurement {
            heading_rad: wrap_2pi(heading_rad + self.heading.sample(0.1f64.to_radians())),
            rate_radps: Some(rate_radps + self.rate.sample(0.01f64.to_radians())),
            time_s: t,
        }
    }
}

fn filter() -> WaveFilter {
    WaveFilter::new(WaveFilterParams { rudder_lag_ratio: T2 / T, ..WaveFilterParams::default() }, K, T)
}

#[test]
fn the_frequency_estimate_converges_to_the_encounter_frequency() {
    let p = WaveFilterParams::default();
    println!(
        "range {:.2}–{:.2} rad/s, start {:.2} rad/s, forgetting {:.0} s; 1.5° RMS seas, 30 min each",
        p.min_frequency_radps, p.max_frequency_radps, p.initial_frequency_radps, p.adaptation_time_s
    );
    println!(
        "{:>7} {:>7} {:>14} {:>10} {:>10} {:>15} {:>12}",
        "period", "ω₀", "mean ω̂ >10 min", "sd", "worst", "first within 5 %", "yaw RMS est"
    );
    for period_s in [5.0, 8.0, 12.0, 18.0] {
        let w0 = TAU / period_s;
        let waves = sea(1.5, period_s);
        let mut f = filter();
        let mut gyro = Gyro::new();
        let mut first_within: Option<f64> = None;
        let (mut sum, mut sum2, mut n, mut worst) = (0.0, 0.0, 0.0, 0.0f64);
        for k in 0..9000 {
            let t = k as f64 * DT;
            let (yaw, rate) = waves.at(t);
            let (e, notes) = f.step(gyro.read(t, 1.0 + yaw, rate), 0.0, DT);
            assert!(notes.is_empty(), "{notes:?}");
            let err = (e.expect("estimate").frequency_radps - w0) / w0;
            if err.abs() < 0.05 {
                first_within.get_or_insert(t);
            }
            if t >= 600.0 {
                sum += err;
                sum2 += err * err;
                n += 1.0;
                worst = worst.max(err.abs());
            }
        }
        let mean = sum / n;
        let sd = (sum2 / n - mean * mean).sqrt();
        let rms_deg = f.estimate().expect("estimate").wave_yaw_rms_rad.to_degrees();
        let first = first_within.unwrap_or(f64::INFINITY);
        println!(
            "{period_s:>5.0} s {w0:>7.3} {:>+13.1} % {:>8.1} % {:>8.1} % {first:>13.0} s {rms_deg:>10.2}°",
            100.0 * mean,
            100.0 * sd,
            100.0 * worst
        );
        // From 0.6 rad/s to within 5 % in two minutes at most, then on
        // average within 5 % (the estimate scatters by a few % over a
        // forgetting time of a random sea, more for the longer periods).
        assert!(first <= 120.0, "{period_s} s: first within 5 % at {first} s");
        assert!(mean.abs() < 0.05, "{period_s} s: mean error {:.1} %", 100.0 * mean);
        assert!(worst < 0.2, "{period_s} s: worst error {:.1} %", 100.0 * worst);
        // The resonator sees 47–76 % of the spectrum's variance (more of the short seas').
        assert!(rms_deg > 0.6 * 1.5 && rms_deg < 1.1 * 1.5, "{period_s} s: yaw RMS {rms_deg:.2}°");
    }
}

/// A second-order Nomoto ship, r = K·δ / ((1 + T1·s)(1 + T2·s)), stepped
/// exactly with the rudder held (two first-order lags in a row, the second
/// fed the first's mean over the step).
struct Ship {
    k: f64,
    t1: f64,
    t2: f64,
    lagged: f64,
    psi: f64,
    r: f64,
}

impl Ship {
    fn step(&mut self, rudder: f64) {
        let e2 = (-DT / self.t2).exp();
        let lagged_next = e2 * self.lagged + (1.0 - e2) * rudder;
        let u = 0.5 * (self.lagged + lagged_next);
        self.lagged = lagged_next;
        let e1 = (-DT / self.t1).exp();
        let r_next = e1 * self.r + self.k * (1.0 - e1) * u;
        self.psi += self.t1 * (1.0 - e1) * self.r + self.k * (DT - self.t1 * (1.0 - e1)) * u;
        self.r = r_next;
    }
}

/// A ship turning at ~0.5°/s: the rudder ordered to 10° at t = 200 s, to 0 at
/// 400 s, at the steering gear's 2.3°/s. The ship is the closed-loop tests'
/// (T1 = 30 s, T2 = 6 s, the filter told T = 36 s and T2 = 6 s) with K 30 %
/// lower than the filter's (what Norrbin's term does at 10°): the filter's
/// model is wrong in the turn, as at sea.
#[test]
fn the_low_frequency_heading_follows_a_turn() {
    let waves = sea(1.5, 8.0);
    let mut f = filter();
    let mut gyro = Gyro::new();
    let mut ship = Ship { k: 0.7 * K, t1: 30.0, t2: 6.0, lagged: 0.0, psi: 0.5, r: 0.0 };
    let (mut worst, mut sum2, mut n, mut worst_rate) = (0.0f64, 0.0, 0.0, 0.0f64);
    let (mut raw2, mut ramp_err, mut ramp_rate, mut ramp_n) = (0.0, 0.0, 0.0, 0.0);
    let mut rudder: f64 = 0.0;
    for k in 0..4000 {
        let t = k as f64 * DT;
        let order = if (200.0..400.0).contains(&t) { 10f64.to_radians() } else { 0.0 };
        let step = 2.3f64.to_radians() * DT;
        rudder += (order - rudder).clamp(-step, step);
        ship.step(rudder);
        let (psi, r) = (ship.psi, ship.r);
        let (yaw, yaw_rate) = waves.at(t);
        let (est, _) = f.step(gyro.read(t, psi + yaw, r + yaw_rate), rudder, DT);
        let est = est.expect("estimate");
        if t >= 120.0 {
            let err = ssa(est.heading_rad - psi);
            worst = worst.max(err.abs());
            worst_rate = worst_rate.max((est.rate_radps - r).abs());
            sum2 += err * err;
            raw2 += yaw * yaw;
            n += 1.0;
        }
        // The ramp: from 100 s after the rudder went over, the ship turns at 96–100 % of her steady rate.
        if (300.0..400.0).contains(&t) {
            ramp_err += ssa(est.heading_rad - psi);
            ramp_rate += r;
            ramp_n += 1.0;
        }
    }
    let (ramp_err, ramp_rate) = (ramp_err / ramp_n, ramp_rate / ramp_n);
    let rms = (sum2 / n).sqrt().to_degrees();
    println!(
        "turn at {:.2}°/s through {:.2}° RMS of wave yaw: LF heading error RMS {rms:.3}°, max {:.3}°, \
         rate error max {:.4}°/s; on the ramp the estimate is {:+.3}° off = {:+.2} s of lag",
        ramp_rate.to_degrees(),
        (raw2 / n).sqrt().to_degrees(),
        worst.to_degrees(),
        worst_rate.to_degrees(),
        ramp_err.to_degrees(),
        -ramp_err / ramp_rate
    );
    // Measured 0.33° at worst (while the gain error is learnt at the turn's
    // start), 0.06° RMS, 0.05°/s; on the ramp no lag to speak of.
    assert!(worst.to_degrees() < 0.5, "max LF heading error {:.3}°", worst.to_degrees());
    assert!(rms < 0.15, "LF heading error RMS {rms:.3}°");
    assert!(worst_rate.to_degrees() < 0.08, "max LF rate error {:.4}°/s", worst_rate.to_degrees());
    assert!((ramp_err / ramp_rate).abs() < 0.5, "lag on the ramp {:.2} s", -ramp_err / ramp_rate);
}

/// The phase lag of the low-frequency heading at the heading loop's
/// natural frequency (0.1 rad/s in the closed-loop tests): the ship of the
/// turn test swung by a rudder of ±5° at 0.1 rad/s, with and without waves,
/// with the filter's K right (at these small rates the simulated ship is
/// linear) and 30 % off.
#[test]
fn the_phase_lag_at_the_heading_loop_frequency_is_small() {
    let wb = 0.1;
    for (rms_deg, k_ship) in [(0.0f64, K), (1.5, K), (0.0, 0.7 * K), (1.5, 0.7 * K)] {
        let waves = sea(rms_deg, 8.0);
        let mut f = filter();
        let mut gyro = Gyro::new();
        let mut ship = Ship { k: k_ship, t1: 30.0, t2: 6.0, lagged: 0.0, psi: 1.0, r: 0.0 };
        // Fits of the true and the estimated heading to a·sin + b·cos + c.
        let fit = |rows: &[(f64, f64)]| {
            let m = nalgebra::Matrix3::from_fn(|i, j| {
                rows.iter().map(|(t, _)| basis(wb, *t)[i] * basis(wb, *t)[j]).sum::<f64>()
            });
            let v = nalgebra::Vector3::from_fn(|i, _| rows.iter().map(|(t, y)| basis(wb, *t)[i] * y).sum::<f64>());
            m.lu().solve(&v).expect("fit")
        };
        let (mut truth, mut estimate) = (Vec::new(), Vec::new());
        for k in 0..9000 {
            let t = k as f64 * DT;
            let rudder = 5f64.to_radians() * (wb * t).sin();
            ship.step(rudder);
            let (yaw, yaw_rate) = waves.at(t);
            let (est, _) = f.step(gyro.read(t, ship.psi + yaw, ship.r + yaw_rate), rudder, DT);
            if t >= 600.0 {
                truth.push((t, ssa(ship.psi - 1.0)));
                estimate.push((t, ssa(est.expect("estimate").heading_rad - 1.0)));
            }
        }
        let (a, b) = (fit(&truth), fit(&estimate));
        // Phase of a·sin + b·cos is atan2(b, a); a lag is a smaller phase.
        let lag_deg = -ssa(b[1].atan2(b[0]) - a[1].atan2(a[0])).to_degrees();
        let gain = b[0].hypot(b[1]) / a[0].hypot(a[1]);
        println!(
            "{rms_deg}° RMS waves, ship's K {:.0} % of the filter's: heading swinging ±{:.2}° at {wb} rad/s: \
             estimate's gain {gain:.3}, phase lag {lag_deg:.2}°",
            100.0 * k_ship / K,
            a[0].hypot(a[1]).to_degrees()
        );
        // The gain error state takes the 30 % out: the same bounds for both.
        assert!(lag_deg.abs() < 1.0, "lag {lag_deg:.2}°");
        assert!((gain - 1.0).abs() < 0.02, "gain {gain:.4}");
    }
}

fn basis(w: f64, t: f64) -> [f64; 3] {
    [(w * t).sin(), (w * t).cos(), 1.0]
}

#[test]
fn bad_readings_are_refused_and_a_real_jump_restarts_the_observer() {
    let waves = sea(1.5, 8.0);
    let mut f = filter();
    let mut gyro = Gyro::new();
    let mut refused = 0;
    let mut restarted = Vec::new();
    for k in 0..2000 {
        let t = k as f64 * DT;
        let (yaw, rate) = waves.at(t);
        // A gyro changed over at 200 s, reading 30° more from then on.
        let offset = if t >= 200.0 { 30f64.to_radians() } else { 0.0 };
        let mut m = gyro.read(t, 1.0 + offset + yaw, rate);
        // A non-finite rate of turn now and then is dropped, the heading used.
        if k % 97 == 0 {
            m.rate_radps = Some(f64::NAN);
        }
        let (est, notes) = f.step(m, 0.0, DT);
        for n in notes {
            match n {
                Note::Refused(_) => refused += 1,
                Note::Restarted(why) => restarted.push((t, why)),
            }
        }
        let e = est.expect("an estimate every step");
        assert!(e.heading_rad.is_finite() && e.rate_radps.is_finite() && (0.0..TAU).contains(&e.heading_rad));
        // Started again from a reading with the wave yaw in it: within a
        // few wave periods the low-frequency heading is the new one.
        if t > 240.0 {
            assert!(ssa(e.heading_rad - 1.0 - offset).abs() < 0.5f64.to_radians(), "{t}: {e:?}");
        }
    }
    // Refused for 2 s at 5 Hz (10 readings), then started again on the new heading.
    assert_eq!(restarted.len(), 1, "{restarted:?}");
    assert!((restarted[0].0 - 202.0).abs() < 0.01, "{restarted:?}");
    assert_eq!(refused, 11);
    assert_eq!((f.refused(), f.restarts()), (11, 1));
    // The frequency learnt before the jump is kept.
    assert!((f.estimate().expect("estimate").frequency_radps - TAU / 8.0).abs() < 0.05 * TAU / 8.0);
    // A non-finite heading (never passed by the engine) or a loss ends the estimate ...
    let (e, _) = f.step(Measurement { heading_rad: f64::NAN, rate_radps: None, time_s: 500.0 }, 0.0, DT);
    assert!(e.is_none());
    // ... and the next reading starts it from the measurement, without a jump in between.
    let (e, notes) = f.step(Measurement { heading_rad: 2.0, rate_radps: None, time_s: 501.0 }, 0.0, DT);
    assert!(notes.is_empty());
    assert_eq!(e.map(|e| e.heading_rad), Some(2.0));
}

#[test]
fn without_a_rate_of_turn_the_heading_alone_is_filtered() {
    let waves = sea(1.5, 8.0);
    let mut f = filter();
    let mut gyro = Gyro::new();
    let mut sum2 = 0.0;
    let mut n = 0.0;
    for k in 0..4000 {
        let t = k as f64 * DT;
        let (yaw, rate) = waves.at(t);
        let m = Measurement { rate_radps: None, ..gyro.read(t, 1.0 + yaw, rate) };
        let (e, _) = f.step(m, 0.0, DT);
        if t >= 400.0 {
            let e = e.expect("estimate");
            sum2 += ssa(e.heading_rad - 1.0).powi(2);
            n += 1.0;
        }
    }
    let rms = (sum2 / n).sqrt().to_degrees();
    let w = f.estimate().expect("estimate").frequency_radps;
    println!(
        "heading only: ω̂ {w:.3} rad/s (ω₀ {:.3}), LF heading error RMS {rms:.3}° against 1.5° of wave yaw",
        TAU / 8.0
    );
    assert!((w - TAU / 8.0).abs() < 0.1 * TAU / 8.0);
    assert!(rms < 0.5, "{rms}");
}

mod common;

/// In the engine: the filter runs in every mode, a heading hold starts from
/// the low-frequency heading (not from the yaw of the moment), a jump of the
/// gyro is refused and then followed, and `enabled: false` is the raw gyro.
#[test]
fn in_the_engine_holds_start_from_the_low_frequency_heading_and_jumps_are_reported() {
    use common::{command, engine, feed, gyro, time};
    use track_controller_engine::{Input, Mode, Params};
    use usv_msgs::usv::ControlCommand;

    let amplitude = 2f64.to_radians();
    let w = TAU / 8.0;
    let base = 1.0;
    // Stopped for 300 s in a regular sea; at 300 s the wave yaw is at its crest (+2°).
    let crest_t = 300.0;
    let phase = |t: f64| w * (t - crest_t) + std::f64::consts::FRAC_PI_2;
    for enabled in [true, false] {
        let params =
            Params { wave_filter: WaveFilterParams { enabled, ..WaveFilterParams::default() }, ..Params::default() };
        let mut e = engine(params);
        let mut t = 0.0;
        while t <= crest_t + 1e-9 {
            let (yaw, rate) = (amplitude * phase(t).sin(), amplitude * w * phase(t).cos());
            assert!(feed(&mut e, Input::Heading(gyro(time(t), base + yaw, rate)), t).rejected.is_empty());
            let o = feed(&mut e, Input::Tick, t);
            assert!(o.rejected.is_empty() && o.events.is_empty(), "{:?} {:?}", o.rejected, o.events);
            t += DT;
        }
        assert_eq!(e.mode(), Mode::Stop);
        let o = feed(&mut e, Input::Command(command(ControlCommand::MODE_HEADING)), crest_t);
        assert_eq!(e.mode(), Mode::Heading, "{:?}", o.events);
        let order = feed(&mut e, Input::Tick, crest_t + DT).heading.expect("heading order");
        let off_deg = ssa(order.heading_rad - base).to_degrees();
        println!(
            "filter {enabled}: heading hold taken on the crest of a 2° wave yaw holds {off_deg:+.2}° off the mean heading"
        );
        if enabled {
            assert!(off_deg.abs() < 0.2, "{off_deg}");
            let est = e.wave_estimate().expect("estimate");
            assert!((est.frequency_radps - w).abs() < 0.05 * w, "{est:?}");
        } else {
            assert!((off_deg - 2.0).abs() < 0.05, "{off_deg}");
            assert!(e.wave_estimate().is_none());
        }
    }

    // A gyro 30° off from 400 s (changed over): refused for 2 s, then followed.
    let mut e = engine(Params::default());
    let (mut refused, mut restarts) = (0, 0);
    for k in 0..3000 {
        let t = k as f64 * DT;
        let jump = if t >= 400.0 { 30f64.to_radians() } else { 0.0 };
        feed(
            &mut e,
            Input::Heading(gyro(time(t), base + jump + amplitude * (w * t).sin(), amplitude * w * (w * t).cos())),
            t,
        );
        let o = feed(&mut e, Input::Tick, t);
        refused += o.rejected.iter().filter(|r| r.contains("wave filter")).count();
        restarts += o.events.iter().filter(|r| r.contains("wave filter restarted")).count();
        let r = o.rudder.expect("rudder order").rudder_rad;
        assert!(r.is_finite());
    }
    assert_eq!((refused, restarts), (11, 1));
    assert!(
        ssa(e.wave_estimate().expect("estimate").heading_rad - base - 30f64.to_radians()).abs() < 0.5f64.to_radians()
    );
    // A non-finite heading never gets to the filter: the engine refuses it.
    let o = feed(&mut e, Input::Heading(gyro(time(600.0), f64::NAN, 0.0)), 600.0);
    assert_eq!(o.rejected.len(), 1);
    assert!(e.wave_estimate().is_some_and(|w| w.heading_rad.is_finite()));
}
