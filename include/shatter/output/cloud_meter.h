/**
 * @file
 * What an experimenter measures in a Whipple-shield shot, from the state of
 * a frame (Output/Debris cloud): the hole in the bumper, the cloud's
 * leading edge and its axial and radial velocities, its mass, kinetic
 * energy and molten fraction.
 */
#ifndef shatter_output_cloud_meter_h
#define shatter_output_cloud_meter_h

#include <deal.II/base/tensor.h>

#include <shatter/state/state.h>

#include <cstdint>
#include <string>
#include <vector>

namespace shatter
{
  namespace Output
  {
    using dealii::Tensor;

    /** One frame's measurements (SI units). */
    struct CloudMeasurement
    {
      double time = 0;
      /** Twice the least distance from the axis of a node of the bumper's
       *  unfailed elements that stay in the plate (slower than V / 10) [m]. */
      double hole_diameter = 0;
      /** Distance of the cloud's front from the bumper's rear face: the
       *  99 % mass quantile of the cloud's axial positions [m]. */
      double leading_edge = 0;
      /** 99 % mass quantiles of the cloud's axial velocity and of its
       *  velocity away from the axis [m/s]. */
      double axial_velocity = 0, radial_velocity = 0;
      /** Mass [kg], kinetic energy [J] and particles of the cloud: the
       *  nodes behind the bumper's rear face moving downrange faster than
       *  V / 10. */
      double       mass = 0, kinetic = 0;
      unsigned int particles = 0;
      /** Mass fraction of the cloud's particles at or above their body's
       *  melting temperature (of all the cloud's mass) [-]. */
      double molten_fraction = 0;
      /** Mass fraction of the whole scene moving faster than 1.1 V [-]
       *  (faster than a symmetric impact allows). */
      double fast_fraction = 0;
    };

    class CloudMeter
    {
    public:
      /**
       * @p bumper the body index of the bumper, @p point a point of the
       * impact axis, @p direction the impact direction (downrange),
       * @p melting per body the melting temperature [K] (0: none).  The
       * impact speed V is the mass-weighted axial speed of the other
       * bodies in @p state (at t = 0).
       */
      CloudMeter(const State::State &state,
                 const unsigned int  bumper,
                 const Tensor<1, 3> &point,
                 const Tensor<1, 3> &direction,
                 std::vector<double> melting);

      /** The measurements of @p state at @p t; @p particle_nodes and
       *  @p temperatures are the particle system's (empty: none). */
      CloudMeasurement
      measure(const State::State              &state,
              const double                     t,
              const std::vector<unsigned int> &particle_nodes,
              const std::vector<double>       &temperatures) const;

      double
      impact_speed() const
      {
        return V;
      }

      /** The measurements so far, one per frame (checkpointed). */
      std::vector<CloudMeasurement> series;

      /** The leading edge's mean speed: the slope of its position over
       *  the second half of the frames with a cloud [m/s]. */
      double
      leading_edge_speed() const;

      template <class Archive>
      void
      serialize(Archive &ar)
      {
        std::vector<double> flat;
        if constexpr (!Archive::loading)
          for (const auto &m : series)
            flat.insert(flat.end(),
                        {m.time,
                         m.hole_diameter,
                         m.leading_edge,
                         m.axial_velocity,
                         m.radial_velocity,
                         m.mass,
                         m.kinetic,
                         double(m.particles),
                         m.molten_fraction,
                         m.fast_fraction});
        ar &flat;
        if constexpr (Archive::loading)
          {
            series.clear();
            for (std::size_t k = 0; k + 10 <= flat.size(); k += 10)
              {
                CloudMeasurement m;
                m.time            = flat[k];
                m.hole_diameter   = flat[k + 1];
                m.leading_edge    = flat[k + 2];
                m.axial_velocity  = flat[k + 3];
                m.radial_velocity = flat[k + 4];
                m.mass            = flat[k + 5];
                m.kinetic         = flat[k + 6];
                m.particles       = static_cast<unsigned int>(flat[k + 7]);
                m.molten_fraction = flat[k + 8];
                m.fast_fraction   = flat[k + 9];
                series.push_back(m);
              }
          }
      }

    private:
      unsigned int bumper;
      double       point[3], dir[3];
      double       V = 0;
      /** The bumper's front and rear faces along the axis [m]. */
      double              s_front = 0, s_rear = 0;
      std::vector<double> melting;
    };
  } // namespace Output
} // namespace shatter

#endif
