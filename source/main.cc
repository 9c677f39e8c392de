// shatter: run a scene described by a parameter file.
#include <deal.II/base/multithread_info.h>

#include <shatter/base/exceptions.h>
#include <shatter/scene/all_parameters.h>
#include <shatter/time/simulator.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

using namespace dealii;

namespace
{
  /**
   * 'Render/Render after run': shatter-render, the renderer next to this
   * executable (the build directory), on the run's output folder.  It is
   * exec'd from a shell whose parent is this process, which still holds the
   * folder's lock (Output::Manifest::lock) through @p simulator.
   */
  void
  render_after_run(shatter::Time::Simulator &simulator)
  {
    namespace fs              = std::filesystem;
    const std::string &folder = simulator.writer().directory();
    std::error_code    ec;
    const fs::path     exe      = fs::read_symlink("/proc/self/exe", ec);
    const fs::path     renderer = exe.parent_path() / "shatter-render";
    if (ec || !fs::exists(renderer))
      simulator.log("warning: 'Render/Render after run' is set but "
                    "shatter-render is not next to this executable (built "
                    "with SHATTER_WITH_RENDER=OFF?); run it by hand on " +
                    folder);
    else
      {
        simulator.log("render: " + renderer.string() + " " + folder);
        const std::string cmd =
          "exec '" + renderer.string() + "' '" + folder + "'";
        if (std::system(cmd.c_str()) != 0)
          simulator.log("warning: shatter-render failed on " + folder);
      }
  }

  const char *usage = R"(usage: shatter [options] SCENE.prm

Runs the scene described by the parameter file SCENE.prm and writes its
outputs (frames.pvd + frames/*.vtu, history.csv, probes.csv, summary.json,
log.txt, fragments.csv when elements can fail, render/state_NNNN.bin with
'Output/Write render states') to the directory named by 'Simulation/Output
directory'.  'Render/Render after run' then runs shatter-render on it
(images/frame_NNNN.png).

options:
  --help                   this text
  --print-parameters       print every entry with its documentation, unit and
                           default (with SCENE.prm: for that scene's bodies,
                           materials, boundary conditions and rigid planes)
                           and exit
  --set "Sub/Entry=value"  override an entry of the file (repeatable), e.g.
                           --set "Simulation/End time=1e-4"
                           --set "Scene/Resolution=paper"
                           --set "Body bar/Mesh/Element size=0.002"
  --threads N              number of threads (default: all cores)
  --overwrite              remove what the previous run wrote into the output
                           directory (its .shatter-manifest), once the scene
                           is checked and meshed; the user's own files stay
  --restart OUTPUT_DIR     continue the run of OUTPUT_DIR from its checkpoint
                           (not with --overwrite)
                           (OUTPUT_DIR/checkpoint.bin, written every
                           'Output/Checkpoint interval' steps or 'Output/
                           Checkpoint wall interval' seconds and on SIGINT or
                           SIGTERM); the continued run is bitwise identical
                           to an uninterrupted one with the same threads
  --quiet                  print nothing but errors

exit status: 0 done, 1 bad input (the message names file, line and entry),
             2 bad command line, 3 the solution blew up (diagnostic.txt in the
             output directory names element, time and cause), 4 internal
             error, 5 interrupted (SIGINT/SIGTERM) after writing a checkpoint:
             resume with --restart OUTPUT_DIR

See doc/user-guide.md for how to write a scene and what each output means.
)";
} // namespace

int
main(int argc, char **argv)
{
  using namespace shatter;
  std::string              scene;
  std::vector<std::string> overrides;
  bool                     print   = false;
  unsigned int             threads = 0;
  Time::RunOptions         options;
  for (int i = 1; i < argc; ++i)
    {
      const std::string a    = argv[i];
      auto              need = [&](const char *what) -> std::string {
        if (i + 1 >= argc)
          {
            std::cerr << "shatter: " << a << " needs " << what << "\n";
            std::exit(2);
          }
        return argv[++i];
      };
      if (a == "--help" || a == "-h")
        {
          std::cout << usage;
          return 0;
        }
      else if (a == "--print-parameters")
        print = true;
      else if (a == "--set")
        overrides.push_back(need("\"Subsection/Entry=value\""));
      else if (a == "--threads")
        {
          const std::string n   = need("a number");
          char             *end = nullptr;
          errno                 = 0;
          const long k          = std::strtol(n.c_str(), &end, 10);
          // strtol saturates an overflow to LONG_MAX (a huge count became 2
          // threads silently): a count beyond 4096 is refused.
          if (n.empty() || *end != '\0' || k < 1 || errno == ERANGE || k > 4096)
            {
              std::cerr
                << "shatter: --threads needs an integer from 1 to 4096, got '"
                << n << "'\n";
              return 2;
            }
          threads = k;
        }
      else if (a == "--overwrite")
        options.overwrite = true;
      else if (a == "--restart")
        {
          // Continue the run of OUTPUT_DIR from its checkpoint.
          const std::string dir = need("the output directory of the run");
          overrides.push_back("Simulation/Output directory=" + dir);
          options.restart = true;
        }
      else if (a == "--quiet")
        options.verbose = false;
      else if (!a.empty() && a[0] == '-')
        {
          std::cerr << "shatter: unknown option '" << a << "'\n" << usage;
          return 2;
        }
      else if (scene.empty())
        scene = a;
      else
        {
          std::cerr << "shatter: more than one scene file given ('" << scene
                    << "', '" << a << "')\n";
          return 2;
        }
    }

  try
    {
      if (threads > 0)
        dealii::MultithreadInfo::set_thread_limit(threads);
      if (print)
        {
          if (scene.empty())
            AllParameters::print(std::cout, nullptr);
          else
            {
              const Parameters::InputFile input(scene, overrides);
              AllParameters::print(std::cout, &input);
            }
          return 0;
        }
      if (scene.empty())
        {
          std::cerr << usage;
          return 2;
        }
      if (options.restart && options.overwrite)
        {
          std::cerr
            << "shatter: --restart continues the run in its output folder and "
               "--overwrite would remove that run's files, its checkpoint "
               "among them; give one of the two\n";
          return 2;
        }
      const Parameters::InputFile input(scene, overrides);
      const AllParameters         params = AllParameters::read(input);
      Time::Simulator             simulator(params, options);
      simulator.setup();
      simulator.run();
      if (params.render.render_after_run && params.output.write_render_states)
        render_after_run(simulator);
    }
  catch (const ExcInput &e)
    {
      std::cerr << "shatter: " << message_of(e) << std::endl;
      return 1;
    }
  catch (const ExcBlowUp &e)
    {
      std::cerr << "shatter: " << message_of(e) << std::endl;
      return 3;
    }
  catch (const ExcInterrupted &e)
    {
      std::cerr << "shatter: " << message_of(e) << std::endl;
      return 5;
    }
  catch (const std::exception &e)
    {
      std::cerr << "shatter: internal error: " << message_of(e) << std::endl;
      return 4;
    }
  return 0;
}
