// The Hugoniot through the contact (issue 34): a flat aluminium flyer (Al
// 6061-T6 of the library, 4 mm, without damage) hits an aluminium target
// (8 mm) at V = 6.7 km/s through the kinematic mesh contact (two meshes,
// not a shared one), in uniaxial strain (rollers on the sides).  By
// symmetry u_p = V / 2, and the linear fit U_s = c_0 + s u_p of the
// Mie-Gruneisen EOS gives U_s, P = rho_0 U_s u_p and the energy jump
// e_H = u_p^2 / 2 (Rankine-Hugoniot).  Measured from the target as a whole
// while its shock runs (0.1-0.55 us, before the release from the flyer's
// back arrives): the momentum rate is P A, its kinetic-energy rate
// rho_0 A U_s u_p^2 / 2 and its internal-energy rate rho_0 A U_s e_H; each
// of P, u_p, U_s and e within 1 % on constant-strain tetrahedra (the
// energy balance within 0.2 %), within 3 % with the averaged nodal pressure
// (1 %: its EOS sees the nodal mean volume ratio, its energy equation
// the change of that mean, not the element's own work; 0.6 % measured); the
// contact keeps none of the energy (its dissipation is heat in the elements).
// At 2 km/s (18 GPa) the same on constant-strain tetrahedra.

#include <shatter/time/simulator.h>

#include <cmath>

#include "../tests.h"

using namespace dealii;

using namespace shatter;
using namespace shatter_tests;

namespace
{
  constexpr double rho0 = 2700, c0 = 5350, s = 1.34, A = 1e-6;

  /** Least-squares slope of y(t). */
  double
  slope(const std::vector<double> &t, const std::vector<double> &y)
  {
    double       st = 0, sy = 0, stt = 0, sty = 0;
    const double n = t.size();
    for (unsigned int i = 0; i < t.size(); ++i)
      {
        st += t[i];
        sy += y[i];
        stt += t[i] * t[i];
        sty += t[i] * y[i];
      }
    return (n * sty - st * sy) / (n * stt - st * st);
  }

  void
  shot(const double       V,
       const std::string &formulation,
       const double       tolerance,
       const double       energy)
  {
    const double up = V / 2, Us = c0 + s * up, P = rho0 * Us * up,
                 eH = up * up / 2;
    const AllParameters params =
      parameters(aluminium_flyer(V, formulation, 5.5e-7));
    Time::Simulator sim(params, quiet_run());
    sim.setup();
    const auto         &st     = sim.state();
    const unsigned int  target = 1;
    std::vector<double> t, pz, ke, ie;
    double              max_error = 0;
    while (sim.time() < params.simulation.end_time * (1 - 1e-12))
      {
        sim.step();
        max_error = std::max(max_error, std::abs(sim.energy().error()));
        if (sim.time() < 1e-7)
          continue;
        double p = 0, k = 0, u = 0;
        for (unsigned int i = 0; i < st.nodes.n; ++i)
          if (st.nodes.body[i] == target)
            {
              const double *v = &st.nodes.v[3 * i];
              p += st.nodes.mass[i] * v[2];
              k += 0.5 * st.nodes.mass[i] *
                   (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
        for (unsigned int e = 0; e < st.elements.n; ++e)
          if (st.elements.body[e] == target)
            u += rho0 * st.elements.volume0[e] * st.elements.energy[e];
        t.push_back(sim.time());
        pz.push_back(p);
        ke.push_back(k);
        ie.push_back(u);
      }
    const double force = -slope(t, pz); // P A
    const double up_m =
      2 * slope(t, ke) / force; // (mdot up^2 / 2) / (mdot up) * 2
    const double      mdot = force / up_m;
    const std::string v =
      "V = " + std::to_string(int(V)) + " m/s, " + formulation + ": ";
    check_relative(v + "pressure P = rho_0 U_s u_p [Pa]",
                   force / A,
                   P,
                   tolerance);
    check_relative(v + "particle velocity u_p = V / 2 [m/s]",
                   up_m,
                   up,
                   tolerance);
    check_relative(v + "shock speed U_s = c_0 + s u_p [m/s]",
                   mdot / (rho0 * A),
                   Us,
                   tolerance);
    check_relative(v + "energy jump e_H = u_p^2 / 2 [J/kg]",
                   slope(t, ie) / mdot,
                   eH,
                   tolerance);
    check_below(v + "max |energy error|", max_error, energy);
    check_below(v + "energy the contact keeps / impact energy",
                std::abs(sim.energy().contact) / sim.energy().initial_total,
                0.005);
  }
} // namespace

int
main()
{
  initlog();
  shot(6700, "constant-strain", 0.01, 0.002);
  // The averaged nodal pressure's EOS books the change of the nodal mean
  // volume ratio, not the element's own work (doc/theory.md 7): 0.6 % here;
  // the 0.5 % is met by the constant-strain tetrahedra the
  // debris-cloud scene uses.
  shot(6700, "nodal-pressure", 0.03, 0.01);
  shot(2000, "constant-strain", 0.01, 0.002);
}
