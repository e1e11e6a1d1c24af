//! Reading AVL geometry (`.avl`), mass (`.mass`, in `mass.rs`) and run-case (`.run`, in
//! [`run`]) files.
//!
//! The format is described in Drela & Youngren's AVL user guide (`avl_doc.txt`). AVL's geometry
//! axes are X aft, Y right, Z up; dynstab's body axes are x forward, y right, z down, so points
//! and axis vectors map by (x, y, z) = (−X, Y, −Z) — a proper rotation (180° about y), so
//! right-handed rotation senses (incidence, hinge deflections) are preserved unchanged.
//!
//! Supported keywords: SURFACE, SECTION, YDUPLICATE (about Y = 0), SCALE, TRANSLATE, ANGLE,
//! NACA, AFILE, AIRFOIL, CONTROL, COMPONENT/INDEX, NOWAKE, NOLOAD, CLAF (value 1 only) and
//! CDCL and NOALBE (applied as AVL applies them, docs/vlm.md), and BODY blocks (YDUPLICATE,
//! SCALE, TRANSLATE, BFIL: slender bodies, `body.rs` and docs/vlm.md). DESIGN and any other keyword
//! are errors naming the line. Keywords are recognised by their first four letters, as AVL does.
//!
//! The header's `iYsym iZsym Zsym` become [`Images`]: iYsym = ±1 an image in y = 0 (wall or
//! free surface), iZsym = ±1 one in the plane AVL-Z = Zsym, i.e. body z = −Zsym (ground plane or
//! free surface); values other than −1, 0, 1 are errors (AVL would take their sign).

mod body;
mod mass;
pub mod run;
mod surface;
pub mod write;

use std::path::Path;

pub use mass::{MassDistribution, parse_mass, read_mass};
pub use run::{AvlRunCase, parse_run, read_run, select_case};
pub use write::{avl_text, mass_text};

