//! Ensembles: one time history per value of a parameter, in parallel on the current rayon
//! pool, summaries only.

use rayon::prelude::*;
use squeal_runtime::Model;

use crate::axis::Axis;
use crate::error::{Ref, Result};
use crate::msg;
use crate::params::{set_param, validate};
use crate::progress::{advance, Progress, Silent};
use crate::simulate::recorder::NullSink;
use crate::simulate::request::SimRequest;
use crate::simulate::result::{Ensemble, EnsembleMember};
use crate::simulate::run::simulate;
use crate::simulate::start::check_start;

/// One run of `req` per value of `over` (the parameter set to the value, validated), no time
/// histories. A failed member (no operating point, invalid parameters, blow-up) is reported in
/// its `error` field, not as a failure of the ensemble.
pub fn ensemble<M: Model>(
    p: &M::Params,
    req: &SimRequest,
    over: &Axis,
    progress: &dyn Progress,
) -> Result<Ensemble> {
    req.check()?;
    over.check::<M::Params>(Ref::Ensemble)?;
    check_start::<M>(&req.start)?;
    progress.begin("ensemble", over.len() as u64);
    let members = over
        .values
        .par_iter()
        .map(|&v| {
            let mut q = p.clone();
            let r = set_param(&mut q, &over.name, v, msg![Ref::Ensemble])
                .and_then(|_| validate(&q))
                .and_then(|_| simulate::<M>(&q, req, &mut NullSink, &Silent, false));
            advance(progress, 1)?;
            Ok(match r {
                Ok(sim) => EnsembleMember {
                    value: v,
                    error: sim.summary.stopped.clone(),
                    summary: Some(sim.summary),
                },
                Err(e) => EnsembleMember {
                    value: v,
                    summary: None,
                    error: Some(e.to_string()),
                },
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Ensemble {
        param: over.clone(),
        members,
    })
}
