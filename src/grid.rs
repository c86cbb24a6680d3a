//! Parallel evaluation over parameter grids with continuation along rows.
//!
//! A 2-D map is evaluated row by row: rows (fixed `y`) run in parallel on the rayon pool, and
//! within a row the points run in order of increasing `ix`, each receiving the previous point's
//! result so a Newton solve can start from its neighbour's solution (DESIGN.md, "continuation").
//! Results come back in row-major order `k = iy * nx + ix`, the layout of the map CSV and plots.

use rayon::prelude::*;

use crate::progress::Progress;

/// Evaluate `f(ix, iy, previous)` on an `nx × ny` grid. `previous` is the result at
/// `(ix − 1, iy)` (`None` at the start of a row). The first error (in row order) is returned.
pub fn map_rows<T, E, F>(nx: usize, ny: usize, progress: &Progress, f: F) -> Result<Vec<T>, E>
where
    T: Send,
    E: Send,
    F: Fn(usize, usize, Option<&T>) -> Result<T, E> + Sync,
{
    let rows: Vec<Result<Vec<T>, E>> = (0..ny)
        .into_par_iter()
        .map(|iy| {
            let mut row: Vec<T> = Vec::with_capacity(nx);
            for ix in 0..nx {
                let v = f(ix, iy, row.last())?;
                row.push(v);
                progress.inc(1);
            }
            Ok(row)
        })
        .collect();
    let mut out = Vec::with_capacity(nx * ny);
    for r in rows {
        out.extend(r?);
    }
    Ok(out)
}

/// As [`map_rows`], with per-worker state: each rayon worker creates one `S` with `init` and
/// passes it to every `f(&mut state, ix, iy)` it evaluates (reused buffers; continuation state
/// carried along the row — within a row the points run in order of increasing `ix`, so
/// `f` sees `ix = 0` first and may reset there). Results in row-major order.
pub fn map_rows_init<S, T, E, I, F>(
    nx: usize,
    ny: usize,
    progress: &Progress,
    init: I,
    f: F,
) -> Result<Vec<T>, E>
where
    T: Send,
    E: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize, usize) -> Result<T, E> + Sync + Send,
{
    let rows: Vec<Result<Vec<T>, E>> = (0..ny)
        .into_par_iter()
        .map_init(init, |state, iy| {
            let mut row: Vec<T> = Vec::with_capacity(nx);
            for ix in 0..nx {
                row.push(f(state, ix, iy)?);
                progress.inc(1);
            }
            Ok(row)
        })
        .collect();
    let mut out = Vec::with_capacity(nx * ny);
    for r in rows {
        out.extend(r?);
    }
    Ok(out)
}

/// Evaluate `f(i, previous)` for `i = 0..n` in order (a 1-D sweep with continuation).
pub fn map_sweep<T, E, F>(n: usize, progress: &Progress, f: F) -> Result<Vec<T>, E>
where
    F: Fn(usize, Option<&T>) -> Result<T, E>,
{
    let mut out: Vec<T> = Vec::with_capacity(n);
    for i in 0..n {
        let v = f(i, out.last())?;
        out.push(v);
        progress.inc(1);
    }
    Ok(out)
}

/// Set the size of rayon's global pool (`--jobs`); `None` keeps rayon's default (all cores).
/// Must be called before the first parallel evaluation.
pub fn configure_threads(jobs: Option<usize>) -> Result<(), crate::error::CliError> {
    if let Some(n) = jobs {
        if n == 0 {
            return Err(crate::error::CliError::usage(
                "--jobs `0`: expected a number of threads ≥ 1",
            ));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| crate::error::CliError::usage(format!("--jobs `{n}`: {e}")))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_major_results_with_continuation() {
        let p = Progress::hidden();
        let v = map_rows(4, 3, &p, |ix, iy, prev: Option<&(usize, usize, usize)>| {
            // carried value counts the points seen so far in this row
            let n = prev.map_or(0, |p| p.2 + 1);
            assert_eq!(n, ix);
            Ok::<_, String>((ix, iy, n))
        })
        .unwrap();
        assert_eq!(v.len(), 12);
        for (k, &(ix, iy, _)) in v.iter().enumerate() {
            assert_eq!(k, iy * 4 + ix);
        }
    }

    #[test]
    fn per_worker_state_sees_rows_in_order() {
        let p = Progress::hidden();
        let v = map_rows_init(
            5,
            7,
            &p,
            || (usize::MAX, 0usize),
            |s: &mut (usize, usize), ix, iy| {
                if ix == 0 {
                    *s = (iy, 0);
                }
                assert_eq!(s.0, iy, "a row runs on one worker, in order");
                s.1 += 1;
                Ok::<_, String>((ix, iy, s.1))
            },
        )
        .unwrap();
        for (k, &(ix, iy, n)) in v.iter().enumerate() {
            assert_eq!((k, n), (iy * 5 + ix, ix + 1));
        }
    }

    #[test]
    fn first_error_in_row_order_is_returned() {
        let p = Progress::hidden();
        let r = map_rows(3, 5, &p, |ix, iy, _: Option<&()>| {
            if iy >= 2 && ix == 1 {
                Err(format!("failed at ({ix}, {iy})"))
            } else {
                Ok(())
            }
        });
        assert_eq!(r.unwrap_err(), "failed at (1, 2)");
        let s = map_sweep(5, &p, |i, prev: Option<&usize>| {
            Ok::<_, ()>(prev.map_or(0, |p| p + i))
        })
        .unwrap();
        assert_eq!(s, vec![0, 1, 3, 6, 10]);
    }
}
