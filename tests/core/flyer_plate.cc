// Symmetric flyer-plate impact, copper at 1000 m/s (validation case 3,
// ../shared/reference/validation-cases.md): by symmetry, a strength-free
// copper bar in uniaxial strain moving at v/2 = 500 m/s onto a fixed wall.
// The linear U_s-u_p Hugoniot gives u_p = 500 m/s, U_s = c0 + s u_p =
// 4684.5 m/s (relative to the unshocked material, i.e. in the reference
// coordinate), P = rho0 U_s u_p = 20.92 GPa.  Checks within 2 %: the
// plateau pressure behind the shock and the shock speed between two
// stations (arrival of half the plateau pressure); energy error below 1 %.
// The case is Verification::flyer_plate (doc/validation.md has its study).
#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  check(Verification::flyer_plate(Verification::Settings()));
  deallog << "OK" << std::endl;
}
