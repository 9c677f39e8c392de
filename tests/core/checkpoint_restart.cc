// Checkpoint and restart (issue 8): an aluminium block (averaged nodal
// pressure, Johnson-Cook fracture, spall) at 150 m/s onto a porcelain plate
// (brittle, Weibull strengths) lying on a rigid ground, with mesh contact,
// erosion and particles -- every part of the state a checkpoint must hold.
//  (A) the run uninterrupted;
//  (B) the same run killed with SIGKILL at a random moment after its first
//      checkpoint, then continued with --restart;
//  (C) the same run stopped with SIGINT: exit status 5, a message naming
//      --restart, then continued.
// The continued runs must be bitwise identical to (A) with the same thread
// count: history.csv, fragments.csv and every render state file (positions,
// velocities, failed elements, particles, damage) byte for byte, and the
// physics lines of summary.json (steps, energies, mass, fragments, bodies).
#include <shatter/output/json.h>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <map>
#include <random>
#include <regex>
#include <thread>

#include "../tests.h"

using namespace dealii;

using namespace shatter_tests;
using dealii::deallog;
namespace fs = std::filesystem;

namespace
{
  const std::string scene = scene_text("checkpoint_restart.prm");

  std::string
  read(const fs::path &file)
  {
    std::ifstream      in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /** A JSON value without the members whose names speak of time spent. */
  Json::Value
  without_timings(const Json::Value &v)
  {
    if (v.isObject())
      {
        Json::Value kept(Json::objectValue);
        for (const auto &name : v.getMemberNames())
          if (name.find("second") == std::string::npos && name != "timers" &&
              name != "peak_memory_mb" && name != "threads")
            kept[name] = without_timings(v[name]);
        return kept;
      }
    if (v.isArray())
      {
        Json::Value kept(Json::arrayValue);
        for (const auto &e : v)
          kept.append(without_timings(e));
        return kept;
      }
    return v;
  }

  /** The sections of summary.json that hold physics, without timings. */
  std::string
  physics_of_summary(const fs::path &file)
  {
    const Json::Value j = shatter::Output::read_json(file.string());
    Json::Value       kept(Json::objectValue);
    for (const char *key : {"steps",
                            "end_time",
                            "energy",
                            "mass",
                            "fragments",
                            "particles",
                            "time_step",
                            "bodies",
                            "cracks",
                            "contact",
                            "steps_limited_by"})
      if (j.isMember(key))
        kept[key] = without_timings(j[key]);
    return shatter::Output::json_text(kept);
  }

  std::vector<std::string>
  arguments(const std::string &dir)
  {
    return {SHATTER_EXECUTABLE,
            "scene.prm",
            "--quiet",
            "--overwrite",
            "--threads",
            "2",
            "--set",
            "Simulation/Output directory=" + dir};
  }

  pid_t
  spawn(const std::vector<std::string> &args)
  {
    const pid_t pid = fork();
    if (pid == 0)
      {
        std::vector<char *> argv;
        for (const auto &a : args)
          argv.push_back(const_cast<char *>(a.c_str()));
        argv.push_back(nullptr);
        std::freopen("/dev/null", "w", stdout);
        std::freopen(
          (args.back().substr(args.back().find('=') + 1) + ".stderr").c_str(),
          "w",
          stderr);
        execv(argv[0], argv.data());
        std::_Exit(127);
      }
    return pid;
  }

  int
  wait_for(const pid_t pid)
  {
    int status = 0;
    waitpid(pid, &status, 0);
    return status;
  }

  /** Wait until @p dir has its first checkpoint (or the run ended). */
  void
  wait_for_checkpoint(const std::string &dir, const pid_t pid)
  {
    for (unsigned int k = 0; k < 6000; ++k)
      {
        if (fs::exists(dir + "/checkpoint.bin"))
          return;
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid)
          AssertThrow(false,
                      dealii::ExcMessage(
                        "the run ended before its first checkpoint"));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    AssertThrow(false, dealii::ExcMessage("no checkpoint after 60 s"));
  }

  int
  restart(const std::string &dir)
  {
    const std::string cmd = std::string(SHATTER_EXECUTABLE) +
                            " scene.prm --quiet --threads 2 --restart " + dir +
                            " 2> " + dir + ".restart.stderr";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  /** Compare the outputs of @p dir with those of the uninterrupted run. */
  void
  compare(const std::string &what, const std::string &dir)
  {
    unsigned int files = 0, different = 0;
    auto         same = [&](const fs::path &a, const fs::path &b) {
      ++files;
      if (!fs::exists(b) || read(a) != read(b))
        {
          ++different;
          dealii::deallog << what << ": " << b.string() << " differs"
                          << std::endl;
        }
    };
    same("A/history.csv", dir + "/history.csv");
    same("A/fragments.csv", dir + "/fragments.csv");
    for (const auto &f : fs::directory_iterator("A/render"))
      if (f.path().extension() == ".bin")
        same(f.path(), dir + "/render/" + f.path().filename().string());
    ++files;
    if (physics_of_summary("A/summary.json") !=
        physics_of_summary(dir + "/summary.json"))
      {
        ++different;
        dealii::deallog << what << ": summary.json differs" << std::endl;
      }
    dealii::deallog << what << ": " << (files > 10 ? "more than 10" : "too few")
                    << " files compared, all bitwise identical: "
                    << (different == 0 ? "yes" : "NO") << std::endl;
    AssertThrow(files > 10 && different == 0,
                dealii::ExcMessage(what + ": " + std::to_string(different) +
                                   " of " + std::to_string(files) +
                                   " outputs differ"));
  }
} // namespace

int
main()
{
  initlog();
  std::ofstream("scene.prm") << scene;
  // A checkpoint left from an earlier run must not be taken for this one's.
  for (const char *dir : {"A", "B", "C"})
    fs::remove_all(dir);

  // (A) uninterrupted.
  AssertThrow(wait_for(spawn(arguments("A"))) == 0,
              dealii::ExcMessage("the uninterrupted run failed (A.stderr)"));
  const Json::Value summary = shatter::Output::read_json("A/summary.json");
  AssertThrow(summary["particles"]["count"].asUInt() > 0,
              dealii::ExcMessage(
                "the scene made no particles: it tests too little"));
  deallog << "uninterrupted run: particles and fragments made: yes"
          << std::endl;

  // (B) SIGKILL at a random moment after the first checkpoint.
  {
    std::mt19937 random(std::random_device{}());
    const pid_t  pid = spawn(arguments("B"));
    wait_for_checkpoint("B", pid);
    std::this_thread::sleep_for(std::chrono::milliseconds(random() % 400));
    kill(pid, SIGKILL);
    wait_for(pid);
    AssertThrow(restart("B") == 0,
                dealii::ExcMessage("the restart of B failed"));
    compare("killed with SIGKILL, restarted", "B");
  }

  // (C) SIGINT: a checkpoint, exit status 5, a message naming --restart.
  // The run is stopped (SIGSTOP) as soon as its first checkpoint (step 200
  // of about 3 800) is there, given SIGINT, and continued: the signal
  // arrives during the run, never after its end (which an earlier version
  // accepted as a pass).
  {
    const pid_t pid = spawn(arguments("C"));
    wait_for_checkpoint("C", pid);
    kill(pid, SIGSTOP);
    kill(pid, SIGINT);
    kill(pid, SIGCONT);
    const int status = wait_for(pid);
    AssertThrow(WIFEXITED(status) && WEXITSTATUS(status) == 5,
                dealii::ExcMessage(
                  "SIGINT: " +
                  (WIFEXITED(status) ?
                     "exit status " + std::to_string(WEXITSTATUS(status)) :
                     "killed by signal " + std::to_string(WTERMSIG(status))) +
                  ", expected exit status 5"));
    AssertThrow(read("C.stderr").find("--restart C") != std::string::npos,
                dealii::ExcMessage(
                  "SIGINT: the message does not say how to resume"));
    AssertThrow(restart("C") == 0,
                dealii::ExcMessage("the restart of C failed"));
    deallog << "SIGINT: exit status 5 and the --restart command: yes"
            << std::endl;
    compare("stopped with SIGINT, restarted", "C");
  }

  // A checkpoint of another scene is refused with a clear message.
  {
    // The plate's element size changed (the last of the two equal lines).
    std::string other = scene;
    const auto  at    = other.rfind("set Element size = 0.0015");
    other.replace(at,
                  std::string("set Element size = 0.0015").size(),
                  "set Element size = 0.002");
    std::ofstream("other.prm") << other;
    const int status =
      std::system((std::string(SHATTER_EXECUTABLE) +
                   " other.prm --quiet --restart B 2> other.stderr")
                    .c_str());
    AssertThrow(WIFEXITED(status) && WEXITSTATUS(status) == 1 &&
                  read("other.stderr")
                      .find("Body plate/Mesh/Element size: '0.0015' -> "
                            "'0.002'") != std::string::npos,
                dealii::ExcMessage(
                  "a checkpoint of another mesh was not refused: " +
                  read("other.stderr")));
    deallog
      << "checkpoint of another scene refused (status 1), the changed entry named: yes"
      << std::endl;
  }
  // A changed density (same mesh) is refused too; End time may change.
  {
    std::string other = scene;
    const auto  at    = other.find("subsection Material porcelain\n");
    other.insert(at + std::string("subsection Material porcelain\n").size(),
                 "  set Density = 2500\n");
    std::ofstream("density.prm") << other;
    const int status =
      std::system((std::string(SHATTER_EXECUTABLE) +
                   " density.prm --quiet --restart B 2> density.stderr")
                    .c_str());
    const bool ok =
      WIFEXITED(status) && WEXITSTATUS(status) == 1 &&
      read("density.stderr").find("Material porcelain/Density") !=
        std::string::npos &&
      read("density.stderr").find("accepted changes") != std::string::npos;
    deallog << "restart with a changed density refused, the entry named: "
            << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, dealii::ExcMessage(read("density.stderr")));
  }
  // A checkpoint with one byte flipped is refused (it was read and the run
  // continued with other results).
  {
    fs::remove_all("D");
    fs::copy("B", "D", fs::copy_options::recursive);
    std::string data = read("D/checkpoint.bin");
    data[data.size() / 2] ^= 0x01;
    std::ofstream("D/checkpoint.bin", std::ios::binary)
      .write(data.data(), data.size());
    const int status =
      std::system((std::string(SHATTER_EXECUTABLE) +
                   " scene.prm --quiet --restart D 2> corrupt.stderr")
                    .c_str());
    const bool ok =
      WIFEXITED(status) && WEXITSTATUS(status) == 1 &&
      read("corrupt.stderr").find("corrupt") != std::string::npos &&
      read("corrupt.stderr").find("CRC-32") != std::string::npos;
    deallog << "a checkpoint with a flipped byte refused (CRC-32): "
            << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, dealii::ExcMessage(read("corrupt.stderr")));
  }
  // A restart refused for its end time (before the checkpoint) changes
  // no file of the run (issue 38 item 4: the csv files were cut back to
  // the checkpoint first).
  {
    fs::remove_all("E");
    fs::copy("B", "E", fs::copy_options::recursive);
    std::map<std::string, std::string> before;
    for (const auto &f : fs::recursive_directory_iterator("E"))
      if (f.is_regular_file())
        before[f.path().string()] = read(f.path().string());
    const int status =
      std::system((std::string(SHATTER_EXECUTABLE) +
                   " scene.prm --quiet --restart E --set \"Simulation/End "
                   "time=1e-9\" 2> early.stderr")
                    .c_str());
    std::map<std::string, std::string> after;
    for (const auto &f : fs::recursive_directory_iterator("E"))
      if (f.is_regular_file())
        after[f.path().string()] = read(f.path().string());
    const bool ok =
      WIFEXITED(status) && WEXITSTATUS(status) == 1 &&
      read("early.stderr").find("not before 'Simulation/End time'") !=
        std::string::npos &&
      before == after;
    deallog << "a restart with an end time before the checkpoint refused, "
            << before.size()
            << " files of the run unchanged: " << (ok ? "yes" : "NO")
            << std::endl;
    AssertThrow(ok, dealii::ExcMessage(read("early.stderr")));
  }
  deallog << "OK" << std::endl;
}
