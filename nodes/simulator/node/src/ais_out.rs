//! AIS as the own ship's AIS receiver puts it out: `!AIVDM` sentences
//! (IEC 61162-1 VDM), talker AI, one per line without CR/LF.
//!
//! The bit packing, the 6-bit armouring with fill bits, fragmentation (60
//! payload characters per sentence, so the first sentence of a two-part
//! message 5 is 80 characters and CR/LF) and the checksum are nmea-0183-rs's
//! transponder encoder (`ais::transmit`), the crate the sensor bridge decodes
//! with; this module only quantises the target's state into the message
//! fields of ITU-R M.1371-5 and fills in what a real transponder would send.
//! The crate's bit layout is checked against real transmissions decoded by
//! gpsd (`tests/ais.rs`), so the round trip through the bridge is not the
//! crate agreeing with itself.
//!
//! | message | field | here |
//! |---|---|---|
//! | 1 (class A position) | navigational status | 0, under way using engine |
//! | | ROT_AIS | 4.733·√(ROT °/min), rounded, sign of the turn, ±126 at most (a turn indicator is fitted) |
//! | | SOG | 0.1 kn, 102.2 kn at most |
//! | | position accuracy, RAIM | low (> 10 m), not in use |
//! | | longitude, latitude | 1/10 000 min |
//! | | COG | 0.1° |
//! | | true heading | 1°, = COG (a target has no current nor leeway) |
//! | | time stamp | UTC second of the report |
//! | | special manoeuvre; communication state | 0 (not available); SOTDMA, UTC direct, 0 |
//! | 5 (class A static and voyage) | AIS version; IMO; EPFD | 2 (M.1371-5); 0 (not available); 1 (GPS) |
//! | | ETA, draught, destination | not available |
//! | 18 (class B "CS" position) | flags | CS unit, no display, no DSC, whole band, message 22, autonomous |
//! | | communication state | ITDMA flag 1, 1100000000000000110 (the value "CS" units send) |
//! | 24 A / B (class B static) | vendor | `SIM`, model 0, serial 0 |

use crate::traffic::{AisClass, Target, TargetState, sog_tenths_kn};
use nmea_0183_rs::EncodeError;
use nmea_0183_rs::ais::transmit::{
    AisChannel, AisEncodable, AisTransmitOptions, ClassAPosition, ClassAPositionType, ClassAStaticVoyage,
    ClassBCommunicationState, ClassBPosition, ClassBStaticPartA, ClassBStaticPartB,
};
use nmea_0183_rs::ais::{NavigationStatus, PositionTimestamp};
use usv_navmath::angle::wrap_2pi;

/// Communication state of a class B "CS" message 18 (ITU-R M.1371-5 Table 49: "CS" units send this constant).
pub const CLASS_B_CS_COMMUNICATION_STATE: u32 = 0b110_0000_0000_0000_0110;

/// The sentences of one message on `channel` (several for a long one, with
/// the sequential message id `sequence_id`, 0–9).
pub fn sentences(message: &dyn AisEncodable, channel: AisChannel, sequence_id: u8) -> Result<Vec<String>, EncodeError> {
    let options = AisTransmitOptions::vdm(channel).with_sequence_id(sequence_id % 10);
    Ok(message.to_sentences(options)?.into_iter().map(|s| s.trim_end().to_owned()).collect())
}

/// ROT_AIS of a rate of turn \[rad/s\] (+ starboard): 4.733·√(°/min),
/// rounded, at most 126 (708 °/min) (ITU-R M.1371-5 Table 45).
pub fn rot_indicator(rate_radps: f64) -> i8 {
    let deg_per_min = rate_radps.to_degrees() * 60.0;
    if !deg_per_min.is_finite() {
        return 0;
    }
    let magnitude = (4.733 * deg_per_min.abs().sqrt()).round().min(126.0) as i8;
    if deg_per_min < 0.0 { -magnitude } else { magnitude }
}

/// SOG field value: knots in 0.1 kn steps (the crate multiplies by 10 again).
pub fn sog_field(speed_mps: f64) -> f32 {
    f32::from(sog_tenths_kn(speed_mps)) / 10.0
}

/// COG field value: degrees in 0.1° steps, in [0, 359.9] (359.96° is 0.0°, never 360.0°: 3600 is "not available").
pub fn cog_field(course_rad: f64) -> f32 {
    let tenths = (wrap_2pi(course_rad).to_degrees() * 10.0).round() as u32 % 3600;
    tenths as f32 / 10.0
}

/// True heading field: whole degrees in [0, 359] (511 is "not available").
pub fn heading_field(heading_rad: f64) -> u16 {
    (wrap_2pi(heading_rad).to_degrees().round() as u16) % 360
}

/// Latitude or longitude \[rad\] as degrees on the 1/10 000 min grid of the message.
pub fn coordinate_field(rad: f64) -> f64 {
    (rad.to_degrees() * 600_000.0).round() / 600_000.0
}

