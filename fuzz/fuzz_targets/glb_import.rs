//! `Hand::from_glb` on arbitrary bytes: an error or a hand, never a panic;
//! a hand that loads poses to finite positions.
#![no_main]
use libfuzzer_sys::fuzz_target;
use sweephand::hand::Hand;

fuzz_target!(|data: &[u8]| {
    if let Ok(mut h) = Hand::from_glb(data) {
        h.set_preset("fist").expect("presets exist");
        h.update();
        assert!(h.positions().iter().all(|x| x.is_finite()), "a loaded hand posed to non-finite positions");
    }
});
