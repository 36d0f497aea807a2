// bench/driver.cpp -- one benchmark case: a kinlog-generated solver against Pinocchio on identical inputs.
//
// Compiled once per case by bench/run.py with -include <case>/case.h (kinlog function, output layout,
// joint permutation), linked with the generated <fn>.c (compiled as C with the same -O level) and with
// one of the two Pinocchio sides (bench/pin_side.cpp: "lib" = the wheel's precompiled algorithms,
// "hdr" = header-only, compiled with our flags).  Both callees are out of line, in other objects.
//
//   bench MODEL.txt INPUTS.bin check             compare kinlog and Pinocchio on every input; exit 1 on mismatch
//   bench MODEL.txt INPUTS.bin time B R          B batches of R sweeps over the inputs, after warm-up; JSON
//   bench MODEL.txt INPUTS.bin count WHO N       N calls of WHO in {kinlog, pin, peer, empty} (for callgrind)
//
// With WITH_PEER (case.h), a third callee: the generated-code peer (CasADi's C of Pinocchio's algorithm
// traced by casadi_kin_dyn, bench/peer_casadi.py), compiled like kinlog's C, on Pinocchio's inputs. It
// is checked against Pinocchio like kinlog, and timed in the same interleaved batches.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "pin_side.h"

#ifndef CASE_NAME
#error "compile with -include <case>/case.h"
#endif

struct Inputs {
    int n = 0, nkq = 0, nk = 0, nq = 0, nv = 0;   // nkq, nk: kinlog's q and v sizes
    std::vector<double> kq, kqd, kqdd, pq, pv, pa;   // kinlog order (nk per state) / Pinocchio order
};

static Inputs read_inputs(const char* path)
{
    Inputs in;
    std::ifstream f(path, std::ios::binary);
    int32_t h[5];
    f.read((char*)h, sizeof h);
    in.n = h[0]; in.nkq = h[1]; in.nk = h[2]; in.nq = h[3]; in.nv = h[4];
    auto rd = [&](std::vector<double>& v, size_t k) { v.resize(k); f.read((char*)v.data(), k * sizeof(double)); };
    rd(in.kq, (size_t)in.n * in.nkq); rd(in.kqd, (size_t)in.n * in.nk); rd(in.kqdd, (size_t)in.n * in.nk);
    rd(in.pq, (size_t)in.n * in.nq); rd(in.pv, (size_t)in.n * in.nv); rd(in.pa, (size_t)in.n * in.nv);
    if (!f) { std::fprintf(stderr, "bench: truncated %s\n", path); std::exit(2); }
    return in;
}

// Out of line, so the call is not inlined into (or hoisted out of) the timing loop (kl_call is inline
// but the generated function lives in its own object, just like pin_call).
__attribute__((noinline)) static void call_kinlog(const Inputs& in, int i, kl_out* out)
{
    kl_call(&in.kq[(size_t)i * in.nkq], &in.kqd[(size_t)i * in.nk], &in.kqdd[(size_t)i * in.nk], out);
}

static inline void call_pin(PinSide* p, const Inputs& in, int i)
{
    pin_call(p, &in.pq[(size_t)i * in.nq], &in.pv[(size_t)i * in.nv], &in.pa[(size_t)i * in.nv]);
}

#ifdef WITH_PEER
__attribute__((noinline)) static void call_peer(const Inputs& in, int i)
{
    peer_call(&in.pq[(size_t)i * in.nq], &in.pv[(size_t)i * in.nv], &in.pa[(size_t)i * in.nv]);
}
#endif

__attribute__((noinline)) static void call_empty(const Inputs& in, int i, kl_out* out)
{
    asm volatile("" : : "r"(&in), "r"(i), "r"(out) : "memory");
}

