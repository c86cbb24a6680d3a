//! What a front end relies on beyond the numbers: the trait object over every registered model
//! gives the generic study's results, and the progress callback cancels long analyses.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU64, Ordering};

use squeal_analysis::{
    AnyStudy, Axis, Count, Error, NullSink, Progress, Silent, SimRequest, Study,
};
use squeal_models::{with_model, ModelVisitor, NegativeDamping, MODELS};
use squeal_runtime::Model;

struct Open;

impl ModelVisitor for Open {
    type Output = Box<dyn AnyStudy>;
    fn visit<M: Model>(self) -> Box<dyn AnyStudy> {
        Box::new(Study::<M>::defaults().unwrap())
    }
}

#[test]
fn every_registered_model_opens_behind_the_trait_object() {
    for (name, _) in MODELS {
        let s = with_model(name, Open).unwrap();
        assert_eq!(s.model(), *name);
        assert_eq!(s.parameter_values().len(), s.param_info().len());
        assert!(
            s.default_map_axes().is_some(),
            "{name} declares its map axes"
        );
    }
}

#[test]
fn the_trait_object_gives_the_generic_results() {
    let any = with_model("negative_damping", Open).unwrap();
    let sets = [("P_net".to_string(), 2500.0)];
    let any = any.with(&sets).unwrap();
    let generic = Study::<NegativeDamping>::defaults()
        .unwrap()
        .with(&sets)
        .unwrap();
    assert_eq!(
        any.operating_points().unwrap(),
        generic.operating_points().unwrap()
    );
    let [x, y] = any.default_map_axes().unwrap();
    let (x, y) = (
        Axis::new(x.name, x.values[..5].to_vec()),
        Axis::new(y.name, y.values[..4].to_vec()),
    );
    assert_eq!(
        any.map(&x, &y, Count::Reduced, &Silent).unwrap(),
        generic.map(&x, &y, &Silent).unwrap()
    );
    let req = SimRequest::new(0.05, 1e-4);
    let a = any.simulate(&req, &mut NullSink, &Silent).unwrap();
    let b = generic.simulate(&req, &mut NullSink, &Silent).unwrap();
    assert_eq!(a.summary, b.summary);
}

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
