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
now_s() { date +%s.%N; }
# sim_t: the simulated time on the status line; resumed_t: the t of the "resumed ..." message
sim_t() { printf '%s\n' "$1" | sed -n 's/^ rollroller .* t \([0-9.]*\) s .*/\1/p' | head -1; }
resumed_t() { printf '%s\n' "$1" | sed -n 's/.*resumed after [0-9.]* s suspended; the clock goes on from t = \([0-9.]*\) s.*/\1/p' | tail -1; }
# wait_t_above SESSION T DT [SECONDS]: polls until the status line's t exceeds T + DT
wait_t_above() {
    local n=$(( ${4:-5} * 20 )) t
    while [ "$n" -gt 0 ]; do
        t=$(sim_t "$(screen "$1")")
        [ -n "$t" ] && awk -v a="$t" -v b="$2" -v d="$3" 'BEGIN { exit !(a > b + d) }' && return 0
        sleep 0.05; n=$((n - 1))
    done
    return 1
}
typeline() { tm send-keys -t "$S" ':'; tm send-keys -t "$S" -l -- "$1"; tm send-keys -t "$S" Enter; }
# replay_check TAG FILE WHAT: the dashboard's "FINAL TAG ..." line against FILE replayed headless
replay_check() {
    local got want
    got=$(screen "$S" | grep -oE "FINAL $1 [-+0-9.e]+ .*" | sed 's/ *$//' | head -1)
    want=$("$BIN" --headless "$2" 2>/dev/null | grep "^FINAL $1 ")
    if [ -n "$want" ] && [ "$got" = "$want" ]; then pass "$3"
    else fail "$3" "headless:  $want
dashboard: $got
$(head -40 "$2")"; fi
}
# start SESSION COLS ROWS [ENV...]: the dashboard in a shell that saves stty before and after, its
# pid in $T/SESSION/pid, its exit status in $T/SESSION/rc and its stderr in $T/SESSION/stderr; its
# options in START_ARGS
start() {
    local s=$1 c=$2 r=$3; shift 3
    local d="$T/$s"
    mkdir -p "$d"
    cat > "$d/run.sh" <<EOS
cd '$TOP'
stty -g > '$d/stty.before'
env XDG_STATE_HOME='$T/state' LANG=C.UTF-8 LC_ALL=C.UTF-8 $* sh -c 'echo \$\$ > "\$1"; shift; exec "\$@"' sh '$d/pid' '$BIN' ${START_ARGS:-} 2> '$d/stderr'
echo \$? > '$d/rc'
stty -g > '$d/stty.after'
exec sleep 120
EOS
    tm new-session -d -s "$s" -x "$c" -y "$r" "sh '$d/run.sh'"
}

# E2E_ONLY=console runs only the console checks (tests/e2e_console.sh), for work on them
if [ "${E2E_ONLY:-}" = console ]; then
    . "$TOP/tests/e2e_console.sh"
    echo "e2e: $((checks - fails)) of $checks checks passed"
    [ "$fails" -eq 0 ]; exit
fi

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
# ... and a grouped set's names and values after the first pair
tm send-keys -t "$S" ':'; tm send-keys -t "$S" -l 'set zeta 0.1 integ'; tm send-keys -t "$S" Tab; tm send-keys -t "$S" -l 'dop'
tm send-keys -t "$S" Tab
if wait_for "$S" '^:set zeta 0.1 integrator dopri5' 3; then pass "Tab completes the names and values of a grouped set"
else fail "Tab completes the names and values of a grouped set" "$(screen "$S" | tail -2)"; fi
tm send-keys -t "$S" Escape
wait_gone "$S" '^:set zeta' 2
# a grouped set on a key: the same table as the command line and macros
typeline 'bind F12 set zeta 0.25 integrator dopri5'
tm send-keys -t "$S" F12
typeline 'echo KEYSET zeta {zeta}'
typeline 'get integrator'
if wait_for "$S" 'KEYSET zeta 0.25' 3 && wait_for "$S" 'integrator = dopri5' 2; then pass "a key bound to a grouped set sets both"
else fail "a key bound to a grouped set sets both" "$(screen "$S" | tail -8)"; fi
typeline 'set zeta 0.8 integrator rk4'
typeline 'bind F12 -'

# help overlay
tm send-keys -t "$S" '?'
if wait_for "$S" 'drive forward' 3; then pass "? lists the keys"; else fail "? lists the keys" "$(screen "$S")"; fi
tm send-keys -t "$S" Escape
wait_gone "$S" 'PgUp/PgDn scroll' 2

