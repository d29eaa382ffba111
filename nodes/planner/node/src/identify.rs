//! `planner identify --bag DIR [--ship FILE --draught M] [--out ship.yaml]`:
//! the ship's turning model from a recorded bag (planner_engine::identify),
//! printed for people and, with `--out`, written into the ship file's
//! turning table for the draught the bag was recorded at.
//!
//! Read from the bag (vessel-bag's reader, the stack's topics under the
//! namespace): `sensors/heading` (Heading: heading, ROT where valid; without
//! it `nav/cg`'s heading and rate), `control/rudder_order` (RudderOrder) or
//! `sensors/rudder` (Rudder: the starboard or single rudder, the mean of
//! both when both are valid), `sensors/water_speed` (WaterSpeed:
//! longitudinal, and transverse where valid) or `nav/cg`'s speed over ground,
//! and `nav/cg`'s positions. Times are header stamps. Messages that do not
//! decode or carry non-finite numbers are counted and left out.

use clap::{Args as ClapArgs, ValueEnum};
use planner_engine::identify::{
    HeadingSample, IdentifySettings, PositionSample, Record, RudderSource, SpeedSource, identify, report, ship_edit,
};
use std::path::{Path, PathBuf};
use usv_msgs::topics;
use usv_msgs::usv::{CgState, Heading, Rudder, RudderOrder, WaterSpeed};
use usv_navmath::GeoPoint;
use vessel_bag::voyage::{absolute_name, decode_cdr};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RudderChoice {
    /// The order if the bag has control/rudder_order, else the indicator.
    Auto,
    Order,
    Feedback,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SpeedChoice {
    /// Through the water if the bag has sensors/water_speed, else over ground.
    Auto,
    Water,
    Ground,
}

#[derive(Debug, ClapArgs)]
pub struct IdentifyArgs {
    /// The bag: a rosbag2 directory (MCAP) or a single .mcap file.
    #[arg(long)]
    pub bag: PathBuf,
    /// Ship file (YAML): its length for the IMO criteria, and the file whose
    /// turning table --out writes.
    #[arg(long)]
    pub ship: Option<PathBuf>,
    /// Mean draught the bag was recorded at [m]: picks the table (loaded or
    /// ballast) --out writes.
    #[arg(long)]
    pub draught: Option<f64>,
    /// Write the ship file with the identified turning rows here (may be the
    /// --ship file itself). Needs --ship and --draught.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Rudder series: the order (the planner's model includes the steering
    /// gear then) or the angle indicator.
    #[arg(long, value_enum, default_value = "auto")]
    pub rudder: RudderChoice,
    /// Speed series for the speed scaling.
    #[arg(long, value_enum, default_value = "auto")]
    pub speed: SpeedChoice,
    /// Ship's length [m] for the IMO criteria (default: the ship file's Lpp).
    #[arg(long = "length-m")]
    pub length_m: Option<f64>,
    /// Vessel namespace the topics were recorded under.
    #[arg(long, default_value = usv_node::cli::DEFAULT_NAMESPACE, env = "USV_NAMESPACE")]
    pub namespace: String,
}

/// The series decoded from a bag, with stamps in ns.
#[derive(Default)]
struct Decoded {
    heading: Vec<(i64, Heading)>,
    cg: Vec<(i64, CgState)>,
    rudder: Vec<(i64, Rudder)>,
    order: Vec<(i64, RudderOrder)>,
    water: Vec<(i64, WaterSpeed)>,
    undecodable: usize,
    read_errors: Vec<String>,
}

fn decode(bag: &vessel_bag::BagReader, namespace: &str) -> Result<Decoded, String> {
    let name = |n: &str| absolute_name(namespace, n);
    let (heading, cg, rudder, order, water) = (
        name(topics::SENSORS_HEADING.name),
        name(topics::NAV_CG.name),
        name(topics::SENSORS_RUDDER.name),
        name(topics::CONTROL_RUDDER_ORDER.name),
        name(topics::SENSORS_WATER_SPEED.name),
    );
    let mut d = Decoded::default();
    let mut any = false;
    for m in bag.messages() {
        let m = match m {
            Ok(m) => m,
            Err(e) => {
                d.read_errors.push(e.to_string());
                continue;
            }
        };
        any = true;
        let t = &m.channel.topic;
        let ok = if *t == heading {
            decode_cdr::<Heading>(&m.data).map(|x| d.heading.push((x.header.stamp.to_nanos(), x)))
        } else if *t == cg {
            decode_cdr::<CgState>(&m.data).map(|x| d.cg.push((x.header.stamp.to_nanos(), x)))
        } else if *t == rudder {
            decode_cdr::<Rudder>(&m.data).map(|x| d.rudder.push((x.header.stamp.to_nanos(), x)))
        } else if *t == order {
            decode_cdr::<RudderOrder>(&m.data).map(|x| d.order.push((x.header.stamp.to_nanos(), x)))
        } else if *t == water {
            decode_cdr::<WaterSpeed>(&m.data).map(|x| d.water.push((x.header.stamp.to_nanos(), x)))
        } else {
            Ok(())
        };
        if ok.is_err() {
            d.undecodable += 1;
        }
    }
    if !any {
        return Err(match d.read_errors.first() {
            Some(e) => format!("nothing could be read from the bag: {e}"),
            None => "the bag holds no messages".into(),
        });
    }
    Ok(d)
}

/// The engine's record from the decoded bag, and what was chosen.
fn to_record(d: &Decoded, rudder: RudderChoice, speed: SpeedChoice) -> Result<(Record, Vec<String>), String> {
    let mut notes = Vec::new();
    let origin = [
        d.heading.first().map(|x| x.0),
        d.cg.first().map(|x| x.0),
        d.rudder.first().map(|x| x.0),
        d.order.first().map(|x| x.0),
        d.water.first().map(|x| x.0),
    ]
    .into_iter()
    .flatten()
    .min()
    .ok_or("the bag has none of sensors/heading, nav/cg, sensors/rudder, control/rudder_order, sensors/water_speed")?;
    let t = |ns: i64| ns.saturating_sub(origin) as f64 / 1e9;
    let heading: Vec<HeadingSample> = if !d.heading.is_empty() {
        d.heading
            .iter()
            .map(|(s, h)| HeadingSample {
                t_s: t(*s),
                heading_rad: h.heading_rad,
                rate_of_turn_radps: h.rate_of_turn_valid.then_some(h.rate_of_turn_radps),
            })
            .collect()
    } else {
        notes.push("no sensors/heading: heading and rate of turn from nav/cg".into());
        d.cg.iter()
            .map(|(s, c)| HeadingSample {
                t_s: t(*s),
                heading_rad: c.heading_rad,
                rate_of_turn_radps: c.rate_of_turn_valid.then_some(c.rate_of_turn_radps),
            })
            .collect()
    };
    let use_order = match rudder {
        RudderChoice::Order => true,
        RudderChoice::Feedback => false,
        RudderChoice::Auto => !d.order.is_empty(),
    };
    let (rudder_series, rudder_source): (Vec<(f64, f64)>, RudderSource) = if use_order {
        (d.order.iter().map(|(s, o)| (t(*s), o.rudder_rad)).collect(), RudderSource::Order)
    } else {
        let series = d
            .rudder
            .iter()
            .filter_map(|(s, r)| {
                let v = match (r.starboard_valid, r.port_valid) {
                    (true, true) => 0.5 * (r.starboard_rad + r.port_rad),
                    (true, false) => r.starboard_rad,
                    (false, true) => r.port_rad,
                    (false, false) => return None,
                };
                Some((t(*s), v))
            })
            .collect();
        (series, RudderSource::Feedback)
    };
    if rudder_series.is_empty() {
        return Err(format!(
            "no {} in the bag",
            if use_order { "control/rudder_order" } else { "valid sensors/rudder" }
        ));
    }
    let use_water = match speed {
        SpeedChoice::Water => true,
        SpeedChoice::Ground => false,
        SpeedChoice::Auto => !d.water.is_empty(),
    };
    let (speed_series, transverse, speed_source) = if use_water {
        (
            d.water.iter().map(|(s, w)| (t(*s), w.longitudinal_mps)).collect::<Vec<_>>(),
            d.water.iter().filter(|(_, w)| w.transverse_valid).map(|(s, w)| (t(*s), w.transverse_mps)).collect(),
            SpeedSource::ThroughWater,
        )
    } else {
        (
            d.cg.iter().filter(|(_, c)| c.velocity_valid).map(|(s, c)| (t(*s), c.speed_over_ground_mps)).collect(),
            Vec::new(),
            SpeedSource::OverGround,
        )
    };
    if speed_series.is_empty() {
        return Err(format!(
            "no {} in the bag",
            if use_water { "sensors/water_speed" } else { "valid nav/cg velocity" }
        ));
    }
    let positions =
        d.cg.iter()
            .map(|(s, c)| PositionSample { t_s: t(*s), position: GeoPoint::new(c.latitude_rad, c.longitude_rad, 0.0) })
            .collect();
    if d.undecodable > 0 {
        notes.push(format!("{} message(s) did not decode and were left out", d.undecodable));
    }
    if let Some(e) = d.read_errors.first() {
        notes.push(format!("part of the bag could not be read ({} error(s), first: {e})", d.read_errors.len()));
    }
    let record = Record {
        heading,
        rudder: rudder_series,
        rudder_source,
        speed: speed_series,
        speed_source,
        transverse_speed: transverse,
        positions,
    };
    Ok((record, notes))
}

/// Runs the command; returns what it prints.
pub fn run(a: &IdentifyArgs) -> Result<String, String> {
    if a.out.is_some() && (a.ship.is_none() || a.draught.is_none()) {
        return Err(
            "--out needs --ship (the file's other particulars cannot come from a bag) and --draught (which table)"
                .into(),
        );
    }
    let ship_text = match &a.ship {
        Some(p) => Some(std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?),
        None => None,
    };
    let ship = match (&a.ship, &ship_text) {
        (Some(p), Some(text)) => {
            Some(planner_engine::Ship::from_yaml(text, &p.display().to_string()).map_err(|e| e.to_string())?)
        }
        _ => None,
    };
    let bag = vessel_bag::BagReader::open(&a.bag).map_err(|e| e.to_string())?;
    let decoded = decode(&bag, &a.namespace).map_err(|e| format!("{}: {e}", a.bag.display()))?;
    let (record, notes) = to_record(&decoded, a.rudder, a.speed).map_err(|e| format!("{}: {e}", a.bag.display()))?;
    let settings = IdentifySettings {
        length_m: a.length_m.or(ship.as_ref().map(|s| s.raw.length_pp_m)),
        t2_over_t1: match (&ship, a.draught) {
            (Some(s), Some(d)) if (d - s.raw.ballast.draught_m).abs() < (d - s.raw.loaded.draught_m).abs() => {
                s.raw.ballast.turning.t2_over_t1
            }
            (Some(s), _) => s.raw.loaded.turning.t2_over_t1,
            _ => IdentifySettings::default().t2_over_t1,
        },
        ..IdentifySettings::default()
    };
    let id = identify(&record, &settings).map_err(|e| format!("{}: {e}", a.bag.display()))?;
    let mut out = format!("{}: {}", a.bag.display(), report::format_identification(&id));
    for n in &notes {
        out.push_str(&format!("note: {n}\n"));
    }
    if let (Some(path), Some(ship_path), Some(text), Some(draught)) = (&a.out, &a.ship, &ship_text, a.draught) {
        let rows = id.table_rows();
        if rows.is_empty() {
            return Err(format!(
                "{out}\nnothing to write to {}: no turn was identified (see the reasons above; zig-zags are not \
                 written)",
                path.display()
            ));
        }
        let source = bag_name(&a.bag);
        let up = ship_edit::update_turning_table(text, &ship_path.display().to_string(), draught, &rows, &source)
            .map_err(|e| format!("{out}\n{e}"))?;
        std::fs::write(path, &up.text).map_err(|e| format!("{}: {e}", path.display()))?;
        out.push_str(&format!(
            "\nWrote {} ({} table at {draught} m; everything else kept as it was):\n",
            path.display(),
            up.condition
        ));
        for c in &up.changes {
            out.push_str(&format!("  {c}\n"));
        }
    }
    Ok(out)
}

fn bag_name(p: &Path) -> String {
    p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| p.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use byteorder::LittleEndian;
    use usv_msgs::RosMessage;
    use usv_msgs::builtin_interfaces::Time;
    use usv_msgs::std_msgs::Header;
    use vessel_bag::{BagWriter, QosProfile, TopicSpec};
    use vessel_sim_model::{Environment, InitialState, Inputs, NoiseSigmas, SensorConfig, Sensors, ShipParams, Vessel};

    const DEG: f64 = std::f64::consts::PI / 180.0;

    fn cdr<M: RosMessage>(m: &M) -> Vec<u8> {
        let mut out = vec![0x00, 0x01, 0x00, 0x00];
        out.extend(cdr_encoding::to_vec::<M, LittleEndian>(m).unwrap_or_default());
        out
    }

    fn spec<M: RosMessage>(topic: &topics::Topic<M>) -> TopicSpec {
        let info = topic.info();
        TopicSpec {
            name: absolute_name("/usv", topic.name),
            type_name: info.message.ros_name(),
            definition: info.message.full_definition(),
            offered_qos_profiles: vec![QosProfile::from_table(&topic.qos)],
        }
    }

    /// A bag of the example patrol vessel's 10° behaviour, simulated: two
    /// 10° turns (starboard, port) from a straight course, 2 Hz sensors.
    fn write_bag(dir: &Path) {
        let ship = ShipParams::from_nomoto(38.0, 8.0 * 1852.0 / 3600.0, 1.1 * 1.5589 / 10.0, 12.72, 2.544, 0.0);
        let start = InitialState::new(GeoPoint::from_degrees(46.3, 30.7, 0.0), 0.2, ship.reference_speed_mps);
        let mut v = Vessel::new(ship, start, Environment::default()).unwrap_or_else(|e| panic!("{e}"));
        let mut sensors = Sensors::new(SensorConfig { noise: NoiseSigmas::typical(), seed: 5, ..Default::default() })
            .unwrap_or_else(|e| panic!("{e}"));
        let mut w = BagWriter::create(dir, "jazzy").unwrap_or_else(|e| panic!("{e}"));
        let th = w.add_topic(spec(&topics::SENSORS_HEADING)).unwrap_or_else(|e| panic!("{e}"));
        let tr = w.add_topic(spec(&topics::SENSORS_RUDDER)).unwrap_or_else(|e| panic!("{e}"));
        let tw = w.add_topic(spec(&topics::SENSORS_WATER_SPEED)).unwrap_or_else(|e| panic!("{e}"));
        let tc = w.add_topic(spec(&topics::NAV_CG)).unwrap_or_else(|e| panic!("{e}"));
        let t0_ns = 1_767_225_600_000_000_000u64;
        for k in 0..=8200u32 {
            let s = *v.state();
            let order = match s.time_s {
                t if t < 120.0 => 0.0,
                t if t < 270.0 => 10.0 * DEG,
                t if t < 470.0 => 0.0,
                t if t < 620.0 => -10.0 * DEG,
                _ => 0.0,
            };
            if k % 5 == 0 {
                let r = sensors.read(&s);
                let ns = t0_ns + (s.time_s * 1e9).round() as u64;
                let header = Header::new(Time::from_nanos(ns as i64), "base_link");
                let seq = k / 5;
                let h = Heading {
                    header: header.clone(),
                    seq,
                    heading_rad: r.heading_rad,
                    raw_heading_rad: r.heading_rad,
                    rate_of_turn_radps: r.rate_of_turn_radps,
                    rate_of_turn_valid: true,
                    ..Default::default()
                };
                let ru = Rudder {
                    header: header.clone(),
                    seq,
                    starboard_rad: r.rudder_angle_rad,
                    starboard_valid: true,
                    ..Default::default()
                };
                let ws = WaterSpeed {
                    header: header.clone(),
                    seq,
                    longitudinal_mps: r.water_speed_longitudinal_mps,
                    transverse_mps: r.water_speed_transverse_mps,
                    transverse_valid: true,
                    ..Default::default()
                };
                let cg = CgState {
                    header,
                    seq,
                    latitude_rad: r.gnss.position.lat_rad,
                    longitude_rad: r.gnss.position.lon_rad,
                    heading_rad: r.heading_rad,
                    speed_over_ground_mps: r.gnss.sog_mps,
                    velocity_valid: true,
                    ..Default::default()
                };
                for (topic, data) in [(th, cdr(&h)), (tr, cdr(&ru)), (tw, cdr(&ws)), (tc, cdr(&cg))] {
                    w.write(topic, ns, ns, &data).unwrap_or_else(|e| panic!("{e}"));
                }
            }
            v.step(&Inputs::rudder(order), 0.1).unwrap_or_else(|e| panic!("{e}"));
        }
        w.finish().unwrap_or_else(|e| panic!("{e}"));
    }

    #[test]
    fn identify_from_a_bag_and_update_the_ship_file() {
        let base = std::env::temp_dir().join(format!("planner-identify-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        let bag = base.join("trial_bag");
        write_bag(&bag);
        let ship = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../engine/ships/example_patrol_vessel_42m.yaml");
        let out = base.join("patrol.yaml");
        let args = IdentifyArgs {
            bag: bag.clone(),
            ship: Some(ship.clone()),
            draught: Some(2.8),
            out: Some(out.clone()),
            rudder: RudderChoice::Auto,
            speed: SpeedChoice::Auto,
            length_m: None,
            namespace: "/usv".into(),
        };
        let text = run(&args).unwrap_or_else(|e| panic!("{e}"));
        println!("{text}");
        assert!(text.contains("rudder angle indicator"), "no orders in the bag: the indicator is used");
        assert!(text.contains("through the water"));
        assert!(text.contains("Wrote") && text.contains("loaded 10°: aω 1.5589 →"), "{text}");
        let written = planner_engine::Ship::load(&out).unwrap_or_else(|e| panic!("{e}"));
        let m = written
            .at_draught(2.8)
            .and_then(|s| s.turn_model(10.0 * DEG, 8.0 * 1852.0 / 3600.0))
            .unwrap_or_else(|e| panic!("{e}"));
        assert!((m.a_omega_rad_s / DEG - 1.1 * 1.5589).abs() < 0.02 * 1.5589, "{m:?}");
        // The IMO figures use the ship file's length.
        assert!(text.contains("L = 38.0 m"), "{text}");
        // --out without --draught is refused before anything is read.
        let e = run(&IdentifyArgs { draught: None, ..args }).err().unwrap_or_default();
        assert!(e.contains("--out needs --ship"), "{e}");
        // A bag that is not there is an error message.
        let e = run(&IdentifyArgs {
            bag: base.join("missing"),
            ship: None,
            draught: None,
            out: None,
            rudder: RudderChoice::Auto,
            speed: SpeedChoice::Auto,
            length_m: None,
            namespace: "/usv".into(),
        })
        .err()
        .unwrap_or_default();
        assert!(e.contains("no such bag"), "{e}");
        let _ = std::fs::remove_dir_all(&base);
    }
}
