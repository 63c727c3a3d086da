#!/usr/bin/python3
"""Writes seed inputs for fuzz/fuzz_span.cpp that decode to exact setups and spans at the edges the kernels guard.

  fuzz/make_span_corpus.py [OUT_DIR]      (default: fuzz/corpus/fuzz_span)

fuzz_span reads its input through libFuzzer's FuzzedDataProvider, which takes every integer from the END of the
data, most significant byte first. This script replays the harness's sequence of reads (fuzz_setup, then the
spans, in LLVMFuzzerTestOneInput's order) and emits the bytes that make each read return the wanted value;
every float goes through fuzz_float's "raw bits" branch, so it decodes exactly. Keep it in step with the harness.
"""
import os
import struct
import sys

METHODS = ["exact-naive", "exact", "exact-ieee", "gouraud", "lyon", "angular", "bisection", "adaptive", "floor"]


class Encoder:
    def __init__(self):
        self.reads = []  # bytes in the order the harness consumes them

    def integral(self, value, lo, hi):
        """ConsumeIntegralInRange<T>(lo, hi) returning value: as many bytes as the range needs, MSB first."""
        span = hi - lo
        assert lo <= value <= hi
        nbytes = 0
        while nbytes < 8 and (span >> (8 * nbytes)) > 0:
            nbytes += 1
        v = value - lo
        self.reads += [(v >> (8 * (nbytes - 1 - k))) & 0xFF for k in range(nbytes)]

    def boolean(self, b):
        self.integral(1 if b else 0, 0, 255)

    def fuzz_float(self, x):
        self.integral(0, 0, 7)  # case 0: raw bits
        self.integral(struct.unpack("<I", struct.pack("<f", x))[0], 0, 0xFFFFFFFF)

    def vec(self, v):
        for x in v:
            self.fuzz_float(x)

    def data(self):
        return bytes(reversed(self.reads))


def encode(case):
    e = Encoder()
    e.integral(METHODS.index(case.get("method", "exact")), 0, len(METHODS))
    e.integral(0, 0, 1)  # ISA pick 0 (scalar) on any machine: the harness compares every supported ISA anyway
    e.boolean(False)     # not "plain": every coefficient is read as a float
    for key, default in (("ambient", 0.1), ("diffuse", 0.9), ("specular", 0.0), ("exponent", 32.0)):
        e.fuzz_float(case.get(key, default))
    e.vec(case.get("colour", [1.0, 1.0, 1.0]))
    lights = case.get("lights", [{}])
    e.integral(len(lights), 0, 5)
    for l in range(4):
        light = lights[l] if l < len(lights) else {}
        e.integral(0, 0, 2)  # directional
        e.boolean(True)
        e.vec(light.get("direction", [0.0, 0.0, 1.0]))
        e.fuzz_float(light.get("intensity", 1.0))
    viewer = case.get("viewer", {})
    e.integral(viewer.get("kind", 0), 0, 3)
    e.boolean(viewer.get("kind", 0) == 0)
    e.vec(viewer.get("direction", [0.0, 0.0, 1.0]))
    halves = case.get("half_vectors", [])
    for l in range(4):
        e.vec(halves[l] if l < len(halves) else [0.0, 0.0, 1.0])
    e.fuzz_float(case.get("tolerance", 0.5))
    spans = case["spans"]
    e.integral(len(spans), 1, 6)
    for s in spans:
        count = s["count"]
        assert 0 <= count <= 2048
        if count <= 40:
            e.integral(2, 0, 15)
            e.integral(count, 0, 40)
        else:
            e.integral(8, 0, 15)
            e.integral(count, 0, 2048)
        e.vec(s["n0"])
        e.boolean(True)  # dn read as three floats
        e.vec(s["dn"])
        e.integral(1, 0, 7)  # both outputs
        e.integral(1, 0, 7)
    return e.data()


def h(s):
    return float.fromhex(s)


