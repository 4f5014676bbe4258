#include "turning.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#ifndef M_PI_2
#define M_PI_2 1.57079632679489661923
#endif

/* ---- small vector helpers ---------------------------------------------------------------- */

static inline void cross(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x, out[1] = y, out[2] = z;
}

static inline double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Rotation matrix (row-major, body -> world) of q / |q|: exact for any non-zero q, so the
 * integrator's drift of |q| never bends the geometry between renormalizations. */
static void quat_matrix(const double *q, double Q[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double s = 2.0 / (w * w + x * x + y * y + z * z);
    double xs = x * s, ys = y * s, zs = z * s;
    double wx = w * xs, wy = w * ys, wz = w * zs;
    double xx = x * xs, xy = x * ys, xz = x * zs;
    double yy = y * ys, yz = y * zs, zz = z * zs;
    Q[0] = 1.0 - (yy + zz), Q[1] = xy - wz, Q[2] = xz + wy;
    Q[3] = xy + wz, Q[4] = 1.0 - (xx + zz), Q[5] = yz - wx;
    Q[6] = xz - wy, Q[7] = yz + wx, Q[8] = 1.0 - (xx + yy);
}

static inline void mat_vec(const double Q[9], const double v[3], double out[3])
{
    out[0] = Q[0] * v[0] + Q[1] * v[1] + Q[2] * v[2];
    out[1] = Q[3] * v[0] + Q[4] * v[1] + Q[5] * v[2];
    out[2] = Q[6] * v[0] + Q[7] * v[1] + Q[8] * v[2];
}

static void quat_normalize(double *q)
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; i++)
        q[i] /= n;
}

/* p = a * q (Hamilton product). */
static void quat_mul(const double a[4], const double q[4], double p[4])
{
    p[0] = a[0] * q[0] - a[1] * q[1] - a[2] * q[2] - a[3] * q[3];
    p[1] = a[0] * q[1] + a[1] * q[0] + a[2] * q[3] - a[3] * q[2];
    p[2] = a[0] * q[2] - a[1] * q[3] + a[2] * q[0] + a[3] * q[1];
    p[3] = a[0] * q[3] + a[1] * q[2] - a[2] * q[1] + a[3] * q[0];
}

/* Solves M x = b for a symmetric positive-definite n x n M (row-major, overwritten) by Cholesky. */
static void spd_solve(int n, double *M, double *b)
{
    for (int j = 0; j < n; j++) {
        double d = M[j * n + j];
        for (int k = 0; k < j; k++)
            d -= M[j * n + k] * M[j * n + k];
        d = sqrt(d);
        M[j * n + j] = d;
        double inv = 1.0 / d;
        for (int i = j + 1; i < n; i++) {
            double s = M[i * n + j];
            for (int k = 0; k < j; k++)
                s -= M[i * n + k] * M[j * n + k];
            M[i * n + j] = s * inv;
        }
    }
    for (int i = 0; i < n; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++)
            s -= M[i * n + k] * b[k];
        b[i] = s / M[i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (int k = i + 1; k < n; k++)
            s -= M[k * n + i] * b[k];
        b[i] = s / M[i * n + i];
    }
}

/* ---- the equations ----------------------------------------------------------------------- */

enum { NU = 5, NU_G = 3, NU_U = 4 }; /* generalized speeds: omega (3), gamma_dot, turner xi_dot */

typedef struct TurnCtx {
    const Robot *rb;
    const TurnInputs *in;
    double r, Ic, spin, zeta; /* the forwarder core's circle, spin inertia and ratio, friction (fwd_*) */
    bool fwd_known;    /* gamma(t) prescribed */
    bool turner_fixed; /* held, or no turner mass */
    bool gb;           /* the turner core is on the GB (else on the MM ellipse) */
    double gc[6];      /* prescribed gamma(t) = sum gc[i] t^i over the step, t local */
    /* RK4 evaluates twice at mid-step and a held core never moves: reuse their sines */
    double g_val, g_s, g_c;      /* last prescribed gamma, its sine and cosine */
    double u_s, u_c;             /* held turner on the MM: sin, cos of u */
    /* Coulomb drilling friction over the step: stuck (omega_z held at 0 by a torque the solve
     * finds), or slipping with the torque drill_tau */
    bool stuck;
    double drill_tau;
    int evals;
    double stuck_tau0; /* stuck: the torque the first evaluation needed (the step's start) */
} TurnCtx;

/* Everything an evaluation needs, computed from the state. */
typedef struct TurnKin {
    double Q[9];
    double w[3];         /* shell angular velocity, world */
    double e[3];         /* axle (body y) in the world */
    double g, gd, gdd;   /* forwarder core: angle, rate, (prescribed) acceleration */
    double ud;           /* turner core path rate */
    double rc[3], tc[3]; /* forwarder core: position from the centre, tangent d/dgamma (world) */
    double rt[3], tt[3]; /* turner core: position from the centre, tangent d/dxi (world) */
} TurnKin;

static void prescribed_gamma(const double c[6], double t, double *g, double *gd, double *gdd)
{
    *g = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
    *gd = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
    *gdd = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
}

/* Turner core on its path, shell frame: point and tangent d/dxi.  The second derivative is -p on
 * the MM (ellipse parameter) and 0 on the GB (straight). */
static void turner_point(const Robot *rb, bool gb, double xi, double su, double cu, double p[3], double pd[3])
{
    if (gb) {
        p[0] = 0.0, p[1] = xi, p[2] = 0.0;
        pd[0] = 0.0, pd[1] = 1.0, pd[2] = 0.0;
    } else {
        p[0] = rb->ht_b * cu, p[1] = rb->ht_a * su, p[2] = 0.0;
        pd[0] = -rb->ht_b * su, pd[1] = rb->ht_a * cu, pd[2] = 0.0;
    }
}

static void kinematics(TurnCtx *c, double t, const double *x, TurnKin *k)
{
    const Robot *rb = c->rb;
    quat_matrix(x + TS_QW, k->Q);
    k->w[0] = x[TS_WX], k->w[1] = x[TS_WY], k->w[2] = x[TS_WZ];
    k->e[0] = k->Q[1], k->e[1] = k->Q[4], k->e[2] = k->Q[7];
    double sg, cg, su = 0.0, cu = 1.0;
    if (c->fwd_known) {
        prescribed_gamma(c->gc, t, &k->g, &k->gd, &k->gdd);
        if (k->g != c->g_val) {
            c->g_val = k->g;
            c->g_s = sin(k->g), c->g_c = cos(k->g);
        }
        sg = c->g_s, cg = c->g_c;
    } else {
        k->g = x[TS_GAMMA], k->gd = x[TS_GAMMA_DOT], k->gdd = 0.0;
        sg = sin(k->g), cg = cos(k->g);
    }
    double xi = x[TS_U];
    k->ud = c->turner_fixed ? 0.0 : x[TS_U_DOT];
    if (!c->gb) {
        if (c->turner_fixed)
            su = c->u_s, cu = c->u_c;
        else
            su = sin(xi), cu = cos(xi);
    }
    double r = c->r, pc[3] = {-r * sg, 0.0, -r * cg}, pcd[3] = {-r * cg, 0.0, r * sg};
    double pt[3], ptd[3];
    turner_point(rb, c->gb, xi, su, cu, pt, ptd);
    mat_vec(k->Q, pc, k->rc);
    mat_vec(k->Q, pcd, k->tc);
    mat_vec(k->Q, pt, k->rt);
    mat_vec(k->Q, ptd, k->tt);
}

