// Probes report the point they follow and a true t = 0 row.  A steel block
// in free flight (no gravity, no contact) at v0 = (3, -2, 5) m/s, spinning
// nowhere and unstressed: every point moves rigidly, so the centroid of
// the probe's element is c0 + v0 t exactly (reference: rigid translation;
// tolerance 1e-9 m) and its velocity is v0 (1e-9 m/s).  Checked:
//  - the first row of probes.csv is at t = 0, step 0, with the element's
//    centroid at t = 0 (summary.json's "centroid"), the initial velocity
//    and zero stress;
//  - every row's x, y, z is the element's centroid c0 + v0 t;
//  - the element is the one holding the requested point, whose centroid
//    lies within one element size of it.
#include <shatter/time/simulator.h>

#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

int
main()
{
  initlog();
  const AllParameters params = test_scene("probes.prm");
  Time::Simulator     sim(params, quiet_run());
  sim.setup();
  sim.run();
  const auto  &probe = sim.writer().probes().at(0);
  const double v0[3] = {3, -2, 5};

  double d = 0;
  for (unsigned int k = 0; k < 3; ++k)
    d += (probe.centroid[k] - probe.point[k]) *
         (probe.centroid[k] - probe.point[k]);
  check_below("distance of the followed centroid from the requested point [m] "
              "(one element size)",
              std::sqrt(d),
              0.0025);

  std::ifstream in("out/probes.csv");
  std::string   line;
  std::getline(in, line);
  unsigned int rows  = 0;
  double       max_x = 0, max_v = 0, first_t = -1, first_stress = 0;
  unsigned int first_step = 1;
  while (std::getline(in, line))
    {
      std::vector<double> f;
      std::stringstream   s(line);
      std::string         cell;
      while (std::getline(s, cell, ','))
        f.push_back(std::stod(cell));
      // time, step, probe, element, x, y, z, vx, vy, vz, sxx..syz
      if (rows == 0)
        {
          first_t    = f[0];
          first_step = static_cast<unsigned int>(f[1]);
          for (unsigned int k = 10; k < 16; ++k)
            first_stress = std::max(first_stress, std::abs(f[k]));
        }
      AssertThrow(static_cast<unsigned int>(f[3]) == probe.element,
                  ExcMessage("a row names another element"));
      for (unsigned int k = 0; k < 3; ++k)
        {
          max_x =
            std::max(max_x,
                     std::abs(f[4 + k] - (probe.centroid[k] + v0[k] * f[0])));
          max_v = std::max(max_v, std::abs(f[7 + k] - v0[k]));
        }
      ++rows;
    }
  deallog << "rows: " << (rows > 10 ? "more than 10" : "TOO FEW") << std::endl;
  AssertThrow(rows > 10, ExcMessage("too few probe rows"));
  deallog << "first row at t = 0, step 0: "
          << (first_t == 0 && first_step == 0 ? "yes" : "NO") << std::endl;
  AssertThrow(first_t == 0 && first_step == 0, ExcMessage("no t = 0 row"));
  check_below("stress in the first row [Pa]", first_stress, 1e-6);
  check_below("max |x - (c0 + v0 t)| over the rows [m]", max_x, 1e-9);
  check_below("max |v - v0| over the rows [m/s]", max_v, 1e-9);
  deallog << "OK" << std::endl;
}
