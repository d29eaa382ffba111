//! The shell around every engine of the stack.
//!
//! An engine is a plain struct with `step(inputs, now) -> outputs`; everything
//! a process needs around it lives here, once: command line, ROS 2 parameter
//! files, the DDS participant (restricted to the configured interfaces),
//! publishers and subscriptions built from the topic table in `usv_msgs::topics`,
//! `/diagnostics`, `tracing` logs, the wall clock, and SIGINT/SIGTERM.

pub mod cli;
pub mod clock;
pub mod diagnostics;
pub mod dds;
pub mod logging;
pub mod params;
pub mod shutdown;

pub use cli::CommonArgs;
pub use dds::{NodeHandle, TopicPublisher, TopicSubscription};
pub use diagnostics::DiagnosticsPublisher;
pub use params::NodeParams;

/// Errors that stop a node at start-up (after start-up, nodes report and go on).
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    #[error("parameters: {0}")]
    Params(#[from] params::ParamsError),
    #[error("DDS: {0}")]
    Dds(String),
    #[error("{0}")]
    Other(String),
}