/* Turner tube friction, N s/m: the forwarder's zeta as a force per speed (zeta / r^2), scaled by
 * the cores' mass ratio (friction in a tube grows with the core's weight).  The damping rate is
 * then the forwarder core's whatever mt is: a light core does not make the equations stiff. */
static inline double turner_friction(const Robot *rb)
{
    return rb->zeta / (rb->r * rb->r) * (rb->mt / rb->mc);
}

/* Adds m (|d|^2 I - d d^T) to the omega-omega block. */
static inline void add_point_inertia(double *M, double m, const double d[3])
{
    double xx = m * d[0] * d[0], yy = m * d[1] * d[1], zz = m * d[2] * d[2];
    double xy = m * d[0] * d[1], xz = m * d[0] * d[2], yz = m * d[1] * d[2];
    M[0] += yy + zz, M[NU + 1] += xx + zz, M[2 * NU + 2] += xx + yy;
    M[1] -= xy, M[NU] -= xy;
    M[2] -= xz, M[2 * NU] -= xz;
    M[NU + 2] -= yz, M[2 * NU + 1] -= yz;
}

/* The mass matrix M (5x5) of the generalized speeds nu = (omega, gamma_dot, xi_dot), and, if f
 * is not NULL, the right-hand side f of M nu' = f: Kane's equations, whose omega rows are the
 * angular momentum balance about the contact point and whose last two rows are the cores'
 * equations along their tubes (docs/turning.md, section 2). */
static void mass_and_forces(const TurnCtx *c, const TurnKin *k, double *M, double *f)
{
    const Robot *rb = c->rb;
    const double R = rb->R, mc = rb->mc, mt = rb->mt, Ic = c->Ic, Ick = c->Ic * c->spin;
    double dc[3] = {k->rc[0], k->rc[1], k->rc[2] + R}; /* from the contact point */
    double dt[3] = {k->rt[0], k->rt[1], k->rt[2] + R};

    memset(M, 0, sizeof(double) * NU * NU);
    for (int i = 0; i < 3; i++)
        M[i * NU + i] = rb->Is + Ic + rb->Ms * R * R;
    M[2 * NU + 2] -= rb->Ms * R * R; /* the shell centre: Ms (R^2 I - R^2 z z^T) */
    add_point_inertia(M, mc, dc);
    add_point_inertia(M, mt, dt);
    double a[3];
    cross(dc, k->tc, a);
    for (int i = 0; i < 3; i++)
        M[i * NU + NU_G] = M[NU_G * NU + i] = mc * a[i] + Ick * k->e[i];
    cross(dt, k->tt, a);
    for (int i = 0; i < 3; i++)
        M[i * NU + NU_U] = M[NU_U * NU + i] = mt * a[i];
    M[NU_G * NU + NU_G] = mc * dot(k->tc, k->tc) + Ick * c->spin;
    M[NU_U * NU + NU_U] = mt * dot(k->tt, k->tt);
    if (!f)
        return;

    /* Velocity-dependent accelerations: a_i = omega' x d_i + tangent_i xi_i'' + bias_i with
     * bias_i = w x (w x r_i) + 2 xi' w x tangent_i + xi'^2 Q p''(xi). */
    const double *w = k->w;
    double wr[3], wwr[3], wtan[3], bc[3], bt[3];
    cross(w, k->rc, wr);
    cross(w, wr, wwr);
    cross(w, k->tc, wtan);
    for (int i = 0; i < 3; i++)
        bc[i] = wwr[i] + 2.0 * k->gd * wtan[i] - k->gd * k->gd * k->rc[i];
    cross(w, k->rt, wr);
    cross(w, wr, wwr);
    cross(w, k->tt, wtan);
    double curv = c->gb ? 0.0 : 1.0;
    for (int i = 0; i < 3; i++)
        bt[i] = wwr[i] + 2.0 * k->ud * wtan[i] - curv * k->ud * k->ud * k->rt[i];
    /* Net applied-minus-inertial force on each core: gravity - m bias. */
    double Fc[3] = {-mc * bc[0], -mc * bc[1], -mc * (bc[2] + rb->g)};
    double Ft[3] = {-mt * bt[0], -mt * bt[1], -mt * (bt[2] + rb->g)};
    double mom_c[3], mom_t[3], we[3];
    cross(dc, Fc, mom_c);
    cross(dt, Ft, mom_t);
    cross(w, k->e, we);
    /* rolling resistance on the horizontal spin, drilling friction on the vertical one */
    f[0] = mom_c[0] + mom_t[0] - Ick * k->gd * we[0] - rb->zeta * w[0];
    f[1] = mom_c[1] + mom_t[1] - Ick * k->gd * we[1] - rb->zeta * w[1];
    f[2] = mom_c[2] + mom_t[2] - Ick * k->gd * we[2] - rb->zeta_d * w[2];
    f[NU_G] = dot(k->tc, Fc);
    if (!c->fwd_known)
        f[NU_G] += c->in->tau - c->zeta * k->gd;
    double tlen2 = dot(k->tt, k->tt);
    f[NU_U] = dot(k->tt, Ft) - turner_friction(rb) * tlen2 * k->ud;
    if (c->in->turner == TURNER_PUSH)
        f[NU_U] += c->in->push_N * sqrt(tlen2);
}

/* y = A^-1 b for the symmetric positive-definite omega block A (rows of M), by cofactors. */
static inline void sym3_solve(const double *M, const double b[3], double y[3])
{
    double a = M[0], bb = M[1], c = M[2], d = M[NU + 1], e = M[NU + 2], f = M[2 * NU + 2];
    double c00 = d * f - e * e, c01 = c * e - bb * f, c02 = bb * e - c * d;
    double c11 = a * f - c * c, c12 = bb * c - a * e, c22 = a * d - bb * bb;
    double inv = 1.0 / (a * c00 + bb * c01 + c * c02);
    y[0] = (c00 * b[0] + c01 * b[1] + c02 * b[2]) * inv;
    y[1] = (c01 * b[0] + c11 * b[1] + c12 * b[2]) * inv;
    y[2] = (c02 * b[0] + c12 * b[1] + c22 * b[2]) * inv;
}

