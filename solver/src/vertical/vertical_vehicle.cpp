#include "wheelset/vertical/vertical_vehicle.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <utility>
#include <numbers>

#include "vehicle_woodbury.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

using std::numbers::pi;
using namespace woodbury_terms;

void SuspensionParameters::validate() const {
  requirePositive("bogie.mass_per_wheelset", bogie_mass_kg);
  requirePositive("bogie.roll_inertia_per_wheelset", bogie_roll_inertia_kgm2);
  requirePositive("primary.stiffness", primary_stiffness_n_m);
  requireNonNegative("primary.damping", primary_damping_ns_m);
}

SuspensionParameters SuspensionParameters::fromTable(const ParameterTable& t) {
  SuspensionParameters s;
  s.bogie_mass_kg = t.get("bogie.mass_per_wheelset", "kg");
  s.bogie_roll_inertia_kgm2 = t.get("bogie.roll_inertia_per_wheelset", "kg*m^2");
  s.primary_stiffness_n_m = t.get("primary.stiffness", "N/m");
  s.primary_damping_ns_m = t.get("primary.damping", "N*s/m");
  s.validate();
  return s;
}

VerticalVehicle::VerticalVehicle(const WheelsetParameters& w, const SuspensionParameters& s, int n_elastic, bool damped)
    : w_(w), s_(s), damped_(damped), beam_(w, /*with_axle_boxes=*/true) {
  s_.validate();
  require(n_elastic >= 0 && n_elastic <= 50, "vertical.elastic_modes", n_elastic, "0 <= vertical.elastic_modes <= 50");
  modes_ = beam_.modes(n_elastic);
  const int nm = static_cast<int>(modes_.size()), n = nm + 2;
  const double mid = 0.5 * w.axle_length_m;
  const double box_x[2] = {mid - w.axle_box_half_spacing_m, mid + w.axle_box_half_spacing_m};
  const double wheel_x[2] = {w.wheel1Position(), w.wheel2Position()};
  mass_ = Eigen::MatrixXd::Zero(n, n);
  stiffness_ = Eigen::MatrixXd::Zero(n, n);
  damping_ = Eigen::MatrixXd::Zero(n, n);
  at_wheels_ = Eigen::MatrixXd::Zero(n, 2);
  at_boxes_ = Eigen::MatrixXd::Zero(n, 2);
  bogie_above_wheels_ = Eigen::MatrixXd::Zero(n, 2);
  const double zeta = damped ? w.modal_damping_ratio : 0.0;
  for (int m = 0; m < nm; ++m) {
    const double wn = modes_[m].omega_rad_s;
    mass_(m, m) = 1.0;  // mass-normalised modes
    stiffness_(m, m) = wn * wn;
    damping_(m, m) = modes_[m].rigid ? 0.0 : 2.0 * zeta * wn;
  }
  mass_(nm, nm) = s_.bogie_mass_kg;
  mass_(nm + 1, nm + 1) = s_.bogie_roll_inertia_kgm2;
  const double c1 = damped ? s_.primary_damping_ns_m : 0.0;
  diag_k_ = stiffness_.diagonal();
  diag_c_ = damping_.diagonal();
  diag_m_ = mass_.diagonal();
  suspension_ = Eigen::MatrixXd::Zero(n, 2);
  k1_ = s_.primary_stiffness_n_m;
  c1_ = c1;
  for (int j = 0; j < 2; ++j) {
    // Suspension j stretches by w(x_box) - (z_b + y_box phi_b).
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    for (int m = 0; m < nm; ++m) {
      g[m] = beam_.chain().modeState(modes_[m], box_x[j])[0];
      at_boxes_(m, j) = g[m];
      at_wheels_(m, j) = beam_.chain().modeState(modes_[m], wheel_x[j])[0];
    }
    g[nm] = -1.0;
    g[nm + 1] = -(box_x[j] - mid);
    suspension_.col(j) = g;
    stiffness_ += s_.primary_stiffness_n_m * g * g.transpose();
    damping_ += c1 * g * g.transpose();
    bogie_above_wheels_(nm, j) = 1.0;
    bogie_above_wheels_(nm + 1, j) = wheel_x[j] - mid;
  }
  fillPairProducts();
}

