// Elastic wave in a laterally confined bar (validation case 1,
// ../shared/reference/validation-cases.md): a steel bar of length L moving at
// v0 onto a fixed end carries the stress rho c_p v0 behind a front that runs
// at c_p = sqrt((lambda + 2G)/rho); the front stops the material at z when
// it passes at t = z/c_p, and reaches the free end at t = L/c_p, where the
// end velocity reverses from -v0 to +v0.  Checks (2 %): the mean plateau
// stress at mid-length, the time at which the nodes of the mid-length plane
// have lost half their velocity (L/2c_p), and the time at which the free end
// velocity crosses zero (L/c_p).  The mesh (0.5 mm) is fine enough that the
// dispersive smearing of the undamped front (an Airy-type front of width
// (h^2 z)^{1/3}) shifts these times by less than 2 %.  The case itself is
// Verification::elastic_wave (source/verification/cases.cc), which
// shatter-validate also runs at other resolutions (doc/validation.md).
#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  check(Verification::elastic_wave(Verification::Settings()));
  deallog << "OK" << std::endl;
}
