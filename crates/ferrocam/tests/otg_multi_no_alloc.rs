//! Multi-axis planning of constant-dynamics axes in continuous mode allocates nothing:
//! time and phase synchronisation, and the questions the result answers (a counting global
//! allocator sees no allocation on the test's thread).

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
#[path = "common/otg_cases.rs"]
mod otg_cases;

use counting_alloc::allocations_during;
use ferrocam::load::ConstantLoad;
use ferrocam::otg::{Input, Mode, MultiTrajectory, Sync, plan_multi_into};

#[test]
fn synchronised_planning_does_not_allocate() {
    let mut rng = otg_cases::Rng(0x0A11_0C00_0001);
    let set: Vec<[Input<ConstantLoad>; 3]> = (0..300)
        .map(|_| {
            let cases = [
                otg_cases::case(&mut rng),
                otg_cases::case(&mut rng),
                otg_cases::case(&mut rng),
            ];
            cases
                .each_ref()
                .map(|c| otg_cases::input(c, Mode::Continuous))
        })
        .collect();
    let rest: Vec<[Input<ConstantLoad>; 3]> = set
        .iter()
        .map(|axes| {
            (*axes).map(|mut a| {
                a.start.speed = 0.0;
                a.start.torque = 0.0;
                a.target.speed = 0.0;
                a
            })
        })
        .collect();
    let mut out = MultiTrajectory::new();
    let (count, checked) = allocations_during(|| {
        let mut checked = 0;
        for (axes, sync) in set
            .iter()
            .map(|a| (a, Sync::Time))
            .chain(rest.iter().map(|a| (a, Sync::Phase)))
        {
            plan_multi_into(axes, sync, &mut out).unwrap();
            let t = out.duration();
            for traj in out.axes() {
                let _ = traj.at(0.5 * t).unwrap();
                let _ = traj.phases().count();
            }
            assert!(out.final_error().unwrap() < 1e-9);
            let _ = out.limit_violation().unwrap();
            let _ = out.max_line_deviation().unwrap();
            checked += 1;
        }
        checked
    });
    assert_eq!(count, 0);
    assert_eq!(checked, 600);
}
