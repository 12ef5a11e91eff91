//! The planner's computations run from Python: without the GIL, in a thread
//! of their own, cancelled on Ctrl-C, a panic raised as `RuntimeError`.

use planner::cancel;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

/// How often the waiting thread wakes to check for Ctrl-C while `compute` runs.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Stack of the computing thread: as much as a main thread's, since the
/// computation used to run on the caller's.
const COMPUTE_STACK_BYTES: usize = 8 << 20;

/// Runs `f` without the GIL in a thread of its own, while the calling thread
/// checks for signals (`py.check_signals()`) every [`SIGNAL_POLL`]: on
/// Ctrl-C (or any signal handler raising) it cancels `f` through a
/// [`cancel::Token`] (the planner's loops check it once per epoch), waits for
/// `f` to return and raises the handler's exception (`KeyboardInterrupt`),
/// so no thread is left computing. A panic becomes a `RuntimeError`, never
/// an abort.
pub(crate) fn compute<T: Send>(py: Python<'_>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    let token = cancel::Token::new();
    let (done_tx, done_rx) = mpsc::channel::<()>();
    let outcome = std::thread::scope(|scope| {
        let worker_token = token.clone();
        let worker = std::thread::Builder::new()
            .name("awe-compute".into())
            .stack_size(COMPUTE_STACK_BYTES)
            .spawn_scoped(scope, move || {
                let out = cancel::scope(worker_token, || catch_unwind(AssertUnwindSafe(f)));
                // Dropping the sender wakes the waiting thread at once.
                drop(done_tx);
                out
            })
            .map_err(|e| PyRuntimeError::new_err(format!("could not start the computing thread: {e}")))?;
        // The receiver is not `Sync`, so it moves into each wait and back.
        let mut done_rx = Some(done_rx);
        let mut interrupt = None;
        while let Some(rx) = done_rx.take() {
            let (rx, waited) = py.detach(move || {
                let waited = rx.recv_timeout(SIGNAL_POLL);
                (rx, waited)
            });
            if waited == Err(RecvTimeoutError::Timeout) {
                match py.check_signals() {
                    // The planner stops within one epoch of the cancel.
                    Err(e) => {
                        token.cancel();
                        interrupt = Some(e);
                    }
                    Ok(()) => done_rx = Some(rx),
                }
            }
        }
        // Joined, not only finished: no thread is left once this returns.
        let joined = py.detach(|| worker.join());
        match interrupt {
            Some(e) => Err(e),
            None => Ok(joined.unwrap_or_else(Err)),
        }
    })?;
    outcome.map_err(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        PyRuntimeError::new_err(format!("internal error in the planner: {msg}"))
    })
}