/* Solves M nu' = f for the unknown accelerations only: the known ones (prescribed forwarder core,
 * held turner core) move to the right-hand side.  M is the omega block bordered by the gamma and
 * xi rows, which do not couple with each other (M[G][U] = 0), so a 3x3 solve and a Schur
 * complement of at most 2x2 do it.  On return f holds all five accelerations.  If f2 is not
 * NULL it is solved too, with the same M and the known accelerations 0 (the stuck drilling
 * friction's unit torque), reusing the factors. */
static void solve_unknowns(const TurnCtx *c, const double *M, double *f, double gdd, double *f2)
{
    if (c->fwd_known) {
        for (int i = 0; i < 3; i++)
            f[i] -= M[i * NU + NU_G] * gdd;
        f[NU_G] = gdd;
        if (f2)
            f2[NU_G] = 0.0;
    }
    if (c->turner_fixed) {
        f[NU_U] = 0.0;
        if (f2)
            f2[NU_U] = 0.0;
    }
    int extra[2], k = 0;
    if (!c->fwd_known)
        extra[k++] = NU_G;
    if (!c->turner_fixed)
        extra[k++] = NU_U;
    /* S = C - B^T A^-1 B (at most 2x2) from the columns A^-1 B */
    double col[2][3], S[2][2];
    for (int p = 0; p < k; p++) {
        int j = extra[p];
        double bj[3] = {M[j * NU], M[j * NU + 1], M[j * NU + 2]};
        sym3_solve(M, bj, col[p]);
    }
    for (int p = 0; p < k; p++) {
        int j = extra[p];
        for (int q = 0; q < k; q++)
            S[p][q] = (p == q ? M[j * NU + j] : 0.0) -
                      (M[j * NU] * col[q][0] + M[j * NU + 1] * col[q][1] + M[j * NU + 2] * col[q][2]);
    }
    for (double *rhs = f; rhs; rhs = rhs == f ? f2 : NULL) {
        /* S x2 = f2 - B^T A^-1 f1;  then x1 = A^-1 f1 - A^-1 B x2 */
        double y0[3], r[2], x2[2];
        sym3_solve(M, rhs, y0); /* A^-1 f1 */
        for (int p = 0; p < k; p++) {
            int j = extra[p];
            r[p] = rhs[j] - (M[j * NU] * y0[0] + M[j * NU + 1] * y0[1] + M[j * NU + 2] * y0[2]);
        }
        if (k == 1) {
            x2[0] = r[0] / S[0][0];
        } else if (k == 2) {
            double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
            x2[0] = (S[1][1] * r[0] - S[0][1] * r[1]) / det;
            x2[1] = (S[0][0] * r[1] - S[1][0] * r[0]) / det;
        }
        for (int i = 0; i < 3; i++) {
            double v = y0[i];
            for (int p = 0; p < k; p++)
                v -= col[p][i] * x2[p];
            rhs[i] = v;
        }
        for (int p = 0; p < k; p++)
            rhs[extra[p]] = x2[p];
    }
}

static void turn_deriv(double t, const double *x, double *dx, void *vctx)
{
    TurnCtx *c = vctx;
    TurnKin k;
    kinematics(c, t, x, &k);
    double M[NU * NU], f[NU];
    mass_and_forces(c, &k, M, f);
    if (c->stuck) {
        /* omega_z' = 0: the drilling torque lam on the shell is the unknown of the z row */
        double e[NU] = {0, 0, 1.0, 0, 0};
        solve_unknowns(c, M, f, k.gdd, e);
        double lam = -f[2] / e[2];
        for (int i = 0; i < NU; i++)
            f[i] += lam * e[i];
        f[2] = 0.0;
        if (c->evals++ == 0)
            c->stuck_tau0 = lam;
    } else {
        f[2] += c->drill_tau;
        solve_unknowns(c, M, f, k.gdd, NULL);
    }

    const double *q = x + TS_QW, *w = k.w;
    /* q' = 1/2 (0, w) q for the world-frame angular velocity w. */
    dx[TS_QW] = -0.5 * (w[0] * q[1] + w[1] * q[2] + w[2] * q[3]);
    dx[TS_QX] = 0.5 * (w[0] * q[0] + w[1] * q[3] - w[2] * q[2]);
    dx[TS_QY] = 0.5 * (w[1] * q[0] + w[2] * q[1] - w[0] * q[3]);
    dx[TS_QZ] = 0.5 * (w[2] * q[0] + w[0] * q[2] - w[1] * q[1]);
    /* No slip: the centre moves at w x (R z). */
    dx[TS_X] = c->rb->R * w[1];
    dx[TS_Y] = -c->rb->R * w[0];
    dx[TS_WX] = f[0], dx[TS_WY] = f[1], dx[TS_WZ] = f[2];
    dx[TS_GAMMA] = k.gd;
    dx[TS_GAMMA_DOT] = f[NU_G];
    dx[TS_U] = k.ud;
    dx[TS_U_DOT] = c->turner_fixed ? 0.0 : f[NU_U];
}

void turn_fwd_core(const TurnModel *m, const Robot *rb, double *r, double *Ic, double *zeta)
{
    *r = isnan(m->fwd_r) ? rb->r : m->fwd_r;
    *Ic = isnan(m->fwd_Ic) ? rb->Ic : m->fwd_Ic;
    *zeta = isnan(m->fwd_zeta) ? rb->zeta : m->fwd_zeta;
}

static void ctx_make(TurnCtx *c, const TurnModel *m, const Robot *rb, const TurnInputs *in)
{
    memset(c, 0, sizeof *c);
    c->rb = rb;
    c->in = in;
    turn_fwd_core(m, rb, &c->r, &c->Ic, &c->zeta);
    c->spin = m->fwd_spin;
    c->fwd_known = in->fwd == TURN_FWD_PRESCRIBED;
    c->turner_fixed = m->held || !(rb->mt > 0.0);
    c->gb = m->path == TURN_PATH_GB;
    c->g_val = NAN;
    if (!c->gb && c->turner_fixed)
        c->u_s = sin(m->x[TS_U]), c->u_c = cos(m->x[TS_U]);
}

