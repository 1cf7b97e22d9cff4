//! Each strategy the host runs: its controller from a config file (the serde form of its
//! native config; the paper's defaults where the file is silent) and its [`Codec`](crate::Codec).

pub mod fourfinger;
pub mod inhand;
pub mod scoop;
pub mod spin;
pub mod throwcatch;
