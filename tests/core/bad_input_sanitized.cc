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
// report.  A non-manifold mesh (two tetrahedra sharing one vertex) must run
// or be refused cleanly, and a valid scene with every component (contact,
// erosion, particles, checkpoints) must run to the end with no report.
#include <sys/wait.h>

#include <cstdlib>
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
    const std::string cmd =
      "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 "
      "UBSAN_OPTIONS=print_stacktrace=1 " +
      executable + " '" + corpus + name + "' --quiet --overwrite --threads 2 --set " +
      "'Simulation/Output directory=out_" + name + "' > " + name + ".log 2>&1";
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

  void
  expect_refused(const std::string &name, const std::vector<std::string> &pieces)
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
                dealii::ExcMessage(name + ": exit status " + std::to_string(o.status) +
                                   ", output:\n" + o.log));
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
  expect_refused("unknown_entry.prm", {"unknown_entry.prm", "Line <3>", "End tme"});
  expect_refused("wrong_unit.prm", {"wrong_unit.prm", "Element size", "2 mm"});
  expect_refused("negative_density.prm", {"negative_density.prm", "Density", "> 0"});
  expect_refused("nu_half.prm", {"nu_half.prm", "Poisson's ratio", "0.5"});
  expect_refused("zero_factor.prm", {"zero_factor.prm", "Time step safety factor"});
  expect_refused("outside_domain.prm", {"outside_domain.prm", "cube", "ground", "behind"});
  expect_refused("no_such_msh.prm", {"no_such_msh.prm", "File name", "no_such_file.msh"});
  expect_refused("truncated_msh.prm", {"truncated_msh.prm", "truncated.msh"});
  expect_refused("zero_volume_msh.prm", {"zero_volume_msh.prm", "degenerate"});
  expect_refused("missing_node_msh.prm", {"missing_node_msh.prm", "missing_node.msh"});
  expect_refused("hexahedron_msh.prm", {"hexahedron_msh.prm", "tetrahedra"});
  {
    const Outcome o  = run("bowtie_msh.prm");
    const bool    ok = (o.status == 0 || o.status == 1) && !sanitizer_report(o.log);
    deallog << "bowtie_msh.prm (non-manifold): ran or refused cleanly, no sanitizer "
               "report: "
            << (ok ? "yes" : "NO") << std::endl;
    AssertThrow(ok, dealii::ExcMessage("bowtie_msh.prm: " + o.log));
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
