//! DDS set-up: one participant per process, restricted to the configured
//! interfaces, and publishers/subscriptions made only from `usv_msgs::topics`.

use crate::cli::{CommonArgs, ros_domain_id};
use crate::clock::Clock;
use crate::security::{self, SecurityState};
use futures::{Stream, StreamExt};
use ros2_client::dds::rustdds::{self, DomainParticipantBuilder};
use ros2_client::{
    Context, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher, Subscription,
    qos::{Durability, History, QosProfile, Reliability, WhenFull},
};
use std::sync::atomic::{AtomicU64, Ordering};
use usv_msgs::RosMessage;
use usv_msgs::topics::{self, Qos, Topic};

/// The `ros2-client` QoS for a topic of the table. Reliable publishers wait
/// at most 50 ms for a full send window: a stuck subscriber must not stall a
/// node's loop for longer than one sensor period.
pub fn qos_profile(qos: &Qos) -> QosProfile {
    let reliability = match qos.reliability {
        topics::Reliability::BestEffort => Reliability::BestEffort,
        topics::Reliability::Reliable => {
            Reliability::Reliable { when_full: WhenFull::Wait(std::time::Duration::from_millis(50)) }
        }
    };
    let durability = match qos.durability {
        topics::Durability::Volatile => Durability::Volatile,
        topics::Durability::TransientLocal => Durability::TransientLocal,
    };
    QosProfile::publisher_default()
        .reliability(reliability)
        .durability(durability)
        .history(History::KeepLast { depth: qos.depth })
}

/// A node on its own DDS participant.
pub struct NodeHandle {
    pub node: Node,
    pub context: Context,
    pub namespace: String,
    pub name: String,
    /// With DDS Security or not (every node reports it on /diagnostics).
    pub security: SecurityState,
}

impl NodeHandle {
    /// Joins the domain of `ROS_DOMAIN_ID` as `<namespace>/<name>`.
    pub fn new(name: &str, args: &CommonArgs) -> Result<NodeHandle, crate::StartError> {
        let domain_id = ros_domain_id().map_err(crate::StartError::Dds)?;
        Self::with_domain(name, args, domain_id)
    }

    /// As [`NodeHandle::new`], with the enclave to use by default (see
    /// [`NodeHandle::with_domain_and_enclave`]).
    pub fn new_in_enclave(
        name: &str,
        args: &CommonArgs,
        default_enclave: &str,
    ) -> Result<NodeHandle, crate::StartError> {
        let domain_id = ros_domain_id().map_err(crate::StartError::Dds)?;
        Self::with_domain_and_enclave(name, args, domain_id, default_enclave)
    }

    /// As [`NodeHandle::new`], on an explicit domain (tests, tools).
    pub fn with_domain(name: &str, args: &CommonArgs, domain_id: u16) -> Result<NodeHandle, crate::StartError> {
        Self::with_domain_and_enclave(name, args, domain_id, &security::default_enclave(&args.namespace, name))
    }