# gates by hand (model tubes, when this build has it)
tm send-keys -t "$S" 3
if wait_for "$S" 'tubes/' 3; then
    tm send-keys -t "$S" F1
    if wait_for "$S" 'gate G1 (I|II|III)' 3 && wait_for "$S" '^.G1(-4)? (I|II|III) ' 2; then pass "F1 cycles gate G1 and the cross-section shows it"
    else fail "F1 cycles gate G1 and the cross-section shows it" "$(screen "$S")"; fi
    # angular locomotion on its key: the gait panel shows it and its step, and the floor panel's
    # heading ends within 1 degree of 15 (at 16x: about 22 simulated seconds)
    typeline "set zeta 0.8"
    wait_for "$S" 'zeta 0\.8 ' 3
    tm send-keys -t "$S" x
    # its plan in the message area before the first move (issue 13 s5)
    if wait_for "$S" 'gait angular 15: plan: 2 moves \(less than any one move: a move back first' 3; then
        pass "x: the message area shows angular 15's plan (2 moves, the first back) before it moves"
    else fail "x: the message area shows angular 15's plan (2 moves, the first back) before it moves" "$(screen "$S")"; fi
    if wait_for "$S" 'angular \+15\.0 deg' 3 && wait_for "$S" '>case' 2; then
        typeline "speed 16"
        if wait_gone "$S" 'angular \+15\.0 deg' 15 && wait_for "$S" 'hdg \+1[45]\.[0-9] deg' 3; then
            pass "x: angular 15 shows in the gait panel and turns the ball 15 deg"
        else fail "x: angular 15 turns the ball 15 deg" "$(screen "$S")"; fi
        typeline "speed 1"
    else fail "x: angular 15 shows in the gait panel" "$(screen "$S")"; fi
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

# the floor panel (and the canvas under it) with absurd positions, and a 1x1 terminal: frames
# go on (the clock moves, a typed line answers) instead of hanging or drawing garbage
typeline 'set turning off'
typeline 'state theta 1e6'
typeline 'state theta -1e6'
if wait_for "$S" 'X -3[56][0-9]{4}\.[0-9]{2} Y \+0\.00 m' 3 && wait_t_above "$S" "$(sim_t "$(screen "$S")")" 0.2 3; then
    pass "floor: a path 720 km long draws, and the clock runs on"
else fail "floor: a path 720 km long draws, and the clock runs on" "$(screen "$S")"; fi
typeline 'set turning on'
typeline 'state theta_dot 1e6'
typeline 'echo still answering'
if wait_for "$S" '^ still answering' 3; then pass "floor: a diverging model (inf, nan positions) draws, and a typed line still answers"
else fail "floor: a diverging model (inf, nan positions) draws, and a typed line still answers" "$(screen "$S")"; fi
tm resize-window -t "$S" -x 1 -y 1
typeline 'echo at 1x1'
sleep 0.2 # a few frames at 1x1: nothing to read back there
tm resize-window -t "$S" -x 100 -y 30
if wait_for "$S" 'floor, from above' 5 && wait_for "$S" '^ at 1x1' 2; then pass "a 1x1 terminal, then back to 100x30: it redraws, the line typed at 1x1 ran"
else fail "a 1x1 terminal, then back to 100x30: it redraws, the line typed at 1x1 ran" "$(screen "$S")"; fi
typeline 'reset all'
typeline 'pause off'

# the watchdog: a state the model cannot hold stops the clock with the message (issue 11.1)
typeline 'model tubes'
typeline 'set Ms 0.01'
typeline 'set mc 1000'
if wait_for "$S" 'sinks 0.3 mm into the outer wall' 5 && wait_for "$S" 'paused after the error' 2; then
    pass "watchdog: a core the tube model cannot hold pauses the dashboard with the reason"
else fail "watchdog: a core the tube model cannot hold pauses the dashboard with the reason" "$(screen "$S")"; fi
typeline 'reset all'
typeline 'pause off'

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

# play as shipped, whatever ran before (issue 13): the arm model and a heavier core, then
# fig4_4.rr (once it ran in that model), then fig4_18.rr right after it (once it kept zeta 0):
# each file starts with `reset all` and names its model, so each ends as --headless FILE
tm send-keys -t "$S" 2
typeline 'set mc 1.5'
for name in fig4_4 fig4_18; do
    [ -r "scripts/$name.rr" ] || continue
    play="$T/asis_$name.rr"
    { echo "speed 64"; cat "scripts/$name.rr"; echo
      echo "echo FINAL asis_$name {theta} {theta_dot} {gamma} {gamma_dot} {t} {zeta} {mc}"; echo "pause on"; echo "speed 1"; } > "$play"
    typeline "messages clear"
    typeline "play $play"
    if wait_for "$S" "play .*asis_$name.rr: done" 40; then
        replay_check "asis_$name" "$play" "play scripts/$name.rr after other work: the same final state as --headless"
    else fail "play scripts/$name.rr after other work: did not finish" "$(screen "$S")"; fi
    typeline 'pause off'
