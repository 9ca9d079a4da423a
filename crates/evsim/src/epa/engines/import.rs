//! From an engine configuration to a conventional vehicle file: the list's test weight, target
//! coastdown, displacement, rated power, transmission and gear count, axle and N/V ratios and
//! drive; a ratio set of the gear count ([`super::ratios`]); a technology from the fuel and the
//! specific power; the rest from the conventional drive's defaults. Hybrids, plug-in hybrids
//! and rows the model cannot take are listed with the reason.

use std::fmt::Write as _;

use super::list::EngineConfiguration;
use super::ratios;
use crate::cycle::builtin;
use crate::epa::import::{slug, wheel_energy, Status, HP_W, LBF_N, LB_KG, MPH_MPS};
use crate::epa::write::quoted;

/// Words in a model's name that mark a hybrid or a plug-in hybrid (upper case).
pub const HYBRID_WORDS: [&str; 12] = [
    "HYBRID", "PHEV", "FHEV", "PLUG-IN", "PLUG IN", "PRIUS", "PRIME", "INSIGHT", "ENERGI", "4XE",
    "RECHARGE", "TFSIE",
];

/// The FTP's share of the highway result at and above which a configuration reads as a hybrid
/// whatever its name: a conventional car's FTP composite is 55 to 85 % of its highway mpg (it
/// loses its braking and idles at rest), a hybrid's city result is at or above its highway.
pub const HYBRID_FTP_OVER_HIGHWAY: f64 = 0.95;

/// Models sold only as hybrids in 2022 whose names do not say so (make, model's first word):
/// Toyota's Sienna and Venza (hybrid only from 2021), Hyundai's Ioniq and Kia's Niro (their
/// engine versions are hybrids), Lexus's `h` models are caught by `lexus_hybrid`.
pub const HYBRID_MODELS: [(&str, &str); 4] = [
    ("TOYOTA", "SIENNA"),
    ("TOYOTA", "VENZA"),
    ("HYUNDAI", "IONIQ"),
    ("KIA", "NIRO"),
];

/// A Lexus whose model ends in `h` or `h+` after its number (ES 300h, NX 450h+): a hybrid.
fn lexus_hybrid(make: &str, model: &str) -> bool {
    make.eq_ignore_ascii_case("lexus")
        && model.split_whitespace().any(|w| {
            let w = w.trim_end_matches('+');
            w.len() > 1
                && w.ends_with(['h', 'H'])
                && w[..w.len() - 1].chars().all(|c| c.is_ascii_digit())
        })
}

/// Why a configuration is a hybrid, if it is one.
pub fn hybrid(c: &EngineConfiguration) -> Option<String> {
    let model = c.model.to_ascii_uppercase();
    let make = c.make.to_ascii_uppercase();
    if c.charge_depleting {
        return Some("a plug-in hybrid (it has charge-depleting tests)".into());
    }
    if let Some(w) = HYBRID_WORDS.iter().find(|w| model.contains(*w)) {
        return Some(format!("a hybrid (its model's name says {w})"));
    }
    let first = model.split_whitespace().next().unwrap_or("");
    if HYBRID_MODELS.iter().any(|(m, n)| *m == make && *n == first) || lexus_hybrid(&make, &c.model)
    {
        return Some("a hybrid (the model is sold only as one)".into());
    }
    None
}

/// The transmission kinds of the list's codes: A and SA (semi-automatic: an automatic with a
/// manual mode) automatics; AM and AMS automated manuals, which in 2022 are dual-clutch
/// gearboxes; M manual; CVT and SCV continuously variable. OT (other) is not taken.
pub fn transmission_kind(code: &str) -> Option<&'static str> {
    match code {
        "A" | "SA" => Some("automatic"),
        "AM" | "AMS" => Some("dual_clutch"),
        "M" => Some("manual"),
        "CVT" | "SCV" => Some("cvt"),
        _ => None,
    }
}

/// A gasoline engine's specific power above which it is taken to be turbocharged, kW/L: the
/// naturally aspirated 2022 engines of the list are at 45 to 65 (a 2.5 L Camry 61), the
/// turbocharged at 70 to 110; the few naturally aspirated sports engines above it (a 911 GT3's
/// 94) are rare.
pub const TURBO_KW_PER_L: f64 = 70.0;

/// Makes whose naturally aspirated engines run an Atkinson (late intake closing) cycle with a
/// high compression ratio: Toyota and Lexus (Dynamic Force engines, 13:1 to 14:1, Toyota 2017)
/// and Mazda (Skyactiv-G, 13:1, Mazda 2011).
pub const ATKINSON_MAKES: [&str; 3] = ["TOYOTA", "LEXUS", "MAZDA"];

