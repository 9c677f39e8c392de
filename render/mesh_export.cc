#include "mesh_export.h"

#include <shatter/output/manifest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace shatter
{
  namespace Render
  {
    namespace
    {
      /** Area-weighted vertex normals of one piece (unit, or 0). */
      std::vector<float>
      vertex_normals(const ExportPiece &p)
      {
        std::vector<double> n(p.x.size(), 0.);
        for (std::size_t t = 0; t + 2 < p.triangles.size(); t += 3)
          {
            const float *a    = &p.x[3 * p.triangles[t]],
                        *b    = &p.x[3 * p.triangles[t + 1]],
                        *c    = &p.x[3 * p.triangles[t + 2]];
            const double u[3] = {double(b[0]) - a[0],
                                 double(b[1]) - a[1],
                                 double(b[2]) - a[2]};
            const double v[3] = {double(c[0]) - a[0],
                                 double(c[1]) - a[1],
                                 double(c[2]) - a[2]};
            // The cross product's length is twice the area: area weights.
            const double f[3] = {u[1] * v[2] - u[2] * v[1],
                                 u[2] * v[0] - u[0] * v[2],
                                 u[0] * v[1] - u[1] * v[0]};
            for (unsigned int k = 0; k < 3; ++k)
              for (unsigned int d = 0; d < 3; ++d)
                n[3 * p.triangles[t + k] + d] += f[d];
          }
        std::vector<float> out(n.size());
        for (std::size_t v = 0; v + 2 < n.size(); v += 3)
          {
            const double l = std::sqrt(n[v] * n[v] + n[v + 1] * n[v + 1] +
                                       n[v + 2] * n[v + 2]);
            for (unsigned int d = 0; d < 3; ++d)
              out[v + d] = l > 0 ? static_cast<float>(n[v + d] / l) : 0.f;
          }
        return out;
      }

      unsigned char
      byte(const float c)
      {
        return static_cast<unsigned char>(
          std::lround(255 * std::min(1.f, std::max(0.f, c))));
      }

      /** Write @p text to a temporary file and rename it over @p file: a
       *  reader never sees half a frame. */
      void
      commit(const std::string &tmp,
             const std::string &file,
             std::ofstream     &out)
      {
        out.close();
        if (!out)
          throw std::runtime_error("cannot write '" + file + "'");
        std::filesystem::rename(tmp, file);
        Output::Manifest::note(file);
      }

      template <class T>
      void
      put(std::ofstream &out, const T value)
      {
        // PLY binary_little_endian; x86 and ARM Linux are little-endian.
        out.write(reinterpret_cast<const char *>(&value), sizeof(T));
      }
    } // namespace

    void
    write_ply(const ExportFrame &frame, const std::string &file)
    {
      std::size_t n_vertices = 0, n_faces = 0;
      for (const auto &p : frame.pieces)
        {
          n_vertices += p.x.size() / 3;
          n_faces += p.triangles.size() / 3;
        }
      const std::string tmp = file + ".tmp";
      std::ofstream     out(tmp, std::ios::binary);
      out << "ply\nformat binary_little_endian 1.0\n"
          << "comment shatter frame " << frame.index << " at t = " << frame.time
          << " s: fragment and debris surfaces [m]\n"
          << "comment piece: fragment index of the frame, or fragments + node "
             "number for a debris particle; particle: 1 for debris\n"
          << "element vertex " << n_vertices << "\n"
          << "property float x\nproperty float y\nproperty float z\n"
          << "property float nx\nproperty float ny\nproperty float nz\n"
          << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
          << "element face " << n_faces << "\n"
          << "property list uchar int vertex_indices\n"
          << "property int piece\nproperty uchar particle\nend_header\n";
      for (const auto &p : frame.pieces)
        {
          const auto n = vertex_normals(p);
          for (std::size_t v = 0; v < p.x.size() / 3; ++v)
            {
              for (unsigned int d = 0; d < 3; ++d)
                put(out, p.x[3 * v + d]);
              for (unsigned int d = 0; d < 3; ++d)
                put(out, n[3 * v + d]);
              for (unsigned int d = 0; d < 3; ++d)
                put(out, byte(p.colour[d]));
            }
        }
      std::int32_t offset = 0;
      for (const auto &p : frame.pieces)
        {
          for (std::size_t t = 0; t + 2 < p.triangles.size(); t += 3)
            {
              put(out, static_cast<unsigned char>(3));
              for (unsigned int k = 0; k < 3; ++k)
                put(out,
                    static_cast<std::int32_t>(offset + p.triangles[t + k]));
              put(out, static_cast<std::int32_t>(p.id));
              put(out, static_cast<unsigned char>(p.particle));
            }
          offset += static_cast<std::int32_t>(p.x.size() / 3);
        }
      commit(tmp, file, out);
    }

    void
    write_obj(const ExportFrame &frame, const std::string &file)
    {
      namespace fs = std::filesystem;
      // One material per body colour.
      std::map<std::uint32_t, std::array<float, 3>> materials;
      for (const auto &p : frame.pieces)
        materials.emplace(p.body, p.colour);
      const fs::path mtl = fs::path(file).replace_extension(".mtl");
      {
        const std::string tmp = mtl.string() + ".tmp";
        std::ofstream     out(tmp);
        out << "# shatter: a material per body\n";
        for (const auto &[body, c] : materials)
          out << "newmtl body_" << body << "\nKd " << c[0] << ' ' << c[1] << ' '
              << c[2] << "\nKa 0 0 0\nKs 0.1 0.1 0.1\nNs 20\nillum 2\n";
        commit(tmp, mtl.string(), out);
      }
      const std::string tmp = file + ".tmp";
      std::ofstream     out(tmp);
      char              line[128];
      out << "# shatter frame " << frame.index << " at t = " << frame.time
          << " s: fragment and debris surfaces [m]\n"
          << "mtllib " << mtl.filename().string() << "\n";
      std::size_t offset = 1;
      for (const auto &p : frame.pieces)
        {
          const auto n = vertex_normals(p);
          out << "o " << (p.particle ? "particle_" : "fragment_") << p.id
              << "\nusemtl body_" << p.body << "\n";
          for (std::size_t v = 0; v < p.x.size() / 3; ++v)
            {
              std::snprintf(line,
                            sizeof(line),
                            "v %.7g %.7g %.7g\n",
                            p.x[3 * v],
                            p.x[3 * v + 1],
                            p.x[3 * v + 2]);
              out << line;
            }
          for (std::size_t v = 0; v < n.size() / 3; ++v)
            {
              std::snprintf(line,
                            sizeof(line),
                            "vn %.5f %.5f %.5f\n",
                            n[3 * v],
                            n[3 * v + 1],
                            n[3 * v + 2]);
              out << line;
            }
          for (std::size_t t = 0; t + 2 < p.triangles.size(); t += 3)
            {
              const std::size_t a = offset + p.triangles[t],
                                b = offset + p.triangles[t + 1],
                                c = offset + p.triangles[t + 2];
              std::snprintf(line,
                            sizeof(line),
                            "f %zu//%zu %zu//%zu %zu//%zu\n",
                            a,
                            a,
                            b,
                            b,
                            c,
                            c);
              out << line;
            }
          offset += p.x.size() / 3;
        }
      commit(tmp, file, out);
    }

    double
    enclosed_volume(const ExportFrame &frame)
    {
      double V = 0;
      for (const auto &p : frame.pieces)
        for (std::size_t t = 0; t + 2 < p.triangles.size(); t += 3)
          {
            const float *a = &p.x[3 * p.triangles[t]],
                        *b = &p.x[3 * p.triangles[t + 1]],
                        *c = &p.x[3 * p.triangles[t + 2]];
            V += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
                  double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
                  double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
                 6;
          }
      return V;
    }
  } // namespace Render
} // namespace shatter
