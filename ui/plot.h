/* A dot canvas drawn as Unicode braille (2 x 4 dots per cell), or as ASCII when the terminal has
 * no UTF-8: lines, circles, discs in a few colours; and a scrolling time plot built on it. */
#ifndef RR_PLOT_H
#define RR_PLOT_H

#include <curses.h>
#include <stdbool.h>

typedef struct Canvas {
    int cols, rows;         ///< size in cells
    int w, h;               ///< size in dots: 2 cols x 4 rows per cell
    unsigned char *dots;    ///< one bit per dot, per cell: braille bit order
    unsigned char *color;   ///< colour pair per cell (last drawn wins), 0 = default
    int cap;
} Canvas;

void canvas_init(Canvas *c);
void canvas_free(Canvas *c);
/// Resizes (cells) and clears.
int canvas_reset(Canvas *c, int cols, int rows);
/// Dot (x, y), y downward from the top; outside is ignored.
void canvas_dot(Canvas *c, int x, int y, int color);
/// The dot nearest (x, y); outside, NaN and infinities are ignored.
void canvas_dotf(Canvas *c, double x, double y, int color);
/* Lines, circles and discs ignore NaN, infinities and whatever lies off the canvas or is absurdly
 * large for it: their loops are bounded by the canvas size, not by the values. */
void canvas_line(Canvas *c, double x0, double y0, double x1, double y1, int color);
void canvas_circle(Canvas *c, double cx, double cy, double r, int color);
void canvas_disc(Canvas *c, double cx, double cy, double r, int color);
/// Draws the canvas at (y, x) of WIN.  ASCII fallback when !utf8.
void canvas_blit(const Canvas *c, WINDOW *win, int y, int x, bool utf8);

#endif
