//! Slender bodies (AVL's BODY): a line of source and doublet segments along the body's axis,
//! with the radius at each node (Drela & Youngren, AVL 3.x user guide `avl_doc.txt`, "Body
//! modeling"; `amake.f` `MAKEBODY`, `BDUPL`).
//!
//! The geometry is only the line: node positions (body axes) and radii. The flow model
//! (source and doublet strengths, their velocities, the body's loads) is in
//! `aero::vlm::body`.

use super::camber_avl::akima;
use super::spacing::avl_spacer;
use crate::{Error, Result};

/// A body's shape as AVL keeps it from its body file (`BFIL`): the mean ("thread") line and
/// the thickness of the file's outline at 50 stations, in the file's own coordinates
/// (x along the body, y up), not normalised (AVL's `GETCAM` with `LNORM` false).
#[derive(Debug, Clone, PartialEq)]
pub struct BodyShape {
    /// Stations along the body, file units (leading point first).
    pub x: Vec<f64>,
    /// Mean-line height at each station, file units.
    pub y: Vec<f64>,
    /// Thickness (twice the radius) at each station, file units.
    pub thickness: Vec<f64>,
}

/// One slender body: the source/doublet line and its radii.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name (AVL: the line after `BODY`; an image gets " (YDUP)" appended, as AVL names it).
    pub name: String,
    /// Line nodes, body axes (x forward, y right, z down), m. At least two.
    pub nodes: Vec<[f64; 3]>,
    /// Body radius at each node, m.
    pub radii: Vec<f64>,
}

/// How a body file's outline is placed (the BODY block's values, AVL's units and axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPlacement {
    /// Number of nodes along the line (AVL's Nbody), ≥ 2.
    pub n_nodes: usize,
    /// AVL's spacing parameter of the nodes (Bspace).
    pub spacing: f64,
    /// SCALE factors X, Y, Z (AVL geometry axes).
    pub scale: [f64; 3],
    /// TRANSLATE offsets X, Y, Z (AVL geometry axes: X aft, Z up).
    pub translate: [f64; 3],
}

impl Body {
    /// The body line as AVL's `MAKEBODY` (OptVL 2.5.0's copy) builds it: `n_nodes` fractions
    /// of AVL's `SPACER` law (end fractions set to exactly 0 and 1) between the first and last
    /// stations of the shape; at each, the Akima-interpolated mean line gives the node
    /// X = Tx + Sx·x, Y = Ty, Z = Tz + Sz·y (AVL axes) and the thickness t the radius
    /// √(Sy·Sz)·t/2. Nodes are returned in body axes, (x, y, z) = (−X, Y, −Z).
    pub fn from_shape(name: &str, shape: &BodyShape, place: &BodyPlacement) -> Result<Body> {
        let m = shape.x.len();
        if m < 2 || shape.y.len() != m || shape.thickness.len() != m {
            return Err(Error::InvalidInput(format!(
                "body '{name}': its shape needs at least two stations"
            )));
        }
        if place.n_nodes < 2 {
            return Err(Error::InvalidInput(format!(
                "body '{name}': needs at least 2 nodes, got {}",
                place.n_nodes
            )));
        }
        if place.scale[1] * place.scale[2] < 0.0 {
            // AVL would take the square root of a negative number (radius NaN).
            return Err(Error::InvalidInput(format!(
                "body '{name}': SCALE Y and Z of opposite signs (the radius scales with √(Sy·Sz))"
            )));
        }
        let mut frac = avl_spacer(place.n_nodes, place.spacing);
        frac[0] = 0.0;
        frac[place.n_nodes - 1] = 1.0;
        let (x0, x1) = (shape.x[0], shape.x[m - 1]);
        let [sx, sy, sz] = place.scale;
        let [tx, ty, tz] = place.translate;
        let radius_scale = (sy * sz).sqrt();
        let mut nodes = Vec::with_capacity(place.n_nodes);
        let mut radii = Vec::with_capacity(place.n_nodes);
        for f in frac {
            let xv = x0 + (x1 - x0) * f;
            let (yv, _) = akima(&shape.x, &shape.y, xv);
            let (tv, _) = akima(&shape.x, &shape.thickness, xv);
            // AVL axes (X aft, Z up) → body axes.
            nodes.push([-(tx + sx * xv), ty, -(tz + sz * yv)]);
            radii.push(radius_scale * 0.5 * tv);
        }
        let body = Body {
            name: name.to_string(),
            nodes,
            radii,
        };
        body.validate()?;
        Ok(body)
    }

