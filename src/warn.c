#include "warn.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void warn_reset(WarnQueue *w)
{
    w->raised = 0;
}

bool warn_raised(const WarnQueue *w, WarnId id)
{
    return (w->raised & (unsigned)id) != 0;
}

bool warn_once(WarnQueue *w, WarnId id, const char *fmt, ...)
{
    if (warn_raised(w, id))
        return false;
    w->raised |= (unsigned)id;
    if (w->count == WARN_QUEUE) {
        w->dropped++;
        return false;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w->text[(w->head + w->count) % WARN_QUEUE], WARN_TEXT, fmt, ap);
    va_end(ap);
    w->count++;
    return true;
}

int warn_take(WarnQueue *w, char *buf, size_t bufsz)
{
    if (w->count == 0)
        return 0;
    snprintf(buf, bufsz, "%s", w->text[w->head]);
    w->head = (w->head + 1) % WARN_QUEUE;
    w->count--;
    return 1;
}
