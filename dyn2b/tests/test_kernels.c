/* Unit tests of the dyn2b kernels: algebraic identities, fast path ==
 * general path, kernels vs explicit 6x6 matrices, and a pendulum whose ABA
 * result is known in closed form.  Exit status != 0 on any failure. */
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include "dyn2b/dyn2b.h"

static int n_pass, n_fail;

static void check(int ok, const char *what, int line)
{
    if (ok) {
        ++n_pass;
    } else {
        ++n_fail;
        fprintf(stderr, "FAIL line %d: %s\n", line, what);
    }
}

static double maxdiff(const double *a, const double *b, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; ++i)
        if (fabs(a[i] - b[i]) > m || a[i] != a[i] || b[i] != b[i])
            m = (a[i] != a[i] || b[i] != b[i]) ? INFINITY : fabs(a[i] - b[i]);
    return m;
}

#define TOL 1e-12
#define CLOSE(a, b, n, what) check(maxdiff((a), (b), (n)) < TOL, what, __LINE__)
#define NEAR(x, y, what) check(fabs((x) - (y)) < TOL, what, __LINE__)

/* deterministic LCG so failures reproduce */
static unsigned long rng_state = 12345u;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ul + 1442695040888963407ul;
    return ((rng_state >> 11) & ((1ul << 52) - 1)) / (double)(1ul << 52) * 2.0 - 1.0;
}
static void rvec(double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        v[i] = urand();
}
static void runit(double a[3])
{
    double n;
    rvec(a, 3);
    n = sqrt(dyn2b_v3_dot(a, a));
    a[0] /= n; a[1] /= n; a[2] /= n;
}
static void rpose(double X[12])
{
    double axis[3];
    runit(axis);
    dyn2b_revolute_pose(axis, 3.0 * urand(), X);
    rvec(X + 9, 3);
}
/* random rigid-body inertia (physically valid) */
static void rinertia(double M[13])
{
    double c[3], Ic[9], R[12], d[3];
    int i;
    rvec(c, 3);
    rvec(d, 3);
    for (i = 0; i < 9; ++i)
        Ic[i] = 0.0;
    Ic[0] = 1.0 + d[0] * d[0];
    Ic[4] = 1.0 + d[1] * d[1];
    Ic[8] = 1.0 + d[2] * d[2];
    rpose(R);
    dyn2b_inertia_from_com(1.5 + urand(), c, Ic, R, M);
}

/* y = P x for row-major 6x6 P */
static void mat6_vec(const double P[36], const double x[6], double y[6])
{
    int i, k;
    for (i = 0; i < 6; ++i) {
        y[i] = 0.0;
        for (k = 0; k < 6; ++k)
            y[i] += P[6 * i + k] * x[k];
    }
}

/* row-major matrix of a linear screw map, by columns */
typedef void (*screw_map)(const double X[12], const double in[6], double out[6]);
static void map_matrix(screw_map f, const double X[12], double P[36])
{
    int i, k;
    for (k = 0; k < 6; ++k) {
        double e[6] = {0, 0, 0, 0, 0, 0}, col[6];
        e[k] = 1.0;
        f(X, e, col);
        for (i = 0; i < 6; ++i)
            P[6 * i + k] = col[i];
    }
}

static void skew(const double a[3], double S[9])
{
    S[0] = 0;     S[1] = -a[2]; S[2] = a[1];
    S[3] = a[2];  S[4] = 0;     S[5] = -a[0];
    S[6] = -a[1]; S[7] = a[0];  S[8] = 0;
}

static void test_pose(void)
{
    double A[12], B[12], C[12], D[12], E[12], I[12];
    int t;
    dyn2b_pose_identity(I);
    for (t = 0; t < 20; ++t) {
        rpose(A);
        rpose(B);
        dyn2b_pose_inverse(A, C);
        dyn2b_pose_compose(A, C, D);
        CLOSE(D, I, 12, "A o A^-1 = id");
        dyn2b_pose_compose(C, A, D);
        CLOSE(D, I, 12, "A^-1 o A = id");
        dyn2b_pose_compose(C, B, D);
        dyn2b_pose_compose_inverse(A, B, E);
        CLOSE(D, E, 12, "compose_inverse = inverse then compose");
        /* point map: x_wrt = R x_of + p, composition acts like the maps */
        {
            double x[3], y[3], z[3], w[3];
            rvec(x, 3);
            dyn2b_m3_mul_v(B, x, y);
            y[0] += B[9]; y[1] += B[10]; y[2] += B[11];
            dyn2b_m3_mul_v(A, y, z);
            z[0] += A[9]; z[1] += A[10]; z[2] += A[11];
            dyn2b_pose_compose(A, B, D);
            dyn2b_m3_mul_v(D, x, w);
            w[0] += D[9]; w[1] += D[10]; w[2] += D[11];
            CLOSE(z, w, 3, "compose acts on points as map composition");
        }
    }
}

