//! The two commands that write many rows, into `io::sink()` (the file write
//! is measured end to end by the commands themselves): a 1000 × 1000 pitch ×
//! flywheel-mass sweep of the seed's ball-screw design on Smith & Wang's
//! road, and the frequency response of Smith & Wang's three designs at 10⁶
//! frequencies (six outputs each, phase continuous), both as CSV.

use criterion::{Criterion, criterion_group, criterion_main};
use isd_opt::{Range, Sweep};
use isd_report::stream::Streamed;
use isd_report::{Bode, FrequencyGrid, SweepFormat};
use isd_tf::{FlywheelShape, Measure, ParallelIsd, Road, Vehicle};
use std::io::Write;

/// Counts what is written, so that nothing is optimised away.
struct Count(usize);

impl Write for Count {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0 += b.len();
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn sweep(c: &mut Criterion) {
    let vehicle = Vehicle {
        sprung_mass: 118.0,
        unsprung_mass: 30.0,
        tyre_stiffness: 2e5,
        tyre_damping: 0.0,
    };
    let design = ParallelIsd {
        spring: 1e5,
        damper: 1e3,
        inertance: 0.0,
    };
    let range = |min, max| Range {
        min,
        max,
        points: 1000,
    };
    let s = Sweep::new(
        &vehicle,
        &design.network(),
        ParallelIsd::INERTER,
        (0.059, FlywheelShape::Disc),
        &Road::SMITH_WANG,
        (range(0.005, 0.04), range(0.1, 3.0)),
        &Measure::EVERY,
    )
    .unwrap();
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("1000x1000_csv_in_memory", |b| {
        b.iter(|| {
            let mut out = Count(0);
            SweepFormat::Csv.write(&s, &mut out, |_| Ok(())).unwrap();
            out.0
        })
    });
    group.finish();
}

fn bode(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs/smith-wang-2004.json");
    let model = isd_spec::load(&path).unwrap();
    let grid = FrequencyGrid::Log {
        fmin: 0.1,
        fmax: 100.0,
        points: 1_000_000,
    };
    let bode = Bode::new(&model, grid, Default::default());
    let mut group = c.benchmark_group("bode");
    group.sample_size(10);
    group.bench_function("1e6_points_3_designs_6_outputs_csv_in_memory", |b| {
        b.iter(|| {
            let mut out = Count(0);
            bode.write_csv(&mut out).unwrap();
            out.0
        })
    });
    group.finish();
}

criterion_group!(benches, sweep, bode);
criterion_main!(benches);
