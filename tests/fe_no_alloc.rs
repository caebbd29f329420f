//! The FE rod in the evaluator's inner loop allocates nothing (its frames, point
//! derivatives and stress margins; docs/model.md section 11.2): the number of heap
//! allocations of a path does not grow with its number of steps. The same counting
//! global allocator as tests/no_alloc.rs (this test binary only), on the FE scenario
//! with a stress limit that does not bind before alpha = 10 N.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use graspwell::analysis::{Settings, Stepping, Workspace, alpha_max, integrate_to, preload};
use graspwell::io::parse_scenario;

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

#[test]
fn fe_rod_paths_allocate_the_same_whatever_their_number_of_steps() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("examples/paper_table1_fe.toml");
    let text = std::fs::read_to_string(&path).unwrap().replacen(
        "poisson_ratio = 0.3",
        "poisson_ratio = 0.3\nallowable_stress = 1e8",
        1,
    );
    let sc = parse_scenario(&text, &path).unwrap();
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
    let mut steps = Vec::new();
    let mut counts = Vec::new();
    for tol in [1e-4, 1e-8] {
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
