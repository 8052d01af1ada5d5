//! The on-line generator: reaches the target, replans from a moving state, allocates
//! nothing per cycle.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use ferrocam::load::ConstantLoad;
use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgAxis, OtgTarget, SetpointGenerator, plan};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator and only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn replans_on_a_new_target_without_allocating() {
    // J = 0.1 kg·m², G = 33, |u| ≤ 100 N·m/s, |τ| ≤ 0.5 N·m, |ω| ≤ 2 rad/s, h = 0.4 ms.
    let first = OtgTarget {
        position: 0.05,
        speed: 0.0,
    };
    let input = Input {
        load: ConstantLoad::new(0.1).unwrap(),
        inertia: 0.0,
        gear: 33.0,
        start: AxisState::default(),
        target: first,
        limits: Limits::symmetric(Some(100.0), 0.5, 2.0),
        mode: Mode::Continuous,
    };
    let h = 4e-4;
    let mut otg = SetpointGenerator::from_input(&input, h).unwrap();
    // The same generator as from the reference axis.
    let reference = SetpointGenerator::new(&OtgAxis::reference(), AxisState::default());
    assert_eq!(format!("{otg:?}"), format!("{reference:?}"));
    let second = OtgTarget {
        position: -0.02,
        speed: 0.5,
    };
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..50 {
        otg.update(&first).unwrap();
    }
    // Mid-way, moving fast: replan from the current setpoint.
    let moving = *otg.state();
    let mut cycles = 0;
    let last = loop {
        let s = otg.update(&second).unwrap();
        cycles += 1;
        if s.finished {
            break s;
        }
    };
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert_eq!(after, before, "the control loop allocated");
    assert!(moving.speed > 1.0, "{moving:?}");
    // The replanned trajectory is the time-optimal one from the moving state, as the front
    // door plans it.
    let input = Input {
        start: moving,
        target: second,
        ..input
    };
    let direct = plan(&input).unwrap();
    assert_eq!(cycles, (direct.duration() / h).ceil() as usize);
    assert!(
        (last.state.position - second.position - 0.5 * (cycles as f64 * 4e-4 - direct.duration()))
            .abs()
            < 1e-12
    );
    assert!((last.state.speed - 0.5).abs() < 1e-12 && last.state.torque.abs() < 1e-12);
}
