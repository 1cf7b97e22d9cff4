//! The 13-joint hand as four serial chains: the thumb (4 joints) and three fingers (3
//! each), each from the world to its fingertip's sensor frame (at the hemisphere's
//! centre), with the links' inertial parameters for gravity compensation.

use nalgebra::{Matrix3, Vector3};
use regrasp_kinematics::serial_chain::{Jacobian, JointVector, LinkTransforms, SerialChain};

use super::error::{FourFingerError, Result};

/// Joints of the hand.
pub const JOINTS: usize = 13;
/// Fingers of the hand: 0 thumb, 1 index, 2 middle, 3 ring (the paper's 1-4).
pub const FINGERS: usize = 4;
/// Joints of each finger, thumb first.
pub const FINGER_DOF: [usize; FINGERS] = [4, 3, 3, 3];
/// Index of each finger's first joint in the hand's joint vector.
pub const FIRST_JOINT: [usize; FINGERS] = [0, 4, 7, 10];
/// The thumb's redundant joint (its opposition), held by a joint servo: the other
/// three act as a 3-joint finger (`J_f` 3 x 3, eq. 8).
pub const THUMB_OPPOSITION_JOINT: usize = 0;

/// The four chains of the hand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourFingerHand {
    chains: [SerialChain; FINGERS],
}

/// One finger's state at a tick: its joints, tip position and orientation (world), Jacobian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerState {
    pub q: JointVector,
    pub tip: Vector3<f64>,
    pub rotation: Matrix3<f64>,
    pub jacobian: Jacobian,
}

impl FourFingerHand {
    /// The hand of `chains` (thumb, index, middle, ring), each with [`FINGER_DOF`] joints.
    pub fn new(chains: [SerialChain; FINGERS]) -> Result<Self> {
        for (i, c) in chains.iter().enumerate() {
            if c.dof() != FINGER_DOF[i] {
                return Err(FourFingerError::WrongChain { finger: i + 1, expected: FINGER_DOF[i], got: c.dof() });
            }
        }
        Ok(Self { chains })
    }

    #[inline]
    pub fn chain(&self, finger: usize) -> &SerialChain {
        &self.chains[finger]
    }

    /// Finger `finger`'s joints out of the hand's 13.
    #[inline]
    pub fn finger_joints(finger: usize, q: &[f64; JOINTS]) -> JointVector {
        let mut v = JointVector::zeros();
        for k in 0..FINGER_DOF[finger] {
            v[k] = q[FIRST_JOINT[finger] + k];
        }
        v
    }

    /// Kinematics of finger `finger` at the hand's joints `q`.
    pub fn finger_state(&self, finger: usize, q: &[f64; JOINTS]) -> crate::error::Result<FingerState> {
        Ok(self.finger_pass(finger, q)?.0)
    }

    /// [`finger_state`](Self::finger_state) and the finger's link transforms (for its
    /// dynamics), from one pass over its joints.
    pub fn finger_pass(&self, finger: usize, q: &[f64; JOINTS]) -> crate::error::Result<(FingerState, LinkTransforms)> {
        let qf = Self::finger_joints(finger, q);
        let pass = self.chains[finger].one_pass(&qf)?;
        Ok((
            FingerState { q: qf, tip: pass.tip, rotation: pass.tip_rotation, jacobian: pass.jacobian },
            pass.transforms,
        ))
    }
}
