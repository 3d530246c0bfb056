/*
 * mesh_cut.c - the cut of a trimmed offset mesh: the mesh under construction
 * (mbuild: vertices hashed by their parameters), the distance of an offset
 * point to the progenitor (mdist: every patch, seeds and Newton), the
 * self-intersection polygons that steer the refinement (polys), and the
 * marching-triangles cut at the distance bound (mb_clip).  Gives mesh.c and
 * mesh_surface.c their building blocks (mesh_internal.h).
 * docs/algorithms/offset-surfaces.md: "Tessellation" (trimming).
 */
#include "mesh_internal.h"

/* Seed points per direction for the distance to the patch (Newton from the
 * nearest), and the bisection steps that place a crossing on an edge (to
 * 2^-24 of it). */
#define KERF_MESH_DIST_GRID 17
#define KERF_MESH_DIST_BISECT 24
/* A patch is skipped by the distance when its nearest seed lies farther
 * than the bound plus this many times its longest seed-cell diagonal (at
 * least the distance from any point of a cell to its nearest corner, for a
 * cell bulging no more than half a diagonal).  It trades searches for
 * safety: at 0 the torus at 3.5 (tol 3e-3) keeps a vertex 0.71 tol below
 * |d| (inside the 0.5 tol margin: misjudged), at 0.25 and up none; 1 costs
 * 4.4 s there against 4.2 s at 0.75 and 5.1 s at 2. */
#define KERF_MESH_DIST_REACH 1.0

void kerf_mesh_free(kerf_mesh *m)
{
    if (!m) return;
    kerf__free(m->alloc, m->xyz);
    kerf__free(m->alloc, m->nrm);
    kerf__free(m->alloc, m->kmax);
    kerf__free(m->alloc, m->kmin);
    kerf__free(m->alloc, m->uv);
    kerf__free(m->alloc, m->tri);
    kerf__free(m->alloc, m->cut);
    kerf__free(m->alloc, m);
}

kerf_status kerf_mesh_get(const kerf_mesh *mesh, kerf_mesh_data *data, kerf_report *report)
{
    KERF_BEGIN(report);
    KERF_TRY(kerf__check_ptr(mesh, 1, "mesh", report));
    KERF_TRY(kerf__check_ptr(data, 2, "data", report));
    data->vertex_count = mesh->nv;
    data->triangle_count = mesh->nt;
    data->vertices = mesh->xyz;
    data->normals = mesh->nrm;
    data->k_max = mesh->kmax;
    data->k_min = mesh->kmin;
    data->uv = mesh->uv;
    data->triangles = mesh->tri;
    return kerf__done(report, KERF_OK);
}

/* The exact offset point at (u, v) (S + d n); -1 where there is no normal. */
int kerf__surf_offset_pt(const kerf_patch *p, double d, double u, double v, double *o)
{
    kerf_surface_frame f;
    int k;
    if (kerf__surf_frame_at(p, u, v, &f, NULL, NULL) != 0) return -1;
    for (k = 0; k < 3; ++k) o[k] = f.point[k] + d * f.normal[k];
    return 0;
}

/* Distance from q to the segment a-b. */
double kerf__surf_seg_dist(const double *q, const double *a, const double *b)
{
    double ab[3], aq[3], t, L2, x[3];
    int k;
    for (k = 0; k < 3; ++k) {
        ab[k] = b[k] - a[k];
        aq[k] = q[k] - a[k];
    }
    L2 = dot3(ab, ab);
    t = L2 > 0 ? dot3(aq, ab) / L2 : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    for (k = 0; k < 3; ++k) x[k] = a[k] + t * ab[k] - q[k];
    return sqrt(dot3(x, x));
}

static size_t mb_key(double u, double v)
{
    uint64_t x, y;
    memcpy(&x, &u, 8);
    memcpy(&y, &v, 8);
    x ^= y * 0x9E3779B97F4A7C15ULL;
    x ^= x >> 29;
    x *= 0xBF58476D1CE4E5B9ULL;
    x ^= x >> 32;
    return (size_t)x;
}

