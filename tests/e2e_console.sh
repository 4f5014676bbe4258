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
        if ! wait_for "$S" 'PgUp/PgDn scroll' 3; then fail "overlay '$overlay' did not open" "$(screen "$S")"; continue; fi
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

# ---- views that stay, and show what is applied (issue 13 section 3) ------------------------
# headless: `help` keeps its second column aligned when a usage is longer than the column
helpcols=$("$BIN" --headless - <<<'help' 2>/dev/null | grep -E '^  +(drive torque on the core|hold, free or push|run a gait|list the commands)' |
    awk '{ match($0, /[^ ]/); print RSTART }' | sort -u | tr '\n' ' ')
if [ "$helpcols" = "38 " ]; then pass "help: long usages stand on their own line, every help text starts in column 38"
else fail "help: long usages stand on their own line, the help text aligned (columns: $helpcols)" "$("$BIN" --headless - <<<'help' 2>&1 | head -30)"; fi

for size in 80x24 120x40; do
    S="views$size"
    start "$S" "${size%x*}" "${size#*x}"
    if ! wait_for "$S" 'numbers' 10; then fail "views $size: the dashboard did not open" "$(screen "$S")"; continue; fi
    typeline 'model tubes'
    wait_for "$S" 'tubes/' 3
    # the floor path stays in view while each kind of gait runs
    for g in W a S; do
        tm send-keys -t "$S" "$g"
        if wait_for "$S" '─ gait' 3 && wait_for "$S" 'floor, from above' 1; then
            pass "views $size: the floor path stays in view while the gait of key $g runs"
        else fail "views $size: the floor path stays in view while the gait of key $g runs" "$(screen "$S")"; fi
        tm send-keys -t "$S" BSpace
        typeline 'reset'
    done
    # the cross-section names its gates and ports
    if [ "$size" = 120x40 ]; then
        xs=$(screen "$S" | sed -n 2,20p | cut -c1-110)
        miss=""
        for l in G1 G2 G3 G4 P1 P2 P3 P4; do printf '%s\n' "$xs" | grep -q "$l" || miss="$miss $l"; done
        if [ -z "$miss" ] && screen "$S" | grep -qE '│G1 (I|II|III) G2 (I|II|III) G3 (I|II|III) G4 (I|II|III) '; then
            pass "views $size: G1-G4 and P1-P4 labelled on the cross-section; the gate line names each gate"
        else fail "views $size: labels on the cross-section (missing:$miss)" "$(screen "$S")"; fi
    else
        if screen "$S" | grep -qE '│G1-4 (I|II|III) ' && screen "$S" | grep -qE '│P1-4 [OSIT] [OSIT] [OSIT] [OSIT]'; then
            pass "views $size: the gate and port lines say which is which (G1-4, P1-4)"
        else fail "views $size: the gate and port lines say which is which" "$(screen "$S")"; fi
    fi
    # Tab cycles the layout, and the choice holds through reset all and a new gait
    tm send-keys -t "$S" Tab
    if wait_for "$S" 'layout numbers' 3; then
        typeline 'reset all'
        typeline 'model tubes'
        tm send-keys -t "$S" W
        if wait_for "$S" 'forward: [0-9]+ cycle' 3 || true; then :; fi
        if wait_for "$S" '─ numbers' 3 && wait_for "$S" 'floor, from above' 1; then
            pass "views $size: Tab picks layout numbers; it holds through reset all and a gait (numbers and path shown)"
        else fail "views $size: Tab's layout holds through reset all and a gait" "$(screen "$S")"; fi
        tm send-keys -t "$S" BSpace
        typeline 'layout auto'
    else fail "views $size: Tab cycles the layout" "$(screen "$S")"; fi
    typeline 'messages clear'
    # reverse: the gait panel shows the valves as set, the Table 2.2 row mirrored as applied,
    # the state's name mirrored (P4 -> P3), its exit (the ring it waits on) and the cycles; the
    # speed hold pulses the pushing port P4 (I, or O while it coasts), so either is as set
    typeline 'reset'
    typeline 'speed 0.25'
    tm send-keys -t "$S" S
    if wait_for "$S" '>Step 3: MM alpha \(mode a\)' 8; then
        typeline 'pause on'
        typeline 'gate'
        wait_for "$S" '^ G1 [IV]+  G2' 3
        scr=$(screen "$S")
        set_line=$(printf '%s\n' "$scr" | grep -oE 'set G [IV]+ [IV]+ [IV]+ [IV]+ P [OSIT] [OSIT] [OSIT] [OSIT]' | head -1)
        # what `gate` reads back from the model, in the panel's form (the governor may pulse
        # the pushing ports off: the panel shows what is set, whatever it is)
        model_line=$(printf '%s\n' "$scr" | grep -E '^ G1 [IV]+  G2' | tail -1 |
            sed -E 's/^ G1 ([IV]+)  G2 ([IV]+)  G3 ([IV]+)  G4 ([IV]+)  P1 ([OSIT]) .* P2 ([OSIT]) .* P3 ([OSIT]) .* P4 ([OSIT]) .*/set G \1 \2 \3 \4 P \5 \6 \7 \8/')
        if printf '%s\n' "$scr" | grep -q '>Step 3: MM alpha (mode a)' && [ -n "$set_line" ] && [ "$set_line" = "$model_line" ] &&
           printf '%s\n' "$set_line" | grep -qE '^set G I I II II P O O [SO] [IO]$' &&
           printf '%s\n' "$scr" | grep -qE 'until P3 lights' && printf '%s\n' "$scr" | grep -qE 'waits P3=[01]' &&
           printf '%s\n' "$scr" | grep -qE 'reverse: [0-9]+ cycles? done'; then
            pass "views $size: reverse in mode a: the valves as set (as 'gate' reads them: $set_line), its exit (P3, mirrored), cycles"
        else fail "views $size: reverse in mode a: valves as set, exit and cycles (set line: '$set_line', model: '$model_line')" "$scr"; fi
        if [ "$size" = 120x40 ]; then
            if printf '%s\n' "$scr" | grep -qE '│a G I I II II P O O S I MM'; then
                pass "views $size: Table 2.2 mirrored for reverse: row a reads as the valves are set"
            else fail "views $size: Table 2.2 mirrored for reverse" "$scr"; fi
        fi
        typeline 'pause off'
    else fail "views $size: reverse did not reach mode a" "$(screen "$S")"; fi
    tm send-keys -t "$S" BSpace
    typeline 'speed 1'
    # units: angles in degrees, wrapped, with whole turns
    typeline 'model analytic'
    typeline 'pause on'
    typeline 'state theta 10'
    if wait_for "$S" 'theta +-147\.04 deg \+2 rev' 3; then pass "views $size: theta = 10 rad reads -147.04 deg +2 rev"
    else fail "views $size: theta = 10 rad reads -147.04 deg +2 rev" "$(screen "$S")"; fi
    # plots with two units get an axis each; three are normalised and say so
    typeline 'plot v tau'
    if wait_for "$S" '│ +m/s .* N m │' 3; then pass "views $size: plot v tau: an axis per unit (m/s left, N m right)"
    else fail "views $size: plot v tau: an axis per unit" "$(screen "$S")"; fi
    typeline 'plot v tau energy'
    if wait_for "$S" 'plot, normalised' 3; then pass "views $size: plot of three units says it is normalised"
    else fail "views $size: plot of three units says it is normalised" "$(screen "$S")"; fi
    typeline 'plot phi gamma'
    if wait_for "$S" 'phi \[deg\]' 3; then pass "views $size: angles plot in degrees"
    else fail "views $size: angles plot in degrees" "$(screen "$S")"; fi
    # text wraps at blanks in the message area and in the pager
    typeline 'messages clear'
    typeline "echo $(seq -f 'word%02g' 1 24 | tr '\n' ' ')"
    if wait_for "$S" 'word24' 3 && [ "$(screen "$S" | grep -oE 'word[0-9]{2}' | sort -u | wc -l)" -eq 24 ]; then
        pass "views $size: a long message wraps at blanks (no word cut)"
    else fail "views $size: a long message wraps at blanks (no word cut)" "$(screen "$S")"; fi
    typeline 'gait explain forward'
    if wait_for "$S" 'PgUp/PgDn scroll' 3 && screen "$S" | grep -qE '(X = alpha\)|^││ +alpha\))' &&
       screen "$S" | grep -q 'Step 6: go back to Step 2'; then
        pass "views $size: gait explain forward: the pager wraps its long lines"
    else fail "views $size: gait explain forward: the pager wraps its long lines" "$(screen "$S")"; fi
    tm send-keys -t "$S" Escape
    tm send-keys -t "$S" q
    wait_file "$T/$S/rc" 5
    tm kill-session -t "$S" 2>/dev/null
