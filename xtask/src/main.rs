//! `cargo xtask`: the users' entry point.
fn main() {}
