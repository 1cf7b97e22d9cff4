//! The kinematics calls a control tick makes never touch the heap: counted per thread by
//! the counting allocator of regrasp-rtloop.

use nalgebra::{Vector2, Vector3};
use regrasp_kinematics::{Elbow, PlanarFinger, Side};
use regrasp_rtloop::alloc_counter::{CountingAllocator, allocations_on_this_thread};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn rolling_ik_and_forward_kinematics_do_not_allocate() {
    let f = PlanarFinger::paper(Side::Right);
    let center = Vector2::new(0.1, 0.0);
    let before = allocations_on_this_thread();
    let mut sink = 0.0;
    for i in 0..1000 {
        let q = Vector2::new(0.2 + 1e-4 * i as f64, -1.0);
        let x = f.rolling_ik(&q, 0.1, &center, &Vector3::new(0.0, 0.0, 20.0)).unwrap();
        let y = f.rotate_in_place(&q, 0.1, &center, 20.0).unwrap();
        let err = f.rolling_ik(&Vector2::new(0.2, f64::NAN), 0.0, &center, &Vector3::zeros());
        let p = f.tip_center(&q) + f.contact_point(&q, 0.1);
        let ik = f.tip_center_ik(&f.tip_center(&q), Elbow::Negative).unwrap();
        sink += x[0] + y[1] + p[0] + ik[0] + f.rolling_det(&q, 0.1) + err.is_err() as u8 as f64;
    }
    let after = allocations_on_this_thread();
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "{} allocations in the hot path", after - before);
}
