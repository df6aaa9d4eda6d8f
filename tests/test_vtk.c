/* VTK XML files (vtk.h) checked byte by byte: the XML header names each array with its
 * type, components and offset; at each offset of the raw appended data a UInt64 byte
 * count, then exactly the values given (Float64 bit for bit, Float32 and Int32
 * converted); cell offsets end at the cells' ends; the collection lists file, time and
 * part with the time read back exactly.  Bad pieces are refused (HS_EINPUT) and write
 * nothing; an unwritable path is HS_EIO.  tests/export_vtk.sh reads such files with
 * VTK's own reader. */
#include "hookswim/vtk.h"
#include "test_util.h"

#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *p = malloc((size_t)n + 1);
    if (p && fread(p, 1, (size_t)n, f) != (size_t)n) {
        free(p);
        p = NULL;
    }
    if (p) p[n] = '\0';
    fclose(f);
    *len = (size_t)n;
    return p;
}

/* The file's appended data (after "_") and the XML before it. */
typedef struct parsed {
    char *text;
    size_t len;
    const unsigned char *data; /* first byte after '_' */
    size_t data_len;
} parsed;

static int parse(const char *path, parsed *p)
{
    memset(p, 0, sizeof *p);
    p->text = slurp(path, &p->len);
    if (!p->text) return 0;
    char *a = strstr(p->text, "<AppendedData encoding=\"raw\">\n_");
    if (!a) return 0;
    *a = '\0'; /* the XML part ends here: string functions stop at it */
    p->data = (const unsigned char *)a + strlen("<AppendedData encoding=\"raw\">\n_");
    p->data_len = p->len - (size_t)((const char *)p->data - p->text);
    return 1;
}

/* The DataArray tag that begins with `head` (e.g. "<DataArray type=\"Float64\" Name=\"u\"");
 * its offset, or -1. */
static long offset_of(const parsed *p, const char *head, int components)
{
    const char *t = strstr(p->text, head);
    if (!t) return -1;
    char want[64];
    snprintf(want, sizeof want, " NumberOfComponents=\"%d\" format=\"appended\" offset=\"", components);
    const char *o = strstr(t, want);
    const char *end = strchr(t, '>');
    if (!o || o > end) return -1;
    return strtol(o + strlen(want), NULL, 10);
}

/* The block at offset: its byte count is len and its bytes equal want. */
static int block_is(const parsed *p, long off, const void *want, size_t len)
{
    if (off < 0 || (size_t)off + 8 + len > p->data_len) return 0;
    uint64_t n;
    memcpy(&n, p->data + off, 8);
    return n == len && !memcmp(p->data + off + 8, want, len);
}

