//! The bounds on what one command may cost that the user can raise: the estimated size of its
//! output (files and in-memory results, `--max-output-mb`) and the integration steps of its
//! simulations (`--max-steps`). Both flags are validated for every command ([`validate`]); every
//! command that writes results checks its estimate before it runs (`map`, `sweep`, `simulate`,
//! `--ensemble`) or, where the results are cheap to compute and their size is only known then,
//! before it writes them (`modes`, `point`). A refusal is one line with the estimate and the
//! flag that raises the limit. (Hard limits that no flag lifts live with the analyses:
//! `MAX_GRID_POINTS`, `MAX_STEPS`, the parameter files' size limit.)

use crate::cli::GlobalArgs;
use crate::error::CliError;

/// Default of `--max-output-mb`.
pub const DEFAULT_MAX_OUTPUT_MB: f64 = 2000.0;
/// Default of `--max-steps`.
pub const DEFAULT_MAX_STEPS: f64 = 1e9;
/// Bytes per number of a CSV file as squeal writes it (up to 17 significant digits, sign,
/// exponent and separator; measured as 20 on time_history.csv).
pub const CSV_BYTES_PER_VALUE: f64 = 20.0;
/// Bytes a sweep keeps and writes per swept value, per state component (measured: 22 KB per
/// value for the 17 states of single_wheel, 4.2 KB for the 2 of negative_damping — results,
/// JSON document, CSV tables and plot data together).
pub const SWEEP_BYTES_PER_STATE: f64 = 1300.0;
/// The same, independent of the model.
pub const SWEEP_BYTES_PER_VALUE: f64 = 2048.0;
/// Bytes a map keeps in memory and writes per grid point, independent of the model (measured
/// with `/usr/bin/time` and `du` on maps of 1e4 and 9e4 points of negative_damping: 660 bytes
/// of resident memory and 306 bytes of files per point, one eigenvalue).
pub const MAP_BYTES_PER_POINT: f64 = 1000.0;
/// Bytes a map keeps per eigenvalue of a grid point (an eigenvalue is 32 bytes in the results;
/// with the copies of the tables 48 covers the measured 1.1 kB per point of single_wheel, 9
/// eigenvalues, and 1.9 kB of multi_stage, 41).
pub const MAP_BYTES_PER_EIGENVALUE: f64 = 48.0;
/// Bytes an ensemble keeps and writes per member (measured on negative_damping ensembles of 200
/// and 2000 members: 8.7 kB of resident memory and 1.2 kB of files per member).
pub const ENSEMBLE_BYTES_PER_MEMBER: f64 = 10_000.0;
/// Bytes per sample of a Monte Carlo study's samples.csv: the fixed columns, up to the scatter
/// file's 64 scattered values at [`CSV_BYTES_PER_VALUE`] and a reason's text.
pub const MONTECARLO_BYTES_PER_SAMPLE: f64 = 1_600.0;
/// Bytes of one mode-shape figure as PNG and SVG without its bars, and per bar (DOF or state)
/// (measured: 113 kB for the 9 of single_wheel, 235 kB for the 41 of multi_stage).
pub const MODE_FIGURE_BYTES: f64 = 80_000.0;
pub const MODE_FIGURE_BYTES_PER_DOF: f64 = 4_000.0;

const MB: f64 = 1e6;

/// Validate `--max-output-mb` and `--max-steps` (numbers > 0), whatever the command.
pub fn validate(global: &GlobalArgs) -> Result<(), CliError> {
    positive(
        global.max_output_mb,
        "--max-output-mb",
        DEFAULT_MAX_OUTPUT_MB,
    )?;
    positive(global.max_steps, "--max-steps", DEFAULT_MAX_STEPS)?;
    Ok(())
}

/// Refuse `what` when its estimated size `bytes` exceeds `--max-output-mb`; `how` says what
/// the estimate counts and how to make the run smaller.
pub fn check_output(
    global: &GlobalArgs,
    what: &str,
    bytes: f64,
    how: &str,
) -> Result<(), CliError> {
    let limit = positive(
        global.max_output_mb,
        "--max-output-mb",
        DEFAULT_MAX_OUTPUT_MB,
    )?;
    if bytes > limit * MB {
        return Err(CliError::usage(format!(
            "{what} would be about {} ({how}), more than the limit of {} MB; raise it with \
             --max-output-mb",
            size(bytes),
            crate::render::number(limit)
        )));
    }
    Ok(())
}

/// Refuse `what` when its integration steps `steps` exceed `--max-steps`.
pub fn check_steps(global: &GlobalArgs, what: &str, steps: f64, how: &str) -> Result<(), CliError> {
    let limit = positive(global.max_steps, "--max-steps", DEFAULT_MAX_STEPS)?;
    if steps > limit {
        return Err(CliError::usage(format!(
            "{what} would take {steps:.3e} integration steps ({how}), more than the limit of \
             {}; raise it with --max-steps",
            crate::render::number(limit)
        )));
    }
    Ok(())
}

