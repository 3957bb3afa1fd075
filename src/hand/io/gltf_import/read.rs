//! The container, the document and the accessors' data.
//!
//! The `gltf` crate does the reading: [`gltf::Glb`] splits the chunks,
//! `gltf-json` parses the document, and [`gltf::accessor::Iter`] decodes
//! accessors (component types, strides, interleaving, sparse substitution).
//! What the crate leaves to its caller is here:
//!
//! - The 12-byte header is checked before the crate sees it: the crate
//!   subtracts the header from the declared length unchecked, and its errors
//!   ("not glTF magic") do not say what the file is instead. A chunk of
//!   unknown type where the BIN chunk may be, which the crate refuses, is
//!   skipped as glTF asks.
//! - The crate's accessor iterator trusts the file: it indexes by the
//!   declared counts, offsets and strides (a count of 0 underflows, a stride
//!   below the element size or a range past the buffer panics, sparse indices
//!   out of order are dropped silently). Every accessor is checked against
//!   its buffer view and buffer before it is handed to the crate. The
//!   crate's `mesh::Reader` is not used: it reads `POSITION` as floats only
//!   (quantised meshes have integers) and panics on a component type it does
//!   not expect.
//! - Buffers: the BIN chunk, or a base64 `data:` URI decoded here (the crate
//!   decodes URIs only with its `import` feature, which brings file-system
//!   and image decoding along).
//! - Normalised integers become numbers as glTF 2.0 defines them
//!   (`c / 255`, `max(c / 127, -1)`, ...), divided in `f64` so that each is
//!   the correctly rounded value (the crate's casts multiply by a rounded
//!   reciprocal, which can be one unit off).

use std::borrow::Cow;

use gltf::accessor::util::ItemIter;
use gltf::accessor::{DataType, Item};
use gltf::binary::{ChunkType, Error as GlbError};
use gltf::json;
use json::accessor::{ComponentType, GenericComponentType, IndexComponentType, Type};
use json::validation::Checked;

use glam::{Mat4, Vec2, Vec3};

use super::bad;
use crate::hand::error::HandError;

/// Largest number of elements read from one accessor.
const MAX_ELEMENTS: u64 = 1 << 24;
/// Largest number of components an accessor without a buffer view (all
/// zeros) may ask for.
const MAX_ZERO_COMPONENTS: u64 = 1 << 20;
/// Extensions whose data this importer cannot decode.
const UNSUPPORTED_EXTENSIONS: [&str; 3] = [
    "KHR_draco_mesh_compression",
    "EXT_meshopt_compression",
    "KHR_meshopt_compression",
];
/// Bytes in the GLB header.
const HEADER: usize = 12;
/// Bytes in a chunk header (length and type).
const CHUNK_HEADER: usize = 8;

/// A parsed `.glb`: the document and its buffers' bytes (or why a buffer is
/// unusable; that is an error only if the buffer is read).
pub(super) struct GlbFile<'a> {
    doc: gltf::Document,
    buffers: Vec<Result<Cow<'a, [u8]>, String>>,
}

impl<'a> GlbFile<'a> {
    /// Splits and parses the file; buffers are resolved but not yet read.
    pub(super) fn new(bytes: &'a [u8]) -> Result<Self, HandError> {
        let glb = split_glb(bytes)?;
        let root = parse_json(&glb.json)?;
        let buffers = resolve_buffers(&root, glb.bin);
        Ok(Self {
            // The crate's validation is not run: it would refuse files for
            // parts never read (a bad index in an animation), naming JSON
            // paths. Every index read through the document is checked where
            // it is used.
            doc: gltf::Document::from_json_without_validation(root),
            buffers,
        })
    }

    /// The document's JSON.
    pub(super) fn root(&self) -> &json::Root {
        self.doc.as_json()
    }

    fn buffer(&self, i: usize) -> Result<&[u8], HandError> {
        match self.buffers.get(i) {
            None => Err(bad(format!(
                "buffer {i} does not exist (the file has {})",
                self.buffers.len()
            ))),
            Some(Err(m)) => Err(bad(m.clone())),
            Some(Ok(d)) => Ok(d),
        }
    }

