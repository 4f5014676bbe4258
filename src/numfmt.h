/* Numbers as text for CSV and recordings: the C side of a shim over the {fmt} library (Dragonbox,
 * shortest round trip), like b2shim.h over Box2D.  The only C++ behind it is src/numfmt.cc. */
#ifndef RR_NUMFMT_H
#define RR_NUMFMT_H

#ifdef __cplusplus
extern "C" {
#endif

#define NUMFMT_MAX 32     ///< bytes numfmt_double may write, its NUL included
#define NUMFMT_DIGITS 17  ///< significant digits that always read back to the same double

/// Writes v into buf (NUMFMT_MAX bytes) and returns the length, NUL not counted.
/// digits 0: the shortest text that strtod reads back to the same double ("0.1", "1e-05",
/// "0.30000000000000004"); 1..17: that many significant digits in the shape of printf's %.Ng.
/// Either way -0 is "-0", infinities "inf" and "-inf", a NaN "nan" (whatever its sign bit).
int numfmt_double(char *buf, double v, int digits);

#ifdef __cplusplus
}
#endif

#endif
