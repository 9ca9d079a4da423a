//! Speed cycles: the built-ins against the reference statistics of `/work/shared/DATA.md`
//! (copied below), NEDC segments summed by hand from its definition, and the CSV reader.

use evsim::cycle::{builtin, builtin_names, resolve_cycle, CycleStats, SpeedCycle};

/// DATA.md's reference table: name, duration s, distance km, max km/h, mean km/h.
const REFERENCE: [(&str, f64, f64, f64, f64); 6] = [
    ("udds", 1369.0, 11.99, 91.2, 31.5),
    ("hwfet", 765.0, 16.51, 96.4, 77.7),
    ("us06", 600.0, 12.89, 129.2, 77.3),
    ("nedc", 1180.0, 11.01, 120.0, 33.6),
    ("wltc3b", 1800.0, 23.27, 131.3, 46.5),
    ("wltc3a", 1800.0, 23.19, 131.3, 46.4),
];

/// DATA.md's WLTC 3b phases: name, duration s, distance km.
const WLTC3B_PHASES: [(&str, f64, f64); 4] = [
    ("wltc3b-low", 589.0, 3.095),
    ("wltc3b-medium", 433.0, 4.756),
    ("wltc3b-high", 455.0, 7.162),
    ("wltc3b-extra-high", 323.0, 8.254),
];

fn stats(name: &str) -> CycleStats {
    builtin(name)
        .unwrap_or_else(|| panic!("no built-in `{name}`"))
        .stats()
}

