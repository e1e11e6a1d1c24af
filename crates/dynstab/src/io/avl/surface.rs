//! One AVL SURFACE block, read in stages: the header (name and panel line), then one keyword
//! at a time (placement, profile, SECTION, camber, CONTROL), then the transformation of the
//! sections into body axes.

use super::{KEYWORDS, Reader, count, keyword, to_body};
use crate::geometry::camber_avl;
use crate::geometry::surface::Placement;
use crate::geometry::{Camber, ControlDef, ProfilePolar, Section, Spacing, Surface};
use crate::{Error, Result};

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
    claf: f64,
    profile_polar: Option<ProfilePolar>,
}

/// Everything a SURFACE block has said so far (AVL axes and units, angles in degrees).
struct SurfaceBlock {
    name: String,
    /// Line of the panel (Nchord Cspace ...) line, where whole-surface errors are reported.
    panel_line: usize,
    n_chord: usize,
    chord_spacing: Spacing,
    n_span: Option<usize>,
    span_spacing: Spacing,
    sections: Vec<RawSection>,
    scale: [f64; 3],
    translate: [f64; 3],
    angle_deg: f64,
    mirror_y: Option<f64>,
    component: Option<i64>,
    no_wake: bool,
    no_load: bool,
    no_albe: bool,
    /// A CDCL given before the first SECTION: the polar of every section that follows (until
    /// one gives its own), AVL's CLCDSRF.
    polar: Option<ProfilePolar>,
}

/// A keyword line inside a SURFACE block.
struct KeywordLine<'a> {
    no: usize,
    /// First four letters, upper case.
    kw: String,
    /// The keyword as written.
    word: String,
    /// The whole line (keyword and any arguments).
    text: &'a str,
}

/// Reads one SURFACE block (the SURFACE line itself has been consumed).
pub(super) fn read_surface(r: &mut Reader, notes: &mut Vec<String>) -> Result<Surface> {
    let mut block = read_surface_header(r)?;
    while let Some(line) = next_keyword(r)? {
        block.apply(r, &line, notes)?;
    }
    block.finish(&r.file)
}

/// The surface name line and the panel line `Nchord Cspace [Nspan Sspace]`.
fn read_surface_header(r: &mut Reader) -> Result<SurfaceBlock> {
    let name = r.next_line("the surface name")?.text.to_string();
    let (pl, panel) = r.numbers(
        &["Nchord", "Cspace", "Nspan", "Sspace"],
        2,
        "surface panel line",
    )?;
    let file = r.file.clone();
    let n_chord = count(panel[0], &file, pl, "Nchord")?;
    let chord_spacing = Spacing(panel[1]).validate(&format!("{file}, line {pl}, Cspace"))?;
    let (n_span, span_spacing) = match panel.len() {
        4 => (
            Some(count(panel[2], &file, pl, "Nspan")?),
            Spacing(panel[3]).validate(&format!("{file}, line {pl}, Sspace"))?,
        ),
        3 => return Err(r.err(pl, Some("Sspace"), "Nspan given without Sspace")),
        _ => (None, Spacing::COSINE),
    };
    Ok(SurfaceBlock {
        name,
        panel_line: pl,
        n_chord,
        chord_spacing,
        n_span,
        span_spacing,
        sections: Vec::new(),
        scale: [1.0; 3],
        translate: [0.0; 3],
        angle_deg: 0.0,
        mirror_y: None,
        component: None,
        no_wake: false,
        no_load: false,
        no_albe: false,
        polar: None,
    })
}

/// The next keyword of the block, consumed; `None` at the end of the file or where the next
/// block (SURFACE, BODY) begins. A line that is not a keyword, or an unknown keyword, is an
/// error naming the line.
fn next_keyword<'a>(r: &mut Reader<'a>) -> Result<Option<KeywordLine<'a>>> {
    let Some(l) = r.peek() else {
        return Ok(None);
    };
    let (no, text) = (l.no, l.text);
    let Some(kw) = keyword(text) else {
        return Err(r.err(no, None, format!("expected a keyword, found '{text}'")));
    };
    if kw == "SURF" || kw == "BODY" || kw == "BFIL" || kw == "EOF" || kw == "END" {
        return Ok(None);
    }
    let word = text.split_whitespace().next().unwrap_or("").to_string();
    if !KEYWORDS.contains(&kw.as_str()) {
        return Err(r.err(no, Some(&word), format!("unsupported keyword '{word}'")));
    }
    r.pos += 1;
    Ok(Some(KeywordLine { no, kw, word, text }))
}

