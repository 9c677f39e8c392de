/**
 * @file
 * Subsection "Output": frames, history, probes.
 */
#ifndef shatter_output_output_parameters_h
#define shatter_output_output_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <shatter/base/parameters.h>

#include <vector>

namespace shatter
{
  namespace Output
  {
    struct OutputParameters
    {
      /** Simulated time between frames [s]; 0: only first and last. */
      double frame_interval;
      /** Write .vtu/.pvd frames at all. */
      bool write_frames;
      /** Simulated time between the frames that get .vtu/.vtp files [s];
       *  0: every frame. */
      double field_output_interval = 0;
      /** Render state files at every frame (render/). */
      bool write_render_states = false;
      /** Steps between rows of history.csv and probes.csv. */
      unsigned int history_interval;
      /** Probe points in placed coordinates at t = 0 [m]. */
      std::vector<dealii::Point<3>> probe_points;
      /** Wall seconds between progress lines. */
      double progress_interval;
      /** Checkpoint every this many steps (0: by wall time only). */
      unsigned int checkpoint_interval = 0;
      /** Checkpoint every this many wall seconds (0: never by time). */
      double checkpoint_wall_interval = 0;
      /** Output/Debris cloud: the bumper body (empty: no measurements), a
       *  point of the impact axis and the impact direction. */
      std::string          cloud_bumper;
      dealii::Point<3>     cloud_axis_point;
      dealii::Tensor<1, 3> cloud_direction;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler    &prm,
                       const Parameters::InputFile &input);
    };
  } // namespace Output
} // namespace shatter

#endif
