/**
 * @file
 * The explicit central-difference (leapfrog) integrator over the flat state:
 * the element pass (stress, internal forces, stable time step) and the node
 * pass (accelerations, constraints, velocities, positions, energies).
 */
#ifndef shatter_time_integrator_h
#define shatter_time_integrator_h

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parallel.h>
#include <deal.II/base/tensor.h>

#include <shatter/base/neighbours.h>
#include <shatter/state/state.h>
#include <shatter/time/element_kernel.h>
#include <shatter/time/node_kick.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace shatter
{
  namespace State
  {
    struct Setup;
  }
  namespace Material
  {
    struct MaterialParameters;
  }

  namespace Time
  {
    /**
     * One element-pass variant over a contiguous element range: made once
     * by the kernel factory from the material model of the range.
     */
    struct ElementRange
    {
      unsigned int begin, end;
      /** The body whose elements these are. */
      unsigned int body = 0;
      /** Element blocks and their colours (see State::Body). */
      std::vector<unsigned int> block_offsets, colour_offsets;
      /** The law reads nodal volume ratios (averaged nodal pressure). */
      bool        nodal_pressure = false;
      std::string description;
      std::function<void(unsigned int,
                         unsigned int,
                         double,
                         const double *,
                         const double *,
                         double *,
                         State::Elements &,
                         ElementResult &)>
        kernel;
    };

    /**
     * Call @p f(e) for every element of @p r, colour by colour: the blocks
     * of one colour share no node and run in parallel, so that sums into
     * nodal arrays in @p f do not race, and in block order within a block,
     * so that the result does not depend on the number of threads.
     */
    template <class Function>
    void
    for_each_element_by_colour(const ElementRange &r, const Function &f)
    {
      for (unsigned int c = 0; c + 1 < r.colour_offsets.size(); ++c)
        dealii::parallel::apply_to_subranges(
          r.colour_offsets[c],
          r.colour_offsets[c + 1],
          [&](const unsigned int begin, const unsigned int end) {
            for (unsigned int b = begin; b < end; ++b)
              for (unsigned int e = r.block_offsets[b];
                   e < r.block_offsets[b + 1];
                   ++e)
                f(e);
          },
          1);
    }

    /**
     * Make the kernel variants for the bodies of @p setup
     * (time/kernel_factory.cc: the one place where run-time material choices
     * become compile-time kernels).
     */
    std::vector<ElementRange>
    make_element_ranges(
      const State::Setup                              &setup,
      const std::vector<Material::MaterialParameters> &materials,
      State::State                                    &state);

    class Integrator
    {
    public:
      /** @p velocity_functions: the prescribed velocities of the
       *  constraints (State::Setup::velocity_functions). */
      Integrator(State::State &state,
                 const std::vector<std::unique_ptr<dealii::FunctionParser<3>>>
                                            &velocity_functions,
                 std::vector<ElementRange>   ranges,
                 const dealii::Tensor<1, 3> &gravity);

      /**
       * Element pass at x_{n+1} with v_{n+1/2} over a step of length @p dt:
       * updates stress, J and element forces.
       */
      ElementResult
      element_pass(const double dt);

      /**
       * Node pass at t_n: a_n from the element forces and gravity,
       * v_{n+1/2} = v_{n-1/2} + (dt_old + dt_new)/2 a_n with the constraints
       * evaluated at @p t_half = t_n + dt_new/2, x_{n+1} = x_n + dt_new
       * v_{n+1/2}.  With dt_new = 0 only the half kick to v_n is made (the
       * synchronous velocity at the end of a run).  With a neighbour list
       * @p recorded over nodes that owns the node update (the particles'
       * pair lists), the pass also writes the list's packed records and
       * the moves since its build (base/neighbours.h; no second pass over
       * the list's nodes in its order).
       */
      NodeResult
      node_pass(const double               dt_old,
                const double               dt_new,
                const double               t_half,
                Neighbours::RecordedNodes *recorded = nullptr);

      const std::vector<ElementRange> &
      element_ranges() const
      {
        return ranges;
      }

      /** The kinematic rigid walls the node pass applies (none: it costs
       *  one test per node). */
      void
      set_kinematic_walls(const KinematicWalls &w)
      {
        walls = w;
      }

      /** The last element pass's result of each range (element_ranges()),
       *  for the per-body sums of bodies.csv. */
      const std::vector<ElementResult> &
      range_results() const
      {
        return last_range_results;
      }

    private:
      /** Nodal volume ratios at x_{n+1} for averaged nodal pressure. */
      void
      nodal_volumes();

      State::State &state;
      const std::vector<std::unique_ptr<dealii::FunctionParser<3>>>
                                &velocity_functions;
      std::vector<ElementRange>  ranges;
      dealii::Tensor<1, 3>       gravity;
      std::vector<ElementResult> element_partials;
      std::vector<ElementResult> last_range_results;
      KinematicWalls             walls;
      std::vector<NodeResult>    node_partials;
      /** Scratch of nodal_volumes(): reference volumes of this pass. */
      std::vector<double> volume0_new;
    };
  } // namespace Time
} // namespace shatter

#endif
