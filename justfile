# Shortcuts; every recipe is one plain cargo command (see README.md).

# The main job: the seed paper's designs, r.m.s. measures and step peaks
run:
    cargo run --release -- norms specs/paper-2022.json
    cargo run --release -- step specs/paper-2022.json

# Every test (unit, property, doc and end-to-end), as CI runs them
test:
    cargo test --workspace --locked

# criterion benchmarks of the hot paths
bench:
    cargo bench -p isd-tf --bench core

# JSON Schema of spec files
schema:
    cargo run --release -- schema

fmt:
    cargo fmt --all
