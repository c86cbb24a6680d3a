//! Running an analysis without the GIL, interruptible by Ctrl-C and by a Python progress
//! callback.
//!
//! The analysis runs on a worker thread (and the rayon pool its maps and ensembles use) while
//! the calling thread, detached from the interpreter, waits for it. Every [`POLL`] the calling
//! thread attaches briefly, runs `PyErr_CheckSignals` (`Python::check_signals`) and the user's
//! progress callback, if any. This has to be the calling thread: CPython runs signal handlers
//! only in the main thread, so `PyErr_CheckSignals` called from an analysis worker does nothing.
//! A pending `KeyboardInterrupt` (or an exception raised by the callback, or the callback
//! returning `False`) sets the cancel flag that the analysis's [`Progress::advance`] reports
//! return, the analysis stops at its next report ([`squeal_analysis::Error::Cancelled`]), and
//! that Python exception is raised. The analysis itself never touches Python: no Python code
//! runs per grid point or per step.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::sync::Mutex;
use std::time::Duration;

use pyo3::prelude::*;
use squeal_analysis::{Error, Progress};

use crate::errors::raise;

/// How often the waiting thread checks for signals and reports progress.
pub const POLL: Duration = Duration::from_millis(50);

/// Largest `threads=` accepted (a thread costs memory: the bound keeps a typo from exhausting it).
pub const MAX_THREADS: usize = 256;

/// Progress of the running analysis, shared between it and the waiting thread.
#[derive(Default)]
struct Watch {
    cancel: AtomicBool,
    done: AtomicU64,
    total: AtomicU64,
    what: Mutex<String>,
}

impl Progress for Watch {
    fn begin(&self, what: &str, total: u64) {
        if let Ok(mut w) = self.what.lock() {
            *w = what.to_string();
        }
        self.done.store(0, Ordering::Relaxed);
        self.total.store(total, Ordering::Relaxed);
    }

    fn advance(&self, steps: u64) -> ControlFlow<()> {
        self.done.fetch_add(steps, Ordering::Relaxed);
        if self.cancel.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

impl Watch {
    /// Check for a pending signal, then report progress to `callback`; `Err` stops the run.
    fn poll(&self, py: Python<'_>, callback: Option<&Py<PyAny>>) -> PyResult<()> {
        py.check_signals()?;
        let Some(cb) = callback else { return Ok(()) };
        let total = self.total.load(Ordering::Relaxed);
        if total == 0 {
            return Ok(());
        }
        let what = self.what.lock().map(|w| w.clone()).unwrap_or_default();
        let done = self.done.load(Ordering::Relaxed).min(total);
        let r = cb.bind(py).call1((what.as_str(), done, total))?;
        if !r.is_none() && !r.is_truthy()? {
            return Err(raise(
                py,
                "CancelledError",
                format!("{what} cancelled by the progress callback after {done} of {total}"),
            ));
        }
        Ok(())
    }
}

/// Why a run failed: the analysis's error, or a Python exception (an interrupt, the callback's).
pub enum Stop {
    Analysis(Error),
    Python(PyErr),
}

/// A rayon pool of `threads` threads, or `None` for rayon's global pool (all cores).
pub fn pool(py: Python<'_>, threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
    let Some(n) = threads else { return Ok(None) };
    if n == 0 || n > MAX_THREADS {
        return Err(raise(
            py,
            "RequestError",
            format!("threads `{n}`: expected a number of threads from 1 to {MAX_THREADS}"),
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map(Some)
        .map_err(|e| raise(py, "AnalysisError", format!("threads `{n}`: {e}")))
}

/// Run `job` as the module docs describe, on `pool` if given; `callback(what, done, total)` is
/// called from this thread every [`POLL`] while it runs and once when it has finished.
pub fn run<T: Send>(
    py: Python<'_>,
    callback: Option<&Py<PyAny>>,
    pool: Option<&rayon::ThreadPool>,
    job: impl FnOnce(&dyn Progress) -> squeal_analysis::Result<T> + Send,
) -> Result<T, Stop> {
    let watch = Watch::default();
    let mut stop: Option<PyErr> = None;
    let outcome = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = channel::<()>();
            let w = &watch;
            let worker = s.spawn(move || {
                let r = match pool {
                    Some(p) => p.install(|| job(w)),
                    None => job(w),
                };
                let _ = tx.send(());
                r
            });
            while let Err(RecvTimeoutError::Timeout) = rx.recv_timeout(POLL) {
                if stop.is_none() {
                    if let Err(e) = Python::attach(|py| watch.poll(py, callback)) {
                        watch.cancel.store(true, Ordering::Relaxed);
                        stop = Some(e);
                    }
                }
            }
            worker.join()
        })
    });
    if let Some(e) = stop {
        return Err(Stop::Python(e));
    }
    let r = match outcome {
        Ok(r) => r,
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            return Err(Stop::Python(raise(
                py,
                "SquealError",
                format!("internal error (please report): {what}"),
            )));
        }
    };
    let value = r.map_err(Stop::Analysis)?;
    if callback.is_some() {
        watch.poll(py, callback).map_err(Stop::Python)?;
    }
    Ok(value)
}
