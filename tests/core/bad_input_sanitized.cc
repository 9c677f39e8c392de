// The corpus of malformed inputs (tests/core/bad_input_corpus/, each file's
// first line says what it is) run through the driver built with
// AddressSanitizer and UndefinedBehaviorSanitizer (shatter-sanitized; the
// optimised driver when SHATTER_SANITIZERS is OFF): truncated and garbage
// parameter files, an empty file and an empty scene, a misspelt entry, a
// unit where a number is expected, out-of-range values (negative density,
// nu = 0.5, a zero time-step factor), a body outside the domain, missing,
// truncated and corrupt gmsh files (zero volume, a missing node, a
// hexahedron).  Each must exit with status 1 and a message naming the file
// (and the entry where there is one), never with a signal or a sanitizer
// report.  Then the cases of bad_input_corpus/cases.txt (issue 19: non-
// finite numbers, over-long values, duplicates, includes, a byte-order
// mark, the output folder's contract, corrupt and missing checkpoints, the
// pre-flight memory estimate, gmsh headers that claim more than the file
// holds, devices and folders as files, a zero penalty, an end time of
// days, bad command lines), each with its exit status and the words of its
// message.  A non-manifold mesh (two tetrahedra sharing one vertex) must run
// or be refused cleanly, and a valid scene with every component (contact,
// erosion, particles, checkpoints) must run to the end with no report.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace shatter_tests;
using dealii::deallog;

namespace
{
#ifdef SHATTER_SANITIZED_EXECUTABLE
  const std::string executable = SHATTER_SANITIZED_EXECUTABLE;

#else
  const std::string executable = SHATTER_EXECUTABLE;

#endif
  const std::string corpus = SOURCE_DIR "/bad_input_corpus/";

  struct Outcome
  {
    int         status = -1; ///< exit status, or -1 for a signal
    std::string log;
  };

  Outcome
  run(const std::string &name)
  {
    const std::string cmd = "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 "
                            "UBSAN_OPTIONS=print_stacktrace=1 " +
                            executable + " '" + corpus + name +
                            "' --quiet --overwrite --threads 2 --set " +
                            "'Simulation/Output directory=out_" + name +
                            "' > " + name + ".log 2>&1";
    const int status = std::system(cmd.c_str());
    Outcome   o;
    o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream      in(name + ".log");
    std::ostringstream s;
    s << in.rdbuf();
    o.log = s.str();
    return o;
  }

  bool
  sanitizer_report(const std::string &log)
  {
    return log.find("AddressSanitizer") != std::string::npos ||
           log.find("runtime error:") != std::string::npos ||
           log.find("LeakSanitizer") != std::string::npos;
  }

  /** A case of cases.txt: run @p file with @p extra, expect @p status
   *  and every word of @p words (';'-separated) in the output. */
  void
  expect_case(const unsigned int number,
              const std::string &file,
              const std::string &extra,
              const int          status,
              const std::string &words)
  {
    std::string path = file;
    if (file[0] != '/')
      path = std::ifstream(corpus + file) ? corpus + file : file;
    const std::string log = "case_" + std::to_string(number) + ".log";
    const std::string cmd =
      "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 "
      "UBSAN_OPTIONS=print_stacktrace=1 " +
      executable + " '" + path + "' --quiet --threads 2 --set " +
      "'Simulation/Output directory=out_case_" + std::to_string(number) + "' " +
      extra + " > " + log + " 2>&1";
    const int          s  = std::system(cmd.c_str());
    const int          rc = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    std::ifstream      in(log);
    std::ostringstream text;
    text << in.rdbuf();
    bool                     ok = rc == status && !sanitizer_report(text.str());
    std::vector<std::string> pieces;
    std::istringstream       w(words);
    std::string              piece;
    while (std::getline(w, piece, ';'))
      {
        const auto a = piece.find_first_not_of(' '),
                   b = piece.find_last_not_of(' ');
        if (a != std::string::npos)
          pieces.push_back(piece.substr(a, b - a + 1));
      }
    for (const auto &p : pieces)
      ok = ok && text.str().find(p) != std::string::npos;
    deallog << "case " << number << " (" << file
            << (extra.empty() ? "" : " " + extra.substr(0, 60))
            << "): exit status " << status << ", message names";
    for (const auto &p : pieces)
      deallog << " [" << p.substr(0, 40) << "]";
    deallog << ": " << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok,
                dealii::ExcMessage("case " + std::to_string(number) +
                                   ": exit status " + std::to_string(rc) +
                                   ", output:\n" + text.str()));
  }

  void
  expect_refused(const std::string              &name,
                 const std::vector<std::string> &pieces)
  {
    const Outcome o  = run(name);
    bool          ok = o.status == 1 && !sanitizer_report(o.log);
    for (const auto &p : pieces)
      ok = ok && o.log.find(p) != std::string::npos;
    deallog << name << ": exit status 1, no sanitizer report, message names";
    for (const auto &p : pieces)
      deallog << " [" << p << "]";
    deallog << ": " << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok,
                dealii::ExcMessage(name + ": exit status " +
                                   std::to_string(o.status) + ", output:\n" +
                                   o.log));
  }
} // namespace

