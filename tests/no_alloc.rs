//! The evaluator's inner loop allocates nothing: the number of heap allocations of a
//! path does not grow with its number of steps. A counting global allocator (this
//! test binary only) measures it; the test runs single-threaded on purpose.

use std::path::Path;

use graspwell::io::load_scenario;

#[path = "support/no_alloc.rs"]
mod no_alloc;

#[test]
fn paths_allocate_the_same_whatever_their_number_of_steps() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sc = load_scenario(&root.join("examples/paper_table1.toml")).unwrap();
    no_alloc::check_paths_do_not_allocate(&sc);
}
