//! The study's HTML page (`commands::study::html`) on synthetic tables whose levels and
//! probabilities are known: one SVG per expected plot, the level map's cells and the plotted
//! points where the data put them, the probabilities as built in, nothing non-finite, nothing
//! external.

use dynstab::aero::DERIVATIVE_NAMES;
use dynstab::aircraft::{AircraftClass, FlightPhase};
use dynstab::commands::study::html::{
    BOUNDARY_COLOURS, LEVEL_COLOURS, MODES, PageInfo, figure_names, page,
};
use dynstab::commands::study::table::{Column, StudyTable, Values};
use dynstab::flying_qualities::{self as fq, Level};

/// One oscillatory mode of a synthetic case.
#[derive(Clone, Copy)]
struct Osc {
    wn: f64,
    zeta: f64,
    level: Level,
}

/// A synthetic case: parameter values, and the modes (`None` for a failed case).
struct Case {
    params: Vec<f64>,
    modes: Option<[Option<Osc>; 3]>,
}

const CLASS: AircraftClass = AircraftClass::I;
const CATEGORY: FlightPhase = FlightPhase::B;

/// Short period and phugoid at Level 1 (ζ in 0.3–2.0 and ≥ 0.04), the Dutch roll from ζ and
/// ωn by the library's Table VI levels.
fn modes_of(zeta_sp: f64, wn_dr: f64, zeta_dr: f64) -> [Option<Osc>; 3] {
    let sp_level = fq::level_of(zeta_sp, &fq::short_period_damping_limits(CATEGORY));
    assert_eq!(sp_level, Level::One);
    [
        Some(Osc {
            wn: 4.0,
            zeta: zeta_sp,
            level: sp_level,
        }),
        Some(Osc {
            wn: 0.2,
            zeta: 0.08,
            level: fq::level_of(0.08, &fq::phugoid_damping_limits()),
        }),
        Some(Osc {
            wn: wn_dr,
            zeta: zeta_dr,
            level: fq::dutch_roll_qualities(wn_dr, zeta_dr, None, CLASS, CATEGORY).level,
        }),
    ]
}

fn column(name: &str, unit: &str, values: Values) -> Column {
    Column {
        name: name.into(),
        unit: unit.into(),
        values,
    }
}

