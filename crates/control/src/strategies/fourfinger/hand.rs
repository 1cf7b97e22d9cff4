//! The 13-joint hand as four serial chains: the thumb (4 joints) and three fingers (3
//! each), each from the world to its fingertip's sensor frame (at the hemisphere's
//! centre), with the links' inertial parameters for gravity compensation.

use nalgebra::{Matrix3, Vector3};
use regrasp_kinematics::serial_chain::{ChainPass, Jacobian, JointVector, LinkTransforms, SerialChain};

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

/// One finger's state at a tick: its joints and their pass (tip position and orientation
/// in the world, Jacobian, the links' transforms for the dynamics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerState {
    pub q: JointVector,
    pub pass: ChainPass,
}

impl FingerState {
    /// Before any pass: zero joints, [`ChainPass::IDLE`].
    pub const IDLE: Self =
        Self { q: JointVector::from_array_storage(nalgebra::ArrayStorage([[0.0; 8]])), pass: ChainPass::IDLE };

    /// The tip's centre (m, world).
    #[inline]
    pub fn tip(&self) -> &Vector3<f64> {
        &self.pass.tip
    }
    /// The tip's orientation (world).
    #[inline]
    pub fn rotation(&self) -> &Matrix3<f64> {
        &self.pass.tip_rotation
    }
    /// The tip's Jacobian (world, rows linear then angular).
    #[inline]
    pub fn jacobian(&self) -> &Jacobian {
        &self.pass.jacobian
    }
    /// The links' transforms at `q`.
    #[inline]
    pub fn transforms(&self) -> &LinkTransforms {
        &self.pass.transforms
    }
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

    /// Kinematics of finger `finger` at the hand's joints `q` (with the finger's link
    /// transforms, for its dynamics), from one pass over its joints.
    pub fn finger_state(&self, finger: usize, q: &[f64; JOINTS]) -> crate::error::Result<FingerState> {
        let mut state = FingerState::IDLE;
        self.finger_state_into(finger, q, &mut state)?;
        Ok(state)
    }

    /// [`finger_state`](Self::finger_state) written into `state` (a tick's kinematics stay
    /// in the controller instead of moving by value). `state` must hold
    /// [`FingerState::IDLE`] or an earlier state of the same finger (its entries past the
    /// finger's dof are kept).
    pub fn finger_state_into(
        &self,
        finger: usize,
        q: &[f64; JOINTS],
        state: &mut FingerState,
    ) -> crate::error::Result<()> {
        state.q = Self::finger_joints(finger, q);
        self.chains[finger].one_pass_into(&state.q, &mut state.pass)?;
        Ok(())
    }
}
