#!/usr/bin/env python3
"""Pack the deep-agent reference recordings into compact binary-backed files.

Usage: python3 tools/pack_deep_goldens.py SRC_DIR DEST_DIR

SRC_DIR is the directory of the reference recordings (one JSON object per
`X.json`, as made from cycraig/MP-DQN's own agent classes). For every `X.json`
this writes `DEST_DIR/X.pgz` and, at the end, prints the fields it dropped and
the sizes before and after.

File format (`.pgz`, "packed golden, gzip"): the whole file is one gzip
stream (level 9). Decompressed, it is

    bytes 0..8     magic b"PAMDPK1\\n"
    bytes 8..16    L, unsigned 64-bit little-endian
    bytes 16..16+L the JSON tree, UTF-8, compact
    the rest       the blob: the packed arrays' elements, concatenated

The JSON tree is the source object with its keys in their original order,
minus the fields in DROP below. Every numeric array with at least
MIN_PACKED_ELEMENTS elements (a list of numbers, or nested lists of numbers
that are rectangular at every level) is replaced by

    {"__packed__": {"dtype": D, "shape": [d0, d1, ...], "offset": O}}

whose prod(shape) elements, row-major, little-endian, start at byte O of
the blob. D is chosen per array:

    "i64"  every element is a JSON integer          (signed 64-bit)
    "f32"  every element is a float equal to its own float32 rounding
           (exactly the float32 values the reference computed)
    "f64"  anything else                            (IEEE binary64)

Expanding each reference back into nested lists (f32 elements as their exact
float64 value, i64 elements as integers) gives the source tree minus the dropped
fields: every number is the same float64 value, and integers stay integers. Lists
that are smaller, ragged or not purely numeric are left inline as JSON. No source
object uses the key "__packed__" (the script checks this).

With --verify the script re-reads every file it wrote and checks that it
expands to the source tree minus the dropped fields.
"""

import argparse
import gzip
import json
import math
import os
import struct
import sys

MAGIC = b"PAMDPK1\n"
PACKED_KEY = "__packed__"
MIN_PACKED_ELEMENTS = 8

# Fields removed before packing, as (file-name prefix, path) pairs. A path is a
# list of keys, and "*" matches every element of a list, e.g.
#     ("update_", ["updates", "*", "adam_after"])
# Give each entry a comment saying why it is safe to drop. The list is empty: packed
# without pruning, all 21 recordings together take about 9.9 MB, well within the
# 15 MB budget.
DROP = []


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def array_shape(v):
    """The shape of a rectangular, non-empty nested list of numbers, else None."""
    if is_number(v):
        return ()
    if not isinstance(v, list) or not v:
        return None
    first = array_shape(v[0])
    if first is None:
        return None
    for x in v[1:]:
        if array_shape(x) != first:
            return None
    return (len(v),) + first


def flatten(v, out):
    if isinstance(v, list):
        for x in v:
            flatten(x, out)
    else:
        out.append(v)


def is_f32(x):
    if not isinstance(x, float) or not math.isfinite(x):
        return False
    try:
        return struct.unpack("<f", struct.pack("<f", x))[0] == x
    except OverflowError:
        return False


def choose_dtype(flat):
    if all(type(x) is int for x in flat) and all(-(2**63) <= x < 2**63 for x in flat):
        return "i64"
    if all(is_f32(x) for x in flat):
        return "f32"
    return "f64"


FORMATS = {"f32": "f", "f64": "d", "i64": "q"}


def pack_tree(v, blob, counts):
    """Returns v with its numeric arrays replaced by references into blob (a bytearray)."""
    if isinstance(v, dict):
        if PACKED_KEY in v:
            raise SystemExit(f"source uses the reserved key {PACKED_KEY!r}")
        return {k: pack_tree(x, blob, counts) for k, x in v.items()}
    if isinstance(v, list):
        shape = array_shape(v)
        if shape is not None and math.prod(shape) >= MIN_PACKED_ELEMENTS:
            flat = []
            flatten(v, flat)
            dtype = choose_dtype(flat)
            offset = len(blob)
            blob += struct.pack(f"<{len(flat)}{FORMATS[dtype]}", *flat)
            counts[dtype] = counts.get(dtype, 0) + len(flat)
            return {PACKED_KEY: {"dtype": dtype, "shape": list(shape), "offset": offset}}
        return [pack_tree(x, blob, counts) for x in v]
    return v