/// A study table with every column of the conventions (trim and derivatives filled with
/// plausible numbers; roll at τ = 0.5 s and a stable spiral, both Level 1; no roll-spiral).
/// `only_dutch_roll` leaves the other modes' columns out.
fn table(parameters: &[(&str, &str)], cases: &[Case], only_dutch_roll: bool) -> StudyTable {
    let n = cases.len();
    let ok = |c: &Case| c.modes.is_some();
    let mut columns = vec![column(
        "case",
        "",
        Values::Integer((0..n as i64).map(Some).collect()),
    )];
    for (j, (name, unit)) in parameters.iter().enumerate() {
        columns.push(column(
            name,
            unit,
            Values::Real(cases.iter().map(|c| Some(c.params[j])).collect()),
        ));
    }
    let text = |f: &dyn Fn(&Case) -> String| Values::Text(cases.iter().map(f).collect());
    columns.push(column(
        "status",
        "",
        text(&|c| if ok(c) { "ok" } else { "error" }.into()),
    ));
    columns.push(column(
        "error",
        "",
        text(&|c| {
            if ok(c) {
                String::new()
            } else {
                format!("trim: no solution at {:?} <α > 30°>, \"stalled\"", c.params)
            }
        }),
    ));
    columns.push(column(
        "warnings",
        "",
        text(&|c| {
            if c.params[0] > 9.0 {
                "lattice: 2 panels per chord is coarse".into()
            } else {
                String::new()
            }
        }),
    ));
    let real = |f: &dyn Fn(&Case) -> Option<f64>| Values::Real(cases.iter().map(f).collect());
    for (name, unit) in [
        ("alpha_rad", "rad"),
        ("elevator_rad", "rad"),
        ("theta_rad", "rad"),
        ("thrust_N", "N"),
        ("lift_coefficient", "-"),
        ("drag_coefficient", "-"),
        ("speed_m_s", "m/s"),
    ] {
        columns.push(column(
            &format!("trim.{name}"),
            unit,
            real(&|c| ok(c).then_some(0.05)),
        ));
    }
    for name in DERIVATIVE_NAMES {
        columns.push(column(
            &format!("aero.{name}"),
            "1/rad",
            real(&|c| ok(c).then_some(-0.1)),
        ));
    }
    for (mode, _) in MODES.iter() {
        if only_dutch_roll && *mode != "dutch_roll" {
            continue;
        }
        let osc = |c: &Case| -> Option<Osc> {
            let slot = match *mode {
                "short_period" => 0,
                "phugoid" => 1,
                "dutch_roll" => 2,
                _ => return None,
            };
            c.modes.and_then(|ms| ms[slot])
        };
        // Roll: τ = 0.5 s; spiral: a stable root at −0.02/s; roll-spiral: absent.
        let real_root = |c: &Case| -> Option<f64> {
            let root = match *mode {
                "roll" => -2.0,
                "spiral" => -0.02,
                _ => return None,
            };
            ok(c).then_some(root)
        };
        let re = |c: &Case| osc(c).map(|o| -o.zeta * o.wn).or_else(|| real_root(c));
        columns.push(column(&format!("{mode}.real_per_s"), "1/s", real(&re)));
        columns.push(column(
            &format!("{mode}.imag_rad_s"),
            "rad/s",
            real(&|c| {
                osc(c)
                    .map(|o| o.wn * (1.0 - o.zeta * o.zeta).sqrt())
                    .or_else(|| real_root(c).map(|_| 0.0))
            }),
        ));
        columns.push(column(
            &format!("{mode}.omega_n_rad_s"),
            "rad/s",
            real(&|c| osc(c).map(|o| o.wn)),
        ));
        columns.push(column(
            &format!("{mode}.zeta"),
            "-",
            real(&|c| osc(c).map(|o| o.zeta)),
        ));
        columns.push(column(
            &format!("{mode}.time_constant_s"),
            "s",
            real(&|c| re(c).map(|r| -1.0 / r)),
        ));
        columns.push(column(
            &format!("{mode}.time_to_double_s"),
            "s",
            real(&|_| None),
        ));
        let level = |c: &Case| -> Option<i64> {
            let l = match osc(c) {
                Some(o) => o.level,
                None => match *mode {
                    "roll" => fq::roll_qualities(Some(0.5), CLASS, CATEGORY).level,
                    "spiral" => fq::spiral_qualities(None, CLASS, CATEGORY).level,
                    _ => return None,
                },
            };
            ok(c).then_some(i64::from(l.number()))
        };
        columns.push(column(
            &format!("{mode}.level"),
            "",
            Values::Integer(cases.iter().map(level).collect()),
        ));
    }
    // The worst level over the modes present.
    let worst: Vec<Option<i64>> = (0..n)
        .map(|i| {
            columns
                .iter()
                .filter(|c| c.name.ends_with(".level"))
                .filter_map(|c| match &c.values {
                    Values::Integer(v) => v[i],
                    _ => None,
                })
                .max()
        })
        .collect();
    columns.push(column("worst_level", "", Values::Integer(worst)));
    StudyTable { columns }
}

fn info(method: &str, parameters: &[(&str, &str)], fq: bool) -> PageInfo {
    PageInfo {
        title: "V-tail <study> & co".into(),
        parameters: parameters.iter().map(|p| p.0.to_string()).collect(),
        method: method.into(),
        class: fq.then_some(CLASS),
        category: fq.then_some(CATEGORY),
        samples_note: "synthetic cases".into(),
    }
}

