//! Command-line handling shared by the examples: parse flags, or explain a bad one in one line.

use std::process::ExitCode;

/// Parses the command line into `T`. `--help` and `--version` print and exit 0; a bad flag
/// prints its one-line reason and exits 2. Either way the caller returns the code.
pub fn parse<T: clap::Parser>() -> Result<T, ExitCode> {
    match T::try_parse() {
        Ok(cli) => Ok(cli),
        Err(e) if !e.use_stderr() => {
            print!("{e}");
            Err(ExitCode::SUCCESS)
        }
        Err(e) => {
            eprintln!("{} (see --help)", one_line(&e.to_string()));
            Err(ExitCode::from(2))
        }
    }
}

/// clap's message in one line: what it says before its usage block, with lists (such as the
/// missing required arguments) joined by commas.
fn one_line(text: &str) -> String {
    let mut parts = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty());
    let mut line = parts.next().unwrap_or("bad arguments").to_string();
    for (k, part) in parts.enumerate() {
        line.push_str(if k == 0 { " " } else { ", " });
        line.push_str(part);
    }
    line
}

/// A command-line program's whole `main`: parses `T`, then runs `run`; exit 0, or 1 with the
/// error printed (2 for a usage error, from [`parse`]).
pub fn main<T: clap::Parser>(run: impl FnOnce(&T) -> Result<(), String>) -> ExitCode {
    let cli = match parse::<T>() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// Parses `WIDTHxHEIGHT` into a checked size (`--size` of every example).
pub fn parse_size(s: &str) -> Result<frameless::Size, String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("'{s}' is not WIDTHxHEIGHT"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("'{v}' is not a whole number"))
    };
    frameless::Size::new(parse(w)?, parse(h)?).map_err(|e| e.to_string())
}

/// The median of `times` in milliseconds (`times` not empty): the benchmarks' statistic.
pub fn median_ms(times: &[std::time::Duration]) -> f64 {
    let ms: Vec<f64> = times.iter().map(|t| t.as_secs_f64() * 1e3).collect();
    median(&ms)
}

/// The median of `values` (the upper one of an even count); the benchmarks quote medians, as
/// timings here are noisy.
pub fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[sorted.len() / 2]
}

/// The `q` quantile of `values`, `0 < q <= 1` (the one at or above it: the 95th percentile
/// of 20 values is the largest).
pub fn quantile(values: &[f64], q: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let at = ((sorted.len() as f64 * q).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[at]
}

/// `a / b` in words: "2.00x faster" when `b` took less time than `a`, "1.25x slower" when more.
pub fn speed_ratio(a_ms: f64, b_ms: f64) -> String {
    if b_ms <= a_ms {
        format!("{:.2}x faster", a_ms / b_ms)
    } else {
        format!("{:.2}x slower", b_ms / a_ms)
    }
}

/// `--grid`: a grid size `n` from 1 to 4, or `auto` (the compositor picks it to keep to the
/// budget; see `Settings::with_auto_grid`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridArg {
    /// This grid, always.
    Fixed(frameless::Grid),
    /// The compositor picks the grid, starting at 2 x 2.
    Auto,
}

impl GridArg {
    /// The grid to start with.
    pub fn grid(self) -> frameless::Grid {
        match self {
            GridArg::Fixed(grid) => grid,
            GridArg::Auto => frameless::Grid::N2,
        }
    }
}

/// Parses `--grid`: `1` to `4` or `auto`.
pub fn parse_grid_arg(s: &str) -> Result<GridArg, String> {
    if s == "auto" {
        return Ok(GridArg::Auto);
    }
    let n = s
        .parse::<u32>()
        .map_err(|_| format!("'{s}' is neither a whole number nor 'auto'"))?;
    frameless::Grid::new(n)
        .map(GridArg::Fixed)
        .map_err(|e| e.to_string())
}

/// The budget flags, `--budget-pixels N` and `--budget-ms T` (one of them at most).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct BudgetArgs {
    /// Pixels a tick may paint, the full-resolution tiles counted as the boxes they are painted in:
    /// damaged tiles are rendered at full resolution while it lasts, the rest gets the
    /// grid's phase. The same choices on every machine (for screenshot tests).
    #[arg(long, conflicts_with = "budget_ms", value_parser = clap::value_parser!(u64).range(1..))]
    pub budget_pixels: Option<u64>,
    /// Milliseconds a tick may spend painting and resolving, predicted from what the painter
    /// cost in recent ticks: damaged tiles at full resolution while it lasts.
    #[arg(long, value_parser = parse_millis)]
    pub budget_ms: Option<f64>,
}

impl BudgetArgs {
    /// The budget given, if any.
    pub fn budget(&self) -> Option<frameless::Budget> {
        match (self.budget_pixels, self.budget_ms) {
            (Some(pixels), _) => Some(frameless::Budget::Pixels(pixels)),
            (_, Some(ms)) => Some(frameless::Budget::Time(std::time::Duration::from_secs_f64(
                ms / 1000.0,
            ))),
            _ => None,
        }
    }

    /// `settings` with this budget and `grid`: `--grid auto` needs a budget.
    pub fn apply(
        &self,
        settings: frameless::Settings,
        grid: GridArg,
    ) -> Result<frameless::Settings, String> {
        let settings = settings
            .with_grid(grid.grid())
            .with_auto_grid(grid == GridArg::Auto);
        match (self.budget(), grid) {
            (Some(budget), _) => Ok(settings.with_budget(budget)),
            (None, GridArg::Auto) => {
                Err("--grid auto picks the grid that keeps to a budget: give --budget-ms or --budget-pixels".into())
            }
            (None, GridArg::Fixed(_)) => Ok(settings),
        }
    }
}

/// Parses a positive, finite number of milliseconds.
pub fn parse_millis(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(ms) if ms.is_finite() && ms > 0.0 && ms <= 60_000.0 => Ok(ms),
        Ok(_) => Err(format!("'{s}' ms is not a time from above 0 to 60000")),
        Err(_) => Err(format!("'{s}' is not a number of milliseconds")),
    }
}
