// Hertz impact of a glass sphere (validation case 2, Chung & Ooi 2011:
// R = 10 mm, E = 48 GPa, nu = 0.2, rho = 2800, v = 10 m/s), meshed by CGAL
// with elements graded towards the contact point, all with the default
// contact settings (Penalty scale = auto: 1 segment, 0.1 soft):
//  (a) on a rigid plane: contact time and peak force within 5 % of Hertz
//      with E* = E/(1 - nu^2);
//  (a') the same with the soft penalty (LS-DYNA SOFT=1);
//  (b) on a thick free block of the same glass: Hertz with the combined
//      modulus E* = E/(2 (1 - nu^2)) and the reduced mass of the two bodies;
//  (c) two such spheres head-on at -+10 m/s (mirror-image meshes, node
//      facing node: the case that gained 18 % of the impact energy before
//      the contact stiffness was latched, issue 23): contact time within
//      5 % of two-sphere Hertz (R* = R/2, relative speed 20 m/s), peak
//      force within 10 %, restitution at most 1 (+1e-4), the energy the
//      contact ever gave back beyond what it took below 0.1 % of the
//      impact energy.
//  (d) on a kinematic rigid wall (Enforcement = kinematic, issue 23):
//      contact time and peak force within 5 % of Hertz as (a) on a mesh
//      0.6 times the size (it converges at first order), and the
//      impulse of the wall force the run reports equals the ball's
//      momentum change (the internal forces cancel) to 1e-9.
// Both: the total energy error (contact energy included) below 1 %, and in
// (b) the contact forces on the two bodies cancel (momentum exact).  The
// cases are Verification::hertz (doc/validation.md has their study).
#include <algorithm>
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
  for (const std::string variant : {"plane", "soft", "block", "spheres"})
    check(Verification::hertz(Verification::Settings(), variant));
  // Without a penalty's compliance the faceted sphere's own stiffness
  // shows: the contact time converges at first order in h (doc/validation.md:
  // -11, -6.8, -4.8 % at the size factors 2, 1, 0.71); the test runs 0.6.
  Verification::Settings fine;
  fine.size_factor = 0.6;
  check(Verification::hertz(fine, "wall"));
  {
    // The same run's csv files (doc/user-guide.md): the impulse of the
    // wall's rows of contact_forces.csv, trapezoidal over the history rows,
    // is the ball's momentum change between the first and the last row of
    // bodies.csv, within 2 % (the sampling of the force every 10 steps).
    std::ifstream forces("out_wall/contact_forces.csv"),
      bodies("out_wall/bodies.csv");
    std::string  line;
    double       impulse = 0, t_old = -1, f_old = 0;
    unsigned int rows = 0;
    std::getline(forces, line);
    while (std::getline(forces, line))
      {
        AssertThrow(line.find("\"plane ground / ball\"") != std::string::npos,
                    ExcMessage(
                      "contact_forces.csv: an interface other than the wall: " +
                      line));
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream in(line);
        double             t, step, fx, fy, fz;
        std::string        a, b, c, d;
        in >> t >> step >> a >> b >> c >> d >> fx >> fy >> fz;
        if (t_old >= 0)
          impulse += 0.5 * (f_old + fz) * (t - t_old);
        t_old = t;
        f_old = fz;
        ++rows;
      }
    std::vector<double> pz;
    std::getline(bodies, line);
    while (std::getline(bodies, line))
      {
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream in(line);
        double             t, step, m, px, py, p;
        std::string        name;
        in >> t >> step >> name >> m >> px >> py >> p;
        pz.push_back(p);
      }
    AssertThrow(rows > 10 && pz.size() > 2,
                ExcMessage("contact_forces.csv or bodies.csv is empty"));
    deallog << "contact_forces.csv: "
            << (rows > 100 ? "more than 100" : "fewer than 100")
            << " rows of the wall" << std::endl;
    check_relative(
      "wall impulse from contact_forces.csv / momentum change from bodies.csv",
      impulse,
      pz.back() - pz.front(),
      0.02);
  }
  deallog << "OK" << std::endl;
}
