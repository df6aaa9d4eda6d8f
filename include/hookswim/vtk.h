/* vtk.h - VTK XML files for ParaView: PolyData (.vtp), ImageData (.vti) and the
 * collection (.pvd) that makes a time series of them.
 *
 * Owns the file formats only: what the data mean (a swimmer's surfaces, a flow plane)
 * is the caller's.  Every file is written whole or not at all (fileio.h): a reader sees
 * the old file or the new one.
 *
 * Encoding: the arrays are appended binary data, raw (encoding="raw"), each block a
 * UInt64 byte count (header_type="UInt64") then the values in the machine's byte order,
 * which the file names (byte_order="LittleEndian" or "BigEndian").  Raw rather than
 * base64: a third smaller and nothing to encode, and VTK's readers (ParaView,
 * python3-vtk9) read it directly; the price is that the file is not well-formed XML
 * after the <AppendedData> tag.  UInt64 headers so that no block is limited to 4 GB.
 * Cell connectivity and offsets are Int32 (the indices are ints).  The header part (up
 * to <AppendedData>) is plain ASCII XML.
 */
#ifndef HOOKSWIM_VTK_H
#define HOOKSWIM_VTK_H

#include "hookswim/error.h"

/* How an array's values are stored in the file (they are given as doubles). */
typedef enum hs_vtk_type {
    HS_VTK_FLOAT64 = 0, /* the default */
    HS_VTK_FLOAT32,     /* half the size: for fields read by eye (velocities of a plane) */
    HS_VTK_INT32        /* whole numbers (ids): each value rounded to the nearest */
} hs_vtk_type;

/* A named array of point (or cell) data: components values per point (1 or 3),
 * point-major (x0 y0 z0 x1 ...).  Borrowed for the call. */
typedef struct hs_vtk_array {
    const char *name;   /* the name ParaView shows; no '"', '<', '&' */
    int components;     /* 1 (a scalar) or 3 (a vector) */
    const double *data; /* components x (points or cells) values */
    hs_vtk_type type;
} hs_vtk_array;

/* A PolyData piece.  Zero counts mean "none".  Borrowed for the call.
 * Cells are counted in VTK's order: the lines first, then the triangles, so that cell
 * data hold n_lines + n_tris values per component in that order. */
typedef struct hs_vtk_polydata {
    int n_points;
    const double *points;    /* 3 per point */
    int n_tris;
    const int *tris;         /* 3 point indices per triangle, anticlockwise seen from outside */
    int n_lines;             /* polylines */
    const int *line_sizes;   /* points of each polyline (>= 2) */
    const int *line_points;  /* their point indices, one polyline after another */
    const hs_vtk_array *point_data;
    int n_point_data;
    const hs_vtk_array *cell_data;
    int n_cell_data;
} hs_vtk_polydata;

/* Writes p to path (.vtp).  HS_EINPUT for a bad piece (a count below zero, an index out
 * of range, an array of other than 1 or 3 components or without data or name), naming
 * what; HS_ENOMEM; HS_EIO naming the file and the reason. */
hs_status hs_vtk_write_polydata(const char *path, const hs_vtk_polydata *p, hs_error *err);

/* Writes an nx x ny x nz grid of points (each >= 1; a plane has nz = 1) at
 * origin + i s0 e0 + j s1 e1 + k s2 e2, i fastest, with n point-data arrays of nx ny nz
 * points each, to path (.vti).  e0, e1, e2 are the axes of `axes` (rows of 9 numbers,
 * orthonormal; written as VTK's Direction, the matrix whose columns they are), or x, y, z
 * when axes is NULL: a plane at any angle (a swimmer's symmetry plane) stays image data.
 * Errors as hs_vtk_write_polydata's; a spacing must be > 0, the axes orthonormal to 1e-9. */
hs_status hs_vtk_write_image(const char *path, int nx, int ny, int nz, const double origin[3],
                             const double spacing[3], const double axes[9], const hs_vtk_array *arrays, int n,
                             hs_error *err);

/* One data set of a collection: the file (relative to the .pvd's folder, as ParaView
 * resolves it), its time and its part (data sets of one time with different parts are
 * blocks of one multiblock data set; part 0 for a plain series). */
typedef struct hs_vtk_entry {
    const char *file;
    double time;
    int part;
    const char *name; /* the block's name in ParaView, or NULL */
} hs_vtk_entry;

/* Writes the collection of n entries to path (.pvd).  Times are written in the fewest
 * digits (15 to 17) that read back to the same double. */
hs_status hs_vtk_write_collection(const char *path, const hs_vtk_entry *e, int n, hs_error *err);

#endif