    /// Accessor `index` as 3-vectors.
    pub(super) fn vec3s(&self, index: usize, what: &str) -> Result<Vec<Vec3>, HandError> {
        let v = self.vectors::<3>(index, what, Type::Vec3)?;
        Ok(v.iter()
            .map(|e| Vec3::new(e[0] as f32, e[1] as f32, e[2] as f32))
            .collect())
    }

    /// Accessor `index` as 2-vectors.
    pub(super) fn vec2s(&self, index: usize, what: &str) -> Result<Vec<Vec2>, HandError> {
        let v = self.vectors::<2>(index, what, Type::Vec2)?;
        Ok(v.iter()
            .map(|e| Vec2::new(e[0] as f32, e[1] as f32))
            .collect())
    }

    /// Accessor `index` as 4-vectors of `f64` (skin joints and weights).
    pub(super) fn vec4s(&self, index: usize, what: &str) -> Result<Vec<[f64; 4]>, HandError> {
        self.vectors::<4>(index, what, Type::Vec4)
    }

    /// Accessor `index` as triangle indices (unsigned integers).
    pub(super) fn indices(&self, index: usize, what: &str) -> Result<Vec<u32>, HandError> {
        let (a, label) = self.accessor(index, what, Type::Scalar)?;
        match a.data_type() {
            _ if a.normalized() => Err(bad(format!("{label} must hold unsigned integers"))),
            DataType::U8 => self.decode(&a, &label, |i: u8| u32::from(i)),
            DataType::U16 => self.decode(&a, &label, |i: u16| u32::from(i)),
            DataType::U32 => self.decode(&a, &label, |i: u32| i),
            _ => Err(bad(format!("{label} must hold unsigned integers"))),
        }
    }

    /// Accessor `index` as 4 × 4 float matrices (inverse bind matrices).
    pub(super) fn mat4s(&self, index: usize, what: &str) -> Result<Vec<Mat4>, HandError> {
        let (a, label) = self.accessor(index, what, Type::Mat4)?;
        if a.data_type() != DataType::F32 {
            return Err(bad(format!("{label} must hold floats")));
        }
        self.decode(&a, &label, |m: [[f32; 4]; 4]| Mat4::from_cols_array_2d(&m))
    }

    /// Accessor `index`, of type `want`, as `N` numbers an element.
    fn vectors<const N: usize>(
        &self,
        index: usize,
        what: &str,
        want: Type,
    ) -> Result<Vec<[f64; N]>, HandError>
    where
        [i8; N]: Item,
        [u8; N]: Item,
        [i16; N]: Item,
        [u16; N]: Item,
        [u32; N]: Item,
        [f32; N]: Item,
    {
        let (a, label) = self.accessor(index, what, want)?;
        let n = a.normalized();
        match a.data_type() {
            DataType::I8 => self.decode(&a, &label, |e: [i8; N]| e.map(|c| number(c, n))),
            DataType::U8 => self.decode(&a, &label, |e: [u8; N]| e.map(|c| number(c, n))),
            DataType::I16 => self.decode(&a, &label, |e: [i16; N]| e.map(|c| number(c, n))),
            DataType::U16 => self.decode(&a, &label, |e: [u16; N]| e.map(|c| number(c, n))),
            DataType::U32 => self.decode(&a, &label, |e: [u32; N]| e.map(|c| number(c, n))),
            DataType::F32 => self.decode(&a, &label, |e: [f32; N]| e.map(|c| number(c, n))),
        }
    }

    /// The elements of a checked accessor, each of type `E` (its size must
    /// be the accessor's element size), through `f`.
    fn decode<E: Item, T: Clone>(
        &self,
        a: &gltf::Accessor<'_>,
        label: &str,
        f: impl Fn(E) -> T,
    ) -> Result<Vec<T>, HandError> {
        let count = a.count();
        if count == 0 {
            return Ok(Vec::new());
        }
        if a.view().is_none() && a.sparse().is_none() {
            return Ok(vec![f(E::zero()); count]);
        }
        let bytes = |b: gltf::Buffer<'_>| self.buffer(b.index()).ok();
        let Some(elements) = gltf::accessor::Iter::<E>::new(a.clone(), bytes) else {
            return Err(bad(format!("{label} is out of bounds")));
        };
        let out: Vec<T> = elements.take(count).map(f).collect();
        if out.len() == count {
            Ok(out)
        } else {
            Err(bad(format!("{label} is out of bounds")))
        }
    }

