"""The generated-code peer: Pinocchio's algorithms traced on CasADi's SX scalars (casadi_kin_dyn) and
written as C by CasADi's code generator.

Runs in the peer's own virtual environment (bench/peer.py makes it), never in kinlog's: the
cmeel-casadi-kin-dyn wheel brings Pinocchio 2.6 and CasADi 3.6 of its own, whose libraries clash with
the pin and casadi wheels. It imports nothing of kinlog.

    python peer_casadi.py URDF ALGORITHM OUT_DIR NAME

ALGORITHM: rnea (q, v, a -> tau), crba (q -> M, full and symmetric), aba (q, v, tau -> a),
rnea_derivatives (q, v, a -> tau, dtau/dq, dtau/dv) and aba_derivatives (q, v, tau -> a, da/dq, da/dv,
da/dtau = M^-1): the derivatives are CasADi's own `jacobian` of the RNEA or ABA graph, the route a user
of this toolchain takes. Every matrix is written column-major (CasADi's layout). Writes NAME.c and
NAME.h into OUT_DIR and prints one JSON line: the function's name, nq, nv, the joint names in the
order of q, the input and output sizes, and the work array sizes the caller provides.
"""
import json
import sys
import time


def build(urdf, algorithm):
    import casadi as cs
    import casadi_kin_dyn as ckd
    kd = ckd.CasadiKinDyn(open(urdf).read())
    nq, nv = kd.nq(), kd.nv()
    q, v, a = cs.SX.sym("q", nq), cs.SX.sym("v", nv), cs.SX.sym("a", nv)
    if algorithm == "crba":
        return kd, [q], [kd.crba()(q)]
    if algorithm in ("rnea", "rnea_derivatives"):
        tau = kd.rnea()(q, v, a)
        if algorithm == "rnea":
            return kd, [q, v, a], [tau]
        return kd, [q, v, a], [tau, cs.jacobian(tau, q), cs.jacobian(tau, v)]
    if algorithm in ("aba", "aba_derivatives"):
        acc = kd.aba()(q, v, a)            # a is tau here
        if algorithm == "aba":
            return kd, [q, v, a], [acc]
        return kd, [q, v, a], [acc, cs.jacobian(acc, q), cs.jacobian(acc, v), cs.jacobian(acc, a)]
    raise SystemExit(f"peer_casadi: unknown algorithm {algorithm}")


def main(argv):
    import casadi as cs
    urdf, algorithm, out_dir, name = argv
    t0 = time.perf_counter()
    kd, inputs, outputs = build(urdf, algorithm)
    # dense outputs, as kinlog writes them (a Jacobian's structural zeros would otherwise be left out)
    f = cs.Function(name, inputs, [cs.densify(o) for o in outputs])
    t1 = time.perf_counter()
    cg = cs.CodeGenerator(name, {"with_header": True})
    cg.add(f)
    cg.generate(out_dir.rstrip("/") + "/")
    t2 = time.perf_counter()
    print(json.dumps({"function": name, "nq": kd.nq(), "nv": kd.nv(),
                      "joints": list(kd.joint_names())[1:],        # [0] is Pinocchio's universe
                      "inputs": [int(f.nnz_in(i)) for i in range(f.n_in())],
                      "outputs": [int(f.nnz_out(i)) for i in range(f.n_out())],
                      "sz_arg": int(f.sz_arg()), "sz_res": int(f.sz_res()), "sz_iw": int(f.sz_iw()),
                      "sz_w": int(f.sz_w()), "trace_s": t1 - t0, "generate_s": t2 - t1,
                      "casadi": cs.__version__}))


if __name__ == "__main__":
    main(sys.argv[1:])
