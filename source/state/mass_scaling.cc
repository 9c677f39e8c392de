#include <shatter/state/mass_scaling.h>

using namespace dealii;

namespace shatter
{
  namespace State
  {
    MassScaling
    scale_masses(const Scene::SceneParameters &scene,
                 const Setup                  &setup,
                 const double                  target,
                 const double                  f,
                 State                        &state)
    {
      auto       &el    = state.elements;
      auto       &nodes = state.nodes;
      MassScaling r;
      el.inertia_scale.assign(el.n, 1.);
      for (const auto m : nodes.mass)
        r.initial_mass += m;
      for (unsigned int e = 0; e < el.n; ++e)
        {
          if (!el.failed.empty() && el.failed[e])
            continue;
          const double s     = target * target * el.rate2[e] / (f * f);
          double       rate2 = el.rate2[e];
          if (s > 1)
            {
              const double rho =
                scene.materials[setup.bodies[el.body[e]].material].density;
              const double dm = (s - 1) * rho * el.volume0[e];
              for (const auto n : el.nodes[e])
                nodes.mass[n] += dm / 4;
              r.added_mass += dm;
              el.inertia_scale[e] = s;
              rate2 /= s;
              ++r.scaled;
            }
          if (rate2 > r.rate2_max)
            {
              r.rate2_max     = rate2;
              r.rate2_element = e;
            }
        }
      el.rate2.clear();
      return r;
    }
  } // namespace State
} // namespace shatter