/* Coefficients of gamma(t) on [0, h] from the end states (Hermite, quintic or cubic). */
static void hermite(const TurnInputs *in, double h, double c[6])
{
    double g0 = in->gamma0, v0 = in->gamma_dot0, a0 = in->gamma_ddot0;
    double g1 = in->gamma1, v1 = in->gamma_dot1, a1 = in->gamma_ddot1;
    double d = g1 - g0;
    memset(c, 0, sizeof(double) * 6);
    c[0] = g0;
    c[1] = v0;
    if (isfinite(a0) && isfinite(a1)) {
        c[2] = 0.5 * a0;
        c[3] = (20.0 * d - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h * h) / (2.0 * h * h * h);
        c[4] = (-30.0 * d + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h * h) / (2.0 * h * h * h * h);
        c[5] = (12.0 * d - 6.0 * (v1 + v0) * h - (a0 - a1) * h * h) / (2.0 * h * h * h * h * h);
    } else {
        c[2] = (3.0 * d / h - 2.0 * v0 - v1) / h;
        c[3] = (-2.0 * d / h + v0 + v1) / (h * h);
    }
}

/* ---- the turner tube's geometry ---------------------------------------------------------- */

void turn_ht_point(const Robot *rb, double u, double p[3])
{
    p[0] = rb->ht_b * cos(u);
    p[1] = rb->ht_a * sin(u);
    p[2] = 0.0;
}

/* Arc length from u = 0 to x in [0, pi/2]: 24-point Gauss-Legendre (for the default tube the
 * speed is smooth and varies by under 20 %, so this is exact to rounding). */
static double arc_quarter(const Robot *rb, double x)
{
    static const double node[12] = {0.0640568928626056, 0.1911188674736163, 0.3150426796961634,
                                    0.4337935076260451, 0.5454214713888396, 0.6480936519369755,
                                    0.7401241915785544, 0.8200019859739029, 0.8864155270044011,
                                    0.9382745520027328, 0.9747285559713095, 0.9951872199970213};
    static const double wt[12] = {0.1279381953467522, 0.1258374563468284, 0.1216704729278033,
                                  0.1155056680537256, 0.1074442701159656, 0.0976186521041139,
                                  0.0861901615319532, 0.0733464814110803, 0.0592985849154367,
                                  0.0442774388174197, 0.0285313886289338, 0.0123412297999873};
    double a = rb->ht_a, b = rb->ht_b, half = 0.5 * x, sum = 0.0;
    for (int i = 0; i < 12; i++) {
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double u = half * (1.0 + sgn * node[i]);
            double su = sin(u), cu = cos(u);
            sum += wt[i] * sqrt(b * b * su * su + a * a * cu * cu);
        }
    }
    return half * sum;
}

double turn_ht_length(const Robot *rb)
{
    return 4.0 * arc_quarter(rb, M_PI_2);
}

double turn_ht_s_of_u(const Robot *rb, double u)
{
    double quarter = arc_quarter(rb, M_PI_2);
    double n = floor(u / M_PI_2);
    double rem = u - n * M_PI_2;
    long ni = (long)n;
    /* the speed has period pi and is even about every multiple of pi/2 */
    double part = (ni % 2 == 0) ? arc_quarter(rb, rem) : quarter - arc_quarter(rb, M_PI_2 - rem);
    return n * quarter + part;
}

double turn_ht_u_of_s(const Robot *rb, double s)
{
    double L = turn_ht_length(rb);
    s -= L * floor(s / L + 0.5); /* [-L/2, L/2) */
    double u = 2.0 * M_PI * s / L;
    for (int it = 0; it < 12; it++) {
        double su = sin(u), cu = cos(u);
        double speed = sqrt(rb->ht_b * rb->ht_b * su * su + rb->ht_a * rb->ht_a * cu * cu);
        double du = (turn_ht_s_of_u(rb, u) - s) / speed;
        u -= du;
        if (fabs(du) < 1e-15)
            break;
    }
    return u;
}

int turn_ht_parse_position(const Robot *rb, const char *text, TurnPath *path, double *s)
{
    double L = turn_ht_length(rb);
    if (strcmp(text, "front") == 0)
        *path = TURN_PATH_MM, *s = 0.0;
    else if (strcmp(text, "back") == 0)
        *path = TURN_PATH_MM, *s = 0.5 * L;
    else if (strcmp(text, "left") == 0)
        *s = *path == TURN_PATH_MM ? 0.25 * L : rb->ht_a;
    else if (strcmp(text, "right") == 0)
        *s = *path == TURN_PATH_MM ? -0.25 * L : -rb->ht_a;
    else if (strcmp(text, "centre") == 0 || strcmp(text, "center") == 0)
        *path = TURN_PATH_GB, *s = 0.0;
    else {
        char *end;
        double v = strtod(text, &end);
        if (end == text || *end != '\0' || !isfinite(v))
            return -1;
        *s = v;
    }
    return 0;
}

/* u of s, exact at the named points (their u are the multiples of pi/2). */
static double u_of_s_exact(const Robot *rb, double s)
{
    double L = turn_ht_length(rb);
    s -= L * floor(s / L + 0.5); /* [-L/2, L/2): the quarter count below stays small */
    double q = s / (0.25 * L);
    double qr = nearbyint(q);
    if (fabs(q - qr) < 1e-12) {
        long n = (long)qr % 4;
        if (n < 0)
            n += 4;
        static const double us[4] = {0.0, M_PI_2, M_PI, -M_PI_2};
        return us[n];
    }
    return turn_ht_u_of_s(rb, s);
}

/* The speed |p'(u)| = sqrt(a^2 cos^2 u + b^2 sin^2 u) has period pi: its cosine series
 * f0 + sum f_k cos(2 k u) integrates to s(u) = f0 u + sum f_k / (2 k) sin(2 k u).  The trapezoid
 * rule is spectrally accurate for periodic integrands; the terms fall off like ((a-b)/(a+b))^(2k). */
static void arc_refresh(TurnModel *m, const Robot *rb)
{
    if (m->arc_a == rb->ht_a && m->arc_b == rb->ht_b)
        return;
    enum { NS = 128 };
    double a = rb->ht_a, b = rb->ht_b, f[NS];
    for (int j = 0; j < NS; j++) {
        double u = M_PI * j / NS, su = sin(u), cu = cos(u);
        f[j] = sqrt(a * a * cu * cu + b * b * su * su);
    }
    double f0 = 0.0;
    for (int j = 0; j < NS; j++)
        f0 += f[j];
    f0 /= NS;
    m->arc[0] = f0;
    m->arc_n = 0;
    for (int k = 1; k <= TURN_ARC_K; k++) {
        double fk = 0.0;
        for (int j = 0; j < NS; j++)
            fk += f[j] * cos(2.0 * M_PI * k * j / NS);
        fk *= 2.0 / NS;
        m->arc[k] = fk / (2.0 * k);
        if (fabs(m->arc[k]) < 1e-16 * f0) {
            m->arc_n = k;
            break;
        }
    }
    m->arc_a = rb->ht_a, m->arc_b = rb->ht_b;
}

