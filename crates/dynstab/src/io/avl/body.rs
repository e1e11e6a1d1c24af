//! AVL's BODY block (Drela & Youngren, AVL user guide `avl_doc.txt`, "BODY"; `ainput.f`, read
//! as OptVL 2.5.0's copy reads it):
//!
//! ```text
//! BODY
//! Fuse pod                  name
//! 12  1.0                   Nbody  Bspace
//! YDUPLICATE                (optional) image body about Y = Ydupl
//! 0.0
//! SCALE                     (optional) X, Y, Z scale factors
//! 1.0 1.0 1.0
//! TRANSLATE                 (optional) X, Y, Z offsets
//! -12.5 0.0 -1.4
//! BFIL                      body outline file (airfoil format), x along the body, y up
//! fuseBD.dat
//! ```
//!
//! The block ends at the next SURFACE, BODY or EOF. Nothing else is accepted inside it: AVL
//! reads ANGLE and BSEC there without applying them to the body (OptVL's `MAKEBODY` never uses
//! body sections; a body ANGLE goes to no surface), and the optional x/c limits of BFIL are read
//! but not applied; dynstab refuses all three by name rather than ignore them. The outline gives
//! the node positions and radii as AVL's `MAKEBODY` makes them ([`Body::from_shape`]). Axes: AVL
//! X aft, Z up; body axes (x, y, z) = (−X, Y, −Z).

use super::surface::coordinate_file;
use super::{Reader, count, keyword};
use crate::Result;
use crate::geometry::body::{Body, BodyPlacement, BodyShape};
use crate::geometry::camber_avl;

/// Reads one BODY block (the `BODY` line already consumed; its line number `line`), returning
/// the body and, with YDUPLICATE, its image. `y_image` is true when the header sets iYsym ≠ 0.
pub(super) fn read_body(r: &mut Reader, line: usize, y_image: bool) -> Result<Vec<Body>> {
    let name = r.next_line("BODY name")?.text.to_string();
    let (counts_line, v) = r.numbers(&["Nbody", "Bspace"], 2, "BODY Nbody Bspace line")?;
    let &[nbody, spacing, ..] = v.as_slice() else {
        return Err(r.err(counts_line, Some("Nbody"), "expected Nbody and Bspace"));
    };
    let n_nodes = count(nbody, &r.file, counts_line, "Nbody")?;
    if n_nodes < 2 {
        return Err(r.err(
            counts_line,
            Some("Nbody"),
            format!(
                "body '{name}' needs at least 2 nodes (one source line segment), got {n_nodes}"
            ),
        ));
    }
    let mut place = BodyPlacement {
        n_nodes,
        spacing,
        scale: [1.0; 3],
        translate: [0.0; 3],
    };
    let mut duplicate: Option<(usize, f64)> = None;
    let mut shape: Option<BodyShape> = None;
    while let Some(l) = r.peek() {
        let (no, text) = (l.no, l.text);
        let Some(kw) = keyword(text) else {
            return Err(r.err(
                no,
                None,
                format!("in BODY '{name}': expected a keyword (YDUPLICATE, SCALE, TRANSLATE, BFIL), found '{text}'"),
            ));
        };
        match kw.as_str() {
            "SURF" | "BODY" | "EOF" | "END" => break,
            "YDUP" => {
                r.pos += 1;
                let (yl, y) = r.numbers(&["Ydupl"], 1, "YDUPLICATE value")?;
                let &[y0, ..] = y.as_slice() else {
                    return Err(r.err(yl, Some("Ydupl"), "expected the YDUPLICATE value"));
                };
                if y_image && y0 == 0.0 {
                    return Err(r.err(
                        yl,
                        Some("Ydupl"),
                        format!("body '{name}': iYsym ≠ 0 and YDUPLICATE 0.0 both describe the image in y = 0 (AVL refuses the file); use one or the other"),
                    ));
                }
                duplicate = Some((yl, y0));
            }
            "SCAL" => {
                r.pos += 1;
                place.scale = three(r, &["Xscale", "Yscale", "Zscale"], "body SCALE")?;
            }
            "TRAN" => {
                r.pos += 1;
                place.translate = three(r, &["dX", "dY", "dZ"], "body TRANSLATE")?;
            }
            "BFIL" => {
                r.pos += 1;
                if text.split_whitespace().count() > 1 {
                    return Err(r.err(
                        no,
                        Some("BFIL"),
                        "BFIL x/c limits: AVL reads them but does not apply them to a body; remove them",
                    ));
                }
                shape = Some(read_outline(r, no)?);
            }
            _ => {
                return Err(r.err(
                    no,
                    Some(&kw),
                    format!(
                        "keyword '{}' is not allowed in BODY '{name}' (a body takes YDUPLICATE, SCALE, TRANSLATE and BFIL{})",
                        text.split_whitespace().next().unwrap_or(""),
                        match kw.as_str() {
                            "ANGL" | "BSEC" => "; AVL reads this one there but does not apply it to the body",
                            _ => "",
                        }
                    ),
                ));
            }
        }
    }
    let Some(shape) = shape else {
        return Err(r.err(
            line,
            Some("BFIL"),
            format!(
                "BODY '{name}' has no BFIL (body outline file): AVL needs one to shape the body"
            ),
        ));
    };
    let body = Body::from_shape(&name, &shape, &place)
        .map_err(|e| r.err(line, Some("BODY"), e.to_string()))?;
    let Some((yl, y0)) = duplicate else {
        return Ok(vec![body]);
    };
    // AVL's check: a body on the plane it would be duplicated about.
    let [_, y_translate, _] = place.translate;
    if y0 == 0.0 && y_translate == 0.0 {
        return Err(r.err(
            yl,
            Some("Ydupl"),
            format!("body '{name}' lies on y = 0 and YDUPLICATE 0.0 would duplicate it onto itself (AVL: \"Cannot duplicate body on symmetry plane\")"),
        ));
    }
    let image = body.mirrored(y0);
    Ok(vec![body, image])
}

/// The three values of a SCALE or TRANSLATE line.
fn three(r: &mut Reader, names: &[&str; 3], what: &str) -> Result<[f64; 3]> {
    let (line, v) = r.numbers(names, 3, what)?;
    let &[a, b, c, ..] = v.as_slice() else {
        let [first, ..] = names;
        return Err(r.err(line, Some(first), format!("{what}: expected three values")));
    };
    Ok([a, b, c])
}

/// The BFIL file name line and the outline it names, as AVL's `READBL` + `GETCAM` (50
/// stations, not normalised) read it; `line` is the BFIL keyword's line.
fn read_outline(r: &mut Reader, line: usize) -> Result<BodyShape> {
    let (points, source) = coordinate_file(r, "BFIL", "body")?;
    if points.len() <= 2 {
        return Err(r.err(
            line,
            Some("BFIL"),
            format!(
                "body file '{source}' has {} points (AVL needs more than 2)",
                points.len()
            ),
        ));
    }
    let (x, y, thickness) = camber_avl::mean_line(&points, false, &source)?;
    Ok(BodyShape { x, y, thickness })
}
