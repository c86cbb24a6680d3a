//! The registry opens every model by name as a trait object whose results are the generic
//! study's, resolved as the front ends resolve parameters.

use squeal_analysis::{Assignment, Axis, Count, NullSink, Silent, SimRequest, Study};
use squeal_models::NegativeDamping;
use squeal_registry::{open, DEFAULT_MODEL, MODELS};

#[test]
fn every_registered_model_opens_behind_the_trait_object() {
    for (name, doc) in MODELS {
        let s = open(name, None, &[]).unwrap().unwrap();
        assert_eq!(s.model(), *name);
        assert_eq!(s.doc(), *doc);
        assert_eq!(s.n_state(), 2 * s.n2() + s.n1());
        assert_eq!(s.parameter_values().len(), s.param_info().len());
        assert!(
            s.default_map_axes().is_some(),
            "{name} declares its map axes"
        );
    }
    assert!(open("no_such_model", None, &[]).is_none());
    assert!(MODELS.iter().any(|(n, _)| *n == DEFAULT_MODEL));
}

#[test]
fn the_trait_object_gives_the_generic_results() {
    let sets = [Assignment::number("P_net".to_string(), 2500.0)];
    let any = open("negative_damping", None, &sets).unwrap().unwrap();
    let generic = Study::<NegativeDamping>::defaults()
        .unwrap()
        .with(&[("P_net".to_string(), 2500.0)])
        .unwrap();
    assert_eq!(any.parameter_values(), generic.parameter_values());
    assert_eq!(
        any.operating_points().unwrap(),
        generic.operating_points().unwrap()
    );
    let [x, y] = any.default_map_axes().unwrap();
    let (x, y) = (
        Axis::new(x.name, x.values[..5].to_vec()),
        Axis::new(y.name, y.values[..4].to_vec()),
    );
    assert_eq!(
        any.map(&x, &y, Count::Reduced, &Silent).unwrap(),
        generic.map(&x, &y, &Silent).unwrap()
    );
    let req = SimRequest::new(0.05, 1e-4);
    let a = any.simulate(&req, &mut NullSink, &Silent).unwrap();
    let b = generic.simulate(&req, &mut NullSink, &Silent).unwrap();
    assert_eq!(a.summary, b.summary);
}

#[test]
fn a_bad_assignment_is_the_resolution_error() {
    let sets = [Assignment::number("no_such_param".to_string(), 1.0)];
    let e = match open("single_wheel", None, &sets).unwrap() {
        Ok(_) => panic!("an unknown parameter resolves"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("no_such_param"), "{e}");
}

#[test]
fn units_and_instances_come_from_the_model() {
    let s = open("wheel_pair", None, &[]).unwrap().unwrap();
    assert_eq!(s.instances(), ["fore", "aft"]);
    // a per-instance parameter by its full and by its plain name
    let unit = s.unit_of("fore.d_e");
    assert!(!unit.is_empty());
    assert_eq!(s.unit_of("d_e"), unit);
    assert_eq!(s.unit_of("no_such_param"), "");
    let single = open("single_wheel", None, &[]).unwrap().unwrap();
    assert!(single.instances().is_empty());
    assert!(single.has_contacts());
    let nd = open("negative_damping", None, &[]).unwrap().unwrap();
    assert!(!nd.has_contacts());
}
