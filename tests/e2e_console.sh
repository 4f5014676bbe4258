# Console checks (issue 13), sourced by tests/e2e.sh: its helpers (start, screen, wait_for,
# typeline, pass, fail...) and $T, $S are set.  Each session names its model explicitly.
S_saved=$S

# ---- typed text never runs as dashboard keys ----------------------------------------------
# After an overlay (the pager a long answer opens, the key list), a command line typed at
# once, as fast as a paste, must reach the command line: before the fix the ':' only closed the
# pager and the rest ran as keys (s, a, d, r: reverse, turn, reset).  The typed text holds
# bound keys on purpose; "is not bound" or a gait or reset would show a leak.
S=fast
start "$S" 80 24
if wait_for "$S" 'numbers' 10; then
    typeline 'model tubes'
    wait_for "$S" 'tubes/' 3
    n=0
    for overlay in ':help turner' '?' ':help gait' ':keys'; do
        n=$((n + 1))
        case "$overlay" in
            :*) typeline "${overlay#:}" ;;
            *) tm send-keys -t "$S" "$overlay" ;;
        esac
        if ! wait_for "$S" 'any other key closes' 3; then fail "overlay '$overlay' did not open" "$(screen "$S")"; continue; fi
        t0=$(sim_t "$(screen "$S")")
        # one burst: ':' then the text and Enter, no pause between them
        tm send-keys -t "$S" -l ":echo sadr typed$n"; tm send-keys -t "$S" Enter
        if wait_for "$S" "^ sadr typed$n" 3 && ! screen "$S" | grep -qE 'is not bound|turn-left|reverse' &&
           wait_t_above "$S" "${t0:-0}" 0 1; then
            pass "typed fast after the overlay '$overlay' (80x24): the line runs, no key leaks"
        else fail "typed fast after the overlay '$overlay' (80x24): keys leaked or the line was lost" "$(screen "$S")"; fi
        typeline 'messages clear'
    done
    # the whole exchange in one burst: the answer's pager opens between the two lines
    tm send-keys -t "$S" -l ":help turner"; tm send-keys -t "$S" Enter; tm send-keys -t "$S" -l ":echo sadr burst"
    tm send-keys -t "$S" Enter
    if wait_for "$S" '^ sadr burst' 3 && ! screen "$S" | grep -qE 'is not bound|turn-left|reverse'; then
        pass "two command lines in one burst, a pager opening between them: both run, no key leaks"
    else fail "two command lines in one burst, a pager opening between them" "$(screen "$S")"; fi
    tm send-keys -t "$S" q
    wait_file "$T/$S/rc" 5
else fail "console: the dashboard did not open at 80x24" "$(screen "$S")"; fi
tm kill-session -t "$S" 2>/dev/null

S=$S_saved
