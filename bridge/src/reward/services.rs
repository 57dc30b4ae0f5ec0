//! The iceoryx2 services of the camera pipeline and the one place their quality of service is set.
//!
//! Every process opens the services through [`Topic`] and [`Services`], so the settings always agree
//! (iceoryx2 refuses to open a service whose settings are incompatible with the existing one). Each topic
//! is a publish-subscribe service plus an event service of the same name: a publisher notifies after each
//! sample, so a subscriber may sleep in [`Inbox::wait`] instead of spinning.
//!
//! | topic | payload | published by | subscribed by |
//! |---|---|---|---|
//! | `<prefix>/pose` | [`Pose`] | the world's loop ([`super::PosePublisher`]) | `tether-camera --sim` |
//! | `<prefix>/frames` | [`Frame`] | `tether-camera` | `tether-reward` |
//! | `<prefix>/rewards` | [`RewardSample`] | `tether-reward` | the bridge ([`super::CameraReward`]) |
use std::fmt::Debug;
use std::time::Duration;

use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::port::update_connections::UpdateConnections as _;
use iceoryx2::prelude::*;
use iceoryx2::sample::Sample;
use iceoryx2::service::port_factory::publish_subscribe::PortFactory as PubSubFactory;

use super::error::RewardError;
use super::payload::{Frame, Pose, RewardSample};

/// The service prefix used when none is given.
pub const DEFAULT_PREFIX: &str = "tether/camera";

/// A node of this process in iceoryx2 (one per process is enough; it owns the process' ports).
pub type IpcNode = Node<ipc::Service>;

/// A sample received from shared memory (dereferences to the payload; dropping it returns the memory).
pub type Received<T> = Sample<ipc::Service, T, ()>;

/// Most publishers of one topic at a time: one live one, and room for a restarted one while iceoryx2 has
/// not yet reclaimed the slot of one that was killed.
const MAX_PUBLISHERS: usize = 4;
/// Most subscribers of one topic: the pipeline's own, a monitor, a benchmark, and restarts.
const MAX_SUBSCRIBERS: usize = 8;
/// Most nodes attached to one service.
const MAX_NODES: usize = 16;
/// The largest buffer a subscriber may ask for (see [`Topic::SUBSCRIBER_BUFFER`]).
const MAX_BUFFER: usize = 64;
/// Samples a publisher keeps for late subscribers: one, so a restarted process picks up the newest frame,
/// pose or sample even when the world is paused waiting for it.
const HISTORY: usize = 1;

/// A payload type with its topic's name and the subscriber buffer its consumer needs.
pub trait Topic: Debug + Default + ZeroCopySend + Copy + 'static {
    /// The last component of the service name.
    const NAME: &'static str;
    /// Samples a subscriber buffers before the oldest is dropped.
    const SUBSCRIBER_BUFFER: usize;
}

impl Topic for Pose {
    const NAME: &'static str = "pose";
    // The camera renders every pose; a burst of poses from a fast world must not be lost.
    const SUBSCRIBER_BUFFER: usize = MAX_BUFFER;
}

impl Topic for Frame {
    const NAME: &'static str = "frames";
    // The reward process wants the newest frame; a slow one skips frames and says so (frames_skipped).
    const SUBSCRIBER_BUFFER: usize = 2;
}

impl Topic for RewardSample {
    const NAME: &'static str = "rewards";
    // The bridge looks for the first sample at or after a step's end; keep what arrived while it learned.
    const SUBSCRIBER_BUFFER: usize = MAX_BUFFER;
}

/// The names of one pipeline's services: `<prefix>/pose`, `<prefix>/frames`, `<prefix>/rewards`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Services {
    prefix: String,
}

impl Default for Services {
    fn default() -> Self {
        Self {
            prefix: DEFAULT_PREFIX.to_owned(),
        }
    }
}

