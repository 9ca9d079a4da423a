//! `evsim optimum`: a two-machine hybrid's fuel optimum on a cycle by dynamic programming,
//! beside its ECMS controller's runs, as run and J1711-corrected, with and without its minimum
//! engine on-time.

use std::io::Write;
use std::time::Instant;

use evsim::cycle::resolve_cycle;
use evsim::PreparedCycle;

use crate::args::OptimumArgs;
use crate::commands::load_vehicle;

pub fn optimum(args: OptimumArgs) -> anyhow::Result<()> {
    use evsim::powertrain::two_motor::optimum::Grid;
    let vehicle = load_vehicle(&args.vehicle, &args.set, false)?;
    let evsim::powertrain::Powertrain::TwoMotor(d) = &vehicle.powertrain else {
        anyhow::bail!(
            "{}: its powertrain is \"{}\"; the optimum is a power split's or a series hybrid's",
            args.vehicle.display(),
            vehicle.powertrain.kind()
        );
    };
    let cycle = PreparedCycle::new(&resolve_cycle(&args.cycle)?);
    let (s0, pack) = (d.soc_initial, &d.battery);
    let grid = Grid {
        low: (s0 - 0.15).max(pack.soc_min),
        high: (s0 + 0.15).min(pack.soc_max),
        nodes: args.nodes,
    };
    let mpg = |kg: f64, m: f64| {
        evsim::powertrain::conventional::results::FuelSummary::of(&d.fuel, kg, m, Vec::new(), 0)
            .fuel_economy_mpg
    };
    let mut out = std::io::stdout().lock();
    let t = Instant::now();
    let o = d.optimum(&vehicle.chassis, &cycle, grid, None)?;
    let seconds = t.elapsed().as_secs_f64();
    let best = mpg(o.fuel_kg, o.distance_m);
    writeln!(
        out,
        "evsim optimum · {} on {} (dynamic programming: {} SOC nodes from {:.3} to {:.3}, {} engine levels; {seconds:.2} s)",
        vehicle.name, cycle.name, grid.nodes, grid.low, grid.high, evsim::powertrain::two_motor::optimum::LEVELS
    )?;
    writeln!(
        out,
        "  {:<36} {best:>7.2} mpg  (fuel {:.4} kg, SOC {:.4} → {:.4}, {} starts)",
        "optimum, no net change", o.fuel_kg, o.soc_initial, o.soc_final, o.engine_starts
    )?;
    let spec = evsim::RunSpec::backward();
    let mut free = args.set.clone();
    free.push("hybrid.engine_min_on_s=0".to_string());
    for (name, set) in [("ecms", &args.set), ("ecms, no minimum on-time", &free)] {
        let v = load_vehicle(&args.vehicle, set, false)?;
        let s = evsim::run(&v, &cycle, &spec)?.summary;
        let corrected = s.test_fuel_economy().map_or(f64::NAN, |f| f.0);
        writeln!(
            out,
            "  {:<36} {corrected:>7.2} mpg  ({:+.1} % fuel against the optimum)",
            format!("{name}, J1711-corrected"),
            100.0 * (best / corrected - 1.0)
        )?;
        // The optimum to the run's own final state of charge, against the run as run.
        let to = d.optimum(&vehicle.chassis, &cycle, grid, Some(s.soc_final))?;
        let (as_run, same) = (
            s.fuel.as_ref().map_or(f64::NAN, |f| f.fuel_economy_mpg),
            mpg(to.fuel_kg, to.distance_m),
        );
        writeln!(
            out,
            "  {:<36} {as_run:>7.2} mpg  ({:+.1} % fuel against the optimum to its SOC {:.4}: {same:.2} mpg)",
            format!("{name}, as run"),
            100.0 * (same / as_run - 1.0),
            s.soc_final
        )?;
    }
    Ok(())
}
