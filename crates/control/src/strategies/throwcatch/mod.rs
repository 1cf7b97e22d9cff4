//! Dynamic regrasping by throwing the object straight up and catching it at the apex,
//! with asynchronous vision feedback ("Dynamic Regrasping with Asynchronous Vision Feedback using a
//! Minimalist Robotic System").
//!
//! * [`ThrowCatchTrajectory`]: `ee_traj` of Algorithm 1, the object's planned trajectory (throw,
//!   free flight [`BallisticFlight`]) and the end effector's for the throw and the catch with
//!   the desired grasp change ([`GraspChange`]), from quintic segments ([`Quintic`]).
//! * [`Planner`]: Algorithm 1, IK per step, `q̇_d = J† v`, `q̈_d = J† (a - J̇ q̇_d)`, checked
//!   for reach, singularity, joint rates and torques, written incrementally into
//!   preallocated storage.
//! * [`ThrowResidual`]: `e_throw` of section III-C and the iterative residual update of the
//!   throw in x and z translation and rotation about y ([`ThrowFrame`]: the throw frame).
//! * [`ThrowCatchController`]: the phase machine (observe, plan, throw, catch, hold) over the
//!   computed-torque law, fed by encoders and camera estimates ([`ThrowCatchMeasurements`]).

mod ballistic;
mod config;
mod controller;
mod error;
mod frame;
mod grasp;
mod joint_plan;
mod measurements;
mod phase;
mod planner;
mod pose_average;
mod quintic;
mod refinement;
mod trajectory;

pub use ballistic::{BallisticFlight, BodyState};
pub use config::ThrowCatchConfig;
pub use controller::{ThrowCatchController, ThrowCatchDiagnostics};
pub use error::{ThrowCatchError, ThrowCatchResult};
pub use frame::ThrowFrame;
pub use grasp::GraspChange;
pub use joint_plan::{JointPlan, PlanSample, PlanStats, samples_needed};
pub use measurements::{PoseEstimate, ThrowCatchCommand, ThrowCatchMeasurements, pose_from_parts};
pub use phase::Phase;
pub use planner::{PlanOptions, Planner, plan_all};
pub use pose_average::PoseAverage;
pub use quintic::{Kinematic, Quintic};
pub use refinement::{RefinementOptions, ThrowError, ThrowResidual};
pub use trajectory::{ThrowCatchTrajectory, TrajectoryInput, TrajectorySample};
