//! Command-line options every node binary takes.

use clap::Args;
use std::net::IpAddr;
use std::path::PathBuf;

/// Default vessel namespace: one namespace per vessel, so one shore network
/// can carry several ships.
pub const DEFAULT_NAMESPACE: &str = "/usv";

#[derive(Debug, Clone, Args)]
pub struct CommonArgs {
    /// ROS 2 parameter file (`<node>: ros__parameters: ...`; `/**` and
    /// `/<namespace>/<node>` sections are honoured too). Unknown keys are an error.
    #[arg(long = "params-file", value_name = "FILE")]
    pub params_file: Option<PathBuf>,

    /// Vessel namespace; topics without a leading `/` live under it.
    #[arg(long, default_value = DEFAULT_NAMESPACE, env = "USV_NAMESPACE")]
    pub namespace: String,

    /// Only these local addresses are used for DDS multicast and announced to
    /// peers (repeatable, or comma-separated in USV_DDS_INTERFACES). On a ship
    /// this picks the control network; empty means every interface.
    #[arg(long = "dds-interface", value_name = "ADDR", env = "USV_DDS_INTERFACES", value_delimiter = ',')]
    pub dds_interfaces: Vec<IpAddr>,

    /// Take the time from `/clock` (a simulator or a bag played with
    /// `--clock`) instead of the system clock, as ROS 2's `use_sim_time`
    /// parameter does; that parameter in the parameter file works too.
    #[arg(
        long = "use-sim-time",
        env = "USV_USE_SIM_TIME",
        action = clap::ArgAction::SetTrue,
        value_parser = clap::builder::BoolishValueParser::new()
    )]
    pub use_sim_time: bool,

    /// DDS Security keystore (SROS2 layout: `make-keystore.sh`); the node
    /// joins with the enclave `KEYSTORE/enclaves/<enclave>`. Without it (and
    /// without ROS_SECURITY_ENABLE=true + ROS_SECURITY_KEYSTORE) the node
    /// runs unsecured, and says so loudly.
    #[arg(long, value_name = "DIR")]
    pub keystore: Option<PathBuf>,

    /// The enclave in the keystore (default `/<namespace>/<node>`, e.g.
    /// /usv/track_controller); ROS_SECURITY_ENCLAVE_OVERRIDE wins over it.
    #[arg(long, value_name = "PATH")]
    pub enclave: Option<String>,

    /// Print this node's parameters with their default values as a ROS 2
    /// parameter file, and exit.
    #[arg(long)]
    pub print_defaults: bool,

    /// Print the topics this node publishes and subscribes, and exit.
    #[arg(long)]
    pub interface: bool,
}

/// `ROS_DOMAIN_ID` as ROS 2 reads it: unset or empty means 0; anything that is
/// not a domain id RTPS can map to ports (0..=232) is refused, not guessed.
pub fn ros_domain_id() -> Result<u16, String> {
    match std::env::var("ROS_DOMAIN_ID") {
        Err(_) => Ok(0),
        Ok(s) if s.trim().is_empty() => Ok(0),
        Ok(s) => match s.trim().parse::<u16>() {
            Ok(id) if id <= 232 => Ok(id),
            _ => Err(format!("ROS_DOMAIN_ID={s:?} is not a domain id in 0..=232")),
        },
    }
}

/// What `--interface` prints: the topics a node subscribes and publishes, with
/// their types and QoS, from the topic table.
pub fn interface_text(
    node_name: &str,
    subscribes: &[usv_msgs::topics::TopicInfo],
    publishes: &[usv_msgs::topics::TopicInfo],
) -> String {
    let line = |t: &usv_msgs::topics::TopicInfo| {
        format!(
            "  {:<24} {:<36} {:?}/{:?}/depth {}\n",
            t.name,
            t.message.ros_name(),
            t.qos.reliability,
            t.qos.durability,
            t.qos.depth
        )
    };
    let mut s = format!("{node_name}\nsubscribes:\n");
    if subscribes.is_empty() {
        s.push_str("  (nothing)\n");
    }
    subscribes.iter().for_each(|t| s.push_str(&line(t)));
    s.push_str("publishes:\n");
    publishes.iter().for_each(|t| s.push_str(&line(t)));
    s
}
