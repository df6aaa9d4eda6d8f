/* vtk.c - VTK XML PolyData, ImageData and collections, raw appended data (vtk.h). */
#include "hookswim/vtk.h"

#include "hookswim/fileio.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

_Static_assert(sizeof(int) == sizeof(int32_t), "point indices are written as Int32");

/* A growing byte buffer; a failed allocation sets bad and later appends do nothing. */
typedef struct buf {
    char *p;
    size_t n, cap;
    int bad;
} buf;

static void put(buf *b, const void *data, size_t len)
{
    if (b->bad) return;
    if (b->n + len + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->n + len + 1) cap *= 2;
        char *p = realloc(b->p, cap);
        if (!p) {
            b->bad = 1;
            return;
        }
        b->p = p;
        b->cap = cap;
    }
    if (len) memcpy(b->p + b->n, data, len);
    b->n += len;
    b->p[b->n] = '\0';
}

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void putf(buf *b, const char *fmt, ...)
{
    char tmp[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof tmp) {
        b->bad = 1; /* callers' lines are short: a longer one is a bug, reported as out of memory */
        return;
    }
    put(b, tmp, (size_t)n);
}

/* s as XML attribute text (&, <, >, " escaped). */
static void put_escaped(buf *b, const char *s)
{
    for (; *s; s++) {
        const char *e = *s == '&' ? "&amp;" : *s == '<' ? "&lt;" : *s == '>' ? "&gt;" : *s == '"' ? "&quot;" : NULL;
        if (e) put(b, e, strlen(e));
        else put(b, s, 1);
    }
}

static const char *byte_order(void)
{
    const uint16_t one = 1;
    unsigned char c;
    memcpy(&c, &one, 1);
    return c ? "LittleEndian" : "BigEndian";
}

/* The XML text and the appended blocks of one file. */
typedef struct vtkfile {
    buf xml, data;
} vtkfile;

/* Appends one block (UInt64 byte count, then the bytes) and writes its DataArray tag. */
static void block_tag(vtkfile *f, const char *type, const char *name, int components, const void *bytes,
                      size_t len)
{
    putf(&f->xml, "<DataArray type=\"%s\"", type);
    if (name) {
        put(&f->xml, " Name=\"", 7);
        put_escaped(&f->xml, name);
        put(&f->xml, "\"", 1);
    }
    putf(&f->xml, " NumberOfComponents=\"%d\" format=\"appended\" offset=\"%zu\"/>\n", components, f->data.n);
    uint64_t n = len;
    put(&f->data, &n, sizeof n);
    put(&f->data, bytes, len);
}

/* count x components doubles as type. */
static hs_status array_tag(vtkfile *f, const char *name, int components, const double *v, size_t count,
                           hs_vtk_type type, hs_error *err)
{
    size_t n = count * (size_t)components, size = type == HS_VTK_FLOAT64 ? 8 : 4;
    void *tmp = malloc(n * size + 1);
    if (!tmp) return hs_error_set(err, HS_ENOMEM, "vtk: out of memory for array %s (%zu values)", name, n);
    const char *tname = "Float64";
    if (type == HS_VTK_FLOAT64) {
        memcpy(tmp, v, n * size);
    } else if (type == HS_VTK_FLOAT32) {
        float *o = tmp;
        for (size_t i = 0; i < n; i++) o[i] = (float)v[i];
        tname = "Float32";
    } else {
        int32_t *o = tmp;
        for (size_t i = 0; i < n; i++) o[i] = (int32_t)lround(v[i]);
        tname = "Int32";
    }
    block_tag(f, tname, name, components, tmp, n * size);
    free(tmp);
    return HS_OK;
}

static hs_status check_arrays(const char *path, const char *where, const hs_vtk_array *a, int n, hs_error *err)
{
    if (n < 0) return hs_error_set(err, HS_EINPUT, "%s: %d %s arrays", path, n, where);
    for (int i = 0; i < n; i++) {
        if (!a[i].name || !*a[i].name || !a[i].data)
            return hs_error_set(err, HS_EINPUT, "%s: %s array %d has no name or no data", path, where, i);
        if (a[i].components != 1 && a[i].components != 3)
            return hs_error_set(err, HS_EINPUT, "%s: %s array %s: %d components (expected 1 or 3)", path, where,
                                a[i].name, a[i].components);
        if (a[i].type != HS_VTK_FLOAT64 && a[i].type != HS_VTK_FLOAT32 && a[i].type != HS_VTK_INT32)
            return hs_error_set(err, HS_EINPUT, "%s: %s array %s: unknown type %d", path, where, a[i].name,
                                (int)a[i].type);
    }
    return HS_OK;
}

