// bench/pin_side.cpp -- the Pinocchio side of every benchmark case, compiled once per (algorithm, mode):
//   -DPIN_KIND=1|...|12 (forwardKinematics(q) | rnea(q, v, a) | aba(q, v, tau) |
//                         computeRNEADerivatives(q, v, a) | computeABADerivatives(q, v, tau) | crba(q) |
//                         computeFrameJacobian(q) of a frame on the last joint, WORLD | ccrba(q, v) |
//                         computeCoriolisMatrix(q, v) | impulseDynamics(q, v) on the contacts of
//                         MODEL.txt.contacts with r = BENCH_R_COEFF |
//                         computeJointJacobiansTimeVariation(q, v) + getFrameJacobianTimeVariation of that
//                         frame, LOCAL |
//                         constraintDynamics(q, v, tau) with the model file's rigid constraints,
//                         zero Baumgarte gains, the default (exact) proximal settings),
//   mode "lib": -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION, the algorithm is the wheel's precompiled code in
//               libpinocchio_default.so (built with the wheel's flags);
//   mode "hdr": header-only, Pinocchio's templates compiled here with the benchmark's flags.
// bench/driver.cpp talks to it through bench/pin_side.h only, so the driver needs no Pinocchio headers.
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/proximal.hpp>
#include <pinocchio/algorithm/constrained-dynamics.hpp>
#include <pinocchio/algorithm/impulse-dynamics.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include "pin_side.h"
#include "pinmodel.hpp"

using Contacts = PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(pinocchio::RigidConstraintModel);
using ContactDatas = PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(pinocchio::RigidConstraintData);

struct PinSide {
    pinocchio::Model model;
    pinocchio::Data data;
    pinocchio::Data::Matrix6x J;
    pinocchio::FrameIndex frame = 0;
    Contacts contacts;
    ContactDatas contact_datas;
    bench::Constraints cms;
    std::vector<pinocchio::RigidConstraintData> cds;
    explicit PinSide(const char* path) : model(bench::load_model(path)), data(model)
    {
        cms = bench::load_constraints(path, model);
        // the Jacobian case's frame: the last joint's own frame (the link frame of a URDF chain's tip)
        frame = model.addFrame(pinocchio::Frame("bench_tip", (pinocchio::JointIndex)(model.njoints - 1),
                                                pinocchio::SE3::Identity(), pinocchio::OP_FRAME));
        data = pinocchio::Data(model);
        J = pinocchio::Data::Matrix6x::Zero(6, model.nv);
        // the impulse case's contacts, one a line: 3|6, the joint, the frame's placement in it (R, p)
        std::ifstream in(std::string(path) + ".contacts");
        int type, joint;
        while (in >> type >> joint) {
            const pinocchio::SE3 placement = bench::read_se3(in);
            contacts.emplace_back(type == 3 ? pinocchio::CONTACT_3D : pinocchio::CONTACT_6D, model,
                                  (pinocchio::JointIndex)joint, placement, pinocchio::LOCAL);
            contact_datas.emplace_back(contacts.back());
        }
        if (!contacts.empty()) pinocchio::initConstraintDynamics(model, data, contacts, contact_datas);
        for (const auto& cm : cms) cds.push_back(pinocchio::RigidConstraintData(cm));
        if (!cms.empty()) pinocchio::initConstraintDynamics(model, data, cms, cds);
    }
};

PinSide* pin_load(const char* model_path) { return new PinSide(model_path); }
int pin_nq(const PinSide* p) { return p->model.nq; }
int pin_nv(const PinSide* p) { return p->model.nv; }
int pin_njoints(const PinSide* p) { return p->model.njoints; }

// Eigen::Ref<const VectorXd> is the argument type of the wheel's explicit instantiations: with Map the
// "lib" build would silently instantiate the templates locally instead of calling libpinocchio_default.
using VecRef = Eigen::Ref<const Eigen::VectorXd>;
using VecMap = Eigen::Map<const Eigen::VectorXd>;

