//! `Hand::update()` allocates nothing: a counting global allocator watches
//! many updates across presets on the default hand and the WebXR hand.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use sweephand::hand::{Hand, Side};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged; only counts calls.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const WEBXR: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/webxr-generic-hand-right.glb"
));

#[test]
fn update_allocates_nothing() {
    for mut hand in [
        Hand::default_hand(Side::Left, 3000).unwrap(),
        Hand::from_glb(WEBXR).unwrap(),
    ] {
        // Contacts, the response and an object are all exercised.
        let (_, hi) = hand.rest_mesh().bounds();
        hand.add_object(sweephand::hand::stages::collide::Shape::Sphere {
            center: hi,
            radius: 0.03,
        })
        .unwrap();
        let poses: Vec<_> = ["fist", "victory", "ok", "pinch", "flat"]
            .iter()
            .map(|p| hand.preset(p).unwrap())
            .collect();
        hand.update();
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        for pose in poses.iter().cycle().take(40) {
            hand.set_angles(pose).unwrap();
            hand.update();
        }
        let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
        assert_eq!(during, 0, "update() allocated {during} times");
    }
}