namespace {

// Up to this many degrees of freedom (4 elastic wheelset modes) the dynamic stiffness and its
// LU live on the stack: a frequency line then allocates nothing.
constexpr int kStackDofs = 8;
static_assert(kStackDofs == kMaxCoordinates, "the Woodbury route and the stack elimination cover the same sizes");
using StackMatrix = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kStackDofs, kStackDofs>;
using StackLoads = Eigen::Matrix<Complex, Eigen::Dynamic, 2, Eigen::ColMajor, kStackDofs, 2>;

// Z(omega) = K + i omega C - omega^2 M solved for unit forces at the wheels, projected on the
// three output sets.
template <class Matrix, class Loads>
VehicleReceptance solveModal(const Eigen::MatrixXd& k, const Eigen::MatrixXd& c, const Eigen::MatrixXd& m,
                             const Eigen::MatrixXd& at_wheels, const Eigen::MatrixXd& at_boxes,
                             const Eigen::MatrixXd& above, double omega) {
  const Eigen::Index n = k.rows();
  Matrix z(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) z(i, j) = Complex(k(i, j) - omega * omega * m(i, j), omega * c(i, j));
  const Loads x = z.partialPivLu().solve(Loads(at_wheels.cast<Complex>()));
  // The projections written out: real (n x 2) times complex (n x 2), no temporaries.
  VehicleReceptance r;
  r.wheels.setZero();
  r.axle_boxes.setZero();
  r.bogie_above_wheels.setZero();
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (Eigen::Index i = 0; i < n; ++i) {
        r.wheels(a, b) += at_wheels(i, a) * x(i, b);
        r.axle_boxes(a, b) += at_boxes(i, a) * x(i, b);
        r.bogie_above_wheels(a, b) += above(i, a) * x(i, b);
      }
  return r;
}

// |re| + |im|: LAPACK's pivot score (izamax, zgetrf), free of the hypot that |z| costs (the
// generic LU's pivot search spent a third of a frequency line in it).
inline double cabs1(const Complex& z) { return std::abs(z.real()) + std::abs(z.imag()); }

// Z(omega) x = unit forces at the wheels for the default model size: Gaussian elimination with
// partial pivoting (by cabs1) on both right-hand sides at once, then back substitution. A zero
// pivot (an undamped resonance of the free vehicle) gives non-finite values, which the
// interaction's finite-result check reports.
template <int N>
VehicleReceptance solveFixed(const Eigen::MatrixXd& k, const Eigen::MatrixXd& c, const Eigen::MatrixXd& m,
                             const Eigen::MatrixXd& at_wheels, const Eigen::MatrixXd& at_boxes,
                             const Eigen::MatrixXd& above, double omega) {
  Complex a[N][N], b[N][2];
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) a[i][j] = Complex(k(i, j) - omega * omega * m(i, j), omega * c(i, j));
    b[i][0] = at_wheels(i, 0);
    b[i][1] = at_wheels(i, 1);
  }
  for (int q = 0; q < N; ++q) {
    int p = q;
    double best = cabs1(a[q][q]);
    for (int i = q + 1; i < N; ++i)
      if (const double score = cabs1(a[i][q]); score > best) best = score, p = i;
    if (p != q) {
      for (int j = q; j < N; ++j) std::swap(a[q][j], a[p][j]);
      std::swap(b[q][0], b[p][0]);
      std::swap(b[q][1], b[p][1]);
    }
    const Complex inv_pivot = 1.0 / a[q][q];
    for (int i = q + 1; i < N; ++i) {
      const Complex l = a[i][q] * inv_pivot;
      for (int j = q + 1; j < N; ++j) a[i][j] -= l * a[q][j];
      b[i][0] -= l * b[q][0];
      b[i][1] -= l * b[q][1];
    }
  }
  for (int q = N - 1; q >= 0; --q)
    for (int col = 0; col < 2; ++col) {
      Complex sum = b[q][col];
      for (int j = q + 1; j < N; ++j) sum -= a[q][j] * b[j][col];
      b[q][col] = sum / a[q][q];
    }
  VehicleReceptance r;
  r.wheels.setZero();
  r.axle_boxes.setZero();
  r.bogie_above_wheels.setZero();
  for (int u = 0; u < 2; ++u)
    for (int v = 0; v < 2; ++v)
      for (int i = 0; i < N; ++i) {
        r.wheels(u, v) += at_wheels(i, u) * b[i][v];
        r.axle_boxes(u, v) += at_boxes(i, u) * b[i][v];
        r.bogie_above_wheels(u, v) += above(i, u) * b[i][v];
      }
  return r;
}


}  // namespace

// Z = D + s G G^T with D = diag(k - omega^2 m + i omega c) and s = k_1 + i omega c_1, so that
// (Woodbury) Z^-1 = E - E G T G^T E with E = D^-1 and T = (I/s + G^T E G)^-1 (2 x 2), and each
// projection P^T Z^-1 W (W the unit forces at the wheels) is P^T E W - (P^T E G) T (G^T E W):
// sums over the coordinates and 2 x 2 algebra, no elimination. False when a d_i is too small
// (kWoodburyMinDiagonal). kAll: the axle boxes and the bogie too. (receptance() takes the wheels
// block from wheelReceptanceLines, which every wheels-only result goes through.)

