//! The integrator's state taken and put back (docs/theory.md §14–15): a plate sliding on the
//! floor with friction until it sticks, stopped while it slides and
//! restored into a new integrator, goes on with bitwise the states, velocities, contact
//! forces and step reports of the uninterrupted run; a snapshot of another model, or without
//! the contact the integrator has, is refused and leaves the integrator as it was.
//!
//! Plate 10 × 10 × 0.5 mm of 4 × 4 cells, E = 1 MPa, ρ = 1000 kg/m³, g = 9.81 m/s², μ = 0.3,
//! lying on the floor with a tangential velocity of 5 mm/s (it stops after v/(μg) = 1.7 ms),
//! steps adapted from 0.5 ms.

mod contact_support;

use contact_support::{floor, plate, DENSITY, G};
use lce_fem::contact::Friction;
use lce_fem::dynamics::{Dynamics, DynamicsSettings, StepReport};
use lce_fem::model::{ShellModel, ShellState};
use nalgebra::Vector3;

fn sliding<'m>(model: &'m ShellModel) -> Dynamics<'m> {
    let mut settings = DynamicsSettings::new(DENSITY, 5e-4);
    settings.gravity = Vector3::new(0.0, 0.0, -G);
    let illumination = vec![0.0; model.n_cells()];
    let mut d = Dynamics::with_contact(
        model,
        &illumination,
        Box::new(|_: f64| 1.0),
        settings,
        &floor(Friction::uniform(0.3)),
    )
    .unwrap();
    let start = ShellState::reference(&model.mesh);
    let mut velocity = vec![0.0; 6 * model.mesh.n_nodes()];
    for v in velocity.chunks_mut(6) {
        v[0] = 5e-3;
    }
    d.start(0.0, start, velocity).unwrap();
    d
}

fn run(d: &mut Dynamics, end: f64) -> Vec<StepReport> {
    let mut reports = Vec::new();
    d.advance_to(end, &mut |r| reports.push(*r)).unwrap();
    reports
}

#[test]
fn a_restored_run_goes_on_bitwise_as_the_uninterrupted_one() {
    let model = plate(4, &[]);
    let mut whole = sliding(&model);
    let first = run(&mut whole, 0.001);
    let rest = run(&mut whole, 0.01);
    let mut split = sliding(&model);
    assert_eq!(run(&mut split, 0.001), first);
    let snapshot = split.snapshot();
    let touched = snapshot.contact.as_ref().unwrap().output.force.z;
    println!(
        "{} + {} steps; contact force at the stop {touched:.3e} N; reports {:?}",
        first.len(),
        rest.len(),
        rest.iter()
            .map(|r| (r.iterations, r.updates, r.rejected))
            .collect::<std::collections::BTreeSet<_>>()
    );
    assert!(touched > 0.0, "the plate is on the floor at the stop");
    assert!(snapshot.velocity[0] > 0.0, "and slides");
    let mut resumed = sliding(&model);
    resumed.restore(snapshot.clone()).unwrap();
    assert_eq!(resumed.snapshot(), snapshot);
    assert_eq!(run(&mut resumed, 0.01), rest);
    assert_eq!(resumed.snapshot(), whole.snapshot());
    let (a, b) = (resumed.motion(), whole.motion());
    assert_eq!(a.state, b.state);
    assert_eq!(a.velocity, b.velocity);
    assert_eq!(a.contact, b.contact);

    // a snapshot of another mesh, or without contact, is refused
    let other = plate(2, &[]);
    let mut wrong = sliding(&other);
    let kept = wrong.snapshot();
    assert!(wrong.restore(snapshot.clone()).is_err());
    let mut bare = snapshot;
    bare.contact = None;
    let mut same = sliding(&model);
    let before = same.snapshot();
    assert!(same.restore(bare).is_err());
    assert_eq!(same.snapshot(), before);
    assert_eq!(wrong.snapshot(), kept);
}
