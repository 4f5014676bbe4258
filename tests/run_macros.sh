#!/bin/sh
# Macro tests, run headless:
#  - every scripts/*.rr (the thesis scenarios and demos) and scripts/lessons/*.rr (the guided
#    lessons) must exit 0: their `expect` lines hold;
#  - every tests/macros/*.rr states what must happen in its header:
#        # exit: N              the exit status
#        # stderr: TEXT         a line of stderr must contain TEXT (may repeat)
#        # stdout: TEXT         a line of stdout must contain TEXT (may repeat)
#        # stdout-lacks: TEXT   no line of stdout may contain TEXT (may repeat)
#        # creates: PATH        a file the run must leave behind (relative to a scratch dir)
#        # args: WORDS          options given before --headless (e.g. --set mc=0.5)
#    and runs with a scratch directory as its working directory.
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
top=$(pwd)
fail=0; n=0
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

for f in scripts/*.rr scripts/lessons/*.rr; do
    [ -e "$f" ] || continue
    n=$((n + 1))
    if out=$("$bin" --headless "$f" 2>&1); then :; else
        printf '%s\n' "$out"; echo "macro FAIL  $f (exit $?)"; fail=1; continue
    fi
done

for f in tests/macros/*.rr; do
    [ -e "$f" ] || continue
    n=$((n + 1))
    want=$(sed -n 's/^# exit: *//p' "$f" | head -1)
    [ -n "$want" ] || want=0
    args=$(sed -n 's/^# args: *//p' "$f" | head -1)
    dir="$scratch/$(basename "$f" .rr)"; mkdir -p "$dir"
    # shellcheck disable=SC2086
    (cd "$dir" && "$bin" $args --headless "$top/$f" >stdout 2>stderr); got=$?
    bad=""
    [ "$got" = "$want" ] || bad="exit $got, wanted $want"
    while IFS= read -r pat; do
        [ -z "$pat" ] || grep -qF -- "$pat" "$dir/stderr" || bad="$bad; stderr lacks '$pat'"
    done <<EOT
$(sed -n 's/^# stderr: //p' "$f")
EOT
    while IFS= read -r pat; do
        [ -z "$pat" ] || grep -qF -- "$pat" "$dir/stdout" || bad="$bad; stdout lacks '$pat'"
    done <<EOT
$(sed -n 's/^# stdout: //p' "$f")
EOT
    while IFS= read -r pat; do
        [ -z "$pat" ] || ! grep -qF -- "$pat" "$dir/stdout" || bad="$bad; stdout has '$pat'"
    done <<EOT
$(sed -n 's/^# stdout-lacks: //p' "$f")
EOT
    for p in $(sed -n 's/^# creates: //p' "$f"); do
        [ -s "$dir/$p" ] || bad="$bad; did not create $p"
    done
    for p in $(sed -n 's/^# no-file: //p' "$f"); do
        [ ! -e "$dir/$p" ] || bad="$bad; created $p"
    done
    if [ -n "$bad" ]; then
        echo "--- stdout"; cat "$dir/stdout"; echo "--- stderr"; cat "$dir/stderr"
        echo "macro FAIL  $f: ${bad#; }"; fail=1
    fi
done

# Fuzz seeds and inputs the fuzzer once found: any exit but a crash (0, 1 or 2) is fine.
for f in tests/fuzz/seeds/* tests/fuzz/regress/*; do
    [ -e "$f" ] || continue
    n=$((n + 1))
    (cd "$scratch" && "$bin" --headless "$top/$f" >/dev/null 2>&1); got=$?
    case $got in 0|1|2) ;; *) echo "macro FAIL  $f crashed or hung (exit $got)"; fail=1 ;; esac
done

# INI fuzz seeds and inputs the INI fuzzer once found, as --config: exit 0 or 2, never a crash.
printf 'model analytic\nrun 0.01\n' > "$scratch/ini.rr"
for f in tests/fuzz/ini/seeds/* tests/fuzz/ini/regress/*; do
    [ -e "$f" ] || continue
    n=$((n + 1))
    (cd "$scratch" && timeout 60 "$bin" --config "$top/$f" --headless ini.rr >/dev/null 2>&1); got=$?
    case $got in 0|2) ;; *) echo "macro FAIL  --config $f crashed or hung (exit $got)"; fail=1 ;; esac
done

# Determinism: the same macro gives the same CSV, byte for byte.
det="$scratch/det"; mkdir -p "$det"
printf 'set zeta 0.3\ntorque step 0 0 0.5 3 step 1 0 1.5 -3\nlog a.csv every 0.002\nrun 4\n' > "$det/m.rr"
(cd "$det" && "$bin" --headless m.rr && mv a.csv b.csv && "$bin" --headless m.rr)
n=$((n + 1))
if ! cmp -s "$det/a.csv" "$det/b.csv"; then echo "macro FAIL  determinism: two runs differ"; fail=1; fi

# SIGINT mid-run: exit 130, and every recorded row is on disk and whole.
sig="$scratch/sig"; mkdir -p "$sig"
printf 'set zeta 0\ntorque 1 for 1\nlog s.csv\nrun 100000\n' > "$sig/m.rr"
(cd "$sig" && exec "$bin" --headless m.rr 2>err) & pid=$!
i=0; while [ ! -s "$sig/s.csv" ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
sleep 0.3; kill -INT $pid; wait $pid; got=$?
n=$((n + 1))
rows=$(($(wc -l < "$sig/s.csv") - 1))
last_t=$(tail -1 "$sig/s.csv" | cut -d, -f1)
# a row per step from t = 0: row count and the last time agree, and the file ends in a newline
want_t=$(awk -v r="$rows" 'BEGIN { printf "%.10g", (r - 1) * 0.001 }')
if [ "$got" != 130 ] || [ "$rows" -lt 100 ] || [ -n "$(tail -c1 "$sig/s.csv")" ] || \
   ! awk -v a="$last_t" -v b="$want_t" 'BEGIN { exit !(a - b < 1e-6 && b - a < 1e-6) }' || \
   ! grep -q "interrupted by signal 2" "$sig/err"; then
    echo "macro FAIL  SIGINT: exit $got, $rows rows, last t $last_t (wanted $want_t)"; cat "$sig/err"; fail=1
fi

# Options: a repeated --headless or --config is refused, not the last one silently taken; a config
# that is not a regular file (a device that never ends, a directory) is refused at once.
opt="$scratch/opt"; mkdir -p "$opt"
printf 'model analytic\n' > "$opt/m.rr"; printf '[robot]\nzeta = 0.5\n' > "$opt/a.ini"; cp "$opt/a.ini" "$opt/b.ini"
for args in "--headless m.rr --headless m.rr" "--config a.ini --config b.ini --headless m.rr" \
            "--config /dev/zero --headless m.rr" "--config . --headless m.rr"; do
    n=$((n + 1))
    # shellcheck disable=SC2086
    (cd "$opt" && timeout 10 "$bin" $args >/dev/null 2>err); got=$?
    if [ "$got" != 2 ] || ! grep -q "given twice\|not a regular file" "$opt/err"; then
        echo "macro FAIL  rollroller $args: exit $got, wanted 2 and a reason"; cat "$opt/err"; fail=1
    fi
done

[ $fail = 0 ] && echo "macro ok    $n macro files and checks"
exit $fail