static hs_status arrays(vtkfile *f, const char *tag, const hs_vtk_array *a, int n, size_t count, hs_error *err)
{
    putf(&f->xml, "<%s>\n", tag);
    for (int i = 0; i < n; i++) {
        hs_status st = array_tag(f, a[i].name, a[i].components, a[i].data, count, a[i].type, err);
        if (st) return st;
    }
    putf(&f->xml, "</%s>\n", tag);
    return HS_OK;
}

static void header(vtkfile *f, const char *type)
{
    putf(&f->xml, "<?xml version=\"1.0\"?>\n<VTKFile type=\"%s\" version=\"1.0\" byte_order=\"%s\" "
                  "header_type=\"UInt64\">\n", type, byte_order());
}

/* Joins the XML and the appended blocks and writes the file. */
static hs_status finish(vtkfile *f, const char *type, const char *path, hs_error *err)
{
    putf(&f->xml, "</%s>\n<AppendedData encoding=\"raw\">\n_", type);
    put(&f->xml, f->data.p, f->data.n);
    put(&f->xml, "\n</AppendedData>\n</VTKFile>\n", 28);
    hs_status st = f->xml.bad || f->data.bad ? hs_error_set(err, HS_ENOMEM, "%s: out of memory", path)
                                             : hs_file_write_atomic(path, f->xml.p, f->xml.n, err);
    free(f->xml.p);
    free(f->data.p);
    return st;
}

/* A cell block (Lines, Polys): connectivity and end offsets, Int32 (the indices are ints;
 * half the bytes of VTK's own Int64). */
static hs_status cells(vtkfile *f, const char *tag, const int *conn, size_t n_conn, const int *sizes, int fixed,
                       int n, const char *path, hs_error *err)
{
    if (n_conn > INT32_MAX)
        return hs_error_set(err, HS_EINPUT, "%s: %zu cell points: more than Int32 offsets hold", path, n_conn);
    int32_t *o = malloc(sizeof *o * ((size_t)n + 1));
    if (!o) return hs_error_set(err, HS_ENOMEM, "%s: out of memory for %d cells", path, n);
    int32_t end = 0;
    for (int i = 0; i < n; i++) o[i] = end += sizes ? sizes[i] : fixed;
    putf(&f->xml, "<%s>\n", tag);
    block_tag(f, "Int32", "connectivity", 1, conn, sizeof *conn * n_conn); /* int is 32 bits (static_assert) */
    block_tag(f, "Int32", "offsets", 1, o, sizeof *o * (size_t)n);
    putf(&f->xml, "</%s>\n", tag);
    free(o);
    return HS_OK;
}

hs_status hs_vtk_write_polydata(const char *path, const hs_vtk_polydata *p, hs_error *err)
{
    if (p->n_points < 0 || p->n_tris < 0 || p->n_lines < 0 || (p->n_points && !p->points) ||
        (p->n_tris && !p->tris) || (p->n_lines && (!p->line_sizes || !p->line_points)))
        return hs_error_set(err, HS_EINPUT, "%s: %d points, %d triangles, %d lines: negative or without data",
                            path, p->n_points, p->n_tris, p->n_lines);
    for (size_t i = 0; i < 3 * (size_t)p->n_tris; i++)
        if (p->tris[i] < 0 || p->tris[i] >= p->n_points)
            return hs_error_set(err, HS_EINPUT, "%s: triangle %zu: point %d of %d", path, i / 3, p->tris[i],
                                p->n_points);
    size_t n_line_points = 0;
    for (int l = 0; l < p->n_lines; l++) {
        if (p->line_sizes[l] < 2)
            return hs_error_set(err, HS_EINPUT, "%s: polyline %d: %d points (expected >= 2)", path, l,
                                p->line_sizes[l]);
        n_line_points += (size_t)p->line_sizes[l];
    }
    for (size_t i = 0; i < n_line_points; i++)
        if (p->line_points[i] < 0 || p->line_points[i] >= p->n_points)
            return hs_error_set(err, HS_EINPUT, "%s: polyline point %zu: point %d of %d", path, i,
                                p->line_points[i], p->n_points);
    hs_status st;
    if ((st = check_arrays(path, "point", p->point_data, p->n_point_data, err)) ||
        (st = check_arrays(path, "cell", p->cell_data, p->n_cell_data, err)))
        return st;
    vtkfile f = {0};
    header(&f, "PolyData");
    putf(&f.xml, "<PolyData>\n<Piece NumberOfPoints=\"%d\" NumberOfVerts=\"0\" NumberOfLines=\"%d\" "
                 "NumberOfStrips=\"0\" NumberOfPolys=\"%d\">\n", p->n_points, p->n_lines, p->n_tris);
    if (!(st = arrays(&f, "PointData", p->point_data, p->n_point_data, (size_t)p->n_points, err)) &&
        !(st = arrays(&f, "CellData", p->cell_data, p->n_cell_data, (size_t)p->n_lines + (size_t)p->n_tris, err))) {
        put(&f.xml, "<Points>\n", 9);
        st = array_tag(&f, NULL, 3, p->points, (size_t)p->n_points, HS_VTK_FLOAT64, err);
        put(&f.xml, "</Points>\n", 10);
    }
    if (!st && p->n_lines)
        st = cells(&f, "Lines", p->line_points, n_line_points, p->line_sizes, 0, p->n_lines, path, err);
    if (!st && p->n_tris) st = cells(&f, "Polys", p->tris, 3 * (size_t)p->n_tris, NULL, 3, p->n_tris, path, err);
    if (st) {
        free(f.xml.p);
        free(f.data.p);
        return st;
    }
    put(&f.xml, "</Piece>\n", 9);
    return finish(&f, "PolyData", path, err);
}

