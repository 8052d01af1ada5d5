//! The per-sample blocks (plant, controller, sequencer, sensors, injection) allocate
//! nothing: a counting global allocator watches `Simulation::step` over whole cycles,
//! including the estimation movement with injection and noisy sensors.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use ferrocam::profile::{Chebyshev, Direction};
use ferrocam::reference;
use ferrocam::sim::{MeasurementConfig, Simulation, SimulationConfig, TwoMass};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static WATCHING: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCHING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_simulation_step_does_not_allocate() {
    let config = SimulationConfig {
        estimation: Some(reference::estimation()),
        measurement: MeasurementConfig::REALISTIC,
        ..SimulationConfig::reference()
    };
    let plant = TwoMass::new(&config.axis, reference::load(), reference::STROKE).unwrap();
    let mut sim = Simulation::new(
        config,
        plant,
        reference::load(),
        Chebyshev::cheb5(Direction::Forward),
        Chebyshev::cheb5(Direction::Backward),
    )
    .unwrap();
    let mut injected = 0usize;
    WATCHING.with(|w| w.set(true));
    sim.run_cycles_with(3, |_, s| injected += usize::from(s.flags.estimation));
    WATCHING.with(|w| w.set(false));
    assert!(
        injected > 2000,
        "the estimation movement ran ({injected} samples)"
    );
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0);
}
