// The one place where run-time material choices become compile-time kernel
// variants: each (body, model) gets the element kernel instantiated with
// its law, so that a scene pays only for the physics it enables.
#include <shatter/base/exceptions.h>
#include <shatter/material/hypoelastic.h>
#include <shatter/time/integrator.h>

namespace shatter
{
  namespace Time
  {
    std::vector<ElementRange>
    make_element_ranges(const State::Setup &                              setup,
                        const std::vector<Material::MaterialParameters> &materials)
    {
      std::vector<ElementRange> ranges;
      for (const auto &body : setup.bodies)
        {
          const auto & m = materials[body.material];
          ElementRange r;
          r.begin = body.element_begin;
          r.end   = body.element_end;
          r.block_offsets  = body.block_offsets;
          r.colour_offsets = body.colour_offsets;
          if (m.model == "hypoelastic")
            {
              const Material::Hypoelastic law(m);
              r.description = "body " + body.name + ": hypoelastic (Truesdell)";
              r.kernel      = [law](const unsigned int b,
                               const unsigned int e,
                               const double       dt,
                               const double *     x,
                               const double *     v,
                               double *           f,
                               State::Elements &  el,
                               ElementResult &    res) {
                element_kernel(b, e, dt, law, x, v, f, el, res);
              };
            }
          else
            throw ExcInput("material " + m.name + ": unknown model '" +
                           m.model + "'");
          ranges.push_back(std::move(r));
        }
      return ranges;
    }
  } // namespace Time
} // namespace shatter
