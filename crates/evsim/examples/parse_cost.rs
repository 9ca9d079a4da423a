//! How long building a vehicle from its file takes (what a sweep pays per case if it rebuilds).
use evsim::Vehicle;
const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");
fn main() {
    let n = 2000;
    let t = std::time::Instant::now();
    for i in 0..n {
        let v =
            Vehicle::from_toml_str("m3", MODEL3, &[format!("body.mass_kg={}", 1500 + i)]).unwrap();
        std::hint::black_box(v);
    }
    println!(
        "from_toml_str with one override: {:.1} µs",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let table: toml::Table = toml::from_str(MODEL3).unwrap();
    let t = std::time::Instant::now();
    for _ in 0..n {
        std::hint::black_box(table.clone());
    }
    println!(
        "table clone: {:.1} µs",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
}