use crate::geometry::{Discretization, Geometry, ImagePlane, Images, Reference};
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
    /// The title (the first line that is not a comment; it may contain any characters) and a
    /// reader over the non-blank, comment-stripped lines after it.
    fn new(text: &'a str, source: &str, dir: Option<&'a Path>) -> Result<(&'a str, Reader<'a>)> {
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
        let reader = Reader {
            file: source.to_string(),
            lines,
            pos: 0,
            dir,
        };
        Ok((title, reader))
    }

    fn err(&self, line: usize, field: Option<&str>, msg: impl Into<String>) -> Error {
        Error::parse(&self.file, Some(line), field, msg)
    }

    fn peek(&self) -> Option<&Line<'a>> {
        self.lines.get(self.pos)
    }

    fn next_line(&mut self, what: &str) -> Result<&Line<'a>> {
        // No line after the title: the file ends there, and no line number is known.
        let last = self.lines.last().map(|l| l.no);
        let l = self.lines.get(self.pos).ok_or_else(|| {
            Error::parse(
                &self.file,
                last,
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
    let text = crate::files::read_input_text(path)?;
    parse_avl(&text, &path.display().to_string(), path.parent())
}

/// Parses AVL geometry text. `source` names it in messages; `dir` resolves AFILE names.
pub fn parse_avl(text: &str, source: &str, dir: Option<&Path>) -> Result<Geometry> {
    // Old Mac (CR-only) and mixed line ends: one line per CR, CRLF or LF, so line numbers are
    // the ones an editor shows (a CR-only file was one line, reported as "line 0").
    let normalised;
    let text = if text.contains('\r') {
        normalised = text.replace("\r\n", "\n").replace('\r', "\n");
        normalised.as_str()
    } else {
        text
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let (title, mut r) = Reader::new(text, source, dir)?;
    let header = read_header(&mut r)?;
    let mut notes = Vec::new();
    let mut surfaces = Vec::new();
    let mut bodies = Vec::new();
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
                surfaces.push(surface::read_surface(&mut r, &mut notes)?);
            }
            // AVL's EOF keyword ends the input; a closing END line (AVL ignores it) does too.
            "EOF" | "END" => {
                if kw == "END" {
                    notes.push(format!(
                        "{source}, line {no}: 'END' read as the end of the geometry (AVL ignores the line; nothing after it is read)"
                    ));
                }
                break;
            }
            "BODY" => {
                r.pos += 1;
                bodies.extend(body::read_body(&mut r, no, header.images.y.is_some())?);
            }
            "BFIL" => {
                return Err(r.err(
                    no,
                    Some("BFIL"),
                    "BFIL outside a BODY block (it gives a body's outline file)",
                ));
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
    image_notes(&header, &surfaces, source, &mut notes)?;
    let g = Geometry {
        name: strip(title).to_string(),
        mach: header.mach,
        cd_profile: header.cd_profile,
        reference: header.reference,
        surfaces,
        notes,
        discretization: Discretization::Avl,
        images: header.images,
        bodies,
    };
    g.validate()
        .map_err(|e| Error::parse(source, None, None, e.to_string()))?;
    Ok(g)
}

/// The header lines after the title: Mach, symmetry, reference values and point, optional CDp.
struct Header {
    mach: f64,
    reference: Reference,
    cd_profile: f64,
    /// Image planes (iYsym, iZsym, Zsym) and the line they are on.
    images: Images,
    images_line: usize,
}

fn read_header(r: &mut Reader) -> Result<Header> {
    let (_, mach) = r.numbers(&["Mach"], 1, "header Mach line")?;
    let (sym_line, sym) = r.numbers(&["iYsym", "iZsym", "Zsym"], 3, "header symmetry line")?;
    let plane = |v: f64, field: &str| -> Result<Option<ImagePlane>> {
        match v {
            0.0 => Ok(None),
            1.0 => Ok(Some(ImagePlane::Wall)),
            -1.0 => Ok(Some(ImagePlane::FreeSurface)),
            _ => Err(r.err(
                sym_line,
                Some(field),
                format!("{field} must be -1 (free surface), 0 (no image) or 1 (wall), got {v}"),
            )),
        }
    };
    let images = Images {
        y: plane(sym[0], "iYsym")?,
        z: plane(sym[1], "iZsym")?,
        // AVL's Zsym is a height along its z (up): body z is down.
        z_plane: -sym[2],
    };
    let (_, refs) = r.numbers(&["Sref", "Cref", "Bref"], 3, "header reference line")?;
    let (_, xref) = r.numbers(&["Xref", "Yref", "Zref"], 3, "header reference point line")?;
    let mut cd_profile = 0.0;
    if let Some(l) = r.peek()
        && keyword(l.text).is_none()
    {
        cd_profile = r.numbers(&["CDp"], 1, "header CDp line")?.1[0];
    }
    Ok(Header {
        mach: mach[0],
        reference: Reference {
            area: refs[0],
            chord: refs[1],
            span: refs[2],
            point: to_body([xref[0], xref[1], xref[2]]),
        },
        cd_profile,
        images,
        images_line: sym_line,
    })
}

/// Checks the surfaces against the image planes (AVL stops on a YDUPLICATE about y = 0 with
/// iYsym ≠ 0: the two describe the same image twice) and states what the images mean.
fn image_notes(
    header: &Header,
    surfaces: &[crate::geometry::Surface],
    source: &str,
    notes: &mut Vec<String>,
) -> Result<()> {
    let images = header.images;
    let at = format!("{source}, line {}", header.images_line);
    if images.y.is_some()
        && let Some(s) = surfaces.iter().find(|s| s.mirror_y == Some(0.0))
    {
        return Err(Error::parse(
            source,
            Some(header.images_line),
            Some("iYsym"),
            format!(
                "iYsym ≠ 0 and surface '{}' has YDUPLICATE 0.0: both describe the image in y = 0 \
                 (AVL refuses the file); use one or the other",
                s.name
            ),
        ));
    }
    match images.y {
        Some(ImagePlane::Wall) => notes.push(format!(
            "{at}: iYsym = 1: the geometry is one half (y ≥ 0) of a configuration symmetric \
             about y = 0, closed by its mirror image (a wall at y = 0, AVL's rule). As AVL \
             reports them, CL, CD, Cm and their derivatives are the half's loads doubled, and \
             CY, Cl, Cn and every derivative of them are zero by construction (not computed): \
             the β, p and r derivatives describe the half geometry beside a wall, not the \
             aircraft in asymmetric flight. For lateral derivatives use iYsym = 0 with \
             YDUPLICATE"
        )),
        Some(ImagePlane::FreeSurface) => notes.push(format!(
            "{at}: iYsym = -1: image of opposite sense in y = 0 (a free surface, antisymmetric \
             flow, AVL's rule); the loads reported are those of the real surfaces only (not \
             doubled), as AVL reports them"
        )),
        None => {}
    }
    if let Some(kind) = images.z {
        notes.push(format!(
            "{at}: iZsym = {}: image in the plane Z = {} (AVL's Zsym, AVL's Z up): {}; the plane \
             is fixed in body axes (it tilts with the aircraft as α changes, AVL's rule), and the \
             loads reported are those of the real surfaces only",
            kind.sign(),
            -images.z_plane,
            match kind {
                ImagePlane::Wall => {
                    "a ground plane (ground effect by the image method; a span efficiency above 1 is then expected)"
                }
                ImagePlane::FreeSurface => "a free surface (image of opposite sense)",
            }
        ));
    }
    Ok(())
}
