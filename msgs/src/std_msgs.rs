//! `std_msgs` of ROS 2.

use crate::builtin_interfaces::Time;
use serde::{Deserialize, Serialize};

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

crate::ros_message!(Header, "std_msgs", "Header", "../std/std_msgs/msg/Header.msg", [Time]);

impl Header {
    pub fn new(stamp: Time, frame_id: impl Into<String>) -> Header {
        Header { stamp, frame_id: frame_id.into() }
    }
}
