#include <deal.II/base/data_out_base.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_fe.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>

#include <shatter/base/checkpoint_file.h>
#include <shatter/base/exceptions.h>
#include <shatter/output/manifest.h>
#include <shatter/output/state_file.h>
#include <shatter/output/writer.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

using namespace dealii;

namespace shatter
{
  namespace Output
  {
    namespace
    {
      /** ParaView at once: open_in_paraview.py next to frames.pvd. */
      const char *paraview_script = R"py(# Open this shatter run in ParaView:
#   paraview --script=open_in_paraview.py
#   pvpython open_in_paraview.py --screenshot frame.png [--time T]
# The bodies (frames.pvd) without their failed elements, coloured by the
# crack damage (brittle), the damage (ductile) or the von Mises stress; the
# debris particles (particles.pvd) as spheres of their radius.  SI units.
import os
import sys

from paraview.simple import *

here = os.path.dirname(os.path.abspath(__file__))
view = GetActiveViewOrCreate("RenderView")
reader = PVDReader(registrationName="frames.pvd", FileName=os.path.join(here, "frames.pvd"))
# One block per body; deal.II writes the element fields per cell vertex
# (point data, constant over each element).
mesh = MergeBlocks(registrationName="bodies", Input=reader)
mesh.UpdatePipeline(reader.TimestepValues[0] if reader.TimestepValues else 0.0)
arrays = mesh.PointData.keys()
shown = mesh
if "failed" in arrays:
    shown = Threshold(registrationName="unfailed", Input=mesh)
    shown.Scalars = ["POINTS", "failed"]
    if hasattr(shown, "LowerThreshold"):  # ParaView 5.10 and later
        shown.LowerThreshold, shown.UpperThreshold = 0.0, 0.5
    else:
        shown.ThresholdRange = [0.0, 0.5]
display = Show(shown, view)
colour = next((a for a in ("crack_damage", "damage", "von_mises") if a in arrays), None)
if colour:
    ColorBy(display, ("POINTS", colour))
    if colour != "von_mises":
        GetColorTransferFunction(colour).RescaleTransferFunction(0.0, 1.0)
    display.SetScalarBarVisibility(view, True)
if os.path.exists(os.path.join(here, "particles.pvd")):
    debris = PVDReader(registrationName="particles.pvd",
                       FileName=os.path.join(here, "particles.pvd"))
    glyph = Glyph(registrationName="debris", Input=debris, GlyphType="Sphere")
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0  # the sphere glyph has radius 1/2
    glyph.GlyphMode = "All Points"
    glyph.OrientationArray = ["POINTS", "No orientation array"]
    Show(glyph, view)
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
view.CameraPosition = [1, -1.6, 0.9]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 0, 1]
view.ResetCamera()
if "--time" in sys.argv:
    scene.AnimationTime = float(sys.argv[sys.argv.index("--time") + 1])
Render()
if "--screenshot" in sys.argv:
    SaveScreenshot(sys.argv[sys.argv.index("--screenshot") + 1], view,
                   ImageResolution=[1280, 720])
)py";
    } // namespace

    void
    write_atomically(const std::string &file, const std::string &text)
    {
      const std::string tmp = file + ".tmp";
      {
        std::ofstream out(tmp, std::ios::binary);
        AssertThrow(out, ExcInput("cannot write '" + tmp + "'"));
        out << text;
        out.close();
        AssertThrow(out, ExcInput("error writing '" + tmp + "' (disk full?)"));
      }
      AssertThrow(std::rename(tmp.c_str(), file.c_str()) == 0,
                  ExcInput("cannot rename '" + tmp + "' to '" + file + "'"));
      Manifest::note(file);
    }

    double
    von_mises(const double *s)
    {
      const double p  = (s[0] + s[1] + s[2]) / 3;
      const double d0 = s[0] - p, d1 = s[1] - p, d2 = s[2] - p;
      return std::sqrt(1.5 * (d0 * d0 + d1 * d1 + d2 * d2 +
                              2 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])));
    }

    double
    pressure(const double *s)
    {
      return -(s[0] + s[1] + s[2]) / 3;
    }

    struct Writer::FrameData
    {
      FE_SimplexP<3>                              fe_scalar{1};
      FESystem<3>                                 fe{FE_SimplexP<3>(1), 3};
      MappingFE<3>                                mapping{FE_SimplexP<3>(1)};
      std::vector<std::unique_ptr<DoFHandler<3>>> dof_handlers;
      /** Per body: the node of each dof (dof = 3 * k + component order). */
      std::vector<std::vector<std::pair<unsigned int, unsigned int>>> dof_node;
    };

    Writer::Writer(const OutputParameters &params,
                   const std::string      &directory,
                   const bool              overwrite,
                   State::Setup           &setup,
                   const State::State     &state,
                   const bool              resume)
      : params(params)
      , dir(directory)
      , setup(setup)
      , resuming(resume)
      , frame_data(std::make_unique<FrameData>())
    {
      namespace fs = std::filesystem;
      // The output folder contract (shatter/output/manifest.h): checked
      // and locked here; nothing is removed or written before start().
      {
        std::error_code ec;
        if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
          throw ExcInput(
            "Simulation/Output directory '" + dir +
            "' is a file, not a folder; accepted: a folder (new or "
            "written by an earlier shatter run)");
        fs::create_directories(dir, ec);
        if (ec)
          throw ExcInput("Simulation/Output directory '" + dir +
                         "': cannot create it (" + ec.message() + ")");
        try
          {
            Manifest::lock(dir);
          }
        catch (const std::exception &e)
          {
            throw ExcInput(e.what());
          }
      }
      // What the folder holds besides the manifest and the lock.
      std::vector<std::string> held;
      for (const auto &e : fs::directory_iterator(dir))
        {
          const auto n = e.path().filename().string();
          if (n != Manifest::file_name && n != Manifest::lock_name)
            held.push_back(n);
        }
      if (resume)
        {
          AssertThrow(fs::exists(fs::path(dir) / "checkpoint.bin"),
                      ExcInput("--restart: no checkpoint in '" + dir +
                               "' (checkpoint.bin; see 'Output/Checkpoint "
                               "interval')"));
          Checkpoint::check_regular_file(
            (fs::path(dir) / "checkpoint.bin").string());
        }
      else if (!held.empty() && !overwrite)
        throw ExcInput("output directory '" + dir +
                       "' exists and is not empty; use --overwrite to "
                       "replace what an earlier run wrote there, or set "
                       "Simulation/Output directory");
      else if (!held.empty())
        {
          AssertThrow(Manifest::exists(dir),
                      ExcInput(
                        "--overwrite: '" + dir + "' holds " +
                        std::to_string(held.size()) + " entr" +
                        (held.size() == 1 ? "y" : "ies") + " (" + held[0] +
                        (held.size() > 1 ? ", ..." : "") + ") but no " +
                        Manifest::file_name +
                        ": it was not written by a shatter run (or by one "
                        "older than the manifest), and --overwrite removes "
                        "only what a run recorded; empty the folder yourself "
                        "or choose another Simulation/Output directory"));
          remove_on_start = true;
        }

      hydrodynamic = !state.elements.plastic_strain.empty();
      // Probes: find the element holding each point (barycentric
      // coordinates in the reference configuration).
      const auto &nodes = state.nodes;
      const auto &el    = state.elements;
      for (const auto &p : params.probe_points)
        {
          Probe  probe{p,
                      numbers::invalid_unsigned_int,
                      {{0, 0, 0, 0}},
                      Point<3>()};
          double best = -std::numeric_limits<double>::max();
          for (unsigned int e = 0; e < el.n; ++e)
            {
              // lambda_a = N_a(p) = 1/4 + g_a . (p - centroid) for a P1 tet.
              Point<3> c;
              for (unsigned int a = 0; a < 4; ++a)
                for (unsigned int d = 0; d < 3; ++d)
                  c[d] += 0.25 * nodes.x0[3 * el.nodes[e][a] + d];
              std::array<double, 4> l;
              double                lmin = 1;
              for (unsigned int a = 0; a < 4; ++a)
                {
                  l[a] = 0.25;
                  for (unsigned int d = 0; d < 3; ++d)
                    l[a] += el.grad0[12 * e + 3 * a + d] * (p[d] - c[d]);
                  lmin = std::min(lmin, l[a]);
                }
              if (lmin > best)
                {
                  best              = lmin;
                  probe.element     = e;
                  probe.barycentric = l;
                }
              if (lmin >= 0)
                break;
            }
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int d = 0; d < 3; ++d)
              probe.centroid[d] +=
                0.25 * nodes.x0[3 * el.nodes[probe.element][a] + d];
          AssertThrow(best > -1e-6,
                      ExcInput("Output/Probe points: the point " +
                               Utilities::to_string(p[0]) + ", " +
                               Utilities::to_string(p[1]) + ", " +
                               Utilities::to_string(p[2]) +
                               " is not inside any body"));
          probe_list.push_back(probe);
        }
      if (params.write_frames)
        for (const auto &body : setup.bodies)
          {
            auto dh = std::make_unique<DoFHandler<3>>(*body.tria);
            dh->distribute_dofs(frame_data->fe);
            std::vector<std::pair<unsigned int, unsigned int>> map(
              dh->n_dofs());
            for (const auto &cell : dh->active_cell_iterators())
              for (const auto v : cell->vertex_indices())
                for (unsigned int c = 0; c < 3; ++c)
                  map[cell->vertex_dof_index(v, c)] = {
                    body.vertex_to_node[cell->vertex_index(v)], c};
            frame_data->dof_handlers.push_back(std::move(dh));
            frame_data->dof_node.push_back(std::move(map));
          }
    }

    void
    Writer::start()
    {
      namespace fs = std::filesystem;
      if (remove_on_start)
        Manifest::remove_listed(dir);
      remove_on_start = false;
      Manifest::open(dir, resuming);
      started = true;
      fs::create_directories(fs::path(dir) / "frames");
      // On a restart the files are opened by serialize(), after they were
      // cut back to their length at the checkpoint.
      if (!resuming)
        {
          history.open(dir + "/history.csv");
          AssertThrow(history, ExcInput("cannot write in '" + dir + "'"));
          Manifest::note(dir + "/history.csv");
          log_file.open(dir + "/log.txt");
          Manifest::note(dir + "/log.txt");
          log_file << pending_log << std::flush;
        }
      pending_log.clear();
      const bool resume = resuming;
      if (!probe_list.empty() && !resume)
        {
          probes_file.open(dir + "/probes.csv");
          Manifest::note(dir + "/probes.csv");
          // x, y, z and vx, vy, vz: the centroid of the probe's element,
          // where its (constant) fields live; summary.json lists each
          // probe's requested point, element and centroid at t = 0.
          probes_file << "time,step,probe,element,x,y,z,vx,vy,vz,sxx,syy,szz,"
                         "sxy,sxz,syz,von_mises,pressure,J"
                      << (hydrodynamic ?
                            ",plastic_strain,temperature,damage,failed" :
                            "")
                      << "\n";
        }

      if (params.write_frames && !resume)
        write_atomically(dir + "/open_in_paraview.py", paraview_script);
    }

    void
    Writer::resume_file(std::ofstream      &file,
                        const std::string  &name,
                        const std::uint64_t size)
    {
      namespace fs        = std::filesystem;
      const fs::path path = fs::path(dir) / name;
      if (size == 0 && !fs::exists(path))
        return;
      AssertThrow(fs::exists(path) && fs::file_size(path) >= size,
                  ExcInput("--restart: '" + path.string() +
                           "' is shorter than at the checkpoint; the output "
                           "directory was changed after it"));
      // In a run that goes back to a copy of its state (the global step
      // guard's rollback) the file is open.
      if (file.is_open())
        file.close();
      fs::resize_file(path, size);
      file.open(path, std::ios::app);
      AssertThrow(file, ExcInput("cannot write in '" + dir + "'"));
    }

    std::uint64_t
    Writer::file_size(std::ofstream &file)
    {
      if (!file.is_open())
        return 0;
      file.flush();
      return static_cast<std::uint64_t>(file.tellp());
    }

    Writer::~Writer()
    {
      for (std::ofstream *f :
           {&history, &probes_file, &fragments_file, &log_file})
        if (f->is_open())
          f->close();
      Manifest::close(dir);
      Manifest::release(dir);
    }

    void
    Writer::flush()
    {
      for (std::ofstream *f : {&history,
                               &probes_file,
                               &fragments_file,
                               &bodies_file,
                               &contact_file,
                               &cloud_file})
        if (f->is_open())
          f->flush();
    }

    void
    Writer::write_render_state(const State::State              &state,
                               const double                     t,
                               const unsigned int               step,
                               const std::vector<unsigned int> &particle_nodes,
                               const std::vector<double>       &radii)
    {
      if (!params.write_render_states)
        return;
      namespace fs            = std::filesystem;
      const auto       &nodes = state.nodes;
      const auto       &el    = state.elements;
      const std::string rd    = dir + "/render";
      if (!render_mesh_written)
        {
          fs::create_directories(rd);
          StateFile m;
          m.add("x0", nodes.x0);
          std::vector<std::uint32_t> tets(4 * el.n), body(el.n),
            node_body(nodes.n);
          for (unsigned int e = 0; e < el.n; ++e)
            {
              for (unsigned int a = 0; a < 4; ++a)
                tets[4 * e + a] = el.nodes[e][a];
              body[e] = el.body[e];
            }
          for (unsigned int i = 0; i < nodes.n; ++i)
            node_body[i] = nodes.body[i];
          m.add("tets", tets);
          m.add("element_body", body);
          m.add("node_body", node_body);
          // The nodes' masses (lumped, for the radiograph's areal density).
          m.add("node_mass", nodes.mass);
          m.add("scene_hash", std::vector<std::uint32_t>{scene_hash});
          m.write(rd + "/mesh.bin");
          render_mesh_written = true;
        }
      StateFile s;
      s.add("time", std::vector<double>{t});
      s.add("step", std::vector<std::uint32_t>{step});
      s.add("scene_hash", std::vector<std::uint32_t>{scene_hash});
      s.add("x", nodes.x);
      s.add("v", nodes.v);
      // The renderer splits broken elements: failed (eroded) and fully
      // cracked ones (a fragment boundary that still carries compression).
      std::vector<std::uint8_t> failed(el.n, 0);
      for (unsigned int e = 0; e < el.n; ++e)
        failed[e] = el.broken(e);
      s.add("failed", failed);
      std::vector<std::uint8_t> p(nodes.n, 0);
      std::vector<double>       r(nodes.n, 0.);
      for (unsigned int k = 0; k < particle_nodes.size(); ++k)
        {
          p[particle_nodes[k]] = 1;
          r[particle_nodes[k]] = radii[k];
        }
      // Loose nodes (every element around them broken, not all eroded) are
      // debris pieces of their own: drawn as particles, with the radius of
      // their share of the volume.
      if (!el.cracked.empty())
        for (unsigned int i = 0; i < nodes.n; ++i)
          if (!p[i] && nodes.slot_offset[i] < nodes.slot_offset[i + 1])
            {
              bool   loose  = true;
              double volume = 0;
              for (unsigned int q = nodes.slot_offset[i];
                   q < nodes.slot_offset[i + 1];
                   ++q)
                {
                  const unsigned int e = nodes.slots[q] / 4;
                  loose                = loose && failed[e];
                  volume += 0.25 * el.volume0[e];
                }
              if (loose)
                {
                  p[i] = 1;
                  r[i] = std::cbrt(3 * volume / (4 * M_PI));
                }
            }
      s.add("particle", p);
      s.add("radius", r);
      // Nodal damage: the volume-weighted mean of the elements' damage (1
      // for a failed element).
      std::vector<double> damage(nodes.n, 0.), w(nodes.n, 0.);
      for (unsigned int e = 0; e < el.n; ++e)
        {
          const double d = failed[e] ? 1. :
                           !el.crack_damage.empty() ?
                                       el.crack_damage[e] :
                                       (el.damage.empty() ? 0. : el.damage[e]);
          for (const auto i : el.nodes[e])
            {
              damage[i] += el.volume0[e] * d;
              w[i] += el.volume0[e];
            }
        }
      for (unsigned int i = 0; i < nodes.n; ++i)
        damage[i] = w[i] > 0 ? damage[i] / w[i] : 0.;
      s.add("damage", damage);
      char name[32];
      std::snprintf(name, sizeof(name), "/state_%04u.bin", n_render_states++);
      s.write(rd + name);
    }

    void
    Writer::write_particles(const State::State              &state,
                            const std::vector<unsigned int> &particle_nodes,
                            const std::vector<double>       &radii,
                            const std::vector<double>       &specific_energy,
                            const std::vector<double>       &temperature)
    {
      if (!params.write_frames || frame_times.empty())
        return;
      const unsigned int frame = frame_times.size() - 1;
      const auto        &nodes = state.nodes;
      const std::size_t  n     = particle_nodes.size();
      // VTK XML PolyData, raw appended binary (UInt64 block headers).
      std::vector<float>         x(3 * n), v(3 * n), r(n), u(n, 0.f), T(n, 0.f);
      std::vector<std::uint32_t> node(n), body(n);
      std::vector<std::int64_t>  conn(n), offs(n);
      for (std::size_t k = 0; k < n; ++k)
        {
          const unsigned int i = particle_nodes[k];
          for (unsigned int d = 0; d < 3; ++d)
            {
              x[3 * k + d] = static_cast<float>(nodes.x[3 * i + d]);
              v[3 * k + d] = static_cast<float>(nodes.v[3 * i + d]);
            }
          r[k] = static_cast<float>(radii[k]);
          if (k < specific_energy.size())
            u[k] = static_cast<float>(specific_energy[k]);
          if (k < temperature.size())
            T[k] = static_cast<float>(temperature[k]);
          node[k] = i;
          body[k] = nodes.body.empty() ? 0 : nodes.body[i];
          conn[k] = static_cast<std::int64_t>(k);
          offs[k] = static_cast<std::int64_t>(k + 1);
        }
      struct Block
      {
        const char   *name, *type;
        unsigned int  components;
        const void   *data;
        std::uint64_t bytes;
      };
      const std::vector<Block> point_data = {
        {"radius", "Float32", 1, r.data(), 4 * n},
        {"velocity", "Float32", 3, v.data(), 12 * n},
        {"node", "UInt32", 1, node.data(), 4 * n},
        {"body", "UInt32", 1, body.data(), 4 * n},
        {"specific_internal_energy", "Float32", 1, u.data(), 4 * n},
        {"temperature", "Float32", 1, T.data(), 4 * n}};
      std::ostringstream head;
      std::uint64_t      offset = 0;
      auto               array  = [&](const Block &b) {
        head << "<DataArray type=\"" << b.type << "\" Name=\"" << b.name
             << "\" NumberOfComponents=\"" << b.components
             << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
        offset += 8 + b.bytes;
      };
      head
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
           "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n"
        << "<FieldData><DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" "
           "format=\"ascii\">"
        << std::setprecision(17) << frame_times.back()
        << "</DataArray></FieldData>\n"
        << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
        << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
        << "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
      for (const auto &b : point_data)
        array(b);
      head << "</PointData>\n<Points>\n";
      const Block points{"Points", "Float32", 3, x.data(), 12 * n};
      array(points);
      head << "</Points>\n<Verts>\n";
      const Block connectivity{"connectivity", "Int64", 1, conn.data(), 8 * n};
      const Block offsets{"offsets", "Int64", 1, offs.data(), 8 * n};
      array(connectivity);
      array(offsets);
      head
        << "</Verts>\n</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
      std::string text = head.str();
      for (const Block *b : {&point_data[0],
                             &point_data[1],
                             &point_data[2],
                             &point_data[3],
                             &point_data[4],
                             &point_data[5],
                             &points,
                             &connectivity,
                             &offsets})
        {
          text.append(reinterpret_cast<const char *>(&b->bytes), 8);
          text.append(static_cast<const char *>(b->data), b->bytes);
        }
      text += "\n</AppendedData>\n</VTKFile>\n";
      std::ostringstream name;
      name << "frames/particles_" << std::setw(5) << std::setfill('0') << frame
           << ".vtp";
      write_atomically(dir + "/" + name.str(), text);
      particle_frames.push_back(frame);

      std::ostringstream pvd;
      pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
             "version=\"0.1\">\n<Collection>\n";
      for (const unsigned int f : particle_frames)
        {
          std::ostringstream file;
          file << "frames/particles_" << std::setw(5) << std::setfill('0') << f
               << ".vtp";
          pvd << "  <DataSet timestep=\"" << std::setprecision(12)
              << frame_times[f] << "\" file=\"" << file.str() << "\"/>\n";
        }
      pvd << "</Collection>\n</VTKFile>\n";
      write_atomically(dir + "/particles.pvd", pvd.str());
    }

    void
    Writer::log(const std::string &line)
    {
      if (!started)
        {
          // Before start() nothing is written: the lines wait.
          if (!resuming)
            pending_log += line + '\n';
        }
      else if (log_file)
        log_file << line << '\n' << std::flush;
    }

    bool
    Writer::write_frame(const State::State &state,
                        const double        t,
                        const unsigned int  step,
                        const bool          last)
    {
      if (frame_times.empty() || frame_times.back() != t)
        frame_times.push_back(t);
      const unsigned int frame = frame_times.size() - 1;
      if (!params.write_frames ||
          (!field_frames.empty() && field_frames.back() == frame))
        return false;
      const double interval = params.field_output_interval;
      if (!(last || interval == 0 || field_frames.empty() ||
            t >= frame_times[field_frames.back()] + interval * (1 - 1e-9)))
        return false;
      field_frames.push_back(frame);
      const auto &nodes = state.nodes;
      const auto &el    = state.elements;

      std::ostringstream pvd;
      for (unsigned int b = 0; b < setup.bodies.size(); ++b)
        {
          auto &body = setup.bodies[b];
          // Frames show the current configuration: move the vertices.
          for (const auto &cell : body.tria->active_cell_iterators())
            for (const auto v : cell->vertex_indices())
              {
                const unsigned int k =
                  body.vertex_to_node[cell->vertex_index(v)];
                for (unsigned int d = 0; d < 3; ++d)
                  cell->vertex(v)[d] = nodes.x[3 * k + d];
              }

          const auto    &dh  = *frame_data->dof_handlers[b];
          const auto    &map = frame_data->dof_node[b];
          Vector<double> displacement(dh.n_dofs()), velocity(dh.n_dofs());
          for (unsigned int i = 0; i < dh.n_dofs(); ++i)
            {
              const auto [k, c] = map[i];
              displacement[i]   = nodes.x[3 * k + c] - nodes.x0[3 * k + c];
              velocity[i]       = nodes.v[3 * k + c];
            }
          const unsigned int n_cells  = body.element_end - body.element_begin;
          static const char *names[6] = {"stress_xx",
                                         "stress_yy",
                                         "stress_zz",
                                         "stress_xy",
                                         "stress_xz",
                                         "stress_yz"};
          std::vector<Vector<double>> stress(6, Vector<double>(n_cells));
          Vector<double>              vm(n_cells), p(n_cells), J(n_cells);
          for (unsigned int c = 0; c < n_cells; ++c)
            {
              const unsigned int e = body.cell_to_element[c];
              const double      *s = &el.stress[6 * e];
              for (unsigned int k = 0; k < 6; ++k)
                stress[k][c] = s[k];
              vm[c] = von_mises(s);
              p[c]  = pressure(s);
              J[c]  = el.jacobian[e];
            }

          DataOut<3> data_out;
          data_out.attach_dof_handler(dh);
          const std::vector<
            DataComponentInterpretation::DataComponentInterpretation>
            vector_kind(
              3, DataComponentInterpretation::component_is_part_of_vector);
          data_out.add_data_vector(displacement,
                                   std::vector<std::string>(3, "displacement"),
                                   DataOut<3>::type_dof_data,
                                   vector_kind);
          data_out.add_data_vector(velocity,
                                   std::vector<std::string>(3, "velocity"),
                                   DataOut<3>::type_dof_data,
                                   vector_kind);
          for (unsigned int k = 0; k < 6; ++k)
            data_out.add_data_vector(stress[k],
                                     names[k],
                                     DataOut<3>::type_cell_data);
          data_out.add_data_vector(vm, "von_mises", DataOut<3>::type_cell_data);
          data_out.add_data_vector(p, "pressure", DataOut<3>::type_cell_data);
          data_out.add_data_vector(J,
                                   "volume_ratio",
                                   DataOut<3>::type_cell_data);
          // The hydrodynamic state, when the scene has it.
          std::vector<std::pair<std::string, Vector<double>>> hydro;
          if (!el.plastic_strain.empty())
            {
              const std::vector<
                std::pair<std::string, const std::vector<double> *>>
                fields = {{"plastic_strain", &el.plastic_strain},
                          {"temperature", &el.temperature},
                          {"damage", &el.damage},
                          {"fracture", &el.fracture},
                          {"specific_internal_energy", &el.energy}};
              for (const auto &[name, values] : fields)
                {
                  Vector<double> v(n_cells);
                  for (unsigned int c = 0; c < n_cells; ++c)
                    v[c] = (*values)[body.cell_to_element[c]];
                  hydro.emplace_back(name, v);
                }
              Vector<double> failed(n_cells);
              for (unsigned int c = 0; c < n_cells; ++c)
                failed[c] = el.failed[body.cell_to_element[c]];
              hydro.emplace_back("failed", failed);
              if (!el.crack_damage.empty())
                {
                  Vector<double> d(n_cells);
                  for (unsigned int c = 0; c < n_cells; ++c)
                    d[c] = el.crack_damage[body.cell_to_element[c]];
                  hydro.emplace_back("crack_damage", d);
                }
            }
          for (const auto &[name, v] : hydro)
            data_out.add_data_vector(v, name, DataOut<3>::type_cell_data);
          data_out.build_patches(frame_data->mapping);
          DataOutBase::VtkFlags flags(t, frame);
          flags.compression_level = DataOutBase::VtkFlags::best_speed;
          data_out.set_flags(flags);

          std::ostringstream name;
          name << "frames/" << body.name << "_" << std::setw(5)
               << std::setfill('0') << frame << ".vtu";
          std::ostringstream text;
          data_out.write_vtu(text);
          write_atomically(dir + "/" + name.str(), text.str());
          (void)step;
        }

      // The collection of all frames so far, one part per body.
      pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
             "version=\"0.1\">\n<Collection>\n";
      for (const unsigned int f : field_frames)
        for (unsigned int b = 0; b < setup.bodies.size(); ++b)
          {
            std::ostringstream name;
            name << "frames/" << setup.bodies[b].name << "_" << std::setw(5)
                 << std::setfill('0') << f << ".vtu";
            pvd << "  <DataSet timestep=\"" << std::setprecision(12)
                << frame_times[f] << "\" part=\"" << b << "\" file=\""
                << name.str() << "\"/>\n";
          }
      pvd << "</Collection>\n</VTKFile>\n";
      write_atomically(dir + "/frames.pvd", pvd.str());
      return true;
    }

    void
    Writer::write_cloud(const unsigned int step, const CloudMeasurement &m)
    {
      if (!cloud_file.is_open())
        {
          cloud_file.open(dir + "/cloud.csv");
          Manifest::note(dir + "/cloud.csv");
          AssertThrow(cloud_file, ExcInput("cannot write in '" + dir + "'"));
          cloud_file
            << "time,step,hole_diameter,leading_edge,axial_velocity,radial_velocity,"
               "mass,kinetic,particles,molten_fraction,fast_fraction\n";
        }
      cloud_file << std::setprecision(10) << m.time << ',' << step << ','
                 << m.hole_diameter << ',' << m.leading_edge << ','
                 << m.axial_velocity << ',' << m.radial_velocity << ','
                 << m.mass << ',' << m.kinetic << ',' << m.particles << ','
                 << m.molten_fraction << ',' << m.fast_fraction << '\n';
      cloud_file.flush();
    }

    void
    Writer::write_fragments(const double                         t,
                            const unsigned int                   step,
                            const Particles::FragmentStatistics &f)
    {
      if (!fragments_file.is_open())
        {
          fragments_file.open(dir + "/fragments.csv");
          Manifest::note(dir + "/fragments.csv");
          AssertThrow(fragments_file,
                      ExcInput("cannot write in '" + dir + "'"));
          fragments_file
            << "time,step,fragments,mesh_fragments,particles,loose_nodes,"
               "particle_fraction,largest_mass_fraction,"
               "cumulative_mass_exponent";
          for (unsigned int k = 1; k <= 10; ++k)
            fragments_file << ",fraction_" << k;
          fragments_file << '\n';
        }
      fragments_file << std::setprecision(10) << t << ',' << step << ','
                     << f.n_fragments << ',' << f.n_mesh_fragments << ','
                     << f.n_particles << ',' << f.n_loose_nodes << ','
                     << f.particle_fraction() << ',' << f.largest_fraction
                     << ',' << f.exponent;
      for (unsigned int k = 0; k < 10; ++k)
        fragments_file << ',' << f.fraction(k);
      fragments_file << '\n';
      fragments_file.flush();
    }

    void
    Writer::write_fragment_masses(const Particles::FragmentStatistics &f) const
    {
      std::ostringstream out;
      out << "rank,mass,mass_fraction,count_at_least,kind\n"
          << std::setprecision(10);
      // Equal masses share the count of the last of them: N(>= m).
      for (unsigned int k = 0; k < f.masses.size(); ++k)
        {
          unsigned int last = k;
          while (last + 1 < f.masses.size() &&
                 f.masses[last + 1] == f.masses[k])
            ++last;
          const char kind = k < f.kinds.size() ? f.kinds[k] : '?';
          out << k + 1 << ',' << f.masses[k] << ',' << f.fraction(k) << ','
              << last + 1 << ','
              << (kind == 'm' ? "mesh" :
                  kind == 'p' ? "particle" :
                  kind == 'n' ? "node" :
                                "?")
              << '\n';
        }
      write_atomically(dir + "/fragment_masses.csv", out.str());
    }

    void
    Writer::write_history(const State::EnergyBalance &e)
    {
      if (!history_header_written)
        {
          history << "time,step,dt,kinetic,internal,eroded_internal,"
                     "gravitational,contact_energy,friction_dissipation,"
                     "particle_potential,particle_creation,particles,"
                     "external_work,total,energy_error,mass,momentum_x,"
                     "momentum_y,momentum_z";
          for (const auto &n : plane_names)
            history << ',' << n << "_fx," << n << "_fy," << n << "_fz";
          history << '\n';
          history_header_written = true;
        }
      history << std::setprecision(10) << e.time << ',' << e.step << ',' << e.dt
              << ',' << e.kinetic << ',' << e.internal << ',' << e.eroded << ','
              << e.gravitational << ',' << e.contact << ',' << e.friction << ','
              << e.particle_potential << ',' << e.particle_creation << ','
              << e.particles << ',' << e.external_work << ',' << e.total()
              << ',' << e.error() << ',' << e.mass << ',' << e.momentum[0]
              << ',' << e.momentum[1] << ',' << e.momentum[2];
      for (unsigned int k = 0; k < 3 * plane_names.size(); ++k)
        history << ',' << (k < e.plane_force.size() ? e.plane_force[k] : 0.);
      history << '\n';
    }

    std::vector<Writer::BodySums>
    Writer::body_sums(const State::State              &state,
                      const State::Setup              &setup,
                      const std::vector<std::uint8_t> *particle,
                      const std::vector<double>       &internal,
                      const std::vector<double>       &eroded)
    {
      const auto           &nodes = state.nodes;
      std::vector<BodySums> sums(setup.bodies.size());
      for (unsigned int b = 0; b < setup.bodies.size(); ++b)
        {
          const auto &body = setup.bodies[b];
          auto       &s    = sums[b];
          for (unsigned int i = body.node_begin; i < body.node_end; ++i)
            {
              const double m = nodes.mass[i];
              s.mass += m;
              for (unsigned int d = 0; d < 3; ++d)
                {
                  s.momentum[d] += m * nodes.v[3 * i + d];
                  s.kinetic +=
                    0.5 * m * nodes.v[3 * i + d] * nodes.v[3 * i + d];
                }
              if (particle && i < particle->size())
                s.particles += (*particle)[i];
            }
          s.internal = internal[b] - eroded[b];
          s.eroded   = eroded[b];
        }
      return sums;
    }

    void
    Writer::write_bodies(const double                 t,
                         const unsigned int           step,
                         const std::vector<BodySums> &sums)
    {
      if (!bodies_file.is_open())
        {
          bodies_file.open(dir + "/bodies.csv");
          Manifest::note(dir + "/bodies.csv");
          AssertThrow(bodies_file, ExcInput("cannot write in '" + dir + "'"));
          bodies_file
            << "time,step,body,mass,momentum_x,momentum_y,momentum_z,kinetic,"
               "internal,eroded_internal,particles\n";
        }
      bodies_file << std::setprecision(10);
      for (unsigned int b = 0; b < sums.size() && b < setup.bodies.size(); ++b)
        {
          const auto &s = sums[b];
          bodies_file << t << ',' << step << ',' << setup.bodies[b].name << ','
                      << s.mass << ',' << s.momentum[0] << ',' << s.momentum[1]
                      << ',' << s.momentum[2] << ',' << s.kinetic << ','
                      << s.internal << ',' << s.eroded << ',' << s.particles
                      << '\n';
        }
    }

    void
    Writer::write_contact_forces(const double                    t,
                                 const unsigned int              step,
                                 const std::vector<std::string> &names,
                                 const std::vector<double>      &force)
    {
      if (!contact_file.is_open())
        {
          contact_file.open(dir + "/contact_forces.csv");
          Manifest::note(dir + "/contact_forces.csv");
          AssertThrow(contact_file, ExcInput("cannot write in '" + dir + "'"));
          contact_file << "time,step,interface,fx,fy,fz,magnitude\n";
        }
      contact_was_active.resize(names.size(), 0);
      contact_file << std::setprecision(10);
      for (unsigned int k = 0; k < names.size(); ++k)
        {
          const double *f = 3 * k + 2 < force.size() ? &force[3 * k] : nullptr;
          const bool    active = f && (f[0] != 0 || f[1] != 0 || f[2] != 0);
          if (active || contact_was_active[k])
            {
              const double fx = f ? f[0] : 0, fy = f ? f[1] : 0,
                           fz = f ? f[2] : 0;
              contact_file << t << ',' << step << ",\"" << names[k] << "\","
                           << fx << ',' << fy << ',' << fz << ','
                           << std::sqrt(fx * fx + fy * fy + fz * fz) << '\n';
            }
          contact_was_active[k] = active;
        }
    }

    void
    Writer::write_probes(const State::State &state,
                         const double        t,
                         const unsigned int  step)
    {
      if (probe_list.empty())
        return;
      const auto &nodes = state.nodes;
      const auto &el    = state.elements;
      for (unsigned int k = 0; k < probe_list.size(); ++k)
        {
          const auto &pr   = probe_list[k];
          const auto &n    = el.nodes[pr.element];
          double      x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int d = 0; d < 3; ++d)
              {
                x[d] += 0.25 * nodes.x[3 * n[a] + d];
                v[d] += 0.25 * nodes.v[3 * n[a] + d];
              }
          const double *s = &el.stress[6 * pr.element];
          probes_file << std::setprecision(10) << t << ',' << step << ',' << k
                      << ',' << pr.element;
          for (unsigned int d = 0; d < 3; ++d)
            probes_file << ',' << x[d];
          for (unsigned int d = 0; d < 3; ++d)
            probes_file << ',' << v[d];
          for (unsigned int c = 0; c < 6; ++c)
            probes_file << ',' << s[c];
          probes_file << ',' << von_mises(s) << ',' << pressure(s) << ','
                      << el.jacobian[pr.element];
          if (!el.plastic_strain.empty())
            probes_file << ',' << el.plastic_strain[pr.element] << ','
                        << el.temperature[pr.element] << ','
                        << el.damage[pr.element] << ','
                        << int(el.failed[pr.element]);
          probes_file << '\n';
        }
    }
  } // namespace Output
} // namespace shatter
