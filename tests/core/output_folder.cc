// The output folder contract (issue 19 item 1; shatter/output/manifest.h):
// - a run records what it writes in OUTPUT_DIR/.shatter-manifest
//   (history.csv, log.txt, summary.json, the frames are listed);
// - --overwrite removes exactly those files: a file and a folder of the
//   user's in the output folder survive it, and the run's files are new;
// - --overwrite with bad input (a probe outside the body) fails before it
//   removes anything: the earlier results are byte for byte untouched;
// - a folder that shatter did not write (no manifest) is refused by
//   --overwrite, and its file is kept;
// - a second run into a folder a running run holds is refused, naming the
//   process; after that run is killed (SIGKILL: its lock file stays) a new
//   run takes the folder;
// - --restart together with --overwrite is refused (exit 2): it would
//   remove the checkpoint it is asked to read.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "../tests.h"

using namespace dealii;

using namespace shatter_tests;
using dealii::deallog;
namespace fs = std::filesystem;

namespace
{
  const std::string scene = scene_text("output_folder.prm");

  std::string
  slurp(const fs::path &file)
  {
    std::ifstream     in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /** Run shatter with @p arguments; its exit status and output. */
  std::pair<int, std::string>
  run(const std::string &arguments)
  {
    const std::string cmd =
      std::string(SHATTER_EXECUTABLE) + " " + arguments + " > run.log 2>&1";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp("run.log")};
  }

  void
  check(const std::string &what, const bool ok, const std::string &detail = "")
  {
    deallog << what << ": " << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok,
                dealii::ExcMessage(what +
                                   (detail.empty() ? "" : ": " + detail)));
  }
} // namespace

int
main()
{
  initlog();
  std::ofstream("scene.prm") << scene;
  fs::remove_all("out");
  fs::remove_all("foreign");

  // The manifest.
  {
    const auto [rc, log] = run("scene.prm --quiet");
    check("first run ends", rc == 0, log);
    const std::string m      = slurp("out/.shatter-manifest");
    bool              listed = true;
    for (const std::string f :
         {"history.csv\n", "log.txt\n", "summary.json\n", "frames/"})
      listed = listed && m.find(f) != std::string::npos;
    check(
      "the manifest lists history.csv, log.txt, summary.json and the frames",
      listed,
      m);
    check("the lock is given up at the end", !fs::exists("out/.shatter-lock"));
  }

  // --overwrite removes what the run wrote and nothing else.
  {
    std::ofstream("out/notes.txt") << "the user's notes\n";
    fs::create_directories("out/render");
    std::ofstream("out/render/sketch.txt") << "the user's sketch\n";
    std::ofstream("out/history.csv", std::ios::app)
      << "a line the new run must not keep\n";
    const auto [rc, log] = run("scene.prm --quiet --overwrite");
    check("second run with --overwrite ends", rc == 0, log);
    check("the user's file and folder survive --overwrite",
          slurp("out/notes.txt") == "the user's notes\n" &&
            slurp("out/render/sketch.txt") == "the user's sketch\n");
    check("the run's files are new",
          slurp("out/history.csv").find("must not keep") == std::string::npos);
  }

  // Bad input with --overwrite: nothing of the earlier run is touched.
  {
    const std::string history = slurp("out/history.csv"),
                      summary = slurp("out/summary.json");
    const auto [rc, log]      = run(
      "scene.prm --quiet --overwrite --set \"Output/Probe points=1, 1, 1\"");
    check("--overwrite with a probe outside the body fails",
          rc == 1 && log.find("not inside any body") != std::string::npos,
          log);
    check("the earlier results are untouched",
          slurp("out/history.csv") == history &&
            slurp("out/summary.json") == summary);
  }

  // A folder shatter did not write.
  {
    fs::create_directories("foreign");
    std::ofstream("foreign/thesis.tex") << "\\documentclass{article}\n";
    const auto [rc, log] = run(
      "scene.prm --quiet --overwrite --set \"Simulation/Output directory=foreign\"");
    check("--overwrite on a folder without a manifest is refused",
          rc == 1 && log.find(".shatter-manifest") != std::string::npos &&
            log.find("thesis.tex") != std::string::npos,
          log);
    check("its file is kept", fs::exists("foreign/thesis.tex"));
  }

  // The lock.
  {
    fs::remove_all("long");
    const std::string cmd =
      std::string(SHATTER_EXECUTABLE) +
      " scene.prm --quiet --set \"Simulation/End time=1\" --set "
      "\"Simulation/Output directory=long\" > long.log 2>&1 &";
    AssertThrow(std::system(cmd.c_str()) == 0, dealii::ExcInternalError());
    std::string pid;
    for (unsigned int k = 0;
         k < 600 && (pid.empty() || !fs::exists("long/log.txt"));
         ++k)
      {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        pid = slurp("long/.shatter-lock");
        while (!pid.empty() && pid.back() == '\n')
          pid.pop_back();
      }
    check("the running run holds the lock", !pid.empty());
    const auto [rc, log] = run(
      "scene.prm --quiet --overwrite --set \"Simulation/Output directory=long\"");
    check("a second run into the held folder is refused, naming the process",
          rc == 1 && log.find("another shatter run (process " + pid + ")") !=
                       std::string::npos,
          log);
    ::kill(std::stoi(pid), SIGKILL);
    for (unsigned int k = 0; k < 100 && ::kill(std::stoi(pid), 0) == 0; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto [rc2, log2] = run(
      "scene.prm --quiet --overwrite --set \"Simulation/Output directory=long\"");
    check("after the holder is killed a new run takes the folder",
          rc2 == 0,
          log2);
  }

  // --restart with --overwrite.
  {
    const auto [rc, log] = run("scene.prm --restart out --overwrite");
    check("--restart with --overwrite is refused",
          rc == 2 && log.find("--overwrite") != std::string::npos &&
            log.find("checkpoint") != std::string::npos,
          log);
  }
  deallog << "OK" << std::endl;
}
