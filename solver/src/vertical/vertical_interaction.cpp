#include "wheelset/vertical/vertical_interaction.hpp"

#include <algorithm>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

using std::numbers::pi;

std::string_view toString(VerticalOutput o) {
  switch (o) {
    case VerticalOutput::kContactForce: return "contact_force";
    case VerticalOutput::kRailDisplacement: return "rail_displacement";
    case VerticalOutput::kWheelDisplacement: return "wheel_displacement";
    case VerticalOutput::kBogieAboveWheels: return "bogie_displacement";
    case VerticalOutput::kAxleBoxAcceleration: return "axle_box_acceleration";
  }
  return "?";
}

std::string_view unitOf(VerticalOutput o) {
  switch (o) {
    case VerticalOutput::kContactForce: return "N";
    case VerticalOutput::kAxleBoxAcceleration: return "m/s^2";
    default: return "m";
  }
}

namespace {

TrackParameters undampedIfAsked(TrackParameters t, bool damped) {
  t.validate();
  if (!damped) {
    t.pad_loss_factor = t.ballast_loss_factor = 0.0;
    t.pad_damping_ns_m2 = t.ballast_damping_ns_m2 = 0.0;
  }
  return t;
}

}  // namespace

VerticalInteraction::VerticalInteraction(const WheelsetParameters& w, const SuspensionParameters& s,
                                         const ContactParameters& c, const TrackParameters& t, VerticalOptions o)
    : contact_params_(c),
      track_(undampedIfAsked(t, o.damped)),
      rail_(track_),
      options_(o),
      vehicle_(w, s, o.elastic_modes, o.damped),
      contact_(wheelRailContact(c, w.wheelRadius(), w.material, c.static_wheel_load_n)) {}

VerticalInteraction VerticalInteraction::reference(PadPreset pads, VerticalOptions o) {
  const ParameterTable& t = ParameterTable::reference();
  return VerticalInteraction(WheelsetParameters::fromTable(t), SuspensionParameters::fromTable(t),
                             ContactParameters::fromTable(t),
                             TrackParameters::fromTable(t, pads, TrackDamping::kHysteretic), o);
}

namespace {

// dQ = (A_w + (1/k_H + alpha) I)^-1: the contact force per unit roughness, N/m.
Eigen::Matrix2cd contactTransfer(const Eigen::Matrix2cd& wheels, Complex alpha, double k_h, double omega) {
  const Eigen::Matrix2cd system = wheels + (1.0 / k_h + alpha) * Eigen::Matrix2cd::Identity();
  const Eigen::Matrix2cd dq = system.inverse();
  // The message (with its allocation) only on failure: this runs once per frequency line.
  if (!dq.allFinite())
    requireFiniteResult("contact force FRF", dq.cwiseAbs().sum(), "at " + formatValue(omega / (2 * pi)) + " Hz");
  return dq;
}

void requireLineFrequency(double omega) {
  if (!(omega > 0) || !std::isfinite(omega)) {  // checked without building a message on the passing path
    requireFinite("omega", omega);
    require(omega > 0, "omega", omega, "omega > 0 (the free vehicle has rigid modes)");
  }
}

}  // namespace

VerticalFrfPoint VerticalInteraction::frf(double omega) const {
  requireLineFrequency(omega);
  return frf(omega, rail_(omega));
}

VerticalFrfPoint VerticalInteraction::frf(double omega, Complex alpha) const {
  requireLineFrequency(omega);
  return frfWith(omega, alpha, vehicle_.receptance(omega));
}

VerticalFrfPoint VerticalInteraction::frfWith(double omega, Complex alpha, const VehicleReceptance& v) const {
  const Eigen::Matrix2cd dq = contactTransfer(v.wheels, alpha, contact_.stiffness_n_m, omega);
  VerticalFrfPoint p;
  p.by_output[static_cast<int>(VerticalOutput::kContactForce)] = dq;
  p.by_output[static_cast<int>(VerticalOutput::kRailDisplacement)] = alpha * dq;
  p.by_output[static_cast<int>(VerticalOutput::kWheelDisplacement)] = -v.wheels * dq;
  p.by_output[static_cast<int>(VerticalOutput::kBogieAboveWheels)] = -v.bogie_above_wheels * dq;
  p.by_output[static_cast<int>(VerticalOutput::kAxleBoxAcceleration)] = (omega * omega) * v.axle_boxes * dq;
  return p;
}

