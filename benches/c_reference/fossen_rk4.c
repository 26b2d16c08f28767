/* Plain C reference for the analytic plant's step: (24)-(25) with (19), classical RK4, quaternion
 * renormalised every step: the same equations as src/plant/analytic.rs, for the benchmark target
 * "plant step within 2x of a plain C RK4 step".
 *
 *   gcc -O2 -o /tmp/fossen_rk4 benches/c_reference/fossen_rk4.c -lm && /tmp/fossen_rk4
 *
 * With arguments `STEPS REPS` it runs REPS x STEPS steps (for instruction counts under
 * valgrind --tool=callgrind, beside examples/plant_steps.rs).
 */
#include <stdlib.h>
#include <math.h>
#include <stdio.h>
#include <time.h>

typedef struct { double r[3], q[4], v[3], w[3]; } State;

static const double M1[3] = {175.4 * 1.03, 140.8 * 1.03, 140.8 * 1.03};
static const double M2[3] = {14.08 * 1.03, 12.98 * 1.03, 16.07 * 1.03};
static const double DL1[3] = {120 * 1.03, 90 * 1.03, 150 * 1.03}, DQ1[3] = {90 * 1.03, 90 * 1.03, 120 * 1.03};
static const double DL2[3] = {15 * 1.03, 15 * 1.03, 18 * 1.03}, DQ2[3] = {10 * 1.03, 12 * 1.03, 15 * 1.03};
static const double W = 1148 * 1.03, B = 1108 * 1.03, RB[3] = {-0.017 * 1.03, 0, -0.115 * 1.03};

static void cross(const double a[3], const double b[3], double o[3]) {
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static void deriv(const State *x, const double tau[6], State *d) {
    double w0 = x->q[0], qx = x->q[1], qy = x->q[2], qz = x->q[3];
    double R[9] = {1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - w0 * qz), 2 * (qx * qz + w0 * qy),
                   2 * (qx * qy + w0 * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - w0 * qx),
                   2 * (qx * qz - w0 * qy), 2 * (qy * qz + w0 * qx), 1 - 2 * (qx * qx + qy * qy)};
    for (int i = 0; i < 3; i++) d->r[i] = R[3 * i] * x->v[0] + R[3 * i + 1] * x->v[1] + R[3 * i + 2] * x->v[2];
    d->q[0] = -0.5 * (qx * x->w[0] + qy * x->w[1] + qz * x->w[2]);
    double e[3] = {qx, qy, qz}, exw[3];
    cross(e, x->w, exw);
    for (int i = 0; i < 3; i++) d->q[i + 1] = 0.5 * (w0 * x->w[i] + exw[i]);
    double down[3] = {R[6], R[7], R[8]};
    double m1v[3], m2w[3], c1[3], c2[3], c3[3], fb[3], mb[3];
    for (int i = 0; i < 3; i++) { m1v[i] = M1[i] * x->v[i]; m2w[i] = M2[i] * x->w[i]; fb[i] = -down[i] * B; }
    cross(m1v, x->w, c1);
    cross(m1v, x->v, c2);
    cross(m2w, x->w, c3);
    cross(RB, fb, mb);
    for (int i = 0; i < 3; i++) {
        double g1 = -(down[i] * W + fb[i]), g2 = -mb[i];
        double f = c1[i] - (DL1[i] + DQ1[i] * fabs(x->v[i])) * x->v[i] - g1 + tau[i];
        double m = c2[i] + c3[i] - (DL2[i] + DQ2[i] * fabs(x->w[i])) * x->w[i] - g2 + tau[3 + i];
        d->v[i] = f / M1[i];
        d->w[i] = m / M2[i];
    }
}

static void axpy(const State *x, const State *k, double h, State *o) {
    const double *a = (const double *)x, *b = (const double *)k;
    double *c = (double *)o;
    for (int i = 0; i < 13; i++) c[i] = a[i] + h * b[i];
}

static void rk4(State *x, const double tau[6], double h) {
    State k1, k2, k3, k4, t;
    deriv(x, tau, &k1);
    axpy(x, &k1, h / 2, &t);
    deriv(&t, tau, &k2);
    axpy(x, &k2, h / 2, &t);
    deriv(&t, tau, &k3);
    axpy(x, &k3, h, &t);
    deriv(&t, tau, &k4);
    double *a = (double *)x, *b1 = (double *)&k1, *b2 = (double *)&k2, *b3 = (double *)&k3, *b4 = (double *)&k4;
    for (int i = 0; i < 13; i++) a[i] += h / 6 * (b1[i] + 2 * b2[i] + 2 * b3[i] + b4[i]);
    double n = sqrt(x->q[0] * x->q[0] + x->q[1] * x->q[1] + x->q[2] * x->q[2] + x->q[3] * x->q[3]);
    for (int i = 0; i < 4; i++) x->q[i] /= n;
}

int main(int argc, char **argv) {
    const double tau[6] = {300, -200, 50, 10, -5, 8};
    const long steps = argc > 1 ? atol(argv[1]) : 2000000;
    const int reps = argc > 2 ? atoi(argv[2]) : 7;
    double best = 1e30;
    for (int rep = 0; rep < reps; rep++) {
        State x = {{5, 18, -2}, {-0.5, -0.6928, 0.1732, 0.4899}, {0, 0, 0}, {2.1, -1.3, 1.6}};
        double n = sqrt(x.q[0] * x.q[0] + x.q[1] * x.q[1] + x.q[2] * x.q[2] + x.q[3] * x.q[3]);
        for (int i = 0; i < 4; i++) x.q[i] /= n;
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        for (long k = 0; k < steps; k++) rk4(&x, tau, 1e-3);
        clock_gettime(CLOCK_MONOTONIC, &b);
        double ns = ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / steps;
        if (ns < best) best = ns;
        if (rep == reps - 1) printf("final r = [%.6f %.6f %.6f]\n", x.r[0], x.r[1], x.r[2]);
    }
    printf("plain C RK4 step of (24)-(25): %.1f ns (best of %d x %ld steps)\n", best, reps, steps);
    return 0;
}
