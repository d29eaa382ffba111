//! `/diagnostics` as ROS 2 tools expect it: one `DiagnosticArray` per period,
//! a status per component named `<node>: <component>`, the vessel namespace as
//! hardware id, counters as key/value pairs.

use crate::dds::{NodeHandle, TopicPublisher};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use usv_msgs::std_msgs::Header;
use usv_msgs::topics;

pub struct DiagnosticsPublisher {
    publisher: TopicPublisher<DiagnosticArray>,
    node_name: String,
    hardware_id: String,
}

impl DiagnosticsPublisher {
    pub fn new(node: &mut NodeHandle) -> Result<DiagnosticsPublisher, crate::StartError> {
        Ok(DiagnosticsPublisher {
            publisher: node.publisher(&topics::DIAGNOSTICS)?,
            node_name: node.name.clone(),
            hardware_id: node.namespace.clone(),
        })
    }

    /// A status of this node's `component`.
    pub fn status(
        &self,
        level: u8,
        component: &str,
        message: impl Into<String>,
        values: Vec<KeyValue>,
    ) -> DiagnosticStatus {
        DiagnosticStatus {
            level,
            name: format!("{}: {}", self.node_name, component),
            message: message.into(),
            hardware_id: self.hardware_id.clone(),
            values,
        }
    }

    pub fn publish(&self, now: Time, status: Vec<DiagnosticStatus>) {
        self.publisher.publish(DiagnosticArray { header: Header::new(now, ""), status });
    }
}

/// The worst level among statuses (OK < WARN < ERROR; STALE counts as ERROR
/// for a summary, since nobody should act on stale data).
pub fn worst_level(status: &[DiagnosticStatus]) -> u8 {
    status
        .iter()
        .map(|s| if s.level == DiagnosticStatus::STALE { DiagnosticStatus::ERROR } else { s.level })
        .max()
        .unwrap_or(DiagnosticStatus::OK)
}
