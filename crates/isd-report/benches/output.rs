//! The two commands that write many rows, into `io::sink()` (the file write
//! is measured end to end by the commands themselves): a 1000 × 1000 pitch ×
//! flywheel-mass sweep of the seed's ball-screw design on Smith & Wang's
//! road, and the frequency response of Smith & Wang's three designs at 10⁶
//! frequencies (six outputs each, phase continuous), both as CSV; and the
//! floor under `bode`'s CSV, per item: a shortest round-trip number, and
//! glibc's `log10` and `atan2` of a gain, which fix each digit written.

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

/// The parts of a bode row that no reorganisation removes, on the values a
/// bode CSV holds (magnitudes in dB, phases in degrees, frequencies), per
/// 10⁶ items: one number appended by [`isd_report::number::csv`], and one
/// gain's `10·log10|H|²` and phase (`BodePoint::from_gain`).
fn floor(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs/smith-wang-2004.json");
    let model = isd_spec::load(&path).unwrap();
    let (_, car) = model.quarter_cars().next().unwrap();
    let tf = car.tf(isd_tf::Output::BodyAcceleration);
    let gains: Vec<num_complex::Complex64> = (0..1_000_000)
        .map(|i| tf.eval_jw(std::f64::consts::TAU * 0.1 * 1000f64.powf(i as f64 / 1e6)))
        .collect();
    let values: Vec<f64> = gains
        .iter()
        .flat_map(|&h| {
            let p = isd_tf::BodePoint::from_gain(h);
            [p.magnitude_db, p.phase_deg]
        })
        .take(1_000_000)
        .collect();
    let mut group = c.benchmark_group("floor");
    group.sample_size(10);
    group.bench_function("1e6_numbers_shortest_round_trip", |b| {
        let mut s = String::with_capacity(1 << 16);
        b.iter(|| {
            let mut n = 0;
            for &v in &values {
                isd_report::number::csv(&mut s, Some(v));
                s.push(',');
                if s.len() > (1 << 16) - 32 {
                    n += s.len();
                    s.clear();
                }
            }
            n
        })
    });
    group.bench_function("1e6_gains_log10_and_atan2", |b| {
        b.iter(|| {
            gains
                .iter()
                .map(|&h| {
                    let p = isd_tf::BodePoint::from_gain(std::hint::black_box(h));
                    p.magnitude_db + p.phase_deg
                })
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, sweep, bode, floor);
criterion_main!(benches);
