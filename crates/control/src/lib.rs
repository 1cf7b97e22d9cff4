//! Control laws, rigid-body dynamics, trajectories and the strategy phase machines of
//! `regrasp`.
//!
//! Controllers follow one interface, after ros2_control and robosuite: construct from a
//! validated config, `reset`, then `update(t, measurements) -> command` each tick.
//! Nothing here allocates, locks, does I/O or panics inside a tick.
//!
//! * [`dynamics`]: RNEA, CRBA mass matrix, bias forces, joint losses and the
//!   inertial-parameter regressor of a serial chain.
//! * [`computed_torque`]: the computed-torque law of seed 001 (eq. 2) with torque limits.

pub mod computed_torque;
pub mod dynamics;
