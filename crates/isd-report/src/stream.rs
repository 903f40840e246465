//! Many rows, written as they are computed: formatted in parallel a block at
//! a time and handed on in order, so memory is one block whatever the number
//! of rows, and both cores format while the output is written.

use rayon::prelude::*;

/// Rows formatted before they are handed on.
const BLOCK_ROWS: usize = 1 << 15;
/// Rows per parallel task (each formats into its own buffer).
const TASK_ROWS: usize = 1 << 10;
/// Bytes reserved per row: more than a bode or sweep row takes, so that a
/// task's buffer is never moved while it grows.
const ROW_BYTES: usize = 192;

/// What formatting rows found besides their text (null values, unbounded
/// measures), merged in row order.
pub trait Findings: Default + Send {
    /// Adds what later rows found.
    fn merge(&mut self, later: Self);
}

impl Findings for () {
    fn merge(&mut self, _: ()) {}
}

/// Most columns [`Gaps`] keeps apart.
pub const GAP_COLUMNS: usize = 8;

/// Per column, the grid frequencies where a value is missing: how many and
/// the first, so that one warning per column says where, whatever the grid.
#[derive(Clone, Copy, Default)]
pub struct Gaps {
    count: [usize; GAP_COLUMNS],
    first: [Option<f64>; GAP_COLUMNS],
}

impl Gaps {
    /// Column `k` has no value at `f` Hz.
    pub fn add(&mut self, k: usize, f: f64) {
        self.count[k] += 1;
        self.first[k].get_or_insert(f);
    }

    /// One warning per column with gaps, `what` saying what happened there
    /// (`"has |H| = 0"`): "`name` what at f Hz" or "at n grid frequencies,
    /// the first at f Hz", and `then`.
    pub fn warnings(
        &self,
        design: &str,
        names: &[&str],
        what: &str,
        then: &str,
        out: &mut Vec<crate::Warning>,
    ) {
        for (k, name) in names.iter().enumerate() {
            let (n, Some(f)) = (self.count[k], self.first[k]) else {
                continue;
            };
            let f = crate::number::shortest(f);
            let at = match n {
                1 => format!("at {f} Hz"),
                n => format!("at {n} grid frequencies, the first at {f} Hz"),
            };
            out.push(crate::Warning::about(
                design,
                format!("{name} {what} {at}: {then}"),
            ));
        }
    }
}

impl Findings for Gaps {
    fn merge(&mut self, later: Self) {
        for k in 0..self.count.len() {
            self.count[k] += later.count[k];
            self.first[k] = self.first[k].or(later.first[k]);
        }
    }
}

/// A sink for [`rows`] that writes each block's text to `w`.
pub fn to(w: &mut dyn std::io::Write) -> impl FnMut(&[String], usize) -> std::io::Result<()> + '_ {
    |text, _| text.iter().try_for_each(|t| w.write_all(t.as_bytes()))
}

/// Writes `n` JSON numbers separated by `, ` (the inside of an array), the
/// `i`-th `value(i, found)` (`None`: `null`), computed and formatted a
/// block at a time; returns what `value` found.
pub fn json_numbers<F: Findings>(
    w: &mut dyn std::io::Write,
    n: usize,
    value: impl Fn(usize, &mut F) -> Option<f64> + Sync,
) -> std::io::Result<F> {
    rows(
        n,
        |i, s, f| {
            if i > 0 {
                s.push_str(", ");
            }
            crate::number::json(s, value(i, f));
        },
        to(w),
    )
}

/// Closes a streamed JSON document: its `designs` array (empty or not) and
/// its `warnings`.
pub fn json_tail(
    w: &mut dyn std::io::Write,
    no_designs: bool,
    warnings: &[crate::Warning],
) -> std::io::Result<()> {
    let mut tail = String::from(if no_designs { "],\n" } else { "\n  ],\n" });
    tail.push_str("  \"warnings\": ");
    tail.push_str(&serde_json::to_string(warnings).expect("warnings serialise"));
    tail.push_str("\n}\n");
    w.write_all(tail.as_bytes())
}