/// Estimated bytes of a sweep over `values` values of a model with `n_state` states.
pub fn sweep_bytes(values: usize, n_state: usize) -> f64 {
    values as f64 * (SWEEP_BYTES_PER_VALUE + SWEEP_BYTES_PER_STATE * n_state as f64)
}

/// Estimated bytes of a map of `points` grid points of a model with `n2` second-order DOFs and
/// `n1` first-order states: one operating point per grid point with its `n2 + n1` eigenvalues
/// of im ≥ 0 (a pair per DOF and a real one per first-order state, the usual spectrum).
pub fn map_bytes(points: usize, n2: usize, n1: usize) -> f64 {
    points as f64 * (MAP_BYTES_PER_POINT + MAP_BYTES_PER_EIGENVALUE * (n2 + n1) as f64)
}

/// Estimated bytes of `figures` mode-shape figures of `dofs` bars each.
pub fn mode_figures_bytes(figures: usize, dofs: usize) -> f64 {
    figures as f64 * (MODE_FIGURE_BYTES + MODE_FIGURE_BYTES_PER_DOF * dofs as f64)
}

/// Estimated bytes of an ensemble of `members` members.
pub fn ensemble_bytes(members: usize) -> f64 {
    members as f64 * ENSEMBLE_BYTES_PER_MEMBER
}

/// Estimated bytes of a Monte Carlo study of `samples` samples.
pub fn montecarlo_bytes(samples: u64) -> f64 {
    samples as f64 * MONTECARLO_BYTES_PER_SAMPLE
}

fn positive(v: Option<f64>, flag: &str, default: f64) -> Result<f64, CliError> {
    match v {
        None => Ok(default),
        Some(x) if x.is_finite() && x > 0.0 => Ok(x),
        Some(x) => Err(CliError::usage(format!(
            "{flag} `{}`: expected a number > 0",
            crate::render::number(x)
        ))),
    }
}

/// `bytes` as "1.2 GB" / "35.0 MB" / "12 kB" / "150 bytes".
fn size(bytes: f64) -> String {
    if bytes >= 1e9 {
        format!("{:.1} GB", bytes / 1e9)
    } else if bytes >= MB {
        format!("{:.1} MB", bytes / MB)
    } else if bytes >= 1e3 {
        format!("{:.0} kB", bytes / 1e3)
    } else {
        format!("{bytes:.0} bytes")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_are_refused_above_the_limits_with_the_flag() {
        let g = GlobalArgs::default();
        assert!(check_output(&g, "x", 1.9e9, "").is_ok());
        let e = check_output(&g, "time_history.csv", 3.2e10, "1e8 rows").unwrap_err();
        assert_eq!(
            e.to_string(),
            "time_history.csv would be about 32.0 GB (1e8 rows), more than the limit of 2000 MB; \
             raise it with --max-output-mb"
        );
        let raised = GlobalArgs {
            max_output_mb: Some(4e4),
            max_steps: Some(1e11),
            ..GlobalArgs::default()
        };
        assert!(check_output(&raised, "x", 3.2e10, "").is_ok());
        assert!(check_steps(&g, "ensemble", 5e10, "").is_err());
        assert!(check_steps(&raised, "ensemble", 5e10, "").is_ok());
        let bad = GlobalArgs {
            max_steps: Some(0.0),
            ..GlobalArgs::default()
        };
        assert!(check_steps(&bad, "x", 1.0, "")
            .unwrap_err()
            .to_string()
            .contains("--max-steps `0`: expected a number > 0"));
        // the measured 22 KB per value of single_wheel (17 states)
        assert!((sweep_bytes(1, 17) / 22e3 - 1.0).abs() < 0.15);
    }

    /// The bounds of every command are validated, and a map's estimate counts its memory: a
    /// 1e6-point map of multi_stage (40 DOFs, 1 first-order state) is about 3 GB, refused by
    /// default; one of single_wheel (1.4 GB) is not.
    #[test]
    fn bounds_are_validated_and_maps_are_estimated() {
        for (mb, steps) in [
            (Some(0.0), None),
            (Some(f64::NAN), None),
            (None, Some(-1.0)),
        ] {
            let g = GlobalArgs {
                max_output_mb: mb,
                max_steps: steps,
                ..GlobalArgs::default()
            };
            assert!(validate(&g).is_err(), "{mb:?} {steps:?}");
        }
        let g = GlobalArgs::default();
        assert!(validate(&g).is_ok());
        let ms = map_bytes(1_000_000, 40, 1);
        assert!((2.5e9..3.5e9).contains(&ms), "{ms}");
        assert!(check_output(&g, "map", ms, "").is_err());
        assert!(check_output(&g, "map", map_bytes(1_000_000, 8, 1), "").is_ok());
        let tiny = GlobalArgs {
            max_output_mb: Some(1e-6),
            ..GlobalArgs::default()
        };
        let e = check_output(&tiny, "map", map_bytes(20, 8, 1), "20 grid points")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "map would be about 29 kB (20 grid points), more than the limit of 1e-6 MB; raise it \
             with --max-output-mb"
        );
        assert_eq!(size(150.0), "150 bytes");
    }
}
