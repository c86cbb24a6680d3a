//! The bounds on what one command may cost that the user can raise: the estimated size of its
//! output (files and in-memory results, `--max-output-mb`) and the integration steps of its
//! simulations (`--max-steps`). Each is checked before anything runs; a refusal is one line with
//! the estimate and the flag that raises the limit. (Hard limits that no flag lifts live with the
//! analyses: `MAX_GRID_POINTS`, `MAX_STEPS`, the parameter files' size limit.)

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

const MB: f64 = 1e6;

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
            limit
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
             {limit:e}; raise it with --max-steps"
        )));
    }
    Ok(())
}

/// Estimated bytes of a sweep over `values` values of a model with `n_state` states.
pub fn sweep_bytes(values: usize, n_state: usize) -> f64 {
    values as f64 * (SWEEP_BYTES_PER_VALUE + SWEEP_BYTES_PER_STATE * n_state as f64)
}

fn positive(v: Option<f64>, flag: &str, default: f64) -> Result<f64, CliError> {
    match v {
        None => Ok(default),
        Some(x) if x.is_finite() && x > 0.0 => Ok(x),
        Some(x) => Err(CliError::usage(format!(
            "{flag} `{x}`: expected a number > 0"
        ))),
    }
}

/// `bytes` as "1.2 GB" / "35.0 MB" / "12 kB".
fn size(bytes: f64) -> String {
    if bytes >= 1e9 {
        format!("{:.1} GB", bytes / 1e9)
    } else if bytes >= MB {
        format!("{:.1} MB", bytes / MB)
    } else {
        format!("{:.0} kB", bytes / 1e3)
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
}
