//! `Hand::decode_state` on arbitrary text: an error that leaves the hand as
//! it was, or a state that encodes back to a string decoding to itself.
#![no_main]
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use sweephand::hand::{Hand, Side};

fn hand() -> &'static Hand {
    static H: OnceLock<Hand> = OnceLock::new();
    H.get_or_init(|| Hand::default_hand(Side::Right, 1000).expect("default hand"))
}

fuzz_target!(|data: &[u8]| {
    let Ok(s) = std::str::from_utf8(data) else { return };
    let mut h = hand().clone();
    let before = (h.encode_state(), *h.angles());
    match h.decode_state(s) {
        Err(e) => {
            assert!(!e.to_string().is_empty());
            assert_eq!((h.encode_state(), *h.angles()), before, "a refused state changed the hand");
        }
        Ok(()) => {
            let once = h.encode_state();
            let mut again = hand().clone();
            again.decode_state(&once).expect("an encoded state decodes");
            assert_eq!(again.encode_state(), once, "encode(decode(s)) is not stable");
            h.update();
            assert!(h.positions().iter().all(|x| x.is_finite()));
        }
    }
});
