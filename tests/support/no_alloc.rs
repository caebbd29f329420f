//! The counting global allocator of the no-allocation tests (tests/no_alloc.rs,
//! tests/fe_no_alloc.rs), and their check: the heap allocations of a path do not grow
//! with its number of steps. Each test binary includes this file and so installs the
//! allocator for itself only; each holds one test, since the count is global.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use graspwell::analysis::{Settings, Stepping, Workspace, alpha_max, integrate_to, preload};
use graspwell::io::Scenario;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made while `f` runs, the least of five runs: the count is global, and
/// the test harness's own thread may allocate meanwhile (only ever adding).
fn allocations_during(mut f: impl FnMut()) -> usize {
    (0..5)
        .map(|_| {
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            f();
            ALLOCATIONS.load(Ordering::Relaxed) - before
        })
        .min()
        .unwrap_or(0)
}

/// Paths on the scenario's grasp (its first direction, Young modulus 15 GPa) allocate
/// the same for 10 and 200 fixed steps to alpha = 10, and alpha_max the same at a loose
/// and a tight step tolerance (many more steps).
pub fn check_paths_do_not_allocate(sc: &Scenario) {
    let grasp = sc.grasp(Some(15.0e9)).unwrap();
    let pre = preload(&grasp, &sc.squeeze, &sc.q_start, &sc.settings).unwrap();
    let mut ws = Workspace::new(&grasp);
    let dir = sc.directions[0].direction;

    // Fixed steps: 10 against 200 steps to the same load.
    let mut counts = Vec::new();
    for n in [10usize, 200] {
        counts.push(allocations_during(|| {
            integrate_to(
                &grasp,
                &pre,
                &dir,
                10.0,
                &sc.settings,
                Stepping::Fixed(n),
                &mut ws,
            )
            .unwrap();
        }));
    }
    assert_eq!(
        counts[0], counts[1],
        "allocations for 10 and 200 steps: {counts:?}"
    );

    // alpha_max with a loose and a tight step tolerance: many more steps, same count.
    // The steps grow as tol^(-1/3) (third-order integrator), so the tolerances lie five
    // decades apart for a tenfold count.
    let mut steps = Vec::new();
    let mut counts = Vec::new();
    for tol in [1e-4, 1e-9] {
        let s = Settings {
            step_tolerance: tol,
            ..sc.settings
        };
        let mut n = 0;
        counts.push(allocations_during(|| {
            n = alpha_max(&grasp, &pre, &dir, &s, &mut ws).unwrap().steps;
        }));
        steps.push(n);
    }
    assert!(
        steps[1] > 10 * steps[0],
        "the tight tolerance should take many more steps: {steps:?}"
    );
    assert_eq!(
        counts[0], counts[1],
        "allocations of alpha_max at {steps:?} steps: {counts:?}"
    );
}