impl SurfaceBlock {
    /// Applies one keyword (and reads the data lines that follow it).
    fn apply(&mut self, r: &mut Reader, line: &KeywordLine, notes: &mut Vec<String>) -> Result<()> {
        let (no, word) = (line.no, line.word.as_str());
        match line.kw.as_str() {
            "COMP" | "INDE" => {
                self.component = Some(r.numbers(&["Lcomp"], 1, "COMPONENT")?.1[0] as i64);
            }
            "YDUP" => self.mirror_y = Some(r.numbers(&["Ydupl"], 1, "YDUPLICATE")?.1[0]),
            "SCAL" | "TRAN" | "ANGL" => self.read_placement(r, &line.kw)?,
            "NOWA" => self.no_wake = true,
            "NOLO" => self.no_load = true,
            "NOAL" => self.no_albe = true,
            "DESI" => {
                self.require_section(r, line)?;
                read_design(r, notes)?;
            }
            "CLAF" => {
                self.require_section(r, line)?;
                let claf = read_claf(r)?;
                self.last_section()?.claf = claf;
            }
            // AVL: a CDCL before any SECTION is the surface's polar (copied to each section as
            // it is read), after a SECTION it is that section's own.
            "CDCL" => {
                let polar = read_polar(r)?;
                match self.sections.last_mut() {
                    Some(sec) => sec.profile_polar = Some(polar),
                    None => self.polar = Some(polar),
                }
            }
            "SECT" => {
                let mut sec = read_section(r)?;
                sec.profile_polar = self.polar;
                self.sections.push(sec);
            }
            "NACA" | "AFIL" | "AIRF" => {
                self.require_section(r, line)?;
                let camber = read_camber(r, line)?;
                self.last_section()?.camber = camber;
            }
            "CONT" => {
                self.require_section(r, line)?;
                let control = read_control(r)?;
                self.last_section()?.controls.push(control);
            }
            _ => return Err(r.err(no, Some(word), format!("unsupported keyword '{word}'"))),
        }
        Ok(())
    }

    /// SCALE, TRANSLATE or ANGLE: applied to every section of the surface, wherever it appears.
    fn read_placement(&mut self, r: &mut Reader, kw: &str) -> Result<()> {
        match kw {
            "SCAL" => {
                let v = r.numbers(&["Xscale", "Yscale", "Zscale"], 3, "SCALE")?.1;
                self.scale = [v[0], v[1], v[2]];
            }
            "TRAN" => {
                let v = r.numbers(&["dX", "dY", "dZ"], 3, "TRANSLATE")?.1;
                self.translate = [v[0], v[1], v[2]];
            }
            _ => self.angle_deg = r.numbers(&["dAinc"], 1, "ANGLE")?.1[0],
        }
        Ok(())
    }

    /// Checks that a section-level keyword (camber, CONTROL) follows a SECTION and, for the
    /// camber keywords, carries no chord range.
    fn require_section(&self, r: &Reader, line: &KeywordLine) -> Result<()> {
        let word = line.word.as_str();
        if self.sections.is_empty() {
            return Err(r.err(line.no, Some(word), format!("{word} must follow a SECTION")));
        }
        Ok(())
    }

    fn last_section(&mut self) -> Result<&mut RawSection> {
        // `require_section` has been called first, so there is a section; the error is for safety.
        self.sections
            .last_mut()
            .ok_or_else(|| Error::InvalidInput("a section keyword precedes any SECTION".into()))
    }

