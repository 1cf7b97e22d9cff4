//! Phases of the in-hand regrasp of "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and
//! High-Speed Vision" (Fig. 1).

use crate::phase_enum::phase_enum;

phase_enum! {
    /// Where the regrasp is. Transitions only move forward, except into `Fault`.
    pub enum Phase {
        /// Pressing the grasped cube by the preload, before rotating starts.
        Grasping => "grasping",
        /// Rolling the cube about its CoG with eq. 13, joint velocity control (section 3.1).
        Rotating => "rotating",
        /// Both fingers leave the cube for their release targets, position control (3.2).
        Releasing => "releasing",
        /// Fingertips go to the catch coordinates from vision, position control (3.3).
        Catching => "catching",
        /// The references reached the catch targets; holding them.
        Holding => "holding",
        /// A measurement was invalid: the references are frozen (safe stop).
        Fault => "fault",
    }
}