static int check(PinSide* p, const Inputs& in)
{
    kl_out out;
    double worst = 0.0, worst_scale = 0.0;
    long compared = 0;
    for (int i = 0; i < in.n; ++i) {
        call_kinlog(in, i, &out);
        call_pin(p, in, i);
        const double* o = (const double*)&out;
        auto cmp = [&](double kv, double pv) {
            const double err = std::fabs(kv - pv) / std::max(1.0, std::fabs(pv));
            if (!(err <= worst)) { worst = std::isnan(err) ? INFINITY : err; worst_scale = pv; }
            ++compared;
        };
#if CASE_KIND == KIND_FPK
        for (int j = 1; j < pin_njoints(p); ++j) {
            const double* X = o + POSE_OFF[j - 1];
            double M[12];
            pin_pose(p, j, M);
            for (int r = 0; r < 12; ++r) cmp(X[r], M[r]);
        }
#elif CASE_KIND == KIND_RNEA
        for (int k = 0; k < in.nv; ++k) cmp(o[OUT_OFF + PERM[k]], pin_tau(p)[k]);
#elif CASE_KIND == KIND_CRBA
        for (int c = 0; c < in.nv; ++c)
            for (int r = 0; r <= c; ++r) cmp(o[OUT_OFF + PERM[r] * in.nk + PERM[c]], pin_matrix(p)[c * in.nv + r]);
#elif CASE_KIND == KIND_JAC || CASE_KIND == KIND_JDOT
        for (int c = 0; c < in.nv; ++c)
            for (int r = 0; r < 6; ++r) cmp(o[OUT_OFF + r * in.nk + PERM[c]], pin_matrix(p)[c * 6 + r]);
#elif CASE_KIND == KIND_ABA || CASE_KIND == KIND_CDYN
        for (int k = 0; k < in.nv; ++k) cmp(o[OUT_OFF + PERM[k]], pin_ddq(p)[k]);
#elif CASE_KIND == KIND_CENTROIDAL      // Ag (6 x nv, row-major) and hg
        for (int c = 0; c < in.nv; ++c)
            for (int r = 0; r < 6; ++r) cmp(o[OUT_OFF + r * in.nk + PERM[c]], pin_matrix(p)[c * 6 + r]);
        for (int r = 0; r < 6; ++r) cmp(o[HG_OFF + r], pin_vector(p, 0)[r]);
#elif CASE_KIND == KIND_CORIOLIS        // C, every entry
        for (int c = 0; c < in.nv; ++c)
            for (int r = 0; r < in.nv; ++r) cmp(o[OUT_OFF + PERM[r] * in.nk + PERM[c]], pin_matrix(p)[c * in.nv + r]);
#elif CASE_KIND == KIND_IMPULSE         // dq_after and the stacked impulses
        for (int k = 0; k < in.nv; ++k) cmp(o[OUT_OFF + PERM[k]], pin_vector(p, 0)[k]);
        for (int k = 0; k < IMPULSE_ROWS; ++k) cmp(o[IMPULSE_OFF + k], pin_vector(p, 1)[k]);
#else   // derivatives: the vector, then both n x n row-major matrices (kinlog's joint order)
        const int n = in.nv, w = CASE_KIND == KIND_RNEA_D ? 0 : 2;
        const double* vec = CASE_KIND == KIND_RNEA_D ? pin_tau(p) : pin_ddq(p);
        for (int k = 0; k < n; ++k) cmp(o[OUT_OFF + PERM[k]], vec[k]);
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c) {
                cmp(o[DX_OFF + PERM[r] * n + PERM[c]], pin_derivative(p, w, r, c));
                cmp(o[DV_OFF + PERM[r] * n + PERM[c]], pin_derivative(p, w + 1, r, c));
            }
#endif
    }
    double peer_worst = 0.0;
#ifdef WITH_PEER
    // the peer's outputs are in Pinocchio's order, matrices column-major
    for (int i = 0; i < in.n; ++i) {
        call_pin(p, in, i);
        call_peer(in, i);
        auto cmp = [&](double kv, double pv) {
            const double err = std::fabs(kv - pv) / std::max(1.0, std::fabs(pv));
            if (!(err <= peer_worst)) peer_worst = std::isnan(err) ? INFINITY : err;
        };
        const int n = in.nv;
#if CASE_KIND == KIND_RNEA
        for (int k = 0; k < n; ++k) cmp(peer_out(0)[k], pin_tau(p)[k]);
#elif CASE_KIND == KIND_ABA
        for (int k = 0; k < n; ++k) cmp(peer_out(0)[k], pin_ddq(p)[k]);
#elif CASE_KIND == KIND_CRBA
        for (int c = 0; c < n; ++c)
            for (int r = 0; r <= c; ++r) cmp(peer_out(0)[c * n + r], pin_matrix(p)[c * n + r]);
#elif CASE_KIND == KIND_RNEA_D || CASE_KIND == KIND_ABA_D
        const int w = CASE_KIND == KIND_RNEA_D ? 0 : 2;
        const double* vec = CASE_KIND == KIND_RNEA_D ? pin_tau(p) : pin_ddq(p);
        for (int k = 0; k < n; ++k) cmp(peer_out(0)[k], vec[k]);
        for (int r = 0; r < n; ++r)
            for (int c = 0; c < n; ++c) {
                cmp(peer_out(1)[c * n + r], pin_derivative(p, w, r, c));
                cmp(peer_out(2)[c * n + r], pin_derivative(p, w + 1, r, c));
            }
#endif
    }
#endif
    const bool ok = worst <= 1e-9 && peer_worst <= 1e-9;
    std::printf("{\"case\": \"%s\", \"check\": \"%s\", \"states\": %d, \"values\": %ld, \"max_rel_err\": %.3e, "
                "\"peer_max_rel_err\": %.3e}\n",
                CASE_NAME, ok ? "ok" : "MISMATCH", in.n, compared, worst, peer_worst);
    (void)worst_scale;
    return ok ? 0 : 1;
}

