#!/bin/sh
# `reset all` returns every part of the simulated state to the session's start (issue 13, section
# 2): for each model, a macro run fresh and the same macro run after arbitrary work (gaits, sets,
# the turner core moved, gates and ports, drive, statistics, a log) and `reset all` write
# byte-identical CSV.  And `reset` alone: the state, the turner core and the gaits back to the
# start, parameters kept.
#   tests/reset_check.sh BIN
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
fail=0; n=0
bad() { echo "reset FAIL  $*"; fail=1; }

# the work: as much state as the commands can leave behind
cat > "$scratch/work.rr" <<'EOT'
model tubes
log work.csv every 0.1
gait turn-left
run 8
gait stop
run 0.5
stats start
turner push 3 gb catch 0.1
gate G2 III
port P1 S
port P3 T
torque step 0 0 1 2
state gamma 0.4
set zeta 0.3
set dt 5e-4
set variant thesis
set integrator dopri5
set tol 1e-3
run 1
model arm
torque 2 for 3
run 0.5
preset adams
set turning off
model analytic
run 0.5
EOT
for m in analytic arm tubes; do
    for pass in fresh after; do
        body="$scratch/$m-$pass.rr"
        { [ $pass = after ] && cat "$scratch/work.rr"
          cat <<EOT
reset all
model $m
log $m-$pass.csv every 0.01
torque -1 for 0.5
run 1
EOT
          [ $m = tubes ] && printf 'gait forward\nrun 2\ngait turn-right\nrun 2\n'
          [ $m != tubes ] && printf 'turner hold 0.02\nrun 2\n'
          echo "log off"
        } > "$body"
        (cd "$scratch" && "$bin" --headless "$body" >/dev/null 2>"$m-$pass.err") || bad "$m $pass: exit $?: $(cat "$scratch/$m-$pass.err")"
    done
    n=$((n + 1))
    cmp -s "$scratch/$m-fresh.csv" "$scratch/$m-after.csv" ||
        bad "model $m: the CSV after work and reset all differs from a fresh run: $(cmp "$scratch/$m-fresh.csv" "$scratch/$m-after.csv" 2>&1)"
done

# `reset` alone (issue 13's find: the turner core stayed at the axle end, the ball rolled sideways)
n=$((n + 1))
cat > "$scratch/plain.rr" <<'EOT'
model tubes
gait turn-left
run 8
gait stop
reset
expect ht_s == 0 and t == 0 and gait == 0 and tgait == 0
run 2.3
expect abs(Y) < 1e-9 and abs(lean) < 1e-9 and abs(X) < 1e-9
gait slide-left
run 8
expect tgait_step >= 3
EOT
out=$(cd "$scratch" && "$bin" --headless "$scratch/plain.rr" 2>&1) || bad "reset: $out"

[ $fail = 0 ] && echo "reset ok    $n checks"
exit $fail
