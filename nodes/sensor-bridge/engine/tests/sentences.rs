//! Table tests per sentence type, the nasty inputs of
//! shared/spec/dependencies.md, TAG blocks and UdPbC datagrams, corrections
//! and signs, merging, health, counters, LogClock and configuration.

mod common;

use common::*;
use sensor_bridge_engine::units::{KMH_MPS, KNOT_MPS, NAUTICAL_MILE_M};
use sensor_bridge_engine::{
    BridgeConfig, ChecksumPolicy, Input, LogClock, Output, Reason, SensorBridge, UNKNOWN_ALTITUDE_VARIANCE_M2,
};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::sensor_msgs::{NavSatFix, NavSatStatus};
use usv_msgs::usv::{Depth, GnssVelocity, Heading, NmeaSentence as N, WaterSpeed, Wind};

const D: u8 = N::DISPOSITION_DECODED;
const I: u8 = N::DISPOSITION_IGNORED;
const R: u8 = N::DISPOSITION_REJECTED;
const P: u8 = N::DISPOSITION_PENDING;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

/// One line through a fresh default bridge: (disposition, reason, typed outputs).
fn one(line: &str) -> (u8, String, Vec<Output>) {
    one_with(BridgeConfig::default(), line)
}

fn one_with(cfg: BridgeConfig, line: &str) -> (u8, String, Vec<Output>) {
    let (mut b, s) = bridge_with(cfg);
    let out = feed(&mut b, s, line, T0);
    out.iter().for_each(check_invariants);
    let d = dispositions(&out);
    assert_eq!(d.len(), 1, "one line expected: {out:?}");
    let typed = out.into_iter().filter(|o| !matches!(o, Output::Nmea(_))).collect();
    (d[0].0, d[0].1.clone(), typed)
}

fn fix(o: &[Output]) -> &NavSatFix {
    o.iter().find_map(|o| if let Output::Fix(f) = o { Some(f) } else { None }).expect("a fix")
}
fn vel(o: &[Output]) -> &GnssVelocity {
    o.iter().find_map(|o| if let Output::Velocity(f) = o { Some(f) } else { None }).expect("a velocity")
}
fn heading(o: &[Output]) -> &Heading {
    o.iter().find_map(|o| if let Output::Heading(f) = o { Some(f) } else { None }).expect("a heading")
}

