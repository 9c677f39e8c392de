/**
 * @file
 * The parts of a time step behind one interface: the
 * element pass, contact (rigid penalty planes and node-to-surface between
 * meshes) and the particles each compute their forces for a step, report
 * the bounds they put on the next step, renew what depends on the mesh's
 * topology after failures, book their energies in the balance, write
 * their part of the checkpoint and of summary.json.  The simulator holds a
 * list of them, made by make_step_components() from the scene's choices:
 * a component a scene does not enable is not in the list and costs
 * nothing.
 */
#ifndef shatter_time_step_component_h
#define shatter_time_step_component_h

#include <deal.II/base/exceptions.h>

#include <shatter/base/archive.h>
#include <shatter/state/state.h>
#include <shatter/time/energy.h>
#include <shatter/time/time_step.h>

#include <json/value.h>

#include <limits>
#include <string>
#include <utility>

namespace shatter
{
  namespace Time
  {
    /** The bounds a component puts on the next step. */
    struct StepBounds
    {
      /** Its own stable step [s], combined with the others' by the
       *  minimum (the elements'; none: the largest double). */
      double dt_stable = std::numeric_limits<double>::max();
      /** The element of dt_stable, when it is an element's bound. */
      unsigned int element = dealii::numbers::invalid_unsigned_int;
      /** Its omega^2, added to the others' (Weyl) [1/s^2]; negative: it
       *  puts no such bound (nothing is combined). */
      double omega2 = -1;
      /** The step within which its motion stays below its limit [s]. */
      double dt_motion = std::numeric_limits<double>::max();
    };

    /**
     * One part of the time step.  The simulator calls, in the order of its
     * list (the element pass first): at the start start(), then every step
     * compute(); when elements failed in a component's compute, every
     * component's update_topology() before the next one computes.
     */
    class StepComponent
    {
    public:
      /** @p name: its name in the log; @p stiffness_limit and
       *  @p motion_limit: the causes (TimeStepControl::limit_*) its omega^2
       *  and its motion limit count as when they limit the step. */
      explicit StepComponent(
        std::string  name,
        unsigned int stiffness_limit = TimeStepControl::limit_elements,
        unsigned int motion_limit    = TimeStepControl::limit_elements)
        : name_(std::move(name))
        , stiffness_limit_(stiffness_limit)
        , motion_limit_(motion_limit)
      {}

      virtual ~StepComponent() = default;

      const std::string &
      name() const
      {
        return name_;
      }
      unsigned int
      stiffness_limit() const
      {
        return stiffness_limit_;
      }
      unsigned int
      motion_limit() const
      {
        return motion_limit_;
      }

      /** Whether its last compute() changed the mesh's topology (failed
       *  elements in @p state since the last call): every component then
       *  renews its own (update_topology()).  Only the element pass fails
       *  elements. */
      virtual bool
      topology_changed(const State::State & /*state*/)
      {
        return false;
      }

      /** Once after the first element pass: the elements' stable step at
       *  the start [s] (a reference for penalty stiffnesses). */
      virtual void
      start(const double /*dt_elements*/)
      {}

      /** Elements failed: renew what depends on the topology.  @p t is the
       *  time (0: bodies that start as particles). */
      virtual void
      update_topology(const State::State & /*state*/, const double /*t*/)
      {}

      /**
       * Its forces at the current positions (added to the nodal forces)
       * after a step of length @p dt, its energies over the step, and its
       * bounds.  @p dt_critical is the bound of the components before it.
       */
      virtual StepBounds
      compute(State::State &state,
              const double  dt,
              const double  dt_critical) = 0;

      /** Its terms of the energy balance. */
      virtual void
      add_energy(EnergySources &sources) const = 0;

      /** Its part of summary.json (in @p root, under its own keys) at the
       *  end of a run in @p state. */
      virtual void
      write_summary(Json::Value &root, const State::State &state) const = 0;

      /** Its part of the checkpoint. */
      virtual void
      save(Checkpoint::OArchive &ar) = 0;
      virtual void
      load(Checkpoint::IArchive &ar) = 0;

      /** Wall time of compute() and update_topology() [s]. */
      double wall_seconds = 0;

    private:
      std::string  name_;
      unsigned int stiffness_limit_, motion_limit_;
    };

    /** save() and load() by the class's serialize(Archive &). */
    template <class Derived>
    class SerializedStepComponent : public StepComponent
    {
    public:
      using StepComponent::StepComponent;

      void
      save(Checkpoint::OArchive &ar) override
      {
        static_cast<Derived *>(this)->serialize(ar);
      }
      void
      load(Checkpoint::IArchive &ar) override
      {
        static_cast<Derived *>(this)->serialize(ar);
      }
    };
  } // namespace Time
} // namespace shatter

#endif