fn round1(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

fn assert_km(name: &str, distance_m: f64, reference_km: f64) {
    let rel = (distance_m / 1000.0 - reference_km).abs() / reference_km;
    assert!(rel < 1e-3, "{name}: {distance_m} m vs {reference_km} km");
}

#[test]
fn builtins_match_the_reference_table() {
    for (name, duration, km, max_kmh, mean_kmh) in REFERENCE {
        let s = stats(name);
        eprintln!(
            "{name:18} {:6} s {:9.4} km max {:8.3} km/h mean {:7.3} km/h idle {:.3} \
             a {:.3} / {:.3} m/s²",
            s.duration_s,
            s.distance_m / 1000.0,
            s.max_speed_mps * 3.6,
            s.mean_speed_mps * 3.6,
            s.idle_fraction,
            s.max_acceleration_mps2,
            s.max_deceleration_mps2
        );
        assert_eq!(s.duration_s, duration, "{name}");
        assert_km(name, s.distance_m, km);
        assert_eq!(round1(s.max_speed_mps * 3.6), max_kmh, "{name}: max speed");
        assert_eq!(
            round1(s.mean_speed_mps * 3.6),
            mean_kmh,
            "{name}: mean speed"
        );
        assert!((s.mean_speed_mps - s.distance_m / s.duration_s).abs() < 1e-12);
    }
}

#[test]
fn wltc_phases_match_the_reference_and_add_up() {
    for (name, duration, km) in WLTC3B_PHASES {
        let s = stats(name);
        assert_eq!(s.duration_s, duration, "{name}");
        assert_km(name, s.distance_m, km);
    }
    for class in ["wltc3b", "wltc3a"] {
        let whole = stats(class);
        let phases: Vec<CycleStats> = ["low", "medium", "high", "extra-high"]
            .iter()
            .map(|p| stats(&format!("{class}-{p}")))
            .collect();
        let duration: f64 = phases.iter().map(|s| s.duration_s).sum();
        let distance: f64 = phases.iter().map(|s| s.distance_m).sum();
        assert_eq!(duration, whole.duration_s, "{class}");
        assert!(
            (distance - whole.distance_m).abs() < 1e-9 * whole.distance_m,
            "{class}"
        );
        let max = phases.iter().map(|s| s.max_speed_mps).fold(0.0, f64::max);
        assert_eq!(max, whole.max_speed_mps, "{class}");
    }
    // GTR 15: classes 3a and 3b share the low and extra-high phases and differ in the others.
    assert_eq!(
        builtin("wltc3a-low").unwrap().speed_mps(),
        builtin("wltc3b-low").unwrap().speed_mps()
    );
    assert_eq!(
        builtin("wltc3a-extra-high").unwrap().speed_mps(),
        builtin("wltc3b-extra-high").unwrap().speed_mps()
    );
    assert_ne!(stats("wltc3a-medium"), stats("wltc3b-medium"));
}

#[test]
fn ftp75_is_udds_then_its_first_505_s() {
    let s = stats("ftp75");
    assert_eq!(s.duration_s, 1874.0);
    assert_km("ftp75", s.distance_m, 17.77);
    let (ftp, udds) = (builtin("ftp75").unwrap(), builtin("udds").unwrap());
    assert_eq!(ftp.len(), 1370 + 505);
    assert_eq!(&ftp.speed_mps()[..1370], udds.speed_mps());
    assert_eq!(&ftp.speed_mps()[1369..], &udds.speed_mps()[..506]);
}

#[test]
fn nedc_segments_by_hand() {
    // From the definition: ECE-15 = Σ mean speed × seconds over its rows = 3652.5 km/h·s
    // (30 + 120 + 25 + 15, then 37.5 + 30 + 117.5 + 768 + 168 + 15, then 37.5 + 30 + 225 + 70
    // + 340 + 600 + 340 + 455 + 67 + 147 + 15), in 195 s; EUDC = 25037.5 km/h·s in 400 s.
    let ece_m = 3652.5 / 3.6; // 1014.583 m
    let eudc_m = 25037.5 / 3.6; // 6954.861 m
    let nedc = builtin("nedc").unwrap();
    for k in 0..4 {
        let t0 = 195.0 * k as f64;
        let ece = nedc.slice("ece", t0, t0 + 195.0);
        let s = ece.stats();
        assert_eq!(s.duration_s, 195.0);
        assert!((s.distance_m - ece_m).abs() < 1e-9, "{}", s.distance_m);
        assert!((s.max_speed_mps * 3.6 - 50.0).abs() < 1e-12);
        // Below 0.1 m/s = 0.36 km/h: the idles (11 + 21 + 21 + 7 s), plus the ends of the ramps
        // from rest (0 → 15 km/h in 4 s, twice in 5 s) and to rest (10 → 0 in 3 s, three
        // times): 60 + 0.36/3.75 + 2 × 0.36/3 + 3 × 0.36/(10/3) = 60.66 s.
        assert!(
            (s.idle_fraction * 195.0 - 60.66).abs() < 1e-9,
            "{}",
            s.idle_fraction
        );
    }
    let eudc = nedc.slice("eudc", 780.0, 1180.0).stats();
    assert_eq!(eudc.duration_s, 400.0);
    assert!((eudc.distance_m - eudc_m).abs() < 1e-9);
    assert!((nedc.stats().distance_m - (4.0 * ece_m + eudc_m)).abs() < 1e-8);
    // Steepest rise: 0 → 15 km/h in 4 s (3.75 km/h/s; the next is 15 → 32 in 5 s, 3.4).
    // Steepest fall: the EUDC's 50 → 0 km/h in 10 s (5 km/h/s; the next are 80 → 50 in 8 s,
    // 3.75, and 10 → 0 in 3 s, 3.33).
    let s = nedc.stats();
    assert!((s.max_acceleration_mps2 - 15.0 / 3.6 / 4.0).abs() < 1e-12);
    assert!((s.max_deceleration_mps2 + 50.0 / 3.6 / 10.0).abs() < 1e-12);
}

fn read(text: &str) -> evsim::Result<SpeedCycle> {
    SpeedCycle::from_csv_bytes("c", "c.csv", text.as_bytes())
}

fn message(text: &str) -> String {
    read(text).unwrap_err().to_string()
}

#[test]
fn csv_units_are_converted() {
    let kmh = read("time_s,speed_kmh\n0,0\n1,36\n").unwrap();
    assert!((kmh.speed_mps()[1] - 10.0).abs() < 1e-12);
    // 60 mph = 60 × 1609.344 m / 3600 s = 26.8224 m/s.
    let mph = read("time_s,speed_mph\n0,0\n1,60\n").unwrap();
    assert!((mph.speed_mps()[1] - 26.8224).abs() < 1e-12);
    let mps = read("speed_mps,time_s,grade_pct\n0,0,2.5\n7.5,0.5,-4\n3,2,0\n").unwrap();
    assert_eq!(mps.speed_mps(), &[0.0, 7.5, 3.0]);
    assert_eq!(mps.time_s(), &[0.0, 0.5, 2.0]);
    assert!((mps.grade()[0] - 0.025).abs() < 1e-15 && (mps.grade()[1] + 0.04).abs() < 1e-15);
    assert_eq!(kmh.grade(), &[0.0, 0.0]);
    assert_eq!((kmh.name(), kmh.len(), kmh.is_empty()), ("c", 2, false));
    // 0 → 10 m/s over 1 s: 5 m.
    assert!((kmh.stats().distance_m - 5.0).abs() < 1e-12);
}

#[test]
fn csv_accepts_bom_crlf_and_comments() {
    let c = read("\u{feff}# source\r\ntime_s,speed_kmh\r\n# mid\r\n0,0\r\n1,3.6\r\n").unwrap();
    assert_eq!(c.time_s(), &[0.0, 1.0]);
    assert!((c.speed_mps()[1] - 1.0).abs() < 1e-15);
    let e = message("\u{feff}# source\r\ntime_s,speed_mps\r\n0,0\r\n1,abc\r\n");
    assert!(
        e.contains("c.csv: line 4, column `speed_mps`: found `abc`"),
        "{e}"
    );
}

#[test]
fn csv_errors_name_line_and_column() {
    let e = message("time_s,speed_kmh\n0,0\n1,-5\n");
    assert!(
        e.contains("c.csv: line 3, column `speed_kmh`: found -5 km/h"),
        "{e}"
    );
    // A comment between rows: the line count still follows the file.
    let e = message("time_s,speed_mph\n0,0\n# gap\n1,1\n1,2\n");
    assert!(
        e.contains("line 5, column `time_s`") && e.contains("does not increase"),
        "{e}"
    );
    let e = message("time_s,speed_kmh,grade_pct\n0,0,0\n1,1,150\n");
    assert!(e.contains("line 3, column `grade_pct`: found 150 %"), "{e}");
    let e = message("time_s,speed_kmh\n0,0\n1,nan\n");
    assert!(
        e.contains("line 3, column `speed_kmh`") && e.contains("finite"),
        "{e}"
    );
    let e = message("time_s,speed_kph\n0,0\n");
    assert!(
        e.contains("line 1, column `speed_kph`: unknown column"),
        "{e}"
    );
    assert!(e.contains("`speed_kmh`, `speed_mps` or `speed_mph`") && e.contains("grade_pct"));
    assert!(message("0,0\n1,5\n").contains("the file seems to have no header row"));
    let e = message("time_s,speed_kmh\n0,0\n1,2,5\n");
    assert!(
        e.contains("line 3") && e.contains("decimal separator"),
        "{e}"
    );
    let e = message("time_s,speed_kmh,speed_mps\n0,0,0\n");
    assert!(
        e.contains("column `speed_mps`: a second speed column"),
        "{e}"
    );
    let e = message("time_s,grade_pct\n0,0\n");
    assert!(
        e.contains("line 1") && e.contains("missing the speed column"),
        "{e}"
    );
    let e = message("speed_kmh\n0\n");
    assert!(e.contains("column `time_s`: missing column"), "{e}");
    let e = message("time_s,time_s,speed_kmh\n0,0,0\n");
    assert!(
        e.contains("column `time_s`: the column appears twice"),
        "{e}"
    );
    assert!(message("time_s,speed_kmh\n0,0\n").contains("at least 2"));
    assert!(message("").contains("empty"));
    assert!(message("time_s,speed_kmh\n0,0\n1,\u{0}\n").contains("not text"));
}

#[test]
fn files_and_resolution() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("my trip.csv");
    std::fs::write(&path, "time_s,speed_kmh\n0,0\n10,36\n20,0\n").unwrap();
    let c = SpeedCycle::from_csv_file(&path).unwrap();
    assert_eq!(c.name(), "my trip");
    assert!((c.stats().distance_m - 100.0).abs() < 1e-9);
    let by_path = resolve_cycle(path.to_str().unwrap()).unwrap();
    assert_eq!(by_path, c);
    assert_eq!(resolve_cycle("HWFET").unwrap(), builtin("hwfet").unwrap());
    let missing = dir.path().join("none.csv");
    let e = SpeedCycle::from_csv_file(&missing).unwrap_err();
    assert!(
        e.to_string().contains("cannot read") && e.is_input_error(),
        "{e}"
    );
    let e = resolve_cycle("wltc3c").unwrap_err();
    assert!(e.is_input_error());
    let e = e.to_string();
    assert!(
        e.contains("wltc3c") && e.contains("not a built-in cycle"),
        "{e}"
    );
    for name in builtin_names() {
        assert!(e.contains(name), "{e} lacks {name}");
    }
}

