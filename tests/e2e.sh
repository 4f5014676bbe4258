#!/bin/bash
# End-to-end tests of the dashboard in a real terminal: tmux runs build/rollroller, sends keys and
# command lines, and reads the screen with capture-pane.  Every wait polls the screen with a
# timeout (no fixed sleeps for results).  Prints one PASS/FAIL line per check; exits 1 on a failure.
# Usage: tests/e2e.sh BIN
set -u
if [ $# -ne 1 ]; then echo "usage: $0 BIN" >&2; exit 2; fi
BIN=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
if ! command -v tmux >/dev/null 2>&1; then
    echo "e2e: SKIP: tmux is not installed (scripts/deps.sh installs it); the terminal tests did not run"
    exit 0
fi
TOP=$(pwd)
T=$(mktemp -d)
SOCK="rr-e2e-$$"
S=e2e
fails=0
checks=0
tm() { tmux -L "$SOCK" -f /dev/null "$@"; }
cleanup() { tm kill-server >/dev/null 2>&1; rm -rf "$T"; }
trap cleanup EXIT
trap 'exit 130' INT TERM

pass() { checks=$((checks + 1)); echo "e2e PASS  $1"; }
fail() {
    checks=$((checks + 1)); fails=$((fails + 1)); echo "e2e FAIL  $1"
    if [ -n "${2:-}" ]; then printf '%s\n' "$2" | sed 's/^/    | /'; fi
}
screen() { tm capture-pane -p -t "$1" 2>/dev/null; }
# wait_for SESSION REGEX [SECONDS]: polls the screen until REGEX (grep -E) shows
wait_for() {
    local n=$(( ${3:-5} * 20 ))
    while [ "$n" -gt 0 ]; do
        screen "$1" | grep -qE -- "$2" && return 0
        sleep 0.05; n=$((n - 1))
    done
    return 1
}
wait_gone() {
    local n=$(( ${3:-5} * 20 ))
    while [ "$n" -gt 0 ]; do
        screen "$1" | grep -qE -- "$2" || return 0
        sleep 0.05; n=$((n - 1))
    done
    return 1
}
wait_file() {
    local n=$(( ${2:-5} * 20 ))
    while [ "$n" -gt 0 ]; do [ -s "$1" ] && return 0; sleep 0.05; n=$((n - 1)); done
    return 1
}
# num NAME: the value the numbers panel shows for NAME
num() { screen "$S" | sed -n "s/.*[^a-z_]$1  *\([-+][0-9.e+-]*\) .*/\1/p" | head -1; }
# wait_num NAME AWK-CONDITION-ON-v [SECONDS]
wait_num() {
    local n=$(( ${3:-5} * 20 )) v
    while [ "$n" -gt 0 ]; do
        v=$(num "$1")
        if [ -n "$v" ] && awk -v v="$v" "BEGIN { exit !($2) }"; then return 0; fi
        sleep 0.05; n=$((n - 1))
    done
    return 1
}
typeline() { tm send-keys -t "$S" ':'; tm send-keys -t "$S" -l -- "$1"; tm send-keys -t "$S" Enter; }
# start SESSION COLS ROWS [ENV...]: the dashboard in a shell that saves stty before and after, its
# pid in $T/SESSION/pid, its exit status in $T/SESSION/rc and its stderr in $T/SESSION/stderr
start() {
    local s=$1 c=$2 r=$3; shift 3
    local d="$T/$s"
    mkdir -p "$d"
    cat > "$d/run.sh" <<EOS
cd '$TOP'
stty -g > '$d/stty.before'
env XDG_STATE_HOME='$T/state' LANG=C.UTF-8 LC_ALL=C.UTF-8 $* sh -c 'echo \$\$ > "\$1"; exec "\$2"' sh '$d/pid' '$BIN' 2> '$d/stderr'
echo \$? > '$d/rc'
stty -g > '$d/stty.after'
exec sleep 120
EOS
    tm new-session -d -s "$s" -x "$c" -y "$r" "sh '$d/run.sh'"
}

# ---- without a terminal --------------------------------------------------------------------
out=$("$BIN" </dev/null 2>&1 >/dev/null); rc=$?
if [ $rc -eq 2 ] && printf '%s' "$out" | grep -q -- "--headless"; then pass "no terminal: says to use --headless, exits 2"
else fail "no terminal: says to use --headless, exits 2" "exit $rc: $out"; fi

# ---- the main session ----------------------------------------------------------------------
start "$S" 100 30
if wait_for "$S" 'rollroller .* t [0-9.]+ s' 10 && wait_for "$S" 'numbers' 3; then pass "opens the dashboard at 100x30"
else fail "opens the dashboard at 100x30" "$(screen "$S")"; fi

missing=""
for p in 'cross-section' 'numbers' 'floor, from above' ' plot ' 'messages' 'theta_dot' 'zeta'; do
    screen "$S" | grep -qF -- "$p" || missing="$missing '$p'"
done
if [ -z "$missing" ]; then pass "panels visible: cross-section, numbers, floor, plot, messages"
else fail "panels visible: missing$missing" "$(screen "$S")"; fi

# drive: Up (forward, +x) makes theta_dot positive, Down makes it negative
tm send-keys -t "$S" Up
if wait_num theta_dot 'v > 0.05' 5; then
    tm send-keys -t "$S" Down
    if wait_num theta_dot 'v < -0.05' 8; then pass "drive keys: Up gives theta_dot > 0, then Down turns it < 0"
    else fail "drive keys: Down did not turn theta_dot negative" "$(screen "$S")"; fi
else fail "drive keys: Up did not make theta_dot positive" "$(screen "$S")"; fi
tm send-keys -t "$S" Space
if wait_for "$S" 'tau +[-+]0\.0000 N m' 3; then pass "Space stops the drive (tau 0)"
else fail "Space stops the drive (tau 0)" "$(screen "$S")"; fi

typeline 'set zeta 2'
if wait_for "$S" 'zeta 2 ' 3; then pass ":set zeta 2 shows in the numbers"
else fail ":set zeta 2 shows in the numbers" "$(screen "$S")"; fi

typeline 'frobnicate 3'
if wait_for "$S" "unknown command 'frobnicate'" 3; then pass "a bad command shows its error"
else fail "a bad command shows its error" "$(screen "$S")"; fi
typeline 'set zeta -1'
if wait_for "$S" 'zeta = -1 is outside its range' 3; then pass "a bad value shows its error, naming the range"
else fail "a bad value shows its error, naming the range" "$(screen "$S")"; fi

# completion: "mod<Tab> ar<Tab>" completes to "model arm"
tm send-keys -t "$S" ':'; tm send-keys -t "$S" -l 'mod'; tm send-keys -t "$S" Tab; tm send-keys -t "$S" -l 'an'
tm send-keys -t "$S" Tab
if wait_for "$S" '^:model analytic' 3; then pass "Tab completes a command and its argument"
else fail "Tab completes a command and its argument" "$(screen "$S" | tail -2)"; fi
tm send-keys -t "$S" Escape
wait_gone "$S" '^:model' 2

# help overlay
tm send-keys -t "$S" '?'
if wait_for "$S" 'drive forward' 3; then pass "? lists the keys"; else fail "? lists the keys" "$(screen "$S")"; fi
tm send-keys -t "$S" Escape
wait_gone "$S" 'any other key closes' 2

# gates by hand (model tubes, when this build has it)
tm send-keys -t "$S" 3
if wait_for "$S" 'tubes/' 3; then
    tm send-keys -t "$S" F1
    if wait_for "$S" 'gate G1 (I|II|III)' 3 && wait_for "$S" '^.G (I|II|III) ' 2; then pass "F1 cycles gate G1 and the cross-section shows it"
    else fail "F1 cycles gate G1 and the cross-section shows it" "$(screen "$S")"; fi
    tm send-keys -t "$S" 1
    wait_for "$S" 'analytic/' 3
else echo "e2e SKIP  gates by hand: model tubes is not in this build"; fi

# resize
tm resize-window -t "$S" -x 60 -y 20
if wait_for "$S" 'terminal too small' 5; then pass "60x20 says the terminal is too small"
else fail "60x20 says the terminal is too small" "$(screen "$S")"; fi
tm resize-window -t "$S" -x 100 -y 30
if wait_gone "$S" 'too small' 5 && wait_for "$S" 'cross-section' 3 && wait_for "$S" 'messages' 1; then
    pass "back to 100x30 redraws the dashboard"
else fail "back to 100x30 redraws the dashboard" "$(screen "$S")"; fi

# play: each scenario macro ends in the same state as --headless
macros=$(ls scripts/*.rr 2>/dev/null)
if [ -z "$macros" ]; then
    printf 'torque 1 for 1\nrun 2\nset zeta 0.3\ntorque -2 for 0.5\nrun 1.5\n' > "$T/own.rr"
    macros="$T/own.rr"
fi
for m in $macros; do
    name=$(basename "$m" .rr)
    play="$T/play_$name.rr"
    { echo "reset all"; echo "speed 64"; cat "$m"; echo
      echo "echo FINAL $name {theta} {theta_dot} {gamma} {gamma_dot} {t}"; echo "pause on"; echo "speed 1"; } > "$play"
    want=$("$BIN" --headless "$play" 2>/dev/null | grep "^FINAL $name ")
    typeline "messages clear"
    typeline "play $play"
    if wait_for "$S" "play .*play_$name.rr: done" 40; then
        got=$(screen "$S" | grep -o "FINAL $name .*" | sed 's/ *$//' | head -1)
        if [ -n "$want" ] && [ "$got" = "$want" ]; then pass "play $name: same final state as --headless"
        else fail "play $name: same final state as --headless" "headless:  $want
dashboard: $got"; fi
    else fail "play $name: did not finish" "$(screen "$S")"; fi
done
typeline 'pause off'

# record: typed and keyed commands replay headless to the same state
rec="$T/rec.rr"
typeline "record $rec"
wait_for "$S" "record: writing" 3
tm send-keys -t "$S" Up
wait_num theta_dot 'v > 0.02' 5
typeline 'set zeta 0.5'
tm send-keys -t "$S" f
wait_num theta_dot 'v > 0.3' 5
tm send-keys -t "$S" Space
typeline 'pause on'
typeline 'echo FINAL rec {theta} {theta_dot} {gamma} {gamma_dot}'
typeline 'record stop'
if wait_for "$S" "record: .*rec.rr written" 3; then
    got=$(screen "$S" | grep -oE "FINAL rec [-+0-9.e]+ .*" | sed 's/ *$//' | head -1)
    want=$("$BIN" --headless "$rec" 2>/dev/null | grep "^FINAL rec ")
    if [ -n "$want" ] && [ "$got" = "$want" ]; then pass "record: the recording replays headless to the same state"
    else fail "record: the recording replays headless to the same state" "headless:  $want
dashboard: $got
$(cat "$rec")"; fi
else fail "record: the file was not written" "$(screen "$S")"; fi

# quit
tm send-keys -t "$S" q
if wait_file "$T/$S/stty.after" 5; then
    rc=$(cat "$T/$S/rc")
    if [ "$rc" = 0 ]; then pass "q quits with status 0"; else fail "q quits with status 0" "exit $rc; stderr: $(cat "$T/$S/stderr")"; fi
    if cmp -s "$T/$S/stty.before" "$T/$S/stty.after"; then pass "q leaves the terminal sane (stty -g unchanged)"
    else fail "q leaves the terminal sane (stty -g unchanged)" "$(cat "$T/$S/stty.before") / $(cat "$T/$S/stty.after")"; fi
    if [ -s "$T/$S/stderr" ]; then fail "nothing on stderr" "$(head -20 "$T/$S/stderr")"; else pass "nothing on stderr"; fi
else fail "q quits" "$(screen "$S")"; fi

# ---- signals and a crash restore the terminal ----------------------------------------------
for sig in INT TERM HUP SEGV; do
    s="sig$sig"
    start "$s" 90 26
    if ! wait_for "$s" 'numbers' 10; then fail "SIG$sig: the dashboard did not open" "$(screen "$s")"; continue; fi
    child=$(cat "$T/$s/pid" 2>/dev/null)
    [ -n "$child" ] && kill -"$sig" "$child"
    if wait_file "$T/$s/stty.after" 5 && cmp -s "$T/$s/stty.before" "$T/$s/stty.after" &&
       ! screen "$s" | grep -q 'numbers'; then
        if [ "$sig" = SEGV ]; then
            if grep -q "crashed; the terminal was restored" "$T/$s/stderr"; then pass "SIGSEGV: terminal restored, then the crash"
            else fail "SIGSEGV: terminal restored, then the crash" "$(cat "$T/$s/stderr")"; fi
        else pass "SIG$sig: terminal restored"; fi
    else fail "SIG$sig: terminal restored" "$(screen "$s")"; fi
    tm kill-session -t "$s" 2>/dev/null
done

# an unusable TERM
s=badterm
start "$s" 80 24 TERM=no-such-terminal
if wait_file "$T/$s/rc" 5 && [ "$(cat "$T/$s/rc")" = 2 ] && grep -q -- "--headless" "$T/$s/stderr"; then
    pass "an unusable TERM: says to use --headless, exits 2"
else fail "an unusable TERM: says to use --headless, exits 2" "rc $(cat "$T/$s/rc" 2>/dev/null): $(cat "$T/$s/stderr")"; fi

echo "e2e: $((checks - fails)) of $checks checks passed"
[ "$fails" -eq 0 ]
