//! `Hand::from_obj` and `Hand::from_stl` on arbitrary bytes (the first
//! byte picks which; OBJ reads the rest as text): an error or a hand,
//! never a panic; a hand that loads poses to finite positions.
#![no_main]
use libfuzzer_sys::fuzz_target;
use sweephand::hand::Hand;

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else {
        return;
    };
    let hand = if which & 1 == 0 {
        Hand::from_obj(&String::from_utf8_lossy(rest), None)
    } else {
        Hand::from_stl(rest, None)
    };
    if let Ok(mut h) = hand {
        h.set_preset("fist").expect("presets exist");
        h.update();
        assert!(h.positions().iter().all(|x| x.is_finite()), "a loaded hand posed to non-finite positions");
    }
});