done

# ---- the first screen, plays that say how they went, feedback (issue 13 sections 1, 2, 5) ----
S=feedback
start "$S" 80 24
if wait_for "$S" 'numbers' 10; then
    # the first screen says in one line what to press to drive: the gait keys
    if screen "$S" | tail -1 | grep -q 'W/S gait  a/d turn  Bksp stop' && screen "$S" | grep -q 'drive with the gaits: W forward'; then
        pass "first screen (80x24): one line says what to press to drive, the gait keys first"
    else fail "first screen (80x24): one line says what to press to drive, the gait keys first" "$(screen "$S")"; fi
    typeline 'model tubes'
    wait_for "$S" 'tubes/' 3
    # every key that changes the drive, a gait or the model says so in one line
    for kv in 'W|W: gait forward' 'Up|Up: torque -1' 'Space|Space: torque off' 'BSpace|Backspace: gait stop' \
              '1|1: model analytic' 'r|r: reset' '3|3: model tubes'; do
        k=${kv%%|*}; want=${kv#*|}
        tm send-keys -t "$S" "$k"
        if wait_for "$S" "^ $want *\$" 3; then pass "key $k says what it did: '$want'"
        else fail "key $k says what it did: '$want'" "$(screen "$S")"; fi
    done
    # a mistyped name of any kind gets a suggestion
    typeline 'set zeat 1'
    if wait_for "$S" "did you mean: zeta" 3; then pass "set zeat 1: did you mean zeta"
    else fail "set zeat 1: did you mean zeta" "$(screen "$S")"; fi
    # play's closing line counts the expects that failed
    printf 'model analytic\nrun 0.1\nexpect t < 0\nexpect t > 0\nexpect theta > 1\n' > "$T/fails.rr"
    printf 'model analytic\nrun 0.1\nexpect t > 0\n' > "$T/holds.rr"
    typeline "play $T/fails.rr"
    if wait_for "$S" 'fails.rr: done at t = [0-9.]+ s; 2 expects failed' 5; then pass "play: the closing line counts the expects that failed (2)"
    else fail "play: the closing line counts the expects that failed (2)" "$(screen "$S")"; fi
    typeline "play $T/holds.rr"
    if wait_for "$S" 'holds.rr: done at t = [0-9.]+ s; no expect failed' 5; then pass "play: a play whose expects held says so"
    else fail "play: a play whose expects held says so" "$(screen "$S")"; fi
    # q while recording asks first; another key stays (and a line typed at once still runs)
    typeline "record $T/q.rr"
    wait_for "$S" 'record: writing' 3
    tm send-keys -t "$S" q
    if wait_for "$S" 'quit and close it\? q or y quits' 3; then
        tm send-keys -t "$S" -l ":echo sadr typedq"; tm send-keys -t "$S" Enter
        if wait_for "$S" '^ sadr typedq' 3 && wait_for "$S" 'not quitting: still recording' 1 && [ ! -s "$T/$S/rc" ] &&
           ! screen "$S" | grep -qE 'is not bound|turn-left|reverse'; then
            pass "q while recording asks; a line typed at once cancels it and runs, no key leaks"
        else fail "q while recording asks; a line typed at once cancels it and runs" "$(screen "$S")"; fi
        tm send-keys -t "$S" q
        wait_for "$S" 'quit and close it' 3
        tm send-keys -t "$S" y
        if wait_file "$T/$S/rc" 5 && [ "$(cat "$T/$S/rc")" = 0 ] && grep -q '^# end of the recording' "$T/q.rr"; then
            pass "q then y quits (exit 0) and closes the recording"
        else fail "q then y quits (exit 0) and closes the recording" "rc $(cat "$T/$S/rc" 2>/dev/null); $(tail -3 "$T/q.rr")"; fi
    else fail "q while recording asks before quitting" "$(screen "$S")"; fi
else fail "feedback: the dashboard did not open at 80x24" "$(screen "$S")"; fi
tm kill-session -t "$S" 2>/dev/null

# ---- the edges a new user meets at 80x24 (qa): nothing cut, nothing stale -----------------
S=edges
start "$S" 80 24
if wait_for "$S" 'numbers' 10; then
    typeline 'model tubes'
    wait_for "$S" 'tubes/' 3
    # at rest no number reads as a signed zero (it read 'theta_dot -0.0000 rad/s', 'v -0.0000 m/s')
    signed=""
    for i in $(seq 1 40); do
        scr=$(screen "$S")
        if printf '%s\n' "$scr" | grep -qE -- '-0\.0000 |[XY] -0\.00 |hdg -0\.0'; then signed=$scr; break; fi
        sleep 0.1
    done
    if [ -z "$signed" ]; then
        pass "edges: the ball at rest (4 s of screens): no number reads -0.0000"
    else fail "edges: the ball at rest: no number reads -0.0000" "$signed"; fi
    # a model without gates switched to while a gait runs, paused: the gait stops at once and
    # says so (before: the gait panel and the drive line kept it, gates '?', until the clock ran)
    tm send-keys -t "$S" W
    wait_for "$S" '─ gait' 3
    tm send-keys -t "$S" p
    wait_for "$S" 'PAUSED' 3
    tm send-keys -t "$S" 1
    if wait_for "$S" '^ model analytic: no gates, so gait forward stopped' 3 &&
       wait_gone "$S" '─ gait' 2 && ! screen "$S" | tail -1 | grep -q 'gait forward'; then
        pass "edges: model analytic while gait forward runs (paused): it stops at once and says so"
    else fail "edges: model analytic while gait forward runs (paused): it stops at once and says so" "$(screen "$S")"; fi
    # the status line at 80 columns: the time and PAUSED whole, the figures beside them whole
    if screen "$S" | head -1 | grep -qE '^ rollroller  analytic/consistent  t [0-9.]+ s  x1( \(RTF [0-9.]+\)(  step [0-9.]+ us(  [0-9]+ fps(  draw [0-9.]+%)?)?)?)? +PAUSED *$'; then
        pass "edges: the status line at 80 columns: time and PAUSED whole, no figure cut"
    else fail "edges: the status line at 80 columns: time and PAUSED whole, no figure cut" "$(screen "$S" | head -1)"; fi
    # a lesson playing from a long path, paused: the time stays in view (PLAY and its path covered
    # it), and running past t = 10 s the figures beside it stay whole (it read '33 fp')
    mkdir -p "$T/a/folder/with/a/long/path/of/lessons"
    printf 'model analytic\npause on\nrun 0.5\n' > "$T/a/folder/with/a/long/path/of/lessons/lesson1.rr"
    typeline "play $T/a/folder/with/a/long/path/of/lessons/lesson1.rr"
    if wait_for "$S" 'PLAY lesson1\.rr' 3 && screen "$S" | head -1 | grep -qE '^ rollroller  analytic/consistent  t [0-9.]+ s .*PAUSED  PLAY lesson1\.rr *$'; then
        pass "edges: a lesson playing from a long path at 80 columns: the status line keeps the time, names the file"
    else fail "edges: a lesson playing from a long path at 80 columns: the status line keeps the time" "$(screen "$S" | head -1)"; fi
    tm send-keys -t "$S" Escape
    typeline 'speed 64'
    typeline 'pause off'
    wait_t_above "$S" 12 0 5
    if screen "$S" | head -1 | grep -qE '^ rollroller  analytic/consistent  t [0-9.]+ s  x64( \(RTF [0-9.]+\)(  step [0-9.]+ us(  [0-9]+ fps(  draw [0-9.]+%)?)?)?)? *$'; then
        pass "edges: the status line past t = 10 s at 80 columns: no figure cut"
    else fail "edges: the status line past t = 10 s at 80 columns: no figure cut" "$(screen "$S" | head -1)"; fi
    typeline 'pause on'
    typeline 'speed 1'
    typeline 'reset'
    # the floor panel's heading wrapped to (-180, 180] as every wound-up angle (it read 'hdg +253.')
    typeline 'state theta_dot -8'
    typeline 'turner hold left'
    typeline 'pause when t >= 5'
    typeline 'speed 8'
    typeline 'pause off'
    wait_for "$S" 'pause when t >= 5: true' 10
    hdg=$(screen "$S" | sed -n 's/.*X [-+][0-9.]* Y [-+][0-9.]*  *m\{0,1\}  *hdg \([-+][0-9.]*\).*/\1/p' | head -1)
    typeline 'pause when off'
    typeline 'speed 1'
    if [ -n "$hdg" ] && awk -v h="$hdg" 'BEGIN { exit !(h > -180 && h <= 180) }' &&
       screen "$S" | grep -qE 'hdg [-+][0-9]+\.[0-9]( |│)'; then
        pass "edges: the floor panel's heading wraps to (-180, 180] (253 deg reads $hdg), whole"
    else fail "edges: the floor panel's heading wraps to (-180, 180], whole (read '$hdg')" "$(screen "$S")"; fi
    # the drive line keeps its key hints whole; a gait without a speed set point says none
    typeline 'model tubes'
    typeline 'reset'
    tm send-keys -t "$S" W
    if wait_for "$S" 'full push \(no speed set point\)   \[ \] \{ \} *$' 3; then
        pass "edges: the drive line at 80 columns: its key hints whole"
    else fail "edges: the drive line at 80 columns: its key hints whole" "$(screen "$S" | tail -1)"; fi
    tm send-keys -t "$S" BSpace
    if wait_for "$S" 'gait stop *$' 3 && ! screen "$S" | tail -1 | grep -q 'stop, full push'; then
        pass "edges: the drive line of gait stop names no speed set point"
    else fail "edges: the drive line of gait stop names no speed set point" "$(screen "$S" | tail -1)"; fi
    # a set that leaves the robot inconsistent mid-gait: the pause says the way on (it said
    # 'reset', which keeps the robot, so p paused again at once)
    typeline 'pause off'
    typeline 'set R 0.3'
    if wait_for "$S" 'paused after the error: set the parameters it names, then p \(reset keeps the' 3; then
        pass "edges: a robot left inconsistent mid-gait: the pause says to set its parameters (reset keeps it)"
    else fail "edges: a robot left inconsistent mid-gait: the pause says to set its parameters" "$(screen "$S")"; fi
    typeline 'set R 0.36'
    # the pager: a deep line goes on under its text; its footer whole; a long title cut at a word
    typeline 'help'
    if wait_for "$S" 'PgUp/PgDn scroll' 3 && screen "$S" | grep -qE '^..  {30,}fed the same drive' &&
       screen "$S" | grep -qE 'of [0-9]+ .*other keys? closes? *│'; then
        pass "edges: help in the pager at 80x24: a deep line wraps under its column, the footer whole"
    else fail "edges: help in the pager at 80x24: a deep line wraps under its column, the footer whole" "$(screen "$S")"; fi
    tm send-keys -t "$S" Escape
    tm send-keys -t "$S" '?'
    if wait_for "$S" 'PgUp/PgDn scroll' 3 && screen "$S" | grep -qE '─ keys \(bind KEY .* \.\.\. ─'; then
        pass "edges: the key list's long title is cut at a word and says so"
    else fail "edges: the key list's long title is cut at a word and says so" "$(screen "$S" | head -3)"; fi
    tm send-keys -t "$S" Escape
    # a completion listing longer than the message area: its first rows and how many more (at
    # 80x24 'set <Tab><Tab>' showed only its last rows, from floor_k on)
    typeline 'messages clear'
    tm send-keys -t "$S" ':'; tm send-keys -t "$S" -l 'set '; tm send-keys -t "$S" Tab Tab
    if wait_for "$S" '^ Ic  Is  Ms  R  arm_substep' 3 && wait_for "$S" '^ \.\.\. and [0-9]+ more: type a letter or two, then Tab' 1; then
        pass "edges: set <Tab><Tab> at 80x24: the listing's first rows, and how many more"
    else fail "edges: set <Tab><Tab> at 80x24: the listing's first rows, and how many more" "$(screen "$S")"; fi
    tm send-keys -t "$S" C-u Escape
    # too small: both lines centred, and back at 80x24 the dashboard again
    tm resize-window -t "$S" -x 60 -y 20
    if wait_for "$S" '^    terminal too small: 60x20; the dashboard needs 80x24' 3 && wait_for "$S" '^               enlarge it, or press q to quit' 1; then
        tm resize-window -t "$S" -x 80 -y 24
        if wait_for "$S" '─ cross-section' 3; then pass "edges: 60x20 says 'terminal too small' centred, 80x24 brings the dashboard back"
        else fail "edges: back at 80x24 the dashboard returns" "$(screen "$S")"; fi
    else fail "edges: 60x20 says 'terminal too small', centred" "$(screen "$S")"; fi
    tm send-keys -t "$S" q
    wait_file "$T/$S/rc" 5
else fail "edges: the dashboard did not open at 80x24" "$(screen "$S")"; fi
tm kill-session -t "$S" 2>/dev/null

S=$S_saved
