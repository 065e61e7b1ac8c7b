#!/usr/bin/env python3
"""Writes the tflite_fuzz seed corpus: small TFLite FlatBuffers (schema version 3) with the
ops the MediaPipe models use (CONV_2D with options and float16 weights behind DEQUANTIZE,
ADD, FULLY_CONNECTED, RESHAPE with an int32 shape), so the fuzzer starts from models the
reader accepts instead of megabytes of real weights.  Run from the repository root:
    python3 tests/fuzz/make_tflite_seeds.py tests/fuzz/corpus/tflite_fuzz
"""
import struct
import sys

# Objects: ("table", [(field_id, kind, value)]), ("vec_tables", [...]), ("vec", fmt, [...]),
# ("string", text), ("bytes", data). Laid out front to back: every uoffset points forwards.


class Writer:
    def __init__(self):
        self.buf = bytearray()

    def align(self, n):
        while len(self.buf) % n:
            self.buf.append(0)

    def put(self, fmt, *v):
        pos = len(self.buf)
        self.buf += struct.pack("<" + fmt, *v)
        return pos

    def patch_offset(self, at, target):
        struct.pack_into("<I", self.buf, at, target - at)

    def table(self, fields):
        # vtable first (the table's soffset may point backwards), then the table, then children.
        self.align(4)
        scalars = {"u8": "B", "i8": "b", "i32": "i", "u32": "I", "u64": "Q", "bool": "B"}
        layout, size = [], 4
        for fid, kind, value in fields:
            fmt = scalars.get(kind, "I")
            width = struct.calcsize(fmt)
            size = (size + width - 1) // width * width
            layout.append((fid, kind, value, fmt, size))
            size += width
        nslots = max([f[0] for f in fields], default=-1) + 1
        vt = len(self.buf)
        self.put("HH", 4 + 2 * nslots, size)
        slots = [0] * nslots
        for fid, _, _, _, off in layout:
            slots[fid] = off
        for s in slots:
            self.put("H", s)
        self.align(8)
        start = len(self.buf)
        self.buf += bytes(size)
        struct.pack_into("<i", self.buf, start, start - vt)
        pending = []
        for fid, kind, value, fmt, off in layout:
            if kind in scalars:
                struct.pack_into("<" + fmt, self.buf, start + off, value)
            else:
                pending.append((start + off, value))
        for at, obj in pending:
            self.patch_offset(at, self.obj(obj))
        return start

    def obj(self, o):
        kind = o[0]
        if kind == "table":
            return self.table(o[1])
        if kind == "string" or kind == "bytes":
            data = o[1].encode() if kind == "string" else o[1]
            self.align(4)
            pos = self.put("I", len(data))
            self.buf += data + (b"\0" if kind == "string" else b"")
            return pos
        if kind == "vec":
            self.align(8)
            pos = self.put("I", len(o[2]))
            for v in o[2]:
                self.put(o[1], v)
            return pos
        if kind == "vec_tables":
            self.align(4)
            pos = self.put("I", len(o[1]))
            slots = [self.put("I", 0) for _ in o[1]]
            for at, t in zip(slots, o[1]):
                self.patch_offset(at, self.obj(t))
            return pos
        raise ValueError(kind)


def model(ops, tensors, buffers, inputs, outputs, codes):
    root = ("table", [
        (0, "u32", 3),
        (1, "obj", ("vec_tables", [("table", [(0, "i8", min(c, 127)), (3, "i32", c)]) for c in codes])),
        (2, "obj", ("vec_tables", [("table", [
            (0, "obj", ("vec_tables", tensors)),
            (1, "obj", ("vec", "i", inputs)),
            (2, "obj", ("vec", "i", outputs)),
            (3, "obj", ("vec_tables", ops)),
            (4, "obj", ("string", "main")),
        ])])),
        (4, "obj", ("vec_tables", [("table", [(0, "obj", ("bytes", b))]) if b else ("table", [])
                                   for b in buffers])),
    ])
    w = Writer()
    w.put("I", 0)
    w.buf += b"TFL3"
    w.patch_offset(0, w.obj(root))
    return bytes(w.buf)


def tensor(shape, ttype, buffer, name):
    return ("table", [(0, "obj", ("vec", "i", shape)), (1, "i8", ttype), (2, "u32", buffer),
                      (3, "obj", ("string", name))])


def op(code_index, ins, outs, options_type=0, options=None):
    f = [(0, "u32", code_index), (1, "obj", ("vec", "i", ins)), (2, "obj", ("vec", "i", outs))]
    if options_type:
        f += [(3, "u8", options_type), (4, "obj", options)]
    return ("table", f)


def f32(values):
    return struct.pack("<%df" % len(values), *values)


def f16(values):
    return struct.pack("<%de" % len(values), *values)


def seeds():
    add = model(
        ops=[op(0, [0, 1], [2], 11, ("table", [(0, "i8", 1)]))],
        tensors=[tensor([1, 2, 2, 1], 0, 0, "x"), tensor([1, 2, 2, 1], 0, 1, "bias"),
                 tensor([1, 2, 2, 1], 0, 0, "y")],
        buffers=[b"", f32([0.5, -1, 2, 0])], inputs=[0], outputs=[2], codes=[0])
    conv = model(
        # DEQUANTIZE float16 weights -> CONV_2D (SAME, stride 1, RELU6) -> RESHAPE to [1, 8]
        ops=[op(0, [1], [2]),
             op(1, [0, 2, 3], [4], 1, ("table", [(0, "i8", 0), (1, "i32", 1), (2, "i32", 1),
                                                 (3, "i8", 3), (4, "i32", 1), (5, "i32", 1)])),
             op(2, [4, 5], [6], 17, ("table", [(0, "obj", ("vec", "i", [1, 8]))]))],
        tensors=[tensor([1, 2, 2, 1], 0, 0, "input"), tensor([2, 1, 1, 1], 1, 1, "w16"),
                 tensor([2, 1, 1, 1], 0, 0, "w"), tensor([2], 0, 2, "b"),
                 tensor([1, 2, 2, 2], 0, 0, "conv"), tensor([2], 2, 3, "shape"),
                 tensor([1, 8], 0, 0, "out")],
        buffers=[b"", f16([0.25, -2]), f32([0.1, 0.2]), struct.pack("<2i", 1, 8)],
        inputs=[0], outputs=[6], codes=[6, 3, 22])
    fc = model(
        ops=[op(0, [0, 1, -1], [2], 8, ("table", [(0, "i8", 1), (2, "bool", 1)]))],
        tensors=[tensor([1, 3], 0, 0, "in"), tensor([2, 3], 0, 1, "w"), tensor([1, 2], 0, 0, "out")],
        buffers=[b"", f32([1, 2, 3, 4, 5, 6])], inputs=[0], outputs=[2], codes=[9])
    return {"add.tflite": add, "conv_dequantize_reshape.tflite": conv, "fully_connected.tflite": fc}


if __name__ == "__main__":
    import os
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    for name, data in seeds().items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)
        print(name, len(data), "bytes")