    /// Accessor `index` once everything the crate's iterator relies on is
    /// checked, with its label for messages.
    fn accessor(
        &self,
        index: usize,
        what: &str,
        want: Type,
    ) -> Result<(gltf::Accessor<'_>, String), HandError> {
        let root = self.root();
        let a = root.accessors.get(index).ok_or_else(|| {
            bad(format!(
                "{what}: accessor {index} does not exist (the file has {})",
                root.accessors.len()
            ))
        })?;
        let label = format!("accessor {index} ({what})");
        let Checked::Valid(GenericComponentType(ct)) = a.component_type else {
            return Err(bad(format!("{label} has an unknown componentType")));
        };
        let Checked::Valid(ty) = a.type_ else {
            return Err(bad(format!("{label} has an unknown type")));
        };
        if ty != want {
            return Err(bad(format!(
                "{label} is {}, expected {}",
                type_name(ty),
                type_name(want)
            )));
        }
        if a.count.0 > MAX_ELEMENTS {
            return Err(bad(format!(
                "{label} has {} elements, more than the {MAX_ELEMENTS} this importer reads",
                a.count.0
            )));
        }
        let count = a.count.0 as usize;
        // The element size without column padding: exact for the scalars,
        // vectors and MAT4s read here (only MAT2/MAT3 of small components pad).
        let elem = ct.size() * ty.multiplicity();
        match a.buffer_view {
            Some(v) => {
                let v = v.value();
                let (bytes, stride) = self.view_bytes(v, &label, elem)?;
                let offset = a.byte_offset.map_or(0, |o| o.0);
                let needed = span(offset, stride, count, elem);
                if needed > bytes.len() as u128 {
                    return Err(bad(format!(
                        "{label} is out of bounds: {count} elements from byte {offset} with stride {stride} need {needed} bytes, but buffer view {v} holds {}",
                        bytes.len()
                    )));
                }
            }
            None => {
                if (count * ty.multiplicity()) as u64 > MAX_ZERO_COMPONENTS {
                    return Err(bad(format!(
                        "{label} has no buffer view and {count} elements"
                    )));
                }
            }
        }
        if let Some(sparse) = &a.sparse {
            self.check_sparse(sparse, &label, count, elem)?;
        }
        let a = self
            .doc
            .accessors()
            .nth(index)
            .ok_or_else(|| bad(format!("{what}: accessor {index} does not exist")))?;
        Ok((a, label))
    }

    /// A sparse block fits its views, and its indices rise strictly within
    /// the accessor's `count` elements (the crate applies them in one pass).
    fn check_sparse(
        &self,
        sparse: &json::accessor::sparse::Sparse,
        label: &str,
        count: usize,
        elem: usize,
    ) -> Result<(), HandError> {
        let n = sparse.count.0;
        if n > count as u64 {
            return Err(bad(format!(
                "{label} has {n} sparse elements, more than its {count} elements"
            )));
        }
        if n == 0 {
            return Err(bad(format!(
                "{label} has a sparse block of 0 elements (glTF needs at least 1)"
            )));
        }
        let n = n as usize;
        let Checked::Valid(IndexComponentType(ict)) = sparse.indices.component_type else {
            return Err(bad(format!(
                "{label} has sparse indices of an unknown componentType"
            )));
        };
        let isize_ = ict.size();
        let (ibytes, istride) =
            self.view_bytes(sparse.indices.buffer_view.value(), label, isize_)?;
        let (vbytes, vstride) = self.view_bytes(sparse.values.buffer_view.value(), label, elem)?;
        let ioff = sparse.indices.byte_offset.0;
        let voff = sparse.values.byte_offset.0;
        if span(ioff, istride, n, isize_) > ibytes.len() as u128
            || span(voff, vstride, n, elem) > vbytes.len() as u128
        {
            return Err(bad(format!(
                "{label}: its sparse indices or values are out of bounds"
            )));
        }
        let at = ibytes.get(ioff as usize..).unwrap_or_default();
        let targets: Vec<u32> = match ict {
            ComponentType::U8 => ItemIter::<u8>::new(at, istride)
                .take(n)
                .map(u32::from)
                .collect(),
            ComponentType::U16 => ItemIter::<u16>::new(at, istride)
                .take(n)
                .map(u32::from)
                .collect(),
            _ => ItemIter::<u32>::new(at, istride).take(n).collect(),
        };
        let mut next = 0u64;
        for &t in &targets {
            if u64::from(t) >= count as u64 {
                return Err(bad(format!(
                    "{label}: sparse index {t} is out of range for {count} elements"
                )));
            }
            if u64::from(t) < next {
                return Err(bad(format!(
                    "{label}: sparse index {t} does not come after the one before it (they must increase)"
                )));
            }
            next = u64::from(t) + 1;
        }
        Ok(())
    }

