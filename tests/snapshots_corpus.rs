//! Every example network, through the public snapshot function: the compiled form of each
//! file in `networks/` is pinned, which is also how users snapshot their own networks.

#[test]
fn networks_compile_to_their_snapshots() {
    insta::glob!("../networks", "*.snn", |path| {
        insta::assert_snapshot!(spinal::snapshot(path));
    });
}
