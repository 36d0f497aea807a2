// bench/pinmodel.hpp -- rebuild a pinocchio::Model from the text dump written by bench/run.py.
//
// The wheel ships Pinocchio's headers and libraries but not the urdfdom headers its URDF parser header
// needs, so the Python side (pin.buildModelFromUrdf / pin.buildReducedModel) dumps the finished model --
// joint types, axes, parents, placements and the lumped body inertias -- and we add the same joints and
// bodies here with Model::addJoint / appendBodyToJoint.  Same joint types (JointModelRZ stays RZ, so
// Pinocchio keeps its axis-aligned fast paths), same numbers to 17 digits.
#pragma once
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <pinocchio/constraints.hpp>
#include <pinocchio/multibody.hpp>

namespace bench {

inline pinocchio::SE3 read_se3(std::istream& in)
{
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) in >> R(i, j);
    in >> p[0] >> p[1] >> p[2];
    return pinocchio::SE3(R, p);
}

inline pinocchio::JointModel make_joint(const std::string& t, const Eigen::Vector3d& ax)
{
    using namespace pinocchio;
    if (t == "JointModelRX") return JointModelRX();
    if (t == "JointModelRY") return JointModelRY();
    if (t == "JointModelRZ") return JointModelRZ();
    if (t == "JointModelPX") return JointModelPX();
    if (t == "JointModelPY") return JointModelPY();
    if (t == "JointModelPZ") return JointModelPZ();
    if (t == "JointModelRUBX") return JointModelRUBX();
    if (t == "JointModelRUBY") return JointModelRUBY();
    if (t == "JointModelRUBZ") return JointModelRUBZ();
    if (t == "JointModelFreeFlyer") return JointModelFreeFlyer();
    if (t == "JointModelRevoluteUnaligned") return JointModelRevoluteUnaligned(ax);
    if (t == "JointModelPrismaticUnaligned") return JointModelPrismaticUnaligned(ax);
    if (t == "JointModelRevoluteUnboundedUnaligned") return JointModelRevoluteUnboundedUnaligned(ax);
    throw std::runtime_error("pinmodel: unsupported joint type " + t);
}

// Format (one joint per line, Pinocchio's joint order):
//   njoints  gx gy gz
//   name type parent ax ay az  R(9, row-major) p(3)  mass  lever(3)  I(9 about the COM)
inline pinocchio::Model load_model(const std::string& path)
{
    std::ifstream in(path);
    if (!in) throw std::runtime_error("pinmodel: cannot read " + path);
    pinocchio::Model model;
    int nj;
    in >> nj >> model.gravity.linear()[0] >> model.gravity.linear()[1] >> model.gravity.linear()[2];
    for (int k = 1; k < nj; ++k) {
        std::string name, type;
        int parent;
        Eigen::Vector3d ax;
        in >> name >> type >> parent >> ax[0] >> ax[1] >> ax[2];
        pinocchio::SE3 placement = read_se3(in);
        double mass;
        Eigen::Vector3d lever;
        Eigen::Matrix3d I;
        in >> mass >> lever[0] >> lever[1] >> lever[2];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) in >> I(i, j);
        if (!in) throw std::runtime_error("pinmodel: truncated " + path);
        auto id = model.addJoint((pinocchio::JointIndex)parent, make_joint(type, ax), placement, name);
        model.appendBodyToJoint(id, pinocchio::Inertia(mass, lever, I), pinocchio::SE3::Identity());
    }
    return model;
}

// Rigid constraints (closed chains), after the joints, one per line:
//   constraint 6|3 joint1 R1(9, row-major) p1(3) joint2 R2(9) p2(3)
// a CONTACT_6D or CONTACT_3D RigidConstraintModel between the placements on the two joints, LOCAL,
// zero Baumgarte gains.
using Constraints = std::vector<pinocchio::RigidConstraintModel,
                                Eigen::aligned_allocator<pinocchio::RigidConstraintModel>>;

inline Constraints load_constraints(const std::string& path, const pinocchio::Model& model)
{
    std::ifstream in(path);
    std::string line;
    Constraints out;
    while (std::getline(in, line)) {
        std::istringstream l(line);
        std::string tag;
        int kind;
        long j1, j2;
        if (!(l >> tag) || tag != "constraint") continue;
        l >> kind >> j1;
        pinocchio::SE3 M1 = read_se3(l);
        l >> j2;
        pinocchio::SE3 M2 = read_se3(l);
        if (!l) throw std::runtime_error("pinmodel: bad constraint line in " + path);
        pinocchio::RigidConstraintModel cm(kind == 6 ? pinocchio::CONTACT_6D : pinocchio::CONTACT_3D, model,
                                           (pinocchio::JointIndex)j1, M1, (pinocchio::JointIndex)j2, M2,
                                           pinocchio::LOCAL);
        cm.setBaumgarteCorrectorParameters(pinocchio::BaumgarteCorrectorParametersTpl<double>(0.0, 0.0));
        out.push_back(cm);
    }
    return out;
}

}  // namespace bench
