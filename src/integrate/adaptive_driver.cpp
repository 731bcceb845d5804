#include "integrate/adaptive_driver.h"

#include <sstream>

namespace uamc {

std::string step_underflow_reason(double t, double h, double min_step, double err) {
  std::ostringstream os;
  os << "step_size_underflow at t = " << t << " s: the error control asks for a step of " << h
     << " s < physics.min_step = " << min_step << " s (error norm " << err << " of the last attempt)";
  return os.str();
}

}  // namespace uamc
