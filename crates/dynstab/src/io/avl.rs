//! Reading AVL geometry (`.avl`) and mass (`.mass`) files.
//!
//! The format is described in Drela & Youngren's AVL user guide (`avl_doc.txt`). AVL's geometry
//! axes are X aft, Y right, Z up; dynstab's body axes are x forward, y right, z down, so points
//! and axis vectors map by (x, y, z) = (−X, Y, −Z) — a proper rotation (180° about y), so
//! right-handed rotation senses (incidence, hinge deflections) are preserved unchanged.
//!
//! Supported keywords: SURFACE, SECTION, YDUPLICATE (about Y = 0), SCALE, TRANSLATE, ANGLE,
//! NACA, AFILE, AIRFOIL, CONTROL, COMPONENT/INDEX, NOWAKE, NOLOAD, CLAF (value 1 only) and
//! CDCL (read, reported as not applied). BODY, NOALBE, DESIGN, and any other keyword are errors
//! naming the line. Keywords are recognised by their first four letters, as AVL does.

use std::path::Path;

use crate::geometry::{Camber, ControlDef, Geometry, Reference, Section, Spacing, Surface};
use crate::{Error, Result};

/// A non-blank, comment-stripped line with its 1-based number.
struct Line<'a> {
    no: usize,
    text: &'a str,
}

fn strip(line: &str) -> &str {
    let cut = line.find(['!', '#']).unwrap_or(line.len());
    line[..cut].trim()
}

const KEYWORDS: [&str; 20] = [
    "SURF", "SECT", "YDUP", "SCAL", "TRAN", "ANGL", "NACA", "AFIL", "AIRF", "CONT", "COMP", "INDE",
    "NOWA", "NOAL", "NOLO", "BODY", "CDCL", "CLAF", "DESI", "BFIL",
];

/// The four-letter keyword of a line, if it starts with a word (not a number).
fn keyword(text: &str) -> Option<String> {
    let first = text.split_whitespace().next()?;
    let c = first.chars().next()?;
    if c.is_ascii_alphabetic() {
        Some(
            first
                .chars()
                .take(4)
                .collect::<String>()
                .to_ascii_uppercase(),
        )
    } else {
        None
    }
}

struct Reader<'a> {
    file: String,
    lines: Vec<Line<'a>>,
    pos: usize,
    dir: Option<&'a Path>,
}

impl<'a> Reader<'a> {
    fn err(&self, line: usize, field: Option<&str>, msg: impl Into<String>) -> Error {
        Error::parse(&self.file, Some(line), field, msg)
    }

    fn peek(&self) -> Option<&Line<'a>> {
        self.lines.get(self.pos)
    }

    fn next_line(&mut self, what: &str) -> Result<&Line<'a>> {
        let last = self.lines.last().map(|l| l.no).unwrap_or(0);
        let l = self.lines.get(self.pos).ok_or_else(|| {
            Error::parse(
                &self.file,
                Some(last),
                None,
                format!("file ends where {what} was expected"),
            )
        })?;
        self.pos += 1;
        Ok(l)
    }

    /// Parses `names.len()` numbers (the first `required` mandatory) from the next line.
    fn numbers(
        &mut self,
        names: &[&str],
        required: usize,
        what: &str,
    ) -> Result<(usize, Vec<f64>)> {
        let file = self.file.clone();
        let line = self.next_line(what)?;
        let (no, text) = (line.no, line.text);
        let tokens: Vec<&str> = text.split_whitespace().collect();
        if tokens.len() < required {
            return Err(Error::parse(
                file,
                Some(no),
                names.get(tokens.len()).copied(),
                format!(
                    "{what}: expected {} numbers ({}), found {}",
                    required,
                    names[..required].join(" "),
                    tokens.len()
                ),
            ));
        }
        let mut out = Vec::new();
        for (i, name) in names.iter().enumerate().take(tokens.len().min(names.len())) {
            let v: f64 = tokens[i].parse().map_err(|_| {
                Error::parse(
                    &file,
                    Some(no),
                    Some(name),
                    format!("{what}: '{}' is not a number", tokens[i]),
                )
            })?;
            if !v.is_finite() {
                return Err(Error::parse(
                    &file,
                    Some(no),
                    Some(name),
                    format!("{what}: value must be finite, got {}", tokens[i]),
                ));
            }
            out.push(v);
        }
        Ok((no, out))
    }
}