static double arc_series(const TurnModel *m, double u)
{
    /* sin(2 k u) by the Chebyshev recurrence from one sine and cosine */
    double c2 = 2.0 * cos(2.0 * u), sk_1 = 0.0, sk = sin(2.0 * u), sum = 0.0;
    for (int k = 1; k <= m->arc_n; k++) {
        sum += m->arc[k] * sk;
        double next = c2 * sk - sk_1;
        sk_1 = sk, sk = next;
    }
    return m->arc[0] * u + sum;
}

/* ---- lifecycle and stepping ------------------------------------------------------------- */

/* State coordinate of a path coordinate: u on the MM (cached: hold and dam positions stay put
 * for many steps), y itself on the GB. */
static double xi_of(TurnModel *m, const Robot *rb, TurnPath path, double s)
{
    if (path == TURN_PATH_GB)
        return s;
    if (s != m->cache_s || rb->ht_a != m->cache_a || rb->ht_b != m->cache_b) {
        m->cache_s = s, m->cache_a = rb->ht_a, m->cache_b = rb->ht_b;
        m->cache_u = u_of_s_exact(rb, s);
    }
    return m->cache_u;
}

TurnInputs turn_inputs_default(void)
{
    return (TurnInputs){
        .fwd = TURN_FWD_PRESCRIBED,
        .gamma_ddot0 = NAN,
        .gamma_ddot1 = NAN,
        .turner = TURNER_HOLD,
        .path = TURN_PATH_GB,
        .hold_s = 0.0,
        .catch_s = NAN,
    };
}

void turn_init(TurnModel *m, const Robot *rb)
{
    memset(m, 0, sizeof *m);
    m->x[TS_QW] = 1.0;
    m->path = TURN_PATH_GB;
    m->held = true;
    m->integrator = ODE_RK4;
    m->adaptive = ode_adaptive_default();
    m->cache_s = NAN;
    m->arc_a = NAN;
    m->g_val = NAN;
    m->fwd_r = m->fwd_Ic = m->fwd_zeta = NAN;
    m->fwd_spin = 1.0;
    arc_refresh(m, rb);
}

/* The Coulomb drilling friction's torque limit, N m: mu_drill times the weight. */
static double drill_limit(const Robot *rb)
{
    return rb->mu_drill * (rb->Ms + rb->mc + rb->mt) * rb->g;
}

/* Plastic impact that stops the turner core relative to its tube: the impulse acts along the
 * tube only, so angular momentum about the contact point is kept (the contact's impulse passes
 * through it) and a prescribed forwarder core keeps its speed. */
static void stop_turner(TurnModel *m, const Robot *rb, TurnFwdMode fwd)
{
    double ud = m->x[TS_U_DOT];
    m->x[TS_U_DOT] = 0.0;
    if (ud == 0.0 || !(rb->mt > 0.0))
        return;
    TurnInputs in = turn_inputs_default();
    in.fwd = fwd;
    TurnModel free_m = *m;
    free_m.held = false;
    free_m.x[TS_U_DOT] = ud;
    TurnCtx c;
    ctx_make(&c, &free_m, rb, &in);
    c.fwd_known = false; /* gamma and gamma_dot from the state */
    TurnKin k;
    kinematics(&c, 0.0, free_m.x, &k);
    double M[NU * NU], y[NU] = {0, 0, 0, 0, 1.0};
    mass_and_forces(&c, &k, M, NULL);
    if (fwd == TURN_FWD_PRESCRIBED) { /* the prescribed core takes no part: its row is fixed */
        for (int i = 0; i < NU; i++)
            M[i * NU + NU_G] = M[NU_G * NU + i] = 0.0;
        M[NU_G * NU + NU_G] = 1.0;
    }
    spd_solve(NU, M, y); /* y = M^-1 e_u; the impulse is lambda e_u with lambda = -ud / y_u */
    double lam = -ud / y[NU_U];
    m->x[TS_WX] += lam * y[0];
    m->x[TS_WY] += lam * y[1];
    m->x[TS_WZ] += lam * y[2];
    if (fwd == TURN_FWD_TORQUE)
        m->x[TS_GAMMA_DOT] += lam * y[NU_G];
}

void turn_place_turner(TurnModel *m, const Robot *rb, TurnPath path, double s, bool hold, TurnFwdMode fwd)
{
    stop_turner(m, rb, fwd);
    if (path == TURN_PATH_GB)
        s = fmax(-rb->ht_a, fmin(rb->ht_a, s));
    m->path = path;
    m->x[TS_U] = xi_of(m, rb, path, s);
    m->x[TS_U_DOT] = 0.0;
    m->held = hold;
    m->u_held = m->x[TS_U];
    m->caught = false;
}

static double heading_of(const double Q[9])
{
    return atan2(-Q[1], Q[4]);
}

static void update_heading(TurnModel *m)
{
    double Q[9];
    quat_matrix(m->x + TS_QW, Q);
    double h = heading_of(Q);
    double d = remainder(h - m->heading, 2.0 * M_PI);
    m->heading += d;
}

/* Is the turner core at an axle-end junction?  Returns +1 (left), -1 (right) or 0. */
static int at_junction(const TurnModel *m, const Robot *rb)
{
    double xi = m->x[TS_U];
    if (m->path == TURN_PATH_GB) {
        if (fabs(xi - rb->ht_a) < 1e-12)
            return 1;
        if (fabs(xi + rb->ht_a) < 1e-12)
            return -1;
        return 0;
    }
    double d = remainder(xi - M_PI_2, 2.0 * M_PI);
    if (fabs(d) < 1e-12)
        return 1;
    if (fabs(remainder(xi + M_PI_2, 2.0 * M_PI)) < 1e-12)
        return -1;
    return 0;
}

/* Moves a core that sits at a junction onto the other path (same point, at rest). */
static void switch_path(TurnModel *m, const Robot *rb, int side)
{
    if (m->path == TURN_PATH_GB) {
        m->path = TURN_PATH_MM;
        m->x[TS_U] = side > 0 ? M_PI_2 : -M_PI_2;
    } else {
        m->path = TURN_PATH_GB;
        m->x[TS_U] = side > 0 ? rb->ht_a : -rb->ht_a;
    }
    m->x[TS_U_DOT] = 0.0;
    m->u_held = m->x[TS_U];
}

/* The generalized force along the GB that its end stop must supply to keep the core there
 * (> 0 pushes towards +y).  The stop can only push inwards, so the core leaves when it would
 * have to pull. */
