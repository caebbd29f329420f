//! The FE rod in the evaluator's inner loop allocates nothing (its frames, point
//! derivatives and stress margins; docs/model.md section 11.2): the number of heap
//! allocations of a path does not grow with its number of steps. The same counting
//! global allocator and check as tests/no_alloc.rs (tests/support/no_alloc.rs), on the
//! FE scenario with a stress limit that does not bind before alpha = 10 N, with the
//! contacts at material points and with the pads rolling.

use std::path::Path;

use graspwell::io::parse_scenario;

#[path = "support/no_alloc.rs"]
mod no_alloc;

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
    no_alloc::check_paths_do_not_allocate(&sc);
    // With the pads rolling on the rod (docs/model.md 11.4): its per-contact buffers are
    // the workspace's.
    let rolling = text.replacen("[analysis]", "[analysis]\nrolling = true", 1);
    let sc = parse_scenario(&rolling, &path).unwrap();
    assert!(sc.rolling);
    no_alloc::check_paths_do_not_allocate(&sc);
}