    /// Checks the line is usable: finite nodes and radii, radii ≥ 0, at least two nodes.
    pub fn validate(&self) -> Result<()> {
        if self.nodes.len() < 2 || self.radii.len() != self.nodes.len() {
            return Err(Error::InvalidInput(format!(
                "body '{}': needs at least two nodes with one radius each",
                self.name
            )));
        }
        if self.nodes.iter().flatten().any(|v| !v.is_finite())
            || self.radii.iter().any(|r| !r.is_finite())
        {
            return Err(Error::InvalidInput(format!(
                "body '{}': node positions and radii must be finite (is the body file's outline \
                 in the usual airfoil order: trailing point, upper side, leading point, lower side?)",
                self.name
            )));
        }
        if let Some(r) = self.radii.iter().find(|r| **r < 0.0) {
            return Err(Error::InvalidInput(format!(
                "body '{}': negative radius {r} (the body file's lower side lies above its upper \
                 side somewhere)",
                self.name
            )));
        }
        Ok(())
    }

    /// The image about the plane y = `y0` (AVL's `BDUPL`): nodes reflected, radii kept, the
    /// name with " (YDUP)" appended.
    pub fn mirrored(&self, y0: f64) -> Body {
        Body {
            name: format!("{} (YDUP)", self.name),
            nodes: self
                .nodes
                .iter()
                .map(|p| [p[0], 2.0 * y0 - p[1], p[2]])
                .collect(),
            radii: self.radii.clone(),
        }
    }

    /// The same body with every length multiplied by `k`.
    pub fn scaled(&self, k: f64) -> Body {
        Body {
            name: self.name.clone(),
            nodes: self.nodes.iter().map(|p| p.map(|v| v * k)).collect(),
            radii: self.radii.iter().map(|r| r * k).collect(),
        }
    }

    /// Volume of the frustums between the nodes, m³ (AVL's `VOLBDY`: π Δx (r₀² + r₀r₁ + r₁²)/3
    /// with Δx the segment's x extent).
    pub fn volume(&self) -> f64 {
        self.nodes
            .windows(2)
            .zip(self.radii.windows(2))
            .map(|(p, r)| {
                let dx = (p[1][0] - p[0][0]).abs();
                std::f64::consts::PI * dx * (r[0] * r[0] + r[0] * r[1] + r[1] * r[1]) / 3.0
            })
            .sum()
    }

    /// Length along x between the extreme nodes, m (AVL's `ELBDY`).
    pub fn length(&self) -> f64 {
        let (lo, hi) = self
            .nodes
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[0]), hi.max(p[0]))
            });
        hi - lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight shape of constant thickness: nodes on the translated axis, radius t/2 scaled
    /// by √(Sy·Sz), spacing fractions at the ends exactly 0 and 1.
    #[test]
    fn a_cylinder_shape_gives_its_axis_and_radius() {
        let x: Vec<f64> = (0..50).map(|i| i as f64 / 49.0 * 10.0).collect();
        let shape = BodyShape {
            y: vec![0.5; 50],
            thickness: vec![2.0; 50],
            x,
        };
        let place = BodyPlacement {
            n_nodes: 5,
            spacing: 0.0,
            scale: [2.0, 1.0, 4.0],
            translate: [1.0, 3.0, -1.0],
        };
        let b = Body::from_shape("c", &shape, &place).unwrap();
        for (i, p) in b.nodes.iter().enumerate() {
            let xv = 10.0 * i as f64 / 4.0;
            assert!((p[0] + (1.0 + 2.0 * xv)).abs() < 1e-12);
            assert_eq!(p[1], 3.0);
            assert!((p[2] + (-1.0 + 4.0 * 0.5)).abs() < 1e-12);
            assert!((b.radii[i] - 2.0).abs() < 1e-12);
        }
        // Cylinder of radius 2 and length 20: 80π.
        assert!((b.volume() - 80.0 * std::f64::consts::PI).abs() < 1e-9);
        assert!((b.length() - 20.0).abs() < 1e-12);
        let m = b.mirrored(0.0);
        assert_eq!(m.nodes[2][1], -3.0);
        assert_eq!(m.name, "c (YDUP)");
    }
}
