/* dyn2b/tools/trace.hpp -- records the scalar program of dyn2b code as it runs.
 *
 * A translation unit that includes this header, then `#define double kl_sym` (and an empty
 * `restrict`), then dyn2b C code (kernels, or a generated solver), compiles that C as C++ in which
 * every double is a node of one graph: running it once writes the program it computes, operation by
 * operation, in the order the C performs them (codegen/scalar.py reads it). The program is the C's
 * own: the same operations on the same operands, so a program evaluated in IEEE doubles gives the C's
 * numbers bit for bit (no contraction: x86-64 without -march has no fma).
 *
 * Nodes (one line each, `op a b value closure`): k a literal of the code, m a model constant (a static
 * const array, initialised before main), i an input entry (a = input, b = index), + - * / (a, b),
 * n negation, r sqrt, s sin, c cos (of a), p a Cholesky pivot test (a when a > 0, else NaN: dyn2b_pivot
 * of dyn2b/dense.h, whose factorisation tests its pivots so when DYN2B_TRACING is defined), u an
 * undefined value (an uninitialised double). Other control flow on values has no program: comparing a
 * node that is not constant aborts the trace.
 */
#ifndef DYN2B_TRACE_HPP
#define DYN2B_TRACE_HPP

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace kl_trace {
struct node { char op; int a, b; double v; int closure; };
inline std::vector<node> &graph() { static std::vector<node> g; return g; }
inline int &closure() { static int c = -1; return c; }     /* -1: model constants (static init) */
inline int add(char op, int a, int b, double v)
{
    graph().push_back(node{op, a, b, v, closure()});
    return (int)graph().size() - 1;
}
}

struct kl_sym {
    int id;
    kl_sym() : id(-1) {}
    kl_sym(double x) : id(kl_trace::add(kl_trace::closure() < 0 ? 'm' : 'k', 0, 0, x)) {}
    kl_sym(int x) : kl_sym((double)x) {}
    static kl_sym of(int id) { kl_sym s; s.id = id; return s; }
    int use() const
    {
        if (id < 0) { std::fprintf(stderr, "trace: an uninitialised double is read\n"); std::exit(3); }
        return id;
    }
    double constant() const
    {
        const kl_trace::node &n = kl_trace::graph()[use()];
        if (n.op != 'k' && n.op != 'm') { std::fprintf(stderr, "trace: control flow on a value\n"); std::exit(4); }
        return n.v;
    }
    /* an index stored as a double (a parent array of a model): only a constant has one */
    explicit operator int() const { return (int)constant(); }
    kl_sym &operator+=(const kl_sym &o);
    kl_sym &operator-=(const kl_sym &o);
    kl_sym &operator*=(const kl_sym &o);
    kl_sym &operator/=(const kl_sym &o);
};

inline kl_sym kl_bin(char op, const kl_sym &a, const kl_sym &b)
{
    return kl_sym::of(kl_trace::add(op, a.use(), b.use(), 0.0));
}
inline kl_sym operator+(const kl_sym &a, const kl_sym &b) { return kl_bin('+', a, b); }
inline kl_sym operator-(const kl_sym &a, const kl_sym &b) { return kl_bin('-', a, b); }
inline kl_sym operator*(const kl_sym &a, const kl_sym &b) { return kl_bin('*', a, b); }
inline kl_sym operator/(const kl_sym &a, const kl_sym &b) { return kl_bin('/', a, b); }
inline kl_sym operator-(const kl_sym &a) { return kl_sym::of(kl_trace::add('n', a.use(), 0, 0.0)); }
inline kl_sym operator+(const kl_sym &a) { return a; }
inline kl_sym &kl_sym::operator+=(const kl_sym &o) { return *this = *this + o; }
inline kl_sym &kl_sym::operator-=(const kl_sym &o) { return *this = *this - o; }
inline kl_sym &kl_sym::operator*=(const kl_sym &o) { return *this = *this * o; }
inline kl_sym &kl_sym::operator/=(const kl_sym &o) { return *this = *this / o; }
inline kl_sym sqrt(const kl_sym &a) { return kl_sym::of(kl_trace::add('r', a.use(), 0, 0.0)); }
inline kl_sym kl_sin(const kl_sym &a) { return kl_sym::of(kl_trace::add('s', a.use(), 0, 0.0)); }
inline kl_sym kl_cos(const kl_sym &a) { return kl_sym::of(kl_trace::add('c', a.use(), 0, 0.0)); }
inline bool operator<(const kl_sym &a, const kl_sym &b) { return a.constant() < b.constant(); }
inline bool operator>(const kl_sym &a, const kl_sym &b) { return a.constant() > b.constant(); }
inline bool operator<=(const kl_sym &a, const kl_sym &b) { return a.constant() <= b.constant(); }
inline bool operator>=(const kl_sym &a, const kl_sym &b) { return a.constant() >= b.constant(); }
inline bool operator==(const kl_sym &a, const kl_sym &b) { return a.constant() == b.constant(); }
inline bool operator!=(const kl_sym &a, const kl_sym &b) { return a.constant() != b.constant(); }
inline kl_sym fabs(const kl_sym &a) { double x = a.constant(); return kl_sym(x < 0 ? -x : x); }

#define DYN2B_TRACING 1
inline kl_sym dyn2b_pivot(const kl_sym &d) { return kl_sym::of(kl_trace::add('p', d.use(), 0, 0.0)); }

/* The joint angles' cos and sin are nodes of their own (the solver's inline sincos is not traced). */
#define DYN2B_TRIG_H
inline void dyn2b_sincos(kl_sym q, kl_sym *s, kl_sym *c) { *s = kl_sin(q); *c = kl_cos(q); }
inline void dyn2b_sincos2(const kl_sym q[2], kl_sym s[2], kl_sym c[2])
{
    dyn2b_sincos(q[0], s, c);
    dyn2b_sincos(q[1], s + 1, c + 1);
}
inline void dyn2b_sincos_n(int n, const kl_sym *q, kl_sym *s, kl_sym *c)
{
    for (int i = 0; i < n; ++i) dyn2b_sincos(q[i], s + i, c + i);
}

/* The recorded graph, one node a line; then `out k id` for each output entry. */
inline void kl_trace_write(std::FILE *f, const kl_sym *out, int n)
{
    const std::vector<kl_trace::node> &g = kl_trace::graph();
    std::fprintf(f, "%d %d\n", (int)g.size(), n);
    for (const kl_trace::node &x : g)
        std::fprintf(f, "%c %d %d %a %d\n", x.op, x.a, x.b, x.v, x.closure);
    for (int k = 0; k < n; ++k) std::fprintf(f, "%d\n", out[k].id);
}

#endif