# Setups and spans at the edges the kernels guard, values exact in %a. The file names are the committed
# corpus's: a rename could reorder the seeds that CI's seeded fuzz run (SPANSHADE_FUZZ_RUNS) replays.
CASES = {
    "issue14-1-adaptive-small-magnitude": {
        "method": "adaptive", "tolerance": 0.5,
        "spans": [{"count": 21, "n0": [h("0x1p-30"), 0.0, 0.0], "dn": [h("-0x1.99999ap-35"), 0.0, h("0x1.99999ap-35")]}]},
    "issue14-1-adaptive-large-magnitude": {
        "method": "adaptive", "ambient": 0.1313, "diffuse": 0.9, "tolerance": 0.5,
        "lights": [{"direction": [0.3, 0.9, -0.3]}],
        "spans": [{"count": 5, "n0": [h("0x1.3280f8p+19"), h("0x1.984608p+32"), h("-0x1.9bc016p+11")],
                   "dn": [h("0x1.5ab6c2p+14"), h("0x1.4caee2p+13"), h("-0x1.98a1f8p+30")]}]},
    "issue14-2-adaptive-ghost-highlight": {
        "method": "adaptive", "ambient": 0.1, "diffuse": h("0x1.fbabecp-6"), "specular": h("0x1.0fcaep-1"),
        "exponent": 4096.0, "tolerance": 1.0,
        "lights": [{"direction": [h("-0x1.ffe41ap-1"), h("0x1.8fd576p-7"), h("0x1.10928ep-6")],
                    "intensity": h("0x1.6849bcp-1")}],
        "viewer": {"kind": 0, "direction": [h("0x1.5ae384p-4"), h("-0x1.faebdcp-3"), h("-0x1.ee2b54p-1")]},
        "spans": [{"count": 52, "n0": [h("-0x1.ebfb6cp-2"), h("0x1.70b414p-3"), h("-0x1.902532p-2")],
                   "dn": [h("-0x1.6cb8bap-9"), h("-0x1.83aae4p-10"), h("-0x1.98d8cap-11")]}]},
    "issue14-3-overflowing-end": {
        "method": "exact",
        "spans": [{"count": 3, "n0": [3e38, 0.0, 1e38], "dn": [-3e38, 0.0, 0.0]}]},
    "issue14-4-ftz-daz-tiny-normals": {
        "method": "exact",
        "spans": [{"count": 44, "n0": [h("-0x1.308bf6p-67"), h("-0x1.a45c1p-70"), h("0x1.8cd866p-64")],
                   "dn": [h("0x1.72142p-44"), h("0x1.18f566p-73"), h("0x1.937e62p-82")]}]},
    "issue14-5-zero-pixel-exponent-0": {
        "method": "gouraud", "specular": 0.5, "exponent": 0.0,
        "spans": [{"count": 3, "n0": [1.0, 0.0, 1.0], "dn": [-1.0, 0.0, -1.0]}]},
    "issue14-6-huge-coefficient": {
        "method": "exact", "ambient": 0.0, "diffuse": 0.9,
        "lights": [{"direction": [h("0x1.064d4p-3"), h("-0x1.b6f1a6p-1"), h("0x1.fe9396p-2")], "intensity": h("0x1p64")}],
        "spans": [{"count": 6, "n0": [h("0x1.54ce5ap+0"), h("-0x1.2457fcp+0"), h("0x1.00e6eep+0")],
                   "dn": [h("-0x1.0cc85ep-2"), h("0x1.8b7edap-2"), h("-0x1.902adp-3")]}]},
    "issue14-7-ill-conditioned-pixel": {
        "method": "exact-ieee", "lights": [{"direction": [-1.0, 1.0, 0.0]}],
        "spans": [{"count": 4, "n0": [1.0, 1e-6, 0.0], "dn": [h("-0x1.555556p-2"), 0.0, 0.0]}]},
    "issue14-9-lyon-ends-near-zero": {
        "method": "lyon", "specular": 0.4, "exponent": 32.0,
        "spans": [{"count": 30, "n0": [0.6, 0.0, 0.8], "dn": [-0.6 / 29.0, 1e-7, -0.8 / 29.0]}]},
    "issue16-1-highlight-whitens": {
        "method": "exact", "ambient": 0.1, "diffuse": 0.7, "specular": 0.5, "exponent": 32.0,
        "colour": [1.0, 0.5, 0.25],
        "spans": [{"count": 17, "n0": [0.0, 0.0, 1.0], "dn": [0.0, 0.0, 0.0]}]},
}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus", "fuzz_span")
    os.makedirs(out, exist_ok=True)
    for name, case in CASES.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(encode(case))
    print(f"make_span_corpus.py: {len(CASES)} inputs in {out}")


if __name__ == "__main__":
    main()
