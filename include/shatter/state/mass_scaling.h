/**
 * @file
 * Selective mass scaling at the start (Simulation/Mass scaling time step):
 * elements whose stable step is below the target get the density that
 * brings it there, their added mass lumped to their nodes.
 */
#ifndef shatter_state_mass_scaling_h
#define shatter_state_mass_scaling_h

#include <shatter/scene/scene_parameters.h>
#include <shatter/state/setup.h>
#include <shatter/state/state.h>

namespace shatter
{
  namespace State
  {
    /** What the mass scaling did. */
    struct MassScaling
    {
      /** Mass before [kg], added mass [kg] and elements scaled. */
      double       initial_mass = 0, added_mass = 0;
      unsigned int scaled = 0;
      /** The largest scaled rate 1/dt_e^2 [1/s^2] (0: no unfailed element)
       *  and its element. */
      double       rate2_max     = 0;
      unsigned int rate2_element = 0;

      double
      added_fraction() const
      {
        return initial_mass > 0 ? added_mass / initial_mass : 0;
      }
    };

    /**
     * Element e gets the density factor s_e = (target / (f dt_e))^2 >= 1,
     * @p f the safety factor, dt_e = 1/sqrt(rate2_e) its stable step from
     * the first element pass (state.elements.rate2, cleared here): the step
     * of the scaled element is target / f.  The added mass goes to its
     * nodes as a quarter each, as the lumped mass; the factors are
     * elements.inertia_scale.
     */
    MassScaling
    scale_masses(const Scene::SceneParameters &scene,
                 const Setup                  &setup,
                 const double                  target,
                 const double                  f,
                 State                        &state);
  } // namespace State
} // namespace shatter

#endif
