/* wall_series.h - reference values for a sphere of radius 1 whose centre is at height h
 * above a no-slip wall (shared notes, validation section 3). */
#ifndef HOOKSWIM_WALL_SERIES_H
#define HOOKSWIM_WALL_SERIES_H

#include <math.h>

/* Normal translation, exact (Brenner 1961): F / (6 pi mu a U).  The terms fall like
 * exp(-2 n arccosh h): a few hundred suffice down to gaps of a few thousandths. */
static inline double hs_brenner(double h)
{
    double al = acosh(h), s = 0;
    for (int n = 1; n < 2000; n++) {
        double t = n * (n + 1.0) / ((2 * n - 1.0) * (2 * n + 3.0)) *
                   ((2 * sinh((2 * n + 1) * al) + (2 * n + 1) * sinh(2 * al)) /
                        (4 * pow(sinh((n + 0.5) * al), 2) - pow((2 * n + 1) * sinh(al), 2)) - 1);
        s += t;
        if (fabs(t) < 1e-16 * fabs(s)) break;
    }
    return 4.0 / 3.0 * sinh(al) * s;
}

/* Rotation about the wall normal, exact (Jeffery 1915): T / (8 pi mu a^3 Omega). */
static inline double hs_jeffery(double h)
{
    double al = acosh(h), s = 0;
    for (int n = 1; n < 400; n++) s += pow(1 / sinh(n * al), 3);
    return pow(sinh(al), 3) * s;
}

/* Parallel translation, far field (Faxen): F / (6 pi mu a U). */
static inline double hs_faxen(double h)
{
    double x = 1 / h;
    return 1 / (1 - 9 * x / 16 + x * x * x / 8 - 45 * pow(x, 4) / 256 - pow(x, 5) / 16);
}

#endif