def drop_fields(tree, name):
    """Deletes the DROP entries that apply to the file `name`; returns the dropped paths."""
    dropped = []

    def rec(node, path, shown):
        key = path[0]
        if key == "*":
            if not isinstance(node, list) or len(path) == 1:
                raise SystemExit(f"{name}: DROP path: '*' must match a list and be followed by a key")
            for i, child in enumerate(node):
                rec(child, path[1:], f"{shown}[{i}]")
            return
        if not isinstance(node, dict) or key not in node:
            raise SystemExit(f"{name}: DROP path component {key!r} not found at {shown or '/'}")
        if len(path) == 1:
            del node[key]
            dropped.append(f"{shown}.{key}")
        else:
            rec(node[key], path[1:], f"{shown}.{key}")

    for prefix, path in DROP:
        if name.startswith(prefix):
            rec(tree, path, "")
    return dropped


def write_packed(tree, dest):
    blob = bytearray()
    counts = {}
    packed = pack_tree(tree, blob, counts)
    header = json.dumps(packed, separators=(",", ":"), ensure_ascii=False, allow_nan=False).encode()
    raw = MAGIC + struct.pack("<Q", len(header)) + header + bytes(blob)
    with open(dest, "wb") as f:
        # mtime=0 keeps the output byte-identical from run to run.
        f.write(gzip.compress(raw, compresslevel=9, mtime=0))
    return counts, len(raw)


def read_packed(path):
    """Reads a .pgz file back into the expanded JSON tree."""
    with open(path, "rb") as f:
        raw = gzip.decompress(f.read())
    if raw[:8] != MAGIC:
        raise ValueError(f"{path}: bad magic")
    (n,) = struct.unpack("<Q", raw[8:16])
    tree = json.loads(raw[16 : 16 + n].decode())
    blob = memoryview(raw)[16 + n :]

    def expand(v):
        if isinstance(v, dict):
            if set(v) == {PACKED_KEY}:
                ref = v[PACKED_KEY]
                shape, fmt = ref["shape"], FORMATS[ref["dtype"]]
                count = math.prod(shape)
                flat = struct.unpack_from(f"<{count}{fmt}", blob, ref["offset"])
                return nest(list(flat), shape)
            return {k: expand(x) for k, x in v.items()}
        if isinstance(v, list):
            return [expand(x) for x in v]
        return v

    return expand(tree)


def nest(flat, shape):
    if len(shape) == 1:
        return flat
    step = len(flat) // shape[0]
    return [nest(flat[i * step : (i + 1) * step], shape[1:]) for i in range(shape[0])]


def same(a, b, path="$"):
    """True if a and b are equal trees: same keys in the same order, equal numbers, same int/float kind."""
    if isinstance(a, dict):
        if not isinstance(b, dict) or list(a) != list(b):
            raise AssertionError(f"{path}: keys differ")
        for k in a:
            same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            raise AssertionError(f"{path}: lists differ in length")
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif is_number(a):
        if type(a) is not type(b) or a != b or math.copysign(1, a) != math.copysign(1, b):
            raise AssertionError(f"{path}: {a!r} != {b!r}")
    elif a != b or type(a) is not type(b):
        raise AssertionError(f"{path}: {a!r} != {b!r}")
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("src_dir", help="the directory of the reference recordings (*.json)")
    ap.add_argument("dest_dir", help="where to write the .pgz files")
    ap.add_argument("--verify", action="store_true", help="re-read every output and compare it with the source")
    args = ap.parse_args()

    names = sorted(f[:-5] for f in os.listdir(args.src_dir) if f.endswith(".json"))
    if not names:
        sys.exit(f"no *.json in {args.src_dir}")
    os.makedirs(args.dest_dir, exist_ok=True)
    total_src = total_dst = 0
    for name in names:
        src = os.path.join(args.src_dir, name + ".json")
        dest = os.path.join(args.dest_dir, name + ".pgz")
        with open(src, encoding="utf-8") as f:
            tree = json.load(f)
        dropped = drop_fields(tree, name)
        counts, raw_len = write_packed(tree, dest)
        src_len, dst_len = os.path.getsize(src), os.path.getsize(dest)
        total_src += src_len
        total_dst += dst_len
        elems = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
        print(f"{name}: {src_len} -> {dst_len} bytes (unzipped {raw_len}; packed elements: {elems or 'none'})")
        for p in dropped:
            print(f"  dropped {p}")
        if args.verify:
            same(tree, read_packed(dest))
            print("  verified: expands to the source minus the dropped fields")
    print(f"total: {total_src} -> {total_dst} bytes")


if __name__ == "__main__":
    main()