/// The technology of a configuration, and why.
fn technology(c: &EngineConfiguration, kind: &str, kw_per_l: f64) -> (&'static str, String) {
    let make = c.make.to_ascii_uppercase();
    if kind == "diesel" {
        ("diesel", "a diesel (its test fuel)".into())
    } else if kw_per_l >= TURBO_KW_PER_L {
        (
            "turbo_direct_injection",
            format!("turbocharged: {kw_per_l:.0} kW/L, at least {TURBO_KW_PER_L}"),
        )
    } else if ATKINSON_MAKES.contains(&make.as_str()) {
        (
            "atkinson",
            format!("Atkinson cycle: a naturally aspirated {make} ({kw_per_l:.0} kW/L)"),
        )
    } else {
        (
            "direct_injection",
            format!("naturally aspirated ({kw_per_l:.0} kW/L), taken as direct injection"),
        )
    }
}

/// The rated speed taken for a technology where the list gives none, rpm: typical of 2022
/// engines (naturally aspirated gasoline 6,000 to 6,800, turbocharged 5,000 to 6,000, diesels
/// 3,500 to 4,200).
fn rated_speed_rpm(technology: &str) -> f64 {
    match technology {
        "diesel" => 3800.0,
        "turbo_direct_injection" => 5500.0,
        _ => 6200.0,
    }
}

/// The rolling radius taken for a car and for a truck, m (a 225/55R17 and a 265/70R17): it
/// sets the ratios' scale, not the engine's speed, which the N/V fixes.
pub const WHEEL_RADIUS_M: [f64; 2] = [0.33, 0.38];

/// The bounds of the highway test's positive wheel energy over its fuel's energy: a car's
/// engine and drive train give 15 to 38 % on the highway test; outside, the result is doubtful.
pub const HIGHWAY_WHEEL_TO_FUEL: (f64, f64) = (0.12, 0.40);

/// A configuration as imported.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineImported {
    /// The configuration as read.
    pub configuration: EngineConfiguration,
    /// The conventional drive's kind of gearbox (empty where none).
    pub transmission: String,
    /// What can be made of it.
    pub status: Status,
    /// What came from elsewhere than its own row.
    pub notes: Vec<String>,
    /// File name and text, unless unusable.
    pub file: Option<(String, String)>,
}

/// Imports every engine configuration.
pub fn import(configurations: &[EngineConfiguration]) -> Vec<EngineImported> {
    let hwfet = builtin("hwfet").expect("HWFET is built in");
    configurations
        .iter()
        .map(|c| import_one(c, &hwfet))
        .collect()
}

fn import_one(c: &EngineConfiguration, hwfet: &crate::cycle::SpeedCycle) -> EngineImported {
    let mut notes = Vec::new();
    let kind = transmission_kind(&c.transmission).unwrap_or("");
    let unusable = |why: String| EngineImported {
        configuration: c.clone(),
        transmission: kind.to_string(),
        status: Status::Unusable(why),
        notes: Vec::new(),
        file: None,
    };
    if let Some(why) = hybrid(c) {
        return unusable(format!("{why}: hybrids are not simulated yet"));
    }
    let Some(fuel) = c.fuel_kind() else {
        return unusable(format!(
            "the test fuel `{}` is not in the fuels table",
            c.fuel
        ));
    };
    if kind.is_empty() {
        return unusable(format!(
            "transmission type `{}` is not one the drive has",
            c.transmission
        ));
    }
    let (Some(ftp), Some(hwy)) = (
        c.ftp.mpg().or(c.ftp.derived.first().map(|t| t.0)),
        c.highway.mpg().or(c.highway.derived.first().map(|t| t.0)),
    ) else {
        return unusable("no FTP or no highway result".into());
    };
    let (Some(weight), Some(disp), Some(hp), Some(axle), Some(nv)) = (
        c.weight_lb.filter(|w| *w > 0.0),
        c.displacement_l.filter(|d| *d > 0.0),
        c.rated_hp.filter(|h| *h > 0.0),
        c.axle_ratio.filter(|a| *a > 0.0),
        c.nv_rpm_per_mph.filter(|v| *v > 0.0 && *v < 900.0),
    ) else {
        return unusable(
            "the test weight, displacement, rated power, axle ratio or N/V is missing".into(),
        );
    };
    let [Some(a), Some(b), Some(cc)] = c.target else {
        return unusable("a target coastdown coefficient is missing".into());
    };
    let gears = c.gears.unwrap_or(1.0).round() as usize;
    let truck = c.vehicle_type.eq_ignore_ascii_case("truck");
    let r = WHEEL_RADIUS_M[usize::from(truck)];
    // N/V = G_top · axle · 60 / (2π r) per mph (× 0.44704 m/s): the top gear's ratio.
    let top = nv * std::f64::consts::TAU * r / (60.0 * MPH_MPS * axle);
    let ratios: Vec<f64> = if kind == "cvt" {
        let scale = top / ratios::CVT_RANGE[1];
        notes.push(format!(
            "CVT range {:?} (Jatco CVT8) scaled to the N/V",
            ratios::CVT_RANGE
        ));
        ratios::CVT_RANGE.iter().map(|x| x * scale).collect()
    } else {
        let Some(set) = ratios::set(gears) else {
            return unusable(format!("no typical ratio set for {gears} gears"));
        };
        notes.push(format!("ratios of the {} scaled to the N/V", set.source));
        let scale = top / set.ratios[gears - 1];
        set.ratios.iter().map(|x| x * scale).collect()
    };
    let mass = weight * LB_KG;
    let abc = [
        a * LBF_N,
        b * LBF_N / MPH_MPS,
        cc * LBF_N / (MPH_MPS * MPH_MPS),
    ];
    let kw = hp * HP_W / 1e3;
    let (tech, why) = technology(c, fuel, kw / disp);
    notes.push(why);
    let status = status_of(c, mass, abc, hwy, fuel, hwfet, ftp);
    let name = format!("{} {} ({}, {})", c.make, c.model, c.model_year, c.fuel);
    let file = format!(
        "{}-{}-{}-{}.toml",
        slug(&format!("{} {}", c.make, c.model)),
        slug(&c.test_vehicle_id),
        slug(&c.configuration),
        fuel
    );
    let text = text(
        c,
        &name,
        [mass, r, kw, disp],
        abc,
        (kind, &ratios, tech, fuel),
        &notes,
        &status,
    );
    EngineImported {
        configuration: c.clone(),
        transmission: kind.to_string(),
        status,
        notes,
        file: Some((file, text)),
    }
}

