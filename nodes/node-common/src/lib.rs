//! The shell around every engine of the stack.
//!
//! An engine is a plain struct with `step(inputs, now) -> outputs`; everything
//! a process needs around it lives here, once: command line, ROS 2 parameter
//! files, the DDS participant (restricted to the configured interfaces),
//! publishers and subscriptions built from the topic table in `usv_msgs::topics`,
//! DDS Security (keystore, enclave, the watch on refused participants),
//! `/diagnostics`, `tracing` logs, the wall clock, and SIGINT/SIGTERM.

pub mod cli;
pub mod clock;
pub mod dds;
pub mod diagnostics;
pub mod logging;
pub mod params;
pub mod security;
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

/// The `main` of every node binary: logging, the node's `run`, and on a start
/// error a message on stderr (and in the log) and exit status 1, so a
/// supervisor sees the failure and the operator reads why.
pub fn main_of(node_name: &str, run: impl FnOnce() -> Result<(), StartError>) {
    logging::init(node_name);
    if let Err(e) = run() {
        tracing::error!("{e}");
        eprintln!("{}: {e}", node_name.replace('_', "-"));
        std::process::exit(1);
    }
}

/// Answers `--print-defaults` and `--interface`: true when one was asked for
/// (and printed), so the node should exit without joining DDS.
pub fn answer_info_flags<P: NodeParams>(
    args: &CommonArgs,
    node_name: &str,
    subscribes: &[usv_msgs::topics::TopicInfo],
    publishes: &[usv_msgs::topics::TopicInfo],
) -> bool {
    if args.print_defaults {
        print!("{}", params::defaults_yaml::<P>(node_name));
        true
    } else if args.interface {
        print!("{}", cli::interface_text(node_name, subscribes, publishes));
        true
    } else {
        false
    }
}
