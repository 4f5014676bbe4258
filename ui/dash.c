/* wide-character curses (waddnwstr) and wcwidth */
#define _XOPEN_SOURCE 700
#define NCURSES_WIDECHAR 1

#include "dash.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cmdline.h"
#include "gaits.h"
#include "plot.h"
#include "tubenet.h"
#include "turning.h"

/* Colour pairs. */
enum { C_SHELL = 1, C_CORE, C_FLOOR, C_ERROR, C_TUBE, C_S1, C_S2, C_S3, C_DIM, C_HIGHLIGHT, C_OK };

#define RAD2DEG (180.0 / M_PI)

static Canvas cv_xsec, cv_plot, cv_floor, cv_turn;
static bool colors;
static int msg_rows = 3;

typedef struct Rect {
    int y, x, h, w;
} Rect;

void dash_init(Ui *ui)
{
    canvas_init(&cv_xsec);
    canvas_init(&cv_plot);
    canvas_init(&cv_floor);
    canvas_init(&cv_turn);
    colors = has_colors() && COLORS >= 8;
    ui->colors = colors;
    if (!colors)
        return;
    init_pair(C_SHELL, COLOR_CYAN, -1);
    init_pair(C_CORE, COLOR_YELLOW, -1);
    init_pair(C_FLOOR, COLOR_GREEN, -1);
    init_pair(C_ERROR, COLOR_RED, -1);
    init_pair(C_TUBE, COLOR_BLUE, -1);
    init_pair(C_S1, COLOR_CYAN, -1);
    init_pair(C_S2, COLOR_YELLOW, -1);
    init_pair(C_S3, COLOR_MAGENTA, -1);
    init_pair(C_DIM, COLOR_WHITE, -1);
    init_pair(C_HIGHLIGHT, COLOR_BLACK, COLOR_YELLOW);
    init_pair(C_OK, COLOR_GREEN, -1);
}

void dash_free(void)
{
    canvas_free(&cv_xsec);
    canvas_free(&cv_plot);
    canvas_free(&cv_floor);
    canvas_free(&cv_turn);
}

int dash_message_rows(void)
{
    return msg_rows;
}

static void ink_on(int pair, attr_t extra)
{
    if (colors && pair)
        attron(COLOR_PAIR(pair));
    if (extra)
        attron(extra);
}

static void ink_off(int pair, attr_t extra)
{
    if (colors && pair)
        attroff(COLOR_PAIR(pair));
    if (extra)
        attroff(extra);
}

/* Text clipped to WIDTH columns (the text here is ASCII, or UTF-8 from the user). */
static void put_clip(int y, int x, int width, const char *text)
{
    if (width <= 0)
        return;
    mvaddnstr(y, x, text, width);
}

/* Word wrap: the pieces of TEXT that fit WIDTH columns, broken at blanks (a word longer than the
 * width is cut, never inside a UTF-8 sequence); continuation lines are indented by the line's
 * own indent plus 2, returned in *INDENT.  Fills up to MAX (start, length) pairs; returns how
 * many pieces the line takes (which may be more than MAX). */
static int wrap_text(const char *text, int width, int *start, int *len, int max, int *indent)
{
    int n = (int)strlen(text), lead = 0;
    while (lead < n && text[lead] == ' ')
        lead++;
    /* a line that starts deep (a table's second column on a line of its own) goes on under
     * its text while that leaves room (before: at the left margin past half the width) */
    int ind = lead + 2 < width / 2 ? lead + 2 : lead <= width - 24 ? lead : 0;
    /* a table line ("  usage      what it does", "keys  command  what"): continue under its
     * last column that starts in the first two thirds */
    for (const char *gap = strstr(text + lead, "  "); gap; gap = strstr(gap, "  ")) {
        int col2 = (int)(gap - text);
        while (text[col2] == ' ')
            col2++;
        if (col2 >= n || col2 >= 2 * width / 3)
            break;
        ind = col2;
        gap = text + col2;
    }
    *indent = ind;
    int pieces = 0, at = 0;
    if (width < 8)
        width = 8;
    do {
        int room = pieces == 0 ? width : width - ind;
        int end = at + room;
        if (end >= n) {
            end = n;
        } else {
            int brk = end;
            while (brk > at && text[brk] != ' ')
                brk--;
            if (brk > at)
                end = brk;
            else
                while (end > at + 1 && ((unsigned char)text[end] & 0xC0) == 0x80)
                    end--;
        }
        if (pieces < max) {
            start[pieces] = at;
            len[pieces] = end - at;
        }
        pieces++;
        at = end;
        while (at < n && text[at] == ' ' && pieces > 0)
            at++;
    } while (at < n && pieces < 1000);
    return pieces;
}

static void panel(Rect r, const char *title)
{
    if (r.h < 2 || r.w < 2)
        return;
    ink_on(C_DIM, 0);
    mvaddch(r.y, r.x, ACS_ULCORNER);
    mvhline(r.y, r.x + 1, ACS_HLINE, r.w - 2);
    mvaddch(r.y, r.x + r.w - 1, ACS_URCORNER);
    mvvline(r.y + 1, r.x, ACS_VLINE, r.h - 2);
    mvvline(r.y + 1, r.x + r.w - 1, ACS_VLINE, r.h - 2);
    mvaddch(r.y + r.h - 1, r.x, ACS_LLCORNER);
    mvhline(r.y + r.h - 1, r.x + 1, ACS_HLINE, r.w - 2);
    mvaddch(r.y + r.h - 1, r.x + r.w - 1, ACS_LRCORNER);
    ink_off(C_DIM, 0);
    if (title && r.w > 6) {
        ink_on(0, A_BOLD);
        char t[128];
        snprintf(t, sizeof t, " %s ", title);
        int room = r.w - 4;
        if ((int)strlen(t) > room && room > 8) { /* cut at a blank, and say so */
            int cut = room - 5;
            while (cut > 1 && t[cut] != ' ')
                cut--;
            if (cut <= 1)
                cut = room - 5;
            snprintf(t + cut, sizeof t - (size_t)cut, " ... ");
        }
        put_clip(r.y, r.x + 2, room, t);
        ink_off(0, A_BOLD);
    }
}

/* ---- telemetry look-ups: models add columns as they land ------------------------------ */

static int col(const char *name)
{
    return telemetry_find(name);
}

/* The first of a few spellings a model may export; -1 when none is there. */
static int col_any(const char *const *fmts, int index)
{
    char name[64];
    for (int i = 0; fmts[i]; i++) {
        snprintf(name, sizeof name, fmts[i], index);
        int c = telemetry_find(name);
        if (c >= 0)
            return c;
    }
    return -1;
}

/* Gate functions (1..3 = I..III), port modes (0..3 = O S I T), port pressures, sensor bits. */
static const char *const gate_names[] = {"g%d", "G%d", "gate%d", NULL};
static const char *const port_names[] = {"p%dm", "P%d", "port%d", NULL};
static const char *const pressure_names[] = {"p%d", "pressure%d", NULL};          /* Pa */
static const char *const sensor_j_names[] = {"s_j%d", NULL};                      /* at junction Ji */
static const char *const sensor_p_names[] = {"s_p%d", NULL};                      /* at port Pi */

static double sval(const TmSample *s, int c)
{
    return c >= 0 ? s->v[c] : 0.0;
}

/* A small integer column (gate function, port mode, gait step); -1 for anything else. */
static int ival(double v)
{
    return isfinite(v) && fabs(v) < 1e6 ? (int)lround(v) : -1;
}

/* ---- status and bottom lines ---------------------------------------------------------- */

