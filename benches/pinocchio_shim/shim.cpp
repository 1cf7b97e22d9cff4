// Pinocchio's C++ RNEA and CRBA on a serial chain handed over from Rust, for the
// criterion benches rnea and mass_matrix (built by crates/control/build.rs only when
// PINOCCHIO_PREFIX names an install of Pinocchio's headers, e.g. the `pin` wheel's
// cmeel prefix). Header-only use: the algorithms are compiled here with this file's
// flags, not taken from the library's explicit instantiations.
//
// A link is the Rust chain's: joint frame i = frame i-1 * (rotation_i, translation_i) *
// Z(q_i), a revolute (kind 0) or prismatic (kind 1) joint along z, the link's mass,
// centre of mass and inertia about it in its joint frame, and the joint's armature.

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <new>
#include <string>

namespace {

struct Arm {
  pinocchio::Model model;
  pinocchio::Data data;
  explicit Arm(const pinocchio::Model& m) : model(m), data(m) {}
};

Eigen::Matrix3d col_major(const double* m) {
  return Eigen::Map<const Eigen::Matrix3d>(m);
}

}  // namespace

extern "C" {

// `rotations` and `inertias` hold `dof` 3 x 3 column-major matrices, `translations`
// and `coms` `dof` 3-vectors; null on a failure.
void* regrasp_pin_new(int dof, const int* kinds, const double* rotations, const double* translations,
                      const double* masses, const double* coms, const double* inertias, const double* armature,
                      const double* gravity) {
  try {
    pinocchio::Model model;
    model.gravity.linear(Eigen::Vector3d(gravity[0], gravity[1], gravity[2]));
    pinocchio::JointIndex parent = 0;
    for (int i = 0; i < dof; ++i) {
      const pinocchio::SE3 placement(col_major(rotations + 9 * i), Eigen::Map<const Eigen::Vector3d>(translations + 3 * i));
      const std::string name = "j" + std::to_string(i);
      parent = kinds[i] == 0 ? model.addJoint(parent, pinocchio::JointModelRZ(), placement, name)
                             : model.addJoint(parent, pinocchio::JointModelPZ(), placement, name);
      const pinocchio::Inertia inertia(masses[i], Eigen::Map<const Eigen::Vector3d>(coms + 3 * i),
                                       col_major(inertias + 9 * i));
      model.appendBodyToJoint(parent, inertia, pinocchio::SE3::Identity());
    }
    model.armature = Eigen::Map<const Eigen::VectorXd>(armature, dof);
    return new Arm(model);
  } catch (...) {
    return nullptr;
  }
}

void regrasp_pin_free(void* arm) { delete static_cast<Arm*>(arm); }

// Pinocchio's rnea (armature * qdd included, as Pinocchio 3+ adds it) into `tau`.
void regrasp_pin_rnea(void* handle, const double* q, const double* qd, const double* qdd, double* tau) {
  auto* arm = static_cast<Arm*>(handle);
  const int n = arm->model.nv;
  pinocchio::rnea(arm->model, arm->data, Eigen::Map<const Eigen::VectorXd>(q, n),
                  Eigen::Map<const Eigen::VectorXd>(qd, n), Eigen::Map<const Eigen::VectorXd>(qdd, n));
  Eigen::Map<Eigen::VectorXd>(tau, n) = arm->data.tau;
}

// Pinocchio's crba (upper triangle, armature on the diagonal) into the column-major
// `n x n` block of `mass` (leading dimension `ld`); the lower triangle is left as it was.
void regrasp_pin_crba(void* handle, const double* q, double* mass, int ld) {
  auto* arm = static_cast<Arm*>(handle);
  const int n = arm->model.nv;
  pinocchio::crba(arm->model, arm->data, Eigen::Map<const Eigen::VectorXd>(q, n));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      mass[i + ld * j] = arm->data.M(i, j);
    }
  }
}

}  // extern "C"
