//! `sensor_msgs` of ROS 2 (the types this stack uses).

use crate::std_msgs::Header;
use serde::{Deserialize, Serialize};

/// `sensor_msgs/msg/NavSatStatus`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct NavSatStatus {
    pub status: i8,
    pub service: u16,
}

crate::ros_message!(NavSatStatus, "sensor_msgs", "NavSatStatus", "../std/sensor_msgs/msg/NavSatStatus.msg", []);

impl NavSatStatus {
    pub const STATUS_UNKNOWN: i8 = -2;
    pub const STATUS_NO_FIX: i8 = -1;
    pub const STATUS_FIX: i8 = 0;
    pub const STATUS_SBAS_FIX: i8 = 1;
    pub const STATUS_GBAS_FIX: i8 = 2;

    pub const SERVICE_UNKNOWN: u16 = 0;
    pub const SERVICE_GPS: u16 = 1;
    pub const SERVICE_GLONASS: u16 = 2;
    pub const SERVICE_COMPASS: u16 = 4;
    pub const SERVICE_GALILEO: u16 = 8;

    pub fn has_fix(&self) -> bool {
        self.status >= Self::STATUS_FIX
    }
}

/// `sensor_msgs/msg/NavSatFix`: latitude/longitude in **degrees** (the ROS
/// standard; the stack's own types use radians), WGS 84, altitude above the
/// ellipsoid, covariance ENU in m².
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct NavSatFix {
    pub header: Header,
    pub status: NavSatStatus,
    pub latitude: f64,
    pub longitude: f64,
    pub altitude: f64,
    pub position_covariance: [f64; 9],
    pub position_covariance_type: u8,
}

crate::ros_message!(
    NavSatFix,
    "sensor_msgs",
    "NavSatFix",
    "../std/sensor_msgs/msg/NavSatFix.msg",
    [Header, NavSatStatus]
);

impl NavSatFix {
    pub const COVARIANCE_TYPE_UNKNOWN: u8 = 0;
    pub const COVARIANCE_TYPE_APPROXIMATED: u8 = 1;
    pub const COVARIANCE_TYPE_DIAGONAL_KNOWN: u8 = 2;
    pub const COVARIANCE_TYPE_KNOWN: u8 = 3;
}