static void draw_status(Ui *ui)
{
    char buf[512];
    const Sim *sim = &ui->sim;
    char speed[32];
    if (ui->speed >= 1.0)
        snprintf(speed, sizeof speed, "x%g", ui->speed);
    else
        snprintf(speed, sizeof speed, "x1/%g", 1.0 / ui->speed);
    /* what runs and its time always; the figures of speed and cost as they fit beside the flags,
     * whole (at 80 columns 'fps' was cut to 'fp', and PAUSED or PLAY covered the time) */
    int n = snprintf(buf, sizeof buf, " rollroller  %s/%s  t %.3f s  %s", sim->model->name,
                     planar_variant_name(sim->cfg.variant), sim->t, speed);
    /* flags at the right end; the file playing by its name alone where its path does not fit */
    char flags[300] = "";
    if (ui->paused)
        strcat(flags, " PAUSED ");
    if (ui->rec)
        strcat(flags, " REC ");
    if (ui->playing) {
        size_t k = strlen(flags);
        const char *base = strrchr(ui->play_file, '/');
        snprintf(flags + k, sizeof flags - k, " PLAY %.60s ", ui->play_file);
        if (n + (int)strlen(flags) > COLS && base && base[1])
            snprintf(flags + k, sizeof flags - k, " PLAY %.60s ", base + 1);
    } else if (interp_busy(&ui->in)) {
        strcat(flags, " RUN ");
    }
    int len = (int)strlen(flags);
    char extra[4][48];
    snprintf(extra[0], sizeof extra[0], " (RTF %.2f)", ui->stats.rtf);
    snprintf(extra[1], sizeof extra[1], "  step %.2f us", ui->stats.step_us);
    snprintf(extra[2], sizeof extra[2], "  %.0f fps", ui->stats.fps);
    snprintf(extra[3], sizeof extra[3], "  draw %.1f%%", 100.0 * ui->stats.draw_share);
    for (int i = 0; i < 4 && n >= 0 && n + (int)strlen(extra[i]) + len <= COLS; i++)
        n += snprintf(buf + n, sizeof buf - (size_t)n, "%s", extra[i]);
    ink_on(0, A_REVERSE);
    mvhline(0, 0, ' ', COLS);
    put_clip(0, 0, COLS, buf);
    if (len) {
        ink_on(C_ERROR, A_BOLD);
        put_clip(0, COLS - len > 0 ? COLS - len : 0, COLS, flags);
        ink_off(C_ERROR, A_BOLD);
    }
    ink_off(0, A_REVERSE);
}

static void draw_bottom(Ui *ui, int y)
{
    mvhline(y, 0, ' ', COLS);
    if (cmdline_is_open())
        return; /* drawn last, with the cursor */
    /* what to press to drive, in one line: the gait keys first */
    const char *hint = COLS >= 128 ? " drive: W/S gait forward/reverse  a/d turn  Backspace stop  Up/Down torque  "
                                     "Space off   : command line  ? keys  p pause  q quit"
                                   : " W/S gait  a/d turn  Bksp stop  Up/Down torque  Space off  : cmd  ? keys q quit";
    /* once something drives: the drive's state instead (torque, pulse left, gait and speed set point) */
    char drive[256];
    const Sim *sim = &ui->sim;
    GaitStatus gs;
    gaits_status(sim, &gs);
    GaitTurnStatus ts;
    gaits_turn_status(sim, &ts);
    bool driving = gs.def || ts.name || sim->drive.kind != DRIVE_CONST || sim->drive.value != 0.0;
    if (driving) {
        drive[0] = ' ';
        cmd_drive_describe(sim, drive + 1, sizeof drive - 1);
        size_t n = strlen(drive);
        /* the keys beside it as they fit, whole */
        static const char *const keys[] = {"   [ ] torque  { } speed  ? keys  q quit", "   [ ] torque  { } speed",
                                           "   [ ] { }"};
        for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
            if ((int)(n + strlen(keys[i])) <= COLS) {
                snprintf(drive + n, sizeof drive - n, "%s", keys[i]);
                break;
            }
    }
    ink_on(C_DIM, 0);
    put_clip(y, 0, COLS, driving ? drive : hint);
    ink_off(C_DIM, 0);
}

/* ---- cross-section of the forwarder tube ---------------------------------------------- */