    /// As [`NodeHandle::with_domain`], with the enclave to use when neither
    /// `--enclave` nor ROS_SECURITY_ENCLAVE_OVERRIDE names one (a shore post
    /// is `/shore/<post id>`, not a node of the vessel).
    pub fn with_domain_and_enclave(
        name: &str,
        args: &CommonArgs,
        domain_id: u16,
        default_enclave: &str,
    ) -> Result<NodeHandle, crate::StartError> {
        let dds = |e: String| crate::StartError::Dds(e);
        let plan = security::plan(args, default_enclave, |k| std::env::var(k).ok())
            .map_err(|e| crate::StartError::Other(format!("DDS security: {e}")))?;
        // RustDDS warns at start when ROS_DISTRO is unset; say which distribution
        // the wire format follows instead of leaving every log with a warning.
        if std::env::var_os("ROS_DISTRO").is_none() {
            // SAFETY: called during start-up before the node starts any thread
            // of its own; RustDDS reads the variable in this same thread below.
            unsafe { std::env::set_var("ROS_DISTRO", "jazzy") };
        }
        let mut builder = DomainParticipantBuilder::new(domain_id);
        if !args.dds_interfaces.is_empty() {
            builder = builder.with_only_networks(args.dds_interfaces.iter().copied());
        }
        if let Some(files) = plan.config_files() {
            builder = builder.builtin_security(files);
        }
        let participant = builder.build().map_err(|e| match &plan.state {
            SecurityState::Secured { keystore, enclave } => dds(format!(
                "secured participant on domain {domain_id} (keystore {}, enclave {enclave}): {e:?}",
                keystore.display()
            )),
            SecurityState::Off { .. } => dds(format!("participant on domain {domain_id}: {e:?}")),
        })?;
        let context = Context::from_domain_participant(participant).map_err(|e| dds(format!("{e:?}")))?;
        let node_name = NodeName::new(&args.namespace, name)
            .map_err(|e| dds(format!("node name {}/{name}: {e:?}", args.namespace)))?;
        let node = context
            .new_node(node_name, NodeOptions::new().enable_rosout(true).start_parameter_services(false))
            .map_err(|e| dds(format!("{e:?}")))?;
        match &plan.state {
            SecurityState::Secured { keystore, enclave } => tracing::info!(
                node = name, namespace = %args.namespace, domain_id, interfaces = ?args.dds_interfaces,
                keystore = %keystore.display(), enclave, "joined DDS with DDS Security"
            ),
            SecurityState::Off { why } => {
                tracing::info!(node = name, namespace = %args.namespace, domain_id, interfaces = ?args.dds_interfaces, "joined DDS");
                tracing::warn!(why = %why, "{}", security::OFF_WARNING);
            }
        }
        Ok(NodeHandle { node, context, namespace: args.namespace.clone(), name: name.to_owned(), security: plan.state })
    }

    /// A second node of the same name in another namespace, on this node's
    /// participant: a shore post watching several vessels is one DDS
    /// participant, not one per vessel.
    pub fn sibling(&self, namespace: &str) -> Result<NodeHandle, crate::StartError> {
        let dds = |e: String| crate::StartError::Dds(e);
        let node_name = NodeName::new(namespace, &self.name)
            .map_err(|e| dds(format!("node name {namespace}/{}: {e:?}", self.name)))?;
        let node = self
            .context
            .new_node(node_name, NodeOptions::new().enable_rosout(true).start_parameter_services(false))
            .map_err(|e| dds(format!("{e:?}")))?;
        Ok(NodeHandle {
            node,
            context: self.context.clone(),
            namespace: namespace.to_owned(),
            name: self.name.clone(),
            security: self.security.clone(),
        })
    }

    fn ros_topic<M: RosMessage>(&mut self, topic: &Topic<M>) -> Result<rustdds::Topic, crate::StartError> {
        let name =
            Name::parse(topic.name).map_err(|e| crate::StartError::Dds(format!("topic name {}: {e:?}", topic.name)))?;
        self.node
            .create_topic(&name, MessageTypeName::new(M::PACKAGE, M::NAME), &qos_profile(&topic.qos))
            .map_err(|e| crate::StartError::Dds(format!("topic {}: {e:?}", topic.name)))
    }

    pub fn publisher<M: RosMessage>(&mut self, topic: &Topic<M>) -> Result<TopicPublisher<M>, crate::StartError> {
        let t = self.ros_topic(topic)?;
        let inner = self
            .node
            .create_publisher(&t, Some(qos_profile(&topic.qos)))
            .map_err(|e| crate::StartError::Dds(format!("publisher {}: {e:?}", topic.name)))?;
        Ok(TopicPublisher { inner, topic: topic.name, failures: AtomicU64::new(0), published: AtomicU64::new(0) })
    }

    pub fn subscription<M: RosMessage>(&mut self, topic: &Topic<M>) -> Result<TopicSubscription<M>, crate::StartError> {
        let t = self.ros_topic(topic)?;
        let inner = self
            .node
            .create_subscription(&t, Some(qos_profile(&topic.qos)))
            .map_err(|e| crate::StartError::Dds(format!("subscription {}: {e:?}", topic.name)))?;
        Ok(TopicSubscription { inner, topic: topic.name })
    }