int
main()
{
  initlog();
  expect_refused("truncated.prm", {"truncated.prm"});
  expect_refused("garbage.prm", {"garbage.prm"});
  expect_refused("empty_file.prm", {"empty_file.prm", "End time"});
  expect_refused("empty_scene.prm", {"empty_scene.prm", "Bodies"});
  expect_refused("unknown_entry.prm",
                 {"unknown_entry.prm", "Line <3>", "End tme"});
  expect_refused("wrong_unit.prm", {"wrong_unit.prm", "Element size", "2 mm"});
  expect_refused("negative_density.prm",
                 {"negative_density.prm", "Density", "> 0"});
  expect_refused("nu_half.prm", {"nu_half.prm", "Poisson's ratio", "0.5"});
  expect_refused("zero_factor.prm",
                 {"zero_factor.prm", "Time step safety factor"});
  expect_refused("outside_domain.prm",
                 {"outside_domain.prm", "cube", "ground", "behind"});
  expect_refused("no_such_msh.prm",
                 {"no_such_msh.prm", "File name", "no_such_file.msh"});
  expect_refused("truncated_msh.prm", {"truncated_msh.prm", "truncated.msh"});
  expect_refused("zero_volume_msh.prm", {"zero_volume_msh.prm", "degenerate"});
  expect_refused("missing_node_msh.prm",
                 {"missing_node_msh.prm", "missing_node.msh"});
  expect_refused("hexahedron_msh.prm", {"hexahedron_msh.prm", "tetrahedra"});
  {
    const Outcome o = run("bowtie_msh.prm");
    const bool    ok =
      (o.status == 0 || o.status == 1) && !sanitizer_report(o.log);
    deallog
      << "bowtie_msh.prm (non-manifold): ran or refused cleanly, no sanitizer "
         "report: "
      << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, dealii::ExcMessage("bowtie_msh.prm: " + o.log));
  }
  {
    // The files the cases need that the corpus cannot hold.
    std::ofstream("a_file") << "not a folder\n";
    std::filesystem::remove_all("foreign_dir");
    std::filesystem::create_directories("foreign_dir");
    std::ofstream("foreign_dir/thesis.tex") << "\\documentclass{article}\n";
    std::filesystem::remove_all("random_checkpoint");
    std::filesystem::create_directories("random_checkpoint");
    {
      std::ofstream out("random_checkpoint/checkpoint.bin", std::ios::binary);
      unsigned int  seed = 7;
      for (unsigned int k = 0; k < 100000; ++k)
        {
          seed = seed * 1103515245u + 12345u;
          out.put(static_cast<char>(seed >> 16));
        }
    }
    std::filesystem::remove_all("no_checkpoint_dir");
    // A directory and a device where the checkpoint should be (issue 38
    // item 5: an internal error, and bad_alloc after reading /dev/urandom).
    std::filesystem::remove_all("dir_checkpoint");
    std::filesystem::create_directories("dir_checkpoint/checkpoint.bin");
    std::filesystem::remove_all("dev_checkpoint");
    std::filesystem::create_directories("dev_checkpoint");
    std::filesystem::create_symlink("/dev/urandom",
                                    "dev_checkpoint/checkpoint.bin");
    // deal.II opens an include relative to the working folder: the
    // self-including file must be there to include itself.
    std::filesystem::copy_file(
      corpus + "include_self.prm",
      "include_self.prm",
      std::filesystem::copy_options::overwrite_existing);
    std::ofstream("long_value.prm")
      << "subsection Simulation\n  set End time = 1" << std::string(100000, '0')
      << "\nend\n";
    for (unsigned int k = 0; k < 100; ++k)
      std::filesystem::remove_all("out_case_" + std::to_string(k));
    std::ifstream cases(corpus + "cases.txt");
    std::string   line;
    unsigned int  number = 0;
    while (std::getline(cases, line))
      {
        if (line.empty() || line[0] == '#')
          continue;
        std::vector<std::string> f;
        std::istringstream       l(line);
        std::string              field;
        while (std::getline(l, field, '|'))
          {
            const auto a = field.find_first_not_of(' '),
                       b = field.find_last_not_of(' ');
            f.push_back(a == std::string::npos ? "" :
                                                 field.substr(a, b - a + 1));
          }
        if (f.size() == 3 && line.back() == '|')
          f.emplace_back(); // no words: the exit status alone
        AssertThrow(f.size() == 4,
                    dealii::ExcMessage("cases.txt: malformed line '" + line +
                                       "'"));
        expect_case(++number, f[0], f[1], std::stoi(f[2]), f[3]);
      }
    deallog << number << " corpus cases" << std::endl;
    AssertThrow(number >= 35, dealii::ExcMessage("cases.txt: too few cases"));
  }
  {
    const Outcome o  = run("good_scene.prm");
    const bool    ok = o.status == 0 && !sanitizer_report(o.log);
    deallog << "good_scene.prm: ran to the end, no sanitizer report: "
            << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, dealii::ExcMessage("good_scene.prm: " + o.log));
  }
  deallog << "OK" << std::endl;
}
