/* bem.c - assembly and solution of the single-layer boundary-element system. */
#include "hookswim/bem.h"

#include "hookswim/parallel.h"
#include "hookswim/vec3.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

hs_bem_opts hs_bem_opts_default(void)
{
    return (hs_bem_opts){.wall = 0, .no_deflation = 0, .layer = hs_layer_opts_default()};
}

static int local_index(const int *el, int i)
{
    for (int k = 0; k < 6; k++)
        if (el[k] == i) return k;
    return -1;
}

static hs_status check_wall(const hs_mesh *m, const hs_bem_opts *o, hs_error *err)
{
    if (o->wall)
        for (int i = 0; i < m->n_nodes; i++)
            if (!(m->x[3 * i + 2] > 0))
                return hs_error_set(err, HS_EWALL,
                                    "bem: node %d is at z = %g, on or below the wall z = 0", i,
                                    m->x[3 * i + 2]);
    return HS_OK;
}

enum { ROWS = 8 }; /* target nodes per task of the assembly */

/* What the assembly's tasks share: the target nodes rows, the elements elems and their
 * quadrature E. */
typedef struct assembly {
    const hs_mesh *m;
    const hs_layer_opts *lo;
    int free_part, image_part;
    const int *rows, *elems;
    int nr, ne;
    hs_layer_elem *E;
    double *A;
    int lda;
} assembly;

static void init_elem(void *ctx, int k, int w)
{
    (void)w;
    assembly *as = ctx;
    hs_elem_geom g;
    hs_mesh_elem_geom(as->m, as->elems[k], &g);
    hs_layer_elem_init(&as->E[k], &g);
}

/* Task t: the integrals for target nodes rows[ROWS t ...] (up to ROWS of them) against
 * the elements in their order, added to the nodes' rows of A.  Element by element the
 * writes stay within a few cache lines of 18 columns. */
static void assemble_rows(void *ctx, int t, int w)
{
    (void)w;
    const assembly *as = ctx;
    const hs_mesh *m = as->m;
    const int *rows = as->rows + ROWS * t;
    const int nrow = as->nr - ROWS * t < ROWS ? as->nr - ROWS * t : ROWS;
    const double c = 1.0 / (8.0 * M_PI);
    for (int k = 0; k < as->ne; k++) {
        const int *el = m->elem + 6 * as->elems[k];
        for (int r = 0; r < nrow; r++) {
            const int i = rows[r];
            const double *x0 = m->x + 3 * i;
            double B[54] = {0};
            if (as->free_part)
                hs_layer_integrate(&as->E[k], x0, local_index(el, i), HS_KERNEL_FREE, as->lo, B);
            if (as->image_part) hs_layer_integrate(&as->E[k], x0, -1, HS_KERNEL_IMAGE, as->lo, B);
            for (int s = 0; s < 6; s++)
                for (int b = 0; b < 3; b++) {
                    double *colp = as->A + (size_t)(3 * el[s] + b) * as->lda + 3 * i;
                    for (int a = 0; a < 3; a++) colp[a] += c * B[9 * s + 3 * a + b];
                }
        }
    }
}

/* The free-space and/or wall-image integrals of the row_part nodes against the elem_part
 * elements, added to A.  The target nodes are cut into tasks of ROWS, each run by one
 * thread (parallel.h), whichever; each entry of A gets its elements' terms in the
 * elements' order: the same operations whatever the number of threads. */
static hs_status assemble(const hs_mesh *m, const hs_layer_opts *lo, int row_part, int elem_part,
                          int free_part, int image_part, double *A, int lda, hs_error *err)
{
    const int N = m->n_nodes;
    if (lda < 3 * N) return hs_error_set(err, HS_EFAIL, "bem: leading dimension too small");
    assembly as = {.m = m, .lo = lo, .free_part = free_part, .image_part = image_part, .A = A,
                   .lda = lda};
    int *rows = malloc(sizeof(int) * ((size_t)N + 1));
    int *elems = malloc(sizeof(int) * ((size_t)m->n_elems + 1));
    as.E = malloc(sizeof *as.E * ((size_t)m->n_elems + 1));
    if (!rows || !elems || !as.E) {
        free(rows); free(elems); free(as.E);
        return hs_error_set(err, HS_ENOMEM, "bem: out of memory for the assembly of %d nodes", N);
    }
    for (int i = 0; i < N; i++)
        if (row_part < 0 || m->node_part[i] == row_part) rows[as.nr++] = i;
    for (int e = 0; e < m->n_elems; e++)
        if (elem_part < 0 || m->elem_part[e] == elem_part) elems[as.ne++] = e;
    as.rows = rows;
    as.elems = elems;
    const int workers = hs_parallel_threads();
    hs_parallel_for(as.ne, workers, init_elem, &as);
    hs_parallel_for((as.nr + ROWS - 1) / ROWS, workers, assemble_rows, &as);
    free(rows); free(elems); free(as.E);
    return HS_OK;
}

hs_status hs_bem_assemble_parts(const hs_mesh *m, const hs_bem_opts *o, int row_part,
                                int elem_part, double *A, int lda, hs_error *err)
{
    hs_status st = check_wall(m, o, err);
    if (st) return st;
    return assemble(m, &o->layer, row_part, elem_part, 1, o->wall, A, lda, err);
}