#[test]
fn the_name_list_is_the_documented_one() {
    let mut expected: Vec<String> = ["udds", "hwfet", "us06", "ftp75", "nedc", "wltc3b", "wltc3a"]
        .map(String::from)
        .to_vec();
    for class in ["wltc3b", "wltc3a"] {
        for p in ["low", "medium", "high", "extra-high"] {
            expected.push(format!("{class}-{p}"));
        }
    }
    let mut names: Vec<String> = builtin_names().iter().map(|n| n.to_string()).collect();
    names.sort_unstable();
    expected.sort_unstable();
    assert_eq!(names, expected);
}

#[test]
fn data_files_read_as_the_builtins() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/cycles");
    for name in ["udds", "hwfet", "us06", "wltc3b", "wltc3a"] {
        let c = SpeedCycle::from_csv_file(&dir.join(format!("{name}.csv"))).unwrap();
        assert_eq!(Some(c), builtin(name), "{name}");
    }
}

#[test]
fn new_names_the_point_or_line_and_column() {
    let bad = |first_line, v: Vec<f64>, g: Vec<f64>| {
        SpeedCycle::new("c", "f.csv", first_line, vec![0.0, 1.0, 2.0], v, g)
            .unwrap_err()
            .to_string()
    };
    let e = bad(0, vec![0.0, -1.0, 0.0], vec![]);
    assert!(
        e.contains("f.csv: key `speed_mps`: point 2: found -1 m/s"),
        "{e}"
    );
    let e = bad(5, vec![0.0, -1.0, 0.0], vec![]);
    assert!(e.contains("f.csv: line 6, column `speed_mps`"), "{e}");
    let e = bad(5, vec![0.0; 3], vec![0.0, 0.0, 1.5]);
    assert!(e.contains("line 7, column `grade_pct`: found 1.5"), "{e}");
    let e = bad(0, vec![0.0; 3], vec![0.0; 2]);
    assert!(e.contains("different lengths"), "{e}");
    let e = SpeedCycle::new("c", "o", 0, vec![0.0, 0.0], vec![0.0; 2], vec![]).unwrap_err();
    assert!(
        e.to_string().contains("point 2: time 0 does not increase"),
        "{e}"
    );
    assert!(SpeedCycle::new("c", "o", 0, vec![], vec![], vec![]).is_err());
}

