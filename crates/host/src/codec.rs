//! What a strategy's measurements and command are on the wire: a [`Codec`] maps the
//! fixed payload of a sample to the controller's `Measurements` and its `Command` to a
//! command's payload. One small impl per strategy (`strategy/`), no logic.

use crate::wire::{MAX_PAYLOAD_LEN, PAYLOAD_LEN};

/// A message's payload: room for the longest; a strategy uses its own
/// [`Codec::PAYLOAD_LEN`] first values.
pub type Payload = [f64; MAX_PAYLOAD_LEN];

pub trait Codec {
    type Measurements;
    type Command;

    /// f64 of the payload both ways (the wire's default, 24, unless the strategy's
    /// measurements or command need more: at most [`MAX_PAYLOAD_LEN`]).
    const PAYLOAD_LEN: usize = PAYLOAD_LEN;

    /// The measurements of a sample's payload. Times in it are plant loop time;
    /// `to_loop_ns` turns one into the host's loop time.
    fn measurements(&self, payload: &Payload, to_loop_ns: impl Fn(i64) -> i64) -> Self::Measurements;

    /// A command's payload.
    fn command(&self, command: &Self::Command, payload: &mut Payload);
}