/// (line, disposition, reason) rows: the nasty-input table.
#[test]
fn nasty_inputs() {
    let gga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,";
    let rows: Vec<(String, u8, &str)> = vec![
        (nmea(gga), D, ""),
        // missing checksum (required by default)
        (gga.to_owned(), R, "missing_checksum"),
        // lowercase checksum: accepted (real devices send it)
        (nmea("$HEHDT,4.0,T").replace("*2B", "*2b"), D, ""),
        // truncated after '*'
        (format!("{gga}*"), R, "truncated"),
        (format!("{gga}*4"), R, "truncated"),
        // wrong checksum
        (format!("{gga}*00"), R, "bad_checksum"),
        // 1e400 / NaN / inf in numbers
        (nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,1e400,545.4,M,46.9,M,,"), R, "bad_field"),
        (nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,NaN,M,46.9,M,,"), R, "bad_field"),
        (nmea("$HEHDT,inf,T"), R, "bad_field"),
        (nmea("$HEHDT,1e2,T"), R, "bad_field"),
        // latitude 95°, minutes ≥ 60
        (nmea("$GPGGA,123519,9500.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), R, "out_of_range"),
        (nmea("$GPGGA,123519,4860.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), R, "out_of_range"),
        (nmea("$GPGGA,123519,4807.038,N,18100.000,E,1,08,0.9,545.4,M,46.9,M,,"), R, "out_of_range"),
        // MWV angle 400°
        (nmea("$WIMWV,400.0,R,10.0,N,A"), R, "out_of_range"),
        (nmea("$WIMWV,-1.0,R,10.0,N,A"), R, "out_of_range"),
        // impossible speeds / depth
        (nmea("$GPVTG,10.0,T,,M,500.0,N,,K,A"), R, "out_of_range"),
        (nmea("$SDDBT,,f,-2.0,M,,F"), R, "out_of_range"),
        // trailing data after *hh on a $ sentence
        (format!("{},junk", nmea("$HEHDT,4.0,T")), R, "trailing_data"),
        // non-ASCII and not NMEA
        ("$HEHDT,4\u{e9}.0,T*2B".to_owned(), R, "non_ascii"),
        ("HEHDT,4.0,T*2B".to_owned(), R, "not_nmea"),
        // a bad address
        (nmea("$GP-GA,1"), R, "bad_address"),
        // a comment line
        ("# Name: test".to_owned(), I, "comment"),
        // not ours
        (nmea("$GPGSV,1,1,00"), I, "unknown_sentence"),
        (
            nmea("$GNGGAH,073346.00,4004.73874301,N,11614.19077585,E,1,28,0.6,64.2831,M,8.4925,M,,"),
            I,
            "unknown_sentence",
        ),
        // no data
        (nmea("$GPHDT,,T"), I, "empty_fields"),
        (nmea("$GPGGA,,,,,,0,,,,M,,M,,"), I, "status_invalid"),
        // AIS fragment 2 without fragment 1
        (nmea("!AIVDM,2,2,3,B,1@0000000000000,2"), R, "ais_fragment_error"),
        // AIS without checksum is always rejected, whatever the policy
        ("!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0".to_owned(), R, "missing_checksum"),
        // receiver metadata after *hh on an AIS line: stripped, decoded
        ("!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A,d-122,S1458,T49.622,r003669945,1218065242".to_owned(), D, ""),
        // AIS bad fill bits / bad armour / unsupported type
        (nmea("!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,7"), R, "ais_fragment_error"),
        (nmea("!AIVDM,1,1,,A,1~RTgt0PAso;90TKcjM8h6g208CQ,0"), R, "ais_decode_error"),
        (nmea("!AIVDM,1,1,,A,403Ovl@000Htt<tSF0l4Q@100`Pq,0"), I, "ais_unsupported_type"),
        (nmea("!AIVDM,1,1,,B,,0"), I, "empty_fields"),
    ];
    for (line, disp, reason) in rows {
        let (d, r, _) = one(&line);
        assert_eq!((d, r.as_str()), (disp, reason), "{line}");
    }
    // With the optional policy, a $ sentence without checksum is accepted ...
    let mut cfg = BridgeConfig::default();
    cfg.framing.checksum = ChecksumPolicy::Optional;
    assert_eq!(one_with(cfg.clone(), gga).0, D);
    // ... but a wrong one never is.
    assert_eq!(one_with(cfg, &format!("{gga}*00")).1, "bad_checksum");
}

#[test]
fn glued_sentences_and_resync() {
    let (mut b, s) = bridge();
    let glued = format!("{}{}", nmea("$HEHDT,10.0,T"), nmea("$HEHDT,20.0,T"));
    let out = feed(&mut b, s, &glued, T0);
    assert_eq!(dispositions(&out), vec![(D, String::new()), (D, String::new())]);
    let hs: Vec<f64> = out
        .iter()
        .filter_map(|o| if let Output::Heading(h) = o { Some(h.heading_rad.to_degrees()) } else { None })
        .collect();
    assert!(close(hs[0], 10.0) && close(hs[1], 20.0), "{hs:?}");
    // A sentence cut off by the next one: the first is truncated, the second decoded.
    let out = feed(&mut b, s, &format!("$HEHDT,30{}", nmea("$HEHDT,40.0,T")), T0);
    assert_eq!(dispositions(&out), vec![(R, "truncated".into()), (D, String::new())]);
    // Binary garbage between sentences.
    let mut bytes = nmea("$HEHDT,50.0,T").into_bytes();
    bytes.extend_from_slice(b"\xb5\x62\x01\x07\x5c\x00\xff\xfe");
    bytes.extend_from_slice(nmea("$HEHDT,60.0,T").as_bytes());
    bytes.extend_from_slice(b"\r\n");
    let out = b.step(Input::Stream { source: s, bytes: &bytes }, T0);
    let d = dispositions(&out);
    assert_eq!((d.first(), d.last()), (Some(&(D, String::new())), Some(&(D, String::new()))), "{d:?}");
    assert!(d.len() >= 3 && d[1..d.len() - 1].iter().all(|x| *x == (R, "non_ascii".into())), "{d:?}");
    let garbage = out
        .iter()
        .find_map(
            |o| if let Output::Nmea(n) = o { (n.reason == "non_ascii").then(|| n.sentence.clone()) } else { None },
        )
        .unwrap();
    assert!(garbage.starts_with("\\xB5b"), "{garbage}");
    // An over-long line, then normal service.
    let mut long = vec![b'$'; 1];
    long.extend(std::iter::repeat_n(b'A', 1000));
    long.extend_from_slice(b"\r\n");
    long.extend_from_slice(nmea("$HEHDT,70.0,T").as_bytes());
    long.extend_from_slice(b"\r\n");
    let out = b.step(Input::Stream { source: s, bytes: &long }, T0);
    assert_eq!(dispositions(&out), vec![(R, "too_long".into()), (D, String::new())]);
    // A $ sentence over gpsd's 102 bytes is too long even within the line cap.
    let (d, r, _) = one(&nmea(&format!("$GPTXT,01,01,02,{}", "x".repeat(100))));
    assert_eq!((d, r.as_str()), (R, "too_long"));
}

#[test]
fn gga_fix_altitude_and_covariance() {
    let (d, _, o) = one(&nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"));
    assert_eq!(d, D);
    let f = fix(&o);
    assert!(close(f.latitude, 48.0 + 7.038 / 60.0) && close(f.longitude, 11.0 + 31.0 / 60.0));
    assert!(close(f.altitude, 545.4 + 46.9), "MSL + geoid separation = ellipsoidal");
    assert_eq!(f.status, NavSatStatus { status: NavSatStatus::STATUS_FIX, service: NavSatStatus::SERVICE_GPS });
    assert_eq!(f.position_covariance_type, NavSatFix::COVARIANCE_TYPE_APPROXIMATED);
    let s = 0.9 * 4.0;
    assert!(
        close(f.position_covariance[0], s * s)
            && close(f.position_covariance[4], s * s)
            && close(f.position_covariance[8], 4.0 * s * s)
    );
    assert_eq!(f.header.frame_id, "gnss");
    assert_eq!(f.header.stamp, T0);
    // South / west, DGPS, GN talker, no geoid separation.
    let (_, _, o) = one(&nmea("$GNGGA,123519,4807.038,S,01131.000,W,2,08,0.9,545.4,M,,M,,"));
    let f = fix(&o);
    assert!(f.latitude < 0.0 && f.longitude < 0.0);
    assert_eq!(f.status.status, NavSatStatus::STATUS_SBAS_FIX);
    assert_eq!(f.status.service, 0, "GN: which systems were used is unknown");
    assert!(close(f.altitude, 545.4));
    assert_eq!(f.position_covariance[8], UNKNOWN_ALTITUDE_VARIANCE_M2);
    // RTK, dead reckoning, simulator.
    assert_eq!(
        fix(&one(&nmea("$GPGGA,123519,4807.038,N,01131.000,E,4,08,0.9,5.4,M,46.9,M,,")).2).status.status,
        NavSatStatus::STATUS_GBAS_FIX
    );
    assert_eq!(one(&nmea("$GPGGA,123519,4807.038,N,01131.000,E,6,08,0.9,5.4,M,46.9,M,,")).1, "not_gnss_fix");
    assert_eq!(one(&nmea("$GPGGA,123519,4807.038,N,01131.000,E,8,08,0.9,5.4,M,46.9,M,,")).1, "not_gnss_fix");
}

#[test]
fn gst_covariance() {
    let (mut b, s) = bridge();
    // σlat 1.0, σlon 2.0, σalt 3.0 without ellipse → DIAGONAL_KNOWN.
    feed(&mut b, s, &nmea("$GPGST,123519,1.0,,,,1.0,2.0,3.0"), at(0.0));
    let o = feed(&mut b, s, &nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), at(0.5));
    let f = fix(&o);
    assert_eq!(f.position_covariance_type, NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN);
    assert_eq!(
        (f.position_covariance[0], f.position_covariance[4], f.position_covariance[8]),
        (4.0, 1.0, 9.0),
        "ENU: east = σlon²"
    );
    // An ellipse consistent with σlat/σlon: major 2 m along east (90°), minor 1 m → KNOWN.
    feed(&mut b, s, &nmea("$GPGST,123520,1.0,2.0,1.0,90.0,1.0,2.0,3.0"), at(1.0));
    let o = feed(&mut b, s, &nmea("$GPGGA,123520,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), at(1.5));
    let f = fix(&o);
    assert_eq!(f.position_covariance_type, NavSatFix::COVARIANCE_TYPE_KNOWN);
    assert!(
        close(f.position_covariance[0], 4.0)
            && close(f.position_covariance[4], 1.0)
            && f.position_covariance[1].abs() < 1e-12
    );
    // 45°: correlated.
    feed(&mut b, s, &nmea("$GPGST,123521,1.0,2.0,1.0,45.0,,,3.0"), at(2.0));
    let o = feed(&mut b, s, &nmea("$GPGGA,123521,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), at(2.5));
    let f = fix(&o);
    assert_eq!(f.position_covariance_type, NavSatFix::COVARIANCE_TYPE_KNOWN);
    assert!(
        close(f.position_covariance[0], 2.5)
            && close(f.position_covariance[4], 2.5)
            && close(f.position_covariance[1], 1.5)
            && close(f.position_covariance[3], 1.5)
    );
    // u-blox style: ellipse inconsistent with σlat/σlon → DIAGONAL from σlat/σlon.
    feed(&mut b, s, &nmea("$GNGST,123522,228650,2.5,2.4,126,0.98,1.0,3.1"), at(3.0));
    let o = feed(&mut b, s, &nmea("$GPGGA,123522,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), at(3.5));
    assert_eq!(fix(&o).position_covariance_type, NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN);
    assert!(close(fix(&o).position_covariance[4], 0.98 * 0.98));
    // A stale GST (older than gnss.max_gst_age_s = 2 s) is not used.
    let o = feed(&mut b, s, &nmea("$GPGGA,123526,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), at(6.0));
    assert_eq!(fix(&o).position_covariance_type, NavSatFix::COVARIANCE_TYPE_APPROXIMATED);
    // No HDOP, no GST → UNKNOWN, all zero.
    let (_, _, o) = one(&nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,,545.4,M,46.9,M,,"));
    assert_eq!(fix(&o).position_covariance_type, NavSatFix::COVARIANCE_TYPE_UNKNOWN);
    assert_eq!(fix(&o).position_covariance, [0.0; 9]);
}

#[test]
fn one_fix_per_epoch() {
    let (mut b, s) = bridge();
    let mut fixes = 0;
    let mut vels = 0;
    for k in 0..5 {
        let t = format!("1235{:02}", 10 + k);
        for (j, line) in [
            nmea(&format!("$GPRMC,{t},A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W")),
            nmea(&format!("$GPGGA,{t},4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
            nmea(&format!("$GPGLL,4807.038,N,01131.000,E,{t},A,A")),
            nmea("$GPVTG,084.4,T,,M,022.4,N,041.5,K,A"),
        ]
        .iter()
        .enumerate()
        {
            for o in feed(&mut b, s, line, at(k as f64 + 0.1 * j as f64)) {
                match o {
                    Output::Fix(_) => fixes += 1,
                    Output::Velocity(_) => vels += 1,
                    _ => {}
                }
            }
        }
    }
    assert_eq!(fixes, 5, "one fix per epoch (the first from RMC, then GGA)");
    assert_eq!(vels, 5, "one velocity per epoch (RMC; VTG superseded)");
    // Two talkers, same epoch: the second is superseded.
    let (mut b, s) = bridge();
    let o1 = feed(&mut b, s, &nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), at(0.0));
    let o2 = feed(&mut b, s, &nmea("$GLGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), at(0.1));
    assert_eq!(typed(&o1).len(), 1);
    assert_eq!(dispositions(&o2), vec![(I, "superseded".into())]);
    // A receiver that sends RMC and GLL for different epochs loses none.
    let (mut b, s) = bridge();
    let mut n = 0;
    for k in 0..6 {
        let t = format!("1235{:02}", 10 + k);
        let line = if k % 2 == 0 {
            nmea(&format!("$GPRMC,{t},A,4807.038,N,01131.000,E,0.0,0.0,230394,,"))
        } else {
            nmea(&format!("$GPGLL,4807.038,N,01131.000,E,{t},A"))
        };
        n += feed(&mut b, s, &line, at(k as f64)).iter().filter(|o| matches!(o, Output::Fix(_))).count();
    }
    assert_eq!(n, 6);
}

#[test]
fn rmc_vtg_velocity() {
    let (d, _, o) = one(&nmea("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"));
    assert_eq!(d, D);
    let v = vel(&o);
    assert!(close(v.speed_over_ground_mps, 22.4 * KNOT_MPS) && close(v.course_over_ground_rad, 84.4f64.to_radians()));
    assert!(
        close(v.velocity_north_mps, 22.4 * KNOT_MPS * 84.4f64.to_radians().cos())
            && close(v.velocity_east_mps, 22.4 * KNOT_MPS * 84.4f64.to_radians().sin())
    );
    assert_eq!(v.mode, GnssVelocity::MODE_UNKNOWN, "NMEA 2.1 RMC has no mode field");
    assert_eq!(fix(&o).position_covariance_type, NavSatFix::COVARIANCE_TYPE_UNKNOWN);
    // Mode D; course 360 → 0.
    let (_, _, o) = one(&nmea("$GPRMC,123519,A,4807.038,N,01131.000,E,1.0,360.0,230394,,,D"));
    assert_eq!(vel(&o).mode, GnssVelocity::MODE_DIFFERENTIAL);
    assert_eq!(vel(&o).course_over_ground_rad, 0.0);
    assert_eq!(fix(&o).status.status, NavSatStatus::STATUS_SBAS_FIX);
    // Stationary u-blox: empty course with zero speed → zero vector; with speed → no velocity.
    let (_, _, o) = one(&nmea("$GNRMC,103607.00,A,5327.03942,N,10214.42462,W,0.000,,060321,,,A,V"));
    assert_eq!(vel(&o).speed_over_ground_mps, 0.0);
    let (d, _, o) = one(&nmea("$GNRMC,103607.00,A,5327.03942,N,10214.42462,W,0.046,,060321,,,A,V"));
    assert_eq!(d, D);
    assert!(o.iter().all(|o| !matches!(o, Output::Velocity(_))));
    assert_eq!(one(&nmea("$GNVTG,,T,,M,0.046,N,0.085,K,A")).1, "status_invalid");
    // RMC status V, mode N.
    assert_eq!(one(&nmea("$GPRMC,123519,V,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W")).1, "status_invalid");
    assert_eq!(one(&nmea("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W,N")).1, "status_invalid");
    // RMC mode E: no fix, but the velocity is published as estimated.
    let (_, _, o) = one(&nmea("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W,E"));
    assert_eq!(vel(&o).mode, GnssVelocity::MODE_ESTIMATED);
    assert!(o.iter().all(|o| !matches!(o, Output::Fix(_))));
    // VTG with km/h only.
    let (_, _, o) = one(&nmea("$GPVTG,054.7,T,034.4,M,,N,010.2,K"));
    assert!(close(vel(&o).speed_over_ground_mps, 10.2 * KMH_MPS));
    assert_eq!(one(&nmea("$GPVTG,,T,,M,,N,,K,N")).1, "status_invalid");
}

#[test]
fn gns_gll_zda() {
    let (_, _, o) = one(&nmea("$GNGNS,014035.00,4332.69262,S,17235.48549,E,RRNN,13,0.9,25.63,11.24,,"));
    assert_eq!(fix(&o).status.status, NavSatStatus::STATUS_GBAS_FIX);
    assert!(close(fix(&o).altitude, 25.63 + 11.24));
    assert_eq!(one(&nmea("$GNGNS,014035.00,,,,,NNNN,00,99.99,,,,")).1, "status_invalid");
    // NMEA 4.1 navigational status V means "no integrity indication", not "invalid".
    assert_eq!(one(&nmea("$GNGNS,014035.00,4332.69262,S,17235.48549,E,DDNN,13,0.9,25.63,11.24,,,V")).0, D);
    // GLL, NMEA 1.5 form (no time, no status) and 2.3.
    assert_eq!(one(&nmea("$GPGLL,4916.45,N,12311.12,W")).0, D);
    let (_, _, o) = one(&nmea("$GPGLL,4916.45,N,12311.12,W,225444,A,D"));
    assert!(close(fix(&o).longitude, -(123.0 + 11.12 / 60.0)));
    assert_eq!(one(&nmea("$GPGLL,4916.45,N,12311.12,W,225444,V,N")).1, "status_invalid");
    // ZDA: checked, nothing published.
    assert_eq!(one(&nmea("$GPZDA,201530.00,04,07,2002,00,00")).1, "no_message");
    assert_eq!(one(&nmea("$GPZDA,201530.00,32,07,2002,00,00")).1, "out_of_range");
    assert_eq!(one(&nmea("$GPZDA,222449,25,10,2010,+00,00")).1, "no_message");
}

#[test]
fn true_heading_and_gyro_error_sign() {
    let (_, _, o) = one(&nmea("$HEHDT,274.07,T"));
    let h = heading(&o);
    assert!(
        close(h.heading_rad, 274.07f64.to_radians())
            && close(h.raw_heading_rad, h.heading_rad)
            && h.correction_rad == 0.0
    );
    assert_eq!((h.reference, h.source_sentence), (Heading::REFERENCE_TRUE, Heading::SOURCE_HDT));
    assert_eq!(h.header.frame_id, "base_link");
    // Gyro error 1° EAST: the gyro reads low, true = gyro + 1°.
    let mut cfg = BridgeConfig::default();
    cfg.heading.gyro_error_rad = 1f64.to_radians();
    let (_, _, o) = one_with(cfg.clone(), &nmea("$HEHDT,359.5,T"));
    let h = heading(&o);
    assert!(close(h.heading_rad, 0.5f64.to_radians()), "wraps: {}", h.heading_rad.to_degrees());
    assert!(close(h.correction_rad, 1f64.to_radians()));
    // THS: A/E published, V not; the gyro error applies to THS too.
    let (_, _, o) = one_with(cfg, &nmea("$GNTHS,244.28,A"));
    assert!(close(heading(&o).heading_rad, 245.28f64.to_radians()));
    assert_eq!(heading(&o).source_sentence, Heading::SOURCE_THS);
    assert_eq!(one(&nmea("$GNTHS,244.28,V")).1, "status_invalid");
    assert_eq!(one(&nmea("$GNTHS,360.1,A")).1, "out_of_range");
}

#[test]
fn magnetic_headings() {
    // HDG with deviation and variation fields: true = 98.3 + 0.0 − 12.6 (W).
    let (_, _, o) = one(&nmea("$HCHDG,98.3,0.0,E,12.6,W"));
    let h = heading(&o);
    assert!(close(h.heading_rad, (98.3f64 - 12.6).to_radians()) && close(h.raw_heading_rad, 98.3f64.to_radians()));
    assert_eq!((h.reference, h.source_sentence), (Heading::REFERENCE_MAGNETIC, Heading::SOURCE_HDG));
    assert!(close(h.correction_rad, (-12.6f64).to_radians()));
    // HDG without variation: the configured variation (3° E) and deviation (1° W).
    let mut cfg = BridgeConfig::default();
    cfg.heading.magnetic_variation_rad = 3f64.to_radians();
    cfg.heading.magnetic_deviation_rad = (-1f64).to_radians();
    let (_, _, o) = one_with(cfg.clone(), &nmea("$HCHDG,98.3,,,,"));
    assert!(close(heading(&o).heading_rad, 100.3f64.to_radians()));
    // Deviation from the sentence (1.5° W), variation from the parameters.
    let (_, _, o) = one_with(cfg.clone(), &nmea("$HCHDG,98.3,1.5,W,,"));
    assert!(close(heading(&o).heading_rad, (98.3f64 - 1.5 + 3.0).to_radians()));
    // A hemisphere letter without value gives nothing; a value without letter is empty.
    assert_eq!(one(&nmea("$IIHDG,70.6,,,,W")).0, D);
    assert_eq!(one(&nmea("$IIHDG,70.6,,,5.0,")).1, "empty_fields");
    // HDM: deviation already applied (default) → + variation only.
    let (_, _, o) = one_with(cfg.clone(), &nmea("$04HDM,186.5,M"));
    assert!(close(heading(&o).heading_rad, 189.5f64.to_radians()));
    assert_eq!(heading(&o).source_sentence, Heading::SOURCE_HDM);
    cfg.heading.hdm_includes_deviation = false;
    let (_, _, o) = one_with(cfg, &nmea("$04HDM,186.5,M"));
    assert!(close(heading(&o).heading_rad, 188.5f64.to_radians()));
}

#[test]
fn rot_merged_into_heading() {
    let (mut b, s) = bridge();
    assert_eq!(dispositions(&feed(&mut b, s, &nmea("$HEROT,-12.5,A"), at(0.0))), vec![(D, String::new())]);
    let o = feed(&mut b, s, &nmea("$HEHDT,10.0,T"), at(0.5));
    let h = heading(&o);
    assert!(
        h.rate_of_turn_valid && close(h.rate_of_turn_radps, (-12.5f64).to_radians() / 60.0),
        "port turn is negative"
    );
    // Older than heading.rot_max_age_s (1 s): not merged.
    let o = feed(&mut b, s, &nmea("$HEHDT,10.0,T"), at(1.6));
    assert!(!heading(&o).rate_of_turn_valid && heading(&o).rate_of_turn_radps == 0.0);
    assert_eq!(dispositions(&feed(&mut b, s, &nmea("$HEROT,3.0,V"), at(2.0))), vec![(I, "status_invalid".into())]);
    assert_eq!(one(&nmea("$HEROT,99999.0,A")).1, "out_of_range");
}

#[test]
fn water_speed_vbw_transverse_and_vlw() {
    let (_, _, o) = one(&nmea("$VWVHW,,T,,M,5.5,N,10.2,K"));
    let w = o.iter().find_map(|o| if let Output::WaterSpeed(w) = o { Some(w.clone()) } else { None }).unwrap();
    assert!(close(w.longitudinal_mps, 5.5 * KNOT_MPS) && !w.transverse_valid && !w.distance_valid);
    assert_eq!(w.source_sentence, WaterSpeed::SOURCE_VHW);
    // VBW: transverse −0.5 kn is to PORT (negative), longitudinal −1.0 astern.
    let (mut b, s) = bridge();
    feed(&mut b, s, &nmea("$VWVLW,1234.5,N,12.25,N"), at(0.0));
    let o = feed(&mut b, s, &nmea("$VDVBW,-1.0,-0.5,A,,,V"), at(1.0));
    let w = o.iter().find_map(|o| if let Output::WaterSpeed(w) = o { Some(w.clone()) } else { None }).unwrap();
    assert!(close(w.longitudinal_mps, -KNOT_MPS) && close(w.transverse_mps, -0.5 * KNOT_MPS) && w.transverse_valid);
    assert_eq!(w.source_sentence, WaterSpeed::SOURCE_VBW);
    assert!(
        w.distance_valid
            && close(w.total_distance_m, 1234.5 * NAUTICAL_MILE_M)
            && close(w.trip_distance_m, 12.25 * NAUTICAL_MILE_M)
    );
    // VLW older than water_speed.vlw_max_age_s (10 s): not merged.
    let o = feed(&mut b, s, &nmea("$VDVBW,1.0,0.2,A,,,V"), at(11.0));
    assert!(o.iter().any(|o| matches!(o, Output::WaterSpeed(w) if !w.distance_valid)));
    assert_eq!(one(&nmea("$VDVBW,1.0,0.2,V,1.1,0.1,A")).1, "status_invalid");
}

#[test]
fn wind() {
    let cases = [
        ("$WIMWV,214.8,R,0.1,K,A", 214.8f64, 0.1 * KMH_MPS, Wind::REFERENCE_APPARENT),
        ("$WIMWV,041.4,T,5.2,N,A", 41.4, 5.2 * KNOT_MPS, Wind::REFERENCE_THEORETICAL),
        ("$WIMWV,360.0,R,3.0,M,A", 0.0, 3.0, Wind::REFERENCE_APPARENT),
        ("$02MWV,327.6,R,1.89,N", 327.6, 1.89 * KNOT_MPS, Wind::REFERENCE_APPARENT),
        ("$IIMWD,046.,T,046.,M,10.1,N,05.2,M", 46.0, 5.2, Wind::REFERENCE_TRUE_NORTH),
        ("$IIMWD,046.,T,,,10.1,N,,", 46.0, 10.1 * KNOT_MPS, Wind::REFERENCE_TRUE_NORTH),
    ];
    for (line, dir, speed, reference) in cases {
        let (d, r, o) = one(&nmea(line));
        assert_eq!(d, D, "{line}: {r}");
        let w = o.iter().find_map(|o| if let Output::Wind(w) = o { Some(w.clone()) } else { None }).unwrap();
        assert!(
            close(w.direction_rad, dir.to_radians()) && close(w.speed_mps, speed) && w.reference == reference,
            "{line}: {w:?}"
        );
    }
    assert_eq!(one(&nmea("$WIMWV,214.8,R,0.1,K,V")).1, "status_invalid");
    assert_eq!(one(&nmea("$WIMWV,214.8,X,0.1,K,A")).1, "bad_field");
    // MWD with only a magnetic direction: + configured variation.
    let mut cfg = BridgeConfig::default();
    cfg.heading.magnetic_variation_rad = (-10f64).to_radians();
    let (_, _, o) = one_with(cfg, &nmea("$IIMWD,,,046.,M,10.1,N,05.2,M"));
    assert!(o.iter().any(|o| matches!(o, Output::Wind(w) if close(w.direction_rad, 36f64.to_radians()))));
}

#[test]
fn depth_offset_sign() {
    let depth = |cfg: BridgeConfig, line: &str| -> Depth {
        let (d, r, o) = one_with(cfg, &nmea(line));
        assert_eq!(d, D, "{line}: {r}");
        o.iter().find_map(|o| if let Output::Depth(x) = o { Some(x.clone()) } else { None }).unwrap()
    };
    let mut cfg = BridgeConfig::default();
    cfg.depth.transducer_depth_m = Some(0.5);
    cfg.vessel.draught_m = Some(1.2);
    // Positive offset: transducer → waterline. surface = 4.1 + 1.0; keel = surface − draught.
    let x = depth(cfg.clone(), "$IIDPT,4.1,1.0");
    assert!(
        close(x.below_transducer_m, 4.1)
            && x.below_surface_valid
            && close(x.below_surface_m, 5.1)
            && x.below_keel_valid
            && close(x.below_keel_m, 5.1 - 1.2)
    );
    // Negative offset: transducer → keel. keel = 4.1 − 1.0; surface from the parameter.
    let x = depth(cfg.clone(), "$IIDPT,4.1,-1.0");
    assert!(close(x.below_keel_m, 3.1) && x.below_keel_valid && close(x.below_surface_m, 4.6));
    // Zero / no offset: parameters.
    let x = depth(cfg.clone(), "$INDPT,2.2,0.0");
    assert!(close(x.below_surface_m, 2.7) && close(x.below_keel_m, 1.5));
    assert_eq!(x.source_sentence, Depth::SOURCE_DPT);
    // Without parameters: only what the sentence gives.
    let x = depth(BridgeConfig::default(), "$INDPT,2.2,0.0");
    assert!(!x.below_surface_valid && !x.below_keel_valid && x.below_surface_m == 0.0);
    let x = depth(BridgeConfig::default(), "$IIDPT,4.1,1.0");
    assert!(x.below_surface_valid && !x.below_keel_valid);
    // DBT: metres, else feet, else fathoms.
    let x = depth(cfg.clone(), "$SDDBT,7.7,f,2.3,M,1.3,F");
    assert!(close(x.below_transducer_m, 2.3) && close(x.below_surface_m, 2.8));
    assert_eq!(x.source_sentence, Depth::SOURCE_DBT);
    let x = depth(cfg, "$SDDBT,10.0,f,,M,,F");
    assert!(close(x.below_transducer_m, 3.048));
    assert_eq!(x.header.frame_id, "echo_sounder");
}

#[test]
fn rudder_and_current() {
    let (_, _, o) = one(&nmea("$IIRSA,10.5,A,-3.0,A"));
    assert!(o.iter().any(|o| matches!(o, Output::Rudder(r) if close(r.starboard_rad, 10.5f64.to_radians()) && close(r.port_rad, (-3f64).to_radians()) && r.starboard_valid && r.port_valid)));
    let (_, _, o) = one(&nmea("$IIRSA,-20.0,A,,V"));
    assert!(
        o.iter().any(|o| matches!(o, Output::Rudder(r) if r.starboard_rad < 0.0 && !r.port_valid && r.port_rad == 0.0))
    );
    assert_eq!(one(&nmea("$IIRSA,,V,,V")).1, "status_invalid");
    assert_eq!(one(&nmea("$IIRSA,120.0,A,,V")).1, "out_of_range");
    let (_, _, o) = one(&nmea("$IIVDR,10.1,T,12.3,M,1.2,N"));
    assert!(o.iter().any(|o| matches!(o, Output::Current(c) if close(c.set_rad, 10.1f64.to_radians()) && close(c.drift_mps, 1.2 * KNOT_MPS))));
    assert_eq!(one(&nmea("$IIVDR,,,,,,N")).1, "empty_fields");
}

#[test]
fn ais_multipart_interleaved_and_type24() {
    let (mut b, s) = bridge();
    // A two-part type 5 on channel A interleaved with another two-part type 5
    // on channel B with the same sequence id, and a single-part message between.
    let a1 = nmea("!AIVDM,2,1,3,A,55P5TL01VIaAL@7WKO@mBplU@<PDhh000000001S;AJ::4A80?4i@E53,0");
    let a2 = nmea("!AIVDM,2,2,3,A,1@0000000000000,2");
    let b1 = nmea("!AIVDM,2,1,3,B,55P5TL01VIaAL@7WKO@mBplU@<PDhh000000001S;AJ::4A80?4i@E53,0");
    let b2 = nmea("!AIVDM,2,2,3,B,1@0000000000000,2");
    let single = nmea("!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0");
    let mut targets = Vec::new();
    let mut disp = Vec::new();
    for (k, l) in [&a1, &b1, &single, &b2, &a2].iter().enumerate() {
        let out = feed(&mut b, s, l, at(k as f64 * 0.1));
        disp.extend(dispositions(&out));
        targets.extend(out.into_iter().filter_map(|o| if let Output::Ais(t) = o { Some(t) } else { None }));
    }
    assert_eq!(disp.iter().map(|d| d.0).collect::<Vec<_>>(), vec![P, P, D, D, D]);
    assert_eq!(targets.len(), 3);
    assert_eq!((targets[1].message_type, targets[1].channel.as_str()), (5, "B"));
    assert_eq!((targets[2].message_type, targets[2].channel.as_str()), (5, "A"));
    let t = &targets[2];
    assert!(
        t.static_valid
            && t.mmsi == 369190000
            && !t.position_valid
            && t.name == "MT.MITCHELL"
            && t.call_sign == "WDA9674",
        "{t:?}"
    );
    assert!(targets.iter().map(|t| t.seq).eq(0..3), "per-topic seq");
    // Class A position: fields and units.
    let p = &targets[0];
    assert_eq!((p.message_type, p.mmsi, p.navigation_status), (1, 371798000, 0));
    assert!(
        p.position_valid
            && close(p.latitude_rad.to_degrees(), 48.38163333333333)
            && (p.longitude_rad.to_degrees() + 123.39538333333333).abs() < 1e-9
    );
    assert!(
        close(p.speed_over_ground_mps, 12.3 * KNOT_MPS)
            && close(p.course_over_ground_rad, 224f64.to_radians())
            && close(p.heading_rad, 215f64.to_radians())
    );
    assert!(!p.rate_of_turn_valid, "ROT indicator -127: turning left faster than 5°/30 s, no rate");
    // A fragment after the timeout is refused.
    feed(&mut b, s, &a1, at(10.0));
    assert_eq!(dispositions(&feed(&mut b, s, &a2, at(21.0))), vec![(R, "ais_fragment_error".into())]);
    // Type 24: part A then part B → one merged target; VDO is own ship; an empty channel stays empty.
    let (mut b, s) = bridge();
    let pa = nmea("!AIVDO,1,1,,,H42O55i18tMET00000000000000,2");
    let pb = nmea("!AIVDO,1,1,,,H42O55lti4hhhilD3nink000?050,0");
    assert_eq!(dispositions(&feed(&mut b, s, &pa, at(0.0))), vec![(P, "ais_type24_pending".into())]);
    let out = feed(&mut b, s, &pb, at(1.0));
    let t = out.iter().find_map(|o| if let Output::Ais(t) = o { Some(t.clone()) } else { None }).expect("merged");
    assert!(t.own_ship && t.message_type == 24 && t.static_valid && t.channel.is_empty());
    assert_eq!(t.name, "PROGUY");
    assert_eq!(t.call_sign, "TC6163");
    assert_eq!((t.ship_type, t.to_bow_m, t.to_stern_m, t.to_port_m, t.to_starboard_m), (60, 0, 15, 0, 5));
}

#[test]
fn tag_blocks_and_udpbc_datagrams() {
    let (mut b, s) = bridge();
    let line = format!("{}{}", tag("s:GP0001,n:12,c:1765000000"), nmea("$GPHDT,1.0,T"));
    let out = feed(&mut b, s, &line, T0);
    assert_eq!(dispositions(&out), vec![(D, String::new())]);
    assert!(matches!(&out[0], Output::Nmea(n) if n.sentence == line), "the sentence keeps its TAG block");
    // Bad TAG checksum, TAG without checksum, unclosed TAG.
    for bad in [
        format!("\\s:GP0001*00\\{}", nmea("$GPHDT,1.0,T")),
        format!("\\s:GP0001\\{}", nmea("$GPHDT,1.0,T")),
        "\\s:GP0001*4A".to_owned(),
    ] {
        let out = feed(&mut b, s, &bad, T0);
        assert_eq!(dispositions(&out)[0].1, "bad_tag_block", "{bad}");
    }
    // A TAG-block line needs a sentence checksum even with the optional policy.
    let mut cfg = BridgeConfig::default();
    cfg.framing.checksum = ChecksumPolicy::Optional;
    let (mut b2, s2) = bridge_with(cfg);
    let out = feed(&mut b2, s2, &format!("{}$GPHDT,1.0,T", tag("s:GP0001")), T0);
    assert_eq!(dispositions(&out)[0].1, "missing_checksum");
    // UdPbC datagram with two lines (no CR/LF after the last one).
    let mut dg = b"UdPbC\0".to_vec();
    dg.extend_from_slice(format!("{}{}\r\n", tag("s:GP0001,n:1"), nmea("$GPHDT,1.0,T")).as_bytes());
    dg.extend_from_slice(format!("{}{}", tag("s:GP0001,n:2"), nmea("$HEROT,1.0,A")).as_bytes());
    let out = b.step(Input::Datagram { source: s, bytes: &dg }, T0);
    assert_eq!(dispositions(&out), vec![(D, String::new()), (D, String::new())]);
    assert!(out.iter().all(|o| !matches!(o, Output::Nmea(n) if n.sentence.contains("UdPbC"))));
    // In a UdPbC datagram, a line without checksum is rejected whatever the policy.
    let mut dg = b"UdPbC\0".to_vec();
    dg.extend_from_slice(b"$GPHDT,1.0,T");
    assert_eq!(dispositions(&b2.step(Input::Datagram { source: s2, bytes: &dg }, T0))[0].1, "missing_checksum");
    // A plain datagram (no header) and a binary 61162-450 datagram.
    let out = b.step(Input::Datagram { source: s, bytes: nmea("$GPHDT,2.0,T").as_bytes() }, T0);
    assert_eq!(dispositions(&out), vec![(D, String::new())]);
    let out = b.step(Input::Datagram { source: s, bytes: b"RaUdP\0\x01\x02\x03" }, T0);
    assert_eq!(dispositions(&out), vec![(R, "unsupported_datagram".into())]);
    // tag_block() for the node and the tests.
    let t = sensor_bridge_engine::tag_block(&line).unwrap().unwrap();
    assert_eq!(
        (t.source.as_deref(), t.line_count, t.unix_time_ns),
        (Some("GP0001"), Some(12), Some(1_765_000_000_000_000_000))
    );
}

#[test]
fn seq_health_counters_and_log_rate() {
    let mut cfg = BridgeConfig::default();
    cfg.health.streams.insert("sensors/heading".into(), 2.0);
    let mut b = SensorBridge::new(cfg).unwrap();
    let gyro = b.add_source("serial:/dev/gyro");
    let gps = b.add_source("udp://0.0.0.0:10110");
    assert_eq!(b.add_source("serial:/dev/gyro"), gyro, "same name, same id");
    let mut seqs = Vec::new();
    for k in 0..3 {
        for o in feed(&mut b, gyro, &nmea("$HEHDT,1.0,T"), at(k as f64)) {
            match o {
                Output::Heading(h) => seqs.push(("h", h.seq)),
                Output::Nmea(n) => seqs.push(("n", n.seq)),
                _ => {}
            }
        }
    }
    feed(&mut b, gps, &nmea("$GPHDT,1.0,T").replace("*", "*0"), at(3.0));
    feed(&mut b, gps, "$GPHDT,1.0,T*00", at(3.0));
    assert_eq!(seqs, vec![("n", 0), ("h", 0), ("n", 1), ("h", 1), ("n", 2), ("h", 2)]);
    // Health at t = 3.5: the gyro is fresh, the GNSS input sent only bad lines.
    let out = b.step(Input::Tick, at(3.5));
    let Output::Health(h) = &out[0] else { panic!("{out:?}") };
    assert_eq!(h.inputs.len(), 2);
    assert_eq!(
        (h.inputs[0].name.as_str(), h.inputs[0].stale, h.inputs[0].received_count, h.inputs[0].rejected_count),
        ("serial:/dev/gyro", false, 3, 0)
    );
    assert!(close(h.inputs[0].age_s, 1.5));
    assert!(h.inputs[1].stale && h.inputs[1].age_s == -1.0 && h.inputs[1].rejected_count == 2);
    let st = |name: &str| h.streams.iter().find(|s| s.name == name).unwrap().clone();
    assert!(
        !st("sensors/heading").stale
            && st("sensors/heading").received_count == 3
            && st("sensors/heading").rejected_count == 2
    );
    assert!(st("sensors/gnss/fix").stale && st("sensors/gnss/fix").age_s == -1.0);
    assert_eq!(h.streams.len(), 9);
    // Per-stream stale time (2 s for sensors/heading).
    let Output::Health(h) = &b.step(Input::Tick, at(4.5))[0] else { panic!() };
    assert!(h.streams.iter().any(|s| s.name == "sensors/heading" && s.stale));
    assert!(!h.inputs[0].stale, "input stale time is the default 5 s");
    // Counters per input and reason.
    let c = b.counters();
    assert_eq!((c.inputs[0].lines, c.inputs[0].decoded), (3, 3));
    assert_eq!(c.inputs[1].rejected, 2);
    assert_eq!(c.inputs[1].reasons.get(&Reason::BadChecksum), Some(&1));
    assert_eq!(c.inputs[1].reasons.get(&Reason::TrailingData), Some(&1));
    // Log rate limit: once per 10 s per input and reason.
    let d1 = b.should_log(gps, Reason::BadChecksum, at(0.0));
    let d2 = b.should_log(gps, Reason::BadChecksum, at(5.0));
    let d3 = b.should_log(gps, Reason::BadChecksum, at(6.0));
    let d4 = b.should_log(gps, Reason::BadChecksum, at(10.0));
    let other = b.should_log(gps, Reason::TooLong, at(6.0));
    assert!(d1.log && !d2.log && !d3.log && d4.log && other.log);
    assert_eq!(d4.suppressed, 2);
    // An unknown source id: no output, counted.
    let mut other_bridge = SensorBridge::new(BridgeConfig::default()).unwrap();
    assert!(other_bridge.step(Input::Stream { source: gps, bytes: b"$GPHDT,1.0,T*34\r\n" }, T0).is_empty());
    assert_eq!(other_bridge.counters().unknown_source_inputs, 1);
}

#[test]
fn log_clock() {
    let mut c = LogClock::new();
    assert_eq!(c.observe(nmea("$HEHDT,1.0,T").as_bytes()), None);
    // GGA before any date: 1970-01-01, only differences are meaningful.
    let t1 = c.observe(nmea("$GPGGA,235959,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,").as_bytes()).unwrap();
    assert_eq!(t1, Time { sec: 86_399, nanosec: 0 });
    assert!(!c.date_known());
    // Midnight rollover without a date.
    let t2 = c.observe(nmea("$GPGLL,4807.038,N,01131.000,E,000001,A").as_bytes()).unwrap();
    assert_eq!(t2.sec - t1.sec, 2);
    // RMC carries the date.
    let t3 = c
        .observe(
            format!("{}\r\n", nmea("$GPRMC,123519.50,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W")).as_bytes(),
        )
        .unwrap();
    assert_eq!(t3, Time { sec: 764_426_119, nanosec: 500_000_000 });
    assert!(c.date_known());
    // ZDA date; then a GGA after midnight rolls the date over.
    let t4 = c.observe(nmea("$GPZDA,235959.00,31,12,2024,00,00").as_bytes()).unwrap();
    let t5 = c.observe(nmea("$GPGGA,000000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,").as_bytes()).unwrap();
    assert_eq!(t5.sec - t4.sec, 1);
    assert_eq!(t5.sec, 1_735_689_600, "2025-01-01T00:00:00Z");
    // A TAG block c: wins.
    let line = format!(
        "{}{}",
        tag("c:1418169601,s:r1"),
        nmea("$GPGGA,120000,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")
    );
    assert_eq!(c.observe(line.as_bytes()), Some(Time { sec: 1_418_169_601, nanosec: 0 }));
    // Bad checksum: no time.
    assert_eq!(c.observe(b"$GPGGA,120000,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*00"), None);
}

#[test]
fn config_from_json() {
    let cfg: BridgeConfig =
        serde_json::from_str(r#"{"heading": {"gyro_error_rad": 0.01}, "depth": {"transducer_depth_m": 0.4}}"#).unwrap();
    assert_eq!(cfg.heading.gyro_error_rad, 0.01);
    assert_eq!(cfg.heading.rot_max_age_s, 1.0, "defaults fill the rest of a section");
    assert_eq!(cfg.depth.frame_id, "echo_sounder");
    cfg.validate().unwrap();
    assert!(
        serde_json::from_str::<BridgeConfig>(r#"{"heading": {"gyro_eror_rad": 0.01}}"#).is_err(),
        "unknown keys are rejected"
    );
    assert!(serde_json::from_str::<BridgeConfig>(r#"{"headings": {}}"#).is_err());
    let cfg: BridgeConfig =
        serde_json::from_str(r#"{"framing": {"checksum": "optional", "max_line_length": 60}}"#).unwrap();
    assert_eq!(cfg.validate().unwrap_err().field, "framing.max_line_length");
    assert!(SensorBridge::new(cfg).is_err());
}
