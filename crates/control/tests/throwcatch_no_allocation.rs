//! A whole throw through the controller (observing, planning inside the loop, throwing,
//! catching, holding) never touches the heap after construction: counted by a
//! per-thread global allocator wrapper.

use regrasp_rtloop::alloc_counter::{CountingAllocator, allocations_on_this_thread};

#[path = "common/throw.rs"]
mod common;

use common::*;
use regrasp_control::Controller;
use regrasp_control::strategies::throwcatch::*;
use regrasp_kinematics::serial_chain::JointVector;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn a_whole_throw_does_not_allocate() {
    let chain = arm();
    let q0 = start_joints(&chain);
    let mut controller = ThrowCatchController::new(chain, ThrowCatchConfig::default()).unwrap();
    let (p, r) = chain.forward_kinematics(&q0).unwrap();
    let object = iso(p, unit(&r)) * object_in_gripper();
    let (mut q, mut qd) = (q0, JointVector::zeros());
    let mut phases = 0u32;
    let before = allocations_on_this_thread();
    controller.reset(0, &at_rest(q0)).unwrap();
    for k in 0..900i64 {
        let t = k * 1_000_000;
        let exposed = t - t % 33_333_333;
        let camera = (t >= 50_000_000).then_some(PoseEstimate { t_ns: exposed, pose: object });
        let cmd = controller.update(t, TICK, &ThrowCatchMeasurements { q, qd, camera }).unwrap();
        phases |= 1 << (cmd.phase as u8);
        q = cmd.reference.q;
        qd = cmd.reference.qd;
    }
    let e = controller.throw_error();
    let after = allocations_on_this_thread();
    assert_eq!(phases, 0b11111, "every phase but fault ran");
    assert!(e.is_some());
    assert_eq!(after - before, 0, "{} allocations during the throw", after - before);
}
