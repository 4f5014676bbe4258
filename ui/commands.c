#include "commands.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmdline.h"
#include "tubenet.h"
#include "keys.h"
#include "messages.h"
#include "record.h"

static void keys_overlay(Ui *ui)
{
    ui_pager_open(ui, "keys (bind KEY COMMAND changes them; terminals send no key-up: commands latch)");
    char line[400], names[64];
    /* one line per command, all its keys together */
    for (int i = 0; i < ui->keys.n; i++) {
        const KeyBinding *b = &ui->keys.b[i];
        bool seen = false;
        for (int j = 0; j < i; j++)
            seen |= strcmp(ui->keys.b[j].command, b->command) == 0;
        if (seen)
            continue;
        char all[96] = "";
        for (int j = i; j < ui->keys.n; j++) {
            if (strcmp(ui->keys.b[j].command, b->command) != 0)
                continue;
            keys_name(ui->keys.b[j].key, names, sizeof names);
            size_t len = strlen(all);
            snprintf(all + len, sizeof all - len, "%s%s", len ? " " : "", names);
        }
        snprintf(line, sizeof line, "%-12s %-22s %s", all, b->command, b->what);
        ui_pager_add(ui, line);
    }
    bool header = false;
    for (const KeyDefault *d = keys_defaults; d->keys; d++) {
        if (keys_default_active(d))
            continue;
        if (!header) {
            ui_pager_add(ui, "");
            ui_pager_add(ui, "waiting for their commands (they switch on when the command exists):");
            header = true;
        }
        snprintf(line, sizeof line, "%-12s %-22s %s", d->keys, d->command, d->what);
        ui_pager_add(ui, line);
    }
}

static CmdStatus ui_cmd_speed(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    if (argc == 1) {
        ui_messagef(ui, OUT_INFO, "speed %g (simulated seconds per wall second)", ui->speed);
        return CMD_OK;
    }
    double v = ui->speed;
    if (strcmp(argv[1], "up") == 0)
        v *= 2.0;
    else if (strcmp(argv[1], "down") == 0)
        v /= 2.0;
    else if (cmd_number(ctx, "speed", argv[1], &v) != 0)
        return CMD_BAD_INPUT;
    if (!(v >= UI_SPEED_MIN * 0.999 && v <= UI_SPEED_MAX * 1.001))
        return cmd_fail(ctx, "speed %g: the time scale must be in [1/64, 64]", v);
    ui->speed = fmin(fmax(v, UI_SPEED_MIN), UI_SPEED_MAX);
    return CMD_OK;
}

static CmdStatus ui_cmd_pause(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    if (argc >= 2 && strcmp(argv[1], "when") == 0)
        return cmd_pause_when(ctx, argc, argv);
    if (argc > 2)
        return cmd_fail(ctx, "usage: pause [on|off] | pause when EXPR | pause when off");
    if (argc == 1)
        ui->paused = !ui->paused;
    else if (strcmp(argv[1], "on") == 0)
        ui->paused = true;
    else if (strcmp(argv[1], "off") == 0)
        ui->paused = false;
    else
        return cmd_fail(ctx, "usage: pause [on|off]");
    ui->owed_s = 0.0;
    return CMD_OK;
}

static CmdStatus ui_cmd_step(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    if (argc >= 2 && strcmp(argv[1], "gait") == 0) {
        /* the clock runs to the next state change, then the loop pauses (watch.last).  The main
         * interpreter waits for it (a lesson's next line comes after the change); a line typed while
         * a macro plays only arms it */
        CmdStatus st;
        if (ctx->interp == &ui->in) {
            st = cmd_step_gait(ctx, argc, argv);
        } else {
            st = follow_arm_gait(&ui->follow, ctx->sim, ctx->err, sizeof ctx->err) == 0 ? CMD_OK : CMD_BAD_INPUT;
        }
        /* a lesson playing waits while paused: the student reads, then p (or g) goes on */
        bool lesson_waits = ctx->interp == &ui->in && ui->playing && ui->paused;
        if (st != CMD_BAD_INPUT && !lesson_waits) {
            ui->paused = false;
            ui->step_req = 0;
        }
        return st;
    }
    long n;
    if (cmd_step_count(ctx, argc, argv, &n) != 0)
        return CMD_BAD_INPUT;
    ui->paused = true;
    ui->owed_s = 0.0;
    ui->step_req += n;
    return CMD_OK;
}