fn to_body(p: [f64; 3]) -> [f64; 3] {
    [-p[0], p[1], -p[2]]
}

/// Raw AVL section before SCALE / TRANSLATE / ANGLE (AVL axes, degrees).
struct RawSection {
    line: usize,
    xyz: [f64; 3],
    chord: f64,
    ainc_deg: f64,
    n_span: Option<usize>,
    s_space: f64,
    camber: Camber,
    controls: Vec<ControlDef>,
}

fn count(v: f64, file: &str, line: usize, field: &str) -> Result<usize> {
    if v >= 1.0 && v.fract() == 0.0 && v < 1e6 {
        Ok(v as usize)
    } else {
        Err(Error::parse(
            file,
            Some(line),
            Some(field),
            format!("panel count must be a whole number ≥ 1, got {v}"),
        ))
    }
}

/// Reads an AVL geometry file.
pub fn read_avl(path: &Path) -> Result<Geometry> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_avl(&text, &path.display().to_string(), path.parent())
}

/// Parses AVL geometry text. `source` names it in messages; `dir` resolves AFILE names.
pub fn parse_avl(text: &str, source: &str, dir: Option<&Path>) -> Result<Geometry> {
    // The title is the first line that is not a comment (it may contain any characters).
    let mut raw = text.lines().enumerate().filter(|(_, l)| {
        let t = l.trim();
        !t.is_empty() && !t.starts_with('#') && !t.starts_with('!')
    });
    let (title_idx, title) = raw
        .next()
        .ok_or_else(|| Error::parse(source, None, None, "empty AVL file"))?;
    let lines: Vec<Line> = text
        .lines()
        .enumerate()
        .skip(title_idx + 1)
        .map(|(i, l)| Line {
            no: i + 1,
            text: strip(l),
        })
        .filter(|l| !l.text.is_empty())
        .collect();
    let mut r = Reader {
        file: source.to_string(),
        lines,
        pos: 0,
        dir,
    };

    let (_, mach) = r.numbers(&["Mach"], 1, "header Mach line")?;
    let (sym_line, sym) = r.numbers(&["iYsym", "iZsym", "Zsym"], 3, "header symmetry line")?;
    if sym[0] != 0.0 {
        return Err(r.err(sym_line, Some("iYsym"), "iYsym ≠ 0 (flow symmetry about y = 0) is not supported: it cannot represent sideslip, roll or yaw; use iYsym = 0 and YDUPLICATE on the surfaces"));
    }
    if sym[1] != 0.0 {
        return Err(r.err(
            sym_line,
            Some("iZsym"),
            "iZsym ≠ 0 (ground or wall image) is not supported",
        ));
    }
    let (_, refs) = r.numbers(&["Sref", "Cref", "Bref"], 3, "header reference line")?;
    let (_, xref) = r.numbers(&["Xref", "Yref", "Zref"], 3, "header reference point line")?;
    let mut cdp = 0.0;
    if let Some(l) = r.peek()
        && keyword(l.text).is_none()
    {
        cdp = r.numbers(&["CDp"], 1, "header CDp line")?.1[0];
    }
    let mut notes = Vec::new();
    let mut surfaces = Vec::new();
    while let Some(l) = r.peek() {
        let (no, text) = (l.no, l.text);
        let kw = keyword(text).ok_or_else(|| {
            r.err(
                no,
                None,
                format!("expected a keyword (SURFACE, ...), found '{text}'"),
            )
        })?;
        match kw.as_str() {
            "SURF" => {
                r.pos += 1;
                surfaces.push(read_surface(&mut r, &mut notes)?);
            }
            "BODY" | "BFIL" => {
                return Err(r.err(no, Some("BODY"), "BODY (slender-body fuselage) is not supported by dynstab's vortex lattice; remove it or model the fuselage as a surface"));
            }
            _ => {
                return Err(r.err(
                    no,
                    Some(&kw),
                    format!(
                        "keyword '{}' is not allowed here (expected SURFACE)",
                        text.split_whitespace().next().unwrap_or("")
                    ),
                ));
            }
        }
    }
    let g = Geometry {
        name: strip(title).to_string(),
        mach: mach[0],
        cd_profile: cdp,
        reference: Reference {
            area: refs[0],
            chord: refs[1],
            span: refs[2],
            point: to_body([xref[0], xref[1], xref[2]]),
        },
        surfaces,
        notes,
    };
    g.validate()
        .map_err(|e| Error::parse(source, None, None, e.to_string()))?;
    Ok(g)
}