impl Services {
    /// The services under `prefix` (for example `tether/camera`, or a unique one per test).
    pub fn new(prefix: &str) -> Result<Self, RewardError> {
        let ok = !prefix.is_empty()
            && prefix
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '/' | '-' | '_' | '.'));
        if !ok {
            return Err(RewardError::InvalidServiceName {
                name: prefix.to_owned(),
            });
        }
        Ok(Self {
            prefix: prefix.to_owned(),
        })
    }

    /// The prefix.
    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    /// The full service name of topic `T`.
    pub fn name_of<T: Topic>(&self) -> String {
        format!("{}/{}", self.prefix, T::NAME)
    }

    /// Opens (or creates) topic `T` for publishing.
    pub fn outbox<T: Topic>(&self, node: &IpcNode) -> Result<Outbox<T>, RewardError> {
        let name = self.name_of::<T>();
        let (service, event) = open::<T>(node, &name)?;
        let publisher = service
            .publisher_builder()
            .create()
            .map_err(|e| RewardError::ipc("creating a publisher", &name, e))?;
        let notifier = event
            .notifier_builder()
            .create()
            .map_err(|e| RewardError::ipc("creating a notifier", &name, e))?;
        Ok(Outbox {
            publisher,
            notifier,
            service,
            name,
        })
    }

    /// Opens (or creates) topic `T` for subscribing.
    pub fn inbox<T: Topic>(&self, node: &IpcNode) -> Result<Inbox<T>, RewardError> {
        let name = self.name_of::<T>();
        let (service, event) = open::<T>(node, &name)?;
        let subscriber = service
            .subscriber_builder()
            .buffer_size(T::SUBSCRIBER_BUFFER)
            .create()
            .map_err(|e| RewardError::ipc("creating a subscriber", &name, e))?;
        let listener = event
            .listener_builder()
            .create()
            .map_err(|e| RewardError::ipc("creating a listener", &name, e))?;
        Ok(Inbox {
            subscriber,
            listener,
            service,
            name,
        })
    }
}

/// Creates this process' node, named for `iox2 node list`. Signal handling is left to the process (no
/// iceoryx2 handler swallows Ctrl-C); nodes of processes that died are cleaned up by the next node made.
pub fn node(name: &str) -> Result<IpcNode, RewardError> {
    // iceoryx2 warns on stderr that no config file exists (the defaults are what the pipeline wants);
    // keep its errors, and let IOX2_LOG_LEVEL ask for more.
    set_log_level_from_env_or(LogLevel::Error);
    let node_name = NodeName::new(name).map_err(|_| RewardError::InvalidServiceName {
        name: name.to_owned(),
    })?;
    NodeBuilder::new()
        .name(&node_name)
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ipc::Service>()
        .map_err(|e| RewardError::ipc("creating a node", name, e))
}

type EventFactory = iceoryx2::service::port_factory::event::PortFactory<ipc::Service>;

fn open<T: Topic>(
    node: &IpcNode,
    name: &str,
) -> Result<(PubSubFactory<ipc::Service, T, ()>, EventFactory), RewardError> {
    let service_name: ServiceName =
        name.try_into()
            .map_err(|_| RewardError::InvalidServiceName {
                name: name.to_owned(),
            })?;
    let service = node
        .service_builder(&service_name)
        .publish_subscribe::<T>()
        .max_publishers(MAX_PUBLISHERS)
        .max_subscribers(MAX_SUBSCRIBERS)
        .max_nodes(MAX_NODES)
        .history_size(HISTORY)
        .subscriber_max_buffer_size(MAX_BUFFER)
        .enable_safe_overflow(true)
        .open_or_create()
        .map_err(|e| RewardError::ipc("opening the publish-subscribe service", name, e))?;
    let event = node
        .service_builder(&service_name)
        .event()
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(|e| RewardError::ipc("opening the event service", name, e))?;
    Ok((service, event))
}

/// The publishing end of a topic: loans shared memory, lets the caller fill it in place, sends, notifies.
#[derive(Debug)]
pub struct Outbox<T: Topic> {
    publisher: Publisher<ipc::Service, T, ()>,
    notifier: Notifier<ipc::Service>,
    service: PubSubFactory<ipc::Service, T, ()>,
    name: String,
}

