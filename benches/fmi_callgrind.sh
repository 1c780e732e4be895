#!/bin/sh
# Instructions per call, independent of the machine's load: each benchmark of the C harness
# (through dlopen) and of benches/fmi2.rs (the core alone) runs under callgrind REPS and 2·REPS
# times; the difference of the totals over REPS is the cost of one call, without the start-up.
# Needs the C harness (benches/fmi_overhead.sh builds it) and the bench binary
# (cargo builds it); `make bench-fmi-ir` runs it.
set -eu
cd "$(dirname "$0")/.."
OUT=${OUT:-target/bench-fmi}
harness=$OUT/fmi_overhead
# The bench binary, whose file name carries a hash: ask cargo which it is.
rust=$(cargo bench --bench fmi2 --no-run --message-format=json 2>/dev/null |
    grep '"kind":\["bench"\]' | sed -n 's/.*"executable":"\([^"]*\)".*/\1/p')
lib=./target/release/libcrf.so
guid() { sed -n 's/.*guid="\([^"]*\)".*/\1/p' "modelDescription/$1.xml" | head -n 1; }
plant=$(guid ContinuumRobot)
ctrl=$(guid AftcController)

ir() { # command... -> total instructions
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
per_call() { # kind name reps
    if [ "$1" = c ]; then
        a=$(ir "$harness" "$lib" "$plant" "$ctrl" "$2" "$3")
        b=$(ir "$harness" "$lib" "$plant" "$ctrl" "$2" $(($3 * 2)))
    else
        a=$(CRF_IR="$2:$3" ir "$rust")
        b=$(CRF_IR="$2:$(($3 * 2))" ir "$rust")
    fi
    printf '%-8s %-48s %10d Ir/call\n' "$1" "$2" $(((b - a) / $3))
}

for name in "plant fmi2SetReal (u_F, 2 values)" "plant fmi2SetReal (1 value)" \
    "plant fmi2GetReal (state, 4 values)" "plant fmi2GetReal (1 value)" \
    "controller fmi2SetReal (state, 4 values)" "controller fmi2SetReal (1 value)" \
    "controller fmi2GetReal (u_F, 2 values)" "controller fmi2GetReal (1 value)"; do
    per_call c "$name" 2000
done
per_call c "plant fmi2DoStep (1 ms)" 100
per_call rust "core Plant::step (1 ms)" 100
per_call c "controller fmi2DoStep (AFTC, 1 ms)" 100
per_call rust "core ControlUnit sample + advance (AFTC, 1 ms)" 100
per_call c "closed loop per 1 ms step (plant + AFTC)" 500
per_call rust "closed loop step via FMI (plant + AFTC, 1 ms)" 500
per_call rust "core closed loop step (plant + AFTC, 1 ms)" 500
