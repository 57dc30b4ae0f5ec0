//! What can go wrong between the bridge and the camera pipeline.
use std::time::Duration;

use super::health::StaleReason;

/// Errors of the camera reward pipeline's shared-memory side.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RewardError {
    /// A service name built from the user's prefix is not one iceoryx2 accepts.
    #[error("invalid iceoryx2 service name {name:?}: use letters, digits, '/', '-' and '_'")]
    InvalidServiceName {
        /// The name that was refused.
        name: String,
    },
    /// An iceoryx2 call failed (creating a node, opening a service, creating a port, loaning, sending).
    #[error(
        "iceoryx2 {op} failed on {service}: {reason} (stale shared memory from a crashed run is cleaned by \
         the next node; if this persists, look at /dev/shm and /tmp/iceoryx2)"
    )]
    Ipc {
        /// What was being done.
        op: &'static str,
        /// The service (or node) concerned.
        service: String,
        /// iceoryx2's own description of the failure.
        reason: String,
    },
    /// No usable reward sample for the step arrived within the timeout: the learner must not go on.
    #[error(
        "no reward for the step that ended at {step_end_ns} ns after waiting {waited:?}: {reason}"
    )]
    Timeout {
        /// The step end that was asked for.
        step_end_ns: u64,
        /// How long the source waited.
        waited: Duration,
        /// Why no sample came, as far as the source can tell.
        reason: StaleReason,
    },
}

impl RewardError {
    /// An [`RewardError::Ipc`] from any iceoryx2 error.
    pub(crate) fn ipc(op: &'static str, service: &str, err: impl std::fmt::Debug) -> Self {
        Self::Ipc {
            op,
            service: service.to_owned(),
            reason: format!("{err:?}"),
        }
    }
}
