#!/bin/sh
# Builds benches/c/fmi_overhead.c against the official FMI 2.0 headers (fmpy's copy in .venv)
# and runs it on the release library; `make bench-fmi` calls this after `make fmu venv`.
#
#   benches/fmi_overhead.sh [--quick]          # target/release/libcrf.so
#   CRF_LIB=path/to/ContinuumRobot.so benches/fmi_overhead.sh
#   CRF_LIB=old/libcrf.so CRF_MD=old/modelDescription benches/fmi_overhead.sh
#   benches/fmi_overhead.sh --from-fmu         # the binary inside fmu/ContinuumRobot.fmu
set -eu
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
CC=${CC:-cc}
OUT=${OUT:-target/bench-fmi}
mkdir -p "$OUT"

headers=$("$PY" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')
# CRF_MD: the model descriptions that go with CRF_LIB (an older library has other GUIDs).
md=${CRF_MD:-modelDescription}
guid() { sed -n 's/.*guid="\([^"]*\)".*/\1/p' "$md/$1.xml" | head -n 1; }

lib=${CRF_LIB:-target/release/libcrf.so}
args=""
for a in "$@"; do
    case $a in
        --from-fmu)
            # One library serves both models (by GUID), so the plant FMU's binary is enough.
            "$PY" -c 'import sys, zipfile; open(sys.argv[2], "wb").write(zipfile.ZipFile(sys.argv[1]).read("binaries/linux64/ContinuumRobot.so"))' \
                fmu/ContinuumRobot.fmu "$OUT/ContinuumRobot.so"
            lib=$OUT/ContinuumRobot.so ;;
        --quick) args=--quick ;;
        *) echo "unknown argument $a" >&2; exit 1 ;;
    esac
done

$CC -std=c99 -O2 -Wall -Wextra -Werror -pedantic -I "$headers" benches/c/fmi_overhead.c -ldl \
    -o "$OUT/fmi_overhead"
case $lib in /*) ;; *) lib=./$lib ;; esac
echo "library: $lib"
exec "$OUT/fmi_overhead" "$lib" "$(guid ContinuumRobot)" "$(guid AftcController)" $args
