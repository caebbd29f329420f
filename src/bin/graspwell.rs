//! The `graspwell` command; everything lives in [`graspwell::cli`].

fn main() {
    std::process::exit(graspwell::cli::main());
}
