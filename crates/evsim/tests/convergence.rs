//! Step-halving convergence of the quantities that depend on the time step: the P-I integral
//! term and the battery's resistive loss (both by the trapezoidal rule, second order).

use evsim::{run_paper, PaperModel, RunOptions, Scenario};

fn quantities(model: &PaperModel, dt: f64) -> [f64; 2] {
    let m = PaperModel {
        time_step_s: dt,
        ..model.clone()
    };
    let run = run_paper(&m, RunOptions { save_interval: 0 }, "convergence").unwrap();
    [
        run.final_controller.integral,
        run.summary.ledger.battery_resistive_loss_wh,
    ]
}

/// Observed orders from successive differences: with q(h) = q* + C·hᵖ,
/// (q(4h) − q(2h)) / (q(2h) − q(h)) = 2ᵖ.
fn observed_orders(model: &PaperModel, steps: &[f64]) -> Vec<[f64; 2]> {
    let q: Vec<[f64; 2]> = steps.iter().map(|&dt| quantities(model, dt)).collect();
    q.windows(3)
        .map(|w| [0, 1].map(|k| ((w[0][k] - w[1][k]) / (w[1][k] - w[2][k])).abs().log2()))
        .collect()
}

#[test]
fn paper_scenario_converges_at_second_order() {
    let s = Scenario::paper().unwrap();
    let orders = observed_orders(&s.model, &[2e-3, 1e-3, 5e-4, 2.5e-4]);
    eprintln!("observed orders: {orders:?}");
    for o in &orders {
        for (k, p) in o.iter().enumerate() {
            assert!(
                (1.7..2.3).contains(p),
                "quantity {k}: observed order {p} ({orders:?})"
            );
        }
    }
}
