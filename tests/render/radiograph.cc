// The flash radiograph (Render/Radiograph, issue 34 item 4) against a body
// whose areal density is known: a cube of side L = 10 mm of density rho =
// 2700 kg/m^3 as a lattice of 20^3 point masses (each of its cell's
// volume, footprint the cell size), seen along y.  Exact: the total of
// rho_A times the pixel area is the cube's mass (the footprints share it
// by overlap), to 1e-12; in the cube's middle rho_A = rho L, within 2 %
// (the lattice and the blur); outside it 0.  And a direction along 'up'
// is refused with a message that names the entries.

#include <cmath>

#include "../tests.h"

#include "renderer.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const double        L = 0.01, rho = 2700;
  const unsigned int  n = 20;
  const double        a = L / n;
  std::vector<double> x, m, s;
  for (unsigned int k = 0; k < n; ++k)
    for (unsigned int j = 0; j < n; ++j)
      for (unsigned int i = 0; i < n; ++i)
        {
          x.insert(x.end(),
                   {(i + 0.5) * a - L / 2,
                    (j + 0.5) * a - L / 2,
                    (k + 0.5) * a - L / 2});
          m.push_back(rho * a * a * a);
          s.push_back(a);
        }
  const Render::Radiograph r = Render::radiograph(
    x, m, s, {{0, 1, 0}}, {{0, 0, 1}}, {{0, 0, 0}}, 0.01, 200, 100);
  double total = 0;
  for (const double d : r.density)
    total += d * r.pixel * r.pixel;
  check_relative("total areal mass = the cube's mass [kg]",
                 total,
                 rho * L * L * L,
                 1e-12);
  // The middle pixel (the image spans 2 x 0.01 m tall, 200 x 100 pixels).
  const double middle = r.density[std::size_t(50) * 200 + 100];
  check_relative("rho_A in the middle = rho L [kg/m^2]", middle, rho * L, 0.02);
  check_below("rho_A 2 mm outside the cube [kg/m^2]",
              r.density[std::size_t(50) * 200 + 100 + 35],
              1e-12);
  bool refused = false;
  try
    {
      Render::radiograph(
        x, m, s, {{0, 0, 1}}, {{0, 0, 2}}, {{0, 0, 0}}, 0.01, 20, 10);
    }
  catch (const std::exception &e)
    {
      refused =
        std::string(e.what()).find("Radiograph up") != std::string::npos;
    }
  check_below("a direction along 'up' is refused naming the entry (0: yes)",
              refused ? 0 : 1,
              0.5);
}
