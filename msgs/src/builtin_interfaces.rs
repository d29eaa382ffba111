//! `builtin_interfaces` of ROS 2.

use serde::{Deserialize, Serialize};

/// `builtin_interfaces/msg/Time`: seconds and nanoseconds since the Unix epoch
/// (or since the start of simulated time). `nanosec` is always in [0, 1e9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

crate::ros_message!(Time, "builtin_interfaces", "Time", "../std/builtin_interfaces/msg/Time.msg", []);

impl Time {
    pub const ZERO: Time = Time { sec: 0, nanosec: 0 };

    /// From nanoseconds since the epoch; saturates outside the `int32` seconds range.
    pub fn from_nanos(nanos: i64) -> Time {
        let sec = nanos.div_euclid(1_000_000_000);
        let nanosec = nanos.rem_euclid(1_000_000_000) as u32;
        match i32::try_from(sec) {
            Ok(sec) => Time { sec, nanosec },
            Err(_) if sec < 0 => Time { sec: i32::MIN, nanosec: 0 },
            Err(_) => Time { sec: i32::MAX, nanosec: 999_999_999 },
        }
    }

    pub fn to_nanos(self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    /// From seconds; non-finite input gives [`Time::ZERO`] rather than a bogus stamp.
    pub fn from_secs_f64(secs: f64) -> Time {
        if !secs.is_finite() {
            return Time::ZERO;
        }
        Time::from_nanos((secs * 1e9).round().clamp(i64::MIN as f64, i64::MAX as f64) as i64)
    }

    pub fn as_secs_f64(self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }

    /// `self - earlier` in seconds (negative when `earlier` is later).
    pub fn seconds_since(self, earlier: Time) -> f64 {
        (self.to_nanos() - earlier.to_nanos()) as f64 * 1e-9
    }

    pub fn is_zero(self) -> bool {
        self == Time::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nanos_round_trip_including_negative_times() {
        for nanos in [0i64, 1, 999_999_999, 1_000_000_000, -1, -1_700_000_000, 1_765_000_000_123_456_789] {
            assert_eq!(Time::from_nanos(nanos).to_nanos(), nanos, "{nanos}");
        }
        // ROS's own example: -1.7 s is {sec: -2, nanosec: 3e8}.
        assert_eq!(Time::from_secs_f64(-1.7), Time { sec: -2, nanosec: 300_000_000 });
    }

    #[test]
    fn non_finite_seconds_do_not_make_a_stamp() {
        assert_eq!(Time::from_secs_f64(f64::NAN), Time::ZERO);
        assert_eq!(Time::from_secs_f64(f64::INFINITY), Time::ZERO);
    }
}
