"""Where a run ran: CPU model, the numpy and SIMD kernels that computed its floats, Python, libc,
numba and fsmlang, as strings; written into every metrics.json and every row of results.csv, since
float bits (and so a long run's outcome) may differ between machines (docs/simulator.md,
"Reproducibility")."""

from __future__ import annotations

import platform
from functools import cache
from importlib import metadata


def _cpu_model() -> str:
    """The CPU's model name (Linux's /proc/cpuinfo), else what the platform module knows."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as f:
            for line in f:
                key, _, value = line.partition(":")
                if key.strip() in ("model name", "Model", "Hardware", "cpu model") and value.strip():
                    return value.strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


def _numpy_simd() -> str:
    """numpy's SIMD targets: the build's baseline and those dispatched to on this CPU (public API)."""
    import numpy as np

    simd = np.show_config(mode="dicts").get("SIMD Extensions", {})
    baseline = " ".join(simd.get("baseline", [])) or "none"
    found = " ".join(simd.get("found", [])) or "none"
    return f"baseline {baseline}; dispatched {found}"


def _version_of(distribution: str) -> str:
    """An installed distribution's version without importing it (numba's import is slow)."""
    try:
        return metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return "not installed"


@cache  # the platform does not change within a process; a sweep asks once per run
def platform_record() -> dict[str, str]:
    """{'cpu', 'machine', 'python', 'libc', 'numpy', 'numpy_simd', 'numba', 'fsmlang'} of this process."""
    import numpy as np

    from ._version import __version__

    libc = " ".join(part for part in platform.libc_ver() if part) or platform.system()
    return {"cpu": _cpu_model(), "machine": platform.machine(), "python": platform.python_version(),
            "libc": libc, "numpy": np.__version__, "numpy_simd": _numpy_simd(),
            "numba": _version_of("numba"), "fsmlang": __version__}
