//! How long building a vehicle takes: from its text, and from a parsed table as a sweep does
//! for each case.
use evsim::Vehicle;
const MODEL3: &str = include_str!("../../../vehicles/tesla-model-3-lr-awd-2022.toml");
fn main() {
    let n = 3000;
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
    let t = std::time::Instant::now();
    for _ in 0..n {
        std::hint::black_box(Vehicle::from_table("m3", table.clone()).unwrap());
    }
    println!(
        "from_table: {:.1} µs",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let t = std::time::Instant::now();
    for _ in 0..n {
        std::hint::black_box(evsim::components::map_motor::generic_map(
            211e3, 510.0, 1885.0,
        ));
    }
    println!(
        "generic map: {:.1} µs",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
}
