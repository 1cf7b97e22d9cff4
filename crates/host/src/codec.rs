//! What a strategy's measurements and command are on the wire: a [`Codec`] maps the
//! fixed payload of a sample to the controller's `Measurements` and its `Command` to a
//! command's payload. One small impl per strategy (`strategy/`), no logic.

use crate::wire::PAYLOAD_LEN;

pub type Payload = [f64; PAYLOAD_LEN];

pub trait Codec {
    type Measurements;
    type Command;

    /// The measurements of a sample's payload. Times in it are plant loop time;
    /// `to_loop_ns` turns one into the host's loop time.
    fn measurements(&self, payload: &Payload, to_loop_ns: impl Fn(i64) -> i64) -> Self::Measurements;

    /// A command's payload.
    fn command(&self, command: &Self::Command, payload: &mut Payload);
}
