#pragma once
// Internal to the vehicle's Woodbury receptance (vertical_vehicle.cpp, vehicle_wheel_lines.cpp):
// the columns of VerticalVehicle::pair_products_ and the fallback threshold.

namespace wheelset::woodbury_terms {

// The Woodbury route is taken while every diagonal entry |d_i| >= this x (k_i + omega^2 m_i): its
// round-off grows like the largest 1/|d_i|, so an undamped wheelset mode within 0.1 % of the line
// (the only way d_i nears 0: the damped ones keep |d_i| >= 2 zeta k_i) goes to the elimination,
// and the error stays near 1e3 x machine precision at worst.
constexpr double kWoodburyMinDiagonal = 1e-3;

// Columns of pair_products_: the sums S_pq = sum_i p_i q_i e_i, by pair.
enum Pair {
  kG0G0, kG0G1, kG1G1,         // G^T E G (symmetric)
  kG0W0, kG0W1, kG1W0, kG1W1,  // G^T E W
  kW0W0, kW0W1, kW1W1,         // W^T E W (symmetric)
  kWheelPairs,
  kB0W0 = kWheelPairs, kB0W1, kB1W0, kB1W1, kB0G0, kB0G1, kB1G0, kB1G1,  // axle boxes B
  kA0W0, kA0W1, kA1W0, kA1W1, kA0G0, kA0G1, kA1G0, kA1G1,                // bogie above the wheels A
  kAllPairs
};

// Up to this many modal coordinates the Woodbury route runs (on the stack); above, elimination.
inline constexpr int kMaxCoordinates = 8;

}  // namespace wheelset::woodbury_terms
