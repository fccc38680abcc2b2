//! Reads the packed reference recordings of the deep agents in `data/golden/deep/`.
//!
//! Each `NAME.pgz` there is one gzip stream. Decompressed it holds an 8-byte magic
//! (`PAMDPK1\n`), a little-endian `u64` length `L`, `L` bytes of JSON and then a blob.
//! In the JSON, every large numeric array of the original recording is replaced by
//! `{"__packed__": {"dtype": "f32" | "f64" | "i64", "shape": [..], "offset": O}}`. Its
//! `prod(shape)` little-endian elements, row-major, start at byte `O` of the blob.
//! `data/golden/deep/README.md` describes the format, and `tools/pack_deep_goldens.py`
//! writes it.

use std::fmt::Write as _;
use std::io::Read;

use serde_json::{Map, Number, Value};

/// Where the packed recordings live.
const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/golden/deep/");
/// The first 8 bytes of every decompressed file.
const MAGIC: &[u8; 8] = b"PAMDPK1\n";
/// The only key of a reference to a packed array.
const PACKED_KEY: &str = "__packed__";

/// The recording `name` (e.g. "update_mpdqn_platform") as the JSON tree of the original file:
/// every packed array expanded back to nested JSON arrays of numbers (f32 values as their exact f64,
/// ints as ints), so tests navigate it exactly like the original JSON. Panics with a clear message
/// naming the path if the file is missing or malformed.
pub fn load(name: &str) -> Value {
    let path = format!("{DIR}{name}.pgz");
    let fail = |what: &str| -> ! { panic!("golden file {path}: {what}") };

    let file = std::fs::File::open(&path)
        .unwrap_or_else(|e| fail(&format!("cannot open it ({e}); tools/pack_deep_goldens.py writes these files")));
    let mut raw = Vec::new();
    flate2::read::GzDecoder::new(std::io::BufReader::new(file))
        .read_to_end(&mut raw)
        .unwrap_or_else(|e| fail(&format!("not a valid gzip stream ({e})")));

    if raw.len() < 16 || &raw[..8] != MAGIC {
        fail("does not start with the magic PAMDPK1");
    }
    let header_len = u64::from_le_bytes(raw[8..16].try_into().unwrap());
    let header_end = usize::try_from(header_len)
        .ok()
        .and_then(|n| n.checked_add(16))
        .filter(|&end| end <= raw.len())
        .unwrap_or_else(|| fail(&format!("JSON length {header_len} runs past the end of the file")));
    let tree: Value = serde_json::from_slice(&raw[16..header_end])
        .unwrap_or_else(|e| fail(&format!("the JSON part does not parse ({e})")));

    let blob = &raw[header_end..];
    expand(tree, blob, &mut String::from("$")).unwrap_or_else(|e| fail(&e))
}

/// Replaces every packed-array reference in `v` by the array it stands for. `at` is the JSON
/// path of `v`, for error messages.
fn expand(v: Value, blob: &[u8], at: &mut String) -> Result<Value, String> {
    match v {
        Value::Object(map) => {
            if map.len() == 1 && map.contains_key(PACKED_KEY) {
                return unpack(&map[PACKED_KEY], blob).map_err(|e| format!("packed array at {at}: {e}"));
            }
            let mut out = Map::with_capacity(map.len());
            for (k, x) in map {
                let len = at.len();
                write!(at, ".{k}").unwrap();
                let x = expand(x, blob, at)?;
                at.truncate(len);
                out.insert(k, x);
            }
            Ok(Value::Object(out))
        }
        Value::Array(items) => {
            let mut out = Vec::with_capacity(items.len());
            for (i, x) in items.into_iter().enumerate() {
                let len = at.len();
                write!(at, "[{i}]").unwrap();
                out.push(expand(x, blob, at)?);
                at.truncate(len);
            }
            Ok(Value::Array(out))
        }
        other => Ok(other),
    }
}

/// Decodes one `{"dtype", "shape", "offset"}` reference into nested arrays.
fn unpack(reference: &Value, blob: &[u8]) -> Result<Value, String> {
    let dtype = reference.get("dtype").and_then(Value::as_str).ok_or("no string `dtype`")?;
    let shape = reference
        .get("shape")
        .and_then(Value::as_array)
        .and_then(|dims| {
            dims.iter().map(|d| d.as_u64().and_then(|d| usize::try_from(d).ok())).collect::<Option<Vec<_>>>()
        })
        .filter(|dims| !dims.is_empty())
        .ok_or("`shape` is not a non-empty list of sizes")?;
    let offset = reference
        .get("offset")
        .and_then(Value::as_u64)
        .and_then(|o| usize::try_from(o).ok())
        .ok_or("no integer `offset`")?;
    let count = shape.iter().try_fold(1usize, |n, &d| n.checked_mul(d)).ok_or("shape overflows")?;
    let width = match dtype {
        "f32" => 4,
        "f64" | "i64" => 8,
        other => return Err(format!("unknown dtype {other:?}")),
    };
    let bytes =
        count.checked_mul(width).and_then(|n| offset.checked_add(n)).and_then(|end| blob.get(offset..end)).ok_or_else(
            || format!("{count} {dtype} elements at offset {offset} run past the blob ({} bytes)", blob.len()),
        )?;

    let flat: Vec<Value> = match dtype {
        "f32" => bytes
            .chunks_exact(4)
            .map(|c| finite(f64::from(f32::from_le_bytes(c.try_into().unwrap()))))
            .collect::<Result<_, _>>()?,
        "f64" => bytes
            .chunks_exact(8)
            .map(|c| finite(f64::from_le_bytes(c.try_into().unwrap())))
            .collect::<Result<_, _>>()?,
        _ => bytes.chunks_exact(8).map(|c| Value::from(i64::from_le_bytes(c.try_into().unwrap()))).collect(),
    };
    Ok(nest(flat, &shape))
}