static double end_stop_force(const TurnModel *m, const Robot *rb, const TurnInputs *in, const double gc[6])
{
    TurnCtx c;
    ctx_make(&c, m, rb, in);
    c.turner_fixed = true;
    memcpy(c.gc, gc, sizeof c.gc);
    TurnKin k;
    kinematics(&c, 0.0, m->x, &k);
    double M[NU * NU], Mc[NU * NU], f[NU];
    mass_and_forces(&c, &k, M, f);
    memcpy(Mc, M, sizeof M);
    double fu = f[NU_U];
    solve_unknowns(&c, Mc, f, k.gdd, NULL);
    double lam = -fu;
    for (int j = 0; j < NU_U; j++)
        lam += M[NU_U * NU + j] * f[j];
    return lam;
}

/* The turner's constraint for this step, from the inputs. */
static void apply_turner_mode(TurnModel *m, const Robot *rb, const TurnInputs *in, const double gc[6])
{
    if (in->turner == TURNER_HOLD) {
        double xi = xi_of(m, rb, in->path, in->path == TURN_PATH_GB ? fmax(-rb->ht_a, fmin(rb->ht_a, in->hold_s))
                                                                   : in->hold_s);
        bool same = m->path == in->path &&
                    fabs(in->path == TURN_PATH_GB ? m->x[TS_U] - xi : remainder(m->x[TS_U] - xi, 2.0 * M_PI)) < 1e-12;
        if (m->held && !m->caught && same)
            return;
        turn_place_turner(m, rb, in->path, in->hold_s, true, in->fwd);
        return;
    }
    int side = at_junction(m, rb);
    if (m->held) {
        bool keep = false;
        if (m->caught && m->path == in->path) {
            if (m->path == TURN_PATH_GB && side != 0)
                keep = side * end_stop_force(m, rb, in, gc) < 0.0; /* pressed against the end */
            else if (isfinite(in->catch_s))
                keep = fabs(remainder(m->u_held - xi_of(m, rb, in->path, in->catch_s), 2.0 * M_PI)) < 1e-12;
        }
        if (!keep) {
            m->held = false;
            m->caught = false;
            m->x[TS_U_DOT] = 0.0;
        }
    }
    if (!m->held && side != 0 && m->path != in->path && m->x[TS_U_DOT] == 0.0)
        switch_path(m, rb, side); /* released at a junction onto the other path */
}

/* After a step: dams, GB ends and junction gates act on a core that reached them. */
static void check_stops(TurnModel *m, const Robot *rb, const TurnInputs *in, double xi_before)
{
    if (m->held || in->turner == TURNER_HOLD)
        return;
    double xi = m->x[TS_U];
    if (m->path == TURN_PATH_GB) {
        double a = rb->ht_a;
        int side = xi >= a ? 1 : xi <= -a ? -1 : 0;
        if (isfinite(in->catch_s) && in->path == TURN_PATH_GB) {
            double cs = fmax(-a, fmin(a, in->catch_s));
            if ((xi_before - cs) * (xi - cs) <= 0.0 && xi_before != cs) {
                stop_turner(m, rb, in->fwd);
                m->x[TS_U] = cs;
                m->held = m->caught = true;
                m->u_held = cs;
                return;
            }
        }
        if (side == 0)
            return;
        stop_turner(m, rb, in->fwd);
        m->x[TS_U] = side * a;
        if (in->path == TURN_PATH_MM) {
            switch_path(m, rb, side);
        } else {
            m->held = m->caught = true;
            m->u_held = m->x[TS_U];
        }
        return;
    }
    /* on the MM: the first stop crossed, a dam or (asked into the GB) a junction */
    double lo = fmin(xi_before, xi), hi = fmax(xi_before, xi), best = NAN;
    int kind = 0;
    if (isfinite(in->catch_s) && in->path == TURN_PATH_MM) {
        double uc = xi_of(m, rb, TURN_PATH_MM, in->catch_s);
        double t = uc + 2.0 * M_PI * ceil((lo - uc) / (2.0 * M_PI));
        if (t <= hi)
            best = t, kind = 1;
    }
    if (in->path == TURN_PATH_GB) {
        for (int sd = -1; sd <= 1; sd += 2) {
            double uj = sd * M_PI_2;
            double t = uj + 2.0 * M_PI * ceil((lo - uj) / (2.0 * M_PI));
            bool nearer = !isfinite(best) || (xi > xi_before ? t < best : t > best);
            if (t <= hi && nearer)
                best = t, kind = 2 * sd;
        }
    }
    if (!kind)
        return;
    stop_turner(m, rb, in->fwd);
    m->x[TS_U] = best;
    if (kind == 1) {
        m->held = m->caught = true;
        m->u_held = best;
    } else {
        switch_path(m, rb, kind / 2);
    }
}

/* Integrates the state from t0 to t1 (local times of the step) with the drilling friction as c
 * says (stuck, or slipping with c->drill_tau).  Returns 0 or -1 with a message. */
static int integrate(TurnModel *m, TurnCtx *c, double t0, double t1, char *err, size_t errsz)
{
    c->evals = 0;
    if (m->integrator == ODE_RK4) {
        ode_rk4_step(turn_deriv, c, TS_N, t0, m->x, t1 - t0);
    } else if (ode_dopri5(turn_deriv, c, TS_N, t0, t1, m->x, &m->adaptive) != 0) {
        snprintf(err, errsz, "turning model: the adaptive step fell below %g s", m->adaptive.h_min);
        return -1;
    }
    return 0;
}

/* From t0 to dt with omega_z = 0 at t0: stuck while the torque the contact must give at t0 is
 * within the limit, else slipping with the limit in that torque's direction from t0 on.  Returns
 * the contact's torque over the interval (N m), or NAN on error. */
static double stick_or_slip(TurnModel *m, TurnCtx *c, double limit, double t0, double dt, char *err, size_t errsz)
{
    double x0[TS_N];
    memcpy(x0, m->x, sizeof x0);
    OdeAdaptive adaptive0 = m->adaptive;
    c->stuck = true;
    if (integrate(m, c, t0, dt, err, errsz) != 0)
        return NAN;
    if (fabs(c->stuck_tau0) <= limit)
        return c->stuck_tau0;
    memcpy(m->x, x0, sizeof x0); /* breaks loose: the friction gives what it can */
    m->adaptive = adaptive0;
    c->stuck = false;
    c->drill_tau = copysign(limit, c->stuck_tau0);
    return integrate(m, c, t0, dt, err, errsz) != 0 ? NAN : c->drill_tau;
}

