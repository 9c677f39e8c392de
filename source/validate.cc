// shatter-validate: the verification cases of the test suite at several
// resolutions and time-step safety factors -- error against run time and the
// observed order of convergence (doc/validation.md, written by
// scripts/run_validation.sh from what this program writes).
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/utilities.h>

#include <shatter/base/exceptions.h>
#include <shatter/verification/cases.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

using namespace dealii;

namespace
{
  using namespace shatter;

  const char *usage = R"(usage: shatter-validate [options]

Runs the verification cases (source/verification/cases.cc: elastic wave,
Hertz impacts, flyer plate, Taylor bar, free vibration) at several
resolutions and time-step safety factors and writes

  DIR/verification.csv   one row per run and measured quantity: element
                         size, elements, steps, wall seconds, minimum time
                         step, energy error, value, reference, error
  DIR/orders.csv         per case, quantity and safety factor: the observed
                         order of convergence in the element size (least
                         squares on log error against log h) and the slope
                         of log error against log wall time
  DIR/verification.md    the tables of doc/validation.md for these runs

options:
  --case NAME        run only this case (repeatable); default: all
  --quick            two resolutions per case (a smoke test of the study)
  --output DIR       default: validation
  --threads N        number of threads (default: all cores)
  --sizes F1,F2,...  element size factors to run instead of the case's plan
                     (1 = the test suite's size; e.g. 0.5 for a finer run)
  --help             this text
)";

  /** The study plan of a case: size factors, safety factors, expectation. */
  struct Plan
  {
    std::vector<double> size_factors;
    std::vector<double> safety_factors;
    /** The order of convergence in h expected, and why. */
    double      expected_order;
    std::string reason;
  };

  std::map<std::string, Plan>
  plans()
  {
    // Sizes are factors on the test suite's element size (1 = ctest).
    // Two safety factors where the time step matters to the error.
    return {
      {"elastic_wave",
       {{2, 1, 0.5, 0.25},
        {0.9, 0.45},
        2. / 3,
        "the undamped front of linear elements is an Airy-type front of "
        "width (h^2 z)^(1/3): times read at a fixed fraction of the jump "
        "move with that width, O(h^(2/3))"}},
      {"hertz_plane",
       {{2, 1.41, 1, 0.71},
        {0.9},
        1,
        "the contact patch (radius a) is resolved by the surface facets and "
        "the penalty gap scales with h: O(h/a)"}},
      {"hertz_soft",
       {{2, 1.41, 1, 0.71},
        {0.9},
        1,
        "as hertz_plane (penalty from the time step)"}},
      {"hertz_block",
       {{2, 1.41, 1, 0.71},
        {0.9},
        1,
        "as hertz_plane, with the block's surface resolution on both sides"}},
      {"hertz_spheres",
       {{2, 1.41, 1},
        {0.9},
        1,
        "as hertz_block, two curved surfaces meshed on both sides"}},
      {"hertz_wall",
       {{2, 1.41, 1, 0.71},
        {0.9},
        1,
        "as hertz_plane without a penalty gap: the faceted sphere on a "
        "kinematic wall, O(h/a)"}},
      {"flyer_plate",
       {{2, 1, 0.5, 0.25},
        {0.9},
        1,
        "the artificial viscosity spreads the shock over a fixed number of "
        "elements: arrival times and the averaged plateau converge as O(h)"}},
      // The cylinder mesh is a refined hyper-ball: sizes come in levels, and
      // 1.5, 1.2 and 1 gave one mesh; 2, 1 and 0.75 are three levels.
      {"taylor_bar",
       {{2, 1, 0.75},
        {0.9},
        1,
        "linear tetrahedra (averaged nodal pressure) in large plastic flow: "
        "O(h); the references themselves differ by 0.1-0.4 % (DynELA against "
        "Abaqus), the floor of the measured error"}},
      {"free_vibration",
       {{2, 1.41, 1, 0.71, 0.5},
        {0.9, 0.45},
        2,
        "leapfrog conserves a shadow energy within O((omega dt)^2) of the "
        "true one; the bending mode's omega is fixed and dt is proportional "
        "to h, so the energy error is O(h^2), and O(dt^2) between the two "
        "safety factors"}}};
  }

