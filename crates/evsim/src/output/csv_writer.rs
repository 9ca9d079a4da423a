//! Time series as CSV: a header of unit-named columns, one row per recorded instant.

use std::io::Write;

use super::PaperHistory;

/// Writes a paper-model history as CSV (numeric columns, then `quadrant`).
pub fn write_paper_csv<W: Write>(history: &PaperHistory, mut out: W) -> std::io::Result<()> {
    let columns = history.columns();
    let header: Vec<&str> = columns.iter().map(|c| c.0).chain(["quadrant"]).collect();
    writeln!(out, "{}", header.join(","))?;
    let mut line = String::with_capacity(256);
    for i in 0..history.len() {
        line.clear();
        for (_, values) in &columns {
            use std::fmt::Write as _;
            let _ = write!(line, "{},", values[i]);
        }
        line.push_str(&history.quadrant[i].to_string());
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    out.flush()
}

/// Writes named columns of equal length as CSV.
pub fn write_columns_csv<W: Write>(columns: &[(&str, &[f64])], mut out: W) -> std::io::Result<()> {
    let header: Vec<&str> = columns.iter().map(|c| c.0).collect();
    writeln!(out, "{}", header.join(","))?;
    let rows = columns.iter().map(|c| c.1.len()).min().unwrap_or(0);
    let mut line = String::with_capacity(256);
    for i in 0..rows {
        line.clear();
        for (k, (_, values)) in columns.iter().enumerate() {
            use std::fmt::Write as _;
            if k > 0 {
                line.push(',');
            }
            let _ = write!(line, "{}", values[i]);
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::paper::PaperSample;

    #[test]
    fn header_and_rows() {
        let mut h = PaperHistory::default();
        h.push(&PaperSample {
            time_s: 0.5,
            speed_rad_s: 10.0,
            torque_nm: -2.0,
            motor_voltage_v: 30.0,
            motor_current_a: -1.0,
            battery_voltage_v: 200.0,
            battery_current_a: -0.15,
            battery_error_v: 0.25,
            gain: 0.15,
        });
        let mut out = Vec::new();
        write_paper_csv(&h, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "time_s,speed_rad_s,torque_nm,road_power_w,motor_voltage_v,motor_current_a,motor_power_w,\
             battery_voltage_v,battery_current_a,battery_power_w,battery_error_v,gain,quadrant"
        );
        assert_eq!(
            lines.next().unwrap(),
            "0.5,10,-2,-20,30,-1,-30,200,-0.15,-30,0.25,0.15,4"
        );
    }
}
