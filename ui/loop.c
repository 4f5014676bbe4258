#include "loop.h"

#include <curses.h>
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>
#include <unistd.h>

#include "cmdline.h"
#include "dash.h"
#include "expr.h"
#include "keys.h"
#include "term.h"
#include "ui.h"

#define OWED_MAX_WALL_S 0.1   /* real time owed beyond this is dropped: the RTF then shows < 1 */
#define PHYSICS_BUDGET_S 0.02 /* wall time one loop pass may spend stepping */

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- message area and pager ----------------------------------------------------------- */

static void msg_push(Ui *ui, OutKind kind, const char *text, size_t n)
{
    int at = (ui->msg_head + ui->msg_count) % UI_MSG_CAP;
    if (ui->msg_count == UI_MSG_CAP)
        ui->msg_head = (ui->msg_head + 1) % UI_MSG_CAP;
    else
        ui->msg_count++;
    if (n >= UI_MSG_LEN)
        n = UI_MSG_LEN - 1;
    ui->msgs[at].kind = kind;
    memcpy(ui->msgs[at].text, text, n);
    ui->msgs[at].text[n] = '\0';
    /* tabs would break the layout */
    for (char *p = ui->msgs[at].text; *p; p++)
        if (*p == '\t')
            *p = ' ';
    ui->msg_scroll = 0;
}

void ui_message(Ui *ui, OutKind kind, const char *text)
{
    const char *p = text;
    for (;;) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        msg_push(ui, kind, p, n);
        if (ui->capturing) {
            char line[UI_MSG_LEN];
            snprintf(line, sizeof line, "%.*s", (int)(n < sizeof line ? n : sizeof line - 1), p);
            ui_pager_add(ui, line);
            ui->capture_lines++;
        }
        if (!nl)
            break;
        p = nl + 1;
    }
}

