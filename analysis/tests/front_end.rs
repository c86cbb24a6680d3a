//! What a front end relies on beyond the numbers: the progress callback cancels long analyses.
//! (The trait object over every registered model is tested where the registry boxes it,
//! registry/tests/open.rs.)

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU64, Ordering};

use squeal_analysis::{Axis, Error, NullSink, Progress, Silent, SimRequest, Study};
use squeal_models::NegativeDamping;

/// Cancels once `limit` steps were reported.
struct CancelAfter {
    limit: u64,
    seen: AtomicU64,
}

impl Progress for CancelAfter {
    fn advance(&self, steps: u64) -> ControlFlow<()> {
        if self.seen.fetch_add(steps, Ordering::Relaxed) + steps >= self.limit {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

#[test]
fn the_progress_callback_cancels_maps_sweeps_and_time_histories() {
    let s = Study::<NegativeDamping>::defaults().unwrap();
    let cancel = || CancelAfter {
        limit: 10,
        seen: AtomicU64::new(0),
    };
    let x = Axis::linspace("P_net", 100.0, 3000.0, 20);
    let y = Axis::linspace("mu_nd", 0.0, 0.0015, 20);
    assert_eq!(s.map(&x, &y, &cancel()), Err(Error::Cancelled));
    assert_eq!(s.sweep(&x, &cancel()).unwrap_err(), Error::Cancelled);
    let c = CancelAfter {
        limit: 10_000,
        seen: AtomicU64::new(0),
    };
    let e = s
        .simulate(&SimRequest::new(1.0, 1e-5), &mut NullSink, &c)
        .unwrap_err();
    assert_eq!(e, Error::Cancelled);
    assert!(c.seen.load(Ordering::Relaxed) < 100_000, "stopped early");
    // Reporting without cancelling changes nothing.
    let quiet = CancelAfter {
        limit: u64::MAX,
        seen: AtomicU64::new(0),
    };
    assert_eq!(
        s.map(&x, &y, &quiet).unwrap(),
        s.map(&x, &y, &Silent).unwrap()
    );
    assert_eq!(
        quiet.seen.load(Ordering::Relaxed),
        400,
        "one step per grid point"
    );
}