void VerticalVehicle::fillPairProducts() {
  const Eigen::Index n = diag_k_.size();
  const Eigen::MatrixXd &g = suspension_, &w = at_wheels_, &b = at_boxes_, &a = bogie_above_wheels_;
  pair_products_.resize(n, kAllPairs);
  for (Eigen::Index i = 0; i < n; ++i) {
    auto row = pair_products_.row(i);
    row[kG0G0] = g(i, 0) * g(i, 0), row[kG0G1] = g(i, 0) * g(i, 1), row[kG1G1] = g(i, 1) * g(i, 1);
    row[kG0W0] = g(i, 0) * w(i, 0), row[kG0W1] = g(i, 0) * w(i, 1), row[kG1W0] = g(i, 1) * w(i, 0), row[kG1W1] = g(i, 1) * w(i, 1);
    row[kW0W0] = w(i, 0) * w(i, 0), row[kW0W1] = w(i, 0) * w(i, 1), row[kW1W1] = w(i, 1) * w(i, 1);
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q) {
        row[kB0W0 + 2 * p + q] = b(i, p) * w(i, q);
        row[kB0G0 + 2 * p + q] = b(i, p) * g(i, q);
        row[kA0W0 + 2 * p + q] = a(i, p) * w(i, q);
        row[kA0G0 + 2 * p + q] = a(i, p) * g(i, q);
      }
  }
}

// Z = D + s G G^T with D = diag(k - omega^2 m + i omega c) and s = k_1 + i omega c_1, so that
// (Woodbury) Z^-1 = E - E G T G^T E with E = D^-1 and T = (I/s + G^T E G)^-1 (2 x 2), and each
// projection P^T Z^-1 W (W the unit forces at the wheels) is P^T E W - (P^T E G) T (G^T E W):
// sums over the coordinates and 2 x 2 algebra, no elimination. False when a d_i is too small
// (kWoodburyMinDiagonal). Here the axle-box and bogie blocks; the wheels block comes from
// wheelReceptanceLines, which every wheels block goes through.
bool VerticalVehicle::woodburyBoxesAndBogie(double omega, VehicleReceptance& r) const {
  constexpr int kPairs = kAllPairs;
  const int n = static_cast<int>(diag_k_.size());
  const double w2 = omega * omega;
  double s_re[kPairs] = {}, s_im[kPairs] = {};
  for (int i = 0; i < n; ++i) {
    const double d_re = diag_k_[i] - w2 * diag_m_[i], d_im = omega * diag_c_[i];
    if (std::abs(d_re) + std::abs(d_im) < kWoodburyMinDiagonal * (diag_k_[i] + w2 * diag_m_[i])) return false;
    const double inv_norm = 1.0 / (d_re * d_re + d_im * d_im);
    const double e_re = d_re * inv_norm, e_im = -d_im * inv_norm;  // e_i = 1 / d_i
    const double* row = pair_products_.row(i).data();
    for (int p = 0; p < kPairs; ++p) {
      s_re[p] += row[p] * e_re;
      s_im[p] += row[p] * e_im;
    }
  }
  auto sum = [&](int p) { return Complex(s_re[p], s_im[p]); };
  const Complex inv_s = 1.0 / Complex(k1_, omega * c1_);
  // T = (I/s + G^T E G)^-1 by its 2 x 2 closed form, then T (G^T E W).
  const Complex t00 = sum(kG0G0) + inv_s, t01 = sum(kG0G1), t11 = sum(kG1G1) + inv_s;
  const Complex inv_det = 1.0 / (t00 * t11 - t01 * t01);
  const Complex gw00 = sum(kG0W0), gw01 = sum(kG0W1), gw10 = sum(kG1W0), gw11 = sum(kG1W1);
  const Complex tg00 = (t11 * gw00 - t01 * gw10) * inv_det, tg01 = (t11 * gw01 - t01 * gw11) * inv_det;
  const Complex tg10 = (t00 * gw10 - t01 * gw00) * inv_det, tg11 = (t00 * gw11 - t01 * gw01) * inv_det;
  auto projected = [&](int pw, int pg, Eigen::Matrix2cd& out) {  // P^T E W - (P^T E G) T (G^T E W)
    for (int a = 0; a < 2; ++a) {
      const Complex pg0 = sum(pg + 2 * a), pg1 = sum(pg + 2 * a + 1);
      out(a, 0) = sum(pw + 2 * a) - (pg0 * tg00 + pg1 * tg10);
      out(a, 1) = sum(pw + 2 * a + 1) - (pg0 * tg01 + pg1 * tg11);
    }
  };
  projected(kB0W0, kB0G0, r.axle_boxes);
  projected(kA0W0, kA0G0, r.bogie_above_wheels);
  return true;
}

