//! Built-in example aircraft, embedded in the binary and also shipped as files in `examples/`.

/// (name, one-line description, TOML text).
const EXAMPLES: [(&str, &str, &str); 3] = [
    (
        "seed2-fighter",
        "appendix aircraft of Khandey et al. (6-DOF 3-2-1-1 study), 296 m/s at 2400 m",
        include_str!("../../../../examples/seed2-fighter.toml"),
    ),
    (
        "navion",
        "Ryan Navion, sea level, 53.6 m/s (Nelson's textbook example with published modes)",
        include_str!("../../../../examples/navion.toml"),
    ),
    (
        "roll-spiral-demo",
        "synthetic Navion variant with a coupled roll-spiral oscillation (mode-naming example)",
        include_str!("../../../../examples/roll-spiral-demo.toml"),
    ),
];

/// The TOML text of a built-in example, if `name` is one.
pub fn get(name: &str) -> Option<&'static str> {
    EXAMPLES.iter().find(|e| e.0 == name).map(|e| e.2)
}

/// Names of all built-in examples.
pub fn names() -> Vec<&'static str> {
    EXAMPLES.iter().map(|e| e.0).collect()
}

/// (name, description) of all built-in examples.
pub fn list() -> Vec<(&'static str, &'static str)> {
    EXAMPLES.iter().map(|e| (e.0, e.1)).collect()
}

#[cfg(test)]
mod tests {
    use crate::aircraft::Aircraft;

    #[test]
    fn every_builtin_parses() {
        for name in super::names() {
            let a = Aircraft::load_named_or_file(name).unwrap();
            assert_eq!(a.name, name);
        }
    }
}
