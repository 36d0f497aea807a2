"""Forward dynamics (ABA) against Pinocchio's aba, and rnea(aba(tau)) = tau, on the Gen3 and URDF robots."""
import numpy as np
import pinocchio as pin
import pytest

import kinlog
from conftest import QUERIES, assert_close, gen3_files, pin_config, q_order, rng
from kinlog.targets import urdf_path

N = 100


def test_gen3_aba_matches_pinocchio_and_inverts_rnea(gen3_pin):
    aba = kinlog.synthesize(gen3_files(), query=QUERIES / "aba.jsonld")
    rnea = kinlog.synthesize(gen3_files(), query=QUERIES / "rnea.jsonld")
    data = gen3_pin.createData()
    for i in range(N):
        r = rng(4000 + i)
        q, qd, tau = r.uniform(-np.pi, np.pi, 7), r.uniform(-2, 2, 7), r.uniform(-20, 20, 7)
        qdd = aba(q=q, qd=qd, tau=tau)["qdd"]
        assert_close(qdd, pin.aba(gen3_pin, data, q, qd, tau), rtol=1e-9, atol=1e-9, what="ABA qdd")
        assert_close(rnea(q=q, qd=qd, qdd=qdd)["tau"], tau, rtol=1e-9, atol=1e-9, what="rnea(aba(tau))")


@pytest.mark.parametrize("name", ["ur5", "panda", "kinova", "solo12", "talos"])
def test_urdf_aba(name):
    model = pin.buildModelFromUrdf(str(urdf_path(name)))
    data = model.createData()
    s = kinlog.synthesize(urdf_path(name), query="aba", robot=name)
    names = [model.names[j] for j in range(1, model.njoints)]
    perm = np.array([s.joints.index(n) for n in names])
    qperm = q_order(model, s)
    for i in range(N):
        r = rng(5000 + i)
        q = pin_config(model, r.uniform(-np.pi, np.pi, model.nv))     # Pinocchio's q (continuous: cos, sin)
        qd, tau = r.uniform(-2, 2, model.nv), r.uniform(-5, 5, model.nv)
        k = [np.empty_like(x) for x in (q, qd, tau)]
        for dst, src, p in zip(k, (q, qd, tau), (qperm, perm, perm)):
            dst[p] = src
        qdd = s(q=k[0], qd=k[1], tau=k[2])["qdd"][perm]
        expected = pin.aba(model, data, q, qd, tau)
        assert_close(qdd, expected, rtol=1e-9, atol=1e-8, what=f"{name} ABA")


def _congruences(s):
    return sorted(k["kernel"] for c in s.ir["closures"].values() for k in c.get("calls", [])
                  if k["kernel"].startswith("dyn2b_abi_to_parent_acc"))


def test_congruence_kernel_follows_the_offsets():
    """rules/calls.lp: the UR5's and solo12's joints rotate their segments about their own axis (every
    offset fixes it), so Ia turns by the double angle read off rel; the Panda's offsets (rpy +-pi/2 about x,
    joints about z) are signed permutations, so Ia turns first, then goes through the offset; the Panda's
    other two joints and the Kinova's (continuous: q holds a cos and sin that need not be of unit norm)
    take the general congruence. The numbers are test_urdf_aba's."""
    ur5 = _congruences(kinlog.synthesize(urdf_path("ur5"), query="aba"))
    assert len(ur5) == 5 and all(k[:-1] == "dyn2b_abi_to_parent_acc_revolute_" for k in ur5), ur5
    panda = _congruences(kinlog.synthesize(urdf_path("panda"), query="aba"))
    assert panda.count("dyn2b_abi_to_parent_acc_revolute_cs_z") == 6 and \
        panda.count("dyn2b_abi_to_parent_acc") == 2, panda
    assert set(_congruences(kinlog.synthesize(urdf_path("kinova"), query="aba"))) == {"dyn2b_abi_to_parent_acc"}
