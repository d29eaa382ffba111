//! `/diagnostics` as ROS 2 tools expect it: one `DiagnosticArray` per period,
//! a status per component named `<node>: <component>`, the vessel namespace as
//! hardware id, counters as key/value pairs.

use crate::dds::{NodeHandle, TopicPublisher};
use crate::security::{self, SecurityState};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use usv_msgs::std_msgs::Header;
use usv_msgs::topics;

pub struct DiagnosticsPublisher {
    publisher: TopicPublisher<DiagnosticArray>,
    node_name: String,
    hardware_id: String,
    security: SecurityState,
}

impl DiagnosticsPublisher {
    pub fn new(node: &mut NodeHandle) -> Result<DiagnosticsPublisher, crate::StartError> {
        Ok(DiagnosticsPublisher {
            publisher: node.publisher(&topics::DIAGNOSTICS)?,
            node_name: node.name.clone(),
            hardware_id: node.namespace.clone(),
            security: node.security.clone(),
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

    /// Publishes `status` and, from every node, how it joined DDS: a node
    /// without DDS Security says so on every report (WARN), not only in its
    /// start-up log.
    pub fn publish(&self, now: Time, mut status: Vec<DiagnosticStatus>) {
        status.push(self.security_status());
        self.publisher.publish(DiagnosticArray { header: Header::new(now, ""), status });
    }

    /// How this node joined DDS.
    pub fn security(&self) -> &SecurityState {
        &self.security
    }

    fn security_status(&self) -> DiagnosticStatus {
        match &self.security {
            SecurityState::Secured { keystore, enclave } => self.status(
                DiagnosticStatus::OK,
                "security",
                format!("DDS security on: enclave {enclave}"),
                vec![
                    KeyValue::new("enabled", true),
                    KeyValue::new("enclave", enclave.as_str()),
                    KeyValue::new("keystore", keystore.display().to_string()),
                ],
            ),
            SecurityState::Off { why } => self.status(
                DiagnosticStatus::WARN,
                "security",
                security::OFF_WARNING,
                vec![KeyValue::new("enabled", false), KeyValue::new("why", why.as_str())],
            ),
        }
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