void ui_messagef(Ui *ui, OutKind kind, const char *fmt, ...)
{
    char buf[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    ui_message(ui, kind, buf);
}

static void pager_clear(UiPager *pg)
{
    for (int i = 0; i < pg->n; i++)
        free(pg->lines[i]);
    pg->n = 0;
    pg->top = 0;
}

void ui_pager_open(Ui *ui, const char *title)
{
    pager_clear(&ui->pager);
    snprintf(ui->pager.title, sizeof ui->pager.title, "%s", title);
    ui->pager.open = true;
}

void ui_pager_add(Ui *ui, const char *line)
{
    UiPager *pg = &ui->pager;
    if (pg->n == pg->cap) {
        int cap = pg->cap ? pg->cap * 2 : 64;
        if (cap > 100000)
            return;
        char **lines = realloc(pg->lines, sizeof *lines * (size_t)cap);
        if (!lines)
            return;
        pg->lines = lines;
        pg->cap = cap;
    }
    char *copy = strdup(line);
    if (copy)
        pg->lines[pg->n++] = copy;
}

void ui_pager_close(Ui *ui)
{
    pager_clear(&ui->pager);
    ui->pager.open = false;
}

static void ui_print(void *user, OutKind kind, const char *text)
{
    ui_message(user, kind, text);
}

/* ---- recording ------------------------------------------------------------------------- */

/* Time since the last recorded line, as a `run` of whole physics steps: replayed, it takes the
 * same steps, so the replay ends in the same state. */
static void rec_gap(Ui *ui)
{
    long gap = ui->steps_total - ui->rec_step;
    if (gap > 0)
        fprintf(ui->rec, "run %.17g\n", (double)gap * ui->sim.cfg.dt);
    ui->rec_step = ui->steps_total;
}

static void rec_write(Ui *ui, const char *line)
{
    fprintf(ui->rec, "%s\n", line);
    fflush(ui->rec);
}

/* The robot, the settings and the model as macro lines that set them from `reset all`. */
static void write_setup(const Sim *sim, FILE *fp)
{
    Robot def = robot_default();
    /* shrink the tube before the shell, grow the shell before the tube: every step stays valid */
    bool shrink = sim->robot.R < def.R;
    static const char *const order_grow[] = {"R", "Ms", "mc", "r", "rc", "Is", "Ic", "mt", "zeta", "g", NULL};
    static const char *const order_shrink[] = {"r", "rc", "R", "Ms", "mc", "Is", "Ic", "mt", "zeta", "g", NULL};
    const char *const *order = shrink ? order_shrink : order_grow;
    for (int i = 0; order[i]; i++) {
        const RobotParam *p = robot_param_find(order[i]);
        if (!p)
            continue;
        double v = robot_get(&sim->robot, p), d = robot_get(&def, p);
        bool explicit_set = p->set_flag && *(const bool *)((const char *)&sim->robot + (p->set_flag - 1));
        if (p->set_flag ? explicit_set : v != d)
            fprintf(fp, "set %s %.17g\n", p->name, v);
    }
    /* the other robot parameters */
    for (const RobotParam *p = robot_params; p->name; p++) {
        bool listed = false;
        for (int i = 0; order[i]; i++)
            listed |= strcmp(order[i], p->name) == 0;
        if (!listed && robot_get(&sim->robot, p) != robot_get(&def, p))
            fprintf(fp, "set %s %.17g\n", p->name, robot_get(&sim->robot, p));
    }
    /* every setting, as `set` reads it back */
    for (int i = 0; sim_setting_names[i]; i++) {
        char now_v[64];
        if (sim_get(sim, sim_setting_names[i], now_v, sizeof now_v) == 0)
            fprintf(fp, "set %s %s\n", sim_setting_names[i], now_v);
    }
    if (strcmp(sim->model->name, "analytic") != 0)
        fprintf(fp, "model %s\n", sim->model->name);
}

/* ---- the journal (ui.h): what a recording replays first --------------------------------- */

static void journal_start(Ui *ui)
{
    if (ui->jfp)
        fclose(ui->jfp);
    free(ui->jbuf);
    ui->jbuf = NULL;
    ui->jlen = 0;
    ui->jfp = open_memstream(&ui->jbuf, &ui->jlen);
    if (!ui->jfp)
        return;
    fprintf(ui->jfp, "reset all\n");
    write_setup(&ui->sim, ui->jfp);
    ui->jlast = ui->sim.steps;
}

static void journal_end(Ui *ui)
{
    if (ui->jfp)
        fclose(ui->jfp);
    ui->jfp = NULL;
    free(ui->jbuf);
    ui->jbuf = NULL;
    ui->jlen = 0;
}

/* One word as the macro parser reads it back: quoted if it holds a blank, '#' or a quote. */
static void journal_word(FILE *fp, const char *w)
{
    if (*w && !strpbrk(w, " \t#\"\\")) {
        fputs(w, fp);
        return;
    }
    fputc('"', fp);
    for (; *w; w++) {
        if (*w == '"' || *w == '\\')
            fputc('\\', fp);
        fputc(*w, fp);
    }
    fputc('"', fp);
}

/* CmdCtx.journal: a command changed the simulation. */
static void journal_command(void *user, const char *name, long steps, double dt, int argc, char **argv)
{
    Ui *ui = user;
    if (strcmp(name, "reset") == 0 && argc == 2) { /* reset all: the journal starts again */
        journal_start(ui);
        return;
    }
    if (!ui->jfp)
        return;
    if (steps > ui->jlast)
        fprintf(ui->jfp, "run %.17g\n", (double)(steps - ui->jlast) * dt);
    if (strcmp(name, "config") == 0 || strcmp(name, "preset") == 0) {
        write_setup(&ui->sim, ui->jfp); /* what it did: the file may change */
    } else {
        for (int i = 0; i < argc; i++) {
            if (i)
                fputc(' ', ui->jfp);
            journal_word(ui->jfp, argv[i]);
        }
        fputc('\n', ui->jfp);
    }
    ui->jlast = ui->sim.steps;
    if (ftello(ui->jfp) > UI_JOURNAL_MAX)
        journal_end(ui); /* a recording starts from a snapshot then */
}

static void rec_header(Ui *ui)
{
    const Sim *sim = &ui->sim;
    FILE *fp = ui->rec;
    time_t now = time(NULL);
    char when[64];
    strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", localtime(&now));
    fprintf(fp, "# recorded by the rollroller dashboard on %s (t = %.6g s there)\n", when, sim->t);
    fprintf(fp, "# replay: rollroller --headless FILE, or `play FILE` in the dashboard\n");
    if (ui->jfp && fflush(ui->jfp) == 0) {
        /* the session so far: the simulation is deterministic, so replaying it reaches the
         * state the recording starts from exactly, whatever the model (Box2D's contacts, the
         * gaits, the turner core and the floor path included) */
        fprintf(fp, "# the session before the recording, to reach its state exactly (at 64x in the dashboard):\n");
        fprintf(fp, "speed 64\n");
        fwrite(ui->jbuf, 1, ui->jlen, fp);
        if (sim->steps > ui->jlast)
            fprintf(fp, "run %.17g\n", (double)(sim->steps - ui->jlast) * sim->cfg.dt);
        fprintf(fp, "speed %.17g\n", ui->speed);
    } else {
        fprintf(fp, "# the state the recording started from (a snapshot: the session was too long to replay):\n");
        fprintf(fp, "reset all\n");
        write_setup(sim, fp);
        static const char *const st[] = {"theta", "theta_dot", "gamma", "gamma_dot"};
        for (int i = 0; i < PL_N; i++)
            if (sim->q[i] != 0.0)
                fprintf(fp, "state %s %.17g\n", st[i], sim->q[i]);
        const Drive *d = &sim->drive;
        if (d->kind == DRIVE_CONST && d->value != 0.0)
            fprintf(fp, "torque %.17g\n", d->value);
        else if (d->kind == DRIVE_PULSE && sim->t < d->t_off)
            fprintf(fp, "torque %.17g for %.17g\n", d->value, d->t_off - sim->t);
        else if (d->kind == DRIVE_STEPS)
            fprintf(fp, "# (a torque step sum was running: not reproduced)\n");
        fprintf(fp, "# (the 3D model's floor position and heading start again from here)\n");
    }
    fprintf(fp, "# what was typed and keyed, each after the time that passed before it:\n");
    fflush(fp);
}

static void rec_stop(Ui *ui, bool say)
{
    if (!ui->rec)
        return;
    rec_gap(ui);
    fprintf(ui->rec, "# end of the recording (t = %.6g s in the dashboard)\n", ui->sim.t);
    bool bad = ferror(ui->rec) != 0;
    bad |= fclose(ui->rec) != 0;
    ui->rec = NULL;
    if (say)
        ui_messagef(ui, bad ? OUT_ERROR : OUT_INFO, bad ? "record: writing %s failed" : "record: %s written",
                    ui->rec_path);
}

/* Lines that change the simulation are recorded; time passing is recorded as gaps, and the
 * dashboard's own commands (speed, pause, keys...) change nothing a replay could see. */
static bool rec_wanted(Ui *ui, const char *line)
{
    if (!ui->rec)
        return false;
    char copy[1024], *argv[SCRIPT_MAX_WORDS], err[128];
    snprintf(copy, sizeof copy, "%s", line);
    int argc = script_split(copy, argv, SCRIPT_MAX_WORDS, err, sizeof err);
    if (argc <= 0)
        return false;
    const Command *c = cmd_find(argv[0], err, sizeof err);
    if (!c) {
        if (interp_find_macro(&ui->in, argv[0]))
            ui_messagef(ui, OUT_ERROR, "record: the macro call '%s' is not recorded (a replay would not know it)",
                        argv[0]);
        return false;
    }
    static const char *const skip[] = {"run", "wait", "step", "help", "columns", "quit", "record", "play", NULL};
    for (int i = 0; skip[i]; i++)
        if (strcmp(c->name, skip[i]) == 0)
            return false;
    if (c->flags & CMD_F_UI)
        return false;
    if (strcmp(c->name, "set") == 0 && argc < 3)
        return false;
    if ((strcmp(c->name, "model") == 0 || strcmp(c->name, "stats") == 0) && argc < 2)
        return false;
    return true;
}

/* ---- running lines --------------------------------------------------------------------- */

static const char *strip_where(const char *err, const char *file)
{
    size_t n = strlen(file);
    if (strncmp(err, file, n) == 0 && err[n] == ':') {
        const char *p = strchr(err + n + 1, ':');
        if (p && p[1] == ' ')
            return p + 2;
    }
    return err;
}

static void script_status(Ui *ui, Interp *in, ScriptStatus st, const char *file)
{
    bool main_in = in == &ui->in;
    switch (st) {
    case SCRIPT_DONE:
        if (main_in && ui->playing) {
            ui_messagef(ui, OUT_INFO, "play %s: done at t = %.6g s", ui->play_file, ui->sim.t);
            ui->playing = false;
        }
        break;
    case SCRIPT_ADVANCE:
        if (!main_in) {
            interp_abort(in);
            ui_message(ui, OUT_ERROR,
                       "run/wait: a macro or another run is under way; Esc stops it, or wait for its end");
        }
        break;
    case SCRIPT_ERROR:
        ui_message(ui, OUT_ERROR, strip_where(in->err, file));
        if (main_in && ui->playing) {
            ui_messagef(ui, OUT_ERROR, "play %s: stopped by the error", ui->play_file);
            ui->playing = false;
        }
        break;
    case SCRIPT_QUIT:
        if (main_in && ui->playing) {
            ui_messagef(ui, OUT_INFO, "play %s: the macro quit; the dashboard stays", ui->play_file);
            ui->playing = false;
        } else {
            ui->quit = true;
        }
        break;
    }
}

/* A key bound to one plain command runs it through the dispatcher directly: the same table and
 * checks as the interpreter, without parsing a new program on every key repeat. */
static bool run_key_fast(Ui *ui, CmdCtx *ctx, const char *line)
{
    char copy[KEY_CMD_LEN + 8], *argv[SCRIPT_MAX_WORDS], err[256];
    snprintf(copy, sizeof copy, "%s", line);
    int argc = script_split(copy, argv, SCRIPT_MAX_WORDS, err, sizeof err);
    if (argc <= 0)
        return argc == 0;
    if (interp_find_macro(&ui->in, argv[0]))
        return false;
    const Command *c = cmd_find(argv[0], err, sizeof err);
    if (!c || strcmp(c->name, "run") == 0 || strcmp(c->name, "wait") == 0 || strcmp(c->name, "play") == 0)
        return false;
    /* the gap first: the line may change dt or reset the time */
    bool rec = rec_wanted(ui, line);
    if (rec)
        rec_gap(ui);
    CmdStatus cs = cmd_dispatch(ctx, argc, argv);
    switch (cs) {
    case CMD_OK:
    case CMD_ADVANCE:
        break;
    case CMD_EXPECT_FAILED:
    case CMD_BAD_INPUT:
        ui_message(ui, OUT_ERROR, ctx->err);
        if (cs == CMD_BAD_INPUT)
            rec = false;
        break;
    case CMD_QUIT:
        ui->quit = true;
        rec = false;
        break;
    }
    if (rec)
        rec_write(ui, line);
    return true;
}

void ui_run_line(Ui *ui, const char *line, bool from_key)
{
    while (*line == ' ' || *line == '\t')
        line++;
    if (!*line)
        return;
    bool busy = interp_busy(&ui->in);
    Interp *in = busy ? &ui->side : &ui->in;
    CmdCtx *ctx = busy ? &ui->side_ctx : &ui->ctx;
    if (from_key && run_key_fast(ui, ctx, line))
        return;
    const char *file = from_key ? "<key>" : "<command line>";
    if (!from_key)
        ui_messagef(ui, OUT_INFO, ":%s", line);
    bool was_open = ui->pager.open;
    if (!from_key && !was_open) {
        ui_pager_open(ui, line);
        ui->pager.open = false;
        ui->capturing = true;
        ui->capture_lines = 0;
    }
    in->executed = 0; /* the runaway bound counts per line, not per dashboard session */
    bool ok = interp_load(in, file, line) == 0;
    if (!ok) {
        ui_message(ui, OUT_ERROR, strip_where(in->err, file));
    } else {
        /* the gap first: the line may change dt or reset the time */
        bool rec = rec_wanted(ui, line);
        if (rec)
            rec_gap(ui);
        ScriptStatus st = interp_resume(in);
        if (rec && st != SCRIPT_ERROR && st != SCRIPT_QUIT)
            rec_write(ui, line);
        script_status(ui, in, st, file);
    }
    if (ui->capturing) {
        ui->capturing = false;
        /* a long answer (help, set) opens the pager; a macro that starts playing does not */
        if (!ui->pager.open && !ui->playing && ui->capture_lines > dash_message_rows() && ui->capture_lines > 1)
            ui->pager.open = true;
        else if (!ui->pager.open)
            ui_pager_close(ui);
    }
}

/* ---- the dashboard's commands --------------------------------------------------------- */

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

/* Telemetry column of a gate's function or a port's mode, if a model exports one. */
/* The telemetry column that holds gate Gk's function ("gk") or port Pk's mode ("pkm"). */
static int find_state_col(const char *kind, const char *id)
{
    if ((id[0] != 'G' && id[0] != 'g' && id[0] != 'P' && id[0] != 'p') || id[1] < '1' || id[1] > '9' || id[2])
        return -1;
    char name[8];
    snprintf(name, sizeof name, kind[0] == 'g' ? "g%c" : "p%cm", id[1]);
    return telemetry_find(name);
}

static CmdStatus ui_cycle(Ui *ui, CmdCtx *ctx, int argc, char **argv)
{
    if (argc != 3 || (strcmp(argv[1], "gate") != 0 && strcmp(argv[1], "port") != 0))
        return cmd_fail(ctx, "usage: cycle gate G1..G4 | cycle port P1..P4");
    bool gate = argv[1][0] == 'g';
    static const char *const gate_f[] = {"I", "II", "III"};
    static const char *const port_m[] = {"O", "S", "I", "T"};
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
    char *args[3] = {argv[1], argv[2], (char *)(gate ? gate_f[next] : port_m[next])};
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

static void plot_default(Ui *ui, int set)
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

static CmdStatus ui_command(CmdCtx *ctx, int argc, char **argv)
{
    Ui *ui = ctx->ui_user;
    const char *name = argv[0];
    if (strcmp(name, "speed") == 0) {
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
    if (strcmp(name, "pause") == 0) {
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
    if (strcmp(name, "step") == 0) {
        double n = 1;
        if (argc == 2 && cmd_number(ctx, "step", argv[1], &n) != 0)
            return CMD_BAD_INPUT;
        if (n < 1 || n > 1e6 || n != floor(n))
            return cmd_fail(ctx, "step %g: a whole number of steps from 1 to 1000000", n);
        ui->paused = true;
        ui->owed_s = 0.0;
        ui->step_req += (long)n;
        return CMD_OK;
    }
    if (strcmp(name, "bind") == 0) {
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
    if (strcmp(name, "keys") == 0) {
        keys_overlay(ui);
        return CMD_OK;
    }
    if (strcmp(name, "record") == 0) {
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
        FILE *fp = fopen(argv[1], "w");
        if (!fp)
            return cmd_fail(ctx, "record: cannot write '%s': %s", argv[1], strerror(errno));
        ui->rec = fp;
        snprintf(ui->rec_path, sizeof ui->rec_path, "%s", argv[1]);
        ui->rec_step = ui->steps_total;
        rec_header(ui);
        ui_messagef(ui, OUT_INFO, "record: writing what you type and key to %s ('record stop' ends it)", argv[1]);
        return CMD_OK;
    }
    if (strcmp(name, "plot") == 0) {
        if (argc == 1 || (argc == 2 && strcmp(argv[1], "next") == 0)) {
            static int set;
            if (argc == 2)
                set++;
            plot_default(ui, set);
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
    if (strcmp(name, "cmdline") == 0) {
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
    if (strcmp(name, "redraw") == 0) {
        ui->redraw_all = true;
        return CMD_OK;
    }
    if (strcmp(name, "messages") == 0) {
        int page = dash_message_rows() > 1 ? dash_message_rows() - 1 : 1;
        if (argc == 1 || strcmp(argv[1], "older") == 0)
            ui->msg_scroll += page;
        else if (strcmp(argv[1], "newer") == 0)
            ui->msg_scroll -= page;
        else if (strcmp(argv[1], "clear") == 0)
            ui->msg_count = ui->msg_scroll = 0;
        else
            return cmd_fail(ctx, "usage: messages [older|newer|clear]");
        if (ui->msg_scroll > ui->msg_count - dash_message_rows())
            ui->msg_scroll = ui->msg_count - dash_message_rows();
        if (ui->msg_scroll < 0)
            ui->msg_scroll = 0;
        return CMD_OK;
    }
    if (strcmp(name, "cycle") == 0)
        return ui_cycle(ui, ctx, argc, argv);
    return cmd_fail(ctx, "%s: not a dashboard command", name);
}

static CmdStatus ui_play(CmdCtx *ctx, const char *path)
{
    Ui *ui = ctx->ui_user;
    if (strcmp(path, "stop") == 0) {
        if (!ui->playing && !interp_busy(&ui->in)) {
            ui_message(ui, OUT_INFO, "play stop: no macro is playing");
            return CMD_OK;
        }
        if (ui->playing)
            ui_messagef(ui, OUT_INFO, "play %s: stopped at t = %.6g s", ui->play_file, ui->sim.t);
        else
            ui_message(ui, OUT_INFO, "stopped");
        interp_abort(&ui->in);
        ui->playing = false;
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
    ui->paused = false; /* a demo run starts the clock */
    snprintf(ui->play_file, sizeof ui->play_file, "%s", path);
    ui_messagef(ui, OUT_INFO, "play %s: from t = %.6g s (Esc stops it, p pauses)", path, ui->sim.t);
    return CMD_OK;
}

/* ---- the real-time loop --------------------------------------------------------------- */

typedef struct PhysClock {
    double wall_s;    ///< wall time spent stepping in this stats window
    long steps;       ///< steps in this window
    double sim_s;     ///< simulated seconds advanced in this window
} PhysClock;

static void physics_error(Ui *ui, const char *msg)
{
    ui_message(ui, OUT_ERROR, msg);
    ui->paused = true;
    ui->step_req = 0;
    ui->owed_s = 0.0;
    ui_message(ui, OUT_INFO, "paused after the error (reset, or set something else, then p)");
}

/* Steps the simulation by what real time has made due.  A pending run/wait of the interpreter
 * (a macro playing, a typed `run`) takes the steps; otherwise the physics free-runs with the
 * current drive. */
static void physics(Ui *ui, PhysClock *pc)
{
    Sim *sim = &ui->sim;
    double t0 = mono_s();
    long steps0 = sim->steps;
    double simt0 = sim->t;
    double dt = sim->cfg.dt;
    if (ui->owed_s > OWED_MAX_WALL_S * ui->speed + dt)
        ui->owed_s = OWED_MAX_WALL_S * ui->speed + dt;
    int guard = 0;
    while (guard++ < 10000) {
        bool forced = ui->step_req > 0;
        double budget = forced ? dt : ui->owed_s;
        if (!forced && budget < dt * (1.0 - 1e-9))
            break;
        if (mono_s() - t0 > PHYSICS_BUDGET_S)
            break;
        long before = sim->steps;
        if (interp_busy(&ui->in) && ui->in.adv_pending) {
            AdvanceStatus a = interp_advance(&ui->in, budget);
            long took = sim->steps - before;
            ui->steps_total += took;
            if (forced)
                ui->step_req -= took > 0 ? took : 1;
            else
                ui->owed_s -= (double)took * dt;
            if (a == ADV_ERROR) {
                bool was = ui->playing;
                ui->playing = false;
                physics_error(ui, ui->in.err);
                if (was)
                    ui_messagef(ui, OUT_ERROR, "play %s: stopped by the error", ui->play_file);
                break;
            }
            if (a == ADV_DONE) {
                ScriptStatus st = interp_resume(&ui->in);
                script_status(ui, &ui->in, st, "<command line>");
                continue;
            }
            break; /* ADV_MORE: the budget is spent */
        } else if (interp_busy(&ui->in)) {
            ScriptStatus st = interp_resume(&ui->in);
            script_status(ui, &ui->in, st, "<command line>");
            if (st != SCRIPT_ADVANCE)
                continue;
        } else {
            long n = forced ? 1 : (long)floor(budget / dt + 1e-9);
            char err[1024];
            for (long i = 0; i < n; i++) {
                if (sim_step(sim, err, sizeof err) != SIM_OK) {
                    physics_error(ui, err);
                    break;
                }
                /* keep the loop responsive if a model is slow */
                if ((i & 63) == 63 && mono_s() - t0 > PHYSICS_BUDGET_S)
                    break;
            }
            long took = sim->steps - before;
            ui->steps_total += took;
            if (forced)
                ui->step_req--;
            else
                ui->owed_s -= (double)took * dt;
            if (took < n)
                break;
            if (!forced)
                break;
        }
    }
    long took = sim->steps - steps0;
    if (took > 0) {
        pc->steps += took;
        pc->wall_s += mono_s() - t0;
    }
    if (sim->t > simt0)
        pc->sim_s += sim->t - simt0;
}

static void handle_key(Ui *ui, int key)
{
    if (key == KEY_RESIZE || key == ERR)
        return;
    if (key == 26) { /* ^Z: raw mode sends no SIGTSTP; suspends from the pager and the command line too */
        ui->suspend_req = true;
        return;
    }
    if (ui->pager.open) {
        int page = LINES > 8 ? LINES - 8 : 1;
        switch (key) {
        case KEY_UP: case 'k': ui->pager.top--; break;
        case KEY_DOWN: case 'j': ui->pager.top++; break;
        case KEY_PPAGE: ui->pager.top -= page; break;
        case KEY_NPAGE: case ' ': ui->pager.top += page; break;
        case KEY_HOME: ui->pager.top = 0; break;
        case KEY_END: ui->pager.top = ui->pager.n; break;
        default: ui_pager_close(ui); break;
        }
        if (ui->pager.top > ui->pager.n - 1)
            ui->pager.top = ui->pager.n - 1;
        if (ui->pager.top < 0)
            ui->pager.top = 0;
        return;
    }
    if (cmdline_is_open()) {
        /* Esc always cancels: told apart from Alt-x only by timing, it would be unreliable */
        if (key == KEY_PPAGE || key == KEY_NPAGE) {
            char *args[2] = {"messages", key == KEY_PPAGE ? "older" : "newer"};
            ui_command(&ui->ctx, 2, args);
        } else {
            cmdline_key(key);
        }
        char *line;
        while ((line = cmdline_take()) != NULL) {
            ui_run_line(ui, line, false);
            free(line);
        }
        return;
    }
    const KeyBinding *b = keys_lookup(&ui->keys, key);
    if (b) {
        ui_run_line(ui, b->command, true);
        return;
    }
    char name[32];
    keys_name(key, name, sizeof name);
    ui_messagef(ui, OUT_INFO, "key %s is not bound (? lists the keys)", name);
}

/* Job control: ^Z (SUSPEND_REQ), a SIGTSTP from outside, or the SIGCONT after a SIGSTOP we
 * could not see coming.  Returns true when the program was stopped: the caller restarts its
 * clocks then, so that the simulation goes on from where it was instead of catching up the
 * time it was stopped. */
static bool ui_job_control(Ui *ui, double last_pass)
{
    bool own = ui->suspend_req || term_take_suspend();
    bool cont = term_take_continued();
    if (!own && !cont)
        return false;
    double t0 = mono_s();
    if (own) {
        /* ^Z stands for the terminal's own ^Z: the whole process group stops (as `make run`) */
        bool key = ui->suspend_req;
        ui->suspend_req = false;
        cmdline_suspend();
        bool stopped = term_suspend(key);
        cmdline_resume();
        term_take_continued(); /* consumed by term_suspend */
        ui->redraw_all = true;
        if (!stopped) {
            ui_message(ui, OUT_INFO, "^Z: not suspended: no job-control shell here to resume it (q quits)");
            return false;
        }
        ui_messagef(ui, OUT_INFO, "resumed after %.1f s suspended; the clock goes on from t = %.3f s", mono_s() - t0,
                    ui->sim.t);
        return true;
    }
    /* SIGCONT alone: a SIGSTOP stopped us some time after the last loop pass */
    term_resume();
    ui->redraw_all = true;
    ui_messagef(ui, OUT_INFO, "continued after a stop (about %.1f s); the clock goes on from t = %.3f s",
                t0 - last_pass, ui->sim.t);
    return true;
}

static int ui_setup(Ui *ui, const char *config, char *err, size_t errsz)
{
    memset(ui, 0, sizeof *ui);
    if (sim_init(&ui->sim, err, errsz) != 0)
        return -1;
    if (config && cmd_load_config(&ui->sim, config, err, errsz) != 0) {
        sim_free(&ui->sim);
        return -1;
    }
    ui->hooks = (CmdUiHooks){.play = ui_play, .ui_command = ui_command};
    ui->ctx = (CmdCtx){.sim = &ui->sim, .print = ui_print, .print_user = ui, .ui = &ui->hooks, .ui_user = ui,
                       .max_run_s = 1e5};
    ui->ctx.journal = journal_command;
    ui->ctx.journal_user = ui;
    ui->side_ctx = ui->ctx;
    journal_start(ui);
    interp_init(&ui->in, &ui->ctx);
    interp_init(&ui->side, &ui->side_ctx);
    keys_default(&ui->keys);
    ui->speed = 1.0;
    ui->plot_span_s = 10.0;
    plot_default(ui, 0);
    return 0;
}

static void ui_teardown(Ui *ui)
{
    rec_stop(ui, false);
    journal_end(ui);
    ui_pager_close(ui);
    free(ui->pager.lines);
    ui->pager.lines = NULL;
    interp_free(&ui->side);
    interp_free(&ui->in);
    sim_free(&ui->sim);
}

int ui_run(const char *config, double bench_s)
{
    static Ui ui; /* large; and the crash path may look at it */
    char err[1024];
    if (term_check(err, sizeof err) != 0) {
        fprintf(stderr, "rollroller: %s: the dashboard cannot run here; use --headless FILE to run a macro\n", err);
        return 2;
    }
    if (ui_setup(&ui, config, err, sizeof err) != 0) {
        fprintf(stderr, "rollroller: %s\n", err);
        return 2;
    }
    if (term_open(err, sizeof err) != 0) {
        fprintf(stderr, "rollroller: %s; use --headless FILE to run a macro\n", err);
        ui_teardown(&ui);
        return 2;
    }
    ui.utf8 = term_utf8();
    dash_init(&ui);
    cmdline_init(&ui);
    ui_message(&ui, OUT_INFO, "rollroller: ? lists the keys, : opens the command line, q quits");
    if (bench_s > 0.0)
        ui_run_line(&ui, "torque -1", true);

    const double period = 1.0 / UI_FRAME_HZ;
    double start = mono_s(), last = start, next_frame = start;
    double win_start = start, win_cpu = cpu_s(), win_draw = 0.0;
    long win_frames = 0;
    PhysClock pc = {0};
    ui.redraw_all = true;
    while (!ui.quit) {
        int sig = term_quit_signal();
        if (sig) {
            ui.exit_status = 128 + sig;
            break;
        }
        double now = mono_s();
        if (ui_job_control(&ui, last)) {
            /* back from a stop: the stopped wall time is not owed to the physics, and the
             * statistics window must not count it */
            now = last = next_frame = win_start = mono_s();
            win_cpu = cpu_s();
            win_draw = 0.0;
            win_frames = 0;
            pc = (PhysClock){0};
        }
        if (term_take_resize()) {
            term_resize();
            ui.redraw_all = true;
        }
        if (!ui.paused)
            ui.owed_s += (now - last) * ui.speed;
        last = now;
        physics(&ui, &pc);

        int key;
        bool typed = false;
        /* keys typed after ^Z stay in the tty's input for the shell */
        while (!ui.quit && !ui.suspend_req && (key = getch()) != ERR) {
            handle_key(&ui, key);
            typed = true;
        }
        if (ui.quit)
            break;
        if (ui.suspend_req)
            continue;
        if (bench_s > 0.0 && now - start >= bench_s)
            break;

        now = mono_s();
        if (now >= next_frame || typed || ui.redraw_all) {
            double c0 = cpu_s();
            if (ui.redraw_all) {
                clearok(curscr, TRUE);
                ui.redraw_all = false;
            }
            dash_draw(&ui);
            refresh();
            double c1 = cpu_s();
            win_draw += c1 - c0;
            ui.stats.draw_cpu_s += c1 - c0;
            ui.stats.frames++;
            win_frames++;
            if (now >= next_frame) {
                next_frame += period;
                if (next_frame < now)
                    next_frame = now + period;
            }
        }
        if (now - win_start >= 1.0) {
            double span = now - win_start, c = cpu_s();
            ui.stats.fps = (double)win_frames / span;
            ui.stats.rtf = pc.sim_s / span;
            ui.stats.step_us = pc.steps ? 1e6 * pc.wall_s / (double)pc.steps : 0.0;
            ui.stats.draw_share = win_draw / span;
            ui.stats.cpu_share = (c - win_cpu) / span;
            win_start = now;
            win_cpu = c;
            win_draw = 0.0;
            win_frames = 0;
            pc = (PhysClock){0};
        }
        double wait = next_frame - mono_s();
        if (ui.step_req > 0 || (ui.owed_s >= ui.sim.cfg.dt && ui.stats.rtf < 0.5 * ui.speed && !ui.paused))
            wait = 0.0;
        if (wait > 0.0) {
            struct pollfd pfd = {.fd = STDIN_FILENO, .events = POLLIN};
            poll(&pfd, 1, (int)ceil(wait * 1000.0));
        }
    }
    double total = mono_s() - start;
    double frames = (double)ui.stats.frames, draw_cpu = ui.stats.draw_cpu_s;
    int cols = COLS, rows = LINES;
    cmdline_free();
    dash_free();
    term_close();
    if (bench_s > 0.0) {
        double cpu = cpu_s();
        printf("bench-draw: %dx%d  %.1f frames/s  drawing %.2f %% of a core (%.3f ms a frame)  whole process "
               "%.2f %% of a core  physics %.2f us/step\n",
               cols, rows, frames / total, 100.0 * draw_cpu / total, frames > 0 ? 1e3 * draw_cpu / frames : 0.0,
               100.0 * cpu / total, ui.stats.step_us);
        fflush(stdout);
    }
    int status = ui.exit_status;
    ui_teardown(&ui);
    return status;
}
