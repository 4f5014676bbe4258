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

void canvas_line(Canvas *c, double x0, double y0, double x1, double y1, int color)
{
    if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1))
        return;
    double dx = x1 - x0, dy = y1 - y0;
    double len = fmax(fabs(dx), fabs(dy));
    if (len > 4.0 * (c->w + c->h)) /* clip the absurd: nothing on screen is that long */
        return;
    int n = (int)ceil(len);
    if (n < 1)
        n = 1;
    for (int i = 0; i <= n; i++) {
        double t = (double)i / n;
        canvas_dot(c, (int)lround(x0 + t * dx), (int)lround(y0 + t * dy), color);
    }
}

void canvas_circle(Canvas *c, double cx, double cy, double r, int color)
{
    if (!(r > 0.0) || r > 4.0 * (c->w + c->h))
        return;
    int n = (int)ceil(2.0 * M_PI * r * 1.5) + 8;
    for (int i = 0; i < n; i++) {
        double a = 2.0 * M_PI * i / n;
        canvas_dot(c, (int)lround(cx + r * cos(a)), (int)lround(cy + r * sin(a)), color);
    }
}

void canvas_disc(Canvas *c, double cx, double cy, double r, int color)
{
    if (!(r >= 0.0) || r > c->w + c->h)
        return;
    int y0 = (int)floor(cy - r), y1 = (int)ceil(cy + r);
    for (int y = y0; y <= y1; y++) {
        double dy = y - cy;
        double half = r * r - dy * dy;
        if (half < 0.0)
            continue;
        half = sqrt(half);
        for (int x = (int)ceil(cx - half); x <= (int)floor(cx + half); x++)
            canvas_dot(c, x, y, color);
    }
    canvas_dot(c, (int)lround(cx), (int)lround(cy), color);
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
