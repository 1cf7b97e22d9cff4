//! The kinematics calls a control tick makes never touch the heap: counted by a global
//! allocator wrapper around the system allocator, per thread (the test harness's own
//! threads allocate meanwhile).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::{Vector2, Vector3};
use regrasp_kinematics::{Elbow, PlanarFinger, Side};

struct Counting;
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn rolling_ik_and_forward_kinematics_do_not_allocate() {
    let f = PlanarFinger::paper(Side::Right);
    let center = Vector2::new(0.1, 0.0);
    let before = allocations();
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
    let after = allocations();
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "{} allocations in the hot path", after - before);
}
