//! The design-review report of the seed paper, in memory (the file writes
//! are measured end to end by `isd report`).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn report(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs/paper-2022.json");
    let model = isd_spec::load(&path).unwrap();
    let mut group = c.benchmark_group("report");
    group.sample_size(10);
    group.bench_function("paper_2022_in_memory", |b| {
        b.iter(|| black_box(isd_report::report(&model)))
    });
}

criterion_group!(benches, report);
criterion_main!(benches);
