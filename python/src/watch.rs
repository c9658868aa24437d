//! Long jobs on Rust threads, watched from the thread that holds the GIL: progress callbacks
//! and Ctrl-C.

use braitenberg_sim::batch::BatchWatch;
use pyo3::prelude::*;

/// How often a running job hands the GIL back to look at signals and report progress.
const POLL: std::time::Duration = std::time::Duration::from_millis(25);

/// Runs `work` on a scoped thread while this thread (holding the GIL between short sleeps
/// without it) checks for signals and calls `progress(done, total)` whenever
/// `watch.done()` grows (and once at the end). A signal (Ctrl-C) or an exception from
/// `progress` cancels `watch`; `work` is expected to stop soon after, and the error comes
/// back beside `work`'s result so the caller can attach the partial results to it.
pub(crate) fn run_watched<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    total: usize,
    watch: &BatchWatch,
    work: impl FnOnce() -> T + Send,
) -> (T, Option<PyErr>) {
    let mut stopped: Option<PyErr> = None;
    let out = std::thread::scope(|scope| {
        let worker = scope.spawn(work);
        let mut reported = usize::MAX;
        loop {
            let finished = worker.is_finished();
            if stopped.is_none()
                && let Err(e) = py.check_signals()
            {
                watch.cancel();
                stopped = Some(e);
            }
            if let (Some(cb), None) = (progress, &stopped) {
                let done = watch.done();
                if done != reported {
                    reported = done;
                    if let Err(e) = cb.call1((done, total)) {
                        watch.cancel();
                        stopped = Some(e);
                    }
                }
            }
            if finished {
                break;
            }
            py.detach(|| std::thread::sleep(POLL));
        }
        worker
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
    });
    (out, stopped)
}

/// Attaches `partial` to the exception `error` (attribute ``partial``) and returns it.
pub(crate) fn with_partial(py: Python<'_>, error: PyErr, partial: &Bound<'_, PyAny>) -> PyErr {
    if let Err(e) = error.value(py).setattr("partial", partial) {
        return e;
    }
    error
}
