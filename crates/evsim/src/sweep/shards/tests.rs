//! The slice marker's text and the shards' merge.

use super::merge::check_cases;
use super::*;

#[test]
fn a_marker_reads_back_as_written() {
    let m = Marker {
        design: "fnv1a64:0123".into(),
        total: 10_000,
        shard: (2, 4),
        start: 2500,
        end: 5000,
    };
    assert_eq!(Marker::parse(&m.line()), Some(m.clone()));
    assert_eq!(
        m.line(),
        "evsim-sweep design=fnv1a64:0123 total=10000 shard=2/4 start=2500 end=5000"
    );
    assert_eq!(Marker::parse("not a marker"), None);
}

#[test]
fn shards_are_parsed_and_checked() {
    assert_eq!(parse_shard("3/16").unwrap(), (3, 16));
    for bad in ["0/4", "5/4", "3", "a/b", "1/0"] {
        assert!(parse_shard(bad).is_err(), "{bad}");
    }
}

#[test]
fn missing_and_duplicated_cases_are_named() {
    let out = Path::new("all.csv");
    assert!(check_cases(out, &[0, 1, 2], 3).is_ok());
    let e = check_cases(out, &[0, 1, 1, 2], 3).unwrap_err().to_string();
    assert!(e.contains("1 case(s) appear twice, e.g. case 1"), "{e}");
    let e = check_cases(out, &[0, 2], 4).unwrap_err().to_string();
    assert!(e.contains("2 of 4 cases are missing, e.g. [1, 3]"), "{e}");
}
