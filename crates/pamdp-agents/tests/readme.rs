//! The README's Rust example is `examples/quickstart.rs` word for word, so the example `cargo
//! test` compiles (and CI runs) is the one a reader copies.

#[test]
fn the_readme_rust_example_is_the_quickstart_example() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md");
    let readme = std::fs::read_to_string(path).expect("the workspace README");
    let blocks: Vec<&str> =
        readme.split("```rust\n").skip(1).map(|rest| rest.split("```").next().unwrap_or_default()).collect();
    assert_eq!(blocks.len(), 1, "the README has one Rust example");
    assert_eq!(blocks[0], include_str!("../examples/quickstart.rs"));
}
