//! Many evaluations in one call: rows of inputs in, rows of outputs out.
//!
//! [`FuzzySystem::evaluate_rows`] is the sequential loop (no allocation, any target);
//! [`FuzzySystem::evaluate_rows_parallel`] (`std`) splits the rows over scoped threads when the
//! system keeps no state between evaluations, with bit-identical results.

use core::fmt;

use crate::{FuzzyError, FuzzySystem, NoRuleFired, Real, ScratchSpace};

/// The smallest number of rows a thread of `FuzzySystem::evaluate_rows_parallel` (`std`) is
/// given: below it, starting a thread (tens of microseconds) costs more than the rows it would
/// take over.
pub const MIN_ROWS_PER_THREAD: usize = 2048;

/// The rows of one block of `FuzzySystem::evaluate_rows_parallel` (`std`): the unit the threads
/// claim.
pub const BLOCK_ROWS: usize = 512;

/// An evaluation of a batch that failed: the row (0-based) and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowError {
    /// The first row that failed; `0` for a batch whose shape is wrong.
    pub row: usize,
    /// What went wrong on that row.
    pub error: FuzzyError,
}

impl fmt::Display for RowError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "row {}: {}", self.row, self.error)
    }
}

impl core::error::Error for RowError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        Some(&self.error)
    }
}