hs_status hs_bem_assemble_image(const hs_mesh *m, const hs_layer_opts *lo, double *A, int lda,
                                hs_error *err)
{
    const hs_bem_opts o = {.wall = 1};
    hs_status st = check_wall(m, &o, err);
    if (st) return st;
    return assemble(m, lo, -1, -1, 0, 1, A, lda, err);
}

hs_status hs_bem_deflate(const hs_mesh *m, int part, double *A, int lda, hs_error *err)
{
    const int N = m->n_nodes;
    double *n = malloc(sizeof(double) * 3 * N), *nw = malloc(sizeof(double) * 3 * N),
           *w = malloc(sizeof(double) * N);
    if (!n || !nw || !w) {
        free(n); free(nw); free(w);
        return hs_error_set(err, HS_ENOMEM, "bem: out of memory");
    }
    hs_mesh_node_normals(m, n);
    hs_mesh_node_weights(m, w, NULL, nw);
    int n_parts = 0;
    for (int i = 0; i < N; i++)
        if (m->node_part[i] + 1 > n_parts) n_parts = m->node_part[i] + 1;
    for (int p = 0; p < n_parts; p++) {
        if (part >= 0 && p != part) continue;
        double S = hs_mesh_area(m, p);
        if (!(S > 0)) continue;
        double alpha = sqrt(S / (4 * M_PI)) / S;
        for (int j = 0; j < N; j++) {
            if (m->node_part[j] != p) continue;
            for (int i = 0; i < N; i++) {
                if (m->node_part[i] != p) continue;
                for (int b = 0; b < 3; b++) {
                    double *colp = A + (size_t)(3 * j + b) * lda + 3 * i;
                    for (int a = 0; a < 3; a++) colp[a] += alpha * n[3 * i + a] * nw[3 * j + b];
                }
            }
        }
    }
    free(n); free(nw); free(w);
    return HS_OK;
}

hs_status hs_bem_assemble(const hs_mesh *m, const hs_bem_opts *o, double *A, int lda,
                          hs_error *err)
{
    const int N = m->n_nodes;
    if (lda < 3 * N) return hs_error_set(err, HS_EFAIL, "bem: leading dimension too small");
    for (int col = 0; col < 3 * N; col++) memset(A + (size_t)col * lda, 0, sizeof(double) * 3 * N);
    hs_status st = hs_bem_assemble_parts(m, o, -1, -1, A, lda, err);
    if (st || o->no_deflation) return st;
    return hs_bem_deflate(m, -1, A, lda, err);
}

hs_status hs_bem_solve(int n, int nrhs, double *A, int lda, double *B, int ldb, hs_error *err)
{
    lapack_int *ipiv = malloc(sizeof(lapack_int) * (size_t)n);
    if (!ipiv) return hs_error_set(err, HS_ENOMEM, "bem: out of memory for pivots");
    lapack_int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, n, nrhs, A, lda, ipiv, B, ldb);
    free(ipiv);
    if (info > 0)
        return hs_error_set(err, HS_ESING, "bem: the system matrix is singular (pivot %d)", (int)info);
    if (info < 0) return hs_error_set(err, HS_EFAIL, "bem: dgesv argument %d invalid", (int)-info);
    return HS_OK;
}

hs_status hs_bem_resistance(const hs_mesh *m, const hs_bem_opts *o, const double centre[3],
                            double R[36], hs_error *err)
{
    const int N = m->n_nodes, n = 3 * N;
    double *A = malloc(sizeof(double) * (size_t)n * n), *B = malloc(sizeof(double) * (size_t)n * 6);
    double *w = malloc(sizeof(double) * N), *mom = malloc(sizeof(double) * 3 * N);
    hs_status st = HS_OK;
    if (!A || !B || !w || !mom) {
        st = hs_error_set(err, HS_ENOMEM, "bem: out of memory for %d nodes", N);
        goto end;
    }
    if ((st = hs_bem_assemble(m, o, A, n, err))) goto end;
    for (int k = 0; k < 6; k++)
        for (int i = 0; i < N; i++) {
            double r[3], u[3] = {0, 0, 0};
            hs_v3_sub(r, m->x + 3 * i, centre);
            if (k < 3) u[k] = 1;
            else {
                double om[3] = {0, 0, 0};
                om[k - 3] = 1;
                hs_v3_cross(u, om, r);
            }
            for (int a = 0; a < 3; a++) B[(size_t)k * n + 3 * i + a] = u[a];
        }
    if ((st = hs_bem_solve(n, 6, A, n, B, n, err))) goto end;
    hs_mesh_node_weights(m, w, mom, NULL);
    for (int k = 0; k < 6; k++) {
        double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
        for (int j = 0; j < N; j++) {
            const double *q = B + (size_t)k * n + 3 * j;
            double mj[3], t[3];
            hs_v3_axpy(F, w[j], q);
            for (int a = 0; a < 3; a++) mj[a] = mom[3 * j + a] - centre[a] * w[j];
            hs_v3_cross(t, mj, q);
            hs_v3_add(T, T, t);
        }
        for (int a = 0; a < 3; a++) {
            R[6 * a + k] = F[a];
            R[6 * (a + 3) + k] = T[a];
        }
    }
end:
    free(A); free(B); free(w); free(mom);
    return st;
}
