/* wide-character curses (waddnwstr) and wcwidth */
#define _XOPEN_SOURCE 700
#define NCURSES_WIDECHAR 1

#include "plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

void canvas_init(Canvas *c)
{
    memset(c, 0, sizeof *c);
}

void canvas_free(Canvas *c)
{
    free(c->dots);
    free(c->color);
    canvas_init(c);
}

int canvas_reset(Canvas *c, int cols, int rows)
{
    if (cols < 1)
        cols = 1;
    if (rows < 1)
        rows = 1;
    int n = cols * rows;
    if (n > c->cap) {
        unsigned char *d = realloc(c->dots, (size_t)n), *k;
        if (!d)
            return -1;
        c->dots = d;
        k = realloc(c->color, (size_t)n);
        if (!k)
            return -1;
        c->color = k;
        c->cap = n;
    }
    c->cols = cols;
    c->rows = rows;
    c->w = cols * 2;
    c->h = rows * 4;
    memset(c->dots, 0, (size_t)n);
    memset(c->color, 0, (size_t)n);
    return 0;
}

/* Braille: dots 1-3 and 7 in the left column, 4-6 and 8 in the right (U+2800 + bits). */
static const unsigned char braille_bit[4][2] = {{0x01, 0x08}, {0x02, 0x10}, {0x04, 0x20}, {0x40, 0x80}};

void canvas_dot(Canvas *c, int x, int y, int color)
{
    if (x < 0 || y < 0 || x >= c->w || y >= c->h)
        return;
    int cell = (y / 4) * c->cols + x / 2;
    c->dots[cell] |= braille_bit[y % 4][x % 2];
    if (color)
        c->color[cell] = (unsigned char)color;
}

void canvas_dotf(Canvas *c, double x, double y, int color)
{
    /* also false for NaN; and lround must not see what an int cannot hold */
    if (!(x > -1.0 && y > -1.0 && x < c->w + 1.0 && y < c->h + 1.0))
        return;
    canvas_dot(c, (int)lround(x), (int)lround(y), color);
}

/* False when the box [x0, x1] x [y0, y1] (MARGIN dots wider each way) misses the canvas, and
 * for any NaN. */
static bool box_meets(const Canvas *c, double x0, double y0, double x1, double y1, double margin)
{
    return fmax(x0, x1) >= -margin && fmin(x0, x1) < c->w + margin && fmax(y0, y1) >= -margin &&
           fmin(y0, y1) < c->h + margin;
}

void canvas_line(Canvas *c, double x0, double y0, double x1, double y1, int color)
{
    if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1))
        return;
    if (!box_meets(c, x0, y0, x1, y1, 1.0))
        return;
    double dx = x1 - x0, dy = y1 - y0;
    double len = fmax(fabs(dx), fabs(dy));
    if (len > 4.0 * (c->w + c->h)) /* clip the absurd: nothing on screen is that long */
        return;
    /* from here every point is within len of the canvas: small numbers */
    int n = (int)ceil(len);
    if (n < 1)
        n = 1;
    for (int i = 0; i <= n; i++) {
        double t = (double)i / n;
        canvas_dotf(c, x0 + t * dx, y0 + t * dy, color);
    }
}

void canvas_circle(Canvas *c, double cx, double cy, double r, int color)
{
    if (!(r > 0.0) || r > 4.0 * (c->w + c->h) || !box_meets(c, cx - r, cy - r, cx + r, cy + r, 1.0))
        return;
    int n = (int)ceil(2.0 * M_PI * r * 1.5) + 8;
    for (int i = 0; i < n; i++) {
        double a = 2.0 * M_PI * i / n;
        canvas_dotf(c, cx + r * cos(a), cy + r * sin(a), color);
    }
}

void canvas_disc(Canvas *c, double cx, double cy, double r, int color)
{
    if (!(r >= 0.0) || r > c->w + c->h || !box_meets(c, cx - r, cy - r, cx + r, cy + r, 1.0))
        return;
    /* rows and columns clipped to the canvas: the loops stay within it whatever the centre */
    int y0 = (int)fmax(floor(cy - r), 0.0), y1 = (int)fmin(ceil(cy + r), c->h - 1.0);
    for (int y = y0; y <= y1; y++) {
        double dy = y - cy;
        double half = r * r - dy * dy;
        if (half < 0.0)
            continue;
        half = sqrt(half);
        int x0 = (int)fmax(ceil(cx - half), 0.0), x1 = (int)fmin(floor(cx + half), c->w - 1.0);
        for (int x = x0; x <= x1; x++)
            canvas_dot(c, x, y, color);
    }
    canvas_dotf(c, cx, cy, color);
}

static int popcount8(unsigned v)
{
    int n = 0;
    for (; v; v &= v - 1)
        n++;
    return n;
}

void canvas_blit(const Canvas *c, WINDOW *win, int y, int x, bool utf8)
{
    for (int r = 0; r < c->rows; r++) {
        wmove(win, y + r, x);
        for (int k = 0; k < c->cols; k++) {
            int cell = r * c->cols + k;
            unsigned bits = c->dots[cell];
            int pair = c->color[cell];
            if (!bits) {
                waddch(win, ' ');
                continue;
            }
            if (pair)
                wattron(win, COLOR_PAIR(pair));
            if (utf8) {
                wchar_t w[2] = {(wchar_t)(0x2800 + bits), 0};
                waddnwstr(win, w, 1);
            } else {
                /* ASCII: top half, bottom half or both */
                unsigned top = bits & (0x01 | 0x08 | 0x02 | 0x10), bottom = bits & (0x04 | 0x20 | 0x40 | 0x80);
                char ch = top && bottom ? (popcount8(bits) > 4 ? '#' : ':') : top ? '\'' : '.';
                waddch(win, (chtype)ch);
            }
            if (pair)
                wattroff(win, COLOR_PAIR(pair));
        }
    }
}