    /// The bytes of buffer view `v` and its stride for elements of `elem`
    /// bytes.
    fn view_bytes(&self, v: usize, label: &str, elem: usize) -> Result<(&[u8], usize), HandError> {
        let root = self.root();
        let view = root.buffer_views.get(v).ok_or_else(|| {
            bad(format!(
                "{label} uses buffer view {v}, which does not exist (the file has {})",
                root.buffer_views.len()
            ))
        })?;
        let b = view.buffer.value();
        let buffer = self.buffer(b)?;
        let start = view.byte_offset.map_or(0, |o| o.0);
        let len = view.byte_length.0;
        let end = start
            .checked_add(len)
            .filter(|&e| e <= buffer.len() as u64)
            .ok_or_else(|| {
                bad(format!(
                    "buffer view {v} (bytes {start}..{}) lies outside buffer {b} ({} bytes)",
                    start.saturating_add(len),
                    buffer.len()
                ))
            })?;
        let stride = view.byte_stride.map_or(elem, |s| s.0);
        if stride < elem {
            return Err(bad(format!(
                "buffer view {v} has byteStride {stride}, less than the {elem}-byte elements of {label}"
            )));
        }
        let bytes = buffer.get(start as usize..end as usize).unwrap_or_default();
        Ok((bytes, stride))
    }
}

/// Bytes that `count` elements of `elem` bytes at `stride` take from `offset`.
fn span(offset: u64, stride: usize, count: usize, elem: usize) -> u128 {
    match count {
        0 => 0,
        _ => u128::from(offset) + stride as u128 * (count as u128 - 1) + elem as u128,
    }
}

/// A component type of accessor data.
trait Component: Item + Copy + Into<f64> {
    /// The integer that stands for 1.0 when normalised (0 for floats, which
    /// are never normalised).
    const ONE: f64;
}

impl Component for i8 {
    const ONE: f64 = 127.0;
}
impl Component for u8 {
    const ONE: f64 = 255.0;
}
impl Component for i16 {
    const ONE: f64 = 32767.0;
}
impl Component for u16 {
    const ONE: f64 = 65535.0;
}
impl Component for u32 {
    const ONE: f64 = u32::MAX as f64;
}
impl Component for f32 {
    const ONE: f64 = 0.0;
}

/// A component's number: normalised integers as glTF maps them onto
/// [0, 1] or [-1, 1] (signed ones clamp at -1).
fn number<C: Component>(c: C, normalized: bool) -> f64 {
    let v: f64 = c.into();
    if normalized && C::ONE > 0.0 {
        (v / C::ONE).max(-1.0)
    } else {
        v
    }
}

fn type_name(t: Type) -> &'static str {
    match t {
        Type::Scalar => "SCALAR",
        Type::Vec2 => "VEC2",
        Type::Vec3 => "VEC3",
        Type::Vec4 => "VEC4",
        Type::Mat2 => "MAT2",
        Type::Mat3 => "MAT3",
        Type::Mat4 => "MAT4",
    }
}

// ---------------------------------------------------------------------------
// Container and JSON
// ---------------------------------------------------------------------------

fn le_u32(bytes: &[u8], at: usize) -> Option<u32> {
    let s = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes(s.try_into().ok()?))
}

