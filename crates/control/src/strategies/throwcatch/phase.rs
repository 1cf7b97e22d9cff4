//! Phases of the throw-and-catch regrasp of "Dynamic Regrasping with Asynchronous Vision Feedback
//! using a Minimalist Robotic System" (Fig. 2).

use crate::phase_enum::phase_enum;

phase_enum! {
    /// Where the regrasp is. Transitions only move forward, except into `Fault`.
    pub enum Phase {
        /// Holding still with the object grasped while the camera measures its start pose.
        Observing => "observing",
        /// Algorithm 1 runs, a bounded number of samples per tick; the arm holds still.
        Planning => "planning",
        /// Computed-torque tracking of the throw; the jaws open at the planned release.
        Throwing => "throwing",
        /// After the release: the gripper moves to the catch pose and closes at the apex.
        Catching => "catching",
        /// After the apex: holding the catch pose with the jaws closed.
        Holding => "holding",
        /// Planning failed or a measurement was invalid: holding the last reference.
        Fault => "fault",
    }
}