static void draw_xsec(Ui *ui, const TmSample *s, Rect r)
{
    panel(r, "cross-section");
    const Sim *sim = &ui->sim;
    /* gates, ports and sensors: the tube model's (tubenet.h geometry); other models have none */
    bool tubes = sim_model_flags(sim) & MODEL_HAS_TUBES;
    int gates[4], ports[4], press[4], sens_j[4], sens_p[4];
    bool any_gate = false, any_port = false;
    for (int i = 0; i < 4; i++) {
        gates[i] = tubes ? col_any(gate_names, i + 1) : -1;
        ports[i] = tubes ? col_any(port_names, i + 1) : -1;
        press[i] = tubes ? col_any(pressure_names, i + 1) : -1;
        sens_j[i] = tubes ? col_any(sensor_j_names, i + 1) : -1;
        sens_p[i] = tubes ? col_any(sensor_p_names, i + 1) : -1;
        any_gate |= gates[i] >= 0;
        any_port |= ports[i] >= 0;
    }
    bool any_sensor = false; /* drawn on the ring, no text row */
    int text_rows = (any_gate ? 1 : 0) + (any_port ? 1 : 0) + (any_sensor ? 1 : 0);
    int ch = r.h - 2 - text_rows, cw = r.w - 2;
    if (ch < 3 || cw < 6)
        return;
    canvas_reset(&cv_xsec, cw, ch);
    int w = cv_xsec.w, h = cv_xsec.h;
    const Robot *rb = &sim->robot;
    double Rpx = fmin((h - 4) / 2.0, (w - 2) / 2.0);
    double scale = Rpx / rb->R; /* dots per metre */
    double cx = w / 2.0, cy = h - 4 - Rpx;
    double side = sim->coef.b < 0.0 ? -1.0 : 1.0;
    double theta = sval(s, TM_THETA), x = sval(s, TM_X);
    /* floor and its ticks, scrolling with x */
    int floor_y = (int)lround(cy + Rpx + 1);
    canvas_line(&cv_xsec, 0, floor_y, w - 1, floor_y, C_FLOOR);
    double span_m = w / scale;
    bool ticks = isfinite(x) && fabs(x) < 1e12; /* else the casts below would overflow */
    long k0 = ticks ? (long)floor((x - span_m) / 0.1) : 0, k1 = ticks ? (long)ceil((x + span_m) / 0.1) : -1;
    for (long k = k0; k <= k1 && k - k0 < 2000; k++) {
        double sx = cx + (k * 0.1 - x) * scale;
        if (sx < 0 || sx >= w)
            continue;
        int len = k % 10 == 0 ? 3 : 1;
        canvas_line(&cv_xsec, sx, floor_y + 1, sx, floor_y + len, C_FLOOR);
    }
    canvas_circle(&cv_xsec, cx, cy, Rpx, C_SHELL);
    canvas_circle(&cv_xsec, cx, cy, rb->r * scale, C_TUBE);
    /* body-fixed marks: a spoke at body angle 0 and pi shows the shell turning; the tube model's
     * gravity-breaker diameters at 0 and pi/2 */
    for (int k = 0; k < (tubes ? 4 : 2); k++) {
        double beta = k * (tubes ? M_PI / 2 : M_PI) + theta;
        double sx = side * sin(beta), sy = cos(beta); /* screen y down: body "down" is +y */
        double r0 = tubes ? 0.0 : rb->r * 1.12, r1 = tubes ? rb->r : rb->R * 0.96;
        if (!tubes)
            canvas_line(&cv_xsec, cx + sx * r0 * scale, cy + sy * r0 * scale, cx + sx * r1 * scale,
                        cy + sy * r1 * scale, C_SHELL);
        else
            canvas_line(&cv_xsec, cx, cy, cx + sx * r1 * scale, cy + sy * r1 * scale, C_TUBE);
    }
    /* the core, from its world position */
    double xc = sval(s, TM_XC) - x, yc = sval(s, TM_YC) - sval(s, TM_Y);
    double core_r = fmax(rb->rc * scale, 2.2);
    canvas_disc(&cv_xsec, cx + xc * scale, cy - yc * scale, core_r, C_CORE);
    /* the shadow model (shadow.h): its core, and its shell where it has parted from this one */
    if (s->v[TM_SHADOW] > 0.5) {
        double dx = (s->v[TM_X_REF] - x) * scale, dy = (s->v[TM_Y_REF] - s->v[TM_Y]) * scale;
        double phr = s->v[TM_THETA_REF] + s->v[TM_GAMMA_REF];
        if (fabs(dx) < w && fabs(dy) < h && isfinite(phr)) {
            if (hypot(dx, dy) >= 1.0)
                canvas_circle(&cv_xsec, cx + dx, cy - dy, Rpx, C_S3);
            canvas_circle(&cv_xsec, cx + dx + side * rb->r * sin(phr) * scale, cy - dy + rb->r * cos(phr) * scale,
                          core_r, C_S3);
        }
    }
    if (tubes) {
        /* body angles are counter-clockwise (Box2D's sense); the shell has turned by -theta */
        double rr = rb->r * scale;
        for (int i = 0; i < 4; i++) {
            double a = tn_junction_angle(i) - theta, jx = cx + rr * cos(a), jy = cy - rr * sin(a);
            if (gates[i] >= 0) {
                int v = ival(s->v[gates[i]]);
                canvas_disc(&cv_xsec, jx, jy, 1.3, v == 1 ? C_ERROR : v == 2 ? C_OK : C_S3);
            }
            if (sens_j[i] >= 0 && s->v[sens_j[i]] > 0.5)
                canvas_circle(&cv_xsec, jx, jy, 2.6, C_CORE);
            double b = tn_port_angle(i) - theta;
            if (ports[i] >= 0) {
                int m = ival(s->v[ports[i]]);
                int pc = m == 0 ? C_DIM : m == 1 ? C_TUBE : m == 2 ? C_ERROR : C_S3;
                canvas_line(&cv_xsec, cx + rr * 1.04 * cos(b), cy - rr * 1.04 * sin(b), cx + rr * 1.16 * cos(b),
                            cy - rr * 1.16 * sin(b), pc);
            }
            if (sens_p[i] >= 0 && s->v[sens_p[i]] > 0.5)
                canvas_circle(&cv_xsec, cx + rr * cos(b), cy - rr * sin(b), 2.6, C_CORE);
        }
    }
    /* contact point */
    canvas_dot(&cv_xsec, (int)lround(cx), floor_y - 1, C_FLOOR);
    canvas_blit(&cv_xsec, stdscr, r.y + 1, r.x + 1, ui->utf8);

    /* labels on the tube where there is room: G1..G4 at the gates (the junctions J1..J4, whose
     * rings are drawn there), P1..P4 at the ports, inside the ring; they turn with the shell */
    if (tubes && Rpx >= 20.0) {
        double rr = rb->r * scale;
        ink_on(C_DIM, 0);
        for (int i = 0; i < 4; i++) {
            for (int kind = 0; kind < 2; kind++) {
                double a = (kind ? tn_port_angle(i) : tn_junction_angle(i)) - theta;
                double lx = cx + 0.62 * rr * cos(a), ly = cy - 0.62 * rr * sin(a);
                int row = (int)lround(ly / 4.0 - 0.5), colx = (int)lround(lx / 2.0 - 1.0);
                if (row < 0 || row >= ch || colx < 0 || colx + 2 > cw)
                    continue;
                char lab[4];
                snprintf(lab, sizeof lab, "%c%d", kind ? 'P' : 'G', i + 1);
                put_clip(r.y + 1 + row, r.x + 1 + colx, 2, lab);
            }
        }
        ink_off(C_DIM, 0);
    }

    int ty = r.y + 1 + ch;
    char line[128];
    if (any_gate) {
        /* which is which: "G1 II G2 I ..." where it fits, else "G1-4 II I ..." */
        char v[4][8];
        for (int i = 0; i < 4; i++) {
            int f = ival(sval(s, gates[i]));
            snprintf(v[i], sizeof v[i], "%s", gates[i] < 0 ? "-" : tn_gate_fn_name(f));
        }
        snprintf(line, sizeof line, "G1 %s G2 %s G3 %s G4 %s", v[0], v[1], v[2], v[3]);
        if ((int)strlen(line) > cw)
            snprintf(line, sizeof line, "G1-4 %s %s %s %s", v[0], v[1], v[2], v[3]);
        put_clip(ty++, r.x + 1, cw, line);
    }
    if (any_port) {
        const char *m[4];
        for (int i = 0; i < 4; i++)
            m[i] = ports[i] < 0 ? "-" : tn_port_mode_name(ival(sval(s, ports[i])));
        snprintf(line, sizeof line, "P1-4 %s %s %s %s", m[0], m[1], m[2], m[3]);
        if (press[0] >= 0) { /* the gauge pressures, kPa, where they fit */
            char pr[64];
            snprintf(pr, sizeof pr, "  %.0f %.0f %.0f %.0f kPa", sval(s, press[0]) / 1000.0 + 0.0,
                     sval(s, press[1]) / 1000.0 + 0.0, sval(s, press[2]) / 1000.0 + 0.0, sval(s, press[3]) / 1000.0 + 0.0);
            if ((int)(strlen(line) + strlen(pr)) <= cw)
                strcat(line, pr);
        }
        put_clip(ty++, r.x + 1, cw, line);
    }
    (void)any_sensor;
}

/* ---- numbers ---------------------------------------------------------------------------- */

typedef struct NumRow {
    const char *col;
    bool angle; ///< rad in the model: shown in degrees, wrapped to (-180, 180], with whole turns
} NumRow;

/* On screen the README's rule: angles in degrees, all else in the SI units of the CSV. */
static const NumRow num_rows[] = {
    {"theta_dot", false}, {"v", false},      {"x", false},     {"theta", true},  {"gamma", true},
    {"phi", true},        {"tau", false},    {"energy", false}, {"gamma_dot", false}, {"power", false},
    {"X", false},         {"Y", false},      {"heading", true}, {"lean", true},  {"yaw_rate", false},
    {NULL, false},
};

/* Columns the numbers panel leaves to other panels (or that say nothing new). */
static bool num_skip_find(const char *name)
{
    static const char *const skip[] = {"t", "y", "xc", "yc", "phi_dot", "gait", "gait_step", "mode", NULL};
    for (int i = 0; skip[i]; i++)
        if (strcmp(skip[i], name) == 0)
            return true;
    for (int k = 1; k <= 16; k++) {
        int c = col(name);
        if (k <= 4 && (col_any(gate_names, k) == c || col_any(port_names, k) == c || col_any(pressure_names, k) == c ||
                       col_any(sensor_j_names, k) == c || col_any(sensor_p_names, k) == c))
            return true;
    }
    return false;
}

/* The column table is fixed at build time: look the answers up once. */
static bool num_skip(int c)
{
    static signed char cache[TM_COUNT];
    if (!cache[c])
        cache[c] = num_skip_find(telemetry_columns[c].name) ? 1 : -1;
    return cache[c] > 0;
}

/* V as it prints with DECIMALS places, a value that prints as zero without its sign: at rest the
 * panel read 'gamma -0.0000 deg', 'power -0.0000 W', the floor 'hdg -0.0' */
static double unsigned_zero(double v, int decimals)
{
    return fabs(v) < 0.5 * pow(10.0, -decimals) ? 0.0 : v;
}

static void num_line(int y, int x, int w, const char *label, double v, const char *unit)
{
    char buf[96];
    if (fabs(v) < 1e5)
        snprintf(buf, sizeof buf, "%-10s%+10.4f %s", label, unsigned_zero(v, 4), unit);
    else
        snprintf(buf, sizeof buf, "%-10s%+10.3e %s", label, v, unit);
    put_clip(y, x, w, buf);
}

/* An angle (rad) as degrees wrapped to (-180, 180] and the whole turns beside it: gamma at
 * -1028 deg reads "+52.00 deg -3 rev" (52 - 3 x 360 = -1028). */