done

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
    replay_check rec "$rec" "record: the recording replays headless to the same state"
else fail "record: the file was not written" "$(screen "$S")"; fi

# record started mid-gait in the tube model: the journal of the session before it lets the replay
# reach the exact state (the Box2D core, the gait, the turner core and the floor path included)
typeline 'pause off'
typeline 'model tubes'
if wait_for "$S" 'tubes/' 3; then
    typeline 'gait forward'
    wait_t_above "$S" 0 1.5 5
    typeline 'turner hold 0.04'
    rec2="$T/rec2.rr"
    typeline "record $rec2"
    wait_for "$S" "record: writing .*rec2" 3
    wait_t_above "$S" "$(sim_t "$(screen "$S")")" 1.0 5
    typeline 'pause on'
    typeline 'echo FINAL rec2 {t} {theta} {theta_dot} {xc} {yc} {X} {Y} {heading} {gait_step}'
    typeline 'record stop'
    if wait_for "$S" "record: .*rec2.rr written" 3; then
        replay_check rec2 "$rec2" "record mid-gait in model tubes: the replay reaches the same state exactly"
    else fail "record mid-gait: the file was not written" "$(screen "$S")"; fi
    typeline 'gait stop'
    typeline 'model analytic'
    typeline 'pause off'
else echo "e2e SKIP  record mid-gait: model tubes is not in this build"; fi

# files from the dashboard (issue 10.4, 10.10): a recording appears at its end, renamed from a
# temporary file beside it; log and record refuse each other's file; a file that is not a
# recording is not replaced without force
rec3="$T/rec3.rr"; echo notes > "$T/notes.txt"
typeline "record $rec3"
wait_for "$S" "record: writing .*rec3" 3
during=$( [ -e "$rec3" ] && echo "rec3.rr exists"; ls -a "$T" | grep -c '^\.rec3\.rr\.')
typeline "log $rec3 force"
wait_for "$S" "rec3.rr' is the file being recorded" 3 && r_log=refused || r_log="not refused"
typeline 'record stop'
wait_for "$S" "record: .*rec3.rr written" 3
after=$(ls -a "$T" | grep -c '^\.rec3\.rr\.')
typeline "log $T/lg.csv"
typeline "record $T/lg.csv force"
wait_for "$S" "lg.csv' is the file being logged" 3 && r_rec=refused || r_rec="not refused"
typeline 'log off'
typeline "record $T/notes.txt"
wait_for "$S" "notes.txt' exists and is not a recording" 3 && r_notes=refused || r_notes="not refused"
if [ "$during" = 1 ] && [ "$after" = 0 ] && head -1 "$rec3" | grep -q '^# recorded by' &&
   [ "$r_log $r_rec $r_notes" = "refused refused refused" ] && [ "$(cat "$T/notes.txt")" = notes ]; then
    pass "record: written to a temporary file and renamed at its end; log and record refuse each other's file and a non-recording"
else fail "record: written to a temporary file and renamed at its end; log and record refuse each other's file and a non-recording" \
    "during: $during (want 1 temp, no rec3.rr); temps after: $after; log onto the recording: $r_log; record onto the log: $r_rec; notes.txt: $r_notes, $(head -c 40 "$T/notes.txt")
$(screen "$S")"; fi

# a played macro looping over commands without time passing still lets Esc in (issue 10.6)
typeline 'record stop' # (only if the refusal above failed)
printf 'model analytic\nrepeat 1000000\nexpect 1 > 0\nexpect 1 > 0\nexpect 1 > 0\nexpect 1 > 0\nexpect 1 > 0\nexpect 1 > 0\nexpect 1 > 0\nexpect 1 > 0\nexpect 1 > 0\nexpect 1 > 0\nend\necho LOOP finished\n' > "$T/loop.rr"
typeline "play $T/loop.rr"
if wait_for "$S" "play .*loop.rr: from" 3; then
    sleep 0.3
    t0=$(now_s)
    tm send-keys -t "$S" Escape
    if wait_for "$S" "play .*loop.rr: stopped at" 2 && ! screen "$S" | grep -q "LOOP finished"; then
        pass "Esc stops a macro looping over commands within $(awk -v a="$t0" -v b="$(now_s)" 'BEGIN { printf "%.2f", b - a }') s"
    else fail "Esc stops a macro looping over commands" "$(screen "$S")"; fi
