#!/usr/bin/env python3
"""Only the SIMD kernels use instructions beyond x86-64's baseline (model/CMakeLists.txt).

Each model/bonds/bond_kernel_<arch>.cpp and model/contact/contact_kernel_<arch>.cpp is compiled with its
own instruction-set flag and runs only when the processor has it. Any other code of a linked binary that came out with AVX (VEX- or EVEX-encoded
instructions, ymm/zmm/mask registers) -- an inline function the linker took from a kernel's object, say --
would crash on a processor without it. Usage: check_kernel_isolation.py BINARY...; disassembles each
(objdump) and exits 1 naming every other function that has such instructions, or if a kernel is missing.
"""
import re
import subprocess
import sys

KERNELS = ("void dem::bond_simd::run<xsimd::avx2>(", "void dem::bond_simd::run<xsimd::avx512f>(",
           "void dem::contact_simd::run<xsimd::avx2, (dem::TangentialSpring)0>(",
           "void dem::contact_simd::run<xsimd::avx512f, (dem::TangentialSpring)0>(",
           "void dem::contact_simd::run_walls<xsimd::avx2, (dem::TangentialSpring)0>(",
           "void dem::contact_simd::run_walls<xsimd::avx512f, (dem::TangentialSpring)0>(")  # objdump -C names
# A function instantiated for a wide architecture (its name carries it, e.g. Lanes<xsimd::avx2>::dot, kept
# out of line by an unoptimised build) is reached only from that architecture's kernel.
FOR_WIDE_ARCH = re.compile(r"xsimd::(avx2|avx512f)\b")
HEADER = re.compile(r"^[0-9a-f]+ <(.*)>:$")
WIDE = re.compile(r"%[yz]mm\d|%k[0-7]\b")


def wide_functions(binary):
    asm = subprocess.run(["objdump", "-d", "-C", "--no-show-raw-insn", binary],
                         check=True, capture_output=True, text=True).stdout
    counts, fn = {}, None
    for line in asm.splitlines():
        m = HEADER.match(line)
        if m:
            fn = m.group(1)
            continue
        parts = line.split("\t")
        if fn is None or len(parts) < 2:
            continue
        mnemonic = parts[1].split()[0] if parts[1].split() else ""
        if mnemonic.startswith("v") or WIDE.search(line):  # every VEX/EVEX mnemonic starts with v
            counts[fn] = counts.get(fn, 0) + 1
    return counts


def main(binaries):
    if not binaries:
        print("usage: check_kernel_isolation.py BINARY...")
        return 2
    failed = False
    for b in binaries:
        counts = wide_functions(b)
        kernels = [k for k in KERNELS if any(f.startswith(k) for f in counts)]
        others = {f: n for f, n in counts.items() if not f.startswith(KERNELS) and not FOR_WIDE_ARCH.search(f)}
        for f, n in sorted(others.items()):
            print(f"{b}: {f} has {n} instruction(s) beyond the baseline")
        if len(kernels) != len(KERNELS):
            print(f"{b}: the kernels {[k for k in KERNELS if k not in kernels]} are missing from the disassembly")
        failed |= bool(others) or len(kernels) != len(KERNELS)
        print(f"{b}: wider instructions in {len(kernels)} kernel(s), {len(others)} other function(s)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
