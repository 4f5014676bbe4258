#!/bin/sh
# scripts/sweep.sh: the grid in order, --set reaching the macro through its `reset all`, one row
# per point whatever the job count, failed runs counted, bad axes refused.  (R from 0.36 m: the
# default model, tubes, needs the tube to fit in the shell at the session's start.)
#   tests/sweep_check.sh BIN
set -u
bin=$1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
fail=0
bad() { echo "sweep FAIL  $*"; fail=1; }

cat > "$scratch/m.rr" <<'EOT'
reset all
model analytic
set zeta 0
torque 1 for 1
stats start
run 2
echo result theta={theta} peak={min(theta_dot)} mc_seen={mc} Ms_seen={Ms}
expect mc < 1.4
EOT
# the analytic model's own answer at each point, one run at a time, in grid order
want="$scratch/want.csv"
echo "mc,R,theta,peak,mc_seen,Ms_seen,status" > "$want"
for mc in 0.5 1 1.5; do for R in 0.36 0.38; do
    out=$("$bin" --set mc=$mc --set R=$R --headless "$scratch/m.rr" 2>/dev/null); rc=$?
    echo "$mc,$R,$(printf '%s\n' "$out" | sed -n 's/^result //p' | sed 's/[A-Za-z_]*=//g; s/ /,/g'),$rc" >> "$want"
done; done
for j in 1 2 3; do
    scripts/sweep.sh -j $j -b "$bin" -o "$scratch/t$j.csv" "$scratch/m.rr" mc=0.5:1.5:0.5 R=0.36,0.38 2>"$scratch/err$j"
    rc=$?
    [ $rc = 1 ] || bad "-j $j: exit $rc, wanted 1 (the mc 1.5 runs fail their expect)"
    cmp -s "$want" "$scratch/t$j.csv" || { bad "-j $j: the table differs from the runs one by one"; diff "$want" "$scratch/t$j.csv"; }
    grep -q "2 of 6 runs did not exit 0" "$scratch/err$j" || bad "-j $j: no count of the failed runs"
done
# the thetas differ between points: --set reached the model through `reset all`
[ "$(cut -d, -f3 "$scratch/t1.csv" | sort -u | wc -l)" = 7 ] || bad "the points did not give 6 different results"
# joined names take one value
scripts/sweep.sh -b "$bin" "$scratch/m.rr" "mc+Ms=0.5,1" > "$scratch/j.csv" 2>/dev/null
[ "$(sed -n 2p "$scratch/j.csv" | cut -d, -f1,4,5)" = "0.5,0.5,0.5" ] || bad "mc+Ms: $(sed -n 2p "$scratch/j.csv")"
# bad axes and options: exit 2, a message, no table
for axis in "mc" "mc=" "=1" "mc=1:2:0" "mc=1;rm" "m c=1"; do
    scripts/sweep.sh -b "$bin" "$scratch/m.rr" "$axis" > "$scratch/o" 2>"$scratch/e"; rc=$?
    { [ $rc = 2 ] && [ -s "$scratch/e" ] && [ ! -s "$scratch/o" ]; } || bad "axis '$axis': exit $rc"
done
scripts/sweep.sh -j 0 -b "$bin" "$scratch/m.rr" mc=1 >/dev/null 2>&1; [ $? = 2 ] || bad "-j 0 accepted"
# a bad --set value is the run's failure, reported with its message
scripts/sweep.sh -b "$bin" "$scratch/m.rr" mc=-1 > "$scratch/n.csv" 2>"$scratch/e"; rc=$?
{ [ $rc = 1 ] && grep -q -- "--set mc=-1" "$scratch/e" && [ "$(sed -n 2p "$scratch/n.csv")" = "-1,2" ]; } ||
    bad "mc=-1: exit $rc, $(cat "$scratch/n.csv" "$scratch/e")"
# a table that cannot be written is exit 2 with a message (it was exit 1, "some run failed", or 0)
for o in "-o /dev/full" "-o $scratch/no/such/dir.csv" ""; do
    # shellcheck disable=SC2086
    scripts/sweep.sh -b "$bin" $o "$scratch/m.rr" mc=0.5 >/dev/full 2>"$scratch/e"; rc=$?
    { [ $rc = 2 ] && grep -q "sweep: cannot write the table" "$scratch/e"; } || bad "table to ${o:-stdout} unwritable: exit $rc, $(cat "$scratch/e")"
done
[ $fail = 0 ] && echo "sweep ok    grid order, job counts 1-3, joined names, 8 bad inputs, 3 unwritable tables"
exit $fail
