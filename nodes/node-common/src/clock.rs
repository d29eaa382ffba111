//! The one clock read of a node. Engines take `now` as an argument; only the
//! shell calls this, so replayed and simulated time can run the same engines.

use usv_msgs::builtin_interfaces::Time;

pub fn now() -> Time {
    match std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH) {
        Ok(d) => Time::from_nanos(i64::try_from(d.as_nanos()).unwrap_or(i64::MAX)),
        // A clock before 1970 is a broken clock; zero stamps are recognisably wrong.
        Err(_) => Time::ZERO,
    }
}
