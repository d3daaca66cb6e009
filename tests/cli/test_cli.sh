#!/usr/bin/env bash
# Command-line behaviour as a user meets it: listing and describing plugins, exit codes, one-line
# error messages with file:line:column, and results that appear atomically (never partial, unless
# --keep-partial asks for OUT.partial).
#
# usage: test_cli.sh TRACKDYN_BINARY SOURCE_DIR TEST_PLUGIN_DIR
# Prints what it checks; exits non-zero at the first failure.
set -u

if [[ $# -ne 3 ]]; then
  echo "usage: $0 TRACKDYN_BINARY SOURCE_DIR TEST_PLUGIN_DIR" >&2
  exit 64
fi
BIN=$1
SRC=$2
TPD=$3
SEED=$SRC/scenarios/seed
unset TRACKDYN_PLUGIN_PATH  # only the built-in folder and what a test passes with --plugin-dir

WORK=$(mktemp -d "${TMPDIR:-/tmp}/trackdyn_cli_test.XXXXXX")
BG_PID=""
cleanup() {
  if [[ -n $BG_PID ]]; then kill -KILL "$BG_PID" 2>/dev/null; fi
  rm -rf "$WORK"
}
trap cleanup EXIT

CHECKS=0
check() { echo "check: $*"; }
ok() { CHECKS=$((CHECKS + 1)); echo "  ok: $*"; }
fail() {
  echo "  FAIL: $*" >&2
  if [[ -s $WORK/stdout ]]; then echo "  --- stdout:" >&2; sed 's/^/  | /' "$WORK/stdout" >&2; fi
  if [[ -s $WORK/stderr ]]; then echo "  --- stderr:" >&2; sed 's/^/  | /' "$WORK/stderr" >&2; fi
  exit 1
}
# run CMD...: runs it with stdout/stderr captured in $WORK/stdout, $WORK/stderr; exit code in RC.
run() {
  "$@" >"$WORK/stdout" 2>"$WORK/stderr"
  RC=$?
}
expect_rc() { # expect_rc CODE
  if [[ $RC -eq $1 ]]; then ok "exit code $1"; else fail "exit code $RC, expected $1"; fi
}
expect_out_line() { # expect_out_line 'exact line' : a whole line of stdout
  if grep -qFx -- "$1" "$WORK/stdout"; then ok "stdout has line: $1"; else fail "stdout lacks the line: $1"; fi
}
expect_contains() { # expect_contains stdout|stderr 'text'
  if grep -qF -- "$2" "$WORK/$1"; then ok "$1 contains: $2"; else fail "$1 lacks: $2"; fi
}
expect_one_error_line() { # exactly one line on stderr, and it starts with "error: "
  local n_err n_all
  n_err=$(grep -c '^error: ' "$WORK/stderr")
  n_all=$(wc -l <"$WORK/stderr")
  if [[ $n_err -eq 1 && $n_all -eq 1 ]]; then ok "stderr is one 'error:' line"; else
    fail "stderr has $n_err 'error:' lines and $n_all lines in all, expected one 'error:' line"; fi
}
expect_no_results() { # expect_no_results OUT : no OUT, no OUT.partial, no hidden .OUT.tmp-* sibling
  local out=$1 parent name
  parent=$(dirname "$out")
  name=$(basename "$out")
  [[ ! -e $out ]] || fail "output directory $out exists"
  [[ ! -e $out.partial ]] || fail "$out.partial exists without --keep-partial"
  if compgen -G "$parent/.$name.tmp-*" >/dev/null; then fail "hidden temporary left: $(ls -d "$parent/.$name".tmp-*)"; fi
  if compgen -G "$parent/.$name.old-*" >/dev/null; then fail "hidden old copy left: $(ls -d "$parent/.$name".old-*)"; fi
  ok "no $name, no $name.partial, no .$name.tmp-* in $parent"
}

[[ -x $BIN ]] || fail "not an executable: $BIN"
for d in "$TPD/throwing"; do [[ -d $d ]] || fail "test plugin folder missing: $d (build the test plugins)"; done

# A scenario derived from the seed linear one: 20 m of track, probe at mid-span, given duration.
small_linear() { # small_linear DURATION > file
  sed -e 's/^length = 160\.0 .*/length = 20.0/' \
      -e 's/position = 80\.0/position = 10.0/' \
      -e "s/^time_step = 2e-5 .*/time_step = 2e-5\nduration = $1/" "$SEED/linear.toml"
}

# ------------------------------------------------------------------------------------------------
check "trackdyn plugins lists both built-in laws"
run "$BIN" plugins
expect_rc 0
grep -qE '^  kelvin_voigt  \[trackdyn\.kelvin_voigt [0-9]+\.[0-9]+\.[0-9]+, trackdyn_kelvin_voigt\.so\]$' "$WORK/stdout" \
  || fail "no kelvin_voigt line with id, version and file"
ok "kelvin_voigt listed with id, version and file"
grep -qE '^  zener_preload  \[trackdyn\.zener_preload [0-9]+\.[0-9]+\.[0-9]+, trackdyn_zener_preload\.so\]$' "$WORK/stdout" \
  || fail "no zener_preload line with id, version and file"
ok "zener_preload listed with id, version and file"
if grep -q 'rejected' "$WORK/stdout"; then fail "a built-in plugin was rejected"; fi
ok "nothing rejected"

check "trackdyn plugins --plugin-dir shows a rejected plugin with the reason"
run "$BIN" plugins --plugin-dir "$TPD/wrong_abi_major"
expect_rc 0
expect_contains stdout "rejected $TPD/wrong_abi_major/trackdyn_wrong_abi_major.so"
expect_contains stdout "has ABI major 2"

check "trackdyn plugins describe zener_preload shows the equations and every parameter with unit and range"
run "$BIN" plugins describe zener_preload
expect_rc 0
expect_contains stdout "plugin: trackdyn.zener_preload 1.1.0 (ABI 1.2,"
expect_out_line "amplitude-dependent harmonic stiffness K(w; P, a): no (K* at every amplitude)"
expect_out_line "Equations:"
expect_out_line "  k1 = k1_0 g(P), k2 = k2_0 g(P), c2 = c2_0 g(P),  g(P) = (1 + max(P,0)/P0)^x"
expect_contains stdout "p_ref = k1_0 u + f2"
expect_contains stdout "K*(w;P) = l G(P) [k1_0 + k2_0 i w c2_0/(k2_0 + i w c2_0)]"
expect_out_line "Parameters ([foundation.parameters]):"
expect_out_line "  k1_0  [N/m^2]  required  range [0, inf]"
expect_out_line "  k2_0  [N/m^2]  required  range [0.001, inf]"
expect_out_line "  c2_0  [N s/m^2]  required  range [1e-09, inf]"
expect_out_line "  P0  [N/m or N]  default 64000  range [1e-06, inf]"
expect_out_line "  x  [-]  default 0  range [-1, 1]"
expect_out_line '  preload_measure  one of: "per_unit_length" "per_support" "per_reference_length"  default "per_unit_length"'
expect_out_line "  reference_length  [m]  default 1  range [1e-06, inf]"
expect_out_line '  form  one of: "incremental" "total"  default "incremental"'
expect_contains stdout "preload exponent of g(P) = (1 + P/P0)^x"

check "trackdyn plugins describe of an unknown law exits 3 and lists what is available"
run "$BIN" plugins describe no_such_law
expect_rc 3
expect_one_error_line
expect_contains stderr "unknown foundation law 'no_such_law'; available: "
expect_contains stderr " kelvin_voigt "
expect_contains stderr " zener_preload"

# ------------------------------------------------------------------------------------------------
check "an unknown key exits 2 with one 'error:' line at file:line:column and leaves no output"
mkdir -p "$WORK/key"
sed 's/^length = 160\.0 .*/length = 160.0\nlenght = 160.0/' "$SEED/linear.toml" >"$WORK/key/bad.toml"
line=$(grep -n '^lenght' "$WORK/key/bad.toml" | cut -d: -f1)
run "$BIN" run "$WORK/key/bad.toml" --out "$WORK/key/out"
expect_rc 2
expect_one_error_line
grep -qE "^error: $WORK/key/bad\.toml:$line:[0-9]+: unknown key 'track\.lenght'" "$WORK/stderr" \
  || fail "the error line does not start with $WORK/key/bad.toml:$line:COLUMN: unknown key 'track.lenght'"
ok "error names $WORK/key/bad.toml:$line:COLUMN and the key"
expect_contains stderr "did you mean 'length'"
expect_no_results "$WORK/key/out"

check "an unknown law exits non-zero naming the law and leaves no output"
mkdir -p "$WORK/law"
sed 's/law = "zener_preload"/law = "no_such_law"/' "$SEED/nonlinear.toml" >"$WORK/law/bad.toml"
line=$(grep -n '^law = "no_such_law"' "$WORK/law/bad.toml" | cut -d: -f1)
run "$BIN" run "$WORK/law/bad.toml" --out "$WORK/law/out"
[[ $RC -ne 0 ]] || fail "exit code 0 for an unknown law"
ok "exit code $RC"
expect_one_error_line
grep -qE "^error: $WORK/law/bad\.toml:$line:[0-9]+: " "$WORK/stderr" || fail "the error does not give file:$line:column"
ok "error gives $WORK/law/bad.toml:$line:COLUMN"
expect_contains stderr "unknown foundation law 'no_such_law'"
expect_no_results "$WORK/law/out"

# ------------------------------------------------------------------------------------------------
# A tiny run whose law fails: test_throwing returns failure once |u| > u_fail = 1e-5 m.
mkdir -p "$WORK/num"
cat >"$WORK/num/fail.toml" <<'TOML'
# Tiny run with the `throwing` test plugin: the law reports a failure once |u| > u_fail.
[track]
length = 20.0

[foundation]
type = "nodal"
law = "test_throwing"

[foundation.parameters]
k = 8e7
u_fail = 1e-5

[vehicle]
mass = 750.0
static_load = 55e3
speed = 50.0
start_position = 5.0

[integrator]
duration = 0.02

[output]
probes = [{ name = "midspan", position = 10.0 }]
TOML

check "a numerical failure exits 4 naming time, step and law, and leaves no output"
run "$BIN" run "$WORK/num/fail.toml" --out "$WORK/num/out" --plugin-dir "$TPD/throwing" --quiet
expect_rc 4
expect_one_error_line
grep -qE '^error: .*at t = [0-9.e+-]+ s \(step [0-9]+' "$WORK/stderr" || fail "the error does not give 't = ... s (step N'"
ok "error gives the time and the step"
expect_contains stderr "law 'test_throwing' (plugin trackdyn.test.throwing 1.2.0)"
expect_contains stderr "test_throwing: update failed at point"
expect_no_results "$WORK/num/out"

check "with --keep-partial a numerical failure leaves OUT.partial with a PARTIAL marker, and no OUT"
run "$BIN" run "$WORK/num/fail.toml" --out "$WORK/num/out" --plugin-dir "$TPD/throwing" --quiet --keep-partial
expect_rc 4
[[ ! -e $WORK/num/out ]] || fail "$WORK/num/out exists after a failed run"
ok "no $WORK/num/out"
[[ -d $WORK/num/out.partial ]] || fail "no $WORK/num/out.partial"
ok "$WORK/num/out.partial exists"
marker=$(find "$WORK/num/out.partial" -maxdepth 1 -type f -name '*PARTIAL*' | head -1)
[[ -n $marker ]] || fail "no PARTIAL marker file in $WORK/num/out.partial: $(ls -A "$WORK/num/out.partial")"
ok "marker file $(basename "$marker")"
grep -qi 'partial' "$marker" || fail "the marker $(basename "$marker") does not say the results are partial"
ok "the marker says the results are partial"
[[ -f $WORK/num/out.partial/probe_midspan.csv ]] || fail "no probe_midspan.csv kept in out.partial"
ok "what was written is kept (probe_midspan.csv)"
if compgen -G "$WORK/num/.out.tmp-*" >/dev/null; then fail "hidden temporary left next to out.partial"; fi
ok "no .out.tmp-* left"
[[ ! -e $WORK/num/out/run.json && ! -e $WORK/num/out.partial/run.json ]] || fail "a failed run wrote run.json"
ok "no run.json for a failed run"

# ------------------------------------------------------------------------------------------------
check "a small valid run writes run.json, summary.json and the CSV files with the documented headers"
mkdir -p "$WORK/ok"
small_linear 0.01 >"$WORK/ok/small.toml"
grep -q '^duration = 0.01$' "$WORK/ok/small.toml" || fail "could not derive the small scenario from the seed"
run "$BIN" run "$WORK/ok/small.toml" --out "$WORK/ok/out" --quiet
expect_rc 0
for f in run.json summary.json probe_midspan.csv wheelset_0.csv; do
  [[ -s $WORK/ok/out/$f ]] || fail "missing or empty $f in $WORK/ok/out: $(ls -A "$WORK/ok/out")"
  ok "wrote $f"
done
hdr=$(head -n 1 "$WORK/ok/out/probe_midspan.csv")
[[ $hdr == "time_s,deflection_m,velocity_m_per_s,acceleration_m_per_s2,foundation_force_N" ]] \
  || fail "probe_midspan.csv header is '$hdr'"
ok "probe_midspan.csv header"
hdr=$(head -n 1 "$WORK/ok/out/wheelset_0.csv")
[[ $hdr == "time_s,position_m,displacement_m,velocity_m_per_s,contact_force_N" ]] \
  || fail "wheelset_0.csv header is '$hdr'"
ok "wheelset_0.csv header"
rows=$(($(wc -l <"$WORK/ok/out/wheelset_0.csv") - 1))
[[ $rows -ge 500 && $rows -le 501 ]] || fail "wheelset_0.csv has $rows rows, expected 500 or 501 (0.01 s / 2e-5 s)"
ok "wheelset_0.csv has $rows rows"
grep -q '"scenario_hash"' "$WORK/ok/out/run.json" || fail "run.json has no scenario_hash"
grep -q '"duration": 0.01' "$WORK/ok/out/run.json" || fail "run.json does not hold the resolved duration"
ok "run.json holds the resolved scenario"
if compgen -G "$WORK/ok/.out.tmp-*" >/dev/null; then fail "hidden temporary left after a successful run"; fi
ok "no .out.tmp-* left"

check "re-running into an existing result folder replaces it; a foreign folder is refused"
run "$BIN" run "$WORK/ok/small.toml" --out "$WORK/ok/out" --quiet
expect_rc 0
[[ -s $WORK/ok/out/run.json ]] || fail "no run.json after the re-run"
if compgen -G "$WORK/ok/.out.*" >/dev/null; then fail "hidden temporary or old copy left after the re-run"; fi
ok "replaced, nothing hidden left"
mkdir -p "$WORK/ok/mine"
echo "precious" >"$WORK/ok/mine/notes.txt"
run "$BIN" run "$WORK/ok/small.toml" --out "$WORK/ok/mine" --quiet
[[ $RC -ne 0 ]] || fail "a folder that is not a trackdyn result was overwritten"
[[ -f $WORK/ok/mine/notes.txt && ! -e $WORK/ok/mine/run.json ]] || fail "the foreign folder was changed"
ok "refused (exit $RC), folder untouched"

# ------------------------------------------------------------------------------------------------
check "SIGINT during a longer run exits non-zero and leaves no output directory"
mkdir -p "$WORK/sig"
sed 's/^time_step = 2e-5 .*/time_step = 5e-6/' "$SEED/linear.toml" >"$WORK/sig/long.toml"
"$BIN" run "$WORK/sig/long.toml" --out "$WORK/sig/out" --quiet >"$WORK/stdout" 2>"$WORK/stderr" &
BG_PID=$!
for _ in $(seq 1 100); do  # until the run writes into its temporary folder (at most 10 s)
  compgen -G "$WORK/sig/.out.tmp-*" >/dev/null && break
  kill -0 "$BG_PID" 2>/dev/null || break
  sleep 0.1
done
kill -0 "$BG_PID" 2>/dev/null || fail "the long run ended before it could be interrupted"
compgen -G "$WORK/sig/.out.tmp-*" >/dev/null || fail "no temporary results folder while the run is going"
ok "run in progress (writing into $(basename "$(ls -d "$WORK/sig/.out.tmp-"*)"))"
kill -INT "$BG_PID"
for _ in $(seq 1 300); do
  kill -0 "$BG_PID" 2>/dev/null || break
  sleep 0.1
done
if kill -0 "$BG_PID" 2>/dev/null; then fail "still running 30 s after SIGINT"; fi
wait "$BG_PID"
RC=$?
BG_PID=""
[[ $RC -ne 0 ]] || fail "exit code 0 after SIGINT"
ok "exit code $RC"
expect_one_error_line
expect_contains stderr "interrupted"
expect_no_results "$WORK/sig/out"

# ------------------------------------------------------------------------------------------------
check "--out DIR/ (with the trailing slash shell completion adds) behaves like --out DIR"
mkdir -p "$WORK/slash"
run "$BIN" run "$WORK/ok/small.toml" --out "$WORK/slash/out/" --quiet
expect_rc 0
[[ -s $WORK/slash/out/run.json ]] || fail "no $WORK/slash/out/run.json"
if compgen -G "$WORK/slash/.out.*" >/dev/null || compgen -G "$WORK/slash/out/.tmp-*" >/dev/null; then
  fail "hidden temporary left"
fi
ok "results in $WORK/slash/out, nothing hidden left"

# ------------------------------------------------------------------------------------------------
check "trackdyn lab + fit: the seed table fits back, writes every output; a bad fit config is one line, exit 2"
run "$BIN" lab "$SEED/ers_lab.toml" --out "$WORK/lab" --quiet
expect_rc 0
[[ -s $WORK/lab/table.csv ]] || fail "no lab table"
run "$BIN" fit "$WORK/lab/table.csv" --config "$SEED/ers_fit.toml" --draws 20 --no-figure --out "$WORK/fit"
expect_rc 0
for f in parameters.csv residuals.csv starts.csv correlation.csv model_curves.csv fitted_law.toml fit.gp \
  run.json noise_draws.csv noise_summary.csv; do
  [[ -s $WORK/fit/$f ]] || fail "fit output $f missing"
done
grep -q '^k1_0,N/m^2,free,6198' "$WORK/fit/parameters.csv" || fail "k1_0 not fitted back to 61.98 MN/m^2"
ok "fit outputs written, k1_0 recovered"
printf '[fit]\nlaw = "zener_preload"\n[fit.free]\nk1_0 = -5\n' > "$WORK/badfit.toml"
run "$BIN" fit "$WORK/lab/table.csv" --config "$WORK/badfit.toml" --out "$WORK/badfit"
expect_rc 2
expect_one_error_line
expect_contains stderr "badfit.toml:4:8"
expect_no_results "$WORK/badfit"
printf 'frequency_Hz,k_eq_N_per_m2,c_eq_Ns_per_m2\n1,6e7,5e5\n' > "$WORK/one_point.csv"
run "$BIN" fit "$WORK/one_point.csv" --law kelvin_voigt --out "$WORK/onefit"
expect_rc 2
expect_one_error_line
expect_contains stderr "one_point.csv: 1 point(s) give 2 residuals, too few for the 2 free parameters"
expect_no_results "$WORK/onefit"

check "trackdyn plugins describe names an amplitude-dependent law's harmonic stiffness"
run "$BIN" plugins describe friction_zener
expect_rc 0
expect_out_line "amplitude-dependent harmonic stiffness K(w; P, a): yes"

# ------------------------------------------------------------------------------------------------
check "every law example (scenarios/laws/*/lab.toml, passage.toml) runs"
for dir in "$SRC"/scenarios/laws/*/; do
  law=$(basename "$dir")
  run "$BIN" lab "$dir/lab.toml" --out "$WORK/laws/$law/lab" --quiet
  expect_rc 0
  [[ -s $WORK/laws/$law/lab/table.csv ]] || fail "$law: no lab table"
  run "$BIN" run "$dir/passage.toml" --out "$WORK/laws/$law/run" --quiet
  expect_rc 0
  [[ -s $WORK/laws/$law/run/run.json || -s $WORK/laws/$law/run/study.json ]] || fail "$law: no passage results"
  ok "$law: lab and passage"
done

# ------------------------------------------------------------------------------------------------
check "trackdyn campaign: the example writes a synthetic table, truth.toml and histories that extract; bad input is one line, exit 2"
run "$BIN" campaign "$SRC/scenarios/diagnose/campaign_example.toml" --out "$WORK/campaign"
expect_rc 0
expect_contains stdout "campaign: 36 rows (18 tests) of truth"
expect_contains stderr "campaign: test 18/18"
for f in table.csv truth.toml run.json histories/index.toml histories/row_0036.csv; do
  [[ -s $WORK/campaign/$f ]] || fail "campaign output $f missing"
done
grep -q '^# SYNTHETIC measured table' "$WORK/campaign/table.csv" || fail "table.csv lacks the SYNTHETIC header"
ok "campaign outputs written"
run "$BIN" extract "$WORK/campaign/histories/index.toml" --out "$WORK/campaign_extract" --quiet
expect_rc 0
expect_out_line "extract: 36 tests of $WORK/campaign/histories/index.toml in $WORK/campaign_extract/table.csv"
printf '[draw]\neffects = ["amplitude"]\n' > "$WORK/badcampaign.toml"
run "$BIN" campaign "$WORK/badcampaign.toml" --out "$WORK/badcampaign" --quiet
expect_rc 2
expect_one_error_line
expect_contains stderr "badcampaign.toml:2:12: key 'draw.effects': \"amplitude\" is not an effect"
expect_no_results "$WORK/badcampaign"

# ------------------------------------------------------------------------------------------------
check "trackdyn diagnose: a hidden friction is named from the table and from the histories; outputs complete"
run "$BIN" diagnose "$WORK/campaign/table.csv" --out "$WORK/diag_table"
expect_rc 0
expect_contains stdout "diagnose: cause amplitude_dependence; extension zener_extended"
for f in diagnosis.json report.md residuals.csv residual_tests.csv candidates.csv curves.csv extended_law.toml \
  residual_map.gp curves.gp run.json; do
  [[ -s $WORK/diag_table/$f ]] || fail "diagnose output $f missing"
done
python3 - "$WORK/diag_table/diagnosis.json" <<'PY' || fail "diagnosis.json lacks the documented fields"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["cause"] == "amplitude_dependence", j["cause"]
c = j["causes"][0]
for k in ("effect", "evidence", "extension", "heldout_error_before", "heldout_error_after"):
    assert k in c, k
assert c["extension"]["law"] == "zener_extended" and c["extension"]["parameters"]["F_fmax"] > 0
assert 0.2 < j["gain"] < 1 and c["heldout_error_after"] < c["heldout_error_before"]
assert all("verdict" in x for x in j["candidates"]) and len(j["candidates"]) >= 5
assert j["noise"]["method"] == "replicates"
PY
ok "diagnosis.json: cause, causes, extension, held-out errors, gain, candidates"
run "$BIN" diagnose "$WORK/campaign/histories/index.toml" --out "$WORK/diag_hist" --quiet --no-figure
expect_rc 0
[[ -s $WORK/diag_hist/loop_shape.csv && -s $WORK/diag_hist/loops.csv ]] || fail "no loops from histories"
python3 - "$WORK/diag_hist" <<'PY' || fail "histories: wrong cause or loop shapes"
import csv, json, sys
d = sys.argv[1]
assert json.load(open(d + "/diagnosis.json"))["cause"] == "amplitude_dependence"
rows = [r for r in csv.reader(l for l in open(d + "/loop_shape.csv") if not l.startswith("#"))][1:]
# friction distorts the loops: measured and extended carry higher harmonics, the linear baseline does not
assert all(float(r[4]) > 3 * float(r[5]) and abs(float(r[6]) / float(r[4]) - 1) < 0.3 for r in rows), rows[:3]
PY
ok "diagnose from histories: cause named, loops distorted as measured by the extension only"

check "trackdyn diagnose: bad input is one error line, exit 2, no results"
run "$BIN" diagnose "$WORK/campaign/table.csv" --law no_such_law --out "$WORK/diag_bad1" --quiet
expect_rc 2
expect_one_error_line
expect_contains stderr "unknown foundation law 'no_such_law'"
expect_no_results "$WORK/diag_bad1"
printf '[diagnose]\nmin_gian = 0.2\n' > "$WORK/diag_bad.toml"
run "$BIN" diagnose "$WORK/campaign/table.csv" --config "$WORK/diag_bad.toml" --out "$WORK/diag_bad2" --quiet
expect_rc 2
expect_one_error_line
expect_contains stderr "diag_bad.toml:2:1"
expect_contains stderr "min_gian"
expect_contains stderr "min_gain"
expect_no_results "$WORK/diag_bad2"
run "$BIN" diagnose "$WORK/campaign/table.csv" --scenario "$SRC/scenarios/seed/study.toml" --out "$WORK/diag_bad3" --quiet
expect_rc 2
expect_one_error_line
expect_contains stderr "--scenario needs a single scenario"
expect_no_results "$WORK/diag_bad3"
run "$BIN" diagnose "$WORK/campaign/table.csv" --noise 2 --out "$WORK/diag_bad4" --quiet
expect_rc 2
expect_one_error_line
expect_contains stderr "--noise 2: the instrument's relative precision must lie in [1e-06, 1]"
expect_no_results "$WORK/diag_bad4"

check "the shipped example campaign is reproduced by its TOML, and its diagnosis names both hidden effects"
run "$BIN" campaign "$SRC/scenarios/diagnose/ers_campaign.toml" --out "$WORK/ers_campaign" --quiet
expect_rc 0
python3 - "$WORK/ers_campaign/table.csv" "$SRC/scenarios/diagnose/ers_campaign/table.csv" <<'PY' ||
import sys
# Same rows to 1e-9 relative (another compiler may round the last digits differently).
a, b = ([l.split(",") for l in open(f) if not l.startswith("#")] for f in sys.argv[1:])
assert len(a) == len(b) and a[0] == b[0], "header or row count"
for ra, rb in zip(a[1:], b[1:]):
    for x, y in zip(ra, rb):
        assert abs(float(x) - float(y)) <= 1e-9 * abs(float(y)), (ra, rb)
PY
  fail "scenarios/diagnose/ers_campaign/table.csv is not what ers_campaign.toml makes"
ok "shipped table reproduced"
run "$BIN" diagnose "$SRC/scenarios/diagnose/ers_campaign/table.csv" --out "$WORK/ers_diag" --quiet --no-figure
expect_rc 0
python3 - "$WORK/ers_diag/diagnosis.json" <<'PY' || fail "the example's diagnosis changed"
import json, sys
j = json.load(open(sys.argv[1]))
assert sorted(c["effect"] for c in j["causes"]) == ["amplitude_dependence", "frequency_dependence"], j["causes"]
assert j["causes"][-1]["heldout_error_after"] < 1.5, j["causes"][-1]["heldout_error_after"]
PY
ok "example: both hidden effects named, held-out error within 1.5 noise units"

echo "all $CHECKS checks passed"