fn assert_valid(c: &SpeedCycle) {
    assert!(c.len() >= 2);
    assert!(
        c.time_s().windows(2).all(|w| w[1] > w[0]),
        "{:?}",
        c.time_s()
    );
    assert!(c.speed_mps().iter().all(|v| v.is_finite() && *v >= 0.0));
    assert!(c.grade().iter().all(|g| g.is_finite() && g.abs() <= 1.0));
    assert_eq!((c.speed_mps().len(), c.grade().len()), (c.len(), c.len()));
}

proptest::proptest! {
    #[test]
    fn any_bytes_read_without_panic(bytes in proptest::collection::vec(proptest::num::u8::ANY, 0..200)) {
        let _ = SpeedCycle::from_csv_bytes("c", "c.csv", &bytes);
        let mut text = b"time_s,speed_kmh,grade_pct\n".to_vec();
        text.extend_from_slice(&bytes);
        if let Ok(c) = SpeedCycle::from_csv_bytes("c", "c.csv", &text) {
            assert_valid(&c);
        }
    }

    #[test]
    fn slices_and_joins_stay_valid(a in proptest::num::f64::ANY, b in proptest::num::f64::ANY,
                                   split in 0.0..1874.0f64) {
        let ftp = builtin("ftp75").unwrap();
        let s = ftp.slice("s", a, b);
        assert_valid(&s);
        assert_eq!(s.time_s()[0], 0.0);
        let (head, tail) = (ftp.slice("h", 0.0, split), ftp.slice("t", split, 1874.0));
        let joined = SpeedCycle::concat("j", &[&head, &tail, &s]);
        assert_valid(&joined);
        let whole = SpeedCycle::concat("w", &[&head, &tail]).stats();
        assert!((whole.distance_m - ftp.stats().distance_m).abs() < 1e-6);
        assert!((whole.duration_s - 1874.0).abs() < 1e-9);
    }
}

#[test]
fn the_built_in_cycles_are_plausible_and_a_rocket_sled_is_not() {
    for name in evsim::cycle::builtin_names() {
        let c = evsim::cycle::builtin(name).unwrap();
        assert!(c.implausible().is_empty(), "{name}: {:?}", c.implausible());
    }
    // 1,000 km/h in 10 s: 27.8 m/s² rising, the same falling.
    let text = "time_s,speed_kmh\n0,0\n10,1000\n20,0\n";
    let c = evsim::cycle::SpeedCycle::from_csv_bytes("sled", "sled.csv", text.as_bytes()).unwrap();
    let found = c.implausible();
    assert_eq!(found.len(), 3, "{found:?}");
    assert!(found[0].contains("1000 km/h") && found[0].contains("0 to 300 km/h"));
    assert!(
        found[1].contains("27.7") && found[2].contains("-27.7"),
        "{found:?}"
    );
}