static CmdStatus ui_cmd_bind(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    int key;
    if (keys_parse_name(argv[1], &key) != 0)
        return cmd_fail(ctx, "bind: '%s' is not a key name (a character, ^X, Up, Down, Left, Right, Space, "
                             "Tab, Enter, Esc, Backspace, Del, Ins, Home, End, PgUp, PgDn, F1..F12)",
                        argv[1]);
    if (key == 26)
        return cmd_fail(ctx, "bind: ^Z suspends the dashboard to the shell (fg resumes it); it cannot be bound");
    if (argc == 2) {
        const KeyBinding *b = keys_lookup(&ui->keys, key);
        ui_messagef(ui, OUT_INFO, "%s: %s", argv[1], b ? b->command : "(not bound)");
        return CMD_OK;
    }
    char command[KEY_CMD_LEN * 2] = "";
    for (int i = 2; i < argc; i++) {
        size_t len = strlen(command);
        snprintf(command + len, sizeof command - len, "%s%s", i > 2 ? " " : "", argv[i]);
    }
    if (strcmp(command, "-") == 0 || strcmp(command, "none") == 0)
        command[0] = '\0';
    if (command[0]) {
        char copy[sizeof command], *words[SCRIPT_MAX_WORDS], why[512];
        snprintf(copy, sizeof copy, "%s", command);
        int n = script_split(copy, words, SCRIPT_MAX_WORDS, why, sizeof why);
        if (n < 0)
            return cmd_fail(ctx, "bind: %s", why);
        if (n > 0 && !interp_find_macro(&ui->in, words[0]) && !cmd_find(words[0], why, sizeof why))
            return cmd_fail(ctx, "bind: %s", why);
    }
    if (keys_bind(&ui->keys, key, command, "", ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    ui_messagef(ui, OUT_INFO, command[0] ? "%s runs: %s" : "%s: unbound%s", argv[1], command);
    return CMD_OK;
}

static CmdStatus ui_cmd_keys(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    (void)argv;
    keys_overlay(ctx->ui_user);
    return CMD_OK;
}

static CmdStatus ui_cmd_record(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    if (strcmp(argv[1], "stop") == 0) {
        if (!ui->rec)
            return cmd_fail(ctx, "record stop: nothing is being recorded");
        rec_stop(ui, true);
        return CMD_OK;
    }
    if (ui->playing)
        return cmd_fail(ctx, "record: a macro is playing; stop it first (Esc)");
    if (ui->rec)
        return cmd_fail(ctx, "record: already recording to %s ('record stop' first)", ui->rec_path);
    bool force = argc == 3 && strcmp(argv[2], "force") == 0;
    if (argc == 3 && !force)
        return cmd_fail(ctx, "usage: record FILE [force] | record stop");
    if (rec_start(ui, argv[1], force, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    ui_messagef(ui, OUT_INFO, "record: writing what you type and key to %s ('record stop' ends it)", argv[1]);
    return CMD_OK;
}

static CmdStatus ui_cmd_plot(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    if (argc == 1 || (argc == 2 && strcmp(argv[1], "next") == 0)) {
        static int set;
        if (argc == 2)
            set++;
        ui_plot_default(ui, set);
        return CMD_OK;
    }
    if (argc - 1 > UI_PLOT_MAX)
        return cmd_fail(ctx, "plot: at most %d series", UI_PLOT_MAX);
    int cols[UI_PLOT_MAX];
    for (int i = 1; i < argc; i++) {
        cols[i - 1] = telemetry_find(argv[i]);
        if (cols[i - 1] < 0)
            return cmd_fail(ctx, "plot: unknown telemetry column '%s' (see 'columns')", argv[i]);
    }
    memcpy(ui->plot_cols, cols, sizeof cols);
    ui->nplot = argc - 1;
    return CMD_OK;
}

static CmdStatus ui_cmd_cmdline(CmdCtx *ctx, int argc, char **argv)
{
    (void)ctx;
    char text[1024] = "";
    for (int i = 1; i < argc; i++) {
        size_t len = strlen(text);
        snprintf(text + len, sizeof text - len, "%s%s", i > 1 ? " " : "", argv[i]);
    }
    if (argc > 1)
        strncat(text, " ", sizeof text - strlen(text) - 1);
    cmdline_open(text);
    return CMD_OK;
}

static CmdStatus ui_cmd_redraw(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    (void)argv;
    Ui *ui = ctx->ui_user;
    ui->redraw_all = true;
    return CMD_OK;
}

const char *const ui_layout_names[] = {"auto", "numbers", "gait", NULL};

static CmdStatus ui_cmd_layout(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    static const char *const what[] = {
        "numbers and the floor path; while a gait runs, the gait and the path",
        "numbers and the floor path; the gait when there is room",
        "numbers and the gait; the floor path when there is room",
    };
    if (argc == 2) {
        int k = -1;
        if (strcmp(argv[1], "next") == 0)
            k = ((int)ui->layout + 1) % UI_LAYOUT_N;
        for (int i = 0; ui_layout_names[i] && k < 0; i++)
            if (strcmp(argv[1], ui_layout_names[i]) == 0)
                k = i;
        if (k < 0)
            return cmd_fail(ctx, "layout: '%s' is not a layout (auto, numbers, gait, next)", argv[1]);
        ui->layout = (UiLayout)k;
    }
    ui_messagef(ui, OUT_INFO, "layout %s: %s (Tab: next)", ui_layout_names[ui->layout], what[ui->layout]);
    return CMD_OK;
}

static CmdStatus ui_cmd_messages(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    if (argc == 1 || strcmp(argv[1], "older") == 0)
        ui_messages_scroll(ui, 1);
    else if (strcmp(argv[1], "newer") == 0)
        ui_messages_scroll(ui, -1);
    else if (strcmp(argv[1], "clear") == 0)
        ui_messages_clear(ui);
    else
        return cmd_fail(ctx, "usage: messages [older|newer|clear]");
    return CMD_OK;
}

/* The telemetry column that holds gate Gk's function ("gk") or port Pk's mode ("pkm"). */
static int find_state_col(const char *kind, const char *id)
{
    if ((id[0] != 'G' && id[0] != 'g' && id[0] != 'P' && id[0] != 'p') || id[1] < '1' || id[1] > '9' || id[2])
        return -1;
    char name[8];
    snprintf(name, sizeof name, kind[0] == 'g' ? "g%c" : "p%cm", id[1]);
    return telemetry_find(name);
}

static CmdStatus ui_cmd_cycle(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    if (argc != 3 || (strcmp(argv[1], "gate") != 0 && strcmp(argv[1], "port") != 0))
        return cmd_fail(ctx, "usage: cycle gate G1..G4 | cycle port P1..P4");
    bool gate = argv[1][0] == 'g';
    int n = gate ? 3 : 4;
    int col = find_state_col(argv[1], argv[2]);
    int cur = 0;
    if (col >= 0) {
        TmSample s;
        sim_sample(&ui->sim, &s);
        /* gates are exported as 1..3 (I..III), ports as 0..3 (O S I T) */
        cur = (int)lround(s.v[col]) - (gate ? 1 : 0);
    }
    int next = ((cur + 1) % n + n) % n;
    char *args[3] = {argv[1], argv[2], (char *)(gate ? tn_gate_fn_name(TN_GATE_I + next) : tn_port_mode_name(TN_PORT_O + next))};
    if (ui->rec)
        rec_gap(ui);
    CmdStatus cs = cmd_dispatch(ctx, 3, args);
    if (cs == CMD_OK) {
        char line[128];
        snprintf(line, sizeof line, "%s %s %s", args[0], args[1], args[2]);
        ui_message(ui, OUT_INFO, line);
        if (ui->rec) /* recorded as what it did: a replay has no "next" */
            rec_write(ui, line);
    }
    return cs;
}

void ui_plot_default(Ui *ui, int set)
{
    static const char *const sets[][UI_PLOT_MAX] = {
        {"theta_dot", "gamma_dot", NULL},
        {"v", "tau", NULL},
        {"phi", "gamma", NULL},
        {"energy", "power", NULL},
        {"heading", "lean", NULL},
    };
    int nsets = (int)(sizeof sets / sizeof sets[0]);
    for (int k = 0; k < nsets; k++) {
        const char *const *row = sets[(set + k) % nsets];
        int n = 0, cols[UI_PLOT_MAX];
        for (int i = 0; i < UI_PLOT_MAX && row[i]; i++) {
            int c = telemetry_find(row[i]);
            if (c >= 0)
                cols[n++] = c;
        }
        if (n) {
            memcpy(ui->plot_cols, cols, sizeof cols);
            ui->nplot = n;
            return;
        }
    }
}

static CmdStatus ui_cmd_play(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    Ui *ui = ctx->ui_user;
    const char *path = argv[1];
    if (strcmp(path, "stop") == 0) {
        if (!ui->playing && !interp_busy(&ui->in)) {
            ui_message(ui, OUT_INFO, "play stop: no macro is playing");
            return CMD_OK;
        }
        if (ui->playing)
        {
            char tally[64];
            ui_play_tally(ui, tally, sizeof tally);
            ui_messagef(ui, OUT_INFO, "play %s: stopped at t = %.6g s%s", ui->play_file, ui->sim.t, tally);
        }
        else
            ui_message(ui, OUT_INFO, "stopped");
        interp_abort(&ui->in);
        ui->playing = false;
        ui->follow.gait_armed = false; /* a `step gait` it was waiting in is over too */
        return CMD_OK;
    }
    if (ctx->interp != &ui->in)
        return cmd_fail(ctx, "play: a macro is already playing (Esc or 'play stop' stops it)");
    if (ui->rec)
        return cmd_fail(ctx, "play: not while recording ('record stop' first): the recording holds typed and keyed "
                              "commands only");
    if (interp_load_file(ctx->interp, path) != 0)
        return cmd_fail(ctx, "%s", ctx->interp->err);
    ui->playing = true;
    ui->play_expects0 = ui->in.expect_failures;
    ui->paused = false; /* a demo run starts the clock */
    snprintf(ui->play_file, sizeof ui->play_file, "%s", path);
    ui_messagef(ui, OUT_INFO, "play %s: from t = %.6g s (Esc stops it, p pauses)", path, ui->sim.t);
    return CMD_OK;
}

static const struct {
    const char *name;
    CmdFn fn;
} ui_commands[] = {
    {"play", ui_cmd_play},       {"record", ui_cmd_record},     {"speed", ui_cmd_speed},
    {"pause", ui_cmd_pause},     {"step", ui_cmd_step},         {"bind", ui_cmd_bind},
    {"keys", ui_cmd_keys},       {"plot", ui_cmd_plot},         {"cmdline", ui_cmd_cmdline},
    {"cycle", ui_cmd_cycle},     {"messages", ui_cmd_messages}, {"redraw", ui_cmd_redraw},
    {"layout", ui_cmd_layout},
};

int ui_commands_register(char *err, size_t errsz)
{
    for (size_t i = 0; i < sizeof ui_commands / sizeof ui_commands[0]; i++)
        if (cmd_register(ui_commands[i].name, ui_commands[i].fn) != 0) {
            snprintf(err, errsz, "the command table has no row '%s' for the dashboard", ui_commands[i].name);
            return -1;
        }
    return 0;
}
