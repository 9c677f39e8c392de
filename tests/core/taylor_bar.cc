// Taylor bar impact (validation case 4,
// ../shared/reference/validation-cases.md): 42CrMo4 steel, length 32.4 mm,
// radius 3.2 mm, 287 m/s onto a frictionless rigid wall (a roller condition on
// the impact face), 80 us, Johnson-Cook plasticity with adiabatic heating
// (Taylor-Quinney 0.9), averaged nodal pressure tetrahedra.  References (DynELA
// / Abaqus, 3D): final length 26.52 / 26.55 mm, impact-face diameter 11.18
// / 11.22 mm, maximum plastic strain 1.84, maximum temperature 597 C.
// Tolerances (the issue's): length 1.5 %, diameter 3 %, plastic strain 10 %;
// temperature rise 5 %.  A coarse mesh (about 10 000 tetrahedra) keeps the test
// short; doc/validation.md has the mesh study (Verification::taylor_bar at
// other resolutions).
#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  check(Verification::taylor_bar(Verification::Settings()));
  deallog << "OK" << std::endl;
}
