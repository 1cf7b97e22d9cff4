//! Where the spin and the gaiting phase machines are.

/// The learned spin ("Nonprehensile Manipulation for Rapid Object Spinning via
/// Multisensory Learning from Demonstration", Fig. 5 and section 5.2): the profile's grasp,
/// wind-up, spin and release, then free rotation and the vision-timed catch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SpinPhase {
    /// The fingers move onto the disk (profile time before `t_contact`).
    Grasp,
    /// The slow counter-clockwise wind-up by rolling fingertips.
    WindUp,
    /// The impulsive clockwise fling (eq. 9 with the learned force feedforward).
    Spin,
    /// The fingers leave the disk (the profile's tail).
    Release,
    /// The fingers wait where the profile left them while the disk turns; the camera
    /// times the catch (eq. 10).
    FreeRotation,
    /// The fingers close on the disk.
    Catch,
    /// The closing time has passed: the fingers squeeze the disk.
    Hold,
    /// A measurement was unusable: the fingers hold their last reference.
    Fault,
}

impl SpinPhase {
    pub const ALL: [SpinPhase; 8] = [
        SpinPhase::Grasp,
        SpinPhase::WindUp,
        SpinPhase::Spin,
        SpinPhase::Release,
        SpinPhase::FreeRotation,
        SpinPhase::Catch,
        SpinPhase::Hold,
        SpinPhase::Fault,
    ];

    /// The snake-case name used in recordings and by the binding.
    pub fn name(self) -> &'static str {
        match self {
            SpinPhase::Grasp => "grasp",
            SpinPhase::WindUp => "wind_up",
            SpinPhase::Spin => "spin",
            SpinPhase::Release => "release",
            SpinPhase::FreeRotation => "free_rotation",
            SpinPhase::Catch => "catch",
            SpinPhase::Hold => "hold",
            SpinPhase::Fault => "fault",
        }
    }
}

/// Finger gaiting, the paper's baseline (Table 3): repeated force-closure turns of at
/// most the step limit, with regrasps between them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GaitingPhase {
    /// At rest (open at the start, then closed on the disk after each turn): the camera
    /// measures the disk's angle.
    Measure,
    /// Open fingers move to where the next turn starts.
    Reposition,
    /// The fingers close on the disk.
    Close,
    /// Both tips roll the disk clockwise along an arc.
    Turn,
    /// The fingers open off the disk.
    Open,
    /// The target is reached: the fingers close and hold the disk.
    Hold,
    /// A measurement was unusable.
    Fault,
}

impl GaitingPhase {
    pub const ALL: [GaitingPhase; 7] = [
        GaitingPhase::Measure,
        GaitingPhase::Reposition,
        GaitingPhase::Close,
        GaitingPhase::Turn,
        GaitingPhase::Open,
        GaitingPhase::Hold,
        GaitingPhase::Fault,
    ];

    pub fn name(self) -> &'static str {
        match self {
            GaitingPhase::Measure => "measure",
            GaitingPhase::Reposition => "reposition",
            GaitingPhase::Close => "close",
            GaitingPhase::Turn => "turn",
            GaitingPhase::Open => "open",
            GaitingPhase::Hold => "hold",
            GaitingPhase::Fault => "fault",
        }
    }
}
