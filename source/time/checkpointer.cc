#include <deal.II/base/multithread_info.h>

#include <shatter/base/checkpoint_file.h>
#include <shatter/base/exceptions.h>
#include <shatter/base/format.h>
#include <shatter/output/writer.h>
#include <shatter/time/checkpointer.h>

#include <utility>

using namespace dealii;

namespace shatter
{
  namespace Time
  {
    using Format::number;

    Checkpointer::Checkpointer(const AllParameters &params,
                               std::string          directory)
      : params(params)
      , directory(std::move(directory))
    {}

    std::string
    Checkpointer::file() const
    {
      return directory + "/checkpoint.bin";
    }

    std::uint64_t
    Checkpointer::mesh_checksum(const State::State &state)
    {
      std::uint64_t h     = 1469598103934665603ull;
      auto          bytes = [&](const void *p, const std::size_t n) {
        const auto *c = static_cast<const unsigned char *>(p);
        for (std::size_t i = 0; i < n; ++i)
          h = (h ^ c[i]) * 1099511628211ull;
      };
      bytes(state.nodes.x0.data(), state.nodes.x0.size() * sizeof(double));
      bytes(state.elements.nodes.data(),
            state.elements.nodes.size() * sizeof(state.elements.nodes[0]));
      return h;
    }

    void
    Checkpointer::write(const std::string    &payload,
                        const CheckpointTime &when,
                        const State::State   &state) const
    {
      Checkpoint::FileHeader h;
      h.version       = version;
      h.mesh_checksum = mesh_checksum(state);
      h.threads       = MultithreadInfo::n_threads();
      h.time          = when.time;
      h.step          = when.step;
      h.entries       = params.physics_text();
      Output::write_atomically(file(), Checkpoint::encode(h, payload));
    }

    std::string
    Checkpointer::read(const State::State       &state,
                       std::vector<std::string> &warnings) const
    {
      const std::string name = file();
      Checkpoint::check_regular_file(name);
      const auto [header, payload] = Checkpoint::read(name, version);
      const auto changes =
        Checkpoint::changed_entries(header.entries, params.physics_entries);
      if (!changes.empty())
        {
          // The physics entries of the scene against the run that wrote it.
          std::string list;
          for (unsigned int i = 0; i < changes.size() && i < 12; ++i)
            list += "\n  " + changes[i];
          if (changes.size() > 12)
            list +=
              "\n  ... and " + std::to_string(changes.size() - 12) + " more";
          throw ExcInput(
            "--restart: the scene (" + params.file_name +
            " and its --set options) changes " +
            std::to_string(changes.size()) + " physics entr" +
            (changes.size() == 1 ? "y" : "ies") + " of the run that wrote '" +
            name + "':" + list +
            "\naccepted changes on a restart: Simulation/End time, "
            "Simulation/Output directory and the subsections Output and "
            "Render; run again without --restart for the others");
        }
      AssertThrow(
        header.mesh_checksum == mesh_checksum(state),
        ExcInput("--restart: '" + name +
                 "' belongs to another mesh: the scene (" + params.file_name +
                 ") or its --set options differ from the run that wrote it"));
      // An end time before the checkpoint would run nothing, silently.
      AssertThrow(params.simulation.end_time > header.time * (1 + 1e-12),
                  ExcInput(
                    "--restart: the checkpoint in '" + name +
                    "' is at t = " + number(header.time) +
                    " s, not before 'Simulation/End time' = " +
                    number(params.simulation.end_time) +
                    " s; accepted: an end time after the checkpoint (--set "
                    "\"Simulation/End time=...\")"));
      if (header.threads != MultithreadInfo::n_threads())
        warnings.push_back(
          "--restart: the checkpoint was written with " +
          std::to_string(header.threads) + " threads, this run has " +
          std::to_string(MultithreadInfo::n_threads()) +
          ": the continuation is correct but not bitwise identical");
      return payload;
    }
  } // namespace Time
} // namespace shatter
