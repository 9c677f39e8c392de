/**
 * @file
 * Everything a run writes to its output directory: ParaView frames
 * (frames.pvd + one .vtu per body and frame, deal.II DataOut, current
 * configuration), history.csv, probes.csv, summary.json and log.txt.
 * Files are written to a temporary name and renamed, so that an interrupted
 * run never leaves a half-written file.
 */
#ifndef shatter_output_writer_h
#define shatter_output_writer_h

#include <shatter/output/cloud_meter.h>
#include <shatter/output/output_parameters.h>
#include <shatter/particles/fragments.h>
#include <shatter/state/energy_balance.h>
#include <shatter/state/setup.h>
#include <shatter/state/state.h>

#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace shatter
{
  namespace Output
  {
    /** Write @p text to @p file atomically (temporary file, then rename). */
    void
    write_atomically(const std::string &file, const std::string &text);

    /** A probe: the element holding a point at t = 0, followed in time. */
    struct Probe
    {
      /** The requested point (placed coordinates at t = 0) [m]. */
      dealii::Point<3> point;
      /** The element holding it, whose fields the probe writes. */
      unsigned int          element;
      std::array<double, 4> barycentric;
      /** The element's centroid at t = 0: the point the probe follows
       *  (the fields of a linear tetrahedron are constant over it) [m]. */
      dealii::Point<3> centroid;
    };

    class Writer
    {
    public:
      /**
       * Create the output directory @p directory (refuse an existing
       * non-empty one unless @p overwrite) and open history and probes.
       */
      Writer(const OutputParameters &params,
             const std::string      &directory,
             const bool              overwrite,
             State::Setup           &setup,
             const State::State     &state,
             const bool              resume = false);
      ~Writer();

      /**
       * Begin writing, once the scene is read, checked and meshed: with
       * --overwrite remove what the previous run's manifest lists, open
       * the manifest, history, log (with the lines logged so far) and
       * probes.  Nothing is written into the folder before.
       */
      void
      start();

      /**
       * Checkpoints (shatter/base/archive.h): the frame counters and the
       * lengths of the csv files and the log; reading cuts those files back
       * to them and opens them for appending, so a restarted run writes
       * them exactly as an uninterrupted one.
       */
      template <class Archive>
      void
      serialize(Archive &ar)
      {
        std::uint64_t sizes[7] = {file_size(history),
                                  file_size(probes_file),
                                  file_size(log_file),
                                  file_size(fragments_file),
                                  file_size(bodies_file),
                                  file_size(contact_file),
                                  file_size(cloud_file)};
        ar &frame_times &field_frames &particle_frames &n_render_states
          &render_mesh_written &history_header_written &contact_was_active
            &sizes;
        if constexpr (Archive::loading)
          {
            resume_file(history, "history.csv", sizes[0]);
            if (!probe_list.empty())
              resume_file(probes_file, "probes.csv", sizes[1]);
            resume_file(log_file, "log.txt", sizes[2]);
            resume_file(fragments_file, "fragments.csv", sizes[3]);
            resume_file(bodies_file, "bodies.csv", sizes[4]);
            resume_file(contact_file, "contact_forces.csv", sizes[5]);
            resume_file(cloud_file, "cloud.csv", sizes[6]);
          }
      }

      /**
       * Frame at time @p t: counted (Table 1's frames, render states), and
       * the .vtu files of all bodies written when it is a field frame
       * (Output/Field output interval; the first, and with @p last the
       * final one, always).  A second call at the same time only adds the
       * files if they are due.  Returns whether the files were written
       * (then the particles' .vtp follows).
       */
      bool
      write_frame(const State::State &state,
                  const double        t,
                  const unsigned int  step,
                  const bool          last = false);

      /**
       * The renderer's state file of the frame just written (Output/Write
       * render states): positions, failed elements, particle flags and
       * radii per node (the particles' @p particle_nodes and @p radii, as
       * the particle system packs them; 0 for mesh nodes), nodal damage.
       * The reference mesh is written with the first one.
       */
      void
      write_render_state(const State::State              &state,
                         const double                     t,
                         const unsigned int               step,
                         const std::vector<unsigned int> &particle_nodes,
                         const std::vector<double>       &radii);

      /** Rigid planes whose reaction forces go into history.csv (call
       *  before the first row). */
      void
      set_rigid_planes(const std::vector<std::string> &names)
      {
        plane_names = names;
      }

      /** Append a row to cloud.csv (Output/Debris cloud; opened at the
       *  first row). */
      void
      write_cloud(const unsigned int step, const CloudMeasurement &m);

      /** Append a row to fragments.csv (opened at the first row). */
      void
      write_fragments(const double                         t,
                      const unsigned int                   step,
                      const Particles::FragmentStatistics &f);

      /**
       * The fragments at the end of the run, one row each, largest first:
       * fragment_masses.csv with rank, mass [kg], mass fraction, the
       * cumulative count N(>= m) and the kind (mesh, particle, node) -- the
       * cumulative fragment-mass distribution
       * (scripts/plot_fragment_masses.sh draws it).
       */
      void
      write_fragment_masses(const Particles::FragmentStatistics &f) const;

      /** Append a row to history.csv. */
      void
      write_history(const State::EnergyBalance &e);

      /** One body's sums at a history row (bodies.csv). */
      struct BodySums
      {
        double       mass = 0; ///< [kg], particles and added mass included
        double       momentum[3] = {0, 0, 0}; ///< [kg m/s]
        double       kinetic     = 0;         ///< [J]
        double       internal    = 0; ///< stored in the body's elements [J]
        double       eroded = 0; ///< internal energy of its failed elements [J]
        unsigned int particles = 0;
      };

      /**
       * The sums of every body of @p setup in @p state: mass, momentum and
       * kinetic energy of its nodes, its particles (by @p particle, which
       * may be null), and from its elements' @p internal work and @p eroded
       * energy per body the internal energy still stored.
       */
      static std::vector<BodySums>
      body_sums(const State::State              &state,
                const State::Setup              &setup,
                const std::vector<std::uint8_t> *particle,
                const std::vector<double>       &internal,
                const std::vector<double>       &eroded);

      /**
       * Append one row per body to bodies.csv (LS-DYNA's matsum): @p sums
       * in the order of the bodies.
       */
      void
      write_bodies(const double                 t,
                   const unsigned int           step,
                   const std::vector<BodySums> &sums);

      /**
       * Append to contact_forces.csv (LS-DYNA's rwforc and rcforc) one row
       * per contact interface that carries a force now or did at the last
       * row (so that each curve returns to zero): @p names and
       * @p force (three components each) as in
       * Contact::ContactSolver::interface_names().
       */
      void
      write_contact_forces(const double                    t,
                           const unsigned int              step,
                           const std::vector<std::string> &names,
                           const std::vector<double>      &force);

      /**
       * The particles of the frame just written (Output/Write frames, in
       * scenes that can fail) as frames/particles_NNNNN.vtp -- points with
       * radius, velocity, node and body -- and their collection
       * particles.pvd, for ParaView's sphere glyphs (open_in_paraview.py).
       */
      void
      write_particles(const State::State              &state,
                      const std::vector<unsigned int> &nodes,
                      const std::vector<double>       &radii,
                      const std::vector<double>       &specific_energy = {},
                      const std::vector<double>       &temperature     = {});

      /** Flush history.csv, probes.csv and fragments.csv (the end of a
       *  run: complete files for whoever reads them next). */
      void
      flush();

      /** Append the probe rows to probes.csv. */
      void
      write_probes(const State::State &state,
                   const double        t,
                   const unsigned int  step);

      /** Append to log.txt (the driver also prints it). */
      void
      log(const std::string &line);

      const std::string &
      directory() const
      {
        return dir;
      }

      unsigned int
      n_frames() const
      {
        return frame_times.size();
      }

      double
      last_frame_time() const
      {
        return frame_times.empty() ? -1 : frame_times.back();
      }

      const std::vector<Probe> &
      probes() const
      {
        return probe_list;
      }

      /**
       * The CRC-32 of the scene's physics entries
       * (AllParameters::physics_entries), written into render/mesh.bin and
       * every render state as the array "scene_hash", so that the renderer
       * refuses states of another run mixed into one folder.
       */
      void
      set_scene_hash(const std::uint32_t hash)
      {
        scene_hash = hash;
      }

    private:
      const OutputParameters &params;
      std::string             dir;
      bool                    render_mesh_written = false;
      unsigned int            n_render_states     = 0;
      std::uint32_t           scene_hash          = 0;
      State::Setup           &setup;
      std::ofstream           history, probes_file, log_file;
      bool                    history_header_written = false;
      bool                    resuming               = false;
      /** --overwrite: remove the previous run's files in start(). */
      bool remove_on_start = false;
      bool started         = false;
      bool hydrodynamic    = false;
      /** Log lines before start(). */
      std::string pending_log;
      /** Flush @p file and return its length (0 when not open). */
      static std::uint64_t
      file_size(std::ofstream &file);
      /** Cut @p name back to @p size and open it for appending. */
      void
                    resume_file(std::ofstream      &file,
                                const std::string  &name,
                                const std::uint64_t size);
      std::ofstream fragments_file, bodies_file, contact_file, cloud_file;
      /** Per contact interface: carried a force at the last row. */
      std::vector<std::uint8_t> contact_was_active;
      std::vector<std::string>  plane_names;
      std::vector<double>       frame_times;
      /** Frames with .vtu files (frames.pvd). */
      std::vector<unsigned int> field_frames;
      /** Frames with a particles_NNNNN.vtp (particles.pvd). */
      std::vector<unsigned int> particle_frames;
      std::vector<Probe>        probe_list;
      struct FrameData;
      std::unique_ptr<FrameData> frame_data;
    };

    /**
     * Von Mises stress sqrt(3/2 s:s) and pressure -tr(sigma)/3 of a stress
     * in unrolled order (xx, yy, zz, xy, xz, yz).
     */
    double
    von_mises(const double *s);
    double
    pressure(const double *s);
  } // namespace Output
} // namespace shatter

#endif