/// Writes the page to `$DYNSTAB_STUDY_HTML_DIR/NAME.html` when that variable is set (to look
/// at the pages the tests check).
fn keep(html: &str, name: &str) {
    if let Some(dir) = std::env::var_os("DYNSTAB_STUDY_HTML_DIR") {
        std::fs::write(
            std::path::Path::new(&dir).join(format!("{name}.html")),
            html,
        )
        .unwrap();
    }
}

/// The inline SVG of the figure `name`.
fn svg<'h>(html: &'h str, name: &str) -> &'h str {
    let start = html
        .find(&format!("data-figure=\"{name}\""))
        .unwrap_or_else(|| panic!("no figure {name}"));
    let svg = &html[start..];
    &svg[svg.find("<svg").unwrap()..svg.find("</svg>").unwrap()]
}

/// The value of attribute `name` of an SVG element's text.
fn attribute(element: &str, name: &str) -> Option<f64> {
    let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
    let len = element[start..].find('"')?;
    element[start..start + len].parse().ok()
}

/// The filled rectangles of colour `rgb`: (x, y, width, height) in pixels.
fn rectangles(svg: &str, rgb: [u8; 3]) -> Vec<[f64; 4]> {
    let fill = format!("fill=\"#{:02X}{:02X}{:02X}\"", rgb[0], rgb[1], rgb[2]);
    svg.split("<rect")
        .skip(1)
        .map(|e| &e[..e.find("/>").unwrap()])
        .filter(|e| e.contains(&fill))
        .map(|e| ["x", "y", "width", "height"].map(|a| attribute(e, a).unwrap()))
        .collect()
}

/// Centres of the × markers of colour `rgb` (a × is two 10-pixel diagonals; the one drawn
/// down-right gives the centre).
fn crosses(svg: &str, rgb: [u8; 3]) -> Vec<(f64, f64)> {
    let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", rgb[0], rgb[1], rgb[2]);
    svg.split("<line")
        .skip(1)
        .map(|e| &e[..e.find("/>").unwrap()])
        .filter(|e| e.contains(&stroke))
        .filter_map(|e| {
            let [x1, y1, x2, y2] = ["x1", "y1", "x2", "y2"].map(|a| attribute(e, a).unwrap());
            (x2 - x1 == 10.0 && y2 - y1 == 10.0).then_some((x1 + 5.0, y1 + 5.0))
        })
        .collect()
}

/// The points of the polylines of colour `rgb`, in pixels.
fn polylines(svg: &str, rgb: [u8; 3]) -> Vec<Vec<(f64, f64)>> {
    let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", rgb[0], rgb[1], rgb[2]);
    svg.split("<polyline")
        .skip(1)
        .map(|e| &e[..e.find("/>").unwrap()])
        .filter(|e| e.contains(&stroke))
        .map(|e| {
            let start = e.find("points=\"").unwrap() + 8;
            e[start..start + e[start..].find('"').unwrap()]
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

/// The texts of an SVG, trimmed.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|e| {
            let body = &e[e.find('>').unwrap() + 1..];
            body[..body.find("</text>").unwrap()].trim().to_string()
        })
        .collect()
}

/// Least-squares line through (data, pixel) pairs: (slope, largest residual in pixels).
fn linear_fit(data: &[f64], pixels: &[f64]) -> (f64, f64) {
    let n = data.len() as f64;
    let (mx, my) = (data.iter().sum::<f64>() / n, pixels.iter().sum::<f64>() / n);
    let sxy: f64 = data
        .iter()
        .zip(pixels)
        .map(|(x, y)| (x - mx) * (y - my))
        .sum();
    let sxx: f64 = data.iter().map(|x| (x - mx).powi(2)).sum();
    let slope = sxy / sxx;
    let worst = data
        .iter()
        .zip(pixels)
        .map(|(x, y)| (my + slope * (x - mx) - y).abs())
        .fold(0.0, f64::max);
    (slope, worst)
}

