#include <shatter/base/format.h>
#include <shatter/output/json.h>
#include <shatter/output/writer.h>
#include <shatter/time/summary.h>

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

using namespace dealii;

namespace shatter
{
  namespace Time
  {
    namespace
    {
      using Format::number;

      template <typename Values>
      Json::Value
      array(const Values &values)
      {
        Json::Value a(Json::arrayValue);
        for (const auto &v : values)
          a.append(v);
        return a;
      }

      Json::Value
      point(const dealii::Point<3> &p)
      {
        return array(std::vector<double>{p[0], p[1], p[2]});
      }

      /** The summary entry of body @p body. */
      Json::Value
      body_entry(const State::State &state, const State::Body &body)
      {
        const auto &nodes = state.nodes;
        const auto &el    = state.elements;
        double      lo[3], hi[3];
        for (unsigned int d = 0; d < 3; ++d)
          {
            lo[d] = std::numeric_limits<double>::max();
            hi[d] = -lo[d];
          }
        double vmax = 0;
        for (unsigned int i = body.node_begin; i < body.node_end; ++i)
          {
            double v2 = 0;
            for (unsigned int d = 0; d < 3; ++d)
              {
                lo[d] = std::min(lo[d], nodes.x[3 * i + d]);
                hi[d] = std::max(hi[d], nodes.x[3 * i + d]);
                v2 += nodes.v[3 * i + d] * nodes.v[3 * i + d];
              }
            vmax = std::max(vmax, std::sqrt(v2));
          }
        double vm = 0, pmax = -std::numeric_limits<double>::max(), pmin = -pmax;
        for (unsigned int e = body.element_begin; e < body.element_end; ++e)
          {
            vm   = std::max(vm, Output::von_mises(&el.stress[6 * e]));
            pmax = std::max(pmax, Output::pressure(&el.stress[6 * e]));
            pmin = std::min(pmin, Output::pressure(&el.stress[6 * e]));
          }
        Json::Value B;
        B["name"]                           = body.name;
        B["volume"]["meshed"]               = body.volume.meshed;
        B["volume"]["exact"]                = body.volume.exact;
        B["volume"]["exact_standard_error"] = body.volume.standard_error;
        B["bounding_box"]["min"] = array(std::vector<double>(lo, lo + 3));
        B["bounding_box"]["max"] = array(std::vector<double>(hi, hi + 3));
        B["max"]["speed"]        = vmax;
        B["max"]["von_mises"]    = vm;
        B["max"]["pressure"]     = pmax;
        // Maxima of the hydrodynamic state (when the body has it).
        if (!el.plastic_strain.empty())
          {
            double       eps = 0, T = 0, phi = 0, D = 0, e_max = 0;
            unsigned int failed = 0;
            for (unsigned int e = body.element_begin; e < body.element_end; ++e)
              {
                eps   = std::max(eps, el.plastic_strain[e]);
                T     = std::max(T, el.temperature[e]);
                phi   = std::max(phi, el.damage[e]);
                D     = std::max(D, el.fracture[e]);
                e_max = std::max(e_max, el.energy[e]);
                failed += el.failed[e];
              }
            B["max"]["plastic_strain"]           = eps;
            B["max"]["temperature"]              = T;
            B["max"]["damage"]                   = phi;
            B["max"]["fracture"]                 = D;
            B["max"]["specific_internal_energy"] = e_max;
            B["failed_elements"]                 = failed;
          }
        B["min"]["pressure"] = pmin;
        return B;
      }
    } // namespace

    double
    RunFigures::element_cycles_per_second() const
    {
      // Throughput without output (frames, render states, history,
      // checkpoints): what the physics costs.
      return double(cells) * steps_this_run /
             std::max(wall_seconds - output_seconds, 1e-9);
    }

    std::string
    RunFigures::table1_line() const
    {
      const unsigned int per = std::max(frames, 1u);
      return "table 1: " + std::to_string(cells) + " tets, " +
             std::to_string(vertices) + " nodes, " + std::to_string(particles) +
             " particles at the end, " + std::to_string(frames) +
             " frames, frame interval " + number(frame_interval * 1e6) +
             " us, " + number(cpu_seconds / per, 3) + " CPU s per frame (" +
             number(wall_seconds / per, 3) + " wall s per frame, " +
             std::to_string(threads) + " threads)";
    }

    Summary::Summary(const RunFigures &run)
      : j(Json::objectValue)
    {
      j["scene"]                     = run.scene;
      j["threads"]                   = run.threads;
      j["steps"]                     = run.steps;
      j["end_time"]                  = run.end_time;
      j["wall_seconds"]              = run.wall_seconds;
      j["cells"]                     = run.cells;
      j["vertices"]                  = run.vertices;
      j["element_cycles_per_second"] = run.element_cycles_per_second();
      j["output_seconds"]            = run.output_seconds;
      j["node_pass_seconds"]         = run.node_pass_seconds;
      j["frames"]                    = run.frames;
      const unsigned int per         = std::max(run.frames, 1u);
      Json::Value       &t1          = j["table1"];
      t1["tets"]                     = run.cells;
      t1["nodes"]                    = run.vertices;
      t1["particles"]                = run.particles;
      t1["frames"]                   = run.frames;
      t1["frame_interval_us"]        = run.frame_interval * 1e6;
      t1["cpu_seconds_per_frame"]    = run.cpu_seconds / per;
      t1["wall_seconds_per_frame"]   = run.wall_seconds / per;
      t1["resolution"]               = run.resolution;
    }