static void test_polydata(void)
{
    const double pts[15] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0.5, 0.1, 0.2, 0.3};
    const int tris[6] = {0, 1, 2, 0, 2, 3};
    const int sizes[1] = {3}, lp[3] = {4, 0, 2};
    const double u[15] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 1.0 / 3};
    const double part[5] = {0, 0, 1, 1, 2};
    const double cpart[3] = {7, 8, 9}; /* the line, then the two triangles */
    const hs_vtk_array pd[3] = {{"velocity", 3, u, HS_VTK_FLOAT64},
                                {"velocity32", 3, u, HS_VTK_FLOAT32},
                                {"part", 1, part, HS_VTK_INT32}};
    const hs_vtk_array cd[1] = {{"part", 1, cpart, HS_VTK_INT32}};
    hs_vtk_polydata p = {.n_points = 5, .points = pts, .n_tris = 2, .tris = tris, .n_lines = 1,
                         .line_sizes = sizes, .line_points = lp, .point_data = pd, .n_point_data = 3,
                         .cell_data = cd, .n_cell_data = 1};
    hs_error err;
    hs_status st = hs_vtk_write_polydata("test_vtk.vtp", &p, &err);
    hs_test(st == HS_OK, "polydata written (%s)", st ? err.msg : "ok");
    parsed f;
    hs_test(parse("test_vtk.vtp", &f), "vtp: XML header, then <AppendedData encoding=\"raw\"> and '_'");
    uint16_t one = 1;
    unsigned char c0;
    memcpy(&c0, &one, 1);
    hs_test(strstr(f.text, c0 ? "byte_order=\"LittleEndian\" header_type=\"UInt64\""
                              : "byte_order=\"BigEndian\" header_type=\"UInt64\"") != NULL,
            "vtp: the machine's byte order, UInt64 block headers");
    hs_test(strstr(f.text, "<Piece NumberOfPoints=\"5\" NumberOfVerts=\"0\" NumberOfLines=\"1\" "
                           "NumberOfStrips=\"0\" NumberOfPolys=\"2\">") != NULL,
            "vtp: piece of 5 points, 1 line, 2 triangles");
    hs_test(block_is(&f, offset_of(&f, "<DataArray type=\"Float64\" Name=\"velocity\"", 3), u, sizeof u),
            "vtp: velocity Float64 x 3, bit for bit");
    float u32[15];
    for (int i = 0; i < 15; i++) u32[i] = (float)u[i];
    hs_test(block_is(&f, offset_of(&f, "<DataArray type=\"Float32\" Name=\"velocity32\"", 3), u32, sizeof u32),
            "vtp: velocity32 Float32 x 3");
    const int32_t ip[5] = {0, 0, 1, 1, 2}, ic[3] = {7, 8, 9};
    const char *pdata = strstr(f.text, "<PointData>"), *cdata = strstr(f.text, "<CellData>");
    hs_test(pdata && cdata && pdata < cdata, "vtp: PointData, then CellData");
    hs_test(block_is(&f, offset_of(&f, "<DataArray type=\"Int32\" Name=\"part\"", 1), ip, sizeof ip),
            "vtp: point part Int32");
    parsed fc = f;
    fc.text = (char *)(uintptr_t)cdata; /* the cell data's part: the first one after <CellData> */
    hs_test(block_is(&fc, offset_of(&fc, "<DataArray type=\"Int32\" Name=\"part\"", 1), ic, sizeof ic),
            "vtp: cell part Int32 (the line's, then the triangles')");
    const char *pts_tag = strstr(f.text, "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\"");
    fc.text = (char *)(uintptr_t)pts_tag;
    hs_test(pts_tag && block_is(&fc, offset_of(&fc, "<DataArray type=\"Float64\"", 3), pts, sizeof pts),
            "vtp: points Float64 x 3, bit for bit");
    const int32_t lc[3] = {4, 0, 2}, lo[1] = {3}, tc[6] = {0, 1, 2, 0, 2, 3}, to[2] = {3, 6};
    const char *lines = strstr(f.text, "<Lines>"), *polys = strstr(f.text, "<Polys>");
    hs_test(lines && polys && lines < polys, "vtp: Lines, then Polys");
    fc.text = (char *)(uintptr_t)lines;
    hs_test(block_is(&fc, offset_of(&fc, "<DataArray type=\"Int32\" Name=\"connectivity\"", 1), lc, sizeof lc) &&
                block_is(&fc, offset_of(&fc, "<DataArray type=\"Int32\" Name=\"offsets\"", 1), lo, sizeof lo),
            "vtp: polyline connectivity 4 0 2, offsets 3");
    fc.text = (char *)(uintptr_t)polys;
    hs_test(block_is(&fc, offset_of(&fc, "<DataArray type=\"Int32\" Name=\"connectivity\"", 1), tc, sizeof tc) &&
                block_is(&fc, offset_of(&fc, "<DataArray type=\"Int32\" Name=\"offsets\"", 1), to, sizeof to),
            "vtp: triangle connectivity, offsets 3 6");
    const char *tail = "\n</AppendedData>\n</VTKFile>\n";
    hs_test(f.data_len > strlen(tail) && !memcmp(f.data + f.data_len - strlen(tail), tail, strlen(tail)),
            "vtp: ends with </AppendedData></VTKFile>");
    /* 9 blocks with 8-byte headers: 120 + 60 + 20 (point data), 12 (cell), 120 (points), 12 + 4, 24 + 8 */
    hs_test(f.data_len == 9 * 8 + 120 + 60 + 20 + 12 + 120 + 12 + 4 + 24 + 8 + strlen(tail),
            "vtp: appended data of exactly the blocks (%zu bytes)", f.data_len);
    free(f.text);

    /* refused, nothing written */
    remove("test_vtk_bad.vtp");
    const int bad_tris[3] = {0, 1, 5};
    hs_vtk_polydata b = p;
    b.tris = bad_tris;
    b.n_tris = 1;
    st = hs_vtk_write_polydata("test_vtk_bad.vtp", &b, &err);
    hs_test(st == HS_EINPUT && strstr(err.msg, "triangle 0: point 5 of 5"), "a point index out of range: %s",
            err.msg);
    b = p;
    const hs_vtk_array two[1] = {{"uv", 2, u, HS_VTK_FLOAT64}};
    b.point_data = two;
    b.n_point_data = 1;
    st = hs_vtk_write_polydata("test_vtk_bad.vtp", &b, &err);
    hs_test(st == HS_EINPUT && strstr(err.msg, "uv: 2 components"), "2 components refused: %s", err.msg);
    hs_test(access("test_vtk_bad.vtp", F_OK) != 0, "a refused piece writes no file");
    st = hs_vtk_write_polydata("no_such_dir/x.vtp", &p, &err);
    hs_test(st == HS_EIO && strstr(err.msg, "no_such_dir/x.vtp"), "unwritable: HS_EIO naming the file: %s", err.msg);
}