else fail "play of a command loop did not start" "$(screen "$S")"; fi

# quit
tm send-keys -t "$S" q
if wait_file "$T/$S/stty.after" 5; then
    rc=$(cat "$T/$S/rc")
    if [ "$rc" = 0 ]; then pass "q quits with status 0"; else fail "q quits with status 0" "exit $rc; stderr: $(cat "$T/$S/stderr")"; fi
    if cmp -s "$T/$S/stty.before" "$T/$S/stty.after"; then pass "q leaves the terminal sane (stty -g unchanged)"
    else fail "q leaves the terminal sane (stty -g unchanged)" "$(cat "$T/$S/stty.before") / $(cat "$T/$S/stty.after")"; fi
    if [ -s "$T/$S/stderr" ]; then fail "nothing on stderr" "$(head -20 "$T/$S/stderr")"; else pass "nothing on stderr"; fi
else fail "q quits" "$(screen "$S")"; fi

# ---- the console as an instrument (issue 13): feedback, views, typed text ----------------------
. "$TOP/tests/e2e_console.sh"

# ---- the shadow model beside the arm rig, and --set in the dashboard -----------------------
. "$TOP/tests/e2e_shadow.sh"

# ---- job control: ^Z to the shell, fg back ---------------------------------------------------
# The dashboard under an interactive dash (job control on).  Unlike bash, dash does not put back
# the tty modes of a job that stops, so `stty -g` typed there shows what the dashboard left.
# Timings are measured around each step (no result rests on a fixed sleep): the simulated time may
# advance at most by the wall time the dashboard can have run, never by the time it was stopped.
wait_prompt() {
    local n=$(( ${2:-5} * 20 ))
    while [ "$n" -gt 0 ]; do
        screen "$1" | grep -v '^ *$' | tail -1 | grep -qE '^rrsh\$ ?$' && return 0
        sleep 0.05; n=$((n - 1))
    done
    return 1
}
# wait_stopped SESSION [SECONDS]: the shell's last lines say the job stopped, then prompt
wait_stopped() {
    local n=$(( ${2:-5} * 20 ))
    while [ "$n" -gt 0 ]; do
        tm capture-pane -p -J -t "$1" 2>/dev/null | grep -v '^ *$' | tail -2 | tr '\n' '|' |
            grep -qE '^\[1\] [+] Stopped[^|]*[|]rrsh\$ *[|]$' && return 0
        sleep 0.05; n=$((n - 1))
    done
    return 1
}
J=jobs
if command -v dash >/dev/null 2>&1; then
    d="$T/$J"; mkdir -p "$d"
    S_main=$S; S=$J
    tm new-session -d -s "$J" -x 100 -y 30 \
        "cd '$TOP' && exec env XDG_STATE_HOME='$T/state' LANG=C.UTF-8 LC_ALL=C.UTF-8 ENV= PS1='rrsh\$ ' dash -i"
    wait_prompt "$J" 5
    tm send-keys -t "$J" -l "stty -g > '$d/stty.before'"; tm send-keys -t "$J" Enter
    wait_file "$d/stty.before" 5
    printf 'echo $$ > "%s/pid"\nexec "%s" 2> "%s/stderr"\n' "$d" "$BIN" "$d" > "$d/run"
    tm send-keys -t "$J" -l "sh '$d/run'"; tm send-keys -t "$J" Enter
    if wait_for "$J" 'numbers' 10 && wait_for "$J" 'rollroller .* t [0-9.]+ s' 3; then
        tm send-keys -t "$J" Down
        wait_num theta_dot 'v < -0.05' 5
        w0=$(now_s); t0=$(sim_t "$(screen "$J")")
        tm send-keys -t "$J" C-z
        if wait_stopped "$J" 5 && ! screen "$J" | grep -q 'numbers'; then
            w1=$(now_s)
            pass "^Z: the dashboard stops and the shell's prompt shows"
            rm -f "$d/stty.during"
            tm send-keys -t "$J" -l "stty -g > '$d/stty.during'"; tm send-keys -t "$J" Enter
            if wait_file "$d/stty.during" 3 && cmp -s "$d/stty.before" "$d/stty.during"; then
                pass "while suspended, stty -g equals the value before the launch"
            else fail "while suspended, stty -g equals the value before the launch" \
                "before: $(cat "$d/stty.before")
