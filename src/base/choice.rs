//! Enumerations chosen by name: a plant, a coupling, a discretisation, a saturation mode, a
//! camera. Each lists its variants once, with the name files and the command line use (the
//! kebab-case name serde writes) and a one-line description; the command line builds its parser
//! and its help from that list, so the library needs no command-line crate.

/// An enumeration whose variants are chosen by name.
pub trait Choice: Copy + PartialEq + Send + Sync + 'static {
    /// Every variant, with its name and a one-line description, in the order help lists them.
    const CHOICES: &'static [(Self, &'static str, &'static str)];

    /// The variant of that name (exact, case-sensitive), if any.
    fn from_name(name: &str) -> Option<Self> {
        Self::CHOICES.iter().find(|(_, n, _)| *n == name).map(|(v, _, _)| *v)
    }
}
