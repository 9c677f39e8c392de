/**
 * @file
 * Subsection "Particles" of the input (doc/user-guide.md): the constants of
 * the debris particles' potentials and neighbour lists.
 */
#ifndef shatter_particles_particle_parameters_h
#define shatter_particles_particle_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <shatter/base/parameters.h>

namespace shatter
{

  namespace Particles
  {
    /** Subsection "Particles". */
    struct ParticleParameters
    {
      /** Repulsion exponent gamma of eq. 9 [-]. */
      double exponent;
      /** Pair stiffness at r = r_ij = (r_i + r_j)/2 over K r_ij [-]. */
      double stiffness;
      /** Cutoff distance over the mean radius r_ij [-]. */
      double cutoff_ratio;
      /** The pressure potential of eqs. 10-11. */
      bool pressure_potential;
      /** Verlet skin over the mean particle diameter [-]. */
      double skin;
      /** Pair damping as a fraction of critical [-]. */
      double damping;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input);
    };
  } // namespace Particles
} // namespace shatter

#endif