    /// The surface in body axes. AVL applies SCALE, then TRANSLATE, then ANGLE to every
    /// section, wherever they appear in the block.
    fn finish(self, file: &str) -> Result<Surface> {
        let pl = self.panel_line;
        if self.sections.len() < 2 {
            return Err(Error::parse(
                file,
                Some(pl),
                None,
                format!(
                    "surface '{}' needs at least two SECTIONs, has {}",
                    self.name,
                    self.sections.len()
                ),
            ));
        }
        let (scale, translate) = (self.scale, self.translate);
        let placement = if scale == [1.0; 3] {
            Placement::default()
        } else {
            Placement {
                scale: Some(scale),
                unscaled_leading_edges: self.sections.iter().map(|s| to_body(s.xyz)).collect(),
            }
        };
        let mut sections = Vec::with_capacity(self.sections.len());
        for s in self.sections {
            let xyz = [
                s.xyz[0] * scale[0] + translate[0],
                s.xyz[1] * scale[1] + translate[1],
                s.xyz[2] * scale[2] + translate[2],
            ];
            let spacing =
                Spacing(s.s_space).validate(&format!("{file}, line {}, Sspace", s.line))?;
            // AVL scales an explicit hinge vector with SCALE (VHINGED · XYZSCAL) before use.
            let controls = s
                .controls
                .into_iter()
                .map(|mut c| {
                    c.hinge_axis = c.hinge_axis.map(|h| {
                        // `h` is in body axes; SCALE factors act on magnitudes per axis.
                        [h[0] * scale[0], h[1] * scale[1], h[2] * scale[2]]
                    });
                    c
                })
                .collect();
            sections.push(Section {
                leading_edge: to_body(xyz),
                chord: s.chord * scale[0],
                incidence: (s.ainc_deg + self.angle_deg).to_radians(),
                camber: s.camber,
                controls,
                n_span: s.n_span,
                span_spacing: spacing,
                claf: s.claf,
                profile_polar: s.profile_polar,
            });
        }
        let surface = Surface {
            name: self.name,
            component: self.component,
            n_chord: self.n_chord,
            chord_spacing: self.chord_spacing,
            n_span: self.n_span,
            span_spacing: self.span_spacing,
            sections,
            mirror_y: self.mirror_y,
            no_wake: self.no_wake,
            no_load: self.no_load,
            no_albe: self.no_albe,
            placement,
        };
        surface
            .validate_rules(crate::geometry::Discretization::Avl)
            .map_err(|e| Error::parse(file, Some(pl), None, e.to_string()))?;
        Ok(surface)
    }
}

/// CLAF: the section's lift-slope factor, in (0, 2) as AVL requires.
fn read_claf(r: &mut Reader) -> Result<f64> {
    let (cl, v) = r.numbers(&["CLaf"], 1, "CLAF")?;
    if !(v[0] > 0.0 && v[0] < 2.0) {
        return Err(r.err(
            cl,
            Some("CLAF"),
            format!("CLAF (lift-slope factor) must be in (0, 2), got {}", v[0]),
        ));
    }
    Ok(v[0])
}

/// DESIGN `name [weight]`: read and ignored (dynstab has no design-variable sensitivities;
/// with the design variables at zero, as AVL starts them, the geometry is unchanged).
fn read_design(r: &mut Reader, notes: &mut Vec<String>) -> Result<()> {
    let l = r.next_line("design variable")?;
    let (no, t) = (l.no, l.text);
    let toks: Vec<&str> = t.split_whitespace().collect();
    if toks.is_empty()
        || toks.len() > 2
        || toks
            .get(1)
            .is_some_and(|w| w.parse::<f64>().map_or(true, |v| !v.is_finite()))
    {
        return Err(r.err(no, Some("DESIGN"), "DESIGN: expected 'name [weight]'"));
    }
    let note = format!(
        "{}: DESIGN variables read and ignored (dynstab evaluates the geometry as written, design deflections zero)",
        r.file
    );
    if !notes.contains(&note) {
        notes.push(note);
    }
    Ok(())
}

/// The CDCL data line `CL1 CD1 CL2 CD2 CL3 CD3`: three points of a profile-drag polar, in any
/// order (AVL sorts them by CL). Coincident CL values are an error (AVL would warn on every
/// evaluation and use CD = 0).
fn read_polar(r: &mut Reader) -> Result<ProfilePolar> {
    let (cl, v) = r.numbers(&["CL1", "CD1", "CL2", "CD2", "CL3", "CD3"], 6, "CDCL")?;
    ProfilePolar::new([(v[0], v[1]), (v[2], v[3]), (v[4], v[5])]).ok_or_else(|| {
        r.err(
            cl,
            Some("CDCL"),
            format!(
                "CDCL: the three CL values ({}, {}, {}) must be distinct finite numbers (the polar is a curve through three points of different CL)",
                v[0], v[2], v[4]
            ),
        )
    })
}

