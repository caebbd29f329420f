//! The counting global allocator of the no-allocation tests (tests/no_alloc.rs,
//! tests/fe_no_alloc.rs), and their check: the heap allocations of a path do not grow
//! with its number of steps. Each test binary includes this file and so installs the
//! allocator for itself only; each holds one test, since the count is global.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use graspwell::analysis::{
    Direction, Settings, Stepping, Workspace, alpha_max, integrate_to, preload,
};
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

    // alpha_max with loose and tight step and bracket tolerances: more evaluations, the
    // same count. The steps grow only as tol^(-1/5) (fifth-order integrator) and most
    // paths reach their crossing in a step or two, so the tolerances span the whole
    // allowed range, on the direction (the scenario's, the axes' forces and moments of
    // 0.02 N m) whose path takes the most evaluations at the tight ones.
    let tight = Settings {
        step_tolerance: 1e-10,
        alpha_tolerance: 1e-10,
        ..sc.settings
    };
    let mut candidates: Vec<Direction> = sc.directions.iter().map(|d| d.direction).collect();
    for k in 0..6 {
        let mut w = [0.0; 6];
        for sign in [1.0, -1.0] {
            w[k] = sign * if k < 3 { 1.0 } else { 0.02 };
            candidates.push(Direction::wrench(w));
        }
    }
    let dir = candidates
        .into_iter()
        .filter_map(|d| Some((d, alpha_max(&grasp, &pre, &d, &tight, &mut ws).ok()?)))
        .filter(|(_, r)| r.alpha_max > 0.0)
        .max_by_key(|(_, r)| r.evaluations)
        .unwrap()
        .0;
    let mut steps = Vec::new();
    let mut counts = Vec::new();
    for (tol, bracket) in [(1e-2, 1e-2), (1e-10, 1e-10)] {
        let s = Settings {
            step_tolerance: tol,
            alpha_tolerance: bracket,
            ..sc.settings
        };
        let mut n = 0;
        counts.push(allocations_during(|| {
            n = alpha_max(&grasp, &pre, &dir, &s, &mut ws)
                .unwrap()
                .evaluations;
        }));
        steps.push(n);
    }
    assert!(
        steps[1] > steps[0] + 10,
        "the tight tolerances should take more evaluations: {steps:?}"
    );
    assert_eq!(
        counts[0], counts[1],
        "allocations of alpha_max at {steps:?} evaluations: {counts:?}"
    );
}
