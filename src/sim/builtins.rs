//! The built-in schemes as registry entries: each pairs an observer with a control law
//! ([`crate::gnc::scheme`]) and builds it from the scenario's gains tables (Table I for the
//! finite-time laws and observer (42), Table II for backstepping and observer (50)).

use crate::gnc::scheme::{BacksteppingScheme, Composed, FtObserverBackstepping, FtOutputFeedback, FtStateFeedback, PassiveObserverFt};
use crate::gnc::control::FtLaws;
use crate::gnc::observer::Measured;
use crate::sim::scheme_def::{SchemeDef, def};
use crate::sim::scheme_name::builtin;

/// The built-in schemes, in the order listings show them.
pub fn all() -> Vec<std::sync::Arc<dyn SchemeDef>> {
    vec![
        std::sync::Arc::new(def(
            builtin::FT_OUTPUT,
            "finite-time observer (42) + finite-time laws (46), (47): the paper's scheme",
            |s, n| FtOutputFeedback::ft_output(&s.scheme.finite_time, n),
        )),
        std::sync::Arc::new(def(builtin::FT_STATE, "finite-time laws (35), (39) on the measured state", |s, n| {
            FtStateFeedback::ft_state(&s.scheme.finite_time, n)
        })),
        std::sync::Arc::new(def(
            builtin::BACKSTEPPING,
            "passive observer (50) + backstepping laws (48), (49): the paper's baseline",
            |s, n| BacksteppingScheme::backstepping(&s.scheme.backstepping, n),
        )),
        std::sync::Arc::new(def(
            builtin::FT_OBSERVER_BACKSTEPPING,
            "finite-time observer (42) + backstepping laws (48), (49)",
            |s, n| FtObserverBackstepping::ft_observer_backstepping(&s.scheme.finite_time, &s.scheme.backstepping, n),
        )),
        std::sync::Arc::new(def(builtin::PASSIVE_OBSERVER_FT, "passive observer (50) + finite-time laws (46), (47)", |s, n| {
            PassiveObserverFt::passive_observer_ft(&s.scheme.finite_time, &s.scheme.backstepping, n)
        })),
        std::sync::Arc::new(def(
            builtin::FT_STATE_DIFFERENTIATED,
            "finite-time laws (35), (39) with v^ differentiated from the measured position (the naive alternative to the observer)",
            |s, n| {
                Composed::new(crate::gnc::observer::differentiator::Differentiator { m1: n.m1 }, FtLaws::new(&s.scheme.finite_time, n))
            },
        )),
        std::sync::Arc::new(def(
            builtin::PID,
            "PID + quaternion PD with feed-forward and anti-windup on the measured state (baseline, not from the paper)",
            |s, n| Composed::new(Measured { m1: n.m1 }, crate::gnc::control::pid::Pid::new(s.scheme.pid, n)),
        )),
    ]
}