fn read_surface(r: &mut Reader, notes: &mut Vec<String>) -> Result<Surface> {
    let name_line = r.next_line("the surface name")?;
    let name = name_line.text.to_string();
    let (pl, panel) = r.numbers(
        &["Nchord", "Cspace", "Nspan", "Sspace"],
        2,
        "surface panel line",
    )?;
    let file = r.file.clone();
    let n_chord = count(panel[0], &file, pl, "Nchord")?;
    let cspace = Spacing(panel[1]).validate(&format!("{file}, line {pl}, Cspace"))?;
    let (n_span, sspace) = match panel.len() {
        4 => (
            Some(count(panel[2], &file, pl, "Nspan")?),
            Spacing(panel[3]).validate(&format!("{file}, line {pl}, Sspace"))?,
        ),
        3 => return Err(r.err(pl, Some("Sspace"), "Nspan given without Sspace")),
        _ => (None, Spacing::COSINE),
    };
    let mut sections: Vec<RawSection> = Vec::new();
    let (mut scale, mut translate, mut angle) = ([1.0; 3], [0.0; 3], 0.0);
    let (mut ydup, mut component, mut no_wake, mut no_load) = (None, None, false, false);
    while let Some(l) = r.peek() {
        let (no, text) = (l.no, l.text);
        let Some(kw) = keyword(text) else {
            return Err(r.err(no, None, format!("expected a keyword, found '{text}'")));
        };
        if kw == "SURF" || kw == "BODY" || kw == "BFIL" {
            break;
        }
        let word = text.split_whitespace().next().unwrap_or("").to_string();
        if !KEYWORDS.contains(&kw.as_str()) {
            return Err(r.err(no, Some(&word), format!("unsupported keyword '{word}'")));
        }
        r.pos += 1;
        match kw.as_str() {
            "COMP" | "INDE" => component = Some(r.numbers(&["Lcomp"], 1, "COMPONENT")?.1[0] as i64),
            "YDUP" => ydup = Some(r.numbers(&["Ydupl"], 1, "YDUPLICATE")?.1[0]),
            "SCAL" => {
                let v = r.numbers(&["Xscale", "Yscale", "Zscale"], 3, "SCALE")?.1;
                scale = [v[0], v[1], v[2]];
            }
            "TRAN" => {
                let v = r.numbers(&["dX", "dY", "dZ"], 3, "TRANSLATE")?.1;
                translate = [v[0], v[1], v[2]];
            }
            "ANGL" => angle = r.numbers(&["dAinc"], 1, "ANGLE")?.1[0],
            "NOWA" => no_wake = true,
            "NOLO" => no_load = true,
            "NOAL" => return Err(r.err(no, Some("NOALBE"), "NOALBE is not supported")),
            "DESI" => return Err(r.err(no, Some("DESIGN"), "DESIGN variables are not supported")),
            "CLAF" => {
                let (cl, v) = r.numbers(&["CLaf"], 1, "CLAF")?;
                if v[0] != 1.0 {
                    return Err(r.err(
                        cl,
                        Some("CLAF"),
                        format!(
                            "CLAF = {} (lift-slope scaling) is not supported; only 1 is accepted",
                            v[0]
                        ),
                    ));
                }
            }
            "CDCL" => {
                let (cl, _) = r.numbers(&["CL1", "CD1", "CL2", "CD2", "CL3", "CD3"], 6, "CDCL")?;
                let note = format!(
                    "{}, line {cl}: CDCL profile-drag polar read but not applied (dynstab reports inviscid CDi plus the header's CDp)",
                    r.file
                );
                if !notes.contains(&note) {
                    notes.push(note);
                }
            }
            "SECT" => {
                let (sl, v) = r.numbers(
                    &["Xle", "Yle", "Zle", "Chord", "Ainc", "Nspan", "Sspace"],
                    5,
                    "SECTION",
                )?;
                let (n, s) = match v.len() {
                    7 => (Some(count(v[5], &file, sl, "Nspan")?), v[6]),
                    6 => return Err(r.err(sl, Some("Sspace"), "Nspan given without Sspace")),
                    _ => (None, 1.0),
                };
                if v[3] <= 0.0 {
                    return Err(r.err(
                        sl,
                        Some("Chord"),
                        format!("chord must be positive, got {}", v[3]),
                    ));
                }
                sections.push(RawSection {
                    line: sl,
                    xyz: [v[0], v[1], v[2]],
                    chord: v[3],
                    ainc_deg: v[4],
                    n_span: n,
                    s_space: s,
                    camber: Camber::Flat,
                    controls: Vec::new(),
                });
            }
            "NACA" | "AFIL" | "AIRF" | "CONT" => {
                if sections.is_empty() {
                    return Err(r.err(no, Some(&word), format!("{word} must follow a SECTION")));
                }
                if text.split_whitespace().count() > 1 && kw != "CONT" {
                    return Err(r.err(
                        no,
                        Some(&word),
                        format!("{word} with a chord range (X1 X2) is not supported"),
                    ));
                }
                let camber_or_control = match kw.as_str() {
                    "NACA" => {
                        let l = r.next_line("NACA digits")?;
                        let (ln, t) = (l.no, l.text);
                        Some(
                            Camber::naca4(t.split_whitespace().next().unwrap_or(""))
                                .map_err(|e| r.err(ln, Some("NACA"), e.to_string()))?,
                        )
                    }
                    "AFIL" => {
                        let l = r.next_line("airfoil file name")?;
                        let (ln, t) = (l.no, l.text.trim().trim_matches('"').to_string());
                        let p = r
                            .dir
                            .map(|d| d.join(&t))
                            .unwrap_or_else(|| t.clone().into());
                        Some(Camber::from_file(&p).map_err(|e| match e {
                            Error::Io { .. } => r.err(
                                ln,
                                Some("AFILE"),
                                format!("cannot read airfoil file '{}': {e}", p.display()),
                            ),
                            other => other,
                        })?)
                    }
                    "AIRF" => {
                        let mut pts = Vec::new();
                        while let Some(l) = r.peek() {
                            if keyword(l.text).is_some() {
                                break;
                            }
                            let (_, v) = r.numbers(&["x", "z"], 2, "AIRFOIL coordinates")?;
                            pts.push((v[0], v[1]));
                        }
                        Some(Camber::from_coordinates(
                            &pts,
                            &format!("{}, AIRFOIL at line {no}", r.file),
                        )?)
                    }
                    _ => {
                        let l = r.next_line("control definition")?;
                        let (cl, t) = (l.no, l.text);
                        let toks: Vec<&str> = t.split_whitespace().collect();
                        if toks.len() < 7 {
                            return Err(r.err(
                                cl,
                                None,
                                "CONTROL: expected 'name gain Xhinge XYZhvec(3) SgnDup'",
                            ));
                        }
                        let names = ["gain", "Xhinge", "Xhvec", "Yhvec", "Zhvec", "SgnDup"];
                        let mut v = [0.0; 6];
                        for (i, n) in names.iter().enumerate() {
                            v[i] = toks[i + 1]
                                .parse::<f64>()
                                .ok()
                                .filter(|x| x.is_finite())
                                .ok_or_else(|| {
                                    r.err(
                                        cl,
                                        Some(n),
                                        format!(
                                            "CONTROL: '{}' is not a finite number",
                                            toks[i + 1]
                                        ),
                                    )
                                })?;
                        }
                        if !(0.0..1.0).contains(&v[1]) {
                            return Err(r.err(
                                cl,
                                Some("Xhinge"),
                                format!("hinge chord fraction must be in [0, 1), got {}", v[1]),
                            ));
                        }
                        let h = [v[2], v[3], v[4]];
                        let axis = if h == [0.0; 3] {
                            None
                        } else {
                            Some(to_body(h))
                        };
                        let sec = sections.last_mut().unwrap_or_else(|| unreachable!()); // checked non-empty above
                        sec.controls.push(ControlDef {
                            name: toks[0].to_string(),
                            gain: v[0],
                            x_hinge: v[1],
                            hinge_axis: axis,
                            sign_duplicate: v[5],
                        });
                        None
                    }
                };
                if let Some(c) = camber_or_control
                    && let Some(sec) = sections.last_mut()
                {
                    sec.camber = c;
                }
            }
            _ => return Err(r.err(no, Some(&word), format!("unsupported keyword '{word}'"))),
        }
    }
    if sections.len() < 2 {
        return Err(Error::parse(
            &file,
            Some(pl),
            None,
            format!(
                "surface '{name}' needs at least two SECTIONs, has {}",
                sections.len()
            ),
        ));
    }
    // AVL applies SCALE, then TRANSLATE, then ANGLE to every section, wherever they appear.
    let mut out = Vec::new();
    for s in sections {
        let xyz = [
            s.xyz[0] * scale[0] + translate[0],
            s.xyz[1] * scale[1] + translate[1],
            s.xyz[2] * scale[2] + translate[2],
        ];
        let spacing = Spacing(s.s_space).validate(&format!("{file}, line {}, Sspace", s.line))?;
        out.push(Section {
            leading_edge: to_body(xyz),
            chord: s.chord * scale[0],
            incidence: (s.ainc_deg + angle).to_radians(),
            camber: s.camber,
            controls: s.controls,
            n_span: s.n_span,
            span_spacing: spacing,
        });
    }
    let surface = Surface {
        name: name.clone(),
        component,
        n_chord,
        chord_spacing: cspace,
        n_span,
        span_spacing: sspace,
        sections: out,
        mirror_y: ydup,
        no_wake,
        no_load,
    };
    surface
        .validate()
        .map_err(|e| Error::parse(&file, Some(pl), None, e.to_string()))?;
    Ok(surface)
}

