#pragma once
// The complex scalar of every frequency-domain quantity (receptances, force phasors).

#include <complex>

namespace wheelset {

using Complex = std::complex<double>;

}  // namespace wheelset