    /// The spinner serves parameter services and graph events; without it
    /// `wait_for_*` and publisher/subscription counts never change.
    pub fn spinner(&mut self) -> Result<impl std::future::Future<Output = ()> + Send + 'static, crate::StartError> {
        let spinner = self.node.spinner().map_err(|e| crate::StartError::Dds(format!("spinner: {e:?}")))?;
        Ok(async move {
            if let Err(e) = spinner.spin().await {
                tracing::error!(error = ?e, "ros2-client spinner stopped");
            }
        })
    }

    /// The node's clock: simulated time from `/clock` when `--use-sim-time`
    /// (or `use_sim_time: true` in the parameter file) says so, else the
    /// system clock. With simulated time the second value is the task that
    /// feeds the clock from `/clock`: spawn it, and drop it before leaving.
    pub fn clock(&mut self, args: &CommonArgs) -> Result<(Clock, Option<ClockFeed>), crate::StartError> {
        let from_file = crate::params::use_sim_time(args.params_file.as_deref(), &args.namespace, &self.name)?;
        if !(args.use_sim_time || from_file) {
            return Ok((Clock::system(), None));
        }
        let clock = Clock::sim();
        let subscription = self.subscription(&topics::CLOCK)?;
        let feed = clock.clone();
        tracing::info!("on simulated time: waiting for /clock");
        let task = Box::pin(async move {
            let mut first = true;
            let mut stream = subscription.stream();
            while let Some(c) = futures::StreamExt::next(&mut stream).await {
                if first {
                    tracing::info!(clock_s = c.clock.as_secs_f64(), "first /clock");
                    first = false;
                }
                feed.set_sim_time(c.clock);
            }
        });
        Ok((clock, Some(task)))
    }

    pub fn fully_qualified_name(&self) -> String {
        self.node.fully_qualified_name()
    }
}

/// The task that feeds a simulated clock from `/clock`.
pub type ClockFeed = std::pin::Pin<Box<dyn std::future::Future<Output = ()> + Send + 'static>>;

/// Leaves DDS in the order that keeps ros2-client from erroring on exit (RustDDS
/// itself still logs a few harmless errors from its own drop order): the node
/// (after its publishers and subscriptions, which the caller drops first)
/// while the spinner task still runs, so the node can tell it to stop; then
/// the spinner, whose readers go before the participant they belong to.
pub async fn leave<T>(node: NodeHandle, spinner: smol::Task<T>) {
    drop(node);
    let _ = futures::future::select(spinner, smol::Timer::after(std::time::Duration::from_secs(2))).await;
}

/// A publisher that knows its topic and counts what it could not send; a
/// failed write is reported on /diagnostics, it does not stop the node.
pub struct TopicPublisher<M: RosMessage> {
    inner: Publisher<M>,
    pub topic: &'static str,
    failures: AtomicU64,
    published: AtomicU64,
}

impl<M: RosMessage> TopicPublisher<M> {
    pub fn publish(&self, message: M) {
        match self.inner.publish(message) {
            Ok(()) => {
                self.published.fetch_add(1, Ordering::Relaxed);
            }
            Err(e) => {
                let n = self.failures.fetch_add(1, Ordering::Relaxed);
                // The first failure and then every 100th: a dead peer can make every write fail.
                if n.is_multiple_of(100) {
                    tracing::warn!(topic = self.topic, error = ?e, failures = n + 1, "publish failed");
                }
            }
        }
    }

    pub fn published(&self) -> u64 {
        self.published.load(Ordering::Relaxed)
    }

    pub fn failures(&self) -> u64 {
        self.failures.load(Ordering::Relaxed)
    }

    pub fn subscription_count(&self, node: &NodeHandle) -> usize {
        self.inner.get_subscription_count(&node.node)
    }
}

pub struct TopicSubscription<M: RosMessage> {
    inner: Subscription<M>,
    pub topic: &'static str,
}

impl<M: RosMessage> TopicSubscription<M> {
    /// Messages as they arrive. A sample that does not deserialize is logged
    /// and skipped: one bad peer must not end the stream.
    pub fn stream(&self) -> impl Stream<Item = M> + Unpin + '_ {
        let topic = self.topic;
        Box::pin(self.inner.async_stream().filter_map(move |r| {
            let out = match r {
                Ok((msg, _info)) => Some(msg),
                Err(e) => {
                    tracing::warn!(topic, error = ?e, "dropped a sample that could not be read");
                    None
                }
            };
            futures::future::ready(out)
        }))
    }

    pub fn publisher_count(&self, node: &NodeHandle) -> usize {
        self.inner.get_publisher_count(&node.node)
    }
}