/* DEG wrapped to (-180, 180], its whole turns in *TURNS (0 for one not finite or huge) */
static double deg_wrap(double deg, double *turns)
{
    *turns = 0.0;
    if (!isfinite(deg) || fabs(deg) > 3.6e11)
        return deg;
    double k = round(deg / 360.0), wrapped = deg - 360.0 * k;
    if (wrapped <= -180.0)
        wrapped += 360.0, k -= 1.0;
    *turns = k;
    return wrapped + 0.0;
}

static void num_angle(int y, int x, int w, const char *label, double rad)
{
    char buf[96];
    double deg = rad * RAD2DEG;
    if (!isfinite(deg) || fabs(deg) > 3.6e11) {
        snprintf(buf, sizeof buf, "%-8s%+.3g deg", label, deg);
    } else {
        double turns, wrapped = deg_wrap(deg, &turns);
        if (turns == 0.0)
            snprintf(buf, sizeof buf, "%-10s%+10.4f deg", label, unsigned_zero(wrapped, 4));
        else
            snprintf(buf, sizeof buf, "%-8s%+8.2f deg %+.0f rev", label, unsigned_zero(wrapped, 2), turns);
    }
    put_clip(y, x, w, buf);
}

static void draw_numbers(Ui *ui, const TmSample *s, Rect r)
{
    panel(r, "numbers");
    int y = r.y + 1, x = r.x + 1, w = r.w - 2, last = r.y + r.h - 2;
    /* the last row: the parameters a user changes most */
    int rows_for_values = last - y; /* keep one row for the parameters */
    int shown = 0;
    bool done[TM_COUNT] = {false};
    if (s->v[TM_SHADOW] > 0.5 && shown + 1 < rows_for_values) {
        /* the shadow model beside this one, in its colour (magenta on the cross-section and the
         * floor): this model minus the shadow */
        ink_on(C_S3, A_BOLD);
        num_line(y + shown++, x, w, "theta_gap", s->v[TM_THETA_GAP], "rad");
        num_line(y + shown++, x, w, "x_gap", s->v[TM_X_GAP], "m");
        ink_off(C_S3, A_BOLD);
        done[TM_SHADOW] = done[TM_THETA_GAP] = done[TM_X_GAP] = true;
    }
    for (const NumRow *n = num_rows; n->col && shown < rows_for_values; n++) {
        int c = col(n->col);
        if (c < 0)
            continue;
        done[c] = true;
        if (n->angle)
            num_angle(y + shown++, x, w, n->col, s->v[c]);
        else
            num_line(y + shown++, x, w, n->col, s->v[c], telemetry_columns[c].unit);
    }
    for (int c = 0; c < TM_COUNT && shown < rows_for_values; c++) {
        if (done[c] || num_skip(c))
            continue;
        if (strcmp(telemetry_columns[c].unit, "rad") == 0)
            num_angle(y + shown++, x, w, telemetry_columns[c].name, s->v[c]);
        else
            num_line(y + shown++, x, w, telemetry_columns[c].name, s->v[c], telemetry_columns[c].unit);
    }
    char buf[96];
    snprintf(buf, sizeof buf, "zeta %-6g R %-5g mc %g", ui->sim.robot.zeta, ui->sim.robot.R, ui->sim.robot.mc);
    ink_on(C_DIM, 0);
    put_clip(last, x, w, buf);
    ink_off(C_DIM, 0);
}

/* ---- plots ------------------------------------------------------------------------------ */

/* A plotted value as shown: angles (unit rad) in degrees, the rule of the whole screen. */
static double plot_value(const TmColumn *tc, double v)
{
    return strcmp(tc->unit, "rad") == 0 ? v * RAD2DEG : v;
}

static const char *plot_unit(const TmColumn *tc)
{
    return strcmp(tc->unit, "rad") == 0 ? "deg" : tc->unit;
}

/* The plot: each unit its own vertical axis (the first unit's labels on the left, the second's on
 * the right, in the colour of their series); with three units each series is scaled to its own
 * range and the title says so. */
static void draw_plot(Ui *ui, const TmSample *now, Rect r)
{
    static const int series_color[UI_PLOT_MAX] = {C_S1, C_S2, C_S3};
    panel(r, NULL);
    /* the axes: one per unit */
    int axis[UI_PLOT_MAX], naxes = 0;
    const char *axis_unit[UI_PLOT_MAX];
    int axis_first[UI_PLOT_MAX];
    for (int k = 0; k < ui->nplot; k++) {
        const char *u = plot_unit(&telemetry_columns[ui->plot_cols[k]]);
        int a = 0;
        while (a < naxes && strcmp(axis_unit[a], u) != 0)
            a++;
        if (a == naxes) {
            axis_unit[naxes] = u;
            axis_first[naxes] = k;
            naxes++;
        }
        axis[k] = a;
    }
    bool normalised = naxes > 2;
    if (normalised) {
        for (int k = 0; k < ui->nplot; k++)
            axis[k] = k, axis_first[k] = k;
        naxes = ui->nplot;
    }
    /* title: the series in their colours, and the span */
    int tx = r.x + 2;
    mvaddstr(r.y, tx, normalised ? " plot, normalised " : " plot ");
    tx += normalised ? 18 : 6;
    for (int i = 0; i < ui->nplot; i++) {
        const TmColumn *tc = &telemetry_columns[ui->plot_cols[i]];
        char t[64];
        snprintf(t, sizeof t, "%s%s [%s] ", ui->utf8 ? "\u2500\u2500" : "--", tc->name, plot_unit(tc));
        ink_on(series_color[i], A_BOLD);
        put_clip(r.y, tx, r.x + r.w - 2 - tx, t);
        ink_off(series_color[i], A_BOLD);
        tx += (int)strlen(t) - (ui->utf8 ? 4 : 0);
    }
    char span[48];
    snprintf(span, sizeof span, " last %g s (v: next set) ", ui->plot_span_s);
    if (tx + (int)strlen(span) < r.x + r.w - 2)
        put_clip(r.y, r.x + r.w - 2 - (int)strlen(span), (int)strlen(span), span);

    const int label_w = 9, right_w = naxes == 2 ? label_w : 0;
    int cw = r.w - 2 - label_w - right_w, ch = r.h - 2;
    if (cw < 4 || ch < 1)
        return;
    canvas_reset(&cv_plot, cw, ch);
    const TmRing *ring = &ui->sim.ring;
    double t_end = now->v[TM_T], span_s = ui->plot_span_s, t_start = t_end - span_s;
    /* the window: newest backwards while inside it */
    size_t first = ring->count;
    while (first > 0) {
        const TmSample *sm = tm_ring_get(ring, first - 1);
        if (sm->v[TM_T] < t_start)
            break;
        first--;
    }
    double lo[UI_PLOT_MAX] = {0}, hi[UI_PLOT_MAX] = {0}; /* zero always in view: the sign matters */
    for (int k = 0; k < ui->nplot; k++) {
        int c = ui->plot_cols[k], a = axis[k];
        const TmColumn *tc = &telemetry_columns[c];
        for (size_t i = first; i <= ring->count; i++) {
            double v = plot_value(tc, (i < ring->count ? tm_ring_get(ring, i) : now)->v[c]);
            if (isfinite(v)) {
                lo[a] = fmin(lo[a], v);
                hi[a] = fmax(hi[a], v);
            }
        }
    }
    /* ranges whose span, padding and positions all stay finite */
    for (int a = 0; a < naxes; a++) {
        lo[a] = fmax(lo[a], -1e300);
        hi[a] = fmin(hi[a], 1e300);
        if (hi[a] - lo[a] < 1e-9) {
            hi[a] += 1.0;
            lo[a] -= 1.0;
        }
        double pad = 0.05 * (hi[a] - lo[a]);
        hi[a] += pad;
        lo[a] -= pad;
    }
    int w = cv_plot.w, h = cv_plot.h;
    double zero_y = (hi[0] - 0.0) / (hi[0] - lo[0]) * (h - 1);
    for (int px = 0; px < w; px += 4)
        canvas_dotf(&cv_plot, px, zero_y, C_DIM);
    for (int k = 0; k < ui->nplot; k++) {
        int c = ui->plot_cols[k], a = axis[k];
        const TmColumn *tc = &telemetry_columns[c];
        double px0 = 0, py0 = 0;
        bool have = false;
        for (size_t i = first; i <= ring->count; i++) {
            const TmSample *sm = i < ring->count ? tm_ring_get(ring, i) : now;
            double px = (sm->v[TM_T] - t_start) / span_s * (w - 1);
            double py = (hi[a] - plot_value(tc, sm->v[c])) / (hi[a] - lo[a]) * (h - 1);
            if (!isfinite(py))
                continue;
            if (have)
                canvas_line(&cv_plot, px0, py0, px, py, series_color[k]);
            else
                canvas_dotf(&cv_plot, px, py, series_color[k]);
            px0 = px;
            py0 = py;
            have = true;
        }
    }
    canvas_blit(&cv_plot, stdscr, r.y + 1, r.x + 1 + label_w, ui->utf8);
    char lab[32];
    if (normalised) { /* each series its own range: no common scale to label */
        ink_on(C_DIM, 0);
        put_clip(r.y + 1, r.x + 1, label_w - 1, "   (max)");
        put_clip(r.y + r.h - 2, r.x + 1, label_w - 1, "   (min)");
        ink_off(C_DIM, 0);
        return;
    }
    for (int a = 0; a < naxes; a++) {
        int lx = a == 0 ? r.x + 1 : r.x + r.w - 1 - right_w;
        int pair = naxes == 2 ? series_color[axis_first[a]] : C_DIM;
        ink_on(pair, 0);
        snprintf(lab, sizeof lab, "%+8.3g", hi[a]);
        put_clip(r.y + 1, lx, label_w - 1, lab);
        snprintf(lab, sizeof lab, "%+8.3g", lo[a]);
        put_clip(r.y + r.h - 2, lx, label_w - 1, lab);
        if (naxes == 2 && r.h > 4) { /* the unit, beside its axis */
            snprintf(lab, sizeof lab, "%8.8s", axis_unit[a]);
            put_clip(r.y + 2, lx, label_w - 1, lab);
        }
        ink_off(pair, 0);
    }
    int zrow = r.y + 1 + (int)(lround(zero_y) / 4);
    ink_on(C_DIM, 0);
    if (zrow > r.y + 1 && zrow < r.y + r.h - 2)
        put_clip(zrow, r.x + 1, label_w - 1, "       0");
    ink_off(C_DIM, 0);
}