during: $(cat "$d/stty.during" 2>/dev/null)"; fi
            tm resize-window -t "$J" -x 110 -y 32 # the SIGWINCH goes to the shell, not to the stopped job
            # stay stopped for at least 1 s: a clock catching up would show it
            rest=$(awk -v a="$w1" -v b="$(now_s)" 'BEGIN { r = 1.0 - (b - a); print (r > 0 ? r : 0) }')
            sleep "$rest"
            w2=$(now_s)
            tm send-keys -t "$J" -l 'fg'; tm send-keys -t "$J" Enter
            if wait_for "$J" 'resumed after' 5 && wait_for "$J" 'numbers' 1; then
                scr=$(screen "$J"); w3=$(now_s)
                missing=""
                for p in 'cross-section' 'numbers' 'floor, from above' ' plot ' 'messages' 'theta_dot' 'zeta'; do
                    printf '%s\n' "$scr" | grep -qF -- "$p" || missing="$missing '$p'"
                done
                if [ -z "$missing" ] && printf '%s\n' "$scr" | sed -n 32p | grep -q 'q quit' &&
                   printf '%s\n' "$scr" | sed -n 1p | grep -q '^ rollroller '; then
                    pass "fg redraws the whole dashboard, at the size set while it was stopped (110x32)"
                else fail "fg redraws the whole dashboard, at the size set while it was stopped (110x32):${missing:- layout}" "$scr"; fi
                t1=$(resumed_t "$scr"); t2=$(sim_t "$scr")
                # stopped at t1, at most w1 - w0 s (and a frame) after the frame t0 was read from;
                # since fg at most w3 - w2 s of running: not the >= 1 s it was stopped
                if [ -n "$t0" ] && [ -n "$t1" ] && [ -n "$t2" ] && awk -v t0="$t0" -v t1="$t1" -v t2="$t2" \
                     -v before="$(awk -v a="$w0" -v b="$w1" 'BEGIN { print b - a }')" \
                     -v after="$(awk -v a="$w2" -v b="$w3" 'BEGIN { print b - a }')" \
                     'BEGIN { exit !(t1 >= t0 - 0.002 && t1 - t0 <= before + 0.05 && t2 >= t1 && t2 - t1 <= after + 0.02) }'; then
                    pass "the clock goes on from where it stopped (t $t0 -> $t2 s over $(awk -v a="$w1" -v b="$w2" 'BEGIN { printf "%.1f", b - a }') s suspended)"
                else fail "the clock goes on from where it stopped, not catching up the suspended time" \
                    "before ^Z t0=$t0 (^Z within $(awk -v a="$w0" -v b="$w1" 'BEGIN { print b - a }') s); message t1=$t1; after fg t2=$t2 (read within $(awk -v a="$w2" -v b="$w3" 'BEGIN { print b - a }') s of fg)
