//! The enumerations chosen by name (`ftauv::base::choice::Choice`): the names the command line
//! offers are the names the files use (serde's), each names one variant, and each variant's
//! own `name()` (where it has one) is the same.

use ftauv::base::choice::Choice;
use ftauv::gnc::control::discrete::Discretization;
use ftauv::gnc::control::saturation::SaturationMode;
use ftauv::model::plant::Coupling;
use ftauv::outputs::video::CameraMode;
use ftauv::sim::experiment::PlantKind;

fn names_are_the_files<T: Choice + serde::Serialize + std::fmt::Debug>(count: usize) {
    assert_eq!(T::CHOICES.len(), count, "{}: a variant missing from CHOICES", std::any::type_name::<T>());
    for (i, (v, name, help)) in T::CHOICES.iter().enumerate() {
        assert_eq!(serde_json::to_value(v).unwrap(), serde_json::Value::String(name.to_string()), "{v:?}");
        assert_eq!(T::from_name(name), Some(*v), "{name}");
        assert!(!help.is_empty() && !help.ends_with('.'), "{name}: help is one line without a full stop (clap's style)");
        assert!(T::CHOICES[..i].iter().all(|(w, n, _)| w != v && n != name), "{name} listed twice");
    }
    assert_eq!(T::from_name("no-such-name"), None);
    assert_eq!(T::from_name(&T::CHOICES[0].1.to_uppercase()), None, "names are exact");
}

#[test]
fn every_choice_is_named_as_in_files() {
    // the counts are the enums' variants: a new variant fails here until it is listed
    names_are_the_files::<PlantKind>(2);
    names_are_the_files::<Coupling>(2);
    names_are_the_files::<Discretization>(2);
    names_are_the_files::<SaturationMode>(2);
    names_are_the_files::<CameraMode>(2);
    for (v, n, _) in PlantKind::CHOICES {
        assert_eq!(v.name(), *n);
    }
    for (v, n, _) in Coupling::CHOICES {
        assert_eq!(v.name(), *n);
    }
    for (v, n, _) in Discretization::CHOICES {
        assert_eq!(v.name(), *n);
    }
}