/* ---- floor path from above -------------------------------------------------------------- */

#define FLOOR_MAX_M 1e9 /* positions beyond this (a model blowing up) are left off the floor view */

/* A sample's position on the floor, false when it is not a usable number. */
static bool floor_xy(const TmSample *sm, bool planar, int cX, int cY, double *X, double *Y)
{
    *X = planar ? sm->v[TM_X] : sm->v[cX];
    *Y = planar ? 0.0 : sm->v[cY];
    return isfinite(*X) && isfinite(*Y) && fabs(*X) <= FLOOR_MAX_M && fabs(*Y) <= FLOOR_MAX_M;
}

/* Every input is read from the simulation, so nothing here may trust it: non-finite and absurd
 * positions are skipped, screen coordinates are taken relative to the view's centre (no huge
 * offsets cancelling), and every loop has an integer bound independent of the values. */
static void draw_floor(Ui *ui, const TmSample *now, Rect r)
{
    panel(r, "floor, from above");
    int cX = col("X"), cY = col("Y"), cH = col("heading");
    bool planar = cX < 0 || cY < 0;
    int ch = r.h - 3, cw = r.w - 2;
    if (ch < 2 || cw < 4)
        return;
    canvas_reset(&cv_floor, cw, ch);
    const TmRing *ring = &ui->sim.ring;
    size_t step = ring->count > 4000 ? ring->count / 4000 : 1; /* at most ~4000 path points a frame */
    double X, Y;
    bool have_now = floor_xy(now, planar, cX, cY, &X, &Y);
    /* the view: the path held and where the ball is now */
    double minx = INFINITY, maxx = -INFINITY, miny = INFINITY, maxy = -INFINITY;
    for (size_t i = 0; i < ring->count; i += step) {
        double px, py;
        if (!floor_xy(tm_ring_get(ring, i), planar, cX, cY, &px, &py))
            continue;
        minx = fmin(minx, px), maxx = fmax(maxx, px), miny = fmin(miny, py), maxy = fmax(maxy, py);
    }
    if (have_now)
        minx = fmin(minx, X), maxx = fmax(maxx, X), miny = fmin(miny, Y), maxy = fmax(maxy, Y);
    if (!(minx <= maxx)) /* nothing usable: an empty view round the origin */
        minx = maxx = miny = maxy = 0.0;
    double span = fmax(fmax(maxx - minx, maxy - miny) * 1.15, 2.0); /* m, <= 2.3e9 */
    int w = cv_floor.w, h = cv_floor.h;                              /* dots, >= 8 */
    double scale = fmin((w - 2) / span, (h - 2) / span);             /* dots per metre, same both ways, > 0 */
    double midx = 0.5 * (minx + maxx), midy = 0.5 * (miny + maxy);
#define FLOOR_SX(px) (w / 2.0 + ((px) - midx) * scale)
#define FLOOR_SY(py) (h / 2.0 - ((py) - midy) * scale)
    /* the grid: 1 m, or the power of ten that keeps its dots 3 or more apart */
    double grid = 1.0;
    for (int k = 0; k < 12 && grid * scale < 3.0; k++)
        grid *= 10.0;
    double gx0 = floor((midx - 0.5 * w / scale) / grid), gy0 = floor((midy - 0.5 * h / scale) / grid);
    int nx = (int)fmin(w / (grid * scale) + 2.0, 400.0), ny = (int)fmin(h / (grid * scale) + 2.0, 400.0);
    for (int i = 0; i <= nx; i++)
        for (int j = 0; j <= ny; j++)
            canvas_dotf(&cv_floor, FLOOR_SX((gx0 + i) * grid), FLOOR_SY((gy0 + j) * grid), C_DIM);
    /* the path, oldest first, up to the ball */
    double px0 = 0, py0 = 0;
    bool have = false;
    for (size_t i = 0; i <= ring->count; i += step) {
        double px, py;
        bool last = i >= ring->count;
        if (last ? !have_now : !floor_xy(tm_ring_get(ring, i), planar, cX, cY, &px, &py)) {
            have = false; /* a gap, not a line across it */
        } else {
            if (last)
                px = X, py = Y;
            double sx = FLOOR_SX(px), sy = FLOOR_SY(py);
            if (have)
                canvas_line(&cv_floor, px0, py0, sx, sy, C_FLOOR);
            px0 = sx, py0 = sy, have = true;
        }
        if (last)
            break;
        if (i + step > ring->count)
            i = ring->count - step; /* the next pass is the ball */
    }
    double hd = cH >= 0 ? now->v[cH] : 0.0;
    if (have_now && now->v[TM_SHADOW] > 0.5 && isfinite(hd)) {
        /* the shadow model's ball: planar, so along the heading by its gap */
        double g = now->v[TM_X_GAP];
        double sxr = planar ? now->v[TM_X_REF] : X - g * cos(hd), syr = planar ? 0.0 : Y - g * sin(hd);
        if (isfinite(sxr) && isfinite(syr) && fabs(sxr - X) < span && fabs(syr - Y) < span)
            canvas_circle(&cv_floor, FLOOR_SX(sxr), FLOOR_SY(syr), fmax(ui->sim.robot.R * scale, 1.5), C_S3);
    }
    if (have_now) {
        double bx = FLOOR_SX(X), by = FLOOR_SY(Y);
        canvas_circle(&cv_floor, bx, by, fmax(ui->sim.robot.R * scale, 1.5), C_SHELL);
        if (isfinite(hd))
            canvas_line(&cv_floor, bx, by, bx + 6.0 * cos(hd), by - 6.0 * sin(hd), C_CORE);
    }
#undef FLOOR_SX
#undef FLOOR_SY
    canvas_blit(&cv_floor, stdscr, r.y + 1, r.x + 1, ui->utf8);
    char buf[256], xy[64], hdg[64];
    double Xs = planar ? now->v[TM_X] : now->v[cX], Ys = planar ? 0.0 : now->v[cY];
    if (fabs(Xs) < 1e6 && fabs(Ys) < 1e6)
        snprintf(xy, sizeof xy, "X %+.2f Y %+.2f", unsigned_zero(Xs, 2), unsigned_zero(Ys, 2));
    else /* also nan, inf */
        snprintf(xy, sizeof xy, "X %+.3g Y %+.3g", Xs, Ys);
    /* the heading as every wound-up angle on screen: wrapped, its turns beside it (it read
     * 'hdg +189.' at 80x24, unwrapped and cut) */
    double turns, hdeg = unsigned_zero(deg_wrap(hd * RAD2DEG, &turns), 1);
    if (turns != 0.0)
        snprintf(hdg, sizeof hdg, "%+.1f deg %+.0f rev", hdeg, turns);
    else
        snprintf(hdg, sizeof hdg, "%+.1f deg", hdeg);
    /* the most that fits, whole: grid and units go first */
    snprintf(buf, sizeof buf, "%s m  hdg %s  grid %g m%s", xy, hdg, grid, planar ? "  (planar)" : "");
    if ((int)strlen(buf) > cw)
        snprintf(buf, sizeof buf, "%s m  hdg %s", xy, hdg);
    if ((int)strlen(buf) > cw)
        snprintf(buf, sizeof buf, "%s  hdg %s", xy, hdg);
    if ((int)strlen(buf) > cw)
        snprintf(buf, sizeof buf, "%s  hdg %+.1f", xy, hdeg);
    if ((int)strlen(buf) > cw)
        snprintf(buf, sizeof buf, "%s hdg %+.0f", xy, hdeg);
    ink_on(C_DIM, 0);
    put_clip(r.y + r.h - 2, r.x + 1, cw, buf);
    ink_off(C_DIM, 0);
}