// Interleaved batches: each batch times one sweep-set of kinlog, then of Pinocchio, then of the empty
// callee, so slow phases of a shared machine (neighbours, frequency) hit all of them alike; medians of
// each plus the median of the per-batch ratio kinlog/Pinocchio.
struct Timing { double kinlog, pin, empty, ratio, pin_min, kinlog_min, peer, peer_ratio, peer_min; };

template <class K, class P, class E, class Q>
static Timing time_interleaved(K&& kin, P&& pin, E&& empty, Q&& peer, bool with_peer, const Inputs& in, int batches,
                               int reps)
{
    using clk = std::chrono::steady_clock;
    auto sweep_ns = [&](auto&& f) {
        auto t0 = clk::now();
        for (int r = 0; r < reps; ++r) f();
        auto t1 = clk::now();
        return std::chrono::duration<double, std::nano>(t1 - t0).count() / ((double)reps * in.n);
    };
    for (int w = 0; w < std::max(3, batches / 10); ++w) { kin(); pin(); empty(); if (with_peer) peer(); }   // warm-up
    std::vector<double> tk(batches), tp(batches), te(batches), tr(batches), tq(batches, 0.0), tqr(batches, 0.0);
    for (int b = 0; b < batches; ++b) {
        tk[b] = sweep_ns(kin);
        tp[b] = sweep_ns(pin);
        te[b] = sweep_ns(empty);
        tr[b] = tk[b] / tp[b];
        if (with_peer) {
            tq[b] = sweep_ns(peer);
            tqr[b] = tk[b] / tq[b];
        }
    }
    auto med = [](std::vector<double> v) { std::sort(v.begin(), v.end()); return v[v.size() / 2]; };
    return {med(tk), med(tp), med(te), med(tr), *std::min_element(tp.begin(), tp.end()),
            *std::min_element(tk.begin(), tk.end()), med(tq), med(tqr), *std::min_element(tq.begin(), tq.end())};
}

int main(int argc, char** argv)
{
    if (argc < 4) { std::fprintf(stderr, "usage: bench MODEL.txt INPUTS.bin check|time B R|count WHO N\n"); return 2; }
    PinSide* pin = pin_load(argv[1]);
    const Inputs in = read_inputs(argv[2]);
    if (in.nq != pin_nq(pin) || in.nv != pin_nv(pin)) { std::fprintf(stderr, "bench: inputs do not fit the model\n"); return 2; }
    const std::string mode = argv[3];
    kl_out out;
    if (mode == "check") return check(pin, in);
    if (mode == "time") {
        const int B = argc > 4 ? std::atoi(argv[4]) : 101, R = argc > 5 ? std::atoi(argv[5]) : 5;
        Timing t = time_interleaved([&] { for (int i = 0; i < in.n; ++i) call_kinlog(in, i, &out); },
                                    [&] { for (int i = 0; i < in.n; ++i) call_pin(pin, in, i); },
                                    [&] { for (int i = 0; i < in.n; ++i) call_empty(in, i, &out); },
#ifdef WITH_PEER
                                    [&] { for (int i = 0; i < in.n; ++i) call_peer(in, i); }, true,
#else
                                    [&] {}, false,
#endif
                                    in, B, R);
        std::printf("{\"case\": \"%s\", \"pin_mode\": \"%s\", \"kinlog_ns\": %.2f, \"pin_ns\": %.2f, "
                    "\"empty_ns\": %.2f, \"ratio\": %.4f, \"kinlog_min_ns\": %.2f, \"pin_min_ns\": %.2f, "
                    "\"peer_ns\": %.2f, \"peer_ratio\": %.4f, \"peer_min_ns\": %.2f, "
                    "\"states\": %d, \"batches\": %d, \"reps\": %d}\n",
                    CASE_NAME, pin_mode(), t.kinlog, t.pin, t.empty, t.ratio, t.kinlog_min, t.pin_min, t.peer,
                    t.peer_ratio, t.peer_min, in.n, B, R);
        return 0;
    }
    if (mode == "count" && argc > 5) {
        const std::string who = argv[4];
        const long N = std::atol(argv[5]);
        // one loop per callee, so the loop overhead is identical and cancels against "empty"
        if (who == "kinlog") for (long k = 0; k < N; ++k) call_kinlog(in, (int)(k % in.n), &out);
        else if (who == "pin") for (long k = 0; k < N; ++k) call_pin(pin, in, (int)(k % in.n));
#ifdef WITH_PEER
        else if (who == "peer") for (long k = 0; k < N; ++k) call_peer(in, (int)(k % in.n));
#endif
        else for (long k = 0; k < N; ++k) call_empty(in, (int)(k % in.n), &out);
        return 0;
    }
    std::fprintf(stderr, "bench: unknown mode %s\n", mode.c_str());
    return 2;
}
