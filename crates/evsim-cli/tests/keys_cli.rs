//! `evsim keys` and `evsim new`: the key list in the terminal and as Markdown, and templates
//! that run as written, one after the other as a new user would use them.

mod common;

use common::{stderr, summary, Sandbox};

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn templates_written_by_new_run_as_written() {
    let sb = Sandbox::new();
    for (kind, file) in [
        ("vehicle", "vehicle.toml"),
        ("drive", "drive.toml"),
        ("sweep", "sweep.toml"),
        ("scenario", "paper.toml"),
    ] {
        let o = sb.evsim(&["new", kind, "--out", file]);
        assert_eq!(o.status.code(), Some(0), "{kind}: {}", stderr(&o));
        assert_eq!(stdout(&o).trim(), format!("wrote {file}"));
    }
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        "vehicle.toml",
        "--cycle",
        "udds",
        "--no-plots",
        "-q",
        "--out",
        "v",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "the template warns: {}", stderr(&o));
    assert_eq!(summary(&sb.path("v"))["vehicle"], "My sedan");
    for (args, out) in [
        (&["run", "drive.toml"][..], "d"),
        (&["run", "paper.toml"][..], "p"),
    ] {
        let mut args = args.to_vec();
        args.extend(["--no-plots", "-q", "--out", out]);
        let o = sb.evsim(&args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    }
    let o = sb.evsim(&["sweep", "sweep.toml", "-q", "--out", "s"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let rows = std::fs::read_to_string(sb.path("s/results.csv")).unwrap();
    assert_eq!(rows.lines().count(), 1 + 6);
    // Standard output without --out; an existing file is kept unless --force.
    let o = sb.evsim(&["new", "vehicle"]);
    assert!(stdout(&o).contains("mass_kg = 1927.8"));
    let o = sb.evsim(&["new", "vehicle", "--out", "vehicle.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("vehicle.toml: exists; --force overwrites it"),
        "{}",
        stderr(&o)
    );
    let o = sb.evsim(&["new", "vehicle", "--out", "vehicle.toml", "--force", "-q"]);
    assert_eq!((o.status.code(), stdout(&o).as_str()), (Some(0), ""));
}

#[test]
fn keys_lists_each_kind_and_prints_the_keys_document() {
    let sb = Sandbox::new();
    let o = sb.evsim(&["keys", "vehicle"]);
    let text = stdout(&o);
    assert!(
        text.contains("body.mass_kg") && text.contains("typical: 300 to 40000 kg"),
        "{text}"
    );
    assert!(!text.contains("simulation.time_step_s"));
    let all = stdout(&sb.evsim(&["keys"]));
    for key in [
        "body.mass_kg",
        "controller.ki_per_v_s",
        "driver.kp_per_s",
        "parameter[].key",
    ] {
        assert!(all.contains(key), "{key}");
    }
    let md = stdout(&sb.evsim(&["keys", "--markdown"]));
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/keys.md"))
        .unwrap();
    assert_eq!(md, doc);
    let o = sb.evsim(&["keys", "car"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_summary_says_what_made_it() {
    // `inputs.resolved`, written out as a vehicle file, runs to the same figures: it is the
    // vehicle the run took, defaults and overrides included.
    let sb = Sandbox::new();
    let vehicle = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vehicles/chevrolet-bolt-ev-2017.toml"
    );
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        vehicle,
        "--cycle",
        "us06",
        "--set",
        "body.mass_kg=1800",
        "--no-plots",
        "-q",
        "--out",
        "a",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let a = summary(&sb.path("a"));
    let inputs = &a["inputs"];
    assert_eq!(inputs["overrides"][0], "body.mass_kg=1800");
    assert_eq!(inputs["resolved"]["body"]["mass_kg"], 1800.0);
    assert_eq!(inputs["mode"], "backward");
    assert_eq!(inputs["cycle"]["name"], "us06");
    assert_eq!(inputs["command"][1], "run");
    let resolved: toml::Table = serde_json::from_value(inputs["resolved"].clone()).unwrap();
    sb.write("resolved.toml", &toml::to_string(&resolved).unwrap());
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        "resolved.toml",
        "--cycle",
        "us06",
        "--no-plots",
        "-q",
        "--out",
        "b",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let b = summary(&sb.path("b"));
    for k in [
        "consumption_wh_per_km",
        "regen_energy_wh",
        "soc_final",
        "ledger",
    ] {
        assert_eq!(a[k], b[k], "{k}");
    }
    // The same cycle hashes alike from a file; another cycle does not.
    assert_eq!(
        a["inputs"]["cycle"]["data_hash"],
        b["inputs"]["cycle"]["data_hash"]
    );
    let o = sb.evsim(&[
        "run",
        "--vehicle",
        "resolved.toml",
        "--cycle",
        "udds",
        "--no-plots",
        "-q",
        "--out",
        "c",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert_ne!(
        summary(&sb.path("c"))["inputs"]["cycle"]["data_hash"],
        a["inputs"]["cycle"]["data_hash"]
    );
}
