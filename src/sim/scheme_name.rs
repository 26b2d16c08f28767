//! The one name type of schemes, [`SchemeName`], and the built-in schemes' names, spelled once
//! here ([`builtin`]): the registry ([`crate::sim::registry`]) checks a name made from text
//! (`SchemeName::new`), and the built-in entries ([`crate::sim::builtins`]) are registered
//! under these names.

use std::borrow::Cow;

use serde::{Serialize, Serializer};

/// The built-in schemes' names.
pub mod builtin {
    /// Observer (42) + (46), (47), the paper's scheme.
    pub const FT_OUTPUT: &str = "ft-output";
    /// (35), (39) on the measured state.
    pub const FT_STATE: &str = "ft-state";
    /// Observer (50) + (48), (49), the paper's baseline.
    pub const BACKSTEPPING: &str = "backstepping";
    /// Observer (42) + (48), (49).
    pub const FT_OBSERVER_BACKSTEPPING: &str = "ft-observer-backstepping";
    /// Observer (50) + (46), (47).
    pub const PASSIVE_OBSERVER_FT: &str = "passive-observer-ft";
    /// The PID baseline on the measured state (not from the paper).
    pub const PID: &str = "pid";
    /// (35), (39) with `v` differentiated from the measured position.
    pub const FT_STATE_DIFFERENTIATED: &str = "ft-state-differentiated";
}

/// The name of a registered scheme (checked when made from text).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct SchemeName(Cow<'static, str>);

impl SchemeName {
    /// A name known to be registered (`new`, in the registry, checks it).
    pub(crate) fn owned(name: &str) -> Self {
        SchemeName(Cow::Owned(name.into()))
    }

    /// [`builtin::FT_OUTPUT`], the paper's scheme.
    pub const FT_OUTPUT: SchemeName = SchemeName(Cow::Borrowed(builtin::FT_OUTPUT));
    /// [`builtin::FT_STATE`].
    pub const FT_STATE: SchemeName = SchemeName(Cow::Borrowed(builtin::FT_STATE));
    /// [`builtin::BACKSTEPPING`], the paper's baseline.
    pub const BACKSTEPPING: SchemeName = SchemeName(Cow::Borrowed(builtin::BACKSTEPPING));
    /// [`builtin::FT_OBSERVER_BACKSTEPPING`].
    pub const FT_OBSERVER_BACKSTEPPING: SchemeName = SchemeName(Cow::Borrowed(builtin::FT_OBSERVER_BACKSTEPPING));
    /// [`builtin::PASSIVE_OBSERVER_FT`].
    pub const PASSIVE_OBSERVER_FT: SchemeName = SchemeName(Cow::Borrowed(builtin::PASSIVE_OBSERVER_FT));
    /// [`builtin::PID`] (not from the paper).
    pub const PID: SchemeName = SchemeName(Cow::Borrowed(builtin::PID));
    /// [`builtin::FT_STATE_DIFFERENTIATED`].
    pub(crate) const FT_STATE_DIFFERENTIATED: SchemeName = SchemeName(Cow::Borrowed(builtin::FT_STATE_DIFFERENTIATED));

    /// The six schemes the studies compare: every built-in but `ft-state-differentiated`.
    pub const ALL: [SchemeName; 6] = [
        SchemeName::FT_OUTPUT,
        SchemeName::FT_STATE,
        SchemeName::BACKSTEPPING,
        SchemeName::FT_OBSERVER_BACKSTEPPING,
        SchemeName::PASSIVE_OBSERVER_FT,
        SchemeName::PID,
    ];

    /// The paper's schemes: its two and the state-feedback laws.
    pub const PAPER: [SchemeName; 3] = [SchemeName::FT_OUTPUT, SchemeName::FT_STATE, SchemeName::BACKSTEPPING];

    /// The name.
    pub fn name(&self) -> &str {
        &self.0
    }
}

impl From<&SchemeName> for SchemeName {
    fn from(n: &SchemeName) -> Self {
        n.clone()
    }
}

impl std::fmt::Display for SchemeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Serialised as its name (configuration hashes are those of the name alone).
impl Serialize for SchemeName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.0)
    }
}
