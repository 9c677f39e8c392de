/**
 * @file
 * The run's checkpoint file, OUTPUT_DIR/checkpoint.bin: its format's
 * version, the mesh and the physics entries it belongs to, and every check
 * a restart makes against this scene before any file of the run is
 * touched.  What goes into it is the simulator's (Simulator::serialize,
 * then each step component's save/load); the envelope (magic, lengths,
 * CRC-32) is base/checkpoint_file.h.
 */
#ifndef shatter_time_checkpointer_h
#define shatter_time_checkpointer_h

#include <shatter/scene/all_parameters.h>
#include <shatter/state/state.h>

#include <cstdint>
#include <string>
#include <vector>

namespace shatter
{
  namespace Time
  {
    /** Where a checkpoint stands in the run. */
    struct CheckpointTime
    {
      /** Simulated time [s]. */
      double time = 0;
      /** Steps done. */
      std::uint64_t step = 0;
    };

    class Checkpointer
    {
    public:
      /**
       * The format's version.  2: the elements' plastic strain rate; 3: the
       * particle system's slots, chunks and lists; 4: the lists' rows in
       * parts within the cutoff and in the skin; 8: the scene's physics
       * entries and a CRC-32; 10: the global stable-step estimator; 14:
       * the step's components each with their own part; 15: the time-step
       * control without its count of a step's pair bounds; 17: the
       * particles' internal energy and temperature, the debris cloud's
       * measurements; 18: the elements' stored plastic work; 19: the time
       * and step of the checkpoint in its header (a restart checks the end
       * time before it reads anything else).
       */
      static constexpr std::uint32_t version = 19;

      /** The checkpoint of the run in @p directory of the scene @p params. */
      Checkpointer(const AllParameters &params, std::string directory);

      /** OUTPUT_DIR/checkpoint.bin. */
      std::string
      file() const;

      /** Write @p payload at @p when for the mesh of @p state, atomically
       *  (a crash leaves the previous checkpoint). */
      void
      write(const std::string    &payload,
            const CheckpointTime &when,
            const State::State   &state) const;

      /**
       * Read the file and check it against this scene: a regular file (a
       * directory or a device is refused by its kind), the envelope, the
       * physics entries (only Simulation/End time, Simulation/Output
       * directory, Output and Render may change), the mesh, and an end time
       * after the checkpoint.  Throws ExcInput naming the file and the
       * cause, before anything of the run is changed.  A different thread
       * count appends a warning to @p warnings.  Returns the payload.
       */
      std::string
      read(const State::State &state, std::vector<std::string> &warnings) const;

      /** FNV-1a over the reference positions and the connectivity. */
      static std::uint64_t
      mesh_checksum(const State::State &state);

    private:
      const AllParameters &params;
      std::string          directory;
    };
  } // namespace Time
} // namespace shatter

#endif
