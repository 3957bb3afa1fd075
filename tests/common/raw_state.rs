//! Hand-made state strings for tests (included with `#[path]`).
#![allow(dead_code)]

/// Base64url of raw bytes plus their checksum, for hand-made strings.
pub fn encode_raw(body: &[u8]) -> String {
    let mut crc = 0xffffu16;
    let len = (body.len() as u16).to_be_bytes();
    for &b in len.iter().chain(body) {
        crc ^= (b as u16) << 8;
        for _ in 0..8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ 0x1021
            } else {
                crc << 1
            };
        }
    }
    let mut all = body.to_vec();
    all.extend_from_slice(&crc.to_be_bytes());
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
    let mut out = String::new();
    for c in all.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..=c.len() {
            out.push(A[((n >> (18 - 6 * k)) & 63) as usize] as char);
        }
    }
    out
}
