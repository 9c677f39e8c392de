// The one place where run-time material choices become compile-time kernel
// variants: each (body, model) gets the element kernel instantiated with
// its law, so that a scene pays only for the physics it enables.
#include <shatter/base/exceptions.h>
#include <shatter/material/hydrodynamic.h>
#include <shatter/material/hypoelastic.h>
#include <shatter/state/setup.h>
#include <shatter/time/integrator.h>

using namespace dealii;

namespace shatter
{
  namespace Time
  {
    std::vector<ElementRange>
    make_element_ranges(
      const State::Setup                              &setup,
      const std::vector<Material::MaterialParameters> &materials,
      State::State                                    &state)
    {
      std::vector<ElementRange> ranges;
      for (const auto &body : setup.bodies)
        {
          // A body of particles has no element left to compute.
          if (body.particles)
            continue;
          const auto  &m = materials[body.material];
          ElementRange r;
          r.begin          = body.element_begin;
          r.body           = &body - setup.bodies.data();
          r.end            = body.element_end;
          r.block_offsets  = body.block_offsets;
          r.colour_offsets = body.colour_offsets;
          r.nodal_pressure = body.nodal_pressure;
          auto &el         = state.elements;
          auto  make       = [&](auto law) {
            r.kernel = [law](const unsigned int b,
                             const unsigned int e,
                             const double       dt,
                             const double      *x,
                             const double      *v,
                             double            *f,
                             State::Elements   &elements,
                             ElementResult     &res) {
              element_kernel(b, e, dt, law, x, v, f, elements, res);
            };
          };
          if (!m.hydrodynamic())
            {
              r.description = "body " + body.name + ": hypoelastic (Truesdell)";
              make(Material::Hypoelastic(m, el.stress.data()));
            }
          else
            {
              Material::HydroState hs{el.deviator.data(),
                                      el.pressure.data(),
                                      el.energy.data(),
                                      el.plastic_strain.data(),
                                      el.yield_stress.data(),
                                      el.plastic_rate.data(),
                                      el.temperature.data(),
                                      el.damage.data(),
                                      el.fracture.data(),
                                      el.strength.data(),
                                      el.failed.data(),
                                      el.stress.data(),
                                      el.volume0.data(),
                                      el.jacobian.data(),
                                      el.jacobian_eos.data(),
                                      body.nodal_pressure ?
                                        state.nodes.volume_ratio.data() :
                                        nullptr,
                                      body.nodal_pressure ?
                                        state.nodes.average_changed.data() :
                                        nullptr,
                                      el.nodes.data()};
              if (m.eos && m.thermal)
                hs.stored_energy = el.stored_energy.data();
              if (m.viscosity)
                hs.viscous_pressure = el.viscous_pressure.data();
              if (m.cracking())
                {
                  hs.crack_damage = el.crack_damage.data();
                  hs.crack_kappa  = el.crack_kappa.data();
                  hs.crack_strain = el.crack_strain.data();
                  hs.crack_rate   = el.crack_rate.data();
                  hs.crack_energy = el.crack_energy.data();
                  hs.crack_normal = el.crack_normal.data();
                  hs.cracked      = el.cracked.data();
                }
              std::string parts =
                m.plasticity ? "Johnson-Cook plasticity" : "elastic deviator";
              parts += m.eos ? ", Mie-Gruneisen EOS" : ", p = -K ln J";
              if (m.thermal)
                parts += ", temperature";
              if (m.viscosity)
                parts += ", artificial viscosity";
              if (m.lemaitre)
                parts += ", Lemaitre damage";
              if (m.jc_fracture)
                parts += ", Johnson-Cook fracture";
              if (m.cracking())
                parts += ", smeared cracks (crack band, G_f = " +
                         std::to_string(m.brittle_parameters.fracture_energy) +
                         " J/m^2)";
              else if (m.brittle)
                parts += ", spall failure";
              parts += body.nodal_pressure ? "; averaged nodal pressure" :
                                             "; constant-strain tetrahedra";
              r.description =
                "body " + body.name + ": hydrodynamic (" + parts + ")";
              // The kernel variants: plasticity and EOS are compile-time.
              if (m.cracking() && m.eos)
                make(Material::Hydrodynamic<false, true, true>(m, hs));
              else if (m.cracking())
                make(Material::Hydrodynamic<false, false, true>(m, hs));
              else if (m.plasticity && m.eos)
                make(Material::Hydrodynamic<true, true>(m, hs));
              else if (m.plasticity)
                make(Material::Hydrodynamic<true, false>(m, hs));
              else if (m.eos)
                make(Material::Hydrodynamic<false, true>(m, hs));
              else
                make(Material::Hydrodynamic<false, false>(m, hs));
            }
          ranges.push_back(std::move(r));
        }
      return ranges;
    }
  } // namespace Time
} // namespace shatter