/// The checked header, then the crate's split of the chunks, its errors said
/// as what is wrong with the file.
fn split_glb(bytes: &[u8]) -> Result<gltf::Glb<'_>, HandError> {
    let declared = check_header(bytes)?;
    let body = bytes.get(..declared).unwrap_or(bytes);
    let json_len = le_u32(bytes, HEADER).unwrap_or(0) as usize;
    let json_start = HEADER + CHUNK_HEADER;
    let chunk = |t: ChunkType| match t {
        ChunkType::Json => "JSON",
        ChunkType::Bin => "BIN",
    };
    let message = match gltf::Glb::from_slice(body) {
        Ok(glb) => return Ok(glb),
        Err(gltf::Error::Binary(e)) => e,
        Err(other) => return Err(bad(format!("the container is not valid: {other}"))),
    };
    Err(bad(match message {
        GlbError::ChunkLength {
            ty,
            length,
            length_read,
        } => format!(
            "truncated: the {} chunk says {length} bytes, only {length_read} remain",
            chunk(ty)
        ),
        GlbError::ChunkType(ChunkType::Bin) => "the first chunk must be JSON, found BIN".into(),
        GlbError::ChunkType(ChunkType::Json) => "the file has a second JSON chunk".into(),
        GlbError::UnknownChunkType(kind)
            if bytes.get(HEADER + 4..json_start) != Some(b"JSON") =>
        {
            format!(
                "the first chunk must be JSON, found \"{}\"",
                kind.escape_ascii()
            )
        }
        // A BIN chunk comes second or not at all, and chunks of unknown
        // types are skipped (glTF 2.0, GLB file format); the crate refuses
        // one in second place, after checking the JSON chunk it ends.
        GlbError::UnknownChunkType(_) => {
            let json = bytes.get(json_start..json_start + json_len).unwrap_or_default();
            return Ok(gltf::Glb {
                header: gltf::binary::Header {
                    magic: *b"glTF",
                    version: 2,
                    length: declared as u32,
                },
                json: Cow::Borrowed(json),
                bin: None,
            });
        }
        // The header and the JSON chunk's header are whole (checked): what
        // ends early is the chunk header after the JSON chunk.
        GlbError::Io(_) => format!(
            "truncated: {} bytes follow the JSON chunk, too few for a chunk header ({CHUNK_HEADER} bytes)",
            declared.saturating_sub(json_start + json_len)
        ),
        other => format!("the container is not valid: {other}"),
    }))
}

/// The length a glTF binary's 12-byte header declares, once its magic and
/// version are right and the bytes hold that length and a chunk header.
fn check_header(bytes: &[u8]) -> Result<usize, HandError> {
    if bytes.is_empty() {
        return Err(bad("empty input: there are no bytes to read"));
    }
    let magic = bytes.get(..4).unwrap_or(bytes);
    if magic != b"glTF" {
        if bytes.len() < 4 && b"glTF".starts_with(bytes) {
            return Err(bad(format!(
                "truncated: a glTF binary header is {HEADER} bytes, got {}",
                bytes.len()
            )));
        }
        let text = bytes.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
        let hint = if text {
            " (this looks like a text .gltf; only the binary .glb form can be imported)"
        } else {
            ""
        };
        return Err(bad(format!(
            "not a glTF binary: wrong magic \"{}\" (a .glb starts with \"glTF\"){hint}",
            magic.escape_ascii()
        )));
    }
    let (Some(version), Some(declared)) = (le_u32(bytes, 4), le_u32(bytes, 8)) else {
        return Err(bad(format!(
            "truncated: a glTF binary header is {HEADER} bytes, got {}",
            bytes.len()
        )));
    };
    if version != 2 {
        return Err(bad(format!(
            "unsupported glTF binary version {version}; only version 2 can be imported"
        )));
    }
    let declared = declared as usize;
    if declared > bytes.len() {
        return Err(bad(format!(
            "truncated: file says {declared} bytes, got {}",
            bytes.len()
        )));
    }
    if declared < HEADER + CHUNK_HEADER {
        return Err(bad(format!(
            "the header says the file is {declared} bytes, too short to hold a JSON chunk"
        )));
    }
    Ok(declared)
}