Eigen::Matrix2cd VerticalVehicle::wheelReceptance(double omega) const {
  Eigen::Matrix2cd r;
  wheelReceptanceLines(&omega, 1, &r);
  return r;
}

VehicleReceptance VerticalVehicle::receptance(double omega) const {
  // The wheels block by the lines kernel: the same bits as the contact-force-only route.
  return receptance(omega, wheelReceptance(omega));
}

VehicleReceptance VerticalVehicle::receptance(double omega, const Eigen::Matrix2cd& wheels) const {
  VehicleReceptance r;
  // (Where the Woodbury route fails, wheelReceptanceLines has taken the elimination too.)
  if (diag_k_.size() > kStackDofs || !woodburyBoxesAndBogie(omega, r)) return receptanceByElimination(omega);
  r.wheels = wheels;
  return r;
}

VehicleReceptance VerticalVehicle::receptanceByElimination(double omega) const {
  // The default model (2 rigid + 2 elastic wheelset modes, bogie bounce and roll): fixed size,
  // so that the elimination's loops unroll.
  constexpr int kDefaultDofs = 6;
  if (stiffness_.rows() == kDefaultDofs)
    return solveFixed<kDefaultDofs>(stiffness_, damping_, mass_, at_wheels_, at_boxes_, bogie_above_wheels_, omega);
  if (stiffness_.rows() <= kStackDofs)
    return solveModal<StackMatrix, StackLoads>(stiffness_, damping_, mass_, at_wheels_, at_boxes_,
                                               bogie_above_wheels_, omega);
  return solveModal<Eigen::MatrixXcd, Eigen::MatrixX2cd>(stiffness_, damping_, mass_, at_wheels_, at_boxes_,
                                                         bogie_above_wheels_, omega);
}

VehicleReceptance VerticalVehicle::exactReceptance(double omega) const {
  const auto& chain = beam_.chain();
  const double eta = damped_ ? 2.0 * w_.modal_damping_ratio : 0.0;
  const int nc = chain.dofCount(), n = nc + 2;
  Eigen::MatrixXcd z = Eigen::MatrixXcd::Zero(n, n);
  z.topLeftCorner(nc, nc) = chain.dynamicStiffness<Complex>(omega, Complex(1.0, eta));
  const double mid = 0.5 * w_.axle_length_m;
  const Complex k1(s_.primary_stiffness_n_m, omega * (damped_ ? s_.primary_damping_ns_m : 0.0));
  int box_dof[2];
  for (int j = 0; j < 2; ++j) {
    const double x = mid + (j == 0 ? -1.0 : 1.0) * w_.axle_box_half_spacing_m;
    box_dof[j] = chain.nodeAt(x) * ContinuumChain<BendingField>::kDof;
    Eigen::VectorXcd g = Eigen::VectorXcd::Zero(n);
    g[box_dof[j]] = 1.0;
    g[nc] = -1.0;
    g[nc + 1] = -(x - mid);
    z += k1 * g * g.transpose();
  }
  z(nc, nc) -= omega * omega * s_.bogie_mass_kg;
  z(nc + 1, nc + 1) -= omega * omega * s_.bogie_roll_inertia_kgm2;
  const int wheel_dof[2] = {chain.nodeAt(w_.wheel1Position()) * 2, chain.nodeAt(w_.wheel2Position()) * 2};
  Eigen::MatrixXcd f = Eigen::MatrixXcd::Zero(n, 2);
  f(wheel_dof[0], 0) = 1.0;
  f(wheel_dof[1], 1) = 1.0;
  const Eigen::MatrixXcd x = z.partialPivLu().solve(f);
  VehicleReceptance r;
  for (int j = 0; j < 2; ++j)
    for (int c = 0; c < 2; ++c) {
      r.wheels(j, c) = x(wheel_dof[j], c);
      r.axle_boxes(j, c) = x(box_dof[j], c);
      r.bogie_above_wheels(j, c) = x(nc, c) + ((j == 0 ? w_.wheel1Position() : w_.wheel2Position()) - mid) * x(nc + 1, c);
    }
  return r;
}

double VerticalVehicle::bogieBounceHz() const {
  return std::sqrt(2.0 * s_.primary_stiffness_n_m / s_.bogie_mass_kg) / (2 * pi);
}
double VerticalVehicle::bogieRollHz() const {
  const double arm = w_.axle_box_half_spacing_m;
  return std::sqrt(2.0 * s_.primary_stiffness_n_m * arm * arm / s_.bogie_roll_inertia_kgm2) / (2 * pi);
}
double VerticalVehicle::wheelsetMass() const {
  return w_.axleMassPerLength() * w_.axle_length_m + 2 * w_.wheelMass() + w_.crown_mass_kg + 2 * w_.axle_box_mass_kg;
}

}  // namespace wheelset