/* ---- gait panel ------------------------------------------------------------------------- */

/* A turning gait: its name, its steps with the current one highlighted, what it reads and aims
 * at; below it, a planar gait that runs with it (turn, heading), one line. */
static void draw_turning_gait(Ui *ui, const TmSample *s, Rect r)
{
    GaitTurnStatus st;
    gaits_turn_status(&ui->sim, &st);
    int y = r.y + 1, x = r.x + 1, w = r.w - 2, bottom = r.y + r.h - 1;
    char buf[200];
    int ti = ival(s->v[TM_TGAIT]), si = ival(s->v[TM_TGAIT_STEP]);
    const char *name = st.name ? st.name : "";
    const double deg = 180.0 / M_PI;
    /* short lines first: the panel may be 30 columns wide */
    if (strcmp(name, "angular") == 0)
        snprintf(buf, sizeof buf, "angular %+.1f deg", st.target * deg);
    else if (strcmp(name, "heading") == 0)
        snprintf(buf, sizeof buf, "heading to %+.1f deg", st.target * deg);
    else
        snprintf(buf, sizeof buf, "%s", name);
    put_clip(y++, x, w, buf);
    if (strcmp(name, "angular") == 0)
        snprintf(buf, sizeof buf, "IMU %+.1f deg, %d move%s", st.heading_imu * deg, st.moves, st.moves == 1 ? "" : "s");
    else
        snprintf(buf, sizeof buf, "IMU %+.1f deg, core %+.3f m", st.heading_imu * deg, st.offset);
    if (y < bottom)
        put_clip(y++, x, w, buf);
    for (int k = 0; gait_turn_step_name(ti, k) && y < bottom - 1; k++) {
        bool cur = k == si - 1;
        snprintf(buf, sizeof buf, "%c%s", cur ? '>' : ' ', gait_turn_step_name(ti, k));
        if (cur)
            ink_on(C_HIGHLIGHT, 0);
        put_clip(y++, x, w, buf);
        if (cur)
            ink_off(C_HIGHLIGHT, 0);
    }
    int gi = ival(s->v[TM_GAIT]);
    if (gi >= 1 && gi <= gait_count() && y < bottom) {
        const GaitDef *d = &gait_defs[gi - 1];
        int pi = ival(s->v[TM_GAIT_STEP]) - 1;
        snprintf(buf, sizeof buf, "+ %s: %s", d->name, pi >= 0 && pi < d->nstates ? d->states[pi].name : "");
        ink_on(C_DIM, 0);
        put_clip(y++, x, w, buf);
        ink_off(C_DIM, 0);
    }
}

/* One row of gate functions and port modes, G1..G4 then P1..P4: in columns (32 wide) or packed. */
static void gait_valves_line(char *buf, size_t n, bool wide, const char *label, const char *const g[GAIT_NJ],
                             const char *const p[GAIT_NJ])
{
    if (wide)
        snprintf(buf, n, "%-4s%-4s%-4s%-4s%-4s%-3s%-3s%-3s%-3s", label, g[0], g[1], g[2], g[3], p[0], p[1], p[2], p[3]);
    else
        snprintf(buf, n, "%s G %s %s %s %s P %s %s %s %s", label, g[0], g[1], g[2], g[3], p[0], p[1], p[2], p[3]);
}

/* A planar gait: what runs and how far (cycles), the state now with how long it has been in it
 * and what ends it (the sensor bit it waits on and its value), the gates and ports as set now,
 * the other states around it, and Table 2.2 as this gait applies it (mirrored for reverse). */