/// Doubtful results: a cycle whose only results are derived by analysis, an FTP result a hybrid
/// gives, or a highway result whose wheel energy is a share of the fuel's energy no engine
/// gives.
fn status_of(
    c: &EngineConfiguration,
    mass: f64,
    abc: [f64; 3],
    hwy_mpg: f64,
    fuel: &str,
    hwfet: &crate::cycle::SpeedCycle,
    ftp: f64,
) -> Status {
    if c.ftp.mpg().is_none() || c.highway.mpg().is_none() {
        return Status::Suspect(
            "its FTP or highway result is derived by analysis, not measured".into(),
        );
    }
    if ftp >= HYBRID_FTP_OVER_HIGHWAY * hwy_mpg {
        return Status::Suspect(format!(
            "its FTP ({ftp} mpg) is at least {:.0} % of its highway result ({hwy_mpg} mpg), as a hybrid's is and a conventional car's is not",
            100.0 * HYBRID_FTP_OVER_HIGHWAY
        ));
    }
    let Some(f) = crate::powertrain::conventional::Fuel::named(fuel) else {
        return Status::Unusable(format!("the fuel `{fuel}` is not in the fuels table"));
    };
    let wh_per_gallon = f.density_kg_per_l
        * crate::powertrain::conventional::fuel::L_PER_US_GALLON
        * f.lower_heating_value_j_per_kg
        / 3600.0;
    let (pos, _) = wheel_energy(mass, abc, hwfet);
    let share = pos / (wh_per_gallon / hwy_mpg);
    if !(HIGHWAY_WHEEL_TO_FUEL.0..=HIGHWAY_WHEEL_TO_FUEL.1).contains(&share) {
        return Status::Suspect(format!(
            "the highway result's positive wheel energy ({pos:.0} Wh/mi) is {:.0} % of its fuel's, outside the {:.0} to {:.0} % an engine gives",
            100.0 * share,
            100.0 * HIGHWAY_WHEEL_TO_FUEL.0,
            100.0 * HIGHWAY_WHEEL_TO_FUEL.1
        ));
    }
    Status::Ok
}

