//! The benchmarks' speed-against-accuracy plot (`examples/ladder.rs`, run
//! by `scripts/bench/radpict.sh`) as committed: a reader can take numbers
//! off it: axis titles with units, both renderers, the goal, both scenes.

#[test]
fn the_committed_ladder_plot_has_axes_units_and_legend() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/benchmarks/radpict-ladder.svg"
    );
    let svg = std::fs::read_to_string(path).unwrap();
    for want in [
        "CPU time (s)",
        "block RMS error (%)",
        "radpict",
        "rpict",
        "2 % goal",
        "sunroom",
        "testroom",
        "\n0.1\n</text>",
        "\n100\n</text>",
    ] {
        assert!(svg.contains(want), "'{want}' missing from {path}");
    }
}