/// Nothing non-finite in words, nothing fetched from elsewhere (the SVG namespace is a name,
/// not a fetch).
fn assert_clean(html: &str) {
    for token in html.split(|c: char| !c.is_ascii_alphanumeric()) {
        assert!(
            !matches!(token, "NaN" | "nan" | "inf" | "Infinity" | "infinity"),
            "non-finite text '{token}'"
        );
    }
    for bad in ["<script", "src=", "<link", "url(", "@import"] {
        assert!(!html.contains(bad), "{bad}");
    }
    for (i, _) in html.match_indices("http") {
        assert!(
            html[..i].ends_with("xmlns=\"") && html[i..].starts_with("http://www.w3.org/"),
            "external reference at {}",
            &html[i..(i + 60).min(html.len())]
        );
    }
}

/// The `data-count` of the probability cell of `mode` and `level`.
fn probability_count(html: &str, mode: &str, level: &str) -> (usize, String) {
    let key = format!("data-mode=\"{mode}\" data-level=\"{level}\" data-count=\"");
    let start = html
        .find(&key)
        .unwrap_or_else(|| panic!("no cell {mode} {level}"))
        + key.len();
    let count = html[start..start + html[start..].find('"').unwrap()]
        .parse()
        .unwrap();
    let text_start = start + html[start..].find('>').unwrap() + 1;
    let text = &html[text_start..text_start + html[text_start..].find('<').unwrap()];
    (count, text.to_string())
}

const GRID_PARAMETERS: [(&str, &str); 2] = [("V-tail 47 deg.dihedral_deg", "deg"), ("xcg", "-")];

/// Dihedral 0–10° by 1° × xcg 0.2, 0.3: ζ_DR = 0.045 + 0.01·dihedral at ωn = 2 rad/s, Level 1
/// (ζ ≥ 0.08, ζωn ≥ 0.15) from 4° up, Level 2 below; cases (5°, 0.2) and (10°, 0.3) fail.
fn grid_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for d in 0..=10 {
        for xcg in [0.2, 0.3] {
            let d = f64::from(d);
            let failed = (d == 10.0 && xcg == 0.3) || (d == 5.0 && xcg == 0.2);
            cases.push(Case {
                params: vec![d, xcg],
                modes: (!failed).then(|| modes_of(0.5 + xcg, 2.0, 0.045 + 0.01 * d)),
            });
        }
    }
    cases
}

