#!/usr/bin/env python3
"""Checks a portable build's machine code (lbm_core/simd.h): outside the SIMD copies'
namespaces (simd_avx2::, simd_avx512::) no function uses an AVX instruction, so the binary runs
on any x86-64 until the dispatcher picks a copy the CPU supports; the AVX2 copies use 256-bit
registers and no 512-bit ones, the AVX-512 copies use 512-bit registers (the target pragmas
took effect). Usage: check_simd_code.py OBJDUMP FILE... (objects, archives or shared modules)."""
import re
import subprocess
import sys

FUNC = re.compile(r"^[0-9a-f]+ <(.*)>:$")
VEX = re.compile(r"^\s*[0-9a-f]+:\s+(v[a-z0-9]+)\b")    # AVX mnemonics all start with v


def functions(objdump, path):
    out = subprocess.run([objdump, "-d", "-C", "--no-show-raw-insn", path], check=True,
                         capture_output=True, text=True).stdout
    name, body = None, []
    for line in out.splitlines():
        m = FUNC.match(line)
        if m:
            if name:
                yield name, body
            name, body = m.group(1), []
        elif name:
            body.append(line)
    if name:
        yield name, body


def main():
    objdump, paths = sys.argv[1], sys.argv[2:]
    errors, seen = [], {"simd_avx2::": set(), "simd_avx512::": set()}
    for path in paths:
        for name, body in functions(objdump, path):
            text = "\n".join(body)
            level = next((ns for ns in seen if ns in name), None)
            if level is None:
                vex = [m.group(1) for m in map(VEX.match, body) if m]
                if vex:
                    errors.append(f"{path}: {name[:120]}: AVX instructions outside the SIMD "
                                  f"copies ({', '.join(sorted(set(vex))[:5])})")
                continue
            seen[level].add("ymm" if "%ymm" in text else "")
            seen[level].add("zmm" if "%zmm" in text else "")
            if level == "simd_avx2::" and "%zmm" in text:
                errors.append(f"{path}: {name[:120]}: 512-bit registers in the AVX2 copy")
    if "ymm" not in seen["simd_avx2::"]:
        errors.append("no AVX2 copy uses 256-bit registers (target pragma ineffective?)")
    if "zmm" not in seen["simd_avx512::"]:
        errors.append("no AVX-512 copy uses 512-bit registers (target pragma ineffective?)")
    for e in errors:
        print(e)
    print(f"checked {len(paths)} files: {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