void VerticalInteraction::railReceptance(const double* omega, std::size_t n, Complex* out) const {
  rail_(omega, n, out);
}

std::vector<VerticalFrfPoint> VerticalInteraction::frf(const FrequencyGrid& grid) const {
  // Rail and wheel receptances of every line at once; the values of frf(omega) line by line.
  const std::size_t n = grid.size();
  std::vector<double> omega(n);
  for (std::size_t i = 0; i < n; ++i) omega[i] = 2 * pi * grid[i];
  std::vector<Complex> alpha(n);
  rail_(omega.data(), n, alpha.data());
  return frf(omega.data(), alpha.data(), n);
}

std::vector<VerticalFrfPoint> VerticalInteraction::frf(const double* omega, const Complex* alpha, std::size_t n) const {
  VerticalWorkspace ws;
  return frf(omega, alpha, n, ws);
}

std::vector<VerticalFrfPoint> VerticalInteraction::frf(const double* omega, const Complex* alpha, std::size_t n,
                                                       VerticalWorkspace& ws) const {
  for (std::size_t i = 0; i < n; ++i) requireLineFrequency(omega[i]);
  std::vector<Eigen::Matrix2cd>& wheels = ws.wheel_receptance;
  wheels.resize(n);
  vehicle_.wheelReceptanceLines(omega, n, wheels.data());
  std::vector<VerticalFrfPoint> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(frfWith(omega[i], alpha[i], vehicle_.receptance(omega[i], wheels[i])));
  return out;
}

std::string VerticalInteraction::description() const {
  return std::string("vertical wheelset-bogie-track, moving irregularity; track damping ") +
         std::string(toString(track_.damping)) + (options_.damped ? "" : " (all damping off)") + "; wheelset " +
         std::to_string(options_.elastic_modes) + " elastic + 2 rigid modes; k_H = " +
         std::to_string(contact_.stiffness_n_m) + " N/m";
}

double VerticalSpectra::rms(VerticalOutput o, int wheel) const {
  double sum = 0.0;
  for (const Complex& x : at(o, wheel)) sum += std::norm(x);
  return std::sqrt(0.5 * sum);
}

RoughnessPhasors roughnessPhasors(const RoughnessLines& r, const RailPhases& ph) {
  const std::size_t n = r.frequency_hz.size();
  require(n > 0, "roughness.lines", 0.0, "at least one roughness line");
  require(r.amplitude_m.size() == n && ph.rail1_rad.size() == n && ph.rail2_rad.size() == n, "roughness.phases",
          static_cast<double>(ph.rail1_rad.size()), "one phase per line and rail");
  RoughnessPhasors p;
  p.frequency_hz = r.frequency_hz;
  p.provenance = r.provenance;
  p.rail1.resize(n);
  p.rail2.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.rail1[i] = std::polar(r.amplitude_m[i], ph.rail1_rad[i]);
    p.rail2[i] = std::polar(r.amplitude_m[i], ph.rail2_rad[i]);
  }
  return p;
}

VerticalSpectra responseSpectra(const VerticalInteraction& model, const RoughnessLines& r, const RailPhases& ph) {
  return responseSpectra(model, roughnessPhasors(r, ph));
}

VerticalSpectra responseSpectra(const VerticalInteraction& model, const RoughnessPhasors& r, bool contact_only) {
  VerticalWorkspace ws;
  return responseSpectra(model, r, contact_only, ws);
}

