//! `evsim sweep`: the 10k example, shards that merge back into the whole, resume.

mod common;

use common::{stderr, Sandbox};

const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/sweep-10k.toml");
const VEHICLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../vehicles/tesla-model-3-lr-awd-2022.toml"
);

fn small(sb: &Sandbox) -> std::path::PathBuf {
    sb.write(
        "s.toml",
        &format!(
            "vehicle = \"{VEHICLE}\"\ncycles = [\"udds\", \"nedc\"]\n[design]\nsamples = 25\nseed = 4\n\
             [[parameter]]\nkey = \"body.mass_kg\"\nuniform = [1500, 2500]\n\
             [[parameter]]\nkey = \"aux.power_w\"\nvalues = [0, 500, 1000]\n"
        ),
    )
}

#[test]
fn the_10k_example_writes_one_row_per_case() {
    let sb = Sandbox::new();
    let o = sb.evsim(&["sweep", EXAMPLE, "--out", "big", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(sb.path("big/results.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 10_001, "one header row and 10,000 rows");
    assert!(lines[0].starts_with("case,cycle,body.mass_kg,road_load.c_n_per_mps2,distance_km"));
    // Every case ran (no error column filled) and closed its ledger.
    assert!(lines[1..].iter().all(|l| l.ends_with(',')));
    // Heavier and draggier costs more: the last case (2490 kg, C = 0.3985) against the first.
    let wh = |l: &str| l.split(',').nth(6).unwrap().parse::<f64>().unwrap();
    assert!(wh(lines[10_000]) > wh(lines[1]));
}

#[test]
fn shards_merge_into_the_whole_and_a_missing_shard_is_caught() {
    let sb = Sandbox::new();
    let file = small(&sb);
    let f = file.to_str().unwrap();
    assert!(sb
        .evsim(&["sweep", f, "--out", "whole", "-q"])
        .status
        .success());
    for i in 1..=3 {
        let o = sb.evsim(&[
            "sweep",
            f,
            "--out",
            "parts",
            "--shard",
            &format!("{i}/3"),
            "-q",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let parts: Vec<String> = (1..=3)
        .map(|i| format!("parts/results-shard-{i}-of-3.csv"))
        .collect();
    let mut args = vec!["sweep", "merge", "--out", "merged.csv"];
    args.extend(parts.iter().map(String::as_str));
    let o = sb.evsim(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let whole = std::fs::read_to_string(sb.path("whole/results.csv")).unwrap();
    assert_eq!(
        std::fs::read_to_string(sb.path("merged.csv")).unwrap(),
        whole
    );
    assert_eq!(whole.lines().count(), 1 + 2 * 25 * 3);
    // Two of three shards: the merge says cases are missing.
    let o = sb.evsim(&["sweep", "merge", "--out", "m2.csv", &parts[0], &parts[2]]);
    assert_ne!(o.status.code(), Some(0));
    assert!(stderr(&o).contains("missing"), "{}", stderr(&o));
    // The same shard twice: duplicates.
    let o = sb.evsim(&[
        "sweep", "merge", "--out", "m3.csv", &parts[0], &parts[0], &parts[1], &parts[2],
    ]);
    assert!(stderr(&o).contains("twice"), "{}", stderr(&o));
}

#[test]
fn an_interrupted_sweep_resumes_where_it_stopped() {
    let sb = Sandbox::new();
    let file = small(&sb);
    let f = file.to_str().unwrap();
    assert!(sb.evsim(&["sweep", f, "--out", "a", "-q"]).status.success());
    let full = std::fs::read_to_string(sb.path("a/results.csv")).unwrap();
    // Cut the file in the middle of a row, as a killed process would leave it.
    let cut = full.len() * 2 / 3 + 7;
    std::fs::write(sb.path("a/results.csv"), &full[..cut]).unwrap();
    let o = sb.evsim(&["sweep", f, "--out", "a", "--resume", "-q", "--chunk", "8"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(sb.path("a/results.csv")).unwrap(),
        full
    );
    // Resuming against another shard's file is refused.
    let o = sb.evsim(&["sweep", f, "--out", "a", "--resume", "--shard", "1/2", "-q"]);
    assert!(
        o.status.success(),
        "a shard writes its own file: {}",
        stderr(&o)
    );
    std::fs::copy(
        sb.path("a/results.csv"),
        sb.path("a/results-shard-2-of-2.csv"),
    )
    .unwrap();
    let o = sb.evsim(&["sweep", f, "--out", "a", "--resume", "--shard", "2/2", "-q"]);
    assert!(
        !o.status.success() && stderr(&o).contains("another sweep or shard"),
        "{}",
        stderr(&o)
    );
}
