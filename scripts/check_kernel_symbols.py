#!/usr/bin/env python3
"""The per-instruction-set bond kernels share no out-of-line code (model/CMakeLists.txt).

Each model/bonds/bond_kernel_<arch>.cpp is compiled with its own instruction-set flags. A weak symbol
(an inline function or template the compiler emitted out of line) that such an object shares with another
object could be taken by the linker from the wider instruction set and then run on a processor without
it. Usage: check_kernel_symbols.py OBJECT... (the objects of dem_core); exit status 1 names each shared
symbol and the objects that define it.
"""
import subprocess
import sys
from pathlib import Path

IGNORED = {"DW.ref.__gxx_personality_v0"}  # the exception personality's reference: the same everywhere


def defined(obj):
    out = subprocess.run(["nm", "--defined-only", obj], check=True, capture_output=True, text=True).stdout
    syms = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 3:
            syms[parts[2]] = parts[1]
    return syms


def main(objects):
    kernels = [o for o in objects if Path(o).name.startswith("bond_kernel_")]
    if len(kernels) < 2:
        print(f"expected the per-instruction-set kernel objects among the arguments, found {kernels}")
        return 1
    symbols = {o: defined(o) for o in objects}
    shared = []
    for k in kernels:
        for name, kind in symbols[k].items():
            if kind not in "WVu" or name in IGNORED:
                continue
            others = [Path(o).name for o in objects if o != k and name in symbols[o]]
            if others:
                shared.append(f"{name} ({Path(k).name} and {', '.join(others)})")
    for s in shared:
        print("shared out-of-line code:", s)
    print(f"{len(kernels)} kernel objects, {len(objects)} objects, {len(shared)} shared weak symbols")
    return 1 if shared else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