/// A document written as it is computed, in the three forms the commands
/// print: JSON, CSV (warnings returned, for stderr: CSV stays data) and
/// text for people.
pub trait Streamed {
    /// The JSON document, warnings included.
    fn write_json(&self, w: &mut dyn std::io::Write) -> std::io::Result<()>;
    /// CSV rows under a header; returns the warnings.
    fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<Vec<crate::Warning>>;
    /// Tables for people, warnings at the end.
    fn write_text(&self, w: &mut dyn std::io::Write) -> std::io::Result<()>;
}

/// Formats rows `0..total` with `row` and hands the text to `sink` in row
/// order, a block of [`BLOCK_ROWS`] at a time, with the number of rows done
/// so far; `sink` may stop the run with an error (a failed write, a signal).
/// The next block is formatted (in parallel) while `sink` writes this one,
/// into buffers reused from block to block. Returns what the rows found.
pub fn rows<F: Findings, E>(
    total: usize,
    row: impl Fn(usize, &mut String, &mut F) + Sync,
    mut sink: impl FnMut(&[String], usize) -> Result<(), E>,
) -> Result<F, E> {
    let blocks = total.div_ceil(BLOCK_ROWS);
    let end = |b: usize| ((b + 1) * BLOCK_ROWS).min(total);
    // Block `b` into `bufs`, a task's rows per buffer; what it found, in order.
    let fill = |b: usize, bufs: &mut Vec<String>| -> F {
        let start = b * BLOCK_ROWS;
        let tasks = (end(b) - start).div_ceil(TASK_ROWS);
        bufs.resize_with(tasks, String::new);
        let finds: Vec<F> = bufs
            .par_iter_mut()
            .enumerate()
            .map(|(t, s)| {
                let lo = start + t * TASK_ROWS;
                let hi = (lo + TASK_ROWS).min(end(b));
                s.clear();
                s.reserve((hi - lo) * ROW_BYTES);
                let mut f = F::default();
                for k in lo..hi {
                    row(k, s, &mut f);
                }
                f
            })
            .collect();
        finds.into_iter().fold(F::default(), |mut a, f| {
            a.merge(f);
            a
        })
    };
    let mut found = F::default();
    let (mut ready, mut spare) = (Vec::new(), Vec::new());
    if blocks > 0 {
        found.merge(fill(0, &mut ready));
    }
    for b in 0..blocks {
        let (written, next) = std::thread::scope(|scope| {
            let next = (b + 1 < blocks).then(|| scope.spawn(|| fill(b + 1, &mut spare)));
            let written = sink(&ready, end(b));
            let next = next.map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)));
            (written, next)
        });
        written?;
        if let Some(f) = next {
            found.merge(f);
        }
        std::mem::swap(&mut ready, &mut spare);
    }
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default)]
    struct Count(usize, Option<usize>);
    impl Findings for Count {
        fn merge(&mut self, later: Self) {
            self.0 += later.0;
            self.1 = self.1.or(later.1);
        }
    }

    /// Rows arrive in order, in blocks of at most `BLOCK_ROWS`, and the
    /// findings of all tasks are merged, the first in row order kept.
    #[test]
    fn rows_arrive_in_order_in_bounded_blocks() {
        let total = 3 * BLOCK_ROWS + 17;
        let mut next = 0usize;
        let mut blocks = 0;
        let found = rows(
            total,
            |k, s, f: &mut Count| {
                if k % 1000 == 999 {
                    f.0 += 1;
                    f.1.get_or_insert(k);
                }
                s.push_str(&k.to_string());
                s.push('\n');
            },
            |text, done| {
                let lines: Vec<usize> = text
                    .iter()
                    .flat_map(|t| t.lines())
                    .map(|l| l.parse().unwrap())
                    .collect();
                assert!(lines.len() <= BLOCK_ROWS);
                for l in lines {
                    assert_eq!(l, next);
                    next += 1;
                }
                assert_eq!(done, next);
                blocks += 1;
                Ok::<(), ()>(())
            },
        )
        .unwrap();
        assert_eq!((next, blocks), (total, 4));
        assert_eq!((found.0, found.1), (total / 1000, Some(999)));
        // a sink's error stops the run at once
        let mut calls = 0;
        let stopped = rows(
            total,
            |_, _, _: &mut ()| {},
            |_, _| {
                calls += 1;
                Err("stop")
            },
        );
        assert_eq!((stopped, calls), (Err("stop"), 1));
    }
}
