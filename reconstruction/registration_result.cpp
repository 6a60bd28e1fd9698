#include "reconstruction/registration_result.h"

namespace twin {

std::vector<RegistrationScale> coarseToFineSchedule(double factor) {
  return {{0.04 * factor, 0.04 * factor, 50}, {0.02 * factor, 0.02 * factor, 30}, {0.01 * factor, 0.01 * factor, 14}};
}

}  // namespace twin
