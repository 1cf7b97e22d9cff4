//! The controller host of `regrasp`: a strategy's Rust controller on rtloop's wall
//! clock, in front of a plant server (or a robot driver) over loopback UDP, with no
//! Python in the process.
//!
//! * [`wire`]: the fixed message of a sample and of a command (sequence number,
//!   timestamps, fixed payload: 240 bytes, 256 for the four-finger hand's longer payload).
//! * [`UdpLink`]: one end of the link, counting lost, late, out-of-order and malformed
//!   messages.
//! * [`PlantIo`]: the controller's [`HardwareIo`](regrasp_control::HardwareIo) over the
//!   link (newest sample in, command out, the sample's age at command time recorded).
//! * [`Watched`]: the [`ControllerTask`](regrasp_control::ControllerTask) with the link's
//!   stale-data watchdog; [`session`] runs it on the wall clock and reports.
//! * [`strategy`]: each strategy's controller from its config and its [`Codec`]
//!   (inhand, scoop, throwcatch, spin, fourfinger).

mod arrival;
mod codec;
mod link;
mod plant_io;
pub mod session;
pub mod strategy;
mod watched;
pub mod wire;

pub use codec::{Codec, Payload};
pub use link::{LinkCounters, UdpLink};
pub use plant_io::PlantIo;
pub use watched::Watched;