$scr"; fi
                if wait_t_above "$J" "${t2:-0}" 0.2 3; then
                    pass "and keeps running after fg"
                else fail "and keeps running after fg" "$(screen "$J")"; fi
                tm send-keys -t "$J" Up
                if wait_num theta_dot 'v > 0.05' 8; then pass "a key works after fg: Up turns theta_dot from < 0 to > 0"
                else fail "a key works after fg: Up turns theta_dot from < 0 to > 0" "$(screen "$J")"; fi
            else fail "fg brings the dashboard back" "$(screen "$J")"; fi
        else fail "^Z: the dashboard stops and the shell's prompt shows" "$(screen "$J")"; fi
        # a half-typed command line outlives a suspension, then runs
        tm send-keys -t "$J" ':'; tm send-keys -t "$J" -l 'set zeta 1.7'
        wait_for "$J" '^:set zeta 1\.7' 3
        tm send-keys -t "$J" C-z
        if wait_stopped "$J" 5; then
            tm send-keys -t "$J" -l 'fg'; tm send-keys -t "$J" Enter
            if wait_for "$J" '^:set zeta 1\.7 *$' 5; then
                tm send-keys -t "$J" Enter
                if wait_for "$J" 'zeta 1.7 ' 3; then pass "the command line comes back from ^Z as typed, and runs"
                else fail "the command line comes back from ^Z as typed, and runs" "$(screen "$J")"; fi
            else fail "the command line comes back from ^Z as typed" "$(screen "$J")"; fi
        else fail "^Z with the command line open stops the dashboard" "$(screen "$J")"; fi
        # a SIGTSTP from outside suspends the same way
        typeline 'messages clear'
        child=$(cat "$d/pid" 2>/dev/null)
        [ -n "$child" ] && kill -TSTP "$child"
        if wait_stopped "$J" 5; then
            tm send-keys -t "$J" -l 'fg'; tm send-keys -t "$J" Enter
            if wait_for "$J" 'resumed after' 5 && wait_for "$J" 'floor, from above' 1; then
                pass "kill -TSTP suspends to the shell too, and fg brings the dashboard back"
            else fail "kill -TSTP suspends to the shell too, and fg brings the dashboard back" "$(screen "$J")"; fi
        else fail "kill -TSTP suspends to the shell too" "$(screen "$J")"; fi
        tm send-keys -t "$J" q
        if wait_prompt "$J" 5; then
            tm send-keys -t "$J" -l "echo \$? > '$d/rc'; stty -g > '$d/stty.after'"; tm send-keys -t "$J" Enter
            if wait_file "$d/stty.after" 3 && [ "$(cat "$d/rc")" = 0 ] && cmp -s "$d/stty.before" "$d/stty.after" &&
               [ ! -s "$d/stderr" ]; then
                pass "after ^Z and fg, q exits 0 with the terminal as it was and nothing on stderr"
            else fail "after ^Z and fg, q exits 0 with the terminal as it was and nothing on stderr" \
                "rc $(cat "$d/rc" 2>/dev/null); stty $(cat "$d/stty.before") / $(cat "$d/stty.after" 2>/dev/null); stderr: $(cat "$d/stderr")"; fi
        else fail "after ^Z and fg, q returns to the shell" "$(screen "$J")"; fi
        # under a shell script that waits for it (as `make run` does): ^Z must stop that one too,
        # or the shell would never get the terminal back
        printf '"%s" 2>> "%s/stderr"\n:\n' "$BIN" "$d" > "$d/wrap"
        tm send-keys -t "$J" -l "sh '$d/wrap'"; tm send-keys -t "$J" Enter
        if wait_for "$J" 'numbers' 10; then
            tm send-keys -t "$J" C-z
            if wait_stopped "$J" 5; then
                tm send-keys -t "$J" -l 'fg'; tm send-keys -t "$J" Enter
                if wait_for "$J" 'resumed after' 5; then
                    tm send-keys -t "$J" q
                    if wait_prompt "$J" 5; then pass "under a waiting script (as make run): ^Z gives the prompt, fg and q work"
                    else fail "under a waiting script (as make run): q returns to the shell" "$(screen "$J")"; fi
                else fail "under a waiting script (as make run): fg brings the dashboard back" "$(screen "$J")"; fi
            else fail "under a waiting script (as make run): ^Z gives the shell's prompt" "$(screen "$J")"; fi
        else fail "under a waiting script (as make run): the dashboard opens" "$(screen "$J")"; fi
    else fail "job control: the dashboard did not open under dash -i" "$(screen "$J")"; fi
    tm kill-session -t "$J" 2>/dev/null
    S=$S_main
else echo "e2e SKIP  job control: dash (a shell that leaves the tty modes alone) is not installed"; fi

# ---- the command line: history walked, then left with Esc, many times (issue 10.2) ----------
# Esc used to leave readline's saved line and undo lists behind; the next opens freed them twice
# (SIGABRT; ASan: a double free in _rl_free_undo_list from rl_initialize).  `make sanitize` runs
# this under ASan, which reports such a free even when glibc would not notice it.
s=hist
start "$s" 100 30 XDG_STATE_HOME="$T/hist-state"
if wait_for "$s" 'numbers' 10; then
    # one burst per open: a key sequence ending in Esc, then a pause longer than ESCDELAY
    k() { tm send-keys -t "$s" "$@"; sleep 0.1; }
    k : d Enter                                # the issue's sequence, then more walks
    k : Up e Up Escape
    k : P Up Escape
    k : Up Escape
    k : Escape
    k :; tm send-keys -t "$s" -l 'echo one'; k Enter
    k :; tm send-keys -t "$s" -l 'echo two'; k Enter
    for i in 1 2 3 4 5 6 7 8; do
        k : x Up BSpace y Up Up Down z Escape
        k : Up Up C-a C-k Escape
        k : Up Down Down Escape
    done
    k : Up Up Escape                           # the history holds its entries as they were
    k :; tm send-keys -t "$s" -l 'echo still here'; k Enter
    if wait_for "$s" 'still here' 5; then
        tm send-keys -t "$s" q
        if wait_file "$T/$s/rc" 5 && [ "$(cat "$T/$s/rc")" = 0 ] && [ ! -s "$T/$s/stderr" ] &&
           hist=$(cat "$T/hist-state/rollroller/history" 2>/dev/null) &&
           [ "$(printf '%s\n' "$hist" | tr '\n' '|')" = "d|echo one|echo two|echo still here|" ]; then
            pass "command line: history walked and left with Esc 30 times, no crash, history intact"
        else fail "command line: history walked and left with Esc 30 times, no crash, history intact" \
            "rc $(cat "$T/$s/rc" 2>/dev/null); history: $(cat "$T/hist-state/rollroller/history" 2>/dev/null | tr '\n' '|')