    void
    Summary::add_debris_cloud(const Output::CloudMeter &cloud,
                              const std::string        &bumper)
    {
      const auto  &m           = cloud.series.back();
      Json::Value &dc          = j["debris_cloud"];
      dc["bumper"]             = bumper;
      dc["impact_speed"]       = cloud.impact_speed();
      dc["time"]               = m.time;
      dc["hole_diameter"]      = m.hole_diameter;
      dc["leading_edge"]       = m.leading_edge;
      dc["leading_edge_speed"] = cloud.leading_edge_speed();
      dc["axial_velocity_99"]  = m.axial_velocity;
      dc["radial_velocity_99"] = m.radial_velocity;
      dc["mass"]               = m.mass;
      dc["kinetic"]            = m.kinetic;
      dc["particles"]          = m.particles;
      dc["molten_fraction"]    = m.molten_fraction;
      dc["fast_mass_fraction"] = m.fast_fraction;
    }

    void
    Summary::add_fragments(const Particles::FragmentStatistics &f)
    {
      Json::Value &g                  = j["fragments"];
      g["count"]                      = f.n_fragments;
      g["mesh_fragments"]             = f.n_mesh_fragments;
      g["particles"]                  = f.n_particles;
      g["loose_nodes"]                = f.n_loose_nodes;
      g["particle_fraction_of_nodes"] = f.particle_fraction();
      g["fragments_above_5_percent"]  = f.count_above(0.05);
      g["fragments_above_1_percent"]  = f.count_above(0.01);
      g["mass_fraction_in_fragments_above_1_percent"] =
        f.mass_fraction_above(0.01);
      g["largest_mass_fraction"] = f.largest_fraction;
      std::vector<double> ten;
      for (unsigned int k = 0; k < 10; ++k)
        ten.push_back(f.fraction(k));
      g["ten_largest_mass_fractions"] = array(ten);
      g["cumulative_mass_exponent"]   = f.exponent;
    }

    void
    Summary::add_probes(const std::vector<Output::Probe> &probes)
    {
      j["probes"] = Json::Value(Json::arrayValue);
      for (const auto &pr : probes)
        {
          Json::Value p;
          p["point"]    = point(pr.point);
          p["element"]  = pr.element;
          p["centroid"] = point(pr.centroid);
          j["probes"].append(p);
        }
    }

    void
    Summary::add_time_steps(const TimeStepControl &time_step,
                            const double           added_mass_fraction)
    {
      j["added_mass_fraction"] = added_mass_fraction;
      for (unsigned int c = 0; c < TimeStepControl::n_limits; ++c)
        j["steps_limited_by"][TimeStepControl::limit_names[c]] =
          Json::UInt64(time_step.limit_counts[c]);
      j["time_step"]["min"] = time_step.dt_min_seen;
      j["time_step"]["max"] = time_step.dt_max_seen;
    }

    void
    Summary::add_energy(const EnergyAccount       &account,
                        const std::vector<double> &mass)
    {
      const auto  &E          = account.balance();
      Json::Value &e          = j["energy"];
      e["kinetic"]            = E.kinetic;
      e["internal"]           = E.internal;
      e["eroded_internal"]    = E.eroded;
      e["gravitational"]      = E.gravitational;
      e["external_work"]      = E.external_work;
      e["total"]              = E.total();
      e["initial_total"]      = E.initial_total;
      e["relative_error"]     = E.error();
      e["max_relative_error"] = account.max_relative_error();
      double m0               = 0;
      for (const auto m : mass)
        m0 += m;
      j["mass"]["initial"] = m0;
      j["mass"]["final"]   = E.mass;
    }

    void
    Summary::add_setup(const State::Setup &setup)
    {
      j["warnings"]                   = array(setup.warnings);
      j["mesh"]["min_edge"]           = setup.quality.min_edge;
      j["mesh"]["max_edge"]           = setup.quality.max_edge;
      j["mesh"]["min_dihedral_angle"] = setup.quality.min_dihedral_angle;
    }

    void
    Summary::add_bodies(const State::State &state, const State::Setup &setup)
    {
      j["bodies"] = Json::Value(Json::arrayValue);
      for (const auto &body : setup.bodies)
        j["bodies"].append(body_entry(state, body));
    }

    void
    Summary::add_timers(const dealii::TimerOutput &timer)
    {
      for (const auto &[name, seconds] :
           timer.get_summary_data(dealii::TimerOutput::total_wall_time))
        j["timers"][name] = seconds;
    }

    void
    Summary::add_peak_memory()
    {
      j["peak_memory_mb"] = peak_memory_mb();
    }

    void
    Summary::write(const std::string &directory) const
    {
      Output::write_atomically(directory + "/summary.json",
                               Output::json_text(j));
    }

    double
    peak_memory_mb()
    {
      std::ifstream in("/proc/self/status");
      std::string   line;
      while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0)
          return std::stod(line.substr(6)) / 1024;
      return 0;
    }

    double
    process_cpu_seconds()
    {
      rusage u;
      getrusage(RUSAGE_SELF, &u);
      return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec +
             1e-6 * u.ru_stime.tv_usec;
    }
  } // namespace Time
} // namespace shatter