#[test]
fn a_grid_page_has_its_plots_a_level_map_where_the_levels_are_and_the_failed_cases() {
    let cases = grid_cases();
    // The levels are as the comment of `grid_cases` says (Table VI through the library).
    for c in &cases {
        if let Some(m) = c.modes {
            let expected = if c.params[0] >= 4.0 {
                Level::One
            } else {
                Level::Two
            };
            assert_eq!(m[2].unwrap().level, expected, "{:?}", c.params);
        }
    }
    let t = table(&GRID_PARAMETERS, &cases, false);
    let info = info("grid", &GRID_PARAMETERS, true);
    let html = page(&t, &info).unwrap();
    keep(&html, "grid");
    let names = figure_names(&t, &info).unwrap();
    assert_eq!(
        names,
        ["parameter-1", "parameter-2", "level-map", "root-locus"]
    );
    assert_eq!(html.matches("<svg").count(), names.len());
    assert!(html.contains("data-cases=\"22\" data-ok=\"20\" data-failed=\"2\""));
    assert!(html.contains("22 cases: 20 ok, 2 failed"));
    assert_clean(&html);
    // The title is escaped, the warning counted once per case (dihedral 10°: two cases, one ok
    // and one failed, both warned).
    assert!(html.contains("V-tail &lt;study&gt; &amp; co"));
    assert!(html.contains("lattice: 2 panels per chord is coarse</td><td class=\"num\">2</td>"));

    // The failed-case table: one row per failed case with its parameters and escaped error.
    let rows: Vec<&str> = html.split("<tr data-case=\"").skip(1).collect();
    assert_eq!(rows.len(), 2);
    assert!(
        rows[0].starts_with(
            "10\"><td class=\"num\">10</td><td class=\"num\">5</td><td class=\"num\">0.2</td>"
        ),
        "{}",
        rows[0]
    );
    assert!(
        rows[0].contains("&lt;α &gt; 30°&gt;, &quot;stalled&quot;"),
        "{}",
        rows[0]
    );
    assert!(rows[1].starts_with("21\">"), "{}", rows[1]);

    // Level map: 12 Level-1 cells (dihedral 4–10°, less the two failed), 8 Level-2, 2 failed
    // (each kind also has its legend square, 14 px wide).
    let map = svg(&html, "level-map");
    let cells = |slot: usize| -> Vec<[f64; 4]> {
        rectangles(map, LEVEL_COLOURS[slot])
            .into_iter()
            .filter(|r| r[2] != 14.0)
            .collect()
    };
    let (one, two, failed) = (cells(0), cells(1), cells(4));
    assert_eq!((one.len(), two.len(), failed.len()), (12, 8, 2));
    assert!(cells(2).is_empty() && cells(3).is_empty());
    // Every Level-2 cell (dihedral ≤ 3°) is left of every Level-1 cell; the cells are one
    // grid step wide, 11 columns and 2 rows.
    let right_of_two = two.iter().map(|r| r[0] + r[2]).fold(0.0, f64::max);
    let left_of_one = one.iter().map(|r| r[0]).fold(f64::INFINITY, f64::min);
    assert!(
        right_of_two <= left_of_one + 1.0,
        "{right_of_two} {left_of_one}"
    );
    let mut columns: Vec<i64> = one
        .iter()
        .chain(&two)
        .chain(&failed)
        .map(|r| (r[0] + r[2] / 2.0).round() as i64)
        .collect();
    columns.sort_unstable();
    columns.dedup();
    assert_eq!(columns.len(), 11);
    let widths: Vec<f64> = one.iter().chain(&two).map(|r| r[2]).collect();
    assert!(
        widths.iter().all(|w| (w - widths[0]).abs() <= 1.0),
        "{widths:?}"
    );
    let steps: Vec<i64> = columns.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(steps.iter().all(|s| (s - steps[0]).abs() <= 1), "{steps:?}");

    // ζ against dihedral with the Table VI boundaries of class I, category B: ζ ≥ 0.08 for
    // Level 1, 0.02 for Level 2, 0 for Level 3; the phugoid's 0.04; short period 0.3–2.
    let p1 = svg(&html, "parameter-1");
    let labels = texts(p1);
    for label in [
        "L1 min 0.08",
        "L2 min 0.02",
        "L3 min 0",
        "L1 min 0.04",
        "L1 min 0.3",
        "L1/L2 max 2",
    ] {
        assert!(labels.iter().any(|t| t == label), "{label}: {labels:?}");
    }
    // The Level-1 ζ boundary of the Dutch roll (bottom right panel: x ≥ 600 px, y ≥ 40 + 2 ×
    // 330 px) lies halfway between the × of dihedral 3° (ζ = 0.075) and 4° (ζ = 0.085).
    let in_panel = |p: &(f64, f64)| p.0 >= 600.0 && p.1 >= 700.0;
    let mut marks: Vec<(f64, f64)> = [[31, 119, 180], [214, 39, 40]]
        .iter()
        .flat_map(|&c| crosses(p1, c))
        .filter(in_panel)
        .collect();
    marks.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut columns_x: Vec<f64> = marks.iter().map(|p| p.0).collect();
    columns_x.dedup();
    assert_eq!(columns_x.len(), 11, "{marks:?}");
    let y_at = |k: usize| marks.iter().find(|p| p.0 == columns_x[k]).unwrap().1;
    let green: Vec<f64> = polylines(p1, BOUNDARY_COLOURS[0])
        .into_iter()
        .filter(|l| l.iter().all(&in_panel))
        .map(|l| {
            assert!(l.iter().all(|p| p.1 == l[0].1), "horizontal: {l:?}");
            l[0].1
        })
        .collect();
    assert_eq!(green.len(), 1, "{green:?}");
    assert!(
        (green[0] - 0.5 * (y_at(3) + y_at(4))).abs() <= 1.5,
        "{green:?} {} {}",
        y_at(3),
        y_at(4)
    );
    // Two series (xcg = 0.2 and 0.3), in the legend.
    assert!(p1.contains("xcg = 0.2") && p1.contains("xcg = 0.3"));
}