$(head -30 "$T/$s/stderr")"; fi
    else fail "command line: history walked and left with Esc 30 times, no crash, history intact" \
        "$(screen "$s"; head -30 "$T/$s/stderr")"; fi
else fail "command line history: the dashboard did not open" "$(screen "$s")"; fi
tm kill-session -t "$s" 2>/dev/null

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

# SIGTERM while recording: the recording is renamed into place, whole, and the status is 143
s=sigrec
start "$s" 100 30
if wait_for "$s" 'numbers' 10; then
    tm send-keys -t "$s" ':'; tm send-keys -t "$s" -l "record $T/sigrec.rr"; tm send-keys -t "$s" Enter
    wait_for "$s" "record: writing" 3
    tm send-keys -t "$s" ':'; tm send-keys -t "$s" -l 'set zeta 0.3'; tm send-keys -t "$s" Enter
    wait_for "$s" ':set zeta 0.3' 3
    child=$(cat "$T/$s/pid" 2>/dev/null)
    [ -n "$child" ] && kill -TERM "$child"
    if wait_file "$T/$s/rc" 5 && [ "$(cat "$T/$s/rc")" = 143 ] && grep -q '^set zeta 0.3$' "$T/sigrec.rr" &&
       tail -1 "$T/sigrec.rr" | grep -q '^# end of the recording' && ! ls -a "$T" | grep -q '^\.sigrec\.rr\.'; then
        pass "SIGTERM while recording: exit 143, the recording renamed into place, whole"
    else fail "SIGTERM while recording: exit 143, the recording renamed into place, whole" \
        "rc $(cat "$T/$s/rc" 2>/dev/null); $(ls -a "$T" | grep sigrec); $(tail -3 "$T/sigrec.rr" 2>/dev/null)"; fi
else fail "SIGTERM while recording: the dashboard did not open" "$(screen "$s")"; fi
tm kill-session -t "$s" 2>/dev/null

# a recording that cannot be written (here ulimit -f: 1000 bytes a file) says so when it first
# fails, not only at its end; `record stop` keeps the old file; a recording whose start does not
# fit is refused
s=recfail
start "$s" 100 30 prlimit --fsize=1000
if wait_for "$s" 'numbers' 10; then
    tl() { tm send-keys -t "$s" ':'; tm send-keys -t "$s" -l -- "$1"; tm send-keys -t "$s" Enter; }
    tl "record $T/recfail.rr"
    wait_for "$s" "record: writing" 3
    said=""
    for i in $(seq 10 60); do
        tl "set zeta 0.$i"; wait_for "$s" ":set zeta 0.$i" 3
        if screen "$s" | grep -q "record: writing '.*recfail.rr' failed: File too large"; then said=$i; break; fi
    done
    tl 'record stop'
    wait_for "$s" "record: writing failed .*keeps its old content" 3 && kept=yes || kept=no
    # the journal long enough that the next start cannot fit, whenever the first one failed (the
    # check was flaky: failed at line 21, the journal then held only some 900 bytes)
    for i in $(seq 10 50); do tl "set zeta 0.$i"; done
    wait_for "$s" ":set zeta 0.50" 5
    tl "record $T/recfail2.rr"
    wait_for "$s" "record: cannot write '.*recfail2.rr': File too large" 3 && refused=yes || refused=no
    if [ -n "$said" ] && [ $kept = yes ] && [ $refused = yes ] && [ ! -e "$T/recfail.rr" ] && [ ! -e "$T/recfail2.rr" ] &&
       ! ls -a "$T" | grep -q '^\.recfail2\.rr\.'; then
        pass "a recording past ulimit -f: said at the line it failed ($said), the old file kept; a start that does not fit refused"
    else fail "a recording past ulimit -f: said at once, old file kept, a start that does not fit refused" \
        "said at '$said', stop kept: $kept, start refused: $refused; $(ls -a "$T" | grep recfail)
$(screen "$s")"; fi
else fail "a recording past ulimit -f: the dashboard did not open" "$(screen "$s")"; fi
tm kill-session -t "$s" 2>/dev/null

