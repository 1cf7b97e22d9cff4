//! Control laws, rigid-body dynamics, trajectories and the strategy phase machines of
//! `regrasp`.
//!
//! Controllers follow one interface, after ros2_control and robosuite: construct from a
//! validated config, `reset`, then `update(t, measurements) -> command` each tick.
//! Nothing here allocates, locks, does I/O or panics inside a tick.

pub mod impedance;
pub mod scoop;
