//! Figures rendered to SVG and PNG, their ranges, ticks and decimation.

use super::*;

#[test]
fn decimation_keeps_spikes_and_ends() {
    let x: Vec<f64> = (0..10_000).map(f64::from).collect();
    let mut y = vec![0.0; 10_000];
    y[5_123] = 23.5;
    y[7_000] = -200.0;
    let d = decimate(&x, &y, 1.0, 100);
    assert!(d.len() <= 102);
    assert!(d.iter().any(|p| p == &(5_123.0, 23.5)));
    assert!(d.iter().any(|p| p == &(7_000.0, -200.0)));
    assert_eq!(d.first().unwrap().0, 0.0);
    assert_eq!(d.last().unwrap().0, 9_999.0);
    assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "x stays increasing");
}

/// The lowest row (largest y) holding a pixel within 14 of `rgb`, in a PNG.
fn lowest_row(png: &[u8], rgb: [u8; 3]) -> Option<usize> {
    let decoder = png::Decoder::new(std::io::Cursor::new(png));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let near = |p: &[u8]| p.iter().zip(rgb).all(|(&a, b)| a.abs_diff(b) <= 14);
    (0..info.height as usize).rev().find(|&r| {
        buf[r * info.line_size..(r + 1) * info.line_size]
            .chunks(3)
            .any(near)
    })
}

#[test]
fn png_lines_stay_within_their_data_at_sharp_corners() {
    // Noise from 0 to −20 over more points than the figure keeps: the kept minima and maxima
    // alternate, steep and close, as a real run's power does. A second line lies at the
    // noise's minimum; the wide pale first line may reach below it by half their widths'
    // difference and a pixel of rounding, not by a miter's spike.
    let x: Vec<f64> = (0..6000).map(f64::from).collect();
    let zig: Vec<f64> = (0..6000u64)
        .map(|i| {
            let u = (crate::sweep::design::splitmix64(i) >> 11) as f64 / (1u64 << 53) as f64;
            -20.0 * u
        })
        .collect();
    let lowest = zig.iter().copied().fold(f64::INFINITY, f64::min);
    let floor = vec![lowest; x.len()];
    let fig = Figure {
        name: "zig".into(),
        title: "corners".into(),
        x_label: "t".into(),
        x: &x,
        panels: vec![Panel::new(
            "y",
            vec![Series::new("", &zig, 1.0), Series::new("", &floor, 1.0)],
        )],
    };
    let p = pale(PALETTE[0]);
    let pale_rgb = [p.0, p.1, p.2];
    let red = [214, 39, 40];
    let brush = to_png(&fig).unwrap();
    let (a, b) = (
        lowest_row(&brush, pale_rgb).unwrap(),
        lowest_row(&brush, red).unwrap(),
    );
    assert!(
        a <= b + 3,
        "the pale line reaches row {a}, the line at its minimum row {b}"
    );
    // Stroked as one polyline, plotters' raster joins spike past the data.
    let stroke = to_png_with(&fig, Pen::Stroke).unwrap();
    let (a, b) = (
        lowest_row(&stroke, pale_rgb).unwrap(),
        lowest_row(&stroke, red).unwrap(),
    );
    assert!(a > b + 3, "no spike to guard against: {a} against {b}");
}

#[test]
fn long_titles_get_a_smaller_font_that_fits() {
    register_font();
    let mut svg = String::new();
    let root = SVGBackend::with_string(&mut svg, (1000, 300)).into_drawing_area();
    let fit = |t: &str| super::super::charts::fitted_title_size(&root, t, 30, 950).unwrap();
    assert_eq!(fit("Speed: a car on udds"), 30);
    let long = "DC drive, forward: a vehicle whose name is long enough to run past the edge";
    let size = fit(long);
    let (w, _) = root
        .estimate_text_size(long, &TextStyle::from((FAMILY, size).into_font()))
        .unwrap();
    let (w30, _) = root
        .estimate_text_size(long, &TextStyle::from((FAMILY, 30).into_font()))
        .unwrap();
    assert!(
        size < 30 && w <= 950 && w30 > 950,
        "{size}: {w} px (at 30: {w30} px)"
    );
}

#[test]
fn tick_labels_are_short() {
    assert_eq!(tick_label(10.0), "10");
    assert_eq!(tick_label(0.30000000000000004), "0.3");
    assert_eq!(tick_label(-0.0), "0");
    assert_eq!(tick_label(-2.5), "−2.5");
}

#[test]
fn ranges_are_never_empty() {
    assert_eq!(padded_range([2.0, 2.0].into_iter(), 0.1), (1.0, 3.0));
    assert_eq!(padded_range([f64::NAN].into_iter(), 0.1), (0.0, 1.0));
    let (lo, hi) = padded_range([0.0, 10.0].into_iter(), 0.1);
    assert!((lo + 1.0).abs() < 1e-12 && (hi - 11.0).abs() < 1e-12);
}

#[test]
fn renders_svg_and_png_with_text() {
    let x = [0.0, 1.0, 2.0];
    let y = [0.0, 5.0, -1.0];
    let fig = Figure {
        name: "t".into(),
        title: "Title Here".into(),
        x_label: "time (s)".into(),
        x: &x,
        panels: vec![Panel {
            y_label: "speed (rad/s)".into(),
            series: vec![Series {
                label: "ω".into(),
                values: &y,
                scale: 1.0,
            }],
            x_window: None,
        }],
    };
    let svg = fig.to_svg().unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Title Here") && svg.contains("speed (rad/s)"));
    let png = fig.to_png().unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // Text was rasterised: the title band holds dark pixels (it would be blank without a font).
    let decoder = png::Decoder::new(std::io::Cursor::new(&png));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let row = info.line_size;
    let dark = buf[..row * 40]
        .chunks(3)
        .filter(|p| p[0] < 100 && p[1] < 100 && p[2] < 100)
        .count();
    assert!(dark > 50, "title text drawn ({dark} dark pixels)");
}