  /** Least-squares slope of log y against log x. */
  double
  log_slope(const std::vector<double> &x, const std::vector<double> &y)
  {
    const unsigned int n = x.size();
    if (n < 2)
      return std::nan("");
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        const double lx = std::log(x[i]), ly = std::log(std::max(y[i], 1e-300));
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
      }
    const double d = n * sxx - sx * sx;
    return std::abs(d) < 1e-300 ? std::nan("") : (n * sxy - sx * sy) / d;
  }

  /** @p text with its '|' escaped for a markdown table cell. */
  std::string
  markdown(const std::string &text)
  {
    std::string out;
    for (const char c : text)
      out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  }

  std::string
  num(const double x, const int digits = 3)
  {
    std::ostringstream s;
    s << std::setprecision(digits) << x;
    return s.str();
  }

  /** The command line. */
  struct Options
  {
    std::vector<std::string> cases;
    std::string              dir   = "validation";
    bool                     quick = false;
    /** Size factors that replace every plan's (empty: the plans'). */
    std::vector<double> sizes;
  };

  /** @p argv as Options; exits with 0 after --help and 2 on bad input. */
  Options
  parse_arguments(int argc, char **argv)
  {
    Options o;
    for (int i = 1; i < argc; ++i)
      {
        const std::string a    = argv[i];
        auto              need = [&]() -> std::string {
          if (i + 1 >= argc)
            {
              std::cerr << "shatter-validate: " << a << " needs a value\n";
              std::exit(2);
            }
          return argv[++i];
        };
        if (a == "--help" || a == "-h")
          {
            std::cout << usage;
            std::exit(0);
          }
        else if (a == "--case")
          o.cases.push_back(need());
        else if (a == "--quick")
          o.quick = true;
        else if (a == "--output")
          o.dir = need();
        else if (a == "--sizes")
          {
            for (const auto &f :
                 dealii::Utilities::split_string_list(need(), ','))
              {
                char        *end = nullptr;
                const double x   = std::strtod(f.c_str(), &end);
                if (f.empty() || *end != '\0' || !(x > 0) || x > 100)
                  {
                    std::cerr
                      << "shatter-validate: --sizes needs positive size factors "
                         "(at most 100) separated by commas, not '"
                      << f << "'\n";
                    std::exit(2);
                  }
                o.sizes.push_back(x);
              }
          }
        else if (a == "--threads")
          {
            const std::string n   = need();
            char             *end = nullptr;
            const long        k   = std::strtol(n.c_str(), &end, 10);
            if (*end != '\0' || k < 1)
              {
                std::cerr
                  << "shatter-validate: --threads needs a positive integer\n";
                std::exit(2);
              }
            dealii::MultithreadInfo::set_thread_limit(k);
          }
        else
          {
            std::cerr << "shatter-validate: unknown argument '" << a << "'\n"
                      << usage;
            std::exit(2);
          }
      }
    const auto all = plans();
    if (o.cases.empty())
      o.cases = Verification::case_names();
    for (const auto &c : o.cases)
      if (all.find(c) == all.end())
        {
          std::cerr << "shatter-validate: unknown case '" << c
                    << "' (accepted:";
          for (const auto &n : Verification::case_names())
            std::cerr << " " << n;
          std::cerr << ")\n";
          std::exit(2);
        }
    return o;
  }

  /** The runs of one case at one safety factor, coarsest first. */
  using Runs = std::vector<Verification::Result>;

  /** The study's files (verification.csv, orders.csv, verification.md,
   *  plots.gp), written as the runs come. */
  class Study
  {
  public:
    explicit Study(const std::string &dir);

    /** Every size of @p plan at @p safety (two with @p quick). */
    Runs
    run(const std::string &name,
        const Plan        &plan,
        const double       safety,
        const bool         quick);
    /** The plot data and the observed orders of @p runs. */
    void
    add_orders(const std::string &name,
               const Plan        &plan,
               const double       safety,
               const Runs        &runs);
    /** The gnuplot page of a case: error against wall time and against h
     *  (log-log), one line per quantity and safety factor, with the
     *  expected slope. */
    void
    add_plot(const std::string                          &name,
             const Plan                                 &plan,
             const std::vector<std::pair<double, Runs>> &by_safety);
    /** The orders table and the expected orders of @p cases. */
    void
    finish(const std::vector<std::string>    &cases,
           const std::map<std::string, Plan> &all);

  private:
    std::string        dir;
    std::ofstream      csv, orders, md, gp;
    std::ostringstream order_table;
  };

  Study::Study(const std::string &dir)
    : dir(dir)
  {
    std::filesystem::create_directories(dir + "/runs");
    csv.open(dir + "/verification.csv");
    csv << "case,size_factor,element_size,time_step_factor,elements,nodes,"
           "steps,wall_seconds,min_time_step,max_energy_error,quantity,value,"
           "reference,error,tolerance\n"
        << std::setprecision(10);
    orders.open(dir + "/orders.csv");
    orders << "case,quantity,time_step_factor,observed_order,"
              "error_per_wall_time_slope,expected_order\n";
    md.open(dir + "/verification.md");
    md << "| case | quantity | safety | h [mm] | elements | steps | wall [s] | "
          "min dt [s] | value | reference | error |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
    gp.open(dir + "/plots.gp");
    gp
      << "set terminal pngcairo noenhanced size 1600,600 font 'DejaVu Sans,10'\n"
         "set logscale xy\nset grid\nset format y '%.0e'\n"
         "set tmargin at screen 0.9\nset bmargin at screen 0.12\n";
    order_table << "| case | quantity | safety | observed order in h | "
                   "slope against wall time | expected order |\n"
                   "|---|---|---|---|---|---|\n";
  }

  Runs
  Study::run(const std::string &name,
             const Plan        &plan,
             const double       safety,
             const bool         quick)
  {
    auto sizes = plan.size_factors;
    if (quick && sizes.size() > 2)
      sizes = {sizes.front(), sizes[1]};
    Runs runs;
    for (const double f : sizes)
      {
        Verification::Settings settings;
        settings.size_factor      = f;
        settings.time_step_factor = safety;
        settings.directory =
          dir + "/runs/" + name + "_h" + num(f) + "_s" + num(safety);
        std::cout << "shatter-validate: " << name << ", size factor " << f
                  << ", safety factor " << safety << " ..." << std::flush;
        runs.push_back(Verification::run_case(name, settings));
        const auto &r = runs.back();
        std::cout << " " << r.elements << " elements, " << r.steps << " steps, "
                  << num(r.wall_seconds) << " s\n";
        for (const auto &q : r.quantities)
          {
            csv << name << ',' << f << ',' << r.element_size << ','
                << r.time_step_factor << ',' << r.elements << ',' << r.nodes
                << ',' << r.steps << ',' << r.wall_seconds << ','
                << r.min_time_step << ',' << r.max_energy_error << ",\""
                << q.name << "\"," << q.value << ','
                << (q.relative ? q.reference : 0.) << ',' << q.error() << ','
                << q.tolerance << '\n';
            md << "| " << name << " | " << markdown(q.name) << " | " << safety
               << " | " << num(r.element_size * 1e3) << " | " << r.elements
               << " | " << r.steps << " | " << num(r.wall_seconds) << " | "
               << num(r.min_time_step) << " | " << num(q.value, 5) << " | "
               << (q.relative ? num(q.reference, 5) : "0") << " | "
               << num(q.error()) << " |\n";
          }
        csv.flush();
      }
    return runs;
  }

  void
  Study::add_orders(const std::string &name,
                    const Plan        &plan,
                    const double       safety,
                    const Runs        &runs)
  {
    // Plot data: one block per quantity.
    for (unsigned int k = 0; k < runs.front().quantities.size(); ++k)
      {
        gp << "$" << name << "_s" << int(100 * safety + 0.5) << "_q" << k
           << " << EOD\n";
        for (const auto &r : runs)
          gp << std::setprecision(8) << r.element_size * 1e3 << ' '
             << r.wall_seconds << ' '
             << std::max(r.quantities[k].error(), 1e-17) << '\n';
        gp << "EOD\n";
      }
    for (unsigned int k = 0; k < runs.front().quantities.size(); ++k)
      {
        std::vector<double> h, w, e;
        for (const auto &r : runs)
          {
            h.push_back(r.element_size);
            w.push_back(r.wall_seconds);
            e.push_back(r.quantities[k].error());
          }
        const std::string &q = runs.front().quantities[k].name;
        // Round-off (momentum, force balance): no order to fit.
        const bool   round_off = *std::max_element(e.begin(), e.end()) < 1e-12;
        const double p         = round_off ? std::nan("") : log_slope(h, e);
        const double slope     = round_off ? std::nan("") : log_slope(w, e);
        orders << name << ",\"" << q << "\"," << safety << ',' << p << ','
               << slope << ',' << plan.expected_order << '\n';
        order_table << "| " << name << " | " << markdown(q) << " | " << safety
                    << " | " << (round_off ? "round-off" : num(p, 2)) << " | "
                    << (round_off ? "-" : num(slope, 2)) << " | "
                    << (round_off ? "-" : num(plan.expected_order, 2))
                    << " |\n";
      }
  }

  void
  Study::add_plot(const std::string                          &name,
                  const Plan                                 &plan,
                  const std::vector<std::pair<double, Runs>> &by_safety)
  {
    const auto &first_runs = by_safety.front().second;
    auto        series     = [&](const std::string &using_columns) {
      std::ostringstream p;
      bool               first = true;
      for (const auto &[safety, runs] : by_safety)
        for (unsigned int k = 0; k < runs.front().quantities.size(); ++k)
          {
            std::string title = runs.front().quantities[k].name;
            for (auto &c : title)
              if (c == '_' || c == '\'')
                c = ' ';
            if (by_safety.size() > 1)
              title += " (safety " + num(safety) + ")";
            p << (first ? "" : ", ") << "$" << name << "_s"
              << int(100 * safety + 0.5) << "_q" << k << " using "
              << using_columns << " with linespoints lw 2 title '" << title
              << "'";
            first = false;
          }
      return p.str();
    };
    // The expected slope through the coarsest run's first quantity.
    const double h0 = first_runs.front().element_size * 1e3;
    const double e0 = std::max(first_runs.front().quantities[0].error(), 1e-17);
    gp << "set output '" << name << ".png'\n"
       << "set multiplot title '" << name
       << ": relative error against run time (left) and element size (right)'\n"
       << "unset key\nset lmargin at screen 0.06\nset rmargin at screen 0.36\n"
       << "set xlabel 'wall time [s]'\nset ylabel 'relative error'\n"
       << "plot " << series("2:3") << "\n"
       << "set key outside right top\nset lmargin at screen 0.43\n"
       << "set rmargin at screen 0.70\nset xlabel 'element size h [mm]'\n"
       << "plot " << series("1:3") << ", " << e0 << " * (x / " << h0 << ")**"
       << plan.expected_order << " with lines dt 2 lc 'black' title "
       << "'expected order " << num(plan.expected_order, 2) << "'\n"
       << "unset multiplot\n";
  }

  void
  Study::finish(const std::vector<std::string>    &cases,
                const std::map<std::string, Plan> &all)
  {
    md << "\n" << order_table.str() << "\nExpected orders:\n\n";
    for (const auto &name : cases)
      md << "- `" << name << "`: " << num(all.at(name).expected_order, 2)
         << ", " << all.at(name).reason << ".\n";
  }
} // namespace

int
main(int argc, char **argv)
{
  const Options options = parse_arguments(argc, argv);
  const auto    all     = plans();
  try
    {
      Study study(options.dir);
      std::map<std::string, std::vector<std::pair<double, Runs>>> results;
      for (const auto &name : options.cases)
        {
          Plan plan = all.at(name);
          if (!options.sizes.empty())
            plan.size_factors = options.sizes;
          for (const double safety : plan.safety_factors)
            {
              results[name].emplace_back(
                safety, study.run(name, plan, safety, options.quick));
              study.add_orders(name, plan, safety, results[name].back().second);
            }
        }
      for (const auto &[name, by_safety] : results)
        study.add_plot(name, all.at(name), by_safety);
      study.finish(options.cases, all);
    }
  catch (const std::exception &e)
    {
      std::cerr << "shatter-validate: " << e.what() << "\n";
      return 1;
    }
  return 0;
}
