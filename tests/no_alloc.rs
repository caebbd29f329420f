//! The evaluator's inner loop allocates nothing: the number of heap allocations of a
//! path does not grow with its number of steps. A counting global allocator (this
//! test binary only) measures it; the test runs single-threaded on purpose. Point
//! contacts (the paper's beam) and soft-finger contacts (docs/model.md section 11.3:
//! the box of examples/box_plan.toml held by robots/four_finger.toml with every pad
//! soft) both.

use std::path::Path;

use graspwell::io::load_scenario;

#[path = "support/no_alloc.rs"]
mod no_alloc;

#[test]
fn paths_allocate_the_same_whatever_their_number_of_steps() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sc = load_scenario(&root.join("examples/paper_table1.toml")).unwrap();
    no_alloc::check_paths_do_not_allocate(&sc);

    // The same hand and box with soft pads, from scratch copies of the files.
    let dir = std::env::temp_dir().join(format!("graspwell_no_alloc_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let hand = std::fs::read_to_string(root.join("robots/four_finger.toml"))
        .unwrap()
        .replace(
            "\nmu = ",
            "\ncontact = \"soft\"\ntorsional_compliance = 0.5\nfriction_length = 0.004\nmu = ",
        )
        .replace("urdf = \"", &format!("urdf = \"{}/robots/", root.display()));
    std::fs::write(dir.join("four_finger.toml"), hand).unwrap();
    let scen = std::fs::read_to_string(root.join("examples/box_plan.toml"))
        .unwrap()
        .replace(
            "hand = \"../robots/four_finger.toml\"",
            "hand = \"four_finger.toml\"",
        );
    std::fs::write(dir.join("box.toml"), scen).unwrap();
    let sc = load_scenario(&dir.join("box.toml")).unwrap();
    assert!(sc.hand.model.fingers.iter().all(|f| f.contact.is_soft()));
    no_alloc::check_paths_do_not_allocate(&sc);
    let _ = std::fs::remove_dir_all(&dir);
}