impl<T: Real> FuzzySystem<'_, T> {
    /// `true` if an evaluation can depend on the ones before it: some output holds its
    /// previous value when no rule fires ([`NoRuleFired::HoldPrevious`]). Such systems are
    /// always evaluated row after row.
    pub fn holds_state(&self) -> bool {
        self.outputs()
            .iter()
            .any(|o| matches!(o.no_rule_fired, NoRuleFired::HoldPrevious(_)))
    }

    /// Rows `(n_inputs)` of `inputs` in, rows `(n_outputs)` of `outputs` out, in order, on
    /// `scratch` (which afterwards describes the last row, as after [`evaluate`](Self::evaluate)).
    ///
    /// # Errors
    /// `inputs` not a whole number of rows or `outputs` not the matching length (row 0,
    /// [`FuzzyError::WrongLength`]), or the first row whose evaluation fails; the rows before it
    /// are written.
    pub fn evaluate_rows<S: ScratchSpace<T> + ?Sized>(
        &self,
        inputs: &[T],
        scratch: &mut S,
        outputs: &mut [T],
    ) -> Result<(), RowError> {
        let rows = self.batch_rows(inputs, outputs)?;
        let (ni, no) = (self.inputs().len(), self.outputs().len());
        for (row, (x, y)) in inputs
            .chunks_exact(ni)
            .zip(outputs.chunks_exact_mut(no))
            .take(rows)
            .enumerate()
        {
            self.evaluate(x, scratch, y)
                .map_err(|error| RowError { row, error })?;
        }
        Ok(())
    }

    /// [`evaluate_rows`](Self::evaluate_rows) on up to `threads` threads (`0`: as many as the
    /// machine has cores, [`std::thread::available_parallelism`]), at least
    /// [`MIN_ROWS_PER_THREAD`] rows per thread. The rows are cut into blocks of [`BLOCK_ROWS`]
    /// that the calling thread and scoped threads (each with its own scratch)
    /// claim in turn, so a thread that starts late or runs on a busy core takes fewer blocks.
    /// Results are bit-identical to the sequential loop, and afterwards `scratch` describes
    /// the last row (evaluated once more on it). A system that
    /// [`holds_state`](Self::holds_state), `threads == 1` or a short batch runs sequentially.
    ///
    /// # Errors
    /// As [`evaluate_rows`](Self::evaluate_rows): the error of the first failing row (the
    /// smallest index over all blocks); rows of other blocks may be written.
    #[cfg(feature = "std")]
    pub fn evaluate_rows_parallel<S: ScratchSpace<T> + ?Sized>(
        &self,
        inputs: &[T],
        scratch: &mut S,
        outputs: &mut [T],
        threads: usize,
    ) -> Result<(), RowError>
    where
        T: Send + Sync,
    {
        use core::sync::atomic::{AtomicUsize, Ordering};
        use std::sync::Mutex;

        let rows = self.batch_rows(inputs, outputs)?;
        if threads == 1 || rows < 2 * MIN_ROWS_PER_THREAD || self.holds_state() {
            // Before asking for the core count: on Linux that reads cgroup files (~10 us).
            return self.evaluate_rows(inputs, scratch, outputs);
        }
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, core::num::NonZeroUsize::get)
        } else {
            threads
        };
        let threads = threads.min(rows / MIN_ROWS_PER_THREAD).max(1);
        if threads == 1 {
            return self.evaluate_rows(inputs, scratch, outputs);
        }
        let (ni, no) = (self.inputs().len(), self.outputs().len());
        // One uncontended lock per block hands its output rows to whichever thread claims it.
        let blocks: alloc::vec::Vec<(&[T], Mutex<&mut [T]>)> = inputs
            .chunks(BLOCK_ROWS * ni)
            .zip(outputs.chunks_mut(BLOCK_ROWS * no))
            .map(|(x, y)| (x, Mutex::new(y)))
            .collect();
        let next = AtomicUsize::new(0);
        // The smallest failing row so far (usize::MAX: none): blocks after it are skipped.
        let failed_at = AtomicUsize::new(usize::MAX);
        let run = |scratch: &mut crate::Scratch<T>| -> Option<RowError> {
            let mut first: Option<RowError> = None;
            loop {
                let b = next.fetch_add(1, Ordering::Relaxed);
                let Some((x, y)) = blocks.get(b) else {
                    break;
                };
                let row0 = b * BLOCK_ROWS;
                if row0 > failed_at.load(Ordering::Relaxed) {
                    break; // blocks are claimed in order: every later one is past the error
                }
                let mut y = y.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                if let Err(e) = self.evaluate_rows(x, scratch, &mut y) {
                    let e = RowError {
                        row: e.row + row0,
                        error: e.error,
                    };
                    failed_at.fetch_min(e.row, Ordering::Relaxed);
                    if first.is_none_or(|f| e.row < f.row) {
                        first = Some(e);
                    }
                }
            }
            first
        };
        let errors = std::thread::scope(|s| {
            let handles: alloc::vec::Vec<_> = (1..threads)
                .map(|_| s.spawn(|| run(&mut crate::Scratch::new(self))))
                .collect();
            let mut errors = alloc::vec![run(&mut crate::Scratch::new(self))];
            // A block's evaluation returns errors, it does not panic; a panic here is a bug
            // and is passed on as one.
            errors.extend(
                handles
                    .into_iter()
                    .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))),
            );
            errors
        });
        drop(blocks); // gives `outputs` back
        if let Some(e) = errors.into_iter().flatten().min_by_key(|e| e.row) {
            return Err(e);
        }
        if let Some(last) = inputs.get(inputs.len() - ni..) {
            // The last row once more, on the caller's scratch (the same bits), so that
            // `scratch` describes it (firing strengths, aggregated sets) as after
            // `evaluate_rows`.
            let n_out = outputs.len();
            let out = &mut outputs[n_out - no..];
            self.evaluate(last, scratch, out)
                .map_err(|error| RowError {
                    row: rows - 1,
                    error,
                })?;
        }
        Ok(())
    }

    /// The number of rows, or the shape error.
    fn batch_rows(&self, inputs: &[T], outputs: &[T]) -> Result<usize, RowError> {
        let (ni, no) = (self.inputs().len(), self.outputs().len());
        let shape = |what, expected, found| RowError {
            row: 0,
            error: FuzzyError::WrongLength {
                what,
                expected,
                found,
            },
        };
        if ni == 0 || !inputs.len().is_multiple_of(ni) {
            // The smallest whole number of rows above what was given.
            let expected = if ni == 0 {
                0
            } else {
                inputs.len().div_ceil(ni) * ni
            };
            return Err(shape("inputs", expected, inputs.len()));
        }
        let rows = inputs.len() / ni;
        if outputs.len() != rows * no {
            return Err(shape("outputs", rows * no, outputs.len()));
        }
        Ok(rows)
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use crate::{Scratch, thesis};
    use alloc::string::ToString;
    use alloc::vec::Vec;

    fn rows(n: usize) -> Vec<f64> {
        // Six sonar ranges per row, spread over [0.2, 10] m without a pattern the blocks share.
        (0..n * 6)
            .map(|i| 0.2 + 9.8 * (((i * 7919) % 10007) as f64 / 10007.0))
            .collect()
    }

    #[test]
    fn parallel_rows_are_bit_identical_to_sequential_and_to_single_calls() {
        let sys = thesis::obstacle_avoidance::<f64>().unwrap();
        let x = rows(3 * MIN_ROWS_PER_THREAD + 17);
        let n = x.len() / 6;
        let mut seq = alloc::vec![0.0; n];
        let mut par = alloc::vec![0.0; n];
        let mut s1 = Scratch::new(&sys);
        let mut s2 = Scratch::new(&sys);
        sys.evaluate_rows(&x, &mut s1, &mut seq).unwrap();
        sys.evaluate_rows_parallel(&x, &mut s2, &mut par, 4)
            .unwrap();
        assert!(
            seq.iter()
                .zip(&par)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        let mut one = [0.0];
        for (i, row) in x.chunks_exact(6).enumerate().step_by(997) {
            sys.evaluate(row, &mut s1, &mut one).unwrap();
            assert_eq!(one[0].to_bits(), par[i].to_bits(), "row {i}");
        }
        // The outputs are real steering angles, not a constant.
        let (lo, hi) = par
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &v| (l.min(v), h.max(v)));
        assert!(lo < -0.3 && hi > 0.3, "{lo} {hi}");
        // The caller's scratch describes the last row.
        let last = &x[x.len() - 6..];
        let mut fresh = Scratch::new(&sys);
        sys.evaluate(last, &mut fresh, &mut one).unwrap();
        assert_eq!(sys.firing_strengths(&s2), sys.firing_strengths(&fresh));
    }

    #[test]
    fn the_first_failing_row_is_reported_from_any_block() {
        let sys = thesis::obstacle_avoidance::<f64>().unwrap();
        let mut x = rows(4 * MIN_ROWS_PER_THREAD);
        let bad_late = 3 * MIN_ROWS_PER_THREAD + 5;
        let bad_early = MIN_ROWS_PER_THREAD + 3;
        x[bad_late * 6 + 2] = f64::NAN;
        x[bad_early * 6 + 4] = f64::INFINITY;
        let mut y = alloc::vec![0.0; x.len() / 6];
        let mut s = Scratch::new(&sys);
        let e = sys
            .evaluate_rows_parallel(&x, &mut s, &mut y, 4)
            .unwrap_err();
        assert_eq!(e.row, bad_early);
        let e2 = sys.evaluate_rows(&x, &mut s, &mut y).unwrap_err();
        assert_eq!(e, e2);
        assert!(
            e.to_string()
                .starts_with(&alloc::format!("row {bad_early}: ")),
            "{e}"
        );
    }

    #[test]
    fn shapes_are_checked() {
        let sys = thesis::obstacle_avoidance::<f64>().unwrap();
        let mut s = Scratch::new(&sys);
        let mut y = [0.0; 2];
        let e = sys.evaluate_rows(&[1.0; 7], &mut s, &mut y).unwrap_err();
        assert_eq!(
            e.error,
            FuzzyError::WrongLength {
                what: "inputs",
                expected: 12,
                found: 7
            }
        );
        let e = sys
            .evaluate_rows_parallel(&[1.0; 12], &mut s, &mut y[..1], 2)
            .unwrap_err();
        assert_eq!(
            e.error,
            FuzzyError::WrongLength {
                what: "outputs",
                expected: 2,
                found: 1
            }
        );
        sys.evaluate_rows(&[], &mut s, &mut []).unwrap();
        sys.evaluate_rows_parallel(&[], &mut s, &mut [], 2).unwrap();
    }

    #[test]
    fn stateful_systems_stay_sequential() {
        let mut def = thesis::obstacle_avoidance::<f64>()
            .unwrap()
            .into_definition();
        let mut outputs: Vec<_> = def.outputs.to_vec();
        outputs[0].no_rule_fired = NoRuleFired::HoldPrevious(0.25);
        def.outputs = outputs.into();
        let sys = FuzzySystem::new(def).unwrap();
        assert!(sys.holds_state());
        assert!(!thesis::obstacle_avoidance::<f64>().unwrap().holds_state());
        let x = rows(2 * MIN_ROWS_PER_THREAD);
        let mut a = alloc::vec![0.0; x.len() / 6];
        let mut b = a.clone();
        sys.evaluate_rows(&x, &mut Scratch::new(&sys), &mut a)
            .unwrap();
        sys.evaluate_rows_parallel(&x, &mut Scratch::new(&sys), &mut b, 2)
            .unwrap();
        assert_eq!(a, b);
    }
}
