//! Simulation loops.

mod api;
pub mod backward;
pub(crate) mod boundary;
mod charge;
pub(crate) mod core;
#[cfg(test)]
mod every_path_tests;
#[cfg(test)]
mod follow_tests;
pub mod forward;
pub mod ftp;
#[cfg(test)]
mod keys_tests;
pub(crate) mod paths;
#[cfg(test)]
mod paths_tests;
pub mod perf;
pub mod prepared;
pub(crate) mod search;
pub(crate) mod summary;
pub(crate) mod totals;

pub use api::{run, ForwardFigures, Mode, Paths, Record, Run, RunSpec};
pub use forward::coast_down;
pub use paths::PathCounts;
pub use prepared::PreparedCycle;

/// A forward run's step by default, s.
pub const FORWARD_STEP_S: f64 = 0.1;

/// The most rows a recorded history may hold (about 150 to 300 MB); beyond it a run asks for a
/// larger `save_interval` instead of exhausting memory.
pub const MAX_HISTORY_ROWS: usize = 2_000_000;

/// Rows a history of `steps` steps recorded every `save_interval` steps holds (first and last
/// included).
pub fn history_rows(steps: usize, save_interval: usize) -> usize {
    steps.checked_div(save_interval).map_or(0, |rows| rows + 2)
}

/// The smallest save interval that keeps a history of `steps` steps within `max_rows`.
pub fn save_interval_for(steps: usize, max_rows: usize) -> usize {
    let mut k = (steps / max_rows.saturating_sub(2).max(1)).max(1);
    while history_rows(steps, k) > max_rows {
        k += 1;
    }
    k
}

/// Refuses a history that would not fit in [`MAX_HISTORY_ROWS`].
pub(crate) fn check_history(
    origin: &str,
    key: &str,
    steps: usize,
    save_interval: usize,
) -> crate::Result<()> {
    let rows = history_rows(steps, save_interval);
    if rows > MAX_HISTORY_ROWS {
        return Err(crate::Error::invalid(
            origin,
            key,
            format!(
                "recording every {save_interval} step(s) of {steps} makes {rows} rows, more than the {MAX_HISTORY_ROWS} allowed; \
                 record every {} steps or more, or record nothing (summary only)",
                save_interval_for(steps, MAX_HISTORY_ROWS)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn save_interval_for_keeps_within_the_cap() {
        assert_eq!(save_interval_for(1_000, 2_000_000), 1);
        let k = save_interval_for(100_000_000, 2_000_000);
        assert!(
            history_rows(100_000_000, k) <= 2_000_000
                && history_rows(100_000_000, k - 1) > 2_000_000
        );
        assert!(
            check_history("s", "simulation.save_interval", 100_000_000, 1)
                .unwrap_err()
                .to_string()
                .contains("record every")
        );
    }
}
