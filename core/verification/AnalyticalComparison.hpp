#pragma once
// One quantity a verification case compares with its closed form, and the error reported for it.
#include <cmath>

namespace liqdem::verification {

// error = |measured - closed_form| / |closed_form|; where the closed form is 0 the measured value
// is already a normalised deviation that should vanish (a drift, a residual) and is the error.
struct AnalyticalComparison {
  double measured = 0;
  double closed_form = 0;
  double error() const {
    return closed_form != 0 ? std::abs(measured - closed_form) / std::abs(closed_form) : std::abs(measured);
  }
};

}  // namespace liqdem::verification
