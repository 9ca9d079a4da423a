//! A hybrid's charge-sustaining result as SAE J1711 reports it: a run whose pack's net energy
//! change is within 1 % of its fuel's energy stands as it is; one outside is run again from
//! the state of charge its first run ended at (where its controller holds the pack, so the
//! second run's change is small, and often of the other sign), and the fuel consumption is read
//! at no change off the straight line through the two runs (J1711's regression, with two
//! points).

use super::api::{run_uncorrected, Record, Run, RunSpec};
use super::PreparedCycle;
use crate::error::Result;
use crate::powertrain::parallel::results::ChargeCorrection;
use crate::vehicle::Vehicle;

/// Fills `run`'s hybrid summary's correction (nothing for another powertrain).
pub(crate) fn correct(
    vehicle: &Vehicle,
    cycle: &PreparedCycle,
    spec: &RunSpec,
    run: &mut Run,
) -> Result<()> {
    let s = &run.summary;
    let (Some(h), Some(f)) = (&s.hybrid, &s.fuel) else {
        return Ok(());
    };
    let (mpg, co2, net) = (f.fuel_economy_mpg, f.co2_g_per_mi, h.battery_net_wh);
    let correction = if h.charge_sustaining {
        ChargeCorrection::within_tolerance(mpg, co2)
    } else {
        let mut second = vehicle.clone();
        let Some(pack) = vehicle.powertrain.battery() else {
            return Ok(());
        };
        let soc2 = s.soc_final.clamp(pack.soc_min, pack.soc_max);
        if !second.powertrain.set_soc_initial(soc2) {
            return Ok(());
        }
        let spec2 = RunSpec {
            record: Record::Summary,
            ..*spec
        };
        let r2 = run_uncorrected(&second, cycle, &spec2)?.summary;
        let (Some(h2), Some(f2)) = (&r2.hybrid, &r2.fuel) else {
            return Ok(());
        };
        match ChargeCorrection::regression(
            (mpg, co2, net),
            (soc2, f2.fuel_economy_mpg, h2.battery_net_wh),
        ) {
            Some(c) => c,
            None => ChargeCorrection::within_tolerance(mpg, co2),
        }
    };
    if let Some(h) = run.summary.hybrid.as_mut() {
        h.correction = Some(correction);
    }
    Ok(())
}