/// The SECTION line `Xle Yle Zle Chord Ainc [Nspan Sspace]`.
fn read_section(r: &mut Reader) -> Result<RawSection> {
    let (sl, v) = r.numbers(
        &["Xle", "Yle", "Zle", "Chord", "Ainc", "Nspan", "Sspace"],
        5,
        "SECTION",
    )?;
    let (n_span, s_space) = match v.len() {
        // AVL allows 0 strips between two sections.
        7 if v[5] == 0.0 => (None, v[6]),
        7 => (Some(count(v[5], &r.file, sl, "Nspan")?), v[6]),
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
    Ok(RawSection {
        line: sl,
        xyz: [v[0], v[1], v[2]],
        chord: v[3],
        ainc_deg: v[4],
        n_span,
        s_space,
        camber: Camber::Flat,
        controls: Vec::new(),
        claf: 1.0,
        profile_polar: None,
    })
}

/// The optional airfoil chord range `X1 X2` after NACA, AFILE or AIRFOIL (AVL clamps it to
/// 0..1; default the whole airfoil).
fn chord_range(r: &Reader, line: &KeywordLine) -> Result<(f64, f64)> {
    let rest: Vec<&str> = line.text.split_whitespace().skip(1).collect();
    if rest.is_empty() {
        return Ok((0.0, 1.0));
    }
    let v: Vec<f64> = rest.iter().filter_map(|t| t.parse::<f64>().ok()).collect();
    if rest.len() != 2 || v.len() != 2 || !(v[0].is_finite() && v[1].is_finite()) {
        return Err(r.err(
            line.no,
            Some(&line.word),
            format!(
                "{}: expected an optional chord range 'X1 X2' after the keyword, found '{}'",
                line.word,
                rest.join(" ")
            ),
        ));
    }
    let range = (v[0].max(0.0), v[1].min(1.0));
    if range.1 <= range.0 {
        return Err(r.err(
            line.no,
            Some(&line.word),
            format!(
                "{}: chord range X1 = {} must be below X2 = {}",
                line.word, v[0], v[1]
            ),
        ));
    }
    Ok(range)
}

/// The file name on an AFILE line: between double quotes if there are any, else the line.
fn afile_name(text: &str) -> &str {
    let t = text.trim();
    match t.find('"') {
        Some(i) => {
            let rest = &t[i + 1..];
            rest.find('"').map_or(rest, |j| &rest[..j])
        }
        None => t,
    }
}

/// The mean line of a NACA, AFILE or AIRFOIL keyword.
fn read_camber(r: &mut Reader, line: &KeywordLine) -> Result<Camber> {
    let range = chord_range(r, line)?;
    match line.kw.as_str() {
        "NACA" => {
            let l = r.next_line("NACA digits")?;
            let (ln, t) = (l.no, l.text);
            let camber = Camber::naca4(t.split_whitespace().next().unwrap_or(""))
                .map_err(|e| r.err(ln, Some("NACA"), e.to_string()))?;
            Ok(match camber {
                Camber::Naca4 { m, p } => camber_avl::naca_slopes(m, p, range),
                other => other,
            })
        }
        "AFIL" => {
            let (points, source) = coordinate_file(r, "AFILE", "airfoil")?;
            camber_avl::slopes_from_coordinates(&points, range, &source)
        }
        _ => {
            let mut pts = Vec::new();
            while let Some(l) = r.peek() {
                if keyword(l.text).is_some() {
                    break;
                }
                let (_, v) = r.numbers(&["x", "z"], 2, "AIRFOIL coordinates")?;
                pts.push((v[0], v[1]));
            }
            camber_avl::slopes_from_coordinates(
                &pts,
                range,
                &format!("{}, AIRFOIL at line {}", r.file, line.no),
            )
        }
    }
}

/// The CONTROL data line `name [gain [Xhinge [XYZhvec(3) [SgnDup]]]]`: missing values take
/// AVL's defaults (gain 1, Xhinge 0, hinge vector 0 = along the hinge line, SgnDup 1); a hinge
/// vector given in part (one or two of its components) is an error.
fn read_control(r: &mut Reader) -> Result<ControlDef> {
    let l = r.next_line("control definition")?;
    let (cl, t) = (l.no, l.text);
    let toks: Vec<&str> = t.split_whitespace().collect();
    let names = ["gain", "Xhinge", "Xhvec", "Yhvec", "Zhvec", "SgnDup"];
    if toks.is_empty() || toks.len() > 7 {
        return Err(r.err(
            cl,
            None,
            "CONTROL: expected 'name gain Xhinge XYZhvec(3) SgnDup'",
        ));
    }
    if toks.len() == 4 || toks.len() == 5 {
        return Err(r.err(
            cl,
            Some(names[toks.len() - 1]),
            "CONTROL: the hinge vector needs all three components (Xhvec Yhvec Zhvec)",
        ));
    }
    let mut v = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    for (i, n) in names.iter().enumerate().take(toks.len() - 1) {
        v[i] = toks[i + 1]
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                r.err(
                    cl,
                    Some(n),
                    format!("CONTROL: '{}' is not a finite number", toks[i + 1]),
                )
            })?;
    }
    if !(v[1] > -1.0 && v[1] < 1.0) {
        return Err(r.err(
            cl,
            Some("Xhinge"),
            format!(
                "hinge chord fraction must be in (-1, 1) (negative: leading-edge control hinged at |Xhinge|), got {}",
                v[1]
            ),
        ));
    }
    let h = [v[2], v[3], v[4]];
    // A zero hinge vector means "along the hinge line" (AVL's convention).
    let axis = if h == [0.0; 3] {
        None
    } else {
        Some(to_body(h))
    };
    Ok(ControlDef {
        name: toks[0].to_string(),
        gain: v[0],
        x_hinge: v[1],
        hinge_axis: axis,
        sign_duplicate: v[5],
    })
}

