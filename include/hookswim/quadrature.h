/* quadrature.h - quadrature rules: Gauss-Legendre on [0, 1] and symmetric rules on the
 * reference triangle (0,0), (1,0), (0,1).
 *
 * Triangle rules hold (xi, eta, weight) with weights summing to 1/2, the reference area.
 */
#ifndef HOOKSWIM_QUADRATURE_H
#define HOOKSWIM_QUADRATURE_H

typedef struct hs_tri_rule {
    int n;              /* number of points */
    int degree;         /* polynomials up to this degree are integrated exactly */
    const double *p;    /* 3 per point: xi, eta, weight */
} hs_tri_rule;

/* The 7-point degree-5 rule (Radon) and the 16-point degree-8 rule (Dunavant). */
const hs_tri_rule *hs_tri_rule7(void);
const hs_tri_rule *hs_tri_rule16(void);

/* n-point Gauss-Legendre nodes x[n] and weights w[n] on [0, 1] (1 <= n <= 64). */
void hs_gauss_legendre(int n, double *x, double *w);

#endif
