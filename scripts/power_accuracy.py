#!/usr/bin/env python3
"""The accuracy of ftauv's `x^a` (src/power.rs) and of the C library's `powf`, against
`exp(a ln x)` in 50-digit decimal arithmetic, over the draws `examples/power_dump.rs` prints
(one per line: x, a, ftauv's x^a, powf's x^a, as the hex bits of doubles):

    cargo run --release --example power_dump -- 200000 | python3 scripts/power_accuracy.py

Results that are not normal numbers (0, subnormal, inf) are left out. Prints one JSON object:
the largest error of each in ulps, the share of correctly rounded results (error < 0.5 ulp)
of each, and the share where the two give the same bits.
"""
import json
import math
import struct
import sys
from decimal import Decimal, getcontext

getcontext().prec = 50


def double(h):
    return struct.unpack("<d", struct.pack("<Q", int(h, 16)))[0]


n = 0
worst = {"ftauv": Decimal(0), "powf": Decimal(0)}
rounded = {"ftauv": 0, "powf": 0}
same = 0
for line in sys.stdin:
    x, a, ours, libc = (double(h) for h in line.split())
    if not (sys.float_info.min <= ours < math.inf):
        continue
    n += 1
    exact = (Decimal(a) * Decimal(x).ln()).exp()
    ulp = Decimal(math.ulp(float(exact)))
    for name, v in (("ftauv", ours), ("powf", libc)):
        e = abs(Decimal(v) - exact) / ulp
        worst[name] = max(worst[name], e)
        rounded[name] += e < Decimal("0.5")
    same += ours == libc
print(json.dumps({
    "draws": n,
    "max_ulp": {k: round(float(v), 4) for k, v in worst.items()},
    "correctly_rounded_share": {k: round(v / n, 6) for k, v in rounded.items()},
    "same_bits_as_powf_share": round(same / n, 6),
}, indent=1))
