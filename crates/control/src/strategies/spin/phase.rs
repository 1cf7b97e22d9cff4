//! Where the spin and the gaiting phase machines are.

use crate::phase_enum::phase_enum;

phase_enum! {
    /// The learned spin ("Nonprehensile Manipulation for Rapid Object Spinning via
    /// Multisensory Learning from Demonstration", Fig. 5 and section 5.2): the profile's grasp,
    /// wind-up, spin and release, then free rotation and the vision-timed catch.
    pub enum SpinPhase {
        /// The fingers move onto the disk (profile time before `t_contact`).
        Grasp => "grasp",
        /// The slow counter-clockwise wind-up by rolling fingertips.
        WindUp => "wind_up",
        /// The impulsive clockwise fling (eq. 9 with the learned force feedforward).
        Spin => "spin",
        /// The fingers leave the disk (the profile's tail).
        Release => "release",
        /// The fingers wait where the profile left them while the disk turns; the camera
        /// times the catch (eq. 10).
        FreeRotation => "free_rotation",
        /// The fingers close on the disk.
        Catch => "catch",
        /// The closing time has passed: the fingers squeeze the disk.
        Hold => "hold",
        /// A measurement was unusable: the fingers hold their last reference.
        Fault => "fault",
    }
}

phase_enum! {
    /// Finger gaiting, the paper's baseline (Table 3): repeated force-closure turns of at
    /// most the step limit, with regrasps between them.
    pub enum GaitingPhase {
        /// At rest (open at the start, then closed on the disk after each turn): the camera
        /// measures the disk's angle.
        Measure => "measure",
        /// Open fingers move to where the next turn starts.
        Reposition => "reposition",
        /// The fingers close on the disk.
        Close => "close",
        /// Both tips roll the disk clockwise along an arc.
        Turn => "turn",
        /// The fingers open off the disk.
        Open => "open",
        /// The target is reached: the fingers close and hold the disk.
        Hold => "hold",
        /// A measurement was unusable.
        Fault => "fault",
    }
}
