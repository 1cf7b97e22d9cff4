//! Phases of the in-hand regrasp of "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and
//! High-Speed Vision" (Fig. 1).

/// Where the regrasp is. Transitions only move forward, except into `Fault`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Phase {
    /// Pressing the grasped cube by the preload, before rotating starts.
    Grasping = 0,
    /// Rolling the cube about its CoG with eq. 13, joint velocity control (section 3.1).
    Rotating = 1,
    /// Both fingers leave the cube for their release targets, position control (3.2).
    Releasing = 2,
    /// Fingertips go to the catch coordinates from vision, position control (3.3).
    Catching = 3,
    /// The references reached the catch targets; holding them.
    Holding = 4,
    /// A measurement was invalid: the references are frozen (safe stop).
    Fault = 5,
}

impl Phase {
    pub const ALL: [Phase; 6] =
        [Phase::Grasping, Phase::Rotating, Phase::Releasing, Phase::Catching, Phase::Holding, Phase::Fault];

    pub fn name(self) -> &'static str {
        match self {
            Phase::Grasping => "grasping",
            Phase::Rotating => "rotating",
            Phase::Releasing => "releasing",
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