/// The coordinate points of an airfoil file as AVL reads one (`READBL`): an optional name line,
/// then "x y" pairs, one per line; reading stops at the first line that is not a pair of numbers
/// after the points began (AVL's element separator `999.9 999.9` included).
/// The coordinate file (AFILE airfoil, BFIL body outline) named on the next line, relative to
/// the .avl file's folder as AVL resolves it: its (x, y) points and its path for messages. An
/// empty or unreadable name is an error naming the line, `keyword` and the `kind` of file.
pub(super) fn coordinate_file(
    r: &mut Reader,
    keyword: &str,
    kind: &str,
) -> Result<(Vec<(f64, f64)>, String)> {
    let l = r.next_line(&format!("{kind} file name"))?;
    let (ln, name) = (l.no, afile_name(l.text).to_string());
    if name.is_empty() {
        return Err(r.err(ln, Some(keyword), format!("empty {kind} file name")));
    }
    let path = r.dir.map(|d| d.join(&name)).unwrap_or_else(|| name.into());
    // A size-capped read of a regular file, recorded as a protected input (crate::files).
    let text = crate::files::read_input_text(&path).map_err(|e| {
        r.err(
            ln,
            Some(keyword),
            format!("cannot read {kind} file '{}': {e}", path.display()),
        )
    })?;
    let source = path.display().to_string();
    Ok((airfoil_points(&text, &source)?, source))
}

fn airfoil_points(text: &str, source: &str) -> Result<Vec<(f64, f64)>> {
    let mut pts = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let toks: Vec<&str> = line.split_whitespace().collect();
        let pair = (toks.len() >= 2)
            .then(|| Some((toks[0].parse::<f64>().ok()?, toks[1].parse::<f64>().ok()?)))
            .flatten();
        match pair {
            Some((x, y)) if x.abs() >= 999.0 && y.abs() >= 999.0 => break,
            Some((x, y)) if x.is_finite() && y.is_finite() => pts.push((x, y)),
            Some(_) => {
                return Err(Error::parse(
                    source,
                    Some(i + 1),
                    None,
                    "airfoil coordinates must be finite",
                ));
            }
            None if i == 0 || toks.is_empty() => {}
            None if pts.is_empty() => {}
            None => {
                return Err(Error::parse(
                    source,
                    Some(i + 1),
                    None,
                    format!("expected an 'x y' coordinate pair, found '{}'", line.trim()),
                ));
            }
        }
    }
    Ok(pts)
}
