// The C++ side of numfmt.h: {fmt}'s shortest round-trip formatting (Dragonbox) and its %.Ng.
// Compiled format strings: no parsing per number, no allocation, no exceptions.
#include "numfmt.h"

#include <cmath>

#include <fmt/compile.h>
#include <fmt/format.h>

extern "C" int numfmt_double(char *buf, double v, int digits)
{
    char *end;
    if (std::isnan(v)) // {fmt} writes "-nan" for a NaN with its sign bit set: a NaN has no sign here
        end = fmt::format_to(buf, FMT_COMPILE("nan"));
    else if (digits <= 0)
        end = fmt::format_to(buf, FMT_COMPILE("{}"), v);
    else
        end = fmt::format_to(buf, FMT_COMPILE("{:.{}g}"), v, digits > NUMFMT_DIGITS ? NUMFMT_DIGITS : digits);
    *end = '\0';
    return static_cast<int>(end - buf);
}
