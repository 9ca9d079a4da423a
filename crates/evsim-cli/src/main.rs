//! `evsim`: the command-line shell over the evsim library. It parses arguments, calls the
//! library, prints a short table and maps errors to exit codes (0 ok, 2 bad input, 1 internal).

mod args;
mod checks;
mod commands;
mod compare_cmd;
mod fleet_cmd;
mod optimum_cmd;
mod report;
mod serve_cmd;
mod size_cmd;
mod sweep_cmd;
mod sweep_study;
mod thermal_cmd;

use std::process::ExitCode;

use clap::Parser;

use args::{Cli, Command};

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Run(args) => commands::run(args),
        Command::Cycles(args) => commands::cycles(args),
        Command::Label(args) => commands::label(args),
        Command::Sweep(args) => sweep_cmd::sweep(args),
        Command::Bench(args) => commands::bench(args),
        Command::Optimum(args) => optimum_cmd::optimum(args),
        Command::Perf(args) => commands::perf(args),
        Command::Import(args) => fleet_cmd::import(args),
        Command::Validate(args) => fleet_cmd::validate(args),
        Command::Calibrate(args) => fleet_cmd::calibrate(args),
        Command::Keys(args) => commands::keys(args),
        Command::New(args) => commands::new(args),
        Command::Compare(args) => compare_cmd::compare(args),
        Command::TemperatureSweep(args) => thermal_cmd::temperature_sweep(args),
        Command::Size(args) => size_cmd::size(args),
        Command::Serve(args) => serve_cmd::serve(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("evsim: error: {}", message(&e));
            let input = e
                .downcast_ref::<evsim::Error>()
                .is_some_and(evsim::Error::is_input_error)
                || e.downcast_ref::<args::UsageError>().is_some();
            ExitCode::from(if input { 2 } else { 1 })
        }
    }
}

/// The error and its causes, each said once: a library error that already names its operating
/// system's reason is not followed by the same reason again.
fn message(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let said = cause.to_string();
        if !text.contains(&said) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&said);
        }
    }
    text
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain()
        .filter_map(|c| c.downcast_ref::<std::io::Error>())
        .any(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
}
