//! `tracing` set-up shared by the nodes.

use tracing_subscriber::EnvFilter;

/// Logs to stderr, filtered by `RUST_LOG` (default `info`, with RustDDS's
/// chatty discovery at `warn`). RustDDS and ros2-client log through the `log`
/// crate; the bridge makes their warnings (e.g. QoS mismatches) visible here.
pub fn init(node_name: &str) {
    let _ = tracing_log::LogTracer::init();
    let filter =
        EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info,rustdds=warn,ros2_client=warn"));
    let _ =
        tracing_subscriber::fmt().with_env_filter(filter).with_writer(std::io::stderr).with_target(false).try_init();
    tracing::debug!(node = node_name, "logging started");
}

/// As [`init`], into `file` (appended, no colours): for a program that owns
/// the terminal (the shore post's UI), where log lines would garble the screen.
pub fn init_to_file(node_name: &str, file: &std::path::Path) -> std::io::Result<()> {
    let f = std::fs::OpenOptions::new().create(true).append(true).open(file)?;
    let _ = tracing_log::LogTracer::init();
    let filter =
        EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info,rustdds=warn,ros2_client=warn"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::sync::Mutex::new(f))
        .with_ansi(false)
        .with_target(false)
        .try_init();
    tracing::info!(node = node_name, "logging started");
    Ok(())
}