static int mb_rehash(mbuild *m, size_t cap)
{
    long *h = (long *)kerf__alloc(m->a, cap * sizeof(long));
    size_t i;
    if (!h) return -1;
    for (i = 0; i < cap; ++i) h[i] = -1;
    for (i = 0; i < m->nv; ++i) {
        size_t k = mb_key(m->uv[2 * i], m->uv[2 * i + 1]) & (cap - 1);
        while (h[k] >= 0) k = (k + 1) & (cap - 1);
        h[k] = (long)i;
    }
    kerf__free(m->a, m->hash);
    m->hash = h;
    m->hcap = cap;
    return 0;
}

/* Index of vertex (u, v) if it exists, else -1. */
long kerf__surf_mb_find(const mbuild *m, double u, double v)
{
    size_t k;
    if (!m->hcap) return -1;
    k = mb_key(u, v) & (m->hcap - 1);
    while (m->hash[k] >= 0) {
        long i = m->hash[k];
        if (m->uv[2 * i] == u && m->uv[2 * i + 1] == v) return i;
        k = (k + 1) & (m->hcap - 1);
    }
    return -1;
}

/* Room for one more vertex; -1 out of memory. */
int kerf__surf_mb_room(mbuild *m)
{
    size_t nc;
    double *n, *x;
    if (m->nv < m->capv) return 0;
    nc = m->capv ? 2 * m->capv : 1024;
    n = (double *)kerf__enlarge(m->a, m->uv, m->nv, nc, 2 * sizeof(double));
    if (!n) return -1;
    m->uv = n;
    x = (double *)kerf__enlarge(m->a, m->xyz, m->nv, nc, 3 * sizeof(double));
    if (!x) return -1;
    m->xyz = x;
    if (m->src) {
        long *s = (long *)kerf__enlarge(m->a, m->src, m->nv, nc, sizeof(long));
        if (!s) return -1;
        m->src = s;
    }
    m->capv = nc;
    return 0;
}

/* Index of vertex (u, v), added when new (with its exact offset point);
 * -1 out of memory (or no normal there: m->degenerate). */
long kerf__surf_mb_vertex(mbuild *m, double u, double v)
{
    size_t k;
    if (2 * (m->nv + 1) > m->hcap && mb_rehash(m, m->hcap ? 2 * m->hcap : 1024) != 0) return -1;
    k = mb_key(u, v) & (m->hcap - 1);
    while (m->hash[k] >= 0) {
        long i = m->hash[k];
        if (m->uv[2 * i] == u && m->uv[2 * i + 1] == v) return i;
        k = (k + 1) & (m->hcap - 1);
    }
    if (kerf__surf_mb_room(m) != 0) return -1;
    if (kerf__surf_offset_pt(m->patch, m->d, u, v, m->xyz + 3 * m->nv) != 0) {
        m->degenerate = 1;
        return -1;
    }
    m->uv[2 * m->nv] = u;
    m->uv[2 * m->nv + 1] = v;
    m->hash[k] = (long)m->nv;
    return (long)m->nv++;
}

int kerf__surf_mb_tri(mbuild *m, long a, long b, long c)
{
    if (m->nt == m->capt) {
        size_t nc = m->capt ? 2 * m->capt : 2048;
        uint32_t *n = (uint32_t *)kerf__enlarge(m->a, m->tri, m->nt, nc, 3 * sizeof(uint32_t));
        if (!n) return -1;
        m->tri = n;
        m->capt = nc;
    }
    m->tri[3 * m->nt] = (uint32_t)a;
    m->tri[3 * m->nt + 1] = (uint32_t)b;
    m->tri[3 * m->nt + 2] = (uint32_t)c;
    ++m->nt;
    return 0;
}

/* Points cut_polys makes room for before it knows how many there are
 * (a search that finds more runs again with room for all). */
#define KERF_SX_FIRST_CAP 8192

/* Whether (u, v) lies in a region the cut removes: inside the region of
 * some curve (the union: swallowtails of different curves overlap), each
 * curve's region by the parity of its loops (a closed curve's two loops
 * bound an annulus). */
int kerf__surf_inside_polys(const polys *P, double u, double v)
{
    size_t k, i;
    int in = 0;
    for (k = 0; k < P->n; ++k) {
        size_t a = P->start[k], b = P->start[k + 1];
        if (P->first[k]) {
            if (in) return 1;
            in = 0;
        }
        for (i = a; i < b; ++i) {
            const double *p = P->xy + 2 * i, *q = P->xy + 2 * (i + 1 < b ? i + 1 : a);
            if ((p[1] > v) != (q[1] > v) && u < p[0] + (v - p[1]) * (q[0] - p[0]) / (q[1] - p[1])) in = !in;
        }
    }
    return in;
}

