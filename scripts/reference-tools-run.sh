#!/usr/bin/env bash
# Runs the FMI project's reference tools, as scripts/reference-tools.sh built them into TOOLS, on
# a folder of built FMUs (docs/compatibility.md):
#
#   scripts/reference-tools-run.sh TOOLS FMU_DIR CRF OUT
#
#   TOOLS    the tool folder (bin/fmusim, bin/fmil_run)
#   FMU_DIR  a folder laid out like `make fmu`'s fmu/: ContinuumRobot.fmu, AftcController.fmu,
#            fmi3/ContinuumRobot.fmu, fmi3/AftcController.fmu, ClosedLoop.fmu
#   CRF      the native runner (target/release/crf), the reference for ClosedLoop.fmu's e1
#   OUT      a folder for the CSVs, state files and logs (created; an earlier run's is replaced,
#            any other non-empty folder refused)
#
# The runs, one line each (tool, FMU, result, wall time), the tool's output in OUT/logs/:
#   fmusim    --interface-type cs --stop-time 60 --output-interval 0.001 on all five FMUs;
#   compare   the FMI 3.0 plant's fmusim trajectory with the FMI 2.0 plant's (every output,
#             TOL_PLANT), and ClosedLoop.fmu's e1_1, e1_2 with `crf simulate --controller aftc
#             --out` at every sample (TOL_E1);
#   state     on each of the four plain FMUs, fmusim 0..1 s with --final-fmu-state-file, then
#             1..2 s from that file with --initial-fmu-state-file, compared with the 60 s run
#             (TOL_STATE). fmusim passes the state itself where fmi2FreeFMUstate and
#             fmi3FreeFMUState take its address: an FMU that refuses it ends both runs with
#             Error, which is reported as "refused" (the master's bug), a crash as CRASH;
#   fmusim me the four plain FMUs as Model Exchange with fmusim's CVode (--solver cvode,
#             --tolerance ME_RTOL), 10 s: the plants under the constant input u_F = (1, 0.5) N
#             at 1 ms output points, the controllers under a constant measurement at T/4
#             (T = sample_period, 1 ms); each again as Co-Simulation with the same inputs;
#   compare   each plant's ME states with its CS run at every 1 ms sample (TOL_ME_PLANT), the
#             FMI 3.0 plant's ME trajectory with the FMI 2.0 plant's (every output, TOL_PLANT),
#             each controller's u_F after every sample event with its CS run (TOL_ME_CTRL);
#   samples   each controller's ME outputs change only at events, which are all at k T, and
#             every k T is one (scripts/reference-tools-samples.py);
#   fmil_run  FMI Library's import of all five FMUs, 60 s at 1 ms (tests/c/fmil_run.c), with
#             the continuous states it parses from a model description's Model Exchange part.
# A failing run is re-run with --log-fmi-calls to name the first FMI call that did not return
# OK. Each run is stopped after TIMEOUT seconds (default 600). Exit status 0 when every run
# passed ("refused" counts as passed), 1 otherwise, 2 on a usage error.
set -uo pipefail

[ $# -eq 4 ] || {
    sed -n '5p' "$0" >&2
    exit 2
}
TOOLS=$1
FMU_DIR=$2
CRF=$3
OUT=$4
HERE=$(cd "$(dirname "$0")" && pwd)
FMUSIM=$TOOLS/bin/fmusim
FMIL_RUN=$TOOLS/bin/fmil_run
COMPARE=$HERE/reference-tools-compare.py
TIMEOUT=${TIMEOUT:-600}
# Same core and fmusim's same step arithmetic in both FMI versions: the plants must agree.
TOL_PLANT=1e-12
# ClosedLoop.fmu against the native runner, e1 (docs/interoperability.md §3 and §7).
TOL_E1=1e-9
# A restart from the saved state at t = 1 s steps by (1 + k h) - (1 + (k-1) h), not k h - (k-1) h.
TOL_STATE=1e-10
# fmusim's CVode: BDF, relative tolerance ME_RTOL, absolute tolerance ME_RTOL x each state's
# nominal (1 rad, 1 rad/s); without --tolerance fmusim takes 1e-4.
ME_RTOL=1e-10
# The plant's states in ME (CVode at ME_RTOL) against CS (RK6 at 1 ms): measured 5.9e-9 rad
# and 5.9e-8 rad/s at ME_RTOL = 1e-10; the bound leaves a factor of about 2 on the rates.
TOL_ME_PLANT=1e-7
# The controller's u_F after a sample event against CS at the same communication point: the
# ME samples are at 0 + k T, fmusim's CS steps by (k + 1) h - k h, which differs from T in the
# last bits (u_F is at most 50 N).
TOL_ME_CTRL=1e-9
SAMPLES=$HERE/reference-tools-samples.py