fn parse_json(bytes: &[u8]) -> Result<json::Root, HandError> {
    let value: json::Value = json::deserialize::from_slice(bytes)
        .map_err(|e| bad(format!("the JSON chunk is not valid JSON: {e}")))?;
    let Some(object) = value.as_object() else {
        return Err(bad(
            "valid JSON but not glTF: the top level is not an object",
        ));
    };
    let Some(asset) = object.get("asset") else {
        return Err(bad("valid JSON but not glTF: there is no \"asset\" object"));
    };
    let Some(version) = asset.get("version").and_then(|v| v.as_str()) else {
        return Err(bad(
            "valid JSON but not glTF: \"asset\" has no \"version\" string",
        ));
    };
    if !(version == "2" || version.starts_with("2.")) {
        return Err(bad(format!(
            "glTF version {version:?} is not supported; only 2.x is"
        )));
    }
    let root: json::Root = json::deserialize::from_value(value)
        .map_err(|e| bad(format!("valid JSON but not glTF 2.0: {e}")))?;
    if let Some(ext) = root
        .extensions_required
        .iter()
        .find(|e| UNSUPPORTED_EXTENSIONS.contains(&e.as_str()))
    {
        return Err(bad(format!(
            "the file requires the extension {ext}, which this importer cannot decode (export it without mesh compression)"
        )));
    }
    Ok(root)
}

// ---------------------------------------------------------------------------
// Buffers
// ---------------------------------------------------------------------------

fn resolve_buffers<'a>(
    root: &json::Root,
    bin: Option<Cow<'a, [u8]>>,
) -> Vec<Result<Cow<'a, [u8]>, String>> {
    root.buffers
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let declared = b.byte_length.0;
            let (data, source): (Cow<'a, [u8]>, &str) = match b.uri.as_deref() {
                None => match &bin {
                    Some(bin) => (bin.clone(), "the BIN chunk"),
                    None => return Err(format!("buffer {i} has no uri and the file has no BIN chunk")),
                },
                Some(uri) if uri.starts_with("data:") => {
                    let data = decode_data_uri(uri)
                        .ok_or_else(|| format!("buffer {i} has a data: URI that is not valid base64"))?;
                    (Cow::Owned(data), "its data: URI")
                }
                Some(uri) => {
                    return Err(format!(
                        "buffer {i} refers to an external file {uri:?}; only self-contained .glb files can be imported"
                    ))
                }
            };
            if (data.len() as u64) < declared {
                return Err(format!("buffer {i} says {declared} bytes but {source} holds only {}", data.len()));
            }
            let declared = declared as usize;
            Ok(match data {
                Cow::Borrowed(d) => Cow::Borrowed(d.get(..declared).unwrap_or(d)),
                Cow::Owned(mut v) => {
                    v.truncate(declared);
                    Cow::Owned(v)
                }
            })
        })
        .collect()
}