static void test_joint_poses(void)
{
    const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
    double A[12], J[12], K[12], C[12], D[12], axis[3], q, r;
    int t;
    for (t = 0; t < 20; ++t) {
        rpose(A);
        runit(axis);
        q = 4.0 * urand();
        r = 4.0 * urand();
        /* rev(q) o rev(r) = rev(q + r), rotation fixes the axis */
        dyn2b_revolute_pose(axis, q, J);
        dyn2b_revolute_pose(axis, r, K);
        dyn2b_pose_compose(J, K, C);
        dyn2b_revolute_pose(axis, q + r, D);
        CLOSE(C, D, 12, "rev(q) o rev(r) = rev(q+r)");
        dyn2b_m3_mul_v(J, axis, C);
        CLOSE(C, axis, 3, "R axis = axis");
        /* orthonormal with det +1: R^T R = 1 via compose_inverse */
        dyn2b_pose_compose_inverse(J, J, C);
        dyn2b_pose_identity(D);
        CLOSE(C, D, 12, "R^T R = 1");
        /* small-angle: R ~ 1 + q [a]x */
        {
            double S[9], h = 1e-7;
            int i;
            dyn2b_revolute_pose(axis, h, J);
            skew(axis, S);
            for (i = 0; i < 9; ++i)
                check(fabs((J[i] - (i % 4 == 0)) / h - S[i]) < 1e-6,
                      "dR/dq = [a]x at 0", __LINE__);
        }
        /* fast paths */
        dyn2b_revolute_pose(ex, q, C); dyn2b_revolute_pose_x(q, D);
        CLOSE(C, D, 12, "revolute_pose_x");
        dyn2b_revolute_pose(ey, q, C); dyn2b_revolute_pose_y(q, D);
        CLOSE(C, D, 12, "revolute_pose_y");
        dyn2b_revolute_pose(ez, q, C); dyn2b_revolute_pose_z(q, D);
        CLOSE(C, D, 12, "revolute_pose_z");
        dyn2b_prismatic_pose(ex, q, C); dyn2b_prismatic_pose_x(q, D);
        CLOSE(C, D, 12, "prismatic_pose_x");
        dyn2b_prismatic_pose(ey, q, C); dyn2b_prismatic_pose_y(q, D);
        CLOSE(C, D, 12, "prismatic_pose_y");
        dyn2b_prismatic_pose(ez, q, C); dyn2b_prismatic_pose_z(q, D);
        CLOSE(C, D, 12, "prismatic_pose_z");
        /* fused = compose(A, joint) */
        dyn2b_revolute_pose(axis, q, J); dyn2b_pose_compose(A, J, C);
        dyn2b_pose_compose_revolute(A, axis, q, D);
        CLOSE(C, D, 12, "compose_revolute");
        dyn2b_revolute_pose_x(q, J); dyn2b_pose_compose(A, J, C);
        dyn2b_pose_compose_revolute_x(A, q, D);
        CLOSE(C, D, 12, "compose_revolute_x");
        dyn2b_revolute_pose_y(q, J); dyn2b_pose_compose(A, J, C);
        dyn2b_pose_compose_revolute_y(A, q, D);
        CLOSE(C, D, 12, "compose_revolute_y");
        dyn2b_revolute_pose_z(q, J); dyn2b_pose_compose(A, J, C);
        dyn2b_pose_compose_revolute_z(A, q, D);
        CLOSE(C, D, 12, "compose_revolute_z");
        dyn2b_prismatic_pose(axis, q, J); dyn2b_pose_compose(A, J, C);
        dyn2b_pose_compose_prismatic(A, axis, q, D);
        CLOSE(C, D, 12, "compose_prismatic");
        dyn2b_prismatic_pose_x(q, J); dyn2b_pose_compose(A, J, C);
        dyn2b_pose_compose_prismatic_x(A, q, D);
        CLOSE(C, D, 12, "compose_prismatic_x");
        dyn2b_prismatic_pose_y(q, J); dyn2b_pose_compose(A, J, C);
        dyn2b_pose_compose_prismatic_y(A, q, D);
        CLOSE(C, D, 12, "compose_prismatic_y");
        dyn2b_prismatic_pose_z(q, J); dyn2b_pose_compose(A, J, C);
        dyn2b_pose_compose_prismatic_z(A, q, D);
        CLOSE(C, D, 12, "compose_prismatic_z");
        /* documented in-place use C == A */
        {
            typedef void (*fusef)(const double *, double, double *);
            const fusef fast[6] = {
                dyn2b_pose_compose_revolute_x, dyn2b_pose_compose_revolute_y,
                dyn2b_pose_compose_revolute_z, dyn2b_pose_compose_prismatic_x,
                dyn2b_pose_compose_prismatic_y, dyn2b_pose_compose_prismatic_z};
            int k, i;
            for (k = 0; k < 8; ++k) {
                for (i = 0; i < 12; ++i)
                    K[i] = A[i];
                if (k < 6) {
                    fast[k](A, q, C);
                    fast[k](K, q, K);
                } else if (k == 6) {
                    dyn2b_pose_compose_revolute(A, axis, q, C);
                    dyn2b_pose_compose_revolute(K, axis, q, K);
                } else {
                    dyn2b_pose_compose_prismatic(A, axis, q, C);
                    dyn2b_pose_compose_prismatic(K, axis, q, K);
                }
                CLOSE(C, K, 12, "fused joint compose in place");
            }
        }
    }
}

static void test_screw_transforms(void)
{
    double X[12], Y[12], Z[12], a[6], b[6], c[6], d[6], P[36], Q[36];
    int t, i, j;
    for (t = 0; t < 20; ++t) {
        rpose(X);
        rpose(Y);
        rvec(a, 6);
        rvec(b, 6);
        dyn2b_twist_to_parent(X, a, c);
        dyn2b_twist_to_child(X, c, d);
        CLOSE(a, d, 6, "twist_to_child o twist_to_parent = id");
        dyn2b_twist_to_child(X, a, c);
        dyn2b_twist_to_parent(X, c, d);
        CLOSE(a, d, 6, "twist_to_parent o twist_to_child = id");
        dyn2b_wrench_to_parent(X, a, c);
        dyn2b_wrench_to_child(X, c, d);
        CLOSE(a, d, 6, "wrench_to_child o wrench_to_parent = id");
        /* power invariance: f_c . v_c = f_p . v_p */
        dyn2b_twist_to_child(X, a, c);   /* v_c */
        dyn2b_wrench_to_parent(X, b, d); /* f_p from f_c = b */
        NEAR(dyn2b_screw_dot(b, c), dyn2b_screw_dot(d, a), "power invariance");
        /* wrench_to_parent matrix = transpose of twist_to_child matrix */
        map_matrix(dyn2b_wrench_to_parent, X, P);
        map_matrix(dyn2b_twist_to_child, X, Q);
        for (i = 0; i < 6; ++i)
            for (j = 0; j < 6; ++j)
                check(fabs(P[6 * i + j] - Q[6 * j + i]) < TOL,
                      "XF = (XM^-1)^T", __LINE__);
        /* chain rule: twist_to_child(X o Y) = to_child(Y) o to_child(X) */
        dyn2b_pose_compose(X, Y, Z);
        dyn2b_twist_to_child(Z, a, c);
        dyn2b_twist_to_child(X, a, d);
        dyn2b_twist_to_child(Y, d, b);
        CLOSE(c, b, 6, "twist_to_child respects composition");
        /* physical meaning: point velocity of the child origin */
        {
            double w[3] = {0, 0, 0}, v[6] = {0, 0, 0, 0, 0, 0}, u[6];
            rvec(w, 3);
            v[0] = w[0]; v[1] = w[1]; v[2] = w[2];   /* pure rotation about o_p */
            dyn2b_twist_to_child(X, v, u);
            dyn2b_v3_cross(w, X + 9, c);              /* vel. of o_c in p */
            dyn2b_m3t_mul_v(X, c, d);
            CLOSE(u + 3, d, 3, "v_c = R^T (w x p)");
        }
        /* accumulate */
        rvec(c, 6);
        for (i = 0; i < 6; ++i) d[i] = c[i];
        dyn2b_wrench_to_parent_acc(X, a, d);
        dyn2b_wrench_to_parent(X, a, b);
        for (i = 0; i < 6; ++i) b[i] += c[i];
        CLOSE(b, d, 6, "wrench_to_parent_acc");
    }
}

