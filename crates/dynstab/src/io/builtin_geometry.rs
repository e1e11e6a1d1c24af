//! The built-in named geometries: AVL files from `examples/`, embedded so the binary carries them.

use crate::Result;
use crate::geometry::Geometry;

/// (name, AVL text) of every built-in geometry.
const EXAMPLES: [(&str, &str); 5] = [
    ("uav", include_str!("../../../../examples/uav.avl")),
    (
        "uav-vtail35",
        include_str!("../../../../examples/uav-vtail35.avl"),
    ),
    (
        "uav-vtail47",
        include_str!("../../../../examples/uav-vtail47.avl"),
    ),
    (
        "uav-vtail55",
        include_str!("../../../../examples/uav-vtail55.avl"),
    ),
    (
        "transport",
        include_str!("../../../../examples/transport.avl"),
    ),
];

/// Names of the built-in geometries.
pub const NAMES: [&str; 5] = [
    "uav",
    "uav-vtail35",
    "uav-vtail47",
    "uav-vtail55",
    "transport",
];

/// The AVL text of a built-in geometry.
pub fn text(name: &str) -> Option<&'static str> {
    EXAMPLES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// A built-in geometry by name (`None` if there is none of that name).
pub fn by_name(name: &str) -> Option<Result<Geometry>> {
    text(name).map(|t| super::avl::parse_avl(t, &format!("built-in geometry '{name}'"), None))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_is_an_embedded_geometry_that_parses() {
        assert_eq!(NAMES.len(), EXAMPLES.len());
        for name in NAMES {
            let g = by_name(name).expect("listed name is embedded").unwrap();
            assert!(!g.surfaces.is_empty(), "{name}");
        }
        assert!(by_name("no-such-geometry").is_none());
    }
}