#[test]
fn the_plotted_points_are_where_the_data_put_them() {
    // One parameter, Dutch roll only, no class: ζ = 0.1 + 0.01·dihedral, ωn = 1.5 + 0.05·d.
    let parameters = [("dihedral_deg", "deg")];
    let cases: Vec<Case> = (0..=10)
        .map(|d| {
            let d = f64::from(d);
            let mut modes = modes_of(0.6, 1.5 + 0.05 * d, 0.1 + 0.01 * d);
            modes[0] = None;
            modes[1] = None;
            Case {
                params: vec![d],
                modes: Some(modes),
            }
        })
        .collect();
    let t = table(&parameters, &cases, true);
    let info = info("grid", &parameters, false);
    let html = page(&t, &info).unwrap();
    keep(&html, "one-parameter");
    assert_eq!(
        figure_names(&t, &info).unwrap(),
        ["parameter-1", "root-locus"]
    );
    assert_eq!(html.matches("<svg").count(), 2);
    assert_clean(&html);
    assert!(html.contains("No level boundaries drawn"));
    assert!(html.contains("<p>No case failed.</p>"));
    let p1 = svg(&html, "parameter-1");
    assert!(
        BOUNDARY_COLOURS
            .iter()
            .all(|&c| polylines(p1, c).is_empty()),
        "no boundary without class"
    );
    // The × of the ωn panel (left, x < 600 px) and of the ζ panel (right), in the first
    // palette colour: one per case, on a straight line of the data in each.
    let all = crosses(p1, [31, 119, 180]);
    assert_eq!(all.len(), 22);
    let d: Vec<f64> = (0..=10).map(f64::from).collect();
    for (panel, values) in [
        (0, d.iter().map(|d| 1.5 + 0.05 * d).collect::<Vec<_>>()),
        (1, d.iter().map(|d| 0.1 + 0.01 * d).collect()),
    ] {
        let mut points: Vec<(f64, f64)> = all
            .iter()
            .copied()
            .filter(|p| (p.0 >= 600.0) == (panel == 1))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(points.len(), 11);
        let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
        let ys: Vec<f64> = points.iter().map(|p| p.1).collect();
        // x in pixels grows with the dihedral, y in pixels falls as ωn or ζ grows (SVG y is
        // down), each within a pixel of a straight line (plotters rounds to whole pixels).
        let (slope_x, worst_x) = linear_fit(&d, &xs);
        let (slope_y, worst_y) = linear_fit(&values, &ys);
        assert!(slope_x > 0.0 && worst_x <= 1.0, "{slope_x} {worst_x}");
        assert!(slope_y < 0.0 && worst_y <= 1.0, "{slope_y} {worst_y}");
        // The data fill most of the panel (the axis range covers them with a small margin):
        // 10° spans at least 80 % of a 600-px panel less its axis areas.
        assert!(xs[10] - xs[0] > 0.8 * (600.0 - 90.0), "{xs:?}");
    }
    // The root locus: 11 distinct dihedrals, so six colour bins of equal width.
    let locus = svg(&html, "root-locus");
    assert!(
        locus.contains("0 – 1.67 deg") && locus.contains("8.33 – 10 deg"),
        "{locus}"
    );
}

