//! Phases of the throw-and-catch regrasp of "Dynamic Regrasping with Asynchronous Vision Feedback
//! using a Minimalist Robotic System" (Fig. 2).

/// Where the regrasp is. Transitions only move forward, except into `Fault`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Phase {
    /// Holding still with the object grasped while the camera measures its start pose.
    Observing = 0,
    /// Algorithm 1 runs, a bounded number of samples per tick; the arm holds still.
    Planning = 1,
    /// Computed-torque tracking of the throw; the jaws open at the planned release.
    Throwing = 2,
    /// After the release: the gripper moves to the catch pose and closes at the apex.
    Catching = 3,
    /// After the apex: holding the catch pose with the jaws closed.
    Holding = 4,
    /// Planning failed or a measurement was invalid: holding the last reference.
    Fault = 5,
}

impl Phase {
    pub const ALL: [Phase; 6] =
        [Phase::Observing, Phase::Planning, Phase::Throwing, Phase::Catching, Phase::Holding, Phase::Fault];

    pub fn name(self) -> &'static str {
        match self {
            Phase::Observing => "observing",
            Phase::Planning => "planning",
            Phase::Throwing => "throwing",
            Phase::Catching => "catching",
            Phase::Holding => "holding",
            Phase::Fault => "fault",
        }
    }
}

/// Phase start times (ns) indexed by `Phase as usize`, serialized as a map from each
/// phase's name.
#[cfg(feature = "serde")]
pub(crate) fn serialize_starts<S: serde::Serializer>(starts: &[i64; 6], s: S) -> Result<S::Ok, S::Error> {
    s.collect_map(Phase::ALL.iter().map(|p| (p.name(), starts[*p as usize])))
}