for f in "$FMUSIM" "$FMIL_RUN" "$CRF"; do
    [ -x "$f" ] || {
        echo "reference-tools-run: $f is missing: build it first (scripts/reference-tools.sh)" >&2
        exit 2
    }
done
FMUS=(ContinuumRobot.fmu AftcController.fmu fmi3/ContinuumRobot.fmu fmi3/AftcController.fmu
    ClosedLoop.fmu)
PLAIN=("${FMUS[@]:0:4}")
for f in "${FMUS[@]}"; do
    [ -f "$FMU_DIR/$f" ] || {
        echo "reference-tools-run: $FMU_DIR/$f is missing" >&2
        exit 2
    }
done

# OUT is emptied only when it is missing, empty or an earlier run's (its marker file).
if [ -d "$OUT" ] && [ -n "$(ls -A "$OUT")" ] && [ ! -f "$OUT/.reference-tools-run" ]; then
    echo "reference-tools-run: $OUT is not empty and not an earlier run's output: not touching it" >&2
    exit 2
fi
rm -rf "$OUT"
mkdir -p "$OUT/csv" "$OUT/state" "$OUT/logs"
touch "$OUT/.reference-tools-run"
failures=0

# A file name for an FMU's label: fmi3/ContinuumRobot.fmu -> fmi3-ContinuumRobot.
slug() {
    local s=${1%.fmu}
    echo "${s//\//-}"
}

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f s", b - a }'; }

line() { printf '%-9s %-24s %-9s %s\n' "$1" "$2" "$3" "$4"; }

# describe_exit RC [fmusim]: how a process ended; fmusim's exit status is the FMIStatus of the
# simulation (0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal).
describe_exit() {
    local rc=$1 names=()
    [ "${2:-}" != fmusim ] || names=(OK Warning Discard Error Fatal)
    if [ "$rc" -eq 124 ]; then
        echo "TIMEOUT after ${TIMEOUT} s"
    elif [ "$rc" -gt 128 ]; then
        echo "CRASH (signal SIG$(kill -l $((rc - 128)) 2>/dev/null || echo $((rc - 128))))"
    else
        echo "exit $rc${names[$rc]:+ (${names[$rc]})}"
    fi
}