__attribute__((noinline)) void pin_call(PinSide* p, const double* q, const double* v, const double* a)
{
    const pinocchio::Model& m = p->model;
    const VecRef qm = VecMap(q, m.nq);
#if PIN_KIND == 1
    (void)v; (void)a;
    pinocchio::forwardKinematics(m, p->data, qm);
#elif PIN_KIND == 2
    const VecRef vm = VecMap(v, m.nv), am = VecMap(a, m.nv);
    pinocchio::rnea(m, p->data, qm, vm, am);
#elif PIN_KIND == 3
    const VecRef vm = VecMap(v, m.nv), am = VecMap(a, m.nv);
    pinocchio::aba(m, p->data, qm, vm, am);   // default convention (LOCAL in 4.1)
#elif PIN_KIND == 4
    const VecRef vm = VecMap(v, m.nv), am = VecMap(a, m.nv);
    pinocchio::computeRNEADerivatives(m, p->data, qm, vm, am);   // tau, dtau_dq, dtau_dv (and M)
#elif PIN_KIND == 5
    const VecRef vm = VecMap(v, m.nv), am = VecMap(a, m.nv);
    pinocchio::computeABADerivatives(m, p->data, qm, vm, am);    // ddq, ddq_dq, ddq_dv, Minv
#elif PIN_KIND == 6
    (void)v; (void)a;
    pinocchio::crba(m, p->data, qm);          // the upper triangle of data.M
#elif PIN_KIND == 8
    (void)a;
    pinocchio::ccrba(m, p->data, qm, VecRef(VecMap(v, m.nv)));         // data.Ag, data.hg
#elif PIN_KIND == 9
    (void)a;
    pinocchio::computeCoriolisMatrix(m, p->data, qm, VecRef(VecMap(v, m.nv)));   // data.C
#elif PIN_KIND == 10
    (void)a;
    pinocchio::impulseDynamics(m, p->data, qm, VecRef(VecMap(v, m.nv)), p->contacts, p->contact_datas,
                               BENCH_R_COEFF, pinocchio::ProximalSettings());   // data.dq_after, data.impulse_c
#elif PIN_KIND == 11
    (void)a;
    pinocchio::computeJointJacobiansTimeVariation(m, p->data, qm, VecRef(VecMap(v, m.nv)));
    pinocchio::getFrameJacobianTimeVariation(m, p->data, p->frame, pinocchio::LOCAL, p->J);   // into J: dJ
#elif PIN_KIND == 12
    const VecRef vm = VecMap(v, m.nv), am = VecMap(a, m.nv);
    pinocchio::constraintDynamics(m, p->data, qm, vm, am, p->cms, p->cds);    // ddq, data.lambda_c
#else
    (void)v; (void)a;
    pinocchio::computeFrameJacobian(m, p->data, qm, p->frame, pinocchio::WORLD, p->J);
#endif
}

const double* pin_tau(const PinSide* p) { return p->data.tau.data(); }
const double* pin_ddq(const PinSide* p) { return p->data.ddq.data(); }
const double* pin_matrix(const PinSide* p)
{
    return PIN_KIND == 6 ? p->data.M.data() : PIN_KIND == 8 ? p->data.Ag.data() : PIN_KIND == 9 ? p->data.C.data()
                                                                               : p->J.data();
}

// 0: hg (ccrba), dq_after (impulseDynamics); 1: impulse_c
const double* pin_vector(const PinSide* p, int which)
{
    return PIN_KIND == 8 ? p->data.hg.toVector().data() : which == 0 ? p->data.dq_after.data()
                                                                     : p->data.impulse_c.data();
}

// which: 0 dtau_dq, 1 dtau_dv, 2 ddq_dq, 3 ddq_dv (row r, column c in Pinocchio's v order)
double pin_derivative(const PinSide* p, int which, int r, int c)
{
    const auto& d = p->data;
    return which == 0 ? d.dtau_dq(r, c) : which == 1 ? d.dtau_dv(r, c) : which == 2 ? d.ddq_dq(r, c) : d.ddq_dv(r, c);
}

void pin_pose(const PinSide* p, int j, double X[12])
{
    const auto& M = p->data.oMi[j];
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) X[3 * r + c] = M.rotation()(r, c);
        X[9 + r] = M.translation()[r];
    }
}

const char* pin_mode() { return PIN_MODE_STR; }
