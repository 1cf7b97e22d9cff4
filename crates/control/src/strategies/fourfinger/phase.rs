//! Where a four-finger run is.

/// The grasp in force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum FourFingerPhase {
    /// The initial three fingers hold the object.
    Initial = 0,
    /// Both grasps act (the smooth shift).
    Shifting = 1,
    /// The final three fingers hold the object.
    Final = 2,
}

impl FourFingerPhase {
    pub const ALL: [Self; 3] = [Self::Initial, Self::Shifting, Self::Final];

    pub fn name(self) -> &'static str {
        match self {
            Self::Initial => "initial",
            Self::Shifting => "shifting",
            Self::Final => "final",
        }
    }
}