/// A JSON number for `x`; JSON has no NaN or infinities.
fn finite(x: f64) -> Result<Value, String> {
    Number::from_f64(x).map(Value::Number).ok_or_else(|| format!("non-finite element {x}"))
}

/// Splits a row-major `flat` list into nested arrays of `shape` (`flat.len()` is its product).
fn nest(flat: Vec<Value>, shape: &[usize]) -> Value {
    match shape {
        [] | [_] => Value::Array(flat),
        [rows, inner @ ..] => {
            let row_len = inner.iter().product::<usize>();
            let mut rest = flat.into_iter();
            Value::Array((0..*rows).map(|_| nest(rest.by_ref().take(row_len).collect(), inner)).collect())
        }
    }
}

/// Flattens a (nested) numeric array into f32 (row-major); panics with the value's description otherwise.
///
/// Each element is read as f64 and rounded to f32, which gives the reference's float32 values
/// bit for bit. A single number gives a one-element vector; a ragged array panics.
pub fn f32s(v: &Value) -> Vec<f32> {
    f64s(v).into_iter().map(|x| x as f32).collect()
}

/// The same in f64.
///
/// Flattens a (nested) numeric array into f64 (row-major); panics with the value's description
/// otherwise. Integers are converted to f64.
pub fn f64s(v: &Value) -> Vec<f64> {
    let n = shape(v).iter().product();
    let mut out = Vec::with_capacity(n);
    flatten(v, &mut out);
    out
}

/// Appends the numbers of `v` to `out`, depth first.
fn flatten(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Array(items) => items.iter().for_each(|x| flatten(x, out)),
        _ => out.push(v.as_f64().unwrap_or_else(|| panic!("not a number: {}", describe(v)))),
    }
}

/// The shape of a nested rectangular array ([] for a number).
///
/// Panics with the value's description if `v` is not a number or a rectangular array of numbers.
/// An empty array has shape `[0]`.
pub fn shape(v: &Value) -> Vec<usize> {
    try_shape(v).unwrap_or_else(|e| panic!("{e}: {}", describe(v)))
}

/// [`shape`], with the reason as the error.
fn try_shape(v: &Value) -> Result<Vec<usize>, String> {
    match v {
        Value::Number(_) => Ok(Vec::new()),
        Value::Array(items) => {
            let Some((first, rest)) = items.split_first() else { return Ok(vec![0]) };
            let inner = try_shape(first)?;
            for (i, x) in rest.iter().enumerate() {
                let s = try_shape(x)?;
                if s != inner {
                    return Err(format!("ragged array: element {} has shape {s:?}, element 0 {inner:?}", i + 1));
                }
            }
            Ok(std::iter::once(items.len()).chain(inner).collect())
        }
        _ => Err("not a numeric array".to_owned()),
    }
}

/// A short description of `v` for panic messages: its JSON text, cut after 200 characters.
fn describe(v: &Value) -> String {
    let text = v.to_string();
    match text.char_indices().nth(200) {
        Some((cut, _)) => format!("{}… ({} characters)", &text[..cut], text.len()),
        None => text,
    }
}

/// Equal bit for bit, element by element (`bits` widens an element's bit pattern).
#[track_caller]
fn assert_bits<T: Copy + std::fmt::LowerExp>(mine: &[T], reference: &[T], what: &str, bits: impl Fn(T) -> u64) {
    assert_eq!(mine.len(), reference.len(), "{what}: length");
    for (i, (&m, &r)) in mine.iter().zip(reference).enumerate() {
        assert_eq!(bits(m), bits(r), "{what}[{i}]: mine {m:e}, reference {r:e}");
    }
}

/// Equal bit for bit, element by element.
#[track_caller]
pub fn assert_bits_f64(mine: &[f64], reference: &[f64], what: &str) {
    assert_bits(mine, reference, what, f64::to_bits);
}

/// Equal bit for bit, element by element.
#[track_caller]
pub fn assert_bits_f32(mine: &[f32], reference: &[f32], what: &str) {
    assert_bits(mine, reference, what, |x: f32| u64::from(x.to_bits()));
}