static void draw_gait(Ui *ui, const TmSample *s, Rect r)
{
    GaitStatus st;
    gaits_status(&ui->sim, &st);
    bool turning = ival(s->v[TM_TGAIT]) > 0;
    panel(r, !turning && st.def && st.def->mirror && st.def->shows_table ? "gait (Table 2.2 mirrored)" : "gait");
    if (turning) {
        draw_turning_gait(ui, s, r);
        return;
    }
    int y = r.y + 1, x = r.x + 1, w = r.w - 2, bottom = r.y + r.h - 1;
    char buf[200];
    const GaitDef *d = st.def;
    if (!d) {
        put_clip(y++, x, w, "no gait: W forward, S reverse,");
        if (y < bottom)
            put_clip(y++, x, w, "a/d turn, j jump, Backspace stop");
        if (st.last && st.last[0] && y < bottom)
            put_clip(y++, x, w, st.last);
        return;
    }
    char push[32] = "";
    if (st.push < 1.0)
        snprintf(push, sizeof push, ", push %.0f%%", 100.0 * st.push);
    snprintf(buf, sizeof buf, "%s: %d cycle%s done%s%s", d->name, st.cycles, st.cycles == 1 ? "" : "s",
             st.retries ? ", repeating" : "", push);
    put_clip(y++, x, w, buf);
    const GaitState *cs = &d->states[st.state];
    int avail = bottom - y;
    int details = 3; /* time and exit; the bit waited on; the valves as set */
    bool table = d->shows_table && avail >= details + 1 + 6 + 1;
    int rows = avail - details - (table ? 6 : 0);
    if (rows < 1)
        rows = 1;
    /* the states, the current one highlighted and always shown */
    int first = st.state - rows / 2;
    if (first > d->nstates - rows)
        first = d->nstates - rows;
    if (first < 0)
        first = 0;
    for (int k = first; k < d->nstates && k < first + rows && y < bottom; k++) {
        bool cur = k == st.state;
        char name[160];
        gait_state_name(d, &d->states[k], name, sizeof name);
        snprintf(buf, sizeof buf, "%c%s", cur ? '>' : ' ', name);
        if (cur)
            ink_on(C_HIGHLIGHT, 0);
        put_clip(y++, x, w, buf);
        if (cur)
            ink_off(C_HIGHLIGHT, 0);
    }
    char ex[64];
    gait_exit_short(d, cs, ex, sizeof ex);
    snprintf(buf, sizeof buf, " %.2f s, %s", st.t_state, ex);
    if (cs->timeout > 0.0 && (int)strlen(buf) + 12 <= w) {
        size_t len = strlen(buf);
        snprintf(buf + len, sizeof buf - len, " (max %g s)", cs->timeout);
    }
    if (y < bottom)
        put_clip(y++, x, w, buf);
    /* the sensor bits: the one the state waits on first */
    int k;
    bool port;
    char bits[2][8];
    for (int i = 0; i < GAIT_NJ; i++) {
        bits[0][i] = s->v[TM_S_J1 + i] > 0.5 ? '1' : '0';
        bits[1][i] = s->v[TM_S_P1 + i] > 0.5 ? '1' : '0';
    }
    bits[0][GAIT_NJ] = bits[1][GAIT_NJ] = '\0';
    if (gait_exit_sensor(d, cs, &k, &port))
        snprintf(buf, sizeof buf, " waits %c%d=%d  J %s  P %s", port ? 'P' : 'J', k + 1,
                 s->v[(port ? TM_S_P1 : TM_S_J1) + k] > 0.5, bits[0], bits[1]);
    else
        snprintf(buf, sizeof buf, " sensors J1-4 %s P1-4 %s", bits[0], bits[1]);
    if (y < bottom)
        put_clip(y++, x, w, buf);
    /* what is applied now, read back from the model */
    const char *g[GAIT_NJ], *p[GAIT_NJ];
    for (int i = 0; i < GAIT_NJ; i++) {
        g[i] = tn_gate_fn_name(ival(s->v[TM_G1 + i]));
        p[i] = tn_port_mode_name(ival(s->v[TM_P1M + i]));
    }
    bool wide = w >= 32;
    gait_valves_line(buf, sizeof buf, wide, "set", g, p);
    if (y < bottom) {
        ink_on(0, A_BOLD);
        put_clip(y++, x, w, buf);
        ink_off(0, A_BOLD);
    }
    if (!table || y + 6 > bottom)
        return;
    static const char *const gh[GAIT_NJ] = {"G1", "G2", "G3", "G4"}, *const ph[GAIT_NJ] = {"P1", "P2", "P3", "P4"};
    if (wide)
        gait_valves_line(buf, sizeof buf, wide, "2.2", gh, ph);
    else
        snprintf(buf, sizeof buf, "Table 2.2%s:", d->mirror ? ", mirrored" : "");
    ink_on(C_DIM, 0);
    put_clip(y++, x, w, buf);
    ink_off(C_DIM, 0);
    for (int m = 1; m <= 5 && y < bottom; m++) {
        gait_table_row(d, m, g, p);
        char label[8];
        snprintf(label, sizeof label, "%c", gait_mode_letters[m - 1]);
        gait_valves_line(buf, sizeof buf, wide, label, g, p);
        size_t n = strlen(buf);
        snprintf(buf + n, sizeof buf - n, " %s", gait_table22[m - 1].core);
        bool cur = st.mode == m;
        if (cur)
            ink_on(C_HIGHLIGHT, 0);
        put_clip(y++, x, w, buf);
        if (cur)
            ink_off(C_HIGHLIGHT, 0);
    }
}

/* ---- turner tube, seen from behind ------------------------------------------------------ */

/* Shell frame (turning.h): x forward, y along the axle (left), z up at rest; the shell rolls
 * about y by theta.  Seen from behind, the screen shows world y (left on the left) and z (up),
 * the whole picture tilted by the lean. */
static void behind_xy(double theta, double lean, const double b[3], double cx, double cy, double scale, double *sx,
                      double *sy)
{
    double y = b[1], z = -b[0] * sin(theta) + b[2] * cos(theta);
    double yl = y * cos(lean) - z * sin(lean), zl = y * sin(lean) + z * cos(lean);
    *sx = cx - yl * scale;
    *sy = cy - zl * scale;
}

static void draw_turner(Ui *ui, const TmSample *s, Rect r)
{
    panel(r, "turner tube, from behind");
    int cl = col("lean"), chx = col("ht_x"), chy = col("ht_y"), chz = col("ht_z");
    int ch = r.h - 3, cw = r.w - 2;
    if (ch < 2 || cw < 4)
        return;
    canvas_reset(&cv_turn, cw, ch);
    const Robot *rb = &ui->sim.robot;
    int w = cv_turn.w, h = cv_turn.h;
    double Rpx = fmin((h - 3) / 2.0, (w - 2) / 2.0), cxp = w / 2.0, cyp = h - 3 - Rpx;
    double lean = sval(s, cl), theta = s->v[TM_THETA], scale = Rpx / rb->R;
    canvas_line(&cv_turn, 0, cyp + Rpx + 1, w - 1, cyp + Rpx + 1, C_FLOOR);
    canvas_circle(&cv_turn, cxp, cyp, Rpx, C_SHELL);
    /* the axle, and the turner tube as the shell carries it round */
    double a0[3] = {0, rb->R, 0}, a1[3] = {0, -rb->R, 0}, x0, y0, x1, y1;
    behind_xy(theta, lean, a0, cxp, cyp, scale, &x0, &y0);
    behind_xy(theta, lean, a1, cxp, cyp, scale, &x1, &y1);
    canvas_line(&cv_turn, x0, y0, x1, y1, C_DIM);
    double prevx = 0, prevy = 0;
    for (int k = 0; k <= 48; k++) {
        double p[3], sx, sy;
        turn_ht_point(rb, 2.0 * M_PI * k / 48, p);
        behind_xy(theta, lean, p, cxp, cyp, scale, &sx, &sy);
        if (k)
            canvas_line(&cv_turn, prevx, prevy, sx, sy, C_TUBE);
        prevx = sx, prevy = sy;
    }
    /* the forwarder core, and the turner core */
    double fc[3] = {-rb->r * sin(s->v[TM_GAMMA]), 0, -rb->r * cos(s->v[TM_GAMMA])}, sx, sy;
    behind_xy(theta, lean, fc, cxp, cyp, scale, &sx, &sy);
    canvas_disc(&cv_turn, sx, sy, 1.2, C_DIM);
    if (chx >= 0 && chy >= 0 && chz >= 0) {
        double tc[3] = {s->v[chx], s->v[chy], s->v[chz]};
        behind_xy(theta, lean, tc, cxp, cyp, scale, &sx, &sy);
        canvas_disc(&cv_turn, sx, sy, fmax(rb->rc * scale, 2.2), C_CORE);
    }
    canvas_blit(&cv_turn, stdscr, r.y + 1, r.x + 1, ui->utf8);
    char buf[96];
    int cs = col("ht_s");
    snprintf(buf, sizeof buf, "lean %+.2f deg  turner s %+.3f m", lean * RAD2DEG, sval(s, cs));
    put_clip(r.y + r.h - 2, r.x + 1, cw, buf);
}

/* ---- messages ------------------------------------------------------------------------- */

static void draw_messages(Ui *ui, Rect r)
{
    ink_on(C_DIM, 0);
    mvhline(r.y, 0, ACS_HLINE, r.w);
    ink_off(C_DIM, 0);
    char title[64];
    snprintf(title, sizeof title, " messages%s ", ui->msg_scroll ? " (scrolled back: PgDn)" : "");
    ink_on(0, A_BOLD);
    put_clip(r.y, 2, r.w - 4, title);
    ink_off(0, A_BOLD);
    int rows = r.h - 1, w = r.w - 1;
    if (rows < 1 || w < 10)
        return;
    /* newest at the bottom; long lines wrap at blanks */
    int y = r.y + r.h - 1;
    int idx = ui->msg_count - 1 - ui->msg_scroll;
    while (y > r.y && idx >= 0) {
        const UiMsg *m = &ui->msgs[(ui->msg_head + idx) % UI_MSG_CAP];
        int st[64], ln[64], ind;
        int pieces = wrap_text(m->text, w, st, ln, 64, &ind);
        if (pieces > 64)
            pieces = 64;
        for (int p = pieces - 1; p >= 0 && y > r.y; p--, y--) {
            if (m->kind == OUT_ERROR)
                ink_on(C_ERROR, A_BOLD);
            int x = 1 + (p ? ind : 0);
            put_clip(y, x, ln[p] < w - (x - 1) ? ln[p] : w - (x - 1), m->text + st[p]);
            if (m->kind == OUT_ERROR)
                ink_off(C_ERROR, A_BOLD);
        }
        idx--;
    }
}

