/* test_util.h - a tiny test harness in the manner of gsl_test: each check prints one
 * line, and hs_test_summary() ends main with the count and the exit status. */
#ifndef HOOKSWIM_TEST_UTIL_H
#define HOOKSWIM_TEST_UTIL_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int hs_test_failed, hs_test_passed;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 0)))
#endif
static inline void hs_test_report(int ok, const char *fmt, va_list ap)
{
    printf("%s ", ok ? "PASS:" : "FAIL:");
    vprintf(fmt, ap);
    printf("\n");
    if (ok) hs_test_passed++;
    else hs_test_failed++;
}

/* Passes when cond holds. */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static inline void hs_test(int cond, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    hs_test_report(cond, fmt, ap);
    va_end(ap);
}

/* Passes when |result - expected| <= tol |expected|; prints both and the error. */
static inline void hs_test_rel(double result, double expected, double tol, const char *what)
{
    double e = fabs(result - expected) / fabs(expected);
    int ok = e <= tol && isfinite(result);
    printf("%s %s: %.10g (expected %.10g, rel. error %.2e, tol %.1e)\n", ok ? "PASS:" : "FAIL:",
           what, result, expected, e, tol);
    if (ok) hs_test_passed++;
    else hs_test_failed++;
}

/* Passes when |result - expected| <= tol. */
static inline void hs_test_abs(double result, double expected, double tol, const char *what)
{
    double e = fabs(result - expected);
    int ok = e <= tol && isfinite(result);
    printf("%s %s: %.10g (expected %.10g, abs. error %.2e, tol %.1e)\n", ok ? "PASS:" : "FAIL:",
           what, result, expected, e, tol);
    if (ok) hs_test_passed++;
    else hs_test_failed++;
}

static inline int hs_test_summary(void)
{
    printf("%d passed, %d failed\n", hs_test_passed, hs_test_failed);
    return hs_test_failed ? 1 : 0;
}

#endif
