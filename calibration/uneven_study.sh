#!/bin/bash
# The uneven-step study of docs/identify.md: logs as a robot's logger writes them
# (rows every 4-6 ms from a logger clock of its own, positions only, 20 s, sprung and
# damped passive knee, LQR + a 1.5 N m multisine, 0.002 rad angle noise), N seeds for
# each torque convention, optionally with an actuation delay; prints every fit and the
# summary against the targets in docs/identify.md.
# Usage: calibration/uneven_study.sh [SEEDS=20] [DELAY=0] [OUT=/tmp/uneven_study] [CONVENTIONS="a b"]
# (from anywhere; needs build/biped and python3). With DELAY > 0 the ankle acts DELAY s
# after the logged command and ankle.delay is fitted too (e.g. `uneven_study.sh 20 0.01`).
# CONVENTIONS: which of (a) held_sampled, (b) controller at the rows to run (both by
# default; the summary covers those run, over the seeds whose fit finished).
# IDENTIFY_ARGS: further options for every fit (e.g. IDENTIFY_ARGS="--continuity-angle 1e-5").
set -euo pipefail
cd "$(dirname "$0")/.."
B=${BIPED:-$PWD/build/biped}
SEEDS=${1:-20}
DELAY=${2:-0}
OUT=${3:-/tmp/uneven_study}
CONVENTIONS=${4:-a b}
mkdir -p "$OUT"
M=models/paper_biped.yaml
TRUTH="--set ankle.stiffness=2.5 --set ankle.damping=0.15 --set knee.stiffness=1.0 --set knee.damping=0.03"
FIT=ankle.stiffness,ankle.damping,knee.stiffness,knee.damping
if [ "$DELAY" != "0" ]; then TRUTH="$TRUTH --set ankle.delay=$DELAY"; FIT=$FIT,ankle.delay; fi
REC="$B record --model $M $TRUTH --duration 20 --rate 200 --log-rate 200 --log-jitter 0.001 \
     --excitation multisine --amplitude 1.5 --noise 0.002"
# SUMMARY_ONLY=1: no fits, only the summary of the fits already in OUT (e.g. a run stopped).
[ -n "${SUMMARY_ONLY:-}" ] || for seed in $(seq 1 "$SEEDS"); do
  # (a) a 200 Hz controller, its held command read by the logger at its own rows;
  # (b) the controller itself running at the logger's uneven rows.
  for c in $CONVENTIONS; do
    if [ $c = a ]; then $REC --seed "$seed" --out "$OUT/a$seed.full.csv" > /dev/null
    else $REC --seed "$seed" --control-at-rows --out "$OUT/b$seed.full.csv" > /dev/null; fi
    cut -d, -f1-3,6-8 "$OUT/$c$seed.full.csv" > "$OUT/$c$seed.csv"  # positions only
    timing=zoh; [ $c = a ] && timing=held_sampled
    $B identify --model $M --log "$OUT/$c$seed.csv" --fit $FIT --torque-timing $timing --controller-rate 200 \
      ${IDENTIFY_ARGS:-} --out "$OUT/$c$seed.cal.yaml" --report "$OUT/$c$seed.report" > "$OUT/$c$seed.txt" 2>&1
  done
done
python3 - "$OUT" "$SEEDS" "$DELAY" "$CONVENTIONS" <<'PY'
import json, os, sys
out, seeds, delay, conventions = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4].split()
truth = {"ankle.stiffness": 2.5, "ankle.damping": 0.15, "knee.stiffness": 1.0, "knee.damping": 0.03}
tol = {"ankle.stiffness": 0.03, "ankle.damping": 0.10, "knee.stiffness": 0.15, "knee.damping": 0.15}
if delay > 0: truth["ankle.delay"] = delay
names = {"a": "200 Hz controller, held command sampled at the rows (held_sampled)",
         "b": "controller at the uneven rows (zoh)"}
for c in conventions:
    print(f"== {names[c]}, {seeds} seeds" + (f", ankle delay {delay*1e3:g} ms" if delay else ""))
    within = {p: 0 for p in truth}; cover = dict(within); errs = {p: [] for p in truth}; valid = 0
    zs = {p: [] for p in truth}  # (estimate - truth) / its standard error
    # A fit stopped by hand leaves no report: the summary is over the seeds that finished.
    done = [s for s in range(1, seeds + 1) if os.path.exists(f"{out}/{c}{s}.report/identify.json")]
    if len(done) < seeds:
        print(f"  (finished: {len(done)} of {seeds} seeds; missing {sorted(set(range(1, seeds + 1)) - set(done))})")
    for s in done:
        j = json.load(open(f"{out}/{c}{s}.report/identify.json"))
        valid += j["validation"]["passed"]
        row = []
        for p, t in truth.items():
            e = j["parameters"][p]
            v = e["value"]; ci = e["ci95"]
            ok = abs(v - t) <= 1e-3 if p.endswith("delay") else abs(v - t) <= tol[p] * t
            within[p] += ok
            cover[p] += ci is not None and ci[0] <= t <= ci[1]
            errs[p].append((v - t) * 1e3 if p.endswith("delay") else 100 * (v - t) / t)
            if e.get("std_error"): zs[p].append((v - t) / e["std_error"])
            row.append(f"{p} {errs[p][-1]:+6.2f}{' ms' if p.endswith('delay') else ' %'}")
        print(f"seed {s:2d}: " + ", ".join(row) + f", validation {'passed' if j['validation']['passed'] else 'FAILED'}")
    for p in truth:
        e = errs[p]; mean = sum(e) / len(e); sd = (sum((x - mean) ** 2 for x in e) / max(1, len(e) - 1)) ** 0.5
        unit = "ms" if p.endswith("delay") else "%"
        target = "1 ms" if p.endswith("delay") else f"{100*tol[p]:g} %"
        print(f"  {p:16s} within {target}: {within[p]:2d}/{len(done)}, 95 % interval covers the truth: {cover[p]:2d}/{len(done)}, "
              f"error mean {mean:+.2f} {unit}, spread {sd:.2f} {unit}")
        z = zs[p]
        if z:
            zm = sum(z) / len(z); zsd = (sum((x - zm) ** 2 for x in z) / max(1, len(z) - 1)) ** 0.5
            print(f"  {'':16s} z = error / standard error: mean |z| {sum(abs(x) for x in z) / len(z):.2f} "
                  f"(0.80 for an honest one), mean {zm:+.2f}, spread {zsd:.2f} (1 for an honest one), "
                  f"|z| <= 1.96 in {sum(abs(x) <= 1.96 for x in z)}/{len(z)}")
    print(f"  validation passed: {valid}/{len(done)}")
PY
