//! One answer's values as a result set (`croc.Solutions`) holds them, by
//! column: its status code, free point, cost and margin.

use croc_cli::report::display_margin;
use croc_cli::run::Outcome;
use croc_kernel::problem::Status;

/// One answer's values as a result set's arrays hold them: what the
/// scalar API gives, with NaN where it gives None.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Row {
    /// Its status's index in [`Status::ALL`] (the C ABI's numbers; -1: an
    /// error, not an answer).
    pub(crate) code: i8,
    pub(crate) free_point: [f64; 3],
    pub(crate) cost: f64,
    pub(crate) margin: f64,
}

impl Row {
    /// An item that is an error, not an answer.
    pub(crate) const ERROR: Row = Row {
        code: -1,
        free_point: [f64::NAN; 3],
        cost: f64::NAN,
        margin: f64::NAN,
    };

    /// The code of a status's name (-1 for a name of no status).
    pub(crate) fn code(name: &str) -> i8 {
        Status::ALL
            .iter()
            .position(|s| s.name() == name)
            .and_then(|k| i8::try_from(k).ok())
            .unwrap_or(-1)
    }

    /// From the kernel's answer, as the report (`croc solve --json`, and so
    /// `Solution`'s getters) reads it: values only when feasible, the
    /// margin as displayed (0 within the tolerance).
    pub(crate) fn of(outcome: &Outcome) -> Row {
        let sol = &outcome.solution;
        let code = Row::code(sol.status.name());
        if sol.status != Status::Feasible {
            return Row { code, ..Row::ERROR };
        }
        Row {
            code,
            free_point: sol.y,
            cost: sol.cost.unwrap_or(f64::NAN),
            margin: sol
                .margin
                .map_or(f64::NAN, |m| display_margin(m, sol.tolerance)),
        }
    }

    /// From the values a report holds (an answer read from JSON).
    pub(crate) fn from_values(
        status: &str,
        free_point: Option<[f64; 3]>,
        cost: Option<f64>,
        margin: Option<f64>,
    ) -> Row {
        Row {
            code: Row::code(status),
            free_point: free_point.unwrap_or([f64::NAN; 3]),
            cost: cost.unwrap_or(f64::NAN),
            margin: margin.unwrap_or(f64::NAN),
        }
    }
}
