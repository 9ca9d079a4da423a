//! `evsim`: the command-line shell over the evsim library. It parses arguments, calls the
//! library, prints a short table and maps errors to exit codes (0 ok, 2 bad input, 1 internal).

mod args;
mod report;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use args::{Cli, Command, RunArgs};

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            if is_broken_pipe(&e) {
                return ExitCode::SUCCESS;
            }
            eprintln!("evsim: error: {e:#}");
            let input = e
                .downcast_ref::<evsim::Error>()
                .is_some_and(evsim::Error::is_input_error);
            ExitCode::from(if input { 2 } else { 1 })
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain()
        .filter_map(|c| c.downcast_ref::<std::io::Error>())
        .any(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Run(args) => run_scenario(args),
    }
}

fn run_scenario(args: RunArgs) -> anyhow::Result<ExitCode> {
    let scenario = match &args.scenario {
        Some(path) => evsim::Scenario::from_file(path, &args.set)?,
        None => evsim::Scenario::from_toml_str(
            evsim::scenario::PAPER_ORIGIN,
            evsim::scenario::PAPER_TOML,
            None,
            &args.set,
        )?,
    };
    let mut options = scenario.options;
    if args.summary_only {
        options.save_interval = 0;
    }
    let started = std::time::Instant::now();
    let run = evsim::run_paper(&scenario.model, options, &scenario.origin)?;
    let elapsed = started.elapsed();
    let save = evsim::output::SaveOptions {
        timeseries: true,
        plots: !args.no_plots,
    };
    let written = evsim::output::save_paper_run(&run, &args.out, save)?;
    if !args.quiet {
        let mut out = std::io::stdout().lock();
        report::paper_table(
            &mut out,
            &scenario,
            &run.summary,
            elapsed,
            &args.out,
            &written,
        )?;
        out.flush()?;
    }
    Ok(ExitCode::SUCCESS)
}