/// The vehicle file's text.
fn text(
    c: &EngineConfiguration,
    name: &str,
    [mass, r, kw, disp]: [f64; 4],
    abc: [f64; 3],
    (kind, ratios, tech, fuel): (&str, &[f64], &str, &str),
    notes: &[String],
    status: &Status,
) -> String {
    let mut t = String::new();
    let w = &mut t;
    let _ = writeln!(
        w,
        "# {name}: imported from the EPA test car list, model year {}.",
        c.model_year
    );
    let _ = writeln!(w, "#");
    let _ = writeln!(
        w,
        "# Test: vehicle ID {}, configuration {}, from line {}; {}, {} {}.",
        c.test_vehicle_id, c.configuration, c.line, c.manufacturer, c.make, c.model
    );
    let _ = writeln!(w, "# Measured, unadjusted, on {}:", c.fuel);
    for (label, res) in [
        ("FTP", &c.ftp),
        ("highway", &c.highway),
        ("US06", &c.us06),
        ("20 °F FTP", &c.cold_ftp),
    ] {
        if !res.measured.is_empty() || !res.derived.is_empty() {
            let _ = writeln!(w, "#   {label}: {}", res.describe());
        }
    }
    let _ = writeln!(w, "# Status: {}.", status.text());
    let _ = writeln!(
        w,
        "# From the list: test weight {} lb; A = {}, B = {}, C = {} (lbf, mph); {} L, {} cylinders,",
        c.weight_lb.unwrap_or(0.0),
        c.target[0].unwrap_or(0.0),
        c.target[1].unwrap_or(0.0),
        c.target[2].unwrap_or(0.0),
        disp,
        c.cylinders.unwrap_or(0.0)
    );
    let _ = writeln!(
        w,
        "#   {} hp; transmission {} ({} gears, lockup {}); axle {}; N/V {}; {}.",
        c.rated_hp.unwrap_or(0.0),
        c.transmission,
        c.gears.unwrap_or(0.0),
        if c.lockup { "yes" } else { "no" },
        c.axle_ratio.unwrap_or(0.0),
        c.nv_rpm_per_mph.unwrap_or(0.0),
        c.drive
    );
    for n in notes {
        let _ = writeln!(w, "# Note: {n}.");
    }
    let _ = writeln!(
        w,
        "# Assumed (docs/engine-model.md, \"Imported engine vehicles\"): a rolling radius of {r} m, the"
    );
    let _ = writeln!(w, "# rated speed of the technology, the drive's defaults for the rest; none fitted to this car.");
    let _ = writeln!(w);
    let _ = writeln!(w, "powertrain = \"conventional\"");
    let _ = writeln!(w, "name = {}", quoted(name));
    let _ = writeln!(w);
    let awd = {
        let d = c.drive.to_ascii_lowercase();
        d.contains("all wheel") || d.contains("4-wheel") || d.contains("four wheel")
    };
    let front = c.drive.to_ascii_lowercase().contains("front");
    let _ = writeln!(w, "[body]");
    let _ = writeln!(w, "mass_kg = {mass:.3}");
    let _ = writeln!(
        w,
        "rotating_inertia_kg_m2 = 0.0   # the dynamometer's inertia is the test weight"
    );
    let share = if awd {
        1.0
    } else if front {
        0.6
    } else {
        0.45
    };
    let _ = writeln!(w, "driven_axle_weight_fraction = {share}");
    let _ = writeln!(w);
    let _ = writeln!(w, "[road_load]");
    let _ = writeln!(w, "a_n = {:.4}", abc[0]);
    let _ = writeln!(w, "b_n_per_mps = {:.6}", abc[1]);
    let _ = writeln!(w, "c_n_per_mps2 = {:.6}", abc[2]);
    let _ = writeln!(w);
    let _ = writeln!(w, "[driveline]");
    let _ = writeln!(w, "gear_ratio = {}", c.axle_ratio.unwrap_or(1.0));
    let _ = writeln!(w, "wheel_radius_m = {r}");
    let _ = writeln!(w, "efficiency = 0.98");
    let _ = writeln!(w);
    let _ = writeln!(w, "[engine]");
    let _ = writeln!(w, "displacement_l = {disp}");
    let _ = writeln!(w, "rated_power_kw = {kw:.2}");
    let _ = writeln!(w, "rated_speed_rpm = {}", rated_speed_rpm(tech));
    let _ = writeln!(w, "technology = \"{tech}\"");
    let _ = writeln!(w);
    let _ = writeln!(w, "[transmission]");
    let _ = writeln!(w, "kind = \"{kind}\"");
    let list: Vec<String> = ratios.iter().map(|x| format!("{x:.6}")).collect();
    let key = if kind == "cvt" {
        "ratio_range"
    } else {
        "ratios"
    };
    let _ = writeln!(w, "{key} = [{}]", list.join(", "));
    if !c.lockup && (kind == "automatic" || kind == "cvt") {
        let _ = writeln!(w, "lockup = false   # the list's Transmission Lockup? N");
    }
    let _ = writeln!(w);
    let _ = writeln!(w, "[fuel]");
    let _ = writeln!(w, "kind = \"{fuel}\"");
    let _ = writeln!(w);
    let _ = writeln!(w, "[brakes]");
    let _ = writeln!(
        w,
        "regen_max_fraction = 1.0   # the engine's drag first, the brakes the rest"
    );
    let _ = writeln!(w, "regen_zero_speed_kmh = 3.0");
    let _ = writeln!(w, "regen_full_speed_kmh = 12.0");
    let _ = writeln!(w);
    let _ = writeln!(w, "[aux]");
    let _ = writeln!(w, "power_w = 300.0");
    t
}