/// Mass properties from an AVL `.mass` file, converted to SI and dynstab body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Total mass, kg.
    pub mass: f64,
    /// Centre of gravity, body axes, m.
    pub cg: [f64; 3],
    /// Moments and products of inertia about the CG in body axes, kg·m²: Ixx, Iyy, Izz, and
    /// Ixz = ∫x z dm (Etkin's definition), Ixy = ∫x y dm, Iyz = ∫y z dm.
    pub ixx: f64,
    /// Iyy, kg·m².
    pub iyy: f64,
    /// Izz, kg·m².
    pub izz: f64,
    /// Ixz = ∫ x z dm, kg·m².
    pub ixz: f64,
    /// Ixy = ∫ x y dm, kg·m².
    pub ixy: f64,
    /// Iyz = ∫ y z dm, kg·m².
    pub iyz: f64,
    /// Metres per AVL length unit (Lunit).
    pub length_unit: f64,
}

/// Reads an AVL mass file.
pub fn read_mass(path: &Path) -> Result<MassProperties> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_mass(&text, &path.display().to_string())
}

/// Parses AVL mass-file text. Lines: `Lunit = 0.0254 m`, `Munit = 1 kg`, `Tunit`, `g`, `rho`,
/// `* factors` and `+ offsets` (applied to the columns that follow), then
/// `mass x y z [Ixx Iyy Izz [Ixy Ixz Iyz]]` (AVL axes; inertias about the item's own CG).
pub fn parse_mass(text: &str, source: &str) -> Result<MassProperties> {
    let (mut lunit, mut munit) = (1.0, 1.0);
    let mut mul = [1.0; 10];
    let mut add = [0.0; 10];
    let mut items: Vec<[f64; 10]> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let no = i + 1;
        let line = strip(raw);
        if line.is_empty() {
            continue;
        }
        if let Some((key, value)) = line.split_once('=') {
            let key = key.trim();
            let mut toks = value.split_whitespace();
            let v: f64 = toks
                .next()
                .and_then(|t| t.parse().ok())
                .filter(|v: &f64| v.is_finite() && *v > 0.0)
                .ok_or_else(|| {
                    Error::parse(source, Some(no), Some(key), "expected a positive number")
                })?;
            let unit = toks.next().unwrap_or("");
            match key.to_ascii_lowercase().as_str() {
                "lunit" => {
                    if !unit.is_empty() && unit != "m" {
                        return Err(Error::parse(
                            source,
                            Some(no),
                            Some(key),
                            format!("unit '{unit}' not understood; give Lunit in m"),
                        ));
                    }
                    lunit = v;
                }
                "munit" => {
                    if !unit.is_empty() && unit != "kg" {
                        return Err(Error::parse(
                            source,
                            Some(no),
                            Some(key),
                            format!("unit '{unit}' not understood; give Munit in kg"),
                        ));
                    }
                    munit = v;
                }
                "tunit" | "g" | "rho" => {}
                _ => return Err(Error::parse(source, Some(no), Some(key), "unknown setting")),
            }
            continue;
        }
        let (target, body) = match line.chars().next() {
            Some('*') => (Some(&mut mul), &line[1..]),
            Some('+') => (Some(&mut add), &line[1..]),
            _ => (None, line),
        };
        let vals: Vec<f64> = body
            .split_whitespace()
            .enumerate()
            .map(|(k, t)| {
                t.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        Error::parse(
                            source,
                            Some(no),
                            Some(&format!("column {}", k + 1)),
                            format!("'{t}' is not a finite number"),
                        )
                    })
            })
            .collect::<Result<_>>()?;
        if vals.len() > 10 {
            return Err(Error::parse(
                source,
                Some(no),
                None,
                "more than 10 columns (mass x y z Ixx Iyy Izz Ixy Ixz Iyz)",
            ));
        }
        match target {
            Some(t) => {
                for (k, v) in vals.iter().enumerate() {
                    t[k] = *v;
                }
            }
            None => {
                if vals.len() < 4 {
                    return Err(Error::parse(
                        source,
                        Some(no),
                        None,
                        "a mass line needs at least 'mass x y z'",
                    ));
                }
                let mut item = [0.0; 10];
                for (k, v) in vals.iter().enumerate() {
                    item[k] = v * mul[k] + add[k];
                }
                items.push(item);
            }
        }
    }
    let mass: f64 = items.iter().map(|it| it[0]).sum();
    if mass.is_nan() || mass <= 0.0 {
        return Err(Error::parse(
            source,
            None,
            None,
            format!("total mass must be positive, got {mass}"),
        ));
    }
    let cg: Vec<f64> = (1..4)
        .map(|k| items.iter().map(|it| it[0] * it[k]).sum::<f64>() / mass)
        .collect();
    let (mut ixx, mut iyy, mut izz, mut ixy, mut ixz, mut iyz) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for it in &items {
        let (m, x, y, z) = (it[0], it[1] - cg[0], it[2] - cg[1], it[3] - cg[2]);
        ixx += it[4] + m * (y * y + z * z);
        iyy += it[5] + m * (x * x + z * z);
        izz += it[6] + m * (x * x + y * y);
        ixy += it[7] + m * x * y;
        ixz += it[8] + m * x * z;
        iyz += it[9] + m * y * z;
    }
    let ki = munit * lunit * lunit;
    // Body axes (−X, Y, −Z): x z keeps its sign, x y and y z change sign.
    Ok(MassProperties {
        mass: mass * munit,
        cg: to_body([cg[0] * lunit, cg[1] * lunit, cg[2] * lunit]),
        ixx: ixx * ki,
        iyy: iyy * ki,
        izz: izz * ki,
        ixz: ixz * ki,
        ixy: -ixy * ki,
        iyz: -iyz * ki,
        length_unit: lunit,
    })
}