# an unusable TERM
s=badterm
start "$s" 80 24 TERM=no-such-terminal
if wait_file "$T/$s/rc" 5 && [ "$(cat "$T/$s/rc")" = 2 ] && grep -q -- "--headless" "$T/$s/stderr"; then
    pass "an unusable TERM: says to use --headless, exits 2"
else fail "an unusable TERM: says to use --headless, exits 2" "rc $(cat "$T/$s/rc" 2>/dev/null): $(cat "$T/$s/stderr")"; fi

# ---- teaching (issue 13 s4): --play, step gait (g), pause when, gait trace ---------------------
s=teach
START_ARGS="--play scripts/lessons/forward.rr" start "$s" 120 40
S_main=$S; S=$s
if wait_for "$s" 'PLAY scripts/lessons/forward.rr' 10 && wait_for "$s" 'Step 1 \(mode e\): every gate II' 5 &&
   wait_for "$s" 'PAUSED' 3; then pass "--play FILE: the dashboard opens playing the lesson, paused at its first stop"
else fail "--play FILE: the dashboard opens playing the lesson, paused at its first stop" "$(screen "$s")"; fi
tm send-keys -t "$s" p
if wait_for "$s" 'Step 2: suction at P1 draws' 10 && wait_for "$s" 'paused at the gait.s state change' 3 &&
   screen "$s" | grep -q 'PAUSED' && [ "$(sim_t "$(screen "$s")")" = "0.301" ]; then
    pass "lesson: p runs to the gait's next state change (t = 0.301 s) and pauses there"
else fail "lesson: p runs to the gait's next state change (t = 0.301 s) and pauses there" "$(screen "$s")"; fi
tm send-keys -t "$s" g
if wait_for "$s" 'forward 3 \(Step 3, mode a\)' 10 && wait_for "$s" 'Step 3, mode a \(X = alpha\)' 3 &&
   [ "$(sim_t "$(screen "$s")")" = "1.045" ]; then pass "lesson: g steps to the next change (the P1 ring lit, t = 1.045 s)"
else fail "lesson: g steps to the next change (the P1 ring lit, t = 1.045 s)" "$(screen "$s")"; fi
tm send-keys -t "$s" Escape
wait_for "$s" 'stopped at t' 5
typeline 'pause when theta_dot > 2'
tm send-keys -t "$s" p
if wait_for "$s" 'pause when theta_dot > 2: true at t = [0-9.]+ s .*paused' 15 && screen "$s" | grep -q PAUSED; then
    pass "pause when: the dashboard pauses when the expression becomes true and says which fired"
else fail "pause when: the dashboard pauses when the expression becomes true and says which fired" "$(screen "$s")"; fi
typeline 'pause when off'
typeline 'gait trace on'
tm send-keys -t "$s" g
if wait_for "$s" 'trace: t = [0-9.]+ s: forward [0-9] .* -> forward [0-9]' 10; then
    pass "gait trace on: each state change in the message area"
else fail "gait trace on: each state change in the message area" "$(screen "$s")"; fi
# drive levels (issue 13 s5): each step prints the drive; the bottom line keeps showing it
tm send-keys -t "$s" p
tm send-keys -t "$s" '{'
if wait_for "$s" '^ drive: no torque; gait forward, speed set point [0-9.]+ rad/s' 5 &&
   wait_for "$s" 'drive: no torque; gait forward, speed set point [0-9.]+ rad/s \(push' 2; then
    pass "{: the gait's speed set point a step down, printed and on the drive line"
else fail "{: the gait's speed set point a step down, printed and on the drive line" "$(screen "$s")"; fi
tm send-keys -t "$s" ']'
tm send-keys -t "$s" ']'
if wait_for "$s" '^ drive: steady torque -0.50 N m; gait forward, speed set point' 5; then
    pass "]: the torque 0.25 N m a step (-0.50 after two), on the drive line with the gait's set point"
else fail "]: the torque 0.25 N m a step (-0.50 after two), on the drive line with the gait's set point" "$(screen "$s")"; fi
tm send-keys -t "$s" q
tm kill-session -t "$s" 2>/dev/null
S=$S_main
out=$("$BIN" --play no-such-file.rr 2>&1 >/dev/null); rc=$?
if [ $rc -eq 2 ] && printf '%s' "$out" | grep -q 'cannot read'; then pass "--play: a file it cannot read exits 2 before the dashboard opens"
else fail "--play: a file it cannot read exits 2 before the dashboard opens" "exit $rc: $out"; fi

echo "e2e: $((checks - fails)) of $checks checks passed"
[ "$fails" -eq 0 ]