hs_status hs_vtk_write_image(const char *path, int nx, int ny, int nz, const double origin[3],
                             const double spacing[3], const double axes[9], const hs_vtk_array *a, int n,
                             hs_error *err)
{
    static const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double *e = axes ? axes : id;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            double dot = e[3 * r] * e[3 * c] + e[3 * r + 1] * e[3 * c + 1] + e[3 * r + 2] * e[3 * c + 2];
            if (!(fabs(dot - (r == c)) <= 1e-9))
                return hs_error_set(err, HS_EINPUT, "%s: the grid's axes are not orthonormal (e%d . e%d = %g)", path,
                                    r, c, dot);
        }
    if (nx < 1 || ny < 1 || nz < 1)
        return hs_error_set(err, HS_EINPUT, "%s: grid %d x %d x %d: expected at least 1 point each way", path, nx,
                            ny, nz);
    for (int k = 0; k < 3; k++)
        if (!(spacing[k] > 0) || !isfinite(spacing[k]) || !isfinite(origin[k]))
            return hs_error_set(err, HS_EINPUT, "%s: origin (%g, %g, %g), spacing (%g, %g, %g): expected finite, "
                                "spacing > 0", path, origin[0], origin[1], origin[2], spacing[0], spacing[1],
                                spacing[2]);
    hs_status st = check_arrays(path, "point", a, n, err);
    if (st) return st;
    vtkfile f = {0};
    header(&f, "ImageData");
    char ext[96];
    snprintf(ext, sizeof ext, "0 %d 0 %d 0 %d", nx - 1, ny - 1, nz - 1);
    putf(&f.xml, "<ImageData WholeExtent=\"%s\" Origin=\"%.17g %.17g %.17g\" Spacing=\"%.17g %.17g %.17g\" "
         "Direction=\"%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\">\n", ext, origin[0], origin[1], origin[2],
         spacing[0], spacing[1], spacing[2], e[0], e[3], e[6], e[1], e[4], e[7], e[2], e[5], e[8]);
    putf(&f.xml, "<Piece Extent=\"%s\">\n", ext);
    if ((st = arrays(&f, "PointData", a, n, (size_t)nx * (size_t)ny * (size_t)nz, err))) {
        free(f.xml.p);
        free(f.data.p);
        return st;
    }
    put(&f.xml, "<CellData>\n</CellData>\n</Piece>\n", 32);
    return finish(&f, "ImageData", path, err);
}

/* x in the fewest significant digits (15 to 17) that read back to x. */
static void shortest(char *out, size_t n, double x)
{
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(out, n, "%.*g", digits, x);
        if (strtod(out, NULL) == x) return;
    }
}

hs_status hs_vtk_write_collection(const char *path, const hs_vtk_entry *e, int n, hs_error *err)
{
    if (n < 0) return hs_error_set(err, HS_EINPUT, "%s: %d entries", path, n);
    buf b = {0};
    putf(&b, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"%s\">\n"
             "<Collection>\n", byte_order());
    for (int i = 0; i < n; i++) {
        if (!e[i].file || !*e[i].file || !isfinite(e[i].time)) {
            free(b.p);
            return hs_error_set(err, HS_EINPUT, "%s: entry %d: no file or a time of %g", path, i, e[i].time);
        }
        char t[32];
        shortest(t, sizeof t, e[i].time);
        putf(&b, "<DataSet timestep=\"%s\" group=\"\" part=\"%d\" file=\"", t, e[i].part);
        put_escaped(&b, e[i].file);
        if (e[i].name) {
            put(&b, "\" name=\"", 8);
            put_escaped(&b, e[i].name);
        }
        put(&b, "\"/>\n", 4);
    }
    putf(&b, "</Collection>\n</VTKFile>\n");
    hs_status st = b.bad ? hs_error_set(err, HS_ENOMEM, "%s: out of memory", path)
                         : hs_file_write_atomic(path, b.p, b.n, err);
    free(b.p);
    return st;
}
