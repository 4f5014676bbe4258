#include "record.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "messages.h"
#include "snapshot.h"

/* ---- recording ------------------------------------------------------------------------- */

/* Time since the last recorded line, as a `run` of whole physics steps: replayed, it takes the
 * same steps, so the replay ends in the same state. */
void rec_gap(Ui *ui)
{
    long gap = ui->steps_total - ui->rec_step;
    if (gap > 0)
        fprintf(ui->rec, "run %.17g\n", (double)gap * ui->sim.cfg.dt);
    ui->rec_step = ui->steps_total;
}

/* The recording reached its file?  The first failed write (disk full, ulimit -f) is said at once,
 * not only at `record stop`.  0, or the errno. */
static int rec_flush(FILE *fp)
{
    errno = 0;
    if (fflush(fp) == 0 && !ferror(fp))
        return 0;
    return errno ? errno : EIO;
}

void rec_write(Ui *ui, const char *line)
{
    fprintf(ui->rec, "%s\n", line);
    int e = rec_flush(ui->rec);
    if (e && !ui->rec_failed) {
        ui->rec_failed = true;
        ui_messagef(ui, OUT_ERROR, "record: writing '%s' failed: %s; record stop keeps the file as it was", ui->rec_path,
                    strerror(e));
    }
}

/* ---- the journal: what a recording replays first --------------------------------- */

void journal_start(Ui *ui)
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
    snapshot_setup(&ui->sim, ui->jfp);
    ui->jlast = ui->sim.steps;
}

void journal_end(Ui *ui)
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
void journal_command(void *user, const char *name, long steps, double dt, int argc, char **argv)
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
        snapshot_setup(&ui->sim, ui->jfp); /* what it did: the file may change */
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
        snapshot_setup(sim, fp);
        snapshot_state(sim, fp);
        fprintf(fp, "# (the 3D model's floor position and heading start again from here; the gates, ports and a\n"
                    "# running gait are not in a snapshot)\n");
    }
    fprintf(fp, "# what was typed and keyed, each after the time that passed before it:\n");
}

#define REC_FIRST_LINE "# recorded by the rollroller dashboard"

bool rec_is_recording(const char *head, size_t n)
{
    return n >= sizeof REC_FIRST_LINE - 1 && memcmp(head, REC_FIRST_LINE, sizeof REC_FIRST_LINE - 1) == 0;
}

static const OutfileKind rec_kind = {"record", "recording", rec_is_recording};

int rec_start(Ui *ui, const char *path, bool force, char *err, size_t errsz)
{
    if (ui->sim.log.open && outfile_same(path, ui->sim.log.path)) {
        snprintf(err, errsz, "record: '%s' is the file being logged ('log off' first)", path);
        return -1;
    }
    int fd = outfile_temp_open(&ui->rec_tmp, path, &rec_kind, force, err, errsz);
    if (fd < 0)
        return -1;
    FILE *fp = fdopen(fd, "w");
    if (!fp) {
        snprintf(err, errsz, "record: cannot write '%s': %s", path, strerror(errno));
        close(fd);
        outfile_discard(&ui->rec_tmp);
        return -1;
    }
    ui->rec = fp;
    ui->rec_step = ui->steps_total;
    rec_header(ui);
    int e = rec_flush(fp);
    if (e) { /* not even its start fits: no recording */
        snprintf(err, errsz, "record: cannot write '%s': %s", path, strerror(e));
        fclose(fp);
        ui->rec = NULL;
        outfile_discard(&ui->rec_tmp);
        return -1;
    }
    ui->rec_failed = false;
    snprintf(ui->rec_path, sizeof ui->rec_path, "%s", path);
    ui->ctx.recording = ui->side_ctx.recording = ui->rec_path;
    return 0;
}

void rec_stop(Ui *ui, bool say)
{
    if (!ui->rec)
        return;
    rec_gap(ui);
    fprintf(ui->rec, "# end of the recording (t = %.6g s in the dashboard)\n", ui->sim.t);
    bool bad = ferror(ui->rec) != 0;
    bad |= fclose(ui->rec) != 0;
    ui->rec = NULL;
    ui->ctx.recording = ui->side_ctx.recording = NULL;
    char msg[2600];
    if (bad)
        snprintf(msg, sizeof msg, "record: writing failed (disk full?): '%s' keeps its old content; what was written is in '%s'",
                 ui->rec_path, ui->rec_tmp.temp);
    else if (outfile_commit(&ui->rec_tmp, msg + 8, sizeof msg - 8) != 0) {
        memcpy(msg, "record: ", 8);
        bad = true;
    } else
        snprintf(msg, sizeof msg, "record: %s written", ui->rec_path);
    if (say || bad)
        ui_message(ui, bad ? OUT_ERROR : OUT_INFO, msg);
    if (bad && !say) /* at the end: the message area is gone */
        fprintf(stderr, "rollroller: %s\n", msg);
}

/* Lines that change the simulation are recorded; time passing is recorded as gaps, and the
 * dashboard's own commands (speed, pause, keys...) change nothing a replay could see. */
bool rec_wanted(Ui *ui, const char *line)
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
