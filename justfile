# Shortcuts; every recipe is one plain cargo command (see README.md).

# The main job: the design review of the seed paper
run:
    cargo run --release -- report specs/paper-2022.json --out reports/paper-2022

# Every test (unit, property, doc and end-to-end), as CI runs them
test:
    cargo test --release --workspace --locked

# criterion benchmarks of the hot paths
bench:
    cargo bench -p isd-tf --bench core
    cargo bench -p isd-report --bench output
    cargo bench -p isd-opt --bench optimise
    cargo bench -p isd-opt --bench limit
    cargo bench -p isd-report --bench report

# The certified optimum of the Smith & Wang parallel layout (damper and inertance)
optimise:
    cargo run --release -- optimise specs/smith-wang-2004.json --design passive --damper 500:5000 --inertance 0:250

# JSON Schema of spec files
schema:
    cargo run --release -- schema

fmt:
    cargo fmt --all

# isd against python-control and scipy on the same designs; writes BENCHMARKS.md
compare:
    cargo build --release -p isd-compare
    python3 -m venv bench/compare/.venv
    bench/compare/.venv/bin/pip install -q -r bench/compare/requirements.txt
    bench/compare/.venv/bin/python bench/compare/compare.py
