#include <shatter/particles/particle_parameters.h>

using namespace dealii;

namespace shatter
{
  namespace Particles
  {
    void
    ParticleParameters::declare_parameters(ParameterHandler &prm)
    {
      prm.enter_subsection("Particles");
      prm.declare_entry("Soft-sphere exponent",
                        "12",
                        Patterns::Double(1),
                        "Repulsion exponent gamma of the soft-sphere "
                        "potential U = alpha (r_ij/r)^gamma (paper eq. 9, with "
                        "the mean radius r_ij = (r_i + r_j)/2 for symmetry) "
                        "[-]; an even integer is fastest.");
      prm.declare_entry("Soft-sphere stiffness",
                        "0.5",
                        Patterns::Double(0),
                        "Pair stiffness at r = r_ij over K r_ij, K the bulk "
                        "modulus [-]; it sets alpha = stiffness K r_ij^3 / "
                        "(gamma (gamma + 1)).");
      prm.declare_entry("Cutoff ratio",
                        "1.5",
                        Patterns::Double(1),
                        "Cutoff distance of both pair potentials over the "
                        "mean radius r_ij [-]; the potentials are shifted to "
                        "zero there. Particles from mesh nodes are about "
                        "1.6 radii apart.");
      prm.declare_entry("Pressure potential",
                        "true",
                        Patterns::Bool(),
                        "The pressure potential of paper eqs. 10-11: particles "
                        "released under compression push each other apart.");
      prm.declare_entry("Pair damping",
                        "0",
                        Patterns::Double(0, 1),
                        "Viscous damping of the relative normal velocity of "
                        "pairs within the cutoff, as a fraction of the "
                        "critical damping of the pair at r = r_ij [-]; "
                        "0: collisions are elastic (the paper).");
      prm.declare_entry("Search skin",
                        "0.3",
                        Patterns::Double(0),
                        "Verlet skin of the neighbour lists over the mean "
                        "particle diameter [-]; the lists are rebuilt when the "
                        "particles have moved half of it relative to each "
                        "other.");
      prm.leave_subsection();
    }

    void
    ParticleParameters::parse_parameters(ParameterHandler &prm,
                                         const Parameters::InputFile &)
    {
      prm.enter_subsection("Particles");
      exponent           = prm.get_double("Soft-sphere exponent");
      stiffness          = prm.get_double("Soft-sphere stiffness");
      cutoff_ratio       = prm.get_double("Cutoff ratio");
      pressure_potential = prm.get_bool("Pressure potential");
      skin               = prm.get_double("Search skin");
      damping            = prm.get_double("Pair damping");
      prm.leave_subsection();
    }
  } // namespace Particles
} // namespace shatter
