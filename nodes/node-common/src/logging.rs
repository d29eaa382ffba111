//! `tracing` set-up shared by the nodes.

use tracing_subscriber::EnvFilter;

/// The `log` logger of every node: RustDDS's records go on to `tracing`
/// (filtered there as configured), and those of its discovery and security
/// modules are read by the [`crate::security::SecurityWatch`] first, so a
/// refused participant is counted even when the filter hides the line.
struct SecurityTap {
    inner: tracing_log::LogTracer,
}

impl log::Log for SecurityTap {
    fn enabled(&self, metadata: &log::Metadata<'_>) -> bool {
        watched(metadata) || self.inner.enabled(metadata)
    }

    fn log(&self, record: &log::Record<'_>) {
        if watched(record.metadata()) {
            crate::security::watch().observe(record.target(), &record.args().to_string());
        }
        self.inner.log(record);
    }

    fn flush(&self) {}
}

/// RustDDS reports refusals at info level or above, from these modules.
fn watched(metadata: &log::Metadata<'_>) -> bool {
    let t = metadata.target();
    metadata.level() <= log::Level::Info
        && (t.starts_with("rustdds::discovery::secure_discovery") || t.starts_with("rustdds::security"))
}

/// Installs the tap as the `log` logger (once; later calls do nothing).
fn init_log_bridge() {
    if log::set_boxed_logger(Box::new(SecurityTap { inner: tracing_log::LogTracer::new() })).is_ok() {
        log::set_max_level(log::LevelFilter::Trace);
    }
}

/// Logs to stderr, filtered by `RUST_LOG` (default `info`, with RustDDS's
/// chatty discovery at `warn`). RustDDS and ros2-client log through the `log`
/// crate; the bridge makes their warnings (e.g. QoS mismatches) visible here.
pub fn init(node_name: &str) {
    init_log_bridge();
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
    init_log_bridge();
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
