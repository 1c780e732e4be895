#!/usr/bin/env bash
# `make dist`: one archive per platform that `make fmu` just built, for C/C++ users of the
# native API (include/crf.h) and the FMI functions (include/crf_fmi2.h); docs/platforms.md
# says how to link each.
#
#   scripts/dist.sh STAGE OUT    # STAGE: the stripped libraries of scripts/platform-libs.sh
set -euo pipefail

STAGE=${1:?usage: $0 STAGE OUT}
OUT=${2:?usage: $0 STAGE OUT}
PY=${PY:-python3}
VERSION=$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -n 1)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
rm -f "$OUT"/crf-*

tree() {
    local dir=$WORK/$1
    mkdir -p "$dir/include" "$dir/lib"
    cp include/crf.h include/crf_fmi2.h "$dir/include/"
    echo "$dir"
}

# Linux: x86-64, and 64-bit Arm (Raspberry Pi OS 64-bit, Graviton, ...) when it was built.
linux() {
    [ -f "$STAGE/$1.so" ] || return 0
    name=crf-$VERSION-linux-$2
    d=$(tree "$name")
    cp "$STAGE/$1.so" "$d/lib/libcrf.so"
    tar -C "$WORK" -czf "$OUT/$name.tar.gz" "$name"
    echo "dist: $OUT/$name.tar.gz"
}
linux linux64 x86_64
linux aarch64-linux aarch64

if [ -f "$STAGE/win64.dll" ]; then
    name=crf-$VERSION-windows-x86_64
    d=$(tree "$name")
    mkdir -p "$d/bin"
    cp "$STAGE/win64.dll" "$d/bin/crf.dll"
    implib=target/x86_64-pc-windows-gnu/release/libcrf.dll.a
    dll=target/x86_64-pc-windows-gnu/release/crf.dll
    # The import library comes out of the same link as the DLL, written just before it; one
    # older by more than that link is another build's.
    if [ ! -f "$implib" ] || [ "$(stat -c %Y "$implib")" -lt $(($(stat -c %Y "$dll") - 60)) ]; then
        echo "dist: $implib is missing or older than crf.dll: run \`make fmu\`" >&2
        exit 1
    fi
    cp "$implib" "$d/lib/libcrf.dll.a"
    # MSVC links against a .lib, which `lib /def:crf.def /machine:x64 /out:crf.lib` makes
    # from this list of the DLL's exports (read from its export table, not from the headers).
    {
        echo "LIBRARY crf.dll"
        echo "EXPORTS"
        x86_64-w64-mingw32-objdump -p "$d/bin/crf.dll" |
            sed -n '/\[Ordinal\/Name Pointer\] Table/,/^$/p' |
            sed -n 's/^[[:space:]]*\[[[:space:]]*[0-9]*\][[:space:]]\+\([A-Za-z_][A-Za-z0-9_]*\)$/    \1/p'
    } >"$d/lib/crf.def"
    n=$(grep -c '^    ' "$d/lib/crf.def" || true)
    if [ "$n" -lt 34 ]; then
        echo "dist: only $n exports read from crf.dll for crf.def" >&2
        exit 1
    fi
    (cd "$WORK" && "$PY" -m zipfile -c "$OUT/$name.zip" "$name")
    echo "dist: $OUT/$name.zip ($n exports in lib/crf.def)"
fi

if [ -f "$STAGE/darwin64.dylib" ]; then
    name=crf-$VERSION-macos-universal
    d=$(tree "$name")
    cp "$STAGE/darwin64.dylib" "$d/lib/libcrf.dylib"
    tar -C "$WORK" -czf "$OUT/$name.tar.gz" "$name"
    echo "dist: $OUT/$name.tar.gz"
fi