/// The position report of `target` in `state`, at UTC second `utc_second`.
pub fn position_report(target: &Target, state: &TargetState, utc_second: u8) -> Box<dyn AisEncodable> {
    let lat = coordinate_field(state.position.lat_rad);
    let lon = coordinate_field(usv_navmath::angle::wrap_pi(state.position.lon_rad));
    let timestamp = PositionTimestamp::Exact(utc_second % 60);
    match target.class {
        AisClass::A => Box::new(ClassAPosition {
            message_type: ClassAPositionType::PositionReport,
            repeat_indicator: 0,
            mmsi: target.mmsi,
            navigation_status: NavigationStatus::UnderWayEngine,
            rate_of_turn: Some(rot_indicator(state.rate_of_turn_radps)),
            sog: Some(sog_field(state.speed_mps)),
            position_accuracy: false,
            longitude: Some(lon),
            latitude: Some(lat),
            cog: Some(cog_field(state.course_rad)),
            heading: Some(heading_field(state.course_rad)),
            timestamp,
            maneuver_indicator: 0,
            raim: false,
            communication_state: 0,
        }),
        AisClass::B => Box::new(ClassBPosition {
            repeat_indicator: 0,
            mmsi: target.mmsi,
            sog: Some(sog_field(state.speed_mps)),
            position_accuracy: false,
            longitude: Some(lon),
            latitude: Some(lat),
            cog: Some(cog_field(state.course_rad)),
            heading: Some(heading_field(state.course_rad)),
            timestamp,
            transmit_power_low: false,
            class_b_cs: true,
            display_available: false,
            dsc_capable: false,
            full_band_capable: true,
            message_22_capable: true,
            assigned_mode: false,
            raim: false,
            communication_state: ClassBCommunicationState::Itdma(CLASS_B_CS_COMMUNICATION_STATE),
        }),
    }
}

/// The static data of `target`: message 5 (class A), or 24 part A and part
/// B (class B), each a transmission of its own.
pub fn static_reports(target: &Target) -> Vec<Box<dyn AisEncodable>> {
    let d = target.dimensions;
    match target.class {
        AisClass::A => vec![Box::new(ClassAStaticVoyage {
            repeat_indicator: 0,
            mmsi: target.mmsi,
            ais_version: 2,
            imo: 0,
            callsign: target.call_sign.clone(),
            vessel_name: target.name.clone(),
            ship_type: target.ship_type,
            dimension_to_bow: d.to_bow_m,
            dimension_to_stern: d.to_stern_m,
            dimension_to_port: d.to_port_m,
            dimension_to_starboard: d.to_starboard_m,
            position_fixing_device: 1,
            eta_month: None,
            eta_day: None,
            eta_hour: None,
            eta_minute: None,
            draught_meters: None,
            destination: String::new(),
            dte: false,
        })],
        AisClass::B => vec![
            Box::new(ClassBStaticPartA { repeat_indicator: 0, mmsi: target.mmsi, vessel_name: target.name.clone() }),
            Box::new(ClassBStaticPartB {
                repeat_indicator: 0,
                mmsi: target.mmsi,
                ship_type: target.ship_type,
                manufacturer_id: "SIM".into(),
                model_code: 0,
                serial_number: 0,
                callsign: target.call_sign.clone(),
                dimension_to_bow: d.to_bow_m,
                dimension_to_stern: d.to_stern_m,
                dimension_to_port: d.to_port_m,
                dimension_to_starboard: d.to_starboard_m,
                position_fixing_device: 1,
                vdes_capabilities: 0,
            }),
        ],
    }
}

/// Whether `text` can be sent in AIS 6-bit characters (ITU-R M.1371-5
/// Table 47: `@`, A–Z, `[\]^_`, space, `!`–`?`), `@` excepted: it is the
/// padding, and receivers cut the text there.
pub fn is_ais_text(text: &str) -> bool {
    text.chars().all(|c| matches!(c, 'A'..='Z' | '[' | '\\' | ']' | '^' | '_' | ' '..='?'))
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = std::f64::consts::PI / 180.0;

    #[test]
    fn rate_of_turn_indicator_of_the_standard() {
        // ROT_AIS = 4.733·√ROT: 0 → 0, 1°/min → 5, 30°/min → 26, 708°/min → 126, beyond → 126.
        for (deg_per_min, ind) in
            [(0.0, 0), (1.0, 5), (-1.0, -5), (30.0, 26), (-30.0, -26), (708.0, 126), (2000.0, 126)]
        {
            assert_eq!(rot_indicator(deg_per_min * D / 60.0), ind, "{deg_per_min}");
        }
        assert_eq!(rot_indicator(f64::NAN), 0);
    }

    #[test]
    fn fields_round_to_their_steps_and_never_to_not_available() {
        let kn = usv_navmath::units::KNOT_MPS;
        assert_eq!(sog_field(12.34 * kn), 12.3);
        assert_eq!(sog_field(12.36 * kn), 12.4);
        assert_eq!(sog_field(200.0 * kn), 102.2);
        assert_eq!(sog_field(-1.0), 0.0);
        assert_eq!(cog_field(359.96 * D), 0.0);
        assert_eq!(cog_field(-0.04 * D), 0.0);
        assert_eq!(cog_field(224.04 * D), 224.0);
        assert_eq!(heading_field(359.6 * D), 0);
        assert_eq!(heading_field(214.6 * D), 215);
        // 1/10 000 min: 48°22.898′ N is 48.381633…°.
        assert!((coordinate_field((48.0 + 22.898 / 60.0) * D) - 29_028_980.0 / 600_000.0).abs() < 1e-12);
    }

    #[test]
    fn ais_text_is_the_six_bit_set_without_padding() {
        for ok in ["EVER DIADEM", "MT.MITCHELL", "3FOF8", "A-B/C (1)", ""] {
            assert!(is_ais_text(ok), "{ok}");
        }
        for bad in ["Dnipro", "@HOME", "ÜBER", "TAB\t", "CURLY{"] {
            assert!(!is_ais_text(bad), "{bad}");
        }
    }
}