static void test_cross(void)
{
    double v[6], m[6], out[6], ref[6], crm[36], crf[36], W[9], V[9];
    double axis[3], qd, a1[6], a2[6], S[6];
    const double e[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    int t, i, j, k;
    for (t = 0; t < 20; ++t) {
        rvec(v, 6);
        rvec(m, 6);
        skew(v, W);
        skew(v + 3, V);
        for (i = 0; i < 36; ++i)
            crm[i] = 0.0;
        for (i = 0; i < 3; ++i)
            for (j = 0; j < 3; ++j) {
                crm[6 * i + j] = W[3 * i + j];
                crm[6 * (i + 3) + j + 3] = W[3 * i + j];
                crm[6 * (i + 3) + j] = V[3 * i + j];
            }
        for (i = 0; i < 6; ++i)
            for (j = 0; j < 6; ++j)
                crf[6 * i + j] = -crm[6 * j + i];
        dyn2b_screw_cross_motion(v, m, out);
        mat6_vec(crm, m, ref);
        CLOSE(out, ref, 6, "cross_motion = crm(v) m");
        dyn2b_screw_cross_force(v, m, out);
        mat6_vec(crf, m, ref);
        CLOSE(out, ref, 6, "cross_force = -crm(v)^T f");
        /* joint bias kernels vs v xm (S qd) */
        runit(axis);
        qd = urand();
        for (k = 0; k < 2; ++k) {
            for (i = 0; i < 6; ++i)
                S[i] = 0.0;
            for (i = 0; i < 3; ++i)
                S[3 * k + i] = axis[i] * qd;
            rvec(a1, 6);
            for (i = 0; i < 6; ++i)
                a2[i] = a1[i];
            if (k == 0)
                dyn2b_acc_add_joint_bias_revolute(v, axis, qd, a1);
            else
                dyn2b_acc_add_joint_bias_prismatic(v, axis, qd, a1);
            dyn2b_screw_cross_motion(v, S, out);
            for (i = 0; i < 6; ++i)
                a2[i] += out[i];
            CLOSE(a1, a2, 6, "acc_add_joint_bias = a + v xm S qd");
        }
        for (k = 0; k < 3; ++k) {
            double b1[6] = {0}, b2[6] = {0}, b3[6] = {0}, b4[6] = {0};
            dyn2b_acc_add_joint_bias_revolute(v, e[k], qd, b1);
            dyn2b_acc_add_joint_bias_prismatic(v, e[k], qd, b3);
            if (k == 0) {
                dyn2b_acc_add_joint_bias_revolute_x(v, qd, b2);
                dyn2b_acc_add_joint_bias_prismatic_x(v, qd, b4);
            } else if (k == 1) {
                dyn2b_acc_add_joint_bias_revolute_y(v, qd, b2);
                dyn2b_acc_add_joint_bias_prismatic_y(v, qd, b4);
            } else {
                dyn2b_acc_add_joint_bias_revolute_z(v, qd, b2);
                dyn2b_acc_add_joint_bias_prismatic_z(v, qd, b4);
            }
            CLOSE(b1, b2, 6, "bias revolute fast path");
            CLOSE(b3, b4, 6, "bias prismatic fast path");
        }
        /* joint twist and torque fast paths */
        {
            double t1[6], t2[6];
            typedef void (*addf)(double, double *);
            typedef double (*torqf)(const double *);
            const addf ra[3] = {dyn2b_twist_add_revolute_x,
                                dyn2b_twist_add_revolute_y,
                                dyn2b_twist_add_revolute_z};
            const addf pa[3] = {dyn2b_twist_add_prismatic_x,
                                dyn2b_twist_add_prismatic_y,
                                dyn2b_twist_add_prismatic_z};
            const torqf rt[3] = {dyn2b_joint_torque_revolute_x,
                                 dyn2b_joint_torque_revolute_y,
                                 dyn2b_joint_torque_revolute_z};
            const torqf pt[3] = {dyn2b_joint_torque_prismatic_x,
                                 dyn2b_joint_torque_prismatic_y,
                                 dyn2b_joint_torque_prismatic_z};
            for (k = 0; k < 3; ++k) {
                dyn2b_screw_copy(v, t1);
                dyn2b_screw_copy(v, t2);
                dyn2b_twist_add_revolute(e[k], qd, t1);
                ra[k](qd, t2);
                CLOSE(t1, t2, 6, "twist_add_revolute fast path");
                dyn2b_twist_add_prismatic(e[k], qd, t1);
                pa[k](qd, t2);
                CLOSE(t1, t2, 6, "twist_add_prismatic fast path");
                NEAR(dyn2b_joint_torque_revolute(e[k], m), rt[k](m),
                     "joint_torque_revolute fast path");
                NEAR(dyn2b_joint_torque_prismatic(e[k], m), pt[k](m),
                     "joint_torque_prismatic fast path");
            }
            /* tau = S^T f, i.e. the power of f on the unit joint twist */
            dyn2b_screw_zero(t1);
            dyn2b_twist_add_revolute(axis, 1.0, t1);
            NEAR(dyn2b_joint_torque_revolute(axis, m), dyn2b_screw_dot(t1, m),
                 "joint_torque_revolute = S^T f");
            dyn2b_screw_zero(t1);
            dyn2b_twist_add_prismatic(axis, 1.0, t1);
            NEAR(dyn2b_joint_torque_prismatic(axis, m), dyn2b_screw_dot(t1, m),
                 "joint_torque_prismatic = S^T f");
        }
        /* element-wise helpers */
        dyn2b_screw_add(v, m, out);
        dyn2b_screw_copy(v, ref);
        dyn2b_screw_scale_add(1.0, m, ref);
        CLOSE(out, ref, 6, "screw_add = copy + scale_add(1)");
        dyn2b_screw_scale_add(-1.0, out, ref);
        dyn2b_screw_zero(out);
        CLOSE(out, ref, 6, "scale_add(-1) of itself = 0");
    }
}

static void test_inertia(void)
{
    double M[13], N[13], X[12], IA[36], IB[36], v[6], a[6], f[6], g[6];
    int t, i;
    for (t = 0; t < 20; ++t) {
        rinertia(M);
        rpose(X);
        rvec(v, 6);
        rvec(a, 6);
        dyn2b_abi_from_rbi(M, IA);
        dyn2b_inertia_mul_twist(M, a, f);
        mat6_vec(IA, a, g);
        CLOSE(f, g, 6, "inertia_mul_twist = 6x6 M a");
        for (i = 0; i < 36; ++i)
            check(fabs(IA[i] - IA[6 * (i % 6) + i / 6]) < TOL, "abi_from_rbi symmetric",
                  __LINE__);
        /* RNEA step */
        {
            double mv[6], x[6];
            dyn2b_rnea_body_wrench(M, v, a, f);
            mat6_vec(IA, v, mv);
            dyn2b_screw_cross_force(v, mv, x);
            mat6_vec(IA, a, g);
            for (i = 0; i < 6; ++i)
                g[i] += x[i];
            CLOSE(f, g, 6, "rnea_body_wrench = M a + v xf M v");
            /* v^T (v xf M v) = 0 : velocity-product force does no work */
            check(fabs(dyn2b_screw_dot(v, x)) < TOL, "v . (v xf Mv) = 0",
                  __LINE__);
        }
        /* to parent: equals XF M XF^T, and kinetic energy is frame-free */
        dyn2b_inertia_to_parent(X, M, N);
        dyn2b_abi_to_parent(X, IA, IB);
        dyn2b_abi_from_rbi(N, IA);
        CLOSE(IA, IB, 36, "inertia_to_parent = abi_to_parent");
        {
            double vc[6];
            dyn2b_twist_to_child(X, v, vc);
            dyn2b_inertia_mul_twist(N, v, f);
            dyn2b_inertia_mul_twist(M, vc, g);
            NEAR(dyn2b_screw_dot(v, f), dyn2b_screw_dot(vc, g),
                 "kinetic energy invariant");
            /* momentum transforms as a wrench */
            dyn2b_wrench_to_parent(X, g, vc);
            CLOSE(f, vc, 6, "momentum M v maps like a wrench");
        }
        /* parallel axis: a point mass at c has I = m(|c|^2 1 - c c^T) */
        {
            double c[3], Z[9] = {0}, P[13], ref[9];
            double m = 2.0;
            rvec(c, 3);
            dyn2b_inertia_from_com(m, c, Z, NULL, P);
            for (i = 0; i < 9; ++i)
                ref[i] = m * ((i % 4 == 0) * dyn2b_v3_dot(c, c)
                              - c[i / 3] * c[i % 3]);
            CLOSE(P, ref, 9, "point-mass inertia");
            NEAR(P[9], m * c[0], "h = m c");
            NEAR(P[12], m, "mass");
        }
    }
}

static void test_aba_kernels(void)
{
    double IA[36], U[6], U2[6], S[6], Ia[36], D, D2, axis[3], M[13];
    int t, i, j;
    for (t = 0; t < 20; ++t) {
        rinertia(M);
        dyn2b_abi_from_rbi(M, IA);
        runit(axis);
        for (i = 0; i < 6; ++i) S[i] = 0.0;
        for (i = 0; i < 3; ++i) S[i] = axis[i];
        dyn2b_aba_project(IA, S, U, &D);
        dyn2b_aba_project_revolute(IA, axis, U2, &D2);
        CLOSE(U, U2, 6, "aba_project_revolute");
        NEAR(D, D2, "aba_project_revolute D");
        for (i = 0; i < 6; ++i) S[i] = 0.0;
        for (i = 0; i < 3; ++i) S[3 + i] = axis[i];
        dyn2b_aba_project(IA, S, U, &D);
        dyn2b_aba_project_prismatic(IA, axis, U2, &D2);
        CLOSE(U, U2, 6, "aba_project_prismatic");
        NEAR(D, D2, "aba_project_prismatic D");
        check(D > 0.0, "D > 0 for SPD inertia", __LINE__);
        {
            typedef void (*projf)(const double *, double *, double *);
            const projf fast[6] = {
                dyn2b_aba_project_revolute_x, dyn2b_aba_project_revolute_y,
                dyn2b_aba_project_revolute_z, dyn2b_aba_project_prismatic_x,
                dyn2b_aba_project_prismatic_y, dyn2b_aba_project_prismatic_z};
            double E[6], U3[6], D3;
            int k;
            for (k = 0; k < 6; ++k) {
                for (i = 0; i < 6; ++i)
                    E[i] = (i == k);
                dyn2b_aba_project(IA, E, U2, &D2);
                fast[k](IA, U3, &D3);
                CLOSE(U2, U3, 6, "aba_project axis fast path U");
                NEAR(D2, D3, "aba_project axis fast path D");
            }
        }
        /* the congruence about a principal axis (double angle) = the general one, for a full
         * symmetric IA and an X rotating about that axis (any offset) */
        {
            typedef void (*accf)(const double *, const double *, double *);
            typedef void (*posef)(double, double *);
            const accf about[3] = {dyn2b_abi_to_parent_acc_revolute_x, dyn2b_abi_to_parent_acc_revolute_y,
                                   dyn2b_abi_to_parent_acc_revolute_z};
            const posef pose[3] = {dyn2b_revolute_pose_x, dyn2b_revolute_pose_y, dyn2b_revolute_pose_z};
            double X[12], P1[36], P2[36];
            int k;
            for (k = 0; k < 3; ++k) {
                pose[k](4.0 * urand(), X);
                rvec(X + 9, 3);
                rvec(P1, 36);
                for (i = 0; i < 36; ++i) P2[i] = P1[i];
                dyn2b_abi_to_parent_acc(X, IA, P1);
                about[k](X, IA, P2);
                CLOSE(P1, P2, 36, "abi_to_parent_acc_revolute_k = abi_to_parent_acc");
            }
        }
        /* the same after any constant offset: X = Xoff R_k(q), given Xoff, cos q and sin q */
        {
            typedef void (*csf)(const double *, double, double, const double *, double *);
            typedef void (*posef)(double, double *);
            const csf about[3] = {dyn2b_abi_to_parent_acc_revolute_cs_x, dyn2b_abi_to_parent_acc_revolute_cs_y,
                                  dyn2b_abi_to_parent_acc_revolute_cs_z};
            const posef pose[3] = {dyn2b_revolute_pose_x, dyn2b_revolute_pose_y, dyn2b_revolute_pose_z};
            double Xo[12], Xq[12], X[12], P1[36], P2[36], q;
            int k;
            for (k = 0; k < 3; ++k) {
                rpose(Xo);
                q = 4.0 * urand();
                pose[k](q, Xq);
                dyn2b_pose_compose(Xo, Xq, X);
                rvec(P1, 36);
                for (i = 0; i < 36; ++i) P2[i] = P1[i];
                dyn2b_abi_to_parent_acc(X, IA, P1);
                about[k](Xo, cos(q), sin(q), IA, P2);
                CLOSE(P1, P2, 36, "abi_to_parent_acc_revolute_cs_k = abi_to_parent_acc");
            }
        }
        /* the reduction at a principal axis = the general one, with an exactly zero row and column k */
        {
            typedef void (*redf)(const double *, const double *, double, double *);
            const redf red[6] = {dyn2b_aba_reduce_revolute_x, dyn2b_aba_reduce_revolute_y,
                                 dyn2b_aba_reduce_revolute_z, dyn2b_aba_reduce_prismatic_x,
                                 dyn2b_aba_reduce_prismatic_y, dyn2b_aba_reduce_prismatic_z};
            double Uk[6], Dk, R1[36], R2[36];
            int k;
            for (k = 0; k < 6; ++k) {
                for (i = 0; i < 6; ++i)
                    Uk[i] = IA[6 * i + k];
                Dk = Uk[k];
                dyn2b_aba_reduce(IA, Uk, 1.0 / Dk, R1);
                red[k](IA, Uk, 1.0 / Dk, R2);
                CLOSE(R1, R2, 36, "aba_reduce axis k = aba_reduce");
                for (i = 0; i < 6; ++i)
                    check(R2[6 * i + k] == 0.0 && R2[6 * k + i] == 0.0, "aba_reduce axis k: zero row, column",
                          __LINE__);
                for (i = 0; i < 36; ++i)
                    check(R2[i] == R2[6 * (i % 6) + i / 6], "aba_reduce axis k symmetric", __LINE__);
            }
        }
        /* reduced inertia has S in its null space: Ia S = 0 */
        dyn2b_aba_reduce(IA, U, 1.0 / D, Ia);
        mat6_vec(Ia, S, U2);
        for (i = 0; i < 6; ++i)
            check(fabs(U2[i]) < TOL, "Ia S = 0", __LINE__);
        for (i = 0; i < 6; ++i)
            for (j = 0; j < 6; ++j)
                check(fabs(Ia[6 * i + j] - Ia[6 * j + i]) < TOL, "Ia symmetric",
                      __LINE__);
    }
}

/* Pendulum: revolute z at the root, link COM at (l,0,0) in the link frame,
 * gravity -y.  Closed form: qdd = (tau - m g l cos q) / (Izz + m l^2),
 * independent of qd (fixed base). */
static void test_aba_pendulum(void)
{
    const double m = 1.3, l = 0.7, izz = 0.05, g = 9.81;
    const double com[3] = {l, 0, 0};
    const double Icom[9] = {0.02, 0, 0, 0, 0.03, 0, 0, 0, izz};
    const double ez[3] = {0, 0, 1};
    const double S[6] = {0, 0, 1, 0, 0, 0};
    const double a0[6] = {0, 0, 0, 0, g, 0}; /* -gravity */
    double M[13], Xt[12], X[12], v0[6] = {0}, v[6], c[6], IA[36], pA[6], U[6];
    double D, u, a[6], qdd, q, qd, tau, ref, f[6];
    int t;
    dyn2b_inertia_from_com(m, com, Icom, NULL, M);
    dyn2b_pose_identity(Xt);
    for (t = 0; t < 10; ++t) {
        q = 3.0 * urand();
        qd = 2.0 * urand();
        tau = urand();
        dyn2b_pose_compose_revolute_z(Xt, q, X);
        dyn2b_twist_to_child(X, v0, v);
        dyn2b_twist_add_revolute_z(qd, v);
        dyn2b_screw_zero(c);
        dyn2b_acc_add_joint_bias_revolute(v, ez, qd, c);
        dyn2b_abi_from_rbi(M, IA);
        dyn2b_aba_bias_init(M, v, NULL, pA);
        dyn2b_aba_project_revolute(IA, ez, U, &D);
        u = dyn2b_aba_u(S, tau, pA);
        dyn2b_aba_accel_from_parent(X, a0, c, a);
        qdd = dyn2b_aba_qdd(U, u, 1.0 / D, a);
        ref = (tau - m * g * l * cos(q)) / (izz + m * l * l);
        NEAR(qdd, ref, "pendulum ABA qdd closed form");
        /* RNEA with that qdd gives tau back */
        dyn2b_twist_add_revolute_z(qdd, a);
        dyn2b_rnea_body_wrench(M, v, a, f);
        NEAR(dyn2b_joint_torque_revolute_z(f), tau, "RNEA(ABA(tau)) = tau");
    }
}

/* Two-link planar arm (revolute z, links along x): ABA with the documented
 * call sequence vs. mass-matrix solve from RNEA columns (via solve_spd). */
static void test_aba_two_link(void)
{
    const double ez[3] = {0, 0, 1}, S[6] = {0, 0, 1, 0, 0, 0};
    const double a0[6] = {0, 0, 0, 0, 9.81, 0};
    double Mb[2][13], Xt[2][12], X[2][12], v[2][6], c[2][6], IA[2][36];
    double pA[2][6], U[2][6], D[2], u[2], a[2][6], qdd[2], Ia[36];
    double q[2], qd[2], tau[2], Mm[4], b[2], h[2] = {0, 0};
    int t, i, k;
    for (i = 0; i < 2; ++i) {
        double com[3] = {0.4 + 0.1 * i, 0.05, 0}, Ic[9] = {0.01, 0, 0, 0, 0.02, 0, 0, 0, 0.03 + 0.01 * i};
        dyn2b_inertia_from_com(1.0 + i, com, Ic, NULL, Mb[i]);
        dyn2b_pose_identity(Xt[i]);
    }
    Xt[1][9] = 0.9;
    for (t = 0; t < 10; ++t) {
        for (i = 0; i < 2; ++i) {
            q[i] = 3 * urand(); qd[i] = urand(); tau[i] = urand();
        }
        /* ABA */
        for (i = 0; i < 2; ++i) {
            const double zero[6] = {0};
            dyn2b_pose_compose_revolute(Xt[i], ez, q[i], X[i]);
            dyn2b_twist_to_child(X[i], i ? v[i - 1] : zero, v[i]);
            dyn2b_twist_add_revolute(ez, qd[i], v[i]);
            dyn2b_screw_zero(c[i]);
            dyn2b_acc_add_joint_bias_revolute(v[i], ez, qd[i], c[i]);
            dyn2b_abi_from_rbi(Mb[i], IA[i]);
            dyn2b_aba_bias_init(Mb[i], v[i], NULL, pA[i]);
        }
        for (i = 1; i >= 0; --i) {
            dyn2b_aba_project(IA[i], S, U[i], &D[i]);
            u[i] = dyn2b_aba_u(S, tau[i], pA[i]);
            if (i > 0) {
                dyn2b_aba_reduce(IA[i], U[i], 1.0 / D[i], Ia);
                dyn2b_abi_to_parent_acc(X[i], Ia, IA[i - 1]);
                dyn2b_aba_bias_to_parent(X[i], pA[i], Ia, c[i], U[i],
                                         u[i] / D[i], pA[i - 1]);
            }
        }
        for (i = 0; i < 2; ++i) {
            dyn2b_aba_accel_from_parent(X[i], i ? a[i - 1] : a0, c[i], a[i]);
            qdd[i] = dyn2b_aba_qdd(U[i], u[i], 1.0 / D[i], a[i]);
            dyn2b_twist_add_revolute(ez, qdd[i], a[i]);
        }
        /* RNEA-based reference: tau = H qdd + h */
        for (k = -1; k < 2; ++k) {
            double vv[2][6], aa[2][6], f[2][6], out[2];
            for (i = 0; i < 2; ++i) {
                const double zero[6] = {0};
                dyn2b_twist_to_child(X[i], i ? vv[i - 1] : zero, vv[i]);
                dyn2b_twist_add_revolute(ez, k < 0 ? qd[i] : 0.0, vv[i]);
                dyn2b_twist_to_child(X[i], i ? aa[i - 1] : (k < 0 ? a0 : zero), aa[i]);
                dyn2b_acc_add_joint_bias_revolute(vv[i], ez, k < 0 ? qd[i] : 0.0, aa[i]);
                dyn2b_twist_add_revolute(ez, k == i ? 1.0 : 0.0, aa[i]);
                dyn2b_rnea_body_wrench(Mb[i], vv[i], aa[i], f[i]);
            }
            dyn2b_wrench_to_parent_acc(X[1], f[1], f[0]);
            for (i = 0; i < 2; ++i)
                out[i] = dyn2b_joint_torque_revolute(ez, f[i]);
            if (k < 0) {
                h[0] = out[0]; h[1] = out[1];
            } else {
                Mm[2 * k] = out[0]; Mm[2 * k + 1] = out[1]; /* column k */
            }
        }
        b[0] = tau[0] - h[0];
        b[1] = tau[1] - h[1];
        check(dyn2b_solve_spd(2, Mm, b) == 0, "mass matrix SPD", __LINE__);
        CLOSE(qdd, b, 2, "two-link ABA = H^-1 (tau - h)");
    }
}

static void test_linalg(void)
{
    double X[12], in[6 * 5], out[6 * 5], ref[6];
    double A[9] = {4, 1, 0, 1, 3, 1, 0, 1, 2}, A2[9], x[3] = {1, -2, 3}, b[3];
    int ipiv[3], k, i;
    screw_map single[4] = {dyn2b_wrench_to_parent, dyn2b_wrench_to_child,
                           dyn2b_twist_to_parent, dyn2b_twist_to_child};
    rpose(X);
    rvec(in, 30);
    for (k = 0; k < 4; ++k) {
        if (k == 0) dyn2b_screws_to_parent(5, X, in, out);
        if (k == 1) dyn2b_wrenches_to_child(5, X, in, out);
        if (k == 2) dyn2b_twists_to_parent(5, X, in, out);
        if (k == 3) dyn2b_twists_to_child(5, X, in, out);
        for (i = 0; i < 5; ++i) {
            single[k](X, in + 6 * i, ref);
            CLOSE(out + 6 * i, ref, 6, "batched screw map = single map");
        }
    }
    /* SPD and general solves of A x = b with known x (A symmetric so the
     * column-major layout question does not arise; the general case below
     * uses a nonsymmetric matrix) */
    for (i = 0; i < 3; ++i)
        b[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
    for (i = 0; i < 9; ++i) A2[i] = A[i];
    check(dyn2b_solve_spd(3, A2, b) == 0, "solve_spd info", __LINE__);
    CLOSE(b, x, 3, "solve_spd");
    {
        /* column-major G: G[i + 3j] */
        double G[9] = {0, 1, 2, 3, 0, 1, 5, 1, 0}, G2[9];
        for (i = 0; i < 3; ++i)
            b[i] = G[i] * x[0] + G[i + 3] * x[1] + G[i + 6] * x[2];
        for (i = 0; i < 9; ++i) G2[i] = G[i];
        check(dyn2b_solve_general(3, G2, b, ipiv) == 0, "solve_general info",
              __LINE__);
        CLOSE(b, x, 3, "solve_general");
        for (i = 0; i < 9; ++i) G2[i] = 0.0;
        check(dyn2b_solve_general(3, G2, b, ipiv) > 0, "singular detected",
              __LINE__);
        A2[0] = -1; A2[1] = 0; A2[2] = 0; A2[3] = 0; A2[4] = 1;
        A2[5] = 0; A2[6] = 0; A2[7] = 0; A2[8] = 1;
        check(dyn2b_solve_spd(3, A2, b) > 0, "indefinite detected", __LINE__);
    }
}

/* ---- dyn2b_sincos against long double sinl/cosl -------------------------- */

/* error of x in units of the last place of the double nearest to ref */
static double ulp_err(double x, long double ref)
{
    const double r = (double)ref;
    const double u = r == 0.0 || fabs(r) < 0x1p-1022 ? 0x1p-1074 : ldexp(1.0, ilogb(r) - 52);
    return (double)(fabsl((long double)x - ref) / u);
}

struct trig_err { double ulp, abs_rel; };

/* one q: worst ulp error so far, and worst |err| / max(1, |value|) */
static void sincos_err(double q, struct trig_err *m)
{
    double s, c, e;
    const long double rs = sinl((long double)q), rc = cosl((long double)q);
    dyn2b_sincos(q, &s, &c);
    e = ulp_err(s, rs);
    if (e > m->ulp || e != e) m->ulp = e != e ? INFINITY : e;
    e = ulp_err(c, rc);
    if (e > m->ulp || e != e) m->ulp = e != e ? INFINITY : e;
    e = (double)fabsl((long double)s - rs);
    if (e > m->abs_rel || e != e) m->abs_rel = e != e ? INFINITY : e;
    e = (double)fabsl((long double)c - rc);
    if (e > m->abs_rel || e != e) m->abs_rel = e != e ? INFINITY : e;
}

static int same_double(double a, double b)
{
    return (a != a && b != b) || (a == b && signbit(a) == signbit(b));
}

static void test_sincos(void)
{
    struct trig_err m = {0.0, 0.0}, big = {0.0, 0.0}, edge = {0.0, 0.0};
    double s, c, q;
    long i;
    int k;
    /* the joint-angle range: within 1 ulp (and 2e-16 absolute) */
    for (i = 0; i < 1000000; ++i)
        sincos_err(100.0 * urand(), &m);
    for (i = 0; i < 100000; ++i)
        sincos_err(4.0 * urand(), &m);
    printf("sincos |q| <= 100: max %.3f ulp, max abs err %.2e\n", m.ulp, m.abs_rel);
    check(m.ulp <= 1.0, "sincos within 1 ulp on [-100, 100]", __LINE__);
    check(m.abs_rel <= 2e-16, "sincos abs err <= 2e-16 on [-100, 100]", __LINE__);
    /* up to the libm hand-over: absolute error still at the ulp level */
    for (i = 0; i < 200000; ++i)
        sincos_err(DYN2B_SINCOS_MAX * urand(), &big);
    printf("sincos |q| <= 2^20: max %.3f ulp, max abs err %.2e\n", big.ulp, big.abs_rel);
    check(big.abs_rel <= 2e-16, "sincos abs err <= 2e-16 on [-2^20, 2^20]", __LINE__);
    /* multiples of pi/2 (cancellation in the reduction) and their neighbours,
     * odd multiples of pi/4 (quadrant boundaries) and their neighbours */
    for (k = -4096; k <= 4096; ++k) {
        const double qs[2] = {k * 1.5707963267948966, (k + 0.5) * 1.5707963267948966};
        int j, d;
        for (j = 0; j < 2; ++j) {
            q = qs[j];
            for (d = 0; d < 3; ++d) {
                sincos_err(q, &edge);
                q = nextafter(q, INFINITY);
            }
            q = nextafter(qs[j], -INFINITY);
            sincos_err(q, &edge);
        }
    }
    printf("sincos near k pi/2, (k+1/2) pi/2, |k| <= 4096: max %.3f ulp, max abs err %.2e\n",
           edge.ulp, edge.abs_rel);
    check(edge.abs_rel <= 2e-16, "sincos abs err near multiples of pi/4", __LINE__);
    check(edge.ulp <= 1.0, "sincos within 1 ulp near multiples of pi/4", __LINE__);
    /* tiny: sin q = q exactly (sign of zero too), cos q = 1 */
    {
        const double tiny[] = {0.0, -0.0, 0x1p-1074, -0x1p-1074, 1e-300, 0x1p-27,
                               -0x1p-27, 0x1p-26, 0x1.fffffffffffffp-27, 1e-9};
        for (k = 0; k < (int)(sizeof tiny / sizeof tiny[0]); ++k) {
            dyn2b_sincos(tiny[k], &s, &c);
            check(same_double(s, sin(tiny[k])) && same_double(c, cos(tiny[k])),
                  "sincos(tiny) == libm", __LINE__);
        }
    }
    /* beyond the bound, Inf, NaN: exactly libm */
    {
        const double far[] = {DYN2B_SINCOS_MAX, -DYN2B_SINCOS_MAX,
                              nextafter(DYN2B_SINCOS_MAX, INFINITY), 1e7, -3e9,
                              1e22, 0x1p1023, INFINITY, -INFINITY, NAN, -NAN};
        for (k = 0; k < (int)(sizeof far / sizeof far[0]); ++k) {
            struct trig_err f = {0.0, 0.0};
            dyn2b_sincos(far[k], &s, &c);
            if (fabs(far[k]) > DYN2B_SINCOS_MAX || far[k] != far[k])
                check(same_double(s, sin(far[k])) && same_double(c, cos(far[k])),
                      "sincos beyond the bound == libm", __LINE__);
            else {
                sincos_err(far[k], &f);
                check(f.abs_rel <= 2e-16, "sincos at the bound", __LINE__);
            }
        }
        dyn2b_sincos(NAN, &s, &c);
        check(s != s && c != c, "sincos(NaN) = NaN", __LINE__);
    }
    /* sincos_n (pairs on the vector path) == sincos one by one, bit for bit,
     * also when one of a pair needs the tiny or the libm path */
    {
        double qv[9], sv[9], cv[9], s1, c1;
        int t, ok = 1;
        for (t = 0; t < 2000; ++t) {
            for (k = 0; k < 9; ++k)
                qv[k] = 4.0 * urand();
            qv[t % 9] = (t & 1) ? 1e-30 : 3e7;
            if (t % 7 == 0)
                qv[(t / 7) % 9] = (t & 2) ? NAN : -0.0;
            dyn2b_sincos_n(1 + t % 9, qv, sv, cv);
            for (k = 0; k < 1 + t % 9; ++k) {
                dyn2b_sincos(qv[k], &s1, &c1);
                ok &= same_double(sv[k], s1) && same_double(cv[k], c1);
            }
        }
        check(ok, "sincos_n == sincos", __LINE__);
        dyn2b_sincos(INFINITY, &s, &c);
        check(s != s && c != c, "sincos(Inf) = NaN", __LINE__);
    }
}

/* the one-entry and principal-axis forms the rules choose (rules/calls.lp) = the general kernels */
static void test_derivative_entries(void)
{
    double J[6], a[6], b[6], c[6], d[6], e[6], bj[3], o1, o2, n1, n2, S[6], X[12], Y[12];
    int t, k;
    for (t = 0; t < 20; ++t) {
        rvec(J, 6); rvec(a, 6); rvec(b, 6); rvec(c, 6); rvec(d, 6); rvec(e, 6); rvec(bj, 3);
        dyn2b_world_entry_up(J, a, b, &o1, &o2);
        dyn2b_world_entry_up_n(1, 1, J, a, b, &n1, &n2, 1);
        NEAR(o1, n1, "world_entry_up = _n(1, 1)");
        NEAR(o2, n2, "world_entry_up out_v = _n(1, 1)");
        dyn2b_world_entry_down(a, bj, J, b, c, d, &o1, &o2);
        dyn2b_world_entry_down_n(1, 1, a, bj, J, b, c, d, &n1, &n2, 1);
        NEAR(o1, n1, "world_entry_down = _n(1, 1)");
        NEAR(o2, n2, "world_entry_down out_v = _n(1, 1)");
        for (k = 0; k < 6; ++k) {
            int i;
            const double sgn = (t % 2) ? -1.0 : 1.0;
            for (i = 0; i < 6; ++i)
                S[i] = (i == k) ? sgn : 0.0;
            NEAR(dyn2b_minv_u_e(k, sgn, e[0], a), dyn2b_minv_u(S, e[0], a), "minv_u_e = minv_u");
        }
        rpose(X);
        dyn2b_copy_n(12, X, Y);
        CLOSE(X, Y, 12, "copy_n");
    }
}

/* a one-DoF joint's regressor row: the principal kernels against the general one about the unit axis,
 * signed, and both against S^T of each column */
static void test_regressor_rows(void)
{
    typedef void (*principal)(const double *, double, double *);
    static const principal rev[3] = {dyn2b_regressor_row_revolute_x, dyn2b_regressor_row_revolute_y,
                                     dyn2b_regressor_row_revolute_z};
    static const principal pri[3] = {dyn2b_regressor_row_prismatic_x, dyn2b_regressor_row_prismatic_y,
                                     dyn2b_regressor_row_prismatic_z};
    double A[60], u[3], r1[10], r2[10], want[10], s;
    int t, k, c;
    for (t = 0; t < 6; ++t) {
        rvec(A, 60);
        s = (t % 2) ? -1.0 : 1.0;
        for (k = 0; k < 3; ++k) {
            u[0] = u[1] = u[2] = 0.0;
            u[k] = 1.0;
            rev[k](A, s, r1);
            dyn2b_regressor_row_revolute(u, A, s, r2);
            for (c = 0; c < 10; ++c)
                want[c] = s * A[6 * c + k];
            CLOSE(r1, r2, 10, "regressor_row_revolute_<axis> = the general one");
            CLOSE(r1, want, 10, "regressor_row_revolute_<axis> = s S^T A");
            pri[k](A, s, r1);
            dyn2b_regressor_row_prismatic(u, A, s, r2);
            for (c = 0; c < 10; ++c)
                want[c] = s * A[6 * c + 3 + k];
            CLOSE(r1, r2, 10, "regressor_row_prismatic_<axis> = the general one");
            CLOSE(r1, want, 10, "regressor_row_prismatic_<axis> = s S^T A");
        }
    }
}

int main(void)
{
    test_pose();
    test_joint_poses();
    test_screw_transforms();
    test_cross();
    test_inertia();
    test_aba_kernels();
    test_aba_pendulum();
    test_aba_two_link();
    test_linalg();
    test_sincos();
    test_derivative_entries();
    test_regressor_rows();
    printf("%d passed, %d failed\n", n_pass, n_fail);
    return n_fail ? 1 : 0;
}