/* One step with the Coulomb drilling friction at the contact, its torque limit tau_d = mu_drill m g
 * (docs/turning.md, section 2.7).  A shell not spinning about the vertical at the step's start
 * stays so if that needs at most tau_d (stuck); a spinning one slips against tau_d.  A slip
 * that stops the spin within the step is cut there (at the time the spin reaches 0, found by the
 * secant method on the integrated step), and the rest of the step starts stuck: the friction's
 * impulse over a step never exceeds tau_d dt, and it never drives a spin it resists. */
static int drill_step(TurnModel *m, const Robot *rb, TurnCtx *c, double dt, char *err, size_t errsz)
{
    double limit = drill_limit(rb), wz0 = m->x[TS_WZ];
    if (!(limit > 0.0)) {
        c->stuck = false;
        c->drill_tau = 0.0;
        m->drill_torque = 0.0;
        return integrate(m, c, 0.0, dt, err, errsz);
    }
    double tau;
    if (wz0 == 0.0) {
        tau = stick_or_slip(m, c, limit, 0.0, dt, err, errsz);
        m->drill_torque = tau;
        return isnan(tau) ? -1 : 0;
    }
    double x0[TS_N];
    memcpy(x0, m->x, sizeof x0);
    OdeAdaptive adaptive0 = m->adaptive;
    c->stuck = false;
    c->drill_tau = -copysign(limit, wz0);
    if (integrate(m, c, 0.0, dt, err, errsz) != 0)
        return -1;
    m->drill_torque = c->drill_tau;
    double w1 = m->x[TS_WZ];
    if (w1 * wz0 > 0.0)
        return 0; /* still slipping at the step's end */
    /* the spin stops within the step: omega_z(t) by secant from (0, wz0), (dt, w1) */
    double ta = 0.0, fa = wz0, tb = dt, fb = w1, ts = dt;
    for (int it = 0; it < 8 && fb != 0.0 && fabs(fb) > 1e-14 * fabs(wz0); it++) {
        ts = fmin(dt, fmax(0.0, tb - fb * (tb - ta) / (fb - fa)));
        memcpy(m->x, x0, sizeof x0);
        m->adaptive = adaptive0;
        if (ts > 0.0 && integrate(m, c, 0.0, ts, err, errsz) != 0)
            return -1;
        ta = tb, fa = fb;
        tb = ts, fb = m->x[TS_WZ];
        if (ta == tb)
            break;
    }
    m->x[TS_WZ] = 0.0; /* the secant's residual: below 1e-14 of the spin at the start */
    if (ts >= dt)
        return 0;
    tau = stick_or_slip(m, c, limit, ts, dt, err, errsz);
    if (isnan(tau))
        return -1;
    m->drill_torque = (tau * (dt - ts) - copysign(limit, wz0) * ts) / dt; /* the step's mean */
    return 0;
}

int turn_step(TurnModel *m, const Robot *rb, double dt, const TurnInputs *in, char *err, size_t errsz)
{
    arc_refresh(m, rb);
    double gc[6] = {m->x[TS_GAMMA], m->x[TS_GAMMA_DOT], 0, 0, 0, 0};
    if (in->fwd == TURN_FWD_PRESCRIBED) {
        hermite(in, dt, gc);
        m->x[TS_GAMMA] = in->gamma0;
        m->x[TS_GAMMA_DOT] = in->gamma_dot0;
    }
    apply_turner_mode(m, rb, in, gc);
    TurnCtx c;
    ctx_make(&c, m, rb, in);
    memcpy(c.gc, gc, sizeof gc);
    c.g_val = m->g_val, c.g_s = m->g_s, c.g_c = m->g_c; /* the last stage's gamma is this start's */
    if (c.turner_fixed) {
        if (m->held)
            m->x[TS_U] = m->u_held;
        m->x[TS_U_DOT] = 0.0;
        c.u_s = sin(m->x[TS_U]), c.u_c = cos(m->x[TS_U]);
    }
    double xi_before = m->x[TS_U];
    if (drill_step(m, rb, &c, dt, err, errsz) != 0)
        return -1;
    for (int i = 0; i < TS_N; i++) {
        if (!isfinite(m->x[i])) {
            snprintf(err, errsz, "the turning model diverged (try a smaller dt)");
            return -1;
        }
    }
    quat_normalize(m->x + TS_QW);
    if (c.fwd_known) {
        m->x[TS_GAMMA] = in->gamma1;
        m->x[TS_GAMMA_DOT] = in->gamma_dot1;
    }
    m->g_val = c.g_val, m->g_s = c.g_s, m->g_c = c.g_c;
    check_stops(m, rb, in, xi_before);
    update_heading(m);
    m->steps++;
    return 0;
}

void turn_sync_planar(TurnModel *m, double dtheta, double theta_dot, double gamma, double gamma_dot)
{
    double Q[9];
    quat_matrix(m->x + TS_QW, Q);
    double e[3] = {Q[1], Q[4], Q[7]};
    if (dtheta != 0.0) {
        double h = 0.5 * dtheta, s = sin(h);
        double rot[4] = {cos(h), s * e[0], s * e[1], s * e[2]}, q[4];
        quat_mul(rot, m->x + TS_QW, q);
        memcpy(m->x + TS_QW, q, sizeof q);
        quat_normalize(m->x + TS_QW);
    }
    double along = m->x[TS_WX] * e[0] + m->x[TS_WY] * e[1] + m->x[TS_WZ] * e[2];
    for (int i = 0; i < 3; i++)
        m->x[TS_WX + i] += (theta_dot - along) * e[i];
    m->x[TS_GAMMA] = gamma;
    m->x[TS_GAMMA_DOT] = gamma_dot;
    update_heading(m);
}

/* The derivative at the state as turn_step starts a step: the drilling friction stuck while the
 * torque it must hold is within its limit (omega_z = 0), else slipping against the spin (or the
 * torque it could not hold).  Prescribed or not as c says. */
static void deriv_at_start(const Robot *rb, TurnCtx *c, const double *x, double *dx)
{
    double limit = drill_limit(rb);
    c->stuck = false;
    c->drill_tau = 0.0;
    if (limit > 0.0 && x[TS_WZ] == 0.0) {
        c->stuck = true;
        c->evals = 0;
        turn_deriv(0.0, x, dx, c);
        if (fabs(c->stuck_tau0) <= limit)
            return;
        c->stuck = false;
        c->drill_tau = copysign(limit, c->stuck_tau0);
    } else if (limit > 0.0) {
        c->drill_tau = -copysign(limit, x[TS_WZ]);
    }
    turn_deriv(0.0, x, dx, c);
}