#[test]
fn a_monte_carlo_page_gives_the_level_probabilities_built_in() {
    // Case i has dihedral (k + ½)/20°, k = 73 i mod 200 (a permutation of 0–199): ζ_DR =
    // 0.05 + 0.01·dihedral is Level 1 (≥ 0.08) for k ≥ 60 and Level 2 below; the cases with
    // k mod 20 = 7 fail (10 of them, 7 with k ≥ 60). So P(Level 1) = (140 − 7)/200 = 0.665,
    // P(Level 2) = 57/200 = 0.285, failed 10/200 = 0.05, for the Dutch roll and the worst level.
    let parameters = [("dihedral_deg", "deg"), ("xcg", "-")];
    let cases: Vec<Case> = (0..200)
        .map(|i| {
            let k = (73 * i) % 200;
            let d = (f64::from(k) + 0.5) / 20.0;
            let xcg = 0.2 + 0.001 * f64::from((37 * k) % 100);
            Case {
                params: vec![d, xcg],
                modes: (k % 20 != 7).then(|| modes_of(0.5 + xcg, 2.0, 0.05 + 0.01 * d)),
            }
        })
        .collect();
    let t = table(&parameters, &cases, false);
    let info = info("monte-carlo", &parameters, true);
    let html = page(&t, &info).unwrap();
    keep(&html, "monte-carlo");
    let names = figure_names(&t, &info).unwrap();
    assert_eq!(
        names,
        [
            "parameter-1",
            "parameter-2",
            "root-locus",
            "zeta-histograms"
        ]
    );
    assert_eq!(html.matches("<svg").count(), 4);
    assert_clean(&html);
    for mode in ["dutch_roll", "worst"] {
        assert_eq!(
            probability_count(&html, mode, "1"),
            (133, "0.665 (133/200)".into())
        );
        assert_eq!(
            probability_count(&html, mode, "2"),
            (57, "0.285 (57/200)".into())
        );
        assert_eq!(probability_count(&html, mode, "3").0, 0);
        assert_eq!(
            probability_count(&html, mode, "failed"),
            (10, "0.05 (10/200)".into())
        );
    }
    assert_eq!(probability_count(&html, "short_period", "1").0, 190);
    assert_eq!(probability_count(&html, "roll", "1").0, 190);
    // No roll-spiral in any case: no row for it.
    assert!(!html.contains("data-mode=\"roll_spiral\""));
    assert!(html.contains("data-failed=\"10\""));
    // Histograms: ⌈√190⌉ = 14 bins for each of the three oscillatory modes, as filled bars.
    let bars = rectangles(svg(&html, "zeta-histograms"), [31, 119, 180]);
    assert_eq!(bars.len(), 3 * 14);
    // The Monte Carlo row's Wilson 95 % interval of P(Level 1) = 0.665 with n = 200, by hand:
    // (0.665 + z²/400 ± z √(0.665·0.335/200 + z²/160000)) / (1 + z²/200) = 0.5970 – 0.7268.
    let row = &html[html.find("<tr data-mode=\"dutch_roll\">").unwrap()..];
    let row = &row[..row.find("</tr>").unwrap()];
    assert!(
        row.ends_with("<td class=\"num\">0.597 – 0.7268</td>"),
        "{row}"
    );
}

#[test]
fn a_table_without_the_columns_the_page_needs_is_refused_by_name() {
    let cases = grid_cases();
    let mut t = table(&GRID_PARAMETERS, &cases, false);
    let info = info("grid", &GRID_PARAMETERS, true);
    let mut bad = info.clone();
    bad.parameters.push("wing.span_m".into());
    let err = page(&t, &bad).unwrap_err().to_string();
    assert!(err.contains("'wing.span_m'"), "{err}");
    let status = t.columns.iter().position(|c| c.name == "status").unwrap();
    let saved = t.columns.remove(status);
    assert!(
        page(&t, &info)
            .unwrap_err()
            .to_string()
            .contains("'status'")
    );
    t.columns.insert(status, saved);
    let worst = t
        .columns
        .iter_mut()
        .find(|c| c.name == "worst_level")
        .unwrap();
    worst.values = Values::Integer(vec![Some(7); cases.len()]);
    let err = page(&t, &info).unwrap_err().to_string();
    assert!(err.contains("'worst_level', case 0: level 7"), "{err}");
}