/// Decodes `data:[<type>];base64,<data>` (standard or URL-safe alphabet,
/// padding optional, whitespace skipped).
fn decode_data_uri(uri: &str) -> Option<Vec<u8>> {
    let comma = uri.find(',')?;
    let header = uri.get(..comma)?;
    if !header.ends_with(";base64") {
        return None;
    }
    let mut out = Vec::with_capacity(uri.len() / 4 * 3);
    let mut acc: u32 = 0;
    let mut bits = 0u32;
    for c in uri.get(comma + 1..)?.bytes() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => break,
            b' ' | b'\n' | b'\r' | b'\t' => continue,
            _ => return None,
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `.glb` of `json` and `bin`, each padded to 4 bytes.
    fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
        let mut j = json.as_bytes().to_vec();
        while j.len() % 4 != 0 {
            j.push(b' ');
        }
        let mut b = bin.to_vec();
        while b.len() % 4 != 0 {
            b.push(0);
        }
        let mut out = b"glTF".to_vec();
        out.extend(2u32.to_le_bytes());
        out.extend(((HEADER + 2 * CHUNK_HEADER + j.len() + b.len()) as u32).to_le_bytes());
        out.extend((j.len() as u32).to_le_bytes());
        out.extend(b"JSON");
        out.extend(j);
        out.extend((b.len() as u32).to_le_bytes());
        out.extend(b"BIN\0");
        out.extend(b);
        out
    }

    #[test]
    fn interleaved_normalised_and_sparse_accessors() {
        // Three vertices interleaved as [f32; 3] position + [u16; 2] normalised
        // UV (stride 16); then a sparse index (u8) and value (vec3) for an
        // accessor that replaces vertex 1; then i8 normalised 2-vectors.
        let mut bin = Vec::new();
        for v in 0..3u16 {
            for c in 0..3 {
                bin.extend((f32::from(v) + 0.25 * c as f32).to_le_bytes());
            }
            bin.extend((v * 32767).to_le_bytes());
            bin.extend(65535u16.to_le_bytes());
        }
        bin.extend([1u8, 0, 0, 0]);
        for c in [9.0f32, 8.0, 7.0] {
            bin.extend(c.to_le_bytes());
        }
        bin.extend([0x80u8, 0x7f, 0, 0]);
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":{}}}],
            "bufferViews":[{{"buffer":0,"byteLength":48,"byteStride":16}},
              {{"buffer":0,"byteOffset":48,"byteLength":1}},
              {{"buffer":0,"byteOffset":52,"byteLength":12}},
              {{"buffer":0,"byteOffset":64,"byteLength":4}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}},
              {{"bufferView":0,"byteOffset":12,"componentType":5123,"normalized":true,"count":3,"type":"VEC2"}},
              {{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","sparse":{{"count":1,
                "indices":{{"bufferView":1,"componentType":5121}},"values":{{"bufferView":2}}}}}},
              {{"bufferView":3,"componentType":5120,"normalized":true,"count":2,"type":"VEC2"}},
              {{"componentType":5126,"count":2,"type":"VEC3","sparse":{{"count":1,
                "indices":{{"bufferView":1,"componentType":5121}},"values":{{"bufferView":2}}}}}},
              {{"componentType":5126,"count":2,"type":"VEC3"}}]}}"#,
            bin.len()
        );
        let bytes = glb(&json, &bin);
        let file = GlbFile::new(&bytes).unwrap();
        let p = file.vec3s(0, "p").unwrap();
        assert_eq!(
            p,
            vec![
                Vec3::new(0.0, 0.25, 0.5),
                Vec3::new(1.0, 1.25, 1.5),
                Vec3::new(2.0, 2.25, 2.5)
            ]
        );
        let uv = file.vec2s(1, "uv").unwrap();
        assert!(
            (uv[1] - Vec2::new(0.5, 1.0)).length() < 1e-4
                && (uv[2] - Vec2::ONE).length() < 1e-4
                && uv[0] == Vec2::Y,
            "{uv:?}"
        );
        let s = file.vec3s(2, "sparse").unwrap();
        assert_eq!(s[1], Vec3::new(9.0, 8.0, 7.0));
        assert_eq!(s[2], p[2]);
        let n = file.vec2s(3, "i8").unwrap();
        assert_eq!(n, vec![Vec2::new(-1.0, 1.0), Vec2::ZERO]);
        let z = file.vec3s(4, "sparse zeros").unwrap();
        assert_eq!(z, vec![Vec3::ZERO, Vec3::new(9.0, 8.0, 7.0)]);
        assert_eq!(file.vec3s(5, "zeros").unwrap(), vec![Vec3::ZERO; 2]);
        let msg = |e: HandError| e.to_string();
        assert!(msg(file.vec2s(0, "p").unwrap_err()).contains("is VEC3, expected VEC2"));
        assert!(msg(file.vec3s(6, "x").unwrap_err()).contains("accessor 6 does not exist"));
        assert!(msg(file.indices(0, "i").unwrap_err()).contains("is VEC3, expected SCALAR"));
    }

    #[test]
    fn accessors_the_crate_would_trust_are_checked() {
        // One 24-byte view; accessors that overrun it, a stride below the
        // element size, an empty one, and sparse blocks: too many, out of
        // order, and a valid one at an offset.
        let json = r#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":24}],
            "bufferViews":[{"buffer":0,"byteLength":24},{"buffer":0,"byteLength":24,"byteStride":2},
              {"buffer":0,"byteLength":2}],
            "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},
              {"bufferView":1,"componentType":5126,"count":1,"type":"VEC3"},
              {"bufferView":0,"componentType":5126,"count":0,"type":"VEC3"},
              {"bufferView":0,"componentType":5126,"count":1,"type":"VEC3","sparse":{"count":2,
                "indices":{"bufferView":2,"componentType":5121},"values":{"bufferView":0}}},
              {"bufferView":0,"componentType":5126,"count":2,"type":"VEC3","sparse":{"count":2,
                "indices":{"bufferView":2,"componentType":5121},"values":{"bufferView":0}}},
              {"componentType":5126,"count":2,"type":"VEC3","sparse":{"count":1,
                "indices":{"bufferView":2,"byteOffset":1,"componentType":5121},
                "values":{"bufferView":0,"byteOffset":12}}}]}"#;
        // Sparse indices [1, 0]; the second element's x is 2.
        let mut bin = vec![0u8; 24];
        bin[0] = 1;
        bin[12..16].copy_from_slice(&2f32.to_le_bytes());
        let bytes = glb(json, &bin);
        let file = GlbFile::new(&bytes).unwrap();
        let msg = |i: usize| file.vec3s(i, "x").unwrap_err().to_string();
        assert!(
            msg(0).contains("accessor 0 (x) is out of bounds"),
            "{}",
            msg(0)
        );
        assert!(msg(1).contains("byteStride 2"), "{}", msg(1));
        assert_eq!(file.vec3s(2, "x").unwrap(), vec![]);
        assert!(msg(3).contains("2 sparse elements"), "{}", msg(3));
        assert!(msg(4).contains("must increase"), "{}", msg(4));
        assert_eq!(file.vec3s(5, "x").unwrap(), vec![Vec3::X * 2.0, Vec3::ZERO]);
    }

    #[test]
    fn base64_data_uris() {
        assert_eq!(
            decode_data_uri("data:application/octet-stream;base64,AAEC/w==").unwrap(),
            vec![0, 1, 2, 255]
        );
        assert_eq!(
            decode_data_uri("data:application/gltf-buffer;base64,aGFuZA").unwrap(),
            b"hand".to_vec()
        );
        assert!(decode_data_uri("data:text/plain,hello").is_none());
        assert!(decode_data_uri("data:;base64,a*b").is_none());
    }

    #[test]
    fn container_errors() {
        let msg = |b: &[u8]| {
            split_glb(b)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        };
        assert!(msg(b"").contains("empty"));
        assert!(msg(b"glT").contains("truncated"));
        assert!(msg(b"{\"asset\":1}").contains("text .gltf"));
        let mut h = b"glTF".to_vec();
        h.extend(2u32.to_le_bytes());
        h.extend(8u32.to_le_bytes());
        assert!(msg(&h).contains("too short"), "{}", msg(&h));
        h[4] = 1;
        assert!(msg(&h).contains("version 1"));
        // Chunks: a BIN chunk first, a second JSON chunk, an unknown chunk
        // after JSON, a few bytes too few for a chunk header.
        let chunk = |kind: &[u8; 4], len: u32| {
            [&len.to_le_bytes()[..], kind, &vec![b' '; len as usize]].concat()
        };
        let file = |chunks: &[Vec<u8>]| {
            let body = chunks.concat();
            [
                &b"glTF"[..],
                &2u32.to_le_bytes(),
                &((12 + body.len()) as u32).to_le_bytes(),
                &body,
            ]
            .concat()
        };
        let json = chunk(b"JSON", 4);
        assert!(msg(&file(&[chunk(b"BIN\0", 4)])).contains("first chunk must be JSON"));
        assert!(msg(&file(&[json.clone(), json.clone()])).contains("second JSON chunk"));
        // A chunk of an unknown type in place of the BIN chunk is skipped.
        let extra = file(&[json.clone(), chunk(b"XTRA", 4)]);
        let extra = split_glb(&extra).unwrap();
        assert_eq!((&extra.json[..], extra.bin.is_none()), (&b"    "[..], true));
        let m = msg(&file(&[json.clone(), vec![0; 4]]));
        assert!(
            m.contains("truncated: 4 bytes follow the JSON chunk"),
            "{m}"
        );
        let mut long = file(&[json.clone(), chunk(b"BIN\0", 4)]);
        long[24..28].copy_from_slice(&9u32.to_le_bytes());
        let m = msg(&long);
        assert!(
            m.contains("truncated: the BIN chunk says 9 bytes, only 4 remain"),
            "{m}"
        );
        assert!(split_glb(&file(&[json, chunk(b"BIN\0", 4)])).is_ok());
    }
}
