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
#include "commands.h"
#include "dash.h"
#include "keys.h"
#include "messages.h"
#include "record.h"
#include "term.h"
#include "ui.h"

#define OWED_MAX_WALL_S 0.1   /* real time owed beyond this is dropped: the RTF then shows < 1 */
#define PHYSICS_BUDGET_S 0.02 /* wall time one loop pass may spend stepping */
#define UI_YIELD_STATEMENTS 64 /* statements a playing macro runs between looks at the clock */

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

void ui_play_tally(const Ui *ui, char *buf, size_t bufsz)
{
    int failed = ui->in.expect_failures - ui->play_expects0;
    if (failed > 0)
        snprintf(buf, bufsz, "; %d expect%s failed", failed, failed == 1 ? "" : "s");
    else
        snprintf(buf, bufsz, "; no expect failed");
}

void ui_request_quit(Ui *ui)
{
    if (ui->rec && !ui->quit_ask) {
        ui->quit_ask = true;
        ui_messagef(ui, OUT_ERROR, "recording to %s: quit and close it? q or y quits, any other key stays",
                    ui->rec_path);
        return;
    }
    ui->quit = true;
}

static void script_status(Ui *ui, Interp *in, ScriptStatus st, const char *file)
{
    char tally[64];
    bool main_in = in == &ui->in;
    switch (st) {
    case SCRIPT_DONE:
        if (main_in && ui->playing) {
            ui_play_tally(ui, tally, sizeof tally);
            ui_messagef(ui, OUT_INFO, "play %s: done at t = %.6g s%s", ui->play_file, ui->sim.t, tally);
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
            ui_play_tally(ui, tally, sizeof tally);
            ui_messagef(ui, OUT_ERROR, "play %s: stopped by the error%s", ui->play_file, tally);
            ui->playing = false;
        }
        break;
    case SCRIPT_QUIT:
        if (main_in && ui->playing) {
            ui_play_tally(ui, tally, sizeof tally);
            ui_messagef(ui, OUT_INFO, "play %s: the macro quit%s; the dashboard stays", ui->play_file, tally);
            ui->playing = false;
        } else {
            ui_request_quit(ui);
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
        ui_request_quit(ui);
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
    /* the way on: a robot a set left inconsistent is not undone by reset, which keeps the robot */
    if (ui->sim.robot_pending)
        ui_message(ui, OUT_INFO, "paused after the error: set the parameters it names, then p (reset keeps the "
                                 "robot; reset all returns to the start's)");
    else
        ui_message(ui, OUT_INFO, "paused after the error (reset, or set something else, then p)");
}

/* The physics' warnings (warn.h) into the message area; they do not pause (the watchdog does). */
static void ui_drain_warnings(Ui *ui)
{
    char text[WARN_TEXT], where[600];
    while (warn_take(&ui->sim.warn, text, sizeof text)) {
        if (interp_busy(&ui->in)) {
            interp_where(&ui->in, where, sizeof where);
            ui_messagef(ui, OUT_ERROR, "%s: warning: %s", where, text);
        } else {
            ui_messagef(ui, OUT_ERROR, "warning: %s", text);
        }
    }
}

/* A breakpoint fired or `step gait` reached its state change: pause, and say which. */
static bool follow_pause(Ui *ui)
{
    FollowHit h = ui->follow.last;
    if (h == FOLLOW_NONE)
        return false;
    ui->follow.last = FOLLOW_NONE;
    ui->paused = true;
    ui->step_req = 0;
    ui->owed_s = 0.0;
    if (h == FOLLOW_BREAK)
        ui_messagef(ui, OUT_INFO, "%s: paused (p resumes)", ui->follow.msg);
    else if (!ui->follow.trace) /* (the trace has said it) */
        ui_messagef(ui, OUT_INFO, "%s", ui->follow.msg);
    if (h == FOLLOW_GAIT)
        ui_message(ui, OUT_INFO, "paused at the gait's state change (g: the next one, p resumes)");
    return true;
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
        /* a playing macro's yield (UI_YIELD_STATEMENTS) is an advance of no whole step: it needs
         * no clock, so it goes on while paused too (else a play could stall after `pause on`) */
        bool yield = interp_busy(&ui->in) && ui->in.adv_pending && ui->in.adv_left < dt * (1.0 - 1e-6);
        if (!forced && !yield && budget < dt * (1.0 - 1e-9))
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
            bool hit = follow_pause(ui);
            if (a == ADV_DONE) {
                ScriptStatus st = interp_resume(&ui->in);
                script_status(ui, &ui->in, st, "<command line>");
                if (hit)
                    break;
                continue;
            }
            break; /* ADV_MORE: the budget is spent; ADV_BREAK: paused */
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
                if (follow_active(&ui->follow) && follow_after_step(&ui->follow, &ui->sim) != FOLLOW_NONE) {
                    follow_pause(ui);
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
    ui_drain_warnings(ui);
    if (took > 0) {
        pc->steps += took;
        pc->wall_s += mono_s() - t0;
    }
    if (sim->t > simt0)
        pc->sim_s += sim->t - simt0;
}

/* Does a key's command line change the drive, a gait, the model or the state?  (Those keys
 * say what they did in one line, when the command itself printed nothing.) */
static bool key_changes_sim(Ui *ui, const char *line)
{
    char copy[KEY_CMD_LEN + 8], *argv[SCRIPT_MAX_WORDS], err[256];
    snprintf(copy, sizeof copy, "%s", line);
    int argc = script_split(copy, argv, SCRIPT_MAX_WORDS, err, sizeof err);
    if (argc <= 0 || interp_find_macro(&ui->in, argv[0]))
        return false;
    const Command *c = cmd_find(argv[0], err, sizeof err);
    return c && (c->flags & CMD_F_STATE) && !(argc == 1 && strcmp(c->name, "reset") != 0);
}

/* One line for a key that changed something; a held key's repeats do not repeat it. */
static void ui_key_feedback(Ui *ui, const char *key, const char *command)
{
    char line[UI_MSG_LEN];
    snprintf(line, sizeof line, "%s: %s", key, command);
    if (ui->msg_count > 0 && strcmp(ui->msgs[(ui->msg_head + ui->msg_count - 1) % UI_MSG_CAP].text, line) == 0)
        return;
    ui_message(ui, OUT_INFO, line);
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
        /* The key that closes the pager is not run (q closes it, as in less), except the one
         * that opens the command line: swallowed, the rest of a line typed after it would run
         * as dashboard keys (":help turner", then ":messages older" ran s, a, d, r). */
        const KeyBinding *b = keys_lookup(&ui->keys, key);
        bool to_cmdline = b && strncmp(b->command, "cmdline", 7) == 0 && (!b->command[7] || b->command[7] == ' ');
        ui_pager_key(ui, key);
        if (!to_cmdline || ui->pager.open)
            return;
    }
    if (cmdline_is_open()) {
        /* Esc always cancels: told apart from Alt-x only by timing, it would be unreliable */
        if (key == KEY_PPAGE || key == KEY_NPAGE) {
            ui_messages_scroll(ui, key == KEY_PPAGE ? 1 : -1);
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
    if (ui->quit_ask) { /* q while recording asked: q or y quits, n or Esc stays, other keys stay and run */
        ui->quit_ask = false;
        if (key == 'q' || key == 'y' || key == 'Y') {
            ui->quit = true;
            return;
        }
        ui_messagef(ui, OUT_INFO, "not quitting: still recording to %s", ui->rec_path);
        if (key == 'n' || key == 'N' || key == 27)
            return;
    }
    char name[32];
    keys_name(key, name, sizeof name);
    const KeyBinding *b = keys_lookup(&ui->keys, key);
    if (b) {
        long serial = ui->msg_serial;
        ui_run_line(ui, b->command, true);
        if (ui->msg_serial == serial && key_changes_sim(ui, b->command))
            ui_key_feedback(ui, name, b->command);
        return;
    }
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

/* The command line's callbacks (cmdline.h): it knows no Ui. */
static void cmdline_message(void *user, const char *line)
{
    ui_message(user, OUT_INFO, line);
}

static int cmdline_message_rows(void *user)
{
    (void)user;
    return dash_message_rows();
}

static const char *cmdline_macro_name(void *user, int i)
{
    const Ui *ui = user;
    return i >= 0 && i < ui->in.nmacros ? ui->in.macros[i]->name : NULL;
}

static int ui_setup(Ui *ui, const char *config, const char *const *sets, int nsets, char *err, size_t errsz)
{
    memset(ui, 0, sizeof *ui);
    if (ui_commands_register(err, errsz) != 0)
        return -1;
    if (sim_init(&ui->sim, err, errsz) != 0)
        return -1;
    ui->ctx = (CmdCtx){.sim = &ui->sim, .print = ui_print, .print_user = ui, .ui_user = ui, .max_run_s = 1e5,
                       .follow = &ui->follow};
    follow_init(&ui->follow, cmd_print_info, &ui->ctx);
    if (cmd_session_start(&ui->ctx, config, sets, nsets, err, errsz) != 0) {
        sim_free(&ui->sim);
        return -1;
    }
    ui->ctx.journal = journal_command;
    ui->ctx.journal_user = ui;
    ui->side_ctx = ui->ctx;
    journal_start(ui);
    interp_init(&ui->in, &ui->ctx);
    ui->in.yield_every = UI_YIELD_STATEMENTS; /* a long loop of commands still lets keys in (Esc) */
    interp_init(&ui->side, &ui->side_ctx);
    keys_default(&ui->keys);
    ui->speed = 1.0;
    ui->plot_span_s = 10.0;
    ui_plot_default(ui, 0);
    return 0;
}

static void ui_teardown(Ui *ui)
{
    rec_stop(ui, false);
    journal_end(ui);
    ui_pager_free(ui);
    interp_free(&ui->side);
    interp_free(&ui->in);
    sim_free(&ui->sim);
}

int ui_run(const char *config, const char *const *sets, int nsets, double bench_s, const char *play)
{
    static Ui ui; /* large; and the crash path may look at it */
    char err[1024];
    if (term_check(err, sizeof err) != 0) {
        fprintf(stderr, "rollroller: %s: the dashboard cannot run here; use --headless FILE to run a macro\n", err);
        return 2;
    }
    if (ui_setup(&ui, config, sets, nsets, err, sizeof err) != 0) {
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
    cmdline_init(&(CmdlineHooks){.message = cmdline_message, .macro_name = cmdline_macro_name,
                                 .message_rows = cmdline_message_rows, .user = &ui});
    ui_message(&ui, OUT_INFO, "rollroller: drive with the gaits: W forward, S reverse, a/d turn, Backspace stops; "
                              "Up/Down a steady torque, Space none; ? lists the keys, : opens the command line, q quits");
    if (bench_s > 0.0)
        ui_run_line(&ui, "torque -1", true);
    if (play) { /* --play FILE: as if `play FILE` were typed */
        char line[1200];
        snprintf(line, sizeof line, "play \"%s\"", play);
        ui_run_line(&ui, line, false);
    }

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
