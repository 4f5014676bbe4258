#!/bin/bash
# Files and signals of a headless run (README, "What you can rely on"): what `log` replaces and
# refuses, write errors, the file size limit, rows whole after a signal, signals between commands,
# the log's period in seconds.  One line per failed check; exits 1 on a failure.
# Usage: tests/files.sh BIN
set -u
if [ $# -ne 1 ]; then echo "usage: $0 BIN" >&2; exit 2; fi
BIN=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T" || exit 2
fails=0; n=0
fail() { fails=$((fails + 1)); echo "files FAIL  $1"; [ -n "${2:-}" ] && printf '%s\n' "$2" | sed 's/^/    | /'; }
check() { n=$((n + 1)); }
run() { "$BIN" --headless "$@" >out 2>err; }
# whole_csv FILE: every line has the header's field count and the file ends in a newline
no_nul() { [ "$(tr -d '\000' < "$1" | wc -c)" = "$(wc -c < "$1")" ]; }
whole_csv() {
    [ -s "$1" ] && [ -z "$(tail -c1 "$1")" ] && no_nul "$1" && awk -F, 'NR == 1 { nf = NF } NF != nf { exit 1 }' "$1"
}

# --- the same path logged twice: the first is closed before the second opens (issue 10.4)
check
printf 'model analytic\nlog same.csv every 0.001\nrun 2\nlog same.csv every 0.1\nrun 1\n' > m.rr
run m.rr; rc=$?
lines=$(wc -l < same.csv)
if [ $rc != 0 ] || ! no_nul same.csv || [ "$lines" != 12 ] || ! whole_csv same.csv; then
    fail "log to the path already open" "exit $rc, $(wc -c < same.csv) bytes, $lines lines (want 12), NULs: $(no_nul same.csv && echo no || echo yes)"
fi

# exits2 NAME MACRO PATTERN: the macro (printf format) exits 2 with PATTERN (grep) on stderr
exits2() {
    check
    printf "$2" > m.rr
    run m.rr; local rc=$?
    if [ $rc != 2 ] || ! grep -q -- "$3" err; then fail "$1" "exit $rc (want 2); stderr: $(cat err)"; return 1; fi
}

# --- a write error is said where it happens and sets the exit status (10.5)
exits2 "a failing log replaced by a new one" 'model analytic\nlog /dev/full\nrun 0.1\nlog ok.csv\nrun 0.1\n' \
    "^m.rr:4: .*/dev/full.*No space left"
exits2 "a log failing during a run stops it there" 'model analytic\nlog /dev/full\nrun 2\nexpect t < 0\n' \
    "^m.rr:3: .*/dev/full.*No space left" && grep -q "expect failed" err && fail "the run went on past the failing log"
exits2 "a log failing at its last flush" 'model analytic\nlog /dev/full\nrun 0.01\n' "m.rr: at the end: .*/dev/full.*No space left"

# --- what log replaces (10.10): its own CSV or an empty file; not a symlink, not other files
echo precious > victim; ln -s victim link.csv; : > empty.csv
exits2 "log refuses a symbolic link" 'model analytic\nlog link.csv\nrun 0.01\n' "m.rr:2: .*symbolic link.*force"
exits2 "log refuses to replace a file that is not its CSV" 'model analytic\nlog victim every 0.005\nrun 0.01\n' \
    "m.rr:2: .*not a telemetry CSV.*force"
[ "$(cat victim)" = precious ] || fail "a refused log left its file alone" "victim: $(head -c 40 victim)"
check
printf 'model analytic\nlog empty.csv\nrun 0.01\nlog victim every 0.005 force\nrun 0.01\nlog victim\nrun 0.01\nlog link.csv force\nrun 0.002\n' > m.rr
run m.rr; rc=$?
if [ $rc != 0 ] || [ "$(wc -l < empty.csv)" != 12 ] || [ "$(wc -l < victim)" != 4 ] || [ ! -L link.csv ] ||
   ! whole_csv victim; then
    fail "log replaces an empty file, its own CSV, anything with force (through a link too)" \
         "exit $rc; empty.csv $(wc -l < empty.csv) lines, victim $(wc -l < victim) lines; $(cat err)"
fi
check
mkfifo pipe.csv
(wc -l < pipe.csv > fifo.count) &
printf 'model analytic\nlog pipe.csv every 0.01\nrun 1\n' > m.rr
run m.rr; rc=$?; wait
if [ $rc != 0 ] || [ "$(cat fifo.count)" != 102 ] || [ ! -p pipe.csv ]; then
    fail "log writes into a FIFO as it is" "exit $rc; a reader counted $(cat fifo.count) lines; $(cat err)"
fi

# --- the file size limit: the log ends on a whole row, the run stops, exit 2 (10.10)
check
printf 'model analytic\nset zeta 0\ntorque 1 for 1\nlog big.csv\nrun 100\n' > m.rr
(ulimit -f 200; "$BIN" --headless m.rr >out 2>err); rc=$?
if [ $rc != 2 ] || ! whole_csv big.csv || [ "$(wc -c < big.csv)" -gt 204800 ] || ! grep -q "m.rr:5: .*big.csv.*too large" err; then
    fail "past ulimit -f the log ends on a whole row" "exit $rc (want 2), $(wc -c < big.csv) bytes, ends '$(tail -c 20 big.csv | tr '\n' '|')'; $(cat err)"
fi

# --- a run that would make the log huge is warned of, with its line (10.10)
check
printf 'model analytic\nlog huge.csv\nrun 0.1\nlog off\nlog huge.csv\nrun 100000\n' > m.rr
(ulimit -f 4000; "$BIN" --headless m.rr >out 2>err)
if grep -q "m.rr:3: warning" err || ! grep -q "m.rr:6: warning: .*huge.csv.*GB" err; then
    fail "a huge log is warned of" "$(cat err)"
fi

check
printf 'model analytic\nrun 0.1\nlog w.csv\nrun 0.1\nlog off\nrun 1\n' > m.rr
run m.rr; rc=$?
if [ $rc != 0 ] || [ -s err ]; then
    fail "no warning without a log, or for a small one" "exit $rc; $(cat err)"
fi

# --- the log period is simulated seconds, whatever dt is or becomes (11)
check
printf 'model analytic\nlog p.csv every 0.01\nset dt 1e-4\nrun 0.1\n' > m.rr
run m.rr; rc=$?
rows=$(($(wc -l < p.csv) - 1))
if [ $rc != 0 ] || [ $rows != 11 ] || ! awk -F, 'NR > 1 { k = $1 / 0.01; if (k - int(k + 0.5) > 1e-6 || int(k + 0.5) - k > 1e-6) exit 1 }' p.csv; then
    fail "log every 0.01, then set dt 1e-4: a row every 0.01 s" "exit $rc, $rows rows (want 11): $(cut -d, -f1 p.csv | head -5 | tr '\n' ' ')"
fi
check
printf 'model analytic\nlog q.csv every 0.0015\nrun 0.3\n' > m.rr
run m.rr; rc=$?
rows=$(($(wc -l < q.csv) - 1))
if [ $rc != 0 ] || [ $rows != 201 ] || [ "$(sed -n 3p q.csv | cut -d, -f1)" != 0.002 ] || [ "$(sed -n 4p q.csv | cut -d, -f1)" != 0.003 ]; then
    fail "log every 0.0015 with dt 1e-3: at the first step at or after each multiple" "exit $rc, $rows rows (want 201): $(cut -d, -f1 q.csv | head -6 | tr '\n' ' ')"
fi

# --- standard output that cannot be written: exit 2, said on stderr; the logs whole and untouched
check
printf 'model analytic\nlog o.csv every 0.01\necho hello\nrun 1\nexpect t > 0\necho t = {t}\n' > m.rr
rm -f o.csv; "$BIN" --headless m.rr >/dev/full 2>err; rc=$?
if [ $rc != 2 ] || ! grep -q "^m.rr: standard output: .*No space left" err || [ "$(wc -l < o.csv)" != 102 ] || ! whole_csv o.csv; then
    fail "stdout on a full device: exit 2, said, the log whole" "exit $rc (want 2), $(wc -l < o.csv) lines (want 102); $(cat err)"
fi
check
printf 'model analytic\nrepeat 2000\necho a line of output, many times over, past stdio buffer\nend\nlog f.csv\nrun 0.5\n' > m.rr
rm -f f.csv; "$BIN" --headless m.rr >/dev/full 2>err; rc=$?
if [ $rc != 2 ] || [ "$(grep -c 'standard output' err)" != 1 ] || [ "$(wc -l < f.csv)" != 502 ] || ! whole_csv f.csv; then
    fail "stdout failing mid-run: said once, the run and its log complete" "exit $rc (want 2), $(wc -l < f.csv) lines (want 502); $(head -c 300 err)"
fi
check
printf 'model analytic\nlog c.csv every 0.01\necho hello\nrun 1\n' > m.rr
rm -f c.csv; "$BIN" --headless m.rr >&- 2>err; rc=$?
# (a closed descriptor 1 would be the next file opened: the log, with the echo inside it)
if [ $rc != 2 ] || ! grep -q "standard output is closed" err || { [ -e c.csv ] && grep -q hello c.csv; }; then
    fail "a closed stdout: exit 2, said, nothing printed into a log" "exit $rc (want 2); $(cat err); c.csv: $(head -c 60 c.csv 2>/dev/null)"
fi
check
"$BIN" --headless - <&- >out 2>err; rc=$?
if [ $rc != 2 ] || ! grep -q "standard input is closed" err; then
    fail "--headless - with stdin closed: exit 2" "exit $rc; $(cat err)"
fi
check
printf 'model analytic\nrepeat 50\necho line\nend\nlog pp.csv every 0.01\nrun 0.2\n' > m.rr
rm -f pp.csv; { "$BIN" --headless m.rr 2>err; echo $? > rc; } | { exec 0<&-; sleep 0.3; }; rc=$(cat rc)
if [ "$rc" != 141 ] || ! grep -q "reader of standard output went away" err || [ "$(wc -l < pp.csv)" != 22 ]; then
    fail "stdout's reader gone before the last flush: exit 141 as SIGPIPE, the log whole" "exit $rc; $(wc -l < pp.csv) lines; $(cat err)"
fi
check
"$BIN" --bench-draw 5x </dev/null >out 2>err; rc=$?
if [ $rc != 2 ] || ! grep -q -- "--bench-draw SECONDS" err; then
    fail "--bench-draw 5x: not a number, refused" "exit $rc; $(cat err)"
fi
check
"$BIN" --version >/dev/full 2>err; rc=$?
if [ $rc != 2 ] || ! grep -q "standard output" err; then
    fail "--version on a full device: exit 2" "exit $rc; $(cat err)"
fi

# --- signals (10.6): SIGTERM between commands, SIGHUP like SIGTERM with whole rows
check
printf 'model analytic\nrepeat 1000000\nset zeta 0.5\nset zeta 0.6\nstate theta 0\nend\n' > m.rr
"$BIN" --headless m.rr >out 2>err & pid=$!
sleep 0.3; t0=$(date +%s%N); kill -TERM $pid; wait $pid; rc=$?; t1=$(date +%s%N)
ms=$(( (t1 - t0) / 1000000 ))
if [ $rc != 143 ] || [ $ms -gt 1000 ] || ! grep -q "m.rr:[345]: interrupted by signal 15" err; then
    fail "SIGTERM during a loop of commands" "exit $rc (want 143) after $ms ms; $(cat err)"
fi
for pair in "HUP 1" "TERM 15"; do
    sig=${pair% *}; want=$((128 + ${pair#* }))
    check
    rm -f s.csv
    printf 'model analytic\nset zeta 0\ntorque 1 for 1\nlog s.csv\nrun 100000\n' > m.rr
    "$BIN" --headless m.rr >out 2>err & pid=$!
    i=0; while [ ! -s s.csv ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
    sleep 0.3; kill -$sig $pid; wait $pid; rc=$?
    rows=$(($(wc -l < s.csv) - 1))
    last=$(tail -1 s.csv | cut -d, -f1)
    if [ $rc != $want ] || ! whole_csv s.csv || [ $rows -lt 50 ] ||
       ! awk -v a="$last" -v r="$rows" 'BEGIN { d = a - (r - 1) * 0.001; exit !(d < 1e-6 && d > -1e-6) }' ||
       ! grep -q "m.rr:5: interrupted by signal $((want - 128)) at t = .*; the log is complete" err; then
        fail "SIG$sig mid-run: exit $want, every row on disk and whole" "exit $rc, $rows rows, last t $last; $(cat err)"
    fi
done

# --- a tight address-space limit (ulimit -v): Box2D's scene is refused with "out of memory",
# never a crash (11).  Not under ASan, which cannot start with a limit on its address space.
if (ulimit -v 200000; "$BIN" --version >/dev/null 2>&1) 2>/dev/null; then
    check
    printf 'model tubes\nrun 0.05\necho ok\n' > m.rr
    printf 'echo ok\n' > e.rr
    # base: about the least address space the program starts in (bisected to 250 kB)
    lo=4000; hi=200000
    while [ $((hi - lo)) -gt 250 ]; do
        mid=$(( (lo + hi) / 2 ))
        if (ulimit -v $mid; "$BIN" --headless e.rr >/dev/null 2>&1); then hi=$mid; else lo=$mid; fi
    done
    base=$hi
    bad=""
    for v in $(seq $base 100 $((base + 4000))); do
        (ulimit -v $v; "$BIN" --headless m.rr >out 2>err); rc=$?
        if [ $rc -ge 128 ] || { [ $rc != 0 ] && ! grep -q "out of memory" err; } || { [ $rc = 0 ] && ! grep -q ok out; }; then
            bad="$bad; ulimit -v $v: exit $rc $(head -c 100 err)"
        fi
    done
    [ -z "$bad" ] || fail "model tubes under ulimit -v: out of memory said, no crash" "${bad#; }"
fi

[ $fails = 0 ] && echo "files ok    $n checks of files and signals"
exit $(( fails > 0 ))