impl<T: Topic> Outbox<T> {
    /// Fills a sample in shared memory with `fill` and publishes it; returns how many subscribers got it.
    pub fn send_with(&self, fill: impl FnOnce(&mut T)) -> Result<usize, RewardError> {
        let mut sample = self
            .publisher
            .loan()
            .map_err(|e| RewardError::ipc("loaning a sample", &self.name, e))?;
        fill(sample.payload_mut());
        let reached = sample
            .send()
            .map_err(|e| RewardError::ipc("sending a sample", &self.name, e))?;
        self.notifier
            .notify()
            .map_err(|e| RewardError::ipc("notifying listeners", &self.name, e))?;
        Ok(reached)
    }

    /// Connects subscribers that appeared since the last send and hands them the newest sample (the
    /// history). A publisher with nothing new to send calls this while idle, so that a restarted
    /// subscriber gets what it missed while the producer waits.
    pub fn keep_connected(&self) -> Result<(), RewardError> {
        self.publisher
            .update_connections()
            .map_err(|e| RewardError::ipc("updating connections", &self.name, e))
    }

    /// Subscribers connected now.
    pub fn subscribers(&self) -> usize {
        self.service.dynamic_config().number_of_subscribers()
    }

    /// The service's name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// The subscribing end of a topic.
#[derive(Debug)]
pub struct Inbox<T: Topic> {
    subscriber: Subscriber<ipc::Service, T, ()>,
    listener: Listener<ipc::Service>,
    service: PubSubFactory<ipc::Service, T, ()>,
    name: String,
}

impl<T: Topic> Inbox<T> {
    /// The oldest sample not yet received, if any (never blocks). Connects to publishers that appeared
    /// since the last call, so a restarted publisher is picked up here.
    pub fn receive(&self) -> Result<Option<Received<T>>, RewardError> {
        self.subscriber
            .receive()
            .map_err(|e| RewardError::ipc("receiving a sample", &self.name, e))
    }

    /// Sleeps until a publisher notifies or `timeout` passes (returns early either way; check
    /// [`Self::receive`] after it).
    pub fn wait(&self, timeout: Duration) -> Result<(), RewardError> {
        self.listener
            .timed_wait(|_| {}, timeout)
            .map(|_| ())
            .map_err(|e| RewardError::ipc("waiting for a notification", &self.name, e))
    }

    /// Publishers alive now (0 when the producing process is not running).
    pub fn publishers(&self) -> usize {
        self.service.dynamic_config().number_of_publishers()
    }

    /// The service's name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_prefix_slash_topic_and_bad_prefixes_are_refused() {
        let s = Services::new("lab/qbot-1").unwrap();
        assert_eq!(s.name_of::<Pose>(), "lab/qbot-1/pose");
        assert_eq!(s.name_of::<Frame>(), "lab/qbot-1/frames");
        assert_eq!(s.name_of::<RewardSample>(), "lab/qbot-1/rewards");
        assert_eq!(Services::default().prefix(), DEFAULT_PREFIX);
        for bad in ["", "has space", "semi;colon", "ünï"] {
            assert!(
                matches!(
                    Services::new(bad),
                    Err(RewardError::InvalidServiceName { .. })
                ),
                "{bad}"
            );
        }
    }

    #[test]
    fn a_sample_sent_is_the_sample_received() {
        let services = Services::new(&format!(
            "tether-test/{}/bridge-roundtrip",
            std::process::id()
        ))
        .unwrap();
        let node = node("tether-test-roundtrip").unwrap();
        let inbox = services.inbox::<Pose>(&node).unwrap();
        let outbox = services.outbox::<Pose>(&node).unwrap();
        let pose = Pose {
            seq: 3,
            time_ns: 42,
            led_x_m: 0.5,
            led_y_m: -0.25,
        };
        assert_eq!(outbox.send_with(|p| *p = pose).unwrap(), 1);
        assert_eq!(inbox.publishers(), 1);
        assert_eq!(*inbox.receive().unwrap().unwrap(), pose);
        assert!(inbox.receive().unwrap().is_none());
    }
}