/* ---- overlays ------------------------------------------------------------------------- */

static void draw_pager(Ui *ui)
{
    UiPager *pg = &ui->pager;
    int maxw = 20;
    for (int i = 0; i < pg->n; i++)
        if ((int)strlen(pg->lines[i]) > maxw)
            maxw = (int)strlen(pg->lines[i]);
    int w = maxw + 4 < COLS - 2 ? maxw + 4 : COLS - 2;
    if ((int)strlen(pg->title) + 6 > w)
        w = (int)strlen(pg->title) + 6 < COLS - 2 ? (int)strlen(pg->title) + 6 : COLS - 2;
    /* the lines wrapped at the pager's width: the rows it scrolls through */
    int tw = w - 4, total = 0;
    for (int i = 0; i < pg->n; i++) {
        int st, ln, ind;
        total += wrap_text(pg->lines[i], tw, &st, &ln, 0, &ind);
    }
    int h = total + 3 < LINES - 2 ? total + 3 : LINES - 2;
    Rect r = {(LINES - h) / 2, (COLS - w) / 2, h, w};
    for (int y = r.y; y < r.y + r.h; y++)
        mvhline(y, r.x, ' ', r.w);
    panel(r, pg->title);
    int rows = r.h - 3;
    if (pg->top > total - rows)
        pg->top = total - rows > 0 ? total - rows : 0;
    int row = 0;
    for (int i = 0; i < pg->n && row < pg->top + rows; i++) {
        int st[64], ln[64], ind;
        int pieces = wrap_text(pg->lines[i], tw, st, ln, 64, &ind);
        for (int p = 0; p < pieces && p < 64; p++, row++) {
            if (row < pg->top || row >= pg->top + rows)
                continue;
            int x = r.x + 2 + (p ? ind : 0);
            put_clip(r.y + 1 + row - pg->top, x, ln[p] < r.x + r.w - 2 - x ? ln[p] : r.x + r.w - 2 - x,
                     pg->lines[i] + st[p]);
        }
    }
    char foot[128];
    int first = total ? pg->top + 1 : 0, last = pg->top + rows < total ? pg->top + rows : total;
    /* whole, shorter where it is narrow (it was cut: 'any other key clos') */
    static const char *const keys[] = {"   Up/Down PgUp/PgDn scroll, : command line, any other key closes",
                                       "  Up/Down PgUp/PgDn scroll  : command line  other keys close",
                                       "  Up/Dn PgUp/PgDn  : cmd  other keys close"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        snprintf(foot, sizeof foot, "%d-%d of %d%s", first, last, total, keys[i]);
        if ((int)strlen(foot) <= r.w - 4)
            break;
    }
    ink_on(C_DIM, 0);
    put_clip(r.y + r.h - 2, r.x + 2, r.w - 4, foot);
    ink_off(C_DIM, 0);
}

static void draw_too_small(void)
{
    char buf[128];
    snprintf(buf, sizeof buf, "terminal too small: %dx%d; the dashboard needs %dx%d", COLS, LINES, DASH_MIN_COLS,
             DASH_MIN_ROWS);
    int y = LINES / 2, x = (COLS - (int)strlen(buf)) / 2;
    put_clip(y, x > 0 ? x : 0, COLS, buf);
    const char *how = "enlarge it, or press q to quit"; /* centred under it (it stood at the margin) */
    int hx = (COLS - (int)strlen(how)) / 2;
    put_clip(y + 1 < LINES ? y + 1 : y, hx > 0 ? hx : 0, COLS, how);
}

/* ---- the frame -------------------------------------------------------------------------- */

void dash_draw(Ui *ui)
{
    erase();
    if (COLS < DASH_MIN_COLS || LINES < DASH_MIN_ROWS) {
        curs_set(0);
        draw_too_small();
        if (cmdline_is_open()) {
            int cx = cmdline_draw(stdscr, LINES - 1, COLS);
            move(LINES - 1, cx);
            curs_set(1);
        }
        return;
    }
    TmSample s;
    sim_sample(&ui->sim, &s);
    int H = LINES, W = COLS;
    int extra = H - DASH_MIN_ROWS;
    int top_h = 11 + extra / 2, plot_h = 7 + extra / 4;
    int msg_h = H - 2 - top_h - plot_h; /* includes its title rule */
    msg_rows = msg_h - 1;

    draw_status(ui);
    /* The top row: the cross-section, then the panels the layout asks for, in its order of
     * priority, as many as fit (the cross-section gives up to 20 columns for them). */
    enum { P_NUM, P_GAIT, P_FLOOR, P_TURN, P_N };
    static const int pmin[P_N] = {30, 30, 30, 30};
    bool gait_runs = s.v[TM_GAIT] > 0 || s.v[TM_TGAIT] > 0;
    int order[P_N], n = 0;
    switch (ui->layout) {
    case UI_LAYOUT_NUMBERS:
        order[n++] = P_NUM, order[n++] = P_FLOOR, order[n++] = P_GAIT;
        break;
    case UI_LAYOUT_GAIT:
        order[n++] = P_NUM, order[n++] = P_GAIT, order[n++] = P_FLOOR;
        break;
    default:
        if (gait_runs)
            order[n++] = P_GAIT;
        order[n++] = P_FLOOR, order[n++] = P_NUM;
        break;
    }
    order[n++] = P_TURN;
    int xsec_w = 2 * (top_h - 2) + 2;
    if (xsec_w > W / 3)
        xsec_w = W / 3;
    bool shown[P_N] = {false};
    int used = 0, nflex = 0;
    for (int i = 0; i < n; i++) {
        int p = order[i];
        if ((p == P_GAIT && !gait_runs) || (p == P_TURN && col("lean") < 0))
            continue;
        /* the turner view only where the cross-section keeps its size */
        int room = W - (p == P_TURN ? xsec_w : 20) - used;
        if (room < pmin[p])
            continue;
        shown[p] = true;
        used += pmin[p];
        nflex += p != P_NUM;
    }
    if (xsec_w > W - used)
        xsec_w = W - used;
    draw_xsec(ui, &s, (Rect){1, 0, top_h, xsec_w});
    int x0 = xsec_w, spare = W - xsec_w - used, k = 0;
    for (int p = 0; p < P_N; p++) {
        if (!shown[p])
            continue;
        int w = pmin[p];
        if (p != P_NUM && nflex > 0) {
            w += spare / nflex + (k < spare % nflex ? 1 : 0);
            k++;
        } else if (p == P_NUM && nflex == 0) {
            w += spare;
        }
        Rect rr = {1, x0, top_h, w};
        if (p == P_NUM)
            draw_numbers(ui, &s, rr);
        else if (p == P_GAIT)
            draw_gait(ui, &s, rr);
        else if (p == P_FLOOR)
            draw_floor(ui, &s, rr);
        else
            draw_turner(ui, &s, rr);
        x0 += w;
    }
    draw_plot(ui, &s, (Rect){1 + top_h, 0, plot_h, W});
    draw_messages(ui, (Rect){1 + top_h + plot_h, 0, msg_h, W});
    draw_bottom(ui, H - 1);
    if (ui->pager.open)
        draw_pager(ui);
    if (cmdline_is_open() && !ui->pager.open) {
        int cx = cmdline_draw(stdscr, H - 1, W);
        move(H - 1, cx);
        curs_set(1);
    } else {
        curs_set(0);
    }
}
