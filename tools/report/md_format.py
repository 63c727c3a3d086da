"""Number formatting shared by the BENCHMARKS.md sections."""
import math


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


def fx(x):
    """A speedup factor: "1.23x"."""
    return "n/a" if x is None else f"{x:.2f}x"
