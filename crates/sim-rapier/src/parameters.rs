//! The figures of the in-hand scene, mirrored from the MuJoCo plant
//! (`python/regrasp/plants/two_finger_hand.py`), and rapier's contact settings chosen to
//! stand for MuJoCo's.

use crate::error::{Result, SimError, non_negative, positive};

/// The hand and its drive: the geometry of "Dynamic In-Hand Regrasping Using a High-Speed
/// Robot Hand and High-Speed Vision" (section 4.1), masses and limits as in the MuJoCo plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandParameters {
    /// Link 1 length (m): 0.0635.
    pub l1: f64,
    /// Link 2 length to the tip centre (m): 0.0365.
    pub l2: f64,
    /// Hemispherical tip radius (m): 0.0085.
    pub tip_radius: f64,
    /// |y| of each finger base (m): 0.045.
    pub base_offset: f64,
    /// Capsule radius of the links (m): 0.005.
    pub link_radius: f64,
    /// Link 1 capsule mass (kg): 0.040.
    pub link1_mass: f64,
    /// Link 2 mass (kg): 0.025, 60 % in its capsule and 40 % in the tip sphere (as MuJoCo's).
    pub link2_mass: f64,
    /// Reflected rotor inertia per joint (kg m^2): 2e-4, rapier's multibody armature
    /// (added to the joint-space mass matrix's diagonal, as MuJoCo's `armature`).
    pub armature: f64,
    /// Viscous joint damping (N m s/rad): 0.002, rapier's multibody per-DoF damping.
    pub damping: f64,
    /// Torque saturation of each motor (N m): 2.0 (MuJoCo's `ctrlrange`).
    pub torque_limit: f64,
    /// Height of the fingers' plane above the table (m): 0.025.
    pub finger_height: f64,
}

impl Default for HandParameters {
    fn default() -> Self {
        Self {
            l1: 0.0635,
            l2: 0.0365,
            tip_radius: 0.0085,
            base_offset: 0.045,
            link_radius: 0.005,
            link1_mass: 0.040,
            link2_mass: 0.025,
            armature: 2e-4,
            damping: 0.002,
            torque_limit: 2.0,
            finger_height: 0.025,
        }
    }
}

impl HandParameters {
    /// The parameters if all are in range, else an error naming the first bad one.
    pub fn validated(self) -> Result<Self> {
        positive("hand.l1", self.l1)?;
        positive("hand.l2", self.l2)?;
        positive("hand.tip_radius", self.tip_radius)?;
        non_negative("hand.base_offset", self.base_offset)?;
        positive("hand.link_radius", self.link_radius)?;
        positive("hand.link1_mass", self.link1_mass)?;
        positive("hand.link2_mass", self.link2_mass)?;
        non_negative("hand.armature", self.armature)?;
        non_negative("hand.damping", self.damping)?;
        positive("hand.torque_limit", self.torque_limit)?;
        positive("hand.finger_height", self.finger_height)?;
        Ok(self)
    }
}

/// Rapier's contact and solver settings of the scene, and the MuJoCo settings each
/// stands for.
///
/// MuJoCo's contacts are soft (solref/solimp) and its elliptic cone with `impratio = 10`
/// makes friction nearly hard. Rapier's velocity constraints are hard (no compliance);
/// its softness is that of the position correction: a spring of `natural_frequency` and
/// `damping_ratio` per contact. So MuJoCo's time constants map onto rapier's correction
/// springs (frequency 1 / (2 pi tau), critically damped), and the rubber tips' extra
/// compliance has no counterpart: their impacts are as hard as any other contact's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParameters {
    /// Physics substep (ns): 100 000 (MuJoCo's 0.1 ms timestep).
    pub substep_ns: i64,
    /// Tip friction: 1.0 (rubber). Frictions combine by their maximum, as MuJoCo's do,
    /// so tip-cube contacts get this value.
    pub tip_friction: f64,
    /// Table and cube friction: 0.07 (a PTFE sheet), so cube-table contacts get it.
    pub table_friction: f64,
    /// Restitution of every collider: 0 (MuJoCo's contacts are critically damped,
    /// `solref` damping ratio 1: no bounce).
    pub restitution: f64,
    /// Correction spring of contacts between moving bodies (the tips on the cube): 26.5 Hz,
    /// from MuJoCo's mean tip-cube time constant (0.002 + 0.01) / 2 = 0.006 s.
    pub tip_contact_hz: f64,
    /// Correction spring of contacts with the fixed table: 79.6 Hz, from MuJoCo's 0.002 s.
    pub table_contact_hz: f64,
    /// Damping ratio of both springs: 1 (MuJoCo's `solref` damping ratio).
    pub damping_ratio: f64,
    /// Solver iterations per substep: 4 (rapier's default).
    pub solver_iterations: usize,
    /// Rapier's length unit (m): 0.01. Its tolerances scale with it: allowed penetration
    /// 0.05 mm, predictive contacts from 0.2 mm, correction speed at most 3 cm/s (MuJoCo's
    /// `solimp` keeps penetration to a fraction of a mm).
    pub length_unit: f64,
}

impl Default for ContactParameters {
    fn default() -> Self {
        let hz = |tau: f64| 1.0 / (2.0 * core::f64::consts::PI * tau);
        Self {
            substep_ns: 100_000,
            tip_friction: 1.0,
            table_friction: 0.07,
            restitution: 0.0,
            tip_contact_hz: hz(0.006),
            table_contact_hz: hz(0.002),
            damping_ratio: 1.0,
            solver_iterations: 4,
            length_unit: 0.01,
        }
    }
}

impl ContactParameters {
    /// The parameters if all are in range, else an error naming the first bad one.
    pub fn validated(self) -> Result<Self> {
        if self.substep_ns <= 0 || self.substep_ns > 10_000_000 {
            return Err(SimError::InvalidParameter {
                name: "contact.substep_ns",
                value: self.substep_ns as f64,
                requirement: "within [1, 10 000 000] ns",
            });
        }
        non_negative("contact.tip_friction", self.tip_friction)?;
        non_negative("contact.table_friction", self.table_friction)?;
        if !(0.0..=1.0).contains(&self.restitution) {
            return Err(SimError::InvalidParameter {
                name: "contact.restitution",
                value: self.restitution,
                requirement: "within [0, 1]",
            });
        }
        positive("contact.tip_contact_hz", self.tip_contact_hz)?;
        positive("contact.table_contact_hz", self.table_contact_hz)?;
        non_negative("contact.damping_ratio", self.damping_ratio)?;
        if self.solver_iterations == 0 || self.solver_iterations > 64 {
            return Err(SimError::InvalidParameter {
                name: "contact.solver_iterations",
                value: self.solver_iterations as f64,
                requirement: "within [1, 64]",
            });
        }
        positive("contact.length_unit", self.length_unit)?;
        Ok(self)
    }
}

/// The cube: side length (m) and mass (kg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cube {
    pub size: f64,
    pub mass: f64,
}

impl Cube {
    /// The cube if its size and mass are finite and positive.
    pub fn validated(self) -> Result<Self> {
        positive("cube.size", self.size)?;
        positive("cube.mass", self.mass)?;
        Ok(self)
    }
}
