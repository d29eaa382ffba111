//! Clean shutdown on SIGINT/SIGTERM: the node's loop ends, publishers and the
//! DDS participant are dropped, and RustDDS tells its peers it is leaving —
//! otherwise they keep it in their graph until its lease runs out.

use futures::StreamExt;

/// Resolves at the first SIGINT or SIGTERM. If the handlers cannot be
/// installed, never resolves and logs why (the node still runs; it will just
/// die uncleanly on a signal).
pub async fn signal() {
    use async_signal::{Signal, Signals};
    match Signals::new([Signal::Int, Signal::Term]) {
        Ok(mut signals) => {
            if let Some(Ok(sig)) = signals.next().await {
                tracing::info!(?sig, "shutting down");
            }
        }
        Err(e) => {
            tracing::error!(error = %e, "cannot install signal handlers");
            futures::future::pending::<()>().await;
        }
    }
}