static int seg_cross(const double *a, const double *b, const double *c, const double *e)
{
    double d1 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    double d2 = (b[0] - a[0]) * (e[1] - a[1]) - (b[1] - a[1]) * (e[0] - a[0]);
    double d3 = (e[0] - c[0]) * (a[1] - c[1]) - (e[1] - c[1]) * (a[0] - c[0]);
    double d4 = (e[0] - c[0]) * (b[1] - c[1]) - (e[1] - c[1]) * (b[0] - c[0]);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

/* Whether a polygon edge crosses an edge of triangle t (3 points). */
int kerf__surf_polys_cross_tri(const polys *P, const double *t)
{
    double lo0 = fmin(t[0], fmin(t[2], t[4])), hi0 = fmax(t[0], fmax(t[2], t[4]));
    double lo1 = fmin(t[1], fmin(t[3], t[5])), hi1 = fmax(t[1], fmax(t[3], t[5]));
    size_t k, i;
    for (k = 0; k < P->n; ++k) {
        size_t a = P->start[k], b = P->start[k + 1];
        for (i = a; i < b; ++i) {
            const double *p = P->xy + 2 * i, *q = P->xy + 2 * (i + 1 < b ? i + 1 : a);
            int e;
            if (fmax(p[0], q[0]) < lo0 || fmin(p[0], q[0]) > hi0 || fmax(p[1], q[1]) < lo1 || fmin(p[1], q[1]) > hi1)
                continue;
            for (e = 0; e < 3; ++e)
                if (seg_cross(p, q, t + 2 * e, t + 2 * ((e + 1) % 3))) return 1;
        }
    }
    return 0;
}

/* The crossings of segment p-q with the polygons' edges: how many, and at
 * *t the parameter along p-q of the one nearest to p. */
static size_t seg_crossings(const polys *P, const double *p, const double *q, double *t)
{
    double lo0 = fmin(p[0], q[0]), hi0 = fmax(p[0], q[0]), lo1 = fmin(p[1], q[1]), hi1 = fmax(p[1], q[1]);
    double best = HUGE_VAL;
    size_t k, i, cnt = 0;
    for (k = 0; k < P->n; ++k) {
        size_t s0 = P->start[k], s1 = P->start[k + 1];
        for (i = s0; i < s1; ++i) {
            const double *c = P->xy + 2 * i, *e = P->xy + 2 * (i + 1 < s1 ? i + 1 : s0);
            double r[2], w[2], den, tt;
            if (fmax(c[0], e[0]) < lo0 || fmin(c[0], e[0]) > hi0 || fmax(c[1], e[1]) < lo1 || fmin(c[1], e[1]) > hi1)
                continue;
            if (!seg_cross(p, q, c, e)) continue;
            ++cnt;
            /* p + tt (q - p) on the line c-e */
            r[0] = q[0] - p[0];
            r[1] = q[1] - p[1];
            w[0] = e[0] - c[0];
            w[1] = e[1] - c[1];
            den = r[0] * w[1] - r[1] * w[0];
            if (den == 0.0) continue;
            tt = ((c[0] - p[0]) * w[1] - (c[1] - p[1]) * w[0]) / den;
            tt = tt < 0 ? 0 : (tt > 1 ? 1 : tt);
            if (tt < best) best = tt;
        }
    }
    if (cnt) *t = best;
    return cnt;
}

/* The distance from q to patch k of D: the nearest of its seed points,
 * then Newton (foot3) from there, unless the nearest seed lies farther than
 * bound + reach (then bound). */
static double mdist_patch(const mdist *D, size_t k, const double *q, double bound)
{
    size_t i, j, n = KERF_MESH_DIST_GRID, bi = 0;
    const double *sd = D->seeds + 3 * n * n * k;
    double best = HUGE_VAL, f;
    for (i = 0; i < n * n; ++i) {
        const double *x = sd + 3 * i;
        double dd = (x[0] - q[0]) * (x[0] - q[0]) + (x[1] - q[1]) * (x[1] - q[1]) + (x[2] - q[2]) * (x[2] - q[2]);
        if (dd < best) {
            best = dd;
            bi = i;
        }
    }
    best = sqrt(best);
    if (best - D->reach[k] >= bound) return bound;
    j = bi % n;
    i = bi / n;
    f = kerf__surf_foot3(kerf__surf_patch_d2_fn, (void *)(D->patch + k), q, (double)i / (double)(n - 1), (double)j / (double)(n - 1));
    return fmin(best, f);
}

/* The distance from q to the progenitor, at most `own` (the distance to
 * q's own foot point, |d| for an offset point): patches whose box lies at
 * least as far as the nearest found so far are skipped, and patch `skip`
 * (-1 none), and once it is below `stop` that is the answer (the caller
 * asks only whether it is). */
double kerf__surf_mdist_to(const mdist *D, const double *q, double own, double stop, long skip)
{
    size_t k, c;
    double best = own;
    for (k = 0; k < D->np && !(best < stop); ++k) {
        if ((long)k == skip) continue;
        const double *b = D->box + 6 * k;
        double g = 0.0;
        for (c = 0; c < 3; ++c) {
            double e = q[c] < b[c] ? b[c] - q[c] : (q[c] > b[3 + c] ? q[c] - b[3 + c] : 0.0);
            g += e * e;
        }
        if (sqrt(g) >= best) continue;
        best = fmin(best, mdist_patch(D, k, q, best));
    }
    return best;
}

/* Whether q lies nearer than m->dlim to the progenitor. */
static int mb_nearer(const mbuild *m, const double *q)
{
    return kerf__surf_mdist_to(m->dist, q, fabs(m->d), m->dlim, m->skip) < m->dlim;
}

void kerf__surf_mdist_free(const kerf_allocator *a, mdist *D)
{
    kerf__free(a, D->seeds);
    kerf__free(a, D->box);
    kerf__free(a, D->reach);
    memset(D, 0, sizeof *D);
}

/* D over the np patches at P (which outlive it); 0 or KERF_ERR_NOMEM. */
kerf_status kerf__surf_mdist_init(const kerf_allocator *a, mdist *D, const kerf_patch *P, size_t np)
{
    size_t k, i, j, c, n = KERF_MESH_DIST_GRID;
    memset(D, 0, sizeof *D);
    D->np = np;
    D->patch = P;
    D->seeds = (double *)kerf__alloc(a, np * n * n * 3 * sizeof(double));
    D->box = (double *)kerf__alloc(a, np * 6 * sizeof(double));
    D->reach = (double *)kerf__alloc(a, np * sizeof(double));
    if (!D->seeds || !D->box || !D->reach) {
        kerf__surf_mdist_free(a, D);
        return KERF_ERR_NOMEM;
    }
    for (k = 0; k < np; ++k) {
        const kerf_patch *p = P + k;
        size_t cnt = (p->degree_u + 1) * (p->degree_v + 1);
        double *b = D->box + 6 * k;
        for (i = 0; i < n; ++i)
            for (j = 0; j < n; ++j)
                kerf_patch_eval(p, (double)i / (double)(n - 1), (double)j / (double)(n - 1),
                                D->seeds + 3 * (n * n * k + i * n + j), NULL);
        for (c = 0; c < 3; ++c) {
            b[c] = HUGE_VAL;
            b[3 + c] = -HUGE_VAL;
        }
        for (i = 0; i < cnt; ++i)
            for (c = 0; c < 3; ++c) {
                double x = p->points[p->dim * i + c];
                b[c] = fmin(b[c], x);
                b[3 + c] = fmax(b[3 + c], x);
            }
        D->reach[k] = 0.0;
        for (i = 0; i + 1 < n; ++i)
            for (j = 0; j + 1 < n; ++j) {
                const double *s0 = D->seeds + 3 * (n * n * k + i * n + j), *s1 = s0 + 3 * (n + 1);
                const double *s2 = s0 + 3, *s3 = s0 + 3 * n;
                double e = 0.0, f = 0.0;
                for (c = 0; c < 3; ++c) {
                    e += (s1[c] - s0[c]) * (s1[c] - s0[c]);
                    f += (s3[c] - s2[c]) * (s3[c] - s2[c]);
                }
                D->reach[k] = fmax(D->reach[k], KERF_MESH_DIST_REACH * sqrt(fmax(e, f)));
            }
    }
    return KERF_OK;
}

/* Whether the offset point at (u, v) lies in the swallowtail by distance:
 * nearer than m->dlim to the patch. */
static int mb_near_patch(const mbuild *m, double u, double v)
{
    double o[3];
    if (kerf__surf_offset_pt(m->patch, m->d, u, v, o) != 0) return 1; /* (a ridge point: no normal, on the cuspidal edge) */
    return mb_nearer(m, o);
}

/* Room in m->inside for vertex i's entry (-1, not known, where new); -1
 * out of memory. */
int kerf__surf_mb_side_room(mbuild *m, size_t i)
{
    if (i >= m->ninside) {
        size_t nc = m->nv > 2 * m->ninside ? m->nv : 2 * m->ninside + 1024, k;
        signed char *n;
        if (nc <= i) nc = i + 1;
        n = (signed char *)kerf__enlarge(m->a, m->inside, m->ninside, nc, 1);
        if (!n) return -1;
        for (k = m->ninside; k < nc; ++k) n[k] = -1;
        m->inside = n;
        m->ninside = nc;
    }
    return 0;
}

/* Vertex i's side of the cut (cached per vertex): bit 0 set in a region the
 * cut removes, bit 1 set "on" the cut (mb_mark_on); -1 out of memory. */
static int mb_side(mbuild *m, long i)
{
    if (kerf__surf_mb_side_room(m, (size_t)i) != 0) return -1;
    if (m->inside[i] < 0) m->inside[i] = (signed char)mb_nearer(m, m->xyz + 3 * i);
    return m->inside[i];
}

/* Where edge lo-hi (lo < hi), whose ends lie on either side, meets the cut:
 * the parameter from lo to hi where the distance to the patch crosses
 * m->dlim, by bisection from the ends in index order, so that both
 * triangles of the edge get the same bits (the same vertex). */
static double mb_edge_t(const mbuild *m, long lo, long hi, int out_is_hi)
{
    const double *a = m->uv + 2 * lo, *b = m->uv + 2 * hi;
    double in = out_is_hi ? 0.0 : 1.0, out = out_is_hi ? 1.0 : 0.0;
    int it;
    for (it = 0; it < KERF_MESH_DIST_BISECT; ++it) {
        double mid = 0.5 * (in + out);
        if (mb_near_patch(m, a[0] + mid * (b[0] - a[0]), a[1] + mid * (b[1] - a[1])))
            in = mid;
        else
            out = mid;
    }
    return out;
}

/* The first pass of the cut: an end of a crossed edge nearer than m->snap
 * (in space) to the crossing is "on" the cut, so that no piece thinner than
 * snap is made.  Vertices are marked rather than crossings moved onto
 * them: a crossing moved onto a vertex from only some of its edges can
 * leave the vertex's kept triangles in two fans. */
int kerf__surf_mb_mark_on(mbuild *m, long a, long b)
{
    long lo = a < b ? a : b, hi = a < b ? b : a;
    int slo = mb_side(m, lo), shi = mb_side(m, hi);
    const double *A, *B;
    double t, L;
    if (slo < 0 || shi < 0) return -1;
    if ((slo & 1) == (shi & 1)) return 0;
    t = mb_edge_t(m, lo, hi, !(shi & 1));
    A = m->xyz + 3 * lo;
    B = m->xyz + 3 * hi;
    L = sqrt((B[0] - A[0]) * (B[0] - A[0]) + (B[1] - A[1]) * (B[1] - A[1]) + (B[2] - A[2]) * (B[2] - A[2]));
    if (t * L <= m->snap) m->inside[lo] |= 2;
    if ((1.0 - t) * L <= m->snap) m->inside[hi] |= 2;
    return 0;
}

/* A piece of a cut triangle: the polygon p[0..n) (3 or 4 vertices, in the
 * triangle's order), a quadrilateral split along its shorter diagonal. */
static int mb_piece(mbuild *m, const long *p, size_t n)
{
    const double *P1, *P2, *P3, *P4;
    double d13 = 0, d24 = 0;
    int q;
    if (n < 3) return 0;
    if (n == 3) return kerf__surf_mb_tri(m, p[0], p[1], p[2]);
    P1 = m->xyz + 3 * p[0];
    P2 = m->xyz + 3 * p[1];
    P3 = m->xyz + 3 * p[2];
    P4 = m->xyz + 3 * p[3];
    for (q = 0; q < 3; ++q) {
        d13 += (P1[q] - P3[q]) * (P1[q] - P3[q]);
        d24 += (P2[q] - P4[q]) * (P2[q] - P4[q]);
    }
    if (d13 <= d24) return kerf__surf_mb_tri(m, p[0], p[1], p[2]) || kerf__surf_mb_tri(m, p[0], p[2], p[3]) ? -1 : 0;
    return kerf__surf_mb_tri(m, p[0], p[1], p[3]) || kerf__surf_mb_tri(m, p[1], p[2], p[3]) ? -1 : 0;
}

/* Emit triangle (a, b, c) (vertex indices, counter-clockwise), cut (after
 * mb_mark_on over every triangle): its part outside the swallowtails, the
 * polygon of its vertices outside or on the cut, in order, with the
 * crossings of its edges from an outside to an inside vertex between them
 * (marching triangles: neighbours share each edge's crossing, so the cut
 * mesh is conforming, and the vertices on the cut belong to the kept
 * part).  A triangle with all three vertices on the cut is kept where its
 * centroid is outside. */
int kerf__surf_mb_clip(mbuild *m, long a, long b, long c)
{
    long v[3] = { a, b, c }, poly[6];
    int sd[3], k, nout = 0, nin = 0;
    size_t n = 0;
    if (!m->trimming) return kerf__surf_mb_tri(m, a, b, c);
    for (k = 0; k < 3; ++k) {
        int s0 = mb_side(m, v[k]);
        if (s0 < 0) return -1;
        sd[k] = (s0 & 2) ? 2 : (s0 & 1); /* 0 outside, 1 inside, 2 on the cut */
        nout += sd[k] == 0;
        nin += sd[k] == 1;
    }
    if (nin == 0 && nout > 0) return kerf__surf_mb_tri(m, a, b, c);
    if (nout == 0) {
        if (nin > 0) return 0;
        {
            double gu = (m->uv[2 * a] + m->uv[2 * b] + m->uv[2 * c]) / 3;
            double gv = (m->uv[2 * a + 1] + m->uv[2 * b + 1] + m->uv[2 * c + 1]) / 3;
            return mb_near_patch(m, gu, gv) ? 0 : kerf__surf_mb_tri(m, a, b, c);
        }
    }
    for (k = 0; k < 3; ++k) {
        int e = (k + 1) % 3;
        if (sd[k] != 1) poly[n++] = v[k];
        if (sd[k] + sd[e] == 1) { /* one outside, one inside */
            long lo = v[k] < v[e] ? v[k] : v[e], hi = v[k] < v[e] ? v[e] : v[k], x;
            double t = mb_edge_t(m, lo, hi, sd[hi == v[k] ? k : e] == 0);
            x = kerf__surf_mb_vertex(m, m->uv[2 * lo] + t * (m->uv[2 * hi] - m->uv[2 * lo]),
                          m->uv[2 * lo + 1] + t * (m->uv[2 * hi + 1] - m->uv[2 * lo + 1]));
            if (x < 0 || kerf__surf_mb_side_room(m, (size_t)x) != 0) return -1;
            /* (outside, by the bisection's last test, and on the cut: the zipper's) */
            m->inside[x] = m->inside[x] < 0 ? 2 : (signed char)(m->inside[x] | 2);
            poly[n++] = x;
        }
    }
    return mb_piece(m, poly, n);
}

/* Whether the cut crosses triangle (a, b, c) simply enough for mb_clip:
 * each edge at most once, and where the polygons turn inside it, within
 * tol (in space) of the chord mb_clip puts between the two crossings.
 * 1 simple, 0 not, -1 no normal at a point evaluated. */
int kerf__surf_cut_simple(const mbuild *m, const polys *P, long a, long b, long c, double tol)
{
    const double *t[3] = { m->uv + 2 * a, m->uv + 2 * b, m->uv + 2 * c };
    double X[2][2], OX[2][3];
    size_t k, i, e, nx = 0;
    int have = 0;
    for (e = 0; e < 3; ++e) {
        double u;
        size_t n = seg_crossings(P, t[e], t[(e + 1) % 3], &u);
        if (n > 1) return 0;
        if (n == 1) {
            if (nx == 2) return 0;
            X[nx][0] = t[e][0] + u * (t[(e + 1) % 3][0] - t[e][0]);
            X[nx][1] = t[e][1] + u * (t[(e + 1) % 3][1] - t[e][1]);
            ++nx;
        }
    }
    if (nx == 1) return 0; /* (a polygon vertex on an edge: split it away) */
    for (k = 0; k < P->n; ++k)
        for (i = P->start[k]; i < P->start[k + 1]; ++i) {
            const double *q = P->xy + 2 * i;
            double d0 = (t[1][0] - t[0][0]) * (q[1] - t[0][1]) - (t[1][1] - t[0][1]) * (q[0] - t[0][0]);
            double d1 = (t[2][0] - t[1][0]) * (q[1] - t[1][1]) - (t[2][1] - t[1][1]) * (q[0] - t[1][0]);
            double d2 = (t[0][0] - t[2][0]) * (q[1] - t[2][1]) - (t[0][1] - t[2][1]) * (q[0] - t[2][0]);
            double O[3];
            if (!((d0 > 0 && d1 > 0 && d2 > 0) || (d0 < 0 && d1 < 0 && d2 < 0))) continue;
            if (nx == 0) return 0; /* a polygon wholly inside: split until it crosses edges */
            if (!have) {
                if (kerf__surf_offset_pt(m->patch, m->d, X[0][0], X[0][1], OX[0]) != 0 ||
                    kerf__surf_offset_pt(m->patch, m->d, X[1][0], X[1][1], OX[1]) != 0)
                    return -1;
                have = 1;
            }
            if (kerf__surf_offset_pt(m->patch, m->d, q[0], q[1], O) != 0) return -1;
            if (kerf__surf_seg_dist(O, OX[0], OX[1]) > tol) return 0;
        }
    return 1;
}

/* The cut polygons of the offset's self-intersections (curve points at
 * most `step` apart); 0 or a negative status. */
kerf_status kerf__surf_cut_polys(const kerf_patch *patch, double d, double step, const kerf_allocator *a, polys *P)
{
    size_t n = 0, i, k, np = 0;
    kerf_selfx_point *pts = NULL;
    size_t cap = KERF_SX_FIRST_CAP;
    kerf_status st;
    memset(P, 0, sizeof *P);
    /* (room for most searches' points at once: asking for the count first
     * ran every search twice) */
    for (;;) {
        pts = (kerf_selfx_point *)kerf__alloc(a, cap * sizeof *pts);
        if (!pts) return KERF_ERR_NOMEM;
        st = kerf_patch_offset_self_intersect(patch, d, step, pts, cap, &n, NULL);
        if (st != KERF_ERR_BUFFER || n <= cap) break;
        kerf__free(a, pts);
        cap = n;
    }
    if (st < 0) {
        kerf__free(a, pts);
        return st;
    }
    if (n == 0) {
        kerf__free(a, pts);
        P->warn = st;
        return KERF_OK;
    }
    P->warn = st; /* (the search stopped early: the mesh says so) */
    /* each curve: (s, t) forwards, then (u, v) backwards; a closed curve gives two loops */
    P->xy = (double *)kerf__alloc(a, 2 * n * 2 * sizeof(double));
    P->start = (size_t *)kerf__alloc(a, (2 * n + 2) * sizeof(size_t));
    P->first = (unsigned char *)kerf__alloc(a, 2 * n + 2);
    if (!P->xy || !P->start || !P->first) {
        kerf__free(a, pts);
        return KERF_ERR_NOMEM;
    }
    for (i = 0; i < n;) {
        size_t e = i;
        while (e < n && pts[e].curve == pts[i].curve) ++e;
        /* (an open point-type curve bounds nothing: its pre-images run
         * there and back along one line, a polygon without inside whose
         * every crossing is double -- the torus offset through its axis) */
        if (e - i >= 2 && !(pts[i].isolated && !pts[i].closed)) {
            P->first[P->n] = 1;
            P->start[P->n++] = np;
            for (k = i; k < e; ++k) {
                P->xy[2 * np] = pts[k].s;
                P->xy[2 * np + 1] = pts[k].t;
                ++np;
            }
            /* an isolated (point-type) curve bounds its region alone: (u, v) repeats (s, t) */
            if (!pts[i].isolated) {
                if (pts[i].closed) {
                    P->first[P->n] = 0;
                    P->start[P->n++] = np;
                }
                for (k = e; k-- > i;) {
                    P->xy[2 * np] = pts[k].u;
                    P->xy[2 * np + 1] = pts[k].v;
                    ++np;
                }
            }
        }
        i = e;
    }
    P->start[P->n] = np;
    P->np = np;
    kerf__free(a, pts);
    return KERF_OK;
}