VerticalSpectra responseSpectra(const VerticalInteraction& model, const RoughnessPhasors& r, bool contact_only,
                                VerticalWorkspace& ws) {
  const std::size_t n = r.frequency_hz.size();
  require(n > 0 && r.rail1.size() == n && r.rail2.size() == n, "roughness.lines", static_cast<double>(n),
          "at least one line, with a phasor per line and rail");
  VerticalSpectra s;
  s.description = model.description() + "; roughness: " + r.provenance;
  s.frequency_hz = r.frequency_hz;
  // The caller's scratch: a design loop calls this thousands of times, and fresh buffers of this
  // size make the allocator return and fault in their pages every call.
  std::vector<double>& omega = ws.omega_rad_s;
  std::vector<Complex>& alpha = ws.rail_receptance;
  omega.resize(n);
  alpha.resize(n);
  for (std::size_t i = 0; i < n; ++i) omega[i] = 2 * pi * r.frequency_hz[i];
  for (std::size_t i = 0; i < n; ++i) requireLineFrequency(omega[i]);  // before the rail's own check
  model.railReceptance(omega.data(), n, alpha.data());
  if (contact_only) {
    auto& q = s.lines[static_cast<int>(VerticalOutput::kContactForce)];
    q[0].resize(n);
    q[1].resize(n);
    // The vehicle's wheel receptance of every line at once (the values frf(omega) uses).
    std::vector<Eigen::Matrix2cd>& wheels = ws.wheel_receptance;
    wheels.resize(n);
    model.vehicle().wheelReceptanceLines(omega.data(), n, wheels.data());
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Matrix2cd dq = contactTransfer(wheels[i], alpha[i], model.contact().stiffness_n_m, omega[i]);
      const Eigen::Vector2cd x = dq * Eigen::Vector2cd(r.rail1[i], r.rail2[i]);
      q[0][i] = x[0];
      q[1][i] = x[1];
    }
    return s;
  }
  for (auto& out : s.lines)
    for (auto& wheel : out) wheel.resize(n);
  const std::vector<VerticalFrfPoint> points = model.frf(omega.data(), alpha.data(), n, ws);
  for (std::size_t i = 0; i < n; ++i) {
    const VerticalFrfPoint& p = points[i];
    const Eigen::Vector2cd rough(r.rail1[i], r.rail2[i]);
    for (std::size_t o = 0; o < kVerticalOutputs.size(); ++o) {
      const Eigen::Vector2cd x = p.by_output[o] * rough;
      s.lines[o][0][i] = x[0];
      s.lines[o][1][i] = x[1];
    }
  }
  return s;
}

ContactForceSeries contactForceSeries(const VerticalSpectra& s, double q0, const TimeGrid& grid) {
  requirePositive("static_wheel_load", q0);
  const std::vector<double> zero(s.frequency_hz.size(), 0.0);
  ContactForceSeries out;
  out.grid = grid;
  out.wheel1_n = synthesise(s.frequency_hz, s.at(VerticalOutput::kContactForce, 0), zero, q0, grid);
  out.wheel2_n = synthesise(s.frequency_hz, s.at(VerticalOutput::kContactForce, 1), zero, q0, grid);
  out.loss = {contactLoss(out.wheel1_n), contactLoss(out.wheel2_n)};
  return out;
}

ContactLoss contactLoss(const std::vector<double>& q) {
  require(!q.empty(), "contact_loss.samples", 0.0, "at least one load sample");
  ContactLoss l;
  l.min_load_n = *std::min_element(q.begin(), q.end());
  const auto lost = std::count_if(q.begin(), q.end(), [](double x) { return x <= 0.0; });
  l.fraction = static_cast<double>(lost) / static_cast<double>(q.size());
  return l;
}

double gaussianContactLossFraction(double q0, double sigma) {
  requirePositive("static_wheel_load", q0);
  requireNonNegative("contact_force_rms", sigma);
  if (sigma == 0.0) return 0.0;
  return 0.5 * std::erfc(q0 / (sigma * std::sqrt(2.0)));
}

}  // namespace wheelset