void turn_coupled_accel(const TurnModel *m, const Robot *rb, const TurnInputs *in, double gamma, double gamma_dot,
                        double tau, double lead, double *theta_dd, double *gamma_dd)
{
    TurnInputs own = *in;
    own.fwd = TURN_FWD_TORQUE;
    own.tau = tau;
    TurnCtx c;
    ctx_make(&c, m, rb, &own);
    double x[TS_N], dx[TS_N];
    memcpy(x, m->x, sizeof x);
    x[TS_GAMMA] = gamma;
    x[TS_GAMMA_DOT] = gamma_dot;
    if (c.turner_fixed)
        x[TS_U_DOT] = 0.0;
    deriv_at_start(rb, &c, x, dx);
    if (lead != 0.0) {
        /* an explicit Euler step ahead (the matrix of a quaternion off unit length is still exact) */
        for (int i = 0; i < TS_N; i++)
            x[i] += lead * dx[i];
        c.g_val = NAN;
        deriv_at_start(rb, &c, x, dx);
    }
    double Q[9];
    quat_matrix(x + TS_QW, Q);
    /* d/dt (omega . e) = omega' . e + omega . (omega x e) = omega' . e */
    *theta_dd = dx[TS_WX] * Q[1] + dx[TS_WY] * Q[4] + dx[TS_WZ] * Q[7];
    *gamma_dd = dx[TS_GAMMA_DOT];
}

void turn_core_ball(TurnModel *m, const Robot *rb, bool ball)
{
    double rho = rb->r + rb->clearance;
    m->fwd_r = ball ? rho : NAN;
    m->fwd_Ic = ball ? 0.4 * rb->mc * rb->rc * rb->rc : NAN;
    m->fwd_spin = ball ? -rho / rb->rc : 1.0;
    /* the tube model's friction on the core, (zeta / r^2) times its speed rho gamma_dot, at rho */
    m->fwd_zeta = ball ? rb->zeta * (rho * rho) / (rb->r * rb->r) : NAN;
}

/* ---- outputs ----------------------------------------------------------------------------- */

static void ctx_for_state(TurnCtx *c, const TurnModel *m, const Robot *rb, const TurnInputs *in)
{
    ctx_make(c, m, rb, in);
    c->fwd_known = false; /* read gamma and gamma_dot from the state */
}

double turn_energy(const TurnModel *m, const Robot *rb)
{
    TurnInputs in = turn_inputs_default();
    TurnCtx c;
    ctx_for_state(&c, m, rb, &in);
    TurnKin k;
    kinematics(&c, 0.0, m->x, &k);
    double M[NU * NU];
    mass_and_forces(&c, &k, M, NULL);
    double nu[NU] = {k.w[0], k.w[1], k.w[2], k.gd, k.ud}, T = 0.0;
    for (int i = 0; i < NU; i++)
        for (int j = 0; j < NU; j++)
            T += 0.5 * nu[i] * M[i * NU + j] * nu[j];
    return T + rb->g * (rb->mc * k.rc[2] + rb->mt * k.rt[2]);
}

double turn_power(const TurnModel *m, const Robot *rb, const TurnInputs *in)
{
    TurnCtx c;
    ctx_for_state(&c, m, rb, in);
    TurnKin k;
    kinematics(&c, 0.0, m->x, &k);
    double sdot2 = dot(k.tt, k.tt) * k.ud * k.ud;
    double P = -rb->zeta * (k.w[0] * k.w[0] + k.w[1] * k.w[1]) - rb->zeta_d * k.w[2] * k.w[2] -
               drill_limit(rb) * fabs(k.w[2]); /* stuck, w_z = 0: no power */
    P += in->tau * k.gd - c.zeta * k.gd * k.gd;
    P -= turner_friction(rb) * sdot2;
    if (in->turner == TURNER_PUSH && !c.turner_fixed)
        P += in->push_N * sqrt(dot(k.tt, k.tt)) * k.ud;
    return P;
}

void turn_gravity_body(const TurnModel *m, double g[3])
{
    double Q[9];
    quat_matrix(m->x + TS_QW, Q);
    g[0] = -Q[6], g[1] = -Q[7], g[2] = -Q[8];
}

void turn_outputs(const TurnModel *m, const Robot *rb, TurnOutputs *out)
{
    double Q[9];
    quat_matrix(m->x + TS_QW, Q);
    const double *w = m->x + TS_WX;
    double e[3] = {Q[1], Q[4], Q[7]}, ed[3], exed[3];
    cross(w, e, ed);
    cross(e, ed, exed);
    double hor2 = e[0] * e[0] + e[1] * e[1];
    out->X = m->x[TS_X];
    out->Y = m->x[TS_Y];
    out->heading = m->heading;
    out->lean = asin(fmax(-1.0, fmin(1.0, e[2])));
    out->yaw_rate = hor2 > 1e-12 ? exed[2] / hor2 : 0.0;
    out->omega_roll = dot(w, e);
    out->speed = rb->R * sqrt(w[0] * w[0] + w[1] * w[1]);
    out->ht_path = m->path;
    double xi = m->x[TS_U];
    if (m->path == TURN_PATH_GB) {
        out->ht_s = xi;
        out->ht_pos[0] = 0.0, out->ht_pos[1] = xi, out->ht_pos[2] = 0.0;
        return;
    }
    double L, s;
    if (m->arc_n > 0 && m->arc_a == rb->ht_a && m->arc_b == rb->ht_b) {
        L = 2.0 * M_PI * m->arc[0];
        s = arc_series(m, xi);
    } else {
        L = turn_ht_length(rb);
        s = turn_ht_s_of_u(rb, xi);
    }
    out->ht_s = s - L * ceil(s / L - 0.5);
    turn_ht_point(rb, xi, out->ht_pos);
}

/* ---- the closed form --------------------------------------------------------------------- */

TurnClosedForm turn_closed_form(double R, double g, double Is, double J_P, double S, double I_int, double md,
                                double omega, bool drilling_friction)
{
    TurnClosedForm cf = {.J_P = J_P, .S = S, .k = drilling_friction ? 0.0 : I_int / Is};
    cf.rho = R * (J_P * omega * omega + (1.0 + cf.k) * g * S) / (g * md);
    cf.Omega = R * omega / cf.rho;
    cf.lean = -(1.0 + cf.k) * cf.Omega / omega;
    return cf;
}

TurnClosedForm turn_closed_form_robot(const Robot *rb, double d, double omega, bool drilling_friction)
{
    double R = rb->R;
    /* forwarder core hanging at depth r: it moves with the centre and does not spin about the
     * axle; turner core on the axle at centre height */
    double J_P = rb->Is + rb->Ms * R * R + rb->mc * R * (R - rb->r) + rb->mt * R * R;
    double S = rb->mc * rb->r;
    double I_int = rb->Ic + rb->mt * d * d;
    return turn_closed_form(R, rb->g, rb->Is, J_P, S, I_int, rb->mt * d, omega, drilling_friction);
}
