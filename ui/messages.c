#include "messages.h"

#include <curses.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dash.h"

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
    ui->msg_serial++;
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

void ui_print(void *user, OutKind kind, const char *text)
{
    ui_message(user, kind, text);
}

void ui_messages_scroll(Ui *ui, int pages)
{
    int page = dash_message_rows() > 1 ? dash_message_rows() - 1 : 1;
    ui->msg_scroll += pages * page;
    if (ui->msg_scroll > ui->msg_count - dash_message_rows())
        ui->msg_scroll = ui->msg_count - dash_message_rows();
    if (ui->msg_scroll < 0)
        ui->msg_scroll = 0;
}

void ui_messages_clear(Ui *ui)
{
    ui->msg_count = ui->msg_scroll = 0;
}

/* ---- the pager ------------------------------------------------------------------------- */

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

void ui_pager_key(Ui *ui, int key)
{
    int page = LINES > 8 ? LINES - 8 : 1;
    switch (key) {
    case KEY_UP: case 'k': ui->pager.top--; break;
    case KEY_DOWN: case 'j': ui->pager.top++; break;
    case KEY_PPAGE: ui->pager.top -= page; break;
    case KEY_NPAGE: case ' ': ui->pager.top += page; break;
    case KEY_HOME: ui->pager.top = 0; break;
    case KEY_END: ui->pager.top = 64 * ui->pager.n; break;
    default: ui_pager_close(ui); break;
    }
    /* the upper bound is the wrapped rows', known when it is drawn (dash.c) */
    if (ui->pager.top > 64 * ui->pager.n)
        ui->pager.top = 64 * ui->pager.n;
    if (ui->pager.top < 0)
        ui->pager.top = 0;
}

void ui_pager_free(Ui *ui)
{
    ui_pager_close(ui);
    free(ui->pager.lines);
    ui->pager.lines = NULL;
    ui->pager.cap = 0;
}