# The first FMI call that did not return OK in an fmusim --log-fmi-calls log, else the last
# call logged (the one before a crash), and the FMU's first non-OK message.
diagnose() {
    local log=$1 call msg
    call=$(grep -m1 -E ' -> (Warning|Discard|Error|Fatal|Pending|Unknown)' "$log")
    if [ -z "$call" ]; then
        call=$(grep -E ' -> ' "$log" | tail -1)
        [ ${#call} -le 160 ] || call="${call%%(*}(…) -> ${call##* -> }"
        call="crashed after $call"
    fi
    [ ${#call} -le 160 ] || call="${call%%(*}(…) -> ${call##* -> }"
    msg=$(grep -m1 -E '^\[(Warning|Discard|Error|Fatal)\]' "$log")
    echo "$call${msg:+; FMU: ${msg:0:300}}"
}

# fmusim unpacks each FMU into a temporary fmusim.XXXXXX folder of its own and removes it on
# exit, but not when it crashes: a crashed run's new folders are removed here.
unpacked() { find /tmp -maxdepth 1 -name 'fmusim.*' -user "$(id -u)" 2>/dev/null | sort; }
sweep_after_crash() {
    local rc=$1 before=$2
    [ "$rc" -gt 128 ] || return 0
    comm -13 <(echo "$before") <(unpacked) | while read -r d; do rm -rf -- "$d"; done
}

# run_fmusim LOG ARGS...: times fmusim ARGS (output in LOG); on a non-zero exit re-runs it with
# --log-fmi-calls into LOG.calls for the diagnosis. Sets RC, WALL and DIAG.
run_fmusim() {
    local log=$1 t0 t1 before rc2
    shift
    before=$(unpacked)
    t0=$(now)
    # Grouped, the shell's stderr to /dev/null: a crash shows in RC without the shell's report.
    { timeout "$TIMEOUT" "$FMUSIM" "$@" >"$log" 2>&1; } 2>/dev/null
    RC=$?
    t1=$(now)
    sweep_after_crash "$RC" "$before"
    DIAG=""
    if [ "$RC" -ne 0 ]; then
        { timeout "$TIMEOUT" stdbuf -oL "$FMUSIM" --log-fmi-calls "$@" >"$log.calls" 2>&1; } 2>/dev/null
        rc2=$?
        sweep_after_crash "$rc2" "$before"
        DIAG=$(diagnose "$log.calls")
    fi
    WALL=$(elapsed "$t0" "$t1")
}

echo "# $(head -2 "$TOOLS/VERSIONS" 2>/dev/null | tr '\n' ';') FMUs from $FMU_DIR"
line tool FMU result "wall time, details"

# --- fmusim, 60 s at 1 ms ---------------------------------------------------------------------
for f in "${FMUS[@]}"; do
    s=$(slug "$f")
    run_fmusim "$OUT/logs/fmusim-$s.log" --interface-type cs --stop-time 60 \
        --output-interval 0.001 --output-file "$OUT/csv/$s.csv" "$FMU_DIR/$f"
    if [ "$RC" -eq 0 ]; then
        line fmusim "$f" ok "$WALL"
    else
        failures=$((failures + 1))
        line fmusim "$f" FAIL "$WALL; $(describe_exit "$RC" fmusim); $DIAG"
    fi
done

# --- comparisons ------------------------------------------------------------------------------
t0=$(now)
if res=$(python3 "$COMPARE" "$OUT/csv/fmi3-ContinuumRobot.csv" "$OUT/csv/ContinuumRobot.csv" \
    --tol "$TOL_PLANT"); then
    line compare "fmi3 vs fmi2 plant" ok "$(elapsed "$t0" "$(now)"); $res"
else
    failures=$((failures + 1))
    line compare "fmi3 vs fmi2 plant" FAIL "$(elapsed "$t0" "$(now)"); $res"
fi

t0=$(now)
if "$CRF" simulate --controller aftc --out "$OUT/csv/native.csv" >"$OUT/logs/crf.log" 2>&1; then
    res=$(python3 "$COMPARE" "$OUT/csv/ClosedLoop.csv" "$OUT/csv/native.csv" --columns e1_1,e1_2 \
        --tol "$TOL_E1")
    rc=$?
else
    res="crf simulate failed (logs/crf.log)"
    rc=1
fi
if [ "$rc" -eq 0 ]; then
    line compare "ClosedLoop vs crf e1" ok "$(elapsed "$t0" "$(now)"); $res"
else
    failures=$((failures + 1))
    line compare "ClosedLoop vs crf e1" FAIL "$(elapsed "$t0" "$(now)"); $res"
fi

# --- Model Exchange ----------------------------------------------------------------------------
# fmusim's CSV has two rows at an event instant (before and after it); the comparison takes the
# one after, which holds from that instant on, as a CS row does. The plant's u1, u2, xi1, xi2
# are not compared with CS: in CS they are the force of the last step (0 at the start), in ME
# the force at the instant.
PLANT_U=(--start-value u_F1 1 --start-value u_F2 0.5)
CTRL_Y=(--start-value theta 0.1 --start-value phi -0.1 --start-value theta_dot 0
    --start-value phi_dot 0)
STATES=theta,phi,theta_dot,phi_dot

# me_run FMU INTERVAL STOP INPUT_ARGS...: fmusim as ME and as CS from 0 to STOP s; sets ME_CSV
# and CS_CSV (empty for a run that failed). The plant runs 15 s, across its fault onset at 10 s
# (a time event after which the importer must restart its integrator).
me_run() {
    local f=$1 dt=$2 stop=$3 s
    shift 3
    s=$(slug "$f")
    ME_CSV=$OUT/csv/me-$s.csv
    run_fmusim "$OUT/logs/fmusim-me-$s.log" --interface-type me --solver cvode \
        --tolerance "$ME_RTOL" --stop-time "$stop" --output-interval "$dt" "$@" \
        --output-file "$ME_CSV" "$FMU_DIR/$f"
    if [ "$RC" -eq 0 ]; then
        line "fmusim me" "$f" ok "$WALL; cvode, rtol $ME_RTOL, $stop s, output every $dt s"
    else
        failures=$((failures + 1))
        line "fmusim me" "$f" FAIL "$WALL; $(describe_exit "$RC" fmusim); $DIAG"
        ME_CSV=""
    fi
    CS_CSV=$OUT/csv/me-cs-$s.csv
    run_fmusim "$OUT/logs/fmusim-me-cs-$s.log" --interface-type cs --stop-time "$stop" \
        --output-interval 0.001 "$@" --output-file "$CS_CSV" "$FMU_DIR/$f"
    if [ "$RC" -ne 0 ]; then
        failures=$((failures + 1))
        line fmusim "$f" FAIL "$WALL; CS with the same inputs: $(describe_exit "$RC" fmusim); $DIAG"
        CS_CSV=""
    fi
}

# A short label: fmi3/AftcController.fmu -> fmi3 controller.
me_label() {
    local v=""
    case $1 in fmi3/*) v="fmi3 " ;; esac
    case $1 in *ContinuumRobot.fmu) echo "${v}plant" ;; *) echo "${v}controller" ;; esac
}

# check LABEL WHAT COMMAND...: one line for a comparison or check script's verdict.
check() {
    local label=$1 what=$2 t0 res
    shift 2
    t0=$(now)
    if res=$("$@"); then
        line "$label" "$what" ok "$(elapsed "$t0" "$(now)"); $res"
    else
        failures=$((failures + 1))
        line "$label" "$what" FAIL "$(elapsed "$t0" "$(now)"); $res"
    fi
}

for f in ContinuumRobot.fmu fmi3/ContinuumRobot.fmu; do
    me_run "$f" 0.001 15 "${PLANT_U[@]}"
    [ -z "$ME_CSV" ] || [ -z "$CS_CSV" ] || check compare "$(me_label "$f") ME vs CS" \
        python3 "$COMPARE" "$ME_CSV" "$CS_CSV" --columns "$STATES" --tol "$TOL_ME_PLANT"
done
if [ -s "$OUT/csv/me-fmi3-ContinuumRobot.csv" ] && [ -s "$OUT/csv/me-ContinuumRobot.csv" ]; then
    check compare "fmi3 vs fmi2 plant ME" python3 "$COMPARE" \
        "$OUT/csv/me-fmi3-ContinuumRobot.csv" "$OUT/csv/me-ContinuumRobot.csv" --tol "$TOL_PLANT"
fi
for f in AftcController.fmu fmi3/AftcController.fmu; do
    me_run "$f" 0.00025 10 "${CTRL_Y[@]}"
    [ -z "$ME_CSV" ] || check samples "$f" python3 "$SAMPLES" "$ME_CSV" --period 0.001
    [ -z "$ME_CSV" ] || [ -z "$CS_CSV" ] || check compare "$(me_label "$f") ME vs CS" \
        python3 "$COMPARE" "$ME_CSV" "$CS_CSV" --columns u_F1,u_F2 --tol "$TOL_ME_CTRL"
done

# --- FMU state files --------------------------------------------------------------------------
# A state run passes when it exits 0, or when the only call that failed is fmusim's free of the
# state with the wrong pointer (refused): no crash, no other error.
state_verdict() {
    local what=$1
    if [ "$RC" -eq 0 ]; then
        VERDICT=ok
    elif [ "$RC" -gt 128 ] || [ "$RC" -eq 124 ]; then
        VERDICT=FAIL
    elif grep -m1 -E ' -> (Warning|Discard|Error|Fatal)' "$OUT/logs/state-$s-$what.log.calls" \
        | grep -qE '^fmi(2FreeFMUstate|3FreeFMUState)\('; then
        VERDICT=refused
    else
        VERDICT=FAIL
    fi
    [ "$VERDICT" != FAIL ] || failures=$((failures + 1))
}

for f in "${PLAIN[@]}"; do
    s=$(slug "$f")
    st=$OUT/state/$s.state
    run_fmusim "$OUT/logs/state-$s-save.log" --interface-type cs --stop-time 1 \
        --output-interval 0.001 --final-fmu-state-file "$st" --output-file "$OUT/csv/$s-0-1.csv" \
        "$FMU_DIR/$f"
    state_verdict save
    saved="no state file"
    [ ! -f "$st" ] || saved="state file $(stat -c %s "$st") bytes"
    line state "$f" "$VERDICT" "$WALL; save 0..1 s: $(describe_exit "$RC" fmusim), $saved${DIAG:+; $DIAG}"
    if [ ! -s "$st" ]; then
        failures=$((failures + 1))
        line state "$f" FAIL "restore 1..2 s: not run, no state file"
        continue
    fi
    run_fmusim "$OUT/logs/state-$s-restore.log" --interface-type cs --start-time 1 \
        --stop-time 2 --output-interval 0.001 --initial-fmu-state-file "$st" \
        --output-file "$OUT/csv/$s-1-2.csv" "$FMU_DIR/$f"
    state_verdict restore
    cmp=""
    if [ "$RC" -eq 0 ]; then
        cmp=$(python3 "$COMPARE" "$OUT/csv/$s-1-2.csv" "$OUT/csv/$s.csv" --tol "$TOL_STATE") \
            || { VERDICT=FAIL; failures=$((failures + 1)); }
        cmp="; against the 60 s run: $cmp"
    fi
    line state "$f" "$VERDICT" "$WALL; restore 1..2 s: $(describe_exit "$RC" fmusim)${DIAG:+; $DIAG}$cmp"
done

# --- FMI Library ------------------------------------------------------------------------------
for f in "${FMUS[@]}"; do
    s=$(slug "$f")
    log=$OUT/logs/fmil-$s.log
    t0=$(now)
    { timeout "$TIMEOUT" "$FMIL_RUN" "$FMU_DIR/$f" >"$log" 2>&1; } 2>/dev/null
    RC=$?
    WALL=$(elapsed "$t0" "$(now)")
    if [ "$RC" -eq 0 ]; then
        finals=$(grep -E '^fmil_run: [A-Za-z_][A-Za-z_0-9]* = ' "$log" | head -3 \
            | sed 's/^fmil_run: //' | paste -sd ';' | sed 's/;/, /g')
        me=$(grep -m1 '^fmil_run: Model Exchange: ' "$log" | sed 's/^fmil_run: //; s/:$//')
        line fmil_run "$f" ok "$WALL; ${me:-no Model Exchange}; at 60 s: $finals"
    else
        failures=$((failures + 1))
        why=$(grep -v -E '^fmil_run: (FMI [23]|[0-9]+ steps|FAILED|interfaces |Model Exchange: |[a-zA-Z_0-9]+ = )' "$log" | head -3 \
            | sed 's/^fmil_run: //' | tr '\n' ' ')
        line fmil_run "$f" FAIL "$WALL; $(describe_exit "$RC" | sed 's/ (.*)//'); ${why:0:400}"
    fi
done

echo "# $failures failed; logs in $OUT/logs"
[ "$failures" -eq 0 ]