static void test_image(void)
{
    double v[2 * 3 * 1 * 3], s[6];
    for (int i = 0; i < 18; i++) v[i] = 0.5 * i - 1;
    for (int i = 0; i < 6; i++) s[i] = i * i;
    const hs_vtk_array a[2] = {{"velocity", 3, v, HS_VTK_FLOAT32}, {"speed", 1, s, HS_VTK_FLOAT64}};
    const double origin[3] = {-1, 0.25, 2}, spacing[3] = {0.5, 0.1, 1};
    hs_error err;
    hs_status st = hs_vtk_write_image("test_vtk.vti", 2, 3, 1, origin, spacing, NULL, a, 2, &err);
    hs_test(st == HS_OK, "image written (%s)", st ? err.msg : "ok");
    parsed f;
    hs_test(parse("test_vtk.vti", &f), "vti: XML header and raw appended data");
    hs_test(strstr(f.text, "<ImageData WholeExtent=\"0 1 0 2 0 0\" Origin=\"-1 0.25 2\" Spacing=\"0.5 "
                           "0.10000000000000001 1\" Direction=\"1 0 0 0 1 0 0 0 1\">\n<Piece Extent=\"0 1 0 2 0 0\">") != NULL,
            "vti: extent 0 1 0 2 0 0, origin and spacing to 17 digits, the axes x, y, z");
    {   /* a tilted plane: the axes' matrix as VTK's Direction (columns e0, e1, e2), and
         * axes that are not orthonormal refused */
        const double c = cos(0.3), sn = sin(0.3), ax[9] = {c, 0, sn, 0, 1, 0, -sn, 0, c}, skew[9] = {1, 0, 0, 1, 1, 0, 0, 0, 1};
        hs_status s2 = hs_vtk_write_image("test_vtk_tilt.vti", 2, 3, 1, origin, spacing, ax, a, 2, &err);
        parsed g;
        char want[256];
        snprintf(want, sizeof want, "Direction=\"%.17g 0 %.17g 0 1 0 %.17g 0 %.17g\"", c, -sn, sn, c);
        int ok = s2 == HS_OK && parse("test_vtk_tilt.vti", &g);
        hs_test(ok && strstr(g.text, want) != NULL, "vti: a tilted plane's axes as its Direction (%s)", want);
        if (ok) free(g.text);
        s2 = hs_vtk_write_image("test_vtk_bad.vti", 2, 3, 1, origin, spacing, skew, a, 2, &err);
        hs_test(s2 == HS_EINPUT, "vti: skew axes refused: %s", err.msg);
    }
    float v32[18];
    for (int i = 0; i < 18; i++) v32[i] = (float)v[i];
    hs_test(block_is(&f, offset_of(&f, "<DataArray type=\"Float32\" Name=\"velocity\"", 3), v32, sizeof v32),
            "vti: velocity Float32 x 3 at 6 points");
    hs_test(block_is(&f, offset_of(&f, "<DataArray type=\"Float64\" Name=\"speed\"", 1), s, sizeof s),
            "vti: speed Float64 at 6 points");
    free(f.text);
    const double zero[3] = {0.5, 0, 1};
    st = hs_vtk_write_image("test_vtk_bad.vti", 2, 3, 1, origin, zero, NULL, a, 2, &err);
    hs_test(st == HS_EINPUT && access("test_vtk_bad.vti", F_OK) != 0, "a zero spacing refused: %s", err.msg);
}

static void test_collection(void)
{
    const double t1 = 0.1 + 0.2; /* 17 digits read it back exactly, 15 do not */
    const hs_vtk_entry e[4] = {{"frames/a.vtp", 0, 0, "swimmer"}, {"b&c.vtp", t1, 0, NULL}, {"p.vtp", t1, 1, "path"},
                               {"d.vtp", 0.04, 0, NULL}};
    hs_error err;
    hs_status st = hs_vtk_write_collection("test_vtk.pvd", e, 4, &err);
    hs_test(st == HS_OK, "collection written (%s)", st ? err.msg : "ok");
    size_t len;
    char *t = slurp("test_vtk.pvd", &len);
    hs_test(t && strstr(t, "<VTKFile type=\"Collection\" version=\"0.1\""), "pvd: a Collection");
    hs_test(t && strstr(t, "<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"frames/a.vtp\" name=\"swimmer\"/>"),
            "pvd: first entry");
    hs_test(t && strstr(t, "<DataSet timestep=\"0.30000000000000004\" group=\"\" part=\"0\" file=\"b&amp;c.vtp\"/>"),
            "pvd: second entry, & escaped, the time in the 17 digits it needs");
    const char *p = t ? strstr(t, "part=\"1\" file=\"p.vtp\"") : NULL;
    const char *ts = p ? strstr(t, "timestep=\"0.30000000000000004\" group=\"\" part=\"1\"") : NULL;
    hs_test(ts != NULL, "pvd: a second part at the same time");
    if (ts) hs_test(strtod(ts + 10, NULL) == t1, "pvd: the time reads back to the same double");
    hs_test(t && strstr(t, "<DataSet timestep=\"0.04\" group=\"\" part=\"0\" file=\"d.vtp\"/>"),
            "pvd: 0.04 written as 0.04 (the fewest digits that read back)");
    hs_test(t && strstr(t, "</Collection>\n</VTKFile>\n"), "pvd: closed");
    free(t);
    const hs_vtk_entry nan[1] = {{"x.vtp", NAN, 0, NULL}};
    st = hs_vtk_write_collection("test_vtk_bad.pvd", nan, 1, &err);
    hs_test(st == HS_EINPUT && access("test_vtk_bad.pvd", F_OK) != 0, "a NaN time refused: %s", err.msg);
}

int main(void)
{
    test_polydata();
    test_image();
    test_collection();
    return hs_test_summary();
}
