// `sweep plot` end to end through the built binary: every figure of the quick studies
// renders to an SVG holding its axis labels and legend; the README lists the figures, the
// critical points found and the SQL; bad input exits 2; without gnuplot the data and the
// scripts are still written.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>

#include "quick_study_db.hpp"
#include "sweep/results/figure.hpp"
#include "sweep/results/study_plot.hpp"
#include "synthetic_loop_db.hpp"

namespace sweep::results {
namespace {

namespace fs = std::filesystem;
using testing::Finished;
using testing::run_sweep;
using testing::ScratchDir;
using testing::slurp;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// What an SVG shows as text, one line per <text> element: enhanced text splits a label
// into <tspan>s (subscripts, superscripts), which a reader sees as one string.
std::string visible_text(const std::string& svg) {
  std::string out;
  const std::regex element(R"(<text[^>]*>([\s\S]*?)</text>)"), tag(R"(<[^>]*>)");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element);
       it != std::sregex_iterator(); ++it)
    out += std::regex_replace((*it)[1].str(), tag, "") + "\n";
  return std::regex_replace(out, std::regex("&amp;"), "&");
}

// A <tspan> holding `text` lowered (dy > 0) as a subscript, or raised as a superscript.
bool typeset(const std::string& svg, const std::string& text, bool subscript) {
  const std::regex span("<tspan[^>]*font-size=\"[0-9.]+\"\\s+dy=\"" +
                        std::string(subscript ? "" : "-") + "[0-9.]+px\"[^>]*>" + text +
                        "</tspan>");
  return std::regex_search(svg, span);
}

#define SKIP_WITHOUT_GNUPLOT()                              \
  if (find_gnuplot().empty())                               \
  GTEST_SKIP() << "gnuplot not installed (apt-get install " \
                  "gnuplot-nox)"

TEST(PlotCommand, EveryFigureOfTheQuickStudiesRendersWithLabelsAndLegend) {
  SKIP_WITHOUT_GNUPLOT();
  ScratchDir dir;
  const std::string db = testing::quick_study_db();
  const Finished f = run_sweep(dir, {"plot", "--all", "--db", db, "--out", dir.file("figures")});
  ASSERT_EQ(f.code, 0) << f.out << f.err;
  for (const std::string& study : testing::quick_studies())
    EXPECT_TRUE(contains(f.out, study + " (")) << f.out;

  std::string raw;
  const auto svg = [&](const std::string& study, const std::string& name) {
    raw = slurp(dir.file("figures/" + study + "/" + name + ".svg"));
    EXPECT_GT(raw.size(), 1000u) << study << "/" << name;
    EXPECT_TRUE(contains(raw, "<svg")) << name;
    return visible_text(raw);
  };
  // Axis labels and legend entries, as gnuplot writes them into the SVG's text.
  const std::string loops = svg("tiny-hysteresis", "hysteresis_loops");
  EXPECT_TRUE(contains(loops, "Cv [Pa s]"));
  EXPECT_TRUE(contains(loops, "Vavg  (order parameter"));
  EXPECT_TRUE(contains(loops, "R/d = 4, forward"));
  EXPECT_TRUE(contains(loops, "R/d = 5, backward"));
  // Typeset: C_v and V_avg with subscripts, U = (beta R)^(1/2) with a superscript.
  EXPECT_TRUE(typeset(raw, "v", true)) << "C_v";
  EXPECT_TRUE(typeset(raw, "avg", true)) << "V_avg";
  EXPECT_TRUE(typeset(raw, "1/2", false)) << "(βR)^{1/2}";
  EXPECT_TRUE(contains(loops, "tiny-hysteresis: hysteresis loops")) << "the title as it is";
  const std::string binder = svg("tiny-hysteresis", "binder_cumulant");
  EXPECT_TRUE(contains(binder, "Binder cumulant G"));
  EXPECT_TRUE(contains(binder, "G = 2/3 (ordered)"));
  EXPECT_TRUE(contains(binder, "G = 1/3 (disordered)"));
  const std::string critical = svg("tiny-hysteresis", "critical_points");
  EXPECT_TRUE(contains(critical, "\nR/d\n"));
  EXPECT_TRUE(contains(critical, "Cv,crit [Pa s]"));  // legend entries depend on the noise
  EXPECT_TRUE(typeset(raw, "v,crit", true));
  const std::string profiles = svg("tiny-hysteresis", "radial_profiles");
  EXPECT_TRUE(contains(profiles, "r/R"));
  EXPECT_TRUE(contains(profiles, "vθ / (βR)1/2"));
  EXPECT_TRUE(contains(profiles, "panic factor P"));
  const std::string histograms = svg("tiny-hysteresis", "velocity_histograms");
  EXPECT_TRUE(contains(histograms, "probability density"));
  EXPECT_TRUE(contains(histograms, "s vθ / (βR)1/2  (s: the run's rotation sense"));
  const std::string msd = svg("tiny-hysteresis", "msd");
  EXPECT_TRUE(contains(msd, "MSD [m2]"));
  EXPECT_TRUE(typeset(raw, "2", false)) << "m^2";
  EXPECT_TRUE(contains(msd, "slope 2 (ballistic)"));
  EXPECT_TRUE(contains(msd, "slope 1 (diffusive)"));
  const std::string phases = svg("tiny-grid", "phase_map_Cv_beta");
  EXPECT_TRUE(contains(phases, "β [m/s2]"));
  EXPECT_TRUE(contains(svg("tiny-grid", "binder_map_Cv_beta"), "Binder cumulant over"));
  const std::string final_V = svg("tiny-impulse", "impulse_final_V_forward");
  EXPECT_TRUE(contains(final_V, "fraction of agents kicked"));
  EXPECT_TRUE(contains(final_V, "dispersed, u = 1"));
  EXPECT_TRUE(contains(final_V, "ordered_V = 0.2"));
  const std::string fraction = svg("tiny-impulse", "impulse_critical_fraction");
  EXPECT_TRUE(contains(fraction, "critical fraction fcrit"));
  EXPECT_TRUE(contains(fraction, "impulse magnitude u"));

  // Every image the README names exists, and beside it its data and script.
  for (const std::string& study : testing::quick_studies()) {
    const std::string folder = dir.file("figures/" + study);
    const std::string readme = slurp(folder + "/README.md");
    ASSERT_TRUE(contains(readme, "# Figures of study `" + study + "`")) << study;
    EXPECT_TRUE(contains(readme, "```sql\nSELECT")) << study;
    std::size_t images = 0;
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.path().extension() != ".svg") continue;
      ++images;
      const std::string stem = entry.path().stem().string();
      EXPECT_TRUE(fs::exists(folder + "/" + stem + ".dat")) << stem;
      EXPECT_TRUE(fs::exists(folder + "/" + stem + ".gp")) << stem;
      EXPECT_TRUE(contains(readme, "](" + stem + ".svg)")) << stem;
      const std::string snapshot = slurp(entry.path().string());
      if (stem.rfind("snapshot", 0) == 0) {
        EXPECT_TRUE(contains(snapshot, "coarse-grained velocity")) << stem;
      }
    }
    EXPECT_GE(images, 5u) << study;
    // One heading per figure: a crowd run's two snapshots say their colours.
    std::set<std::string> headings;
    const std::regex heading("\n### ([^\n]*)\n");
    for (auto it = std::sregex_iterator(readme.begin(), readme.end(), heading);
         it != std::sregex_iterator(); ++it)
      EXPECT_TRUE(headings.insert((*it)[1].str()).second) << study << ": twice: " << (*it)[1];
    EXPECT_EQ(headings.size(), images) << study;
  }
  EXPECT_TRUE(contains(slurp(dir.file("figures/tiny-hysteresis/README.md")), "## Critical points"));
}

TEST(PlotCommand, ReadmeReportsTheKnownCriticalPointsAndTheirFit) {
  SKIP_WITHOUT_GNUPLOT();
  ScratchDir dir;
  const std::string db = dir.file("synthetic.db");
  testing::write_synthetic_loop_db(db, "known-loop", "not-started");
  Finished f = run_sweep(
      dir, {"plot", "known-loop", "--db", db, "--out", dir.file("out"), "--format", "png"});
  ASSERT_EQ(f.code, 0) << f.err;
  const std::string readme = slurp(dir.file("out/known-loop/README.md"));
  // Forward ascending: order lost between Cv 2 and 2.25 (R/d 4), 1 and 1.25 (R/d 8);
  // backward descending: order back between 1.75 and 1.5, 1 and 0.75.
  EXPECT_TRUE(contains(
      readme, "| 4 | 1 | **2.12** (Cv 2 -> 2.25: Vavg 0.35 -> 0.05, 21 sigma; bracket 0.25 wide)"))
      << readme;
  EXPECT_TRUE(contains(
      readme, "**1.62** (Cv 1.75 -> 1.5: Vavg 0.05 -> 0.35, 21 sigma; bracket 0.25 wide) | 1.88 |"))
      << readme;
  EXPECT_TRUE(contains(readme, "| 8 | 1 | **1.12** (Cv 1 -> 1.25")) << readme;
  // Two sizes: no power law (a line through two points always fits), and the README says why.
  EXPECT_TRUE(contains(readme, "- mean: no fit: it needs points at 3 or more sizes")) << readme;
  EXPECT_FALSE(contains(readme, "r^2 =")) << readme;
  EXPECT_TRUE(contains(readme, "largest change |dVavg|"));
  EXPECT_TRUE(contains(readme, "FROM hysteresis\nWHERE study = 'known-loop'"));
  EXPECT_TRUE(contains(readme, "FROM critical_points"));
  EXPECT_TRUE(contains(readme, "Runs: 48 (48 done)."));
  EXPECT_GT(fs::file_size(dir.file("out/known-loop/hysteresis_loops.png")), 1000u);
  const std::string critical = slurp(dir.file("out/known-loop/critical_points.gp"));
  EXPECT_FALSE(contains(critical, "fit_mean")) << critical;
  EXPECT_TRUE(contains(critical, "no power law: points at 2 size(s)")) << critical;
  // Provenance, the study's parameters and every run with its runtime.
  EXPECT_TRUE(contains(readme, "## Provenance")) << readme;
  EXPECT_TRUE(contains(readme, "- Engine: sweep-engine ")) << readme;
  EXPECT_TRUE(contains(readme, "physics v")) << readme;
  EXPECT_TRUE(contains(readme, "- Build: sweep ")) << readme;
  EXPECT_TRUE(contains(readme, ", git ")) << readme;
  EXPECT_TRUE(contains(readme, "- Registered 20")) << readme;
  EXPECT_TRUE(contains(readme, "- Runtime: ")) << readme;
  EXPECT_TRUE(contains(readme, "## Parameters")) << readme;
  EXPECT_TRUE(contains(readme, "\"description\": \"synthetic loop with known critical points\""))
      << readme;
  EXPECT_TRUE(contains(readme, "## Runs")) << readme;
  EXPECT_TRUE(contains(readme, "| run id | model.Cv | model.N | model.R |")) << readme;
  // 48 runs, each a row with its status, Vavg and runtime (0.01 s each: "0s").
  std::size_t run_rows = 0;
  for (std::size_t at = 0; (at = readme.find("| done | ", at)) != std::string::npos; ++at)
    ++run_rows;
  EXPECT_EQ(run_rows, 48u) << readme;
  EXPECT_TRUE(contains(readme, "| forward | done | 0.35 | ")) << readme;

  // A study with runs but none finished: said so, exit 0, a README anyway.
  f = run_sweep(dir, {"plot", "not-started", "--db", db, "--out", dir.file("out")});
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_TRUE(contains(f.out, "not-started: no finished runs yet")) << f.out;
  EXPECT_TRUE(contains(slurp(dir.file("out/not-started/README.md")), "no finished runs"));
}

TEST(PlotCommand, FormatPdfDrawsVectorPdfsWithPdfcairo) {
  SKIP_WITHOUT_GNUPLOT();
  ScratchDir dir;
  const std::string db = dir.file("synthetic.db");
  testing::write_synthetic_loop_db(db, "known-loop", "not-started");
  const Finished f = run_sweep(
      dir, {"plot", "known-loop", "--db", db, "--out", dir.file("out"), "--format", "pdf"});
  ASSERT_EQ(f.code, 0) << f.err;
  const std::string folder = dir.file("out/known-loop/");
  for (const char* name : {"hysteresis_loops", "critical_points", "velocity_histograms", "msd"}) {
    const std::string pdf = slurp(folder + name + ".pdf");
    EXPECT_EQ(pdf.substr(0, 5), "%PDF-") << name;
    EXPECT_TRUE(contains(pdf, "FontFile")) << name << ": fonts embedded";
    EXPECT_TRUE(contains(slurp(folder + name + ".gp"), "set terminal pdfcairo")) << name;
    EXPECT_FALSE(fs::exists(folder + name + ".svg")) << name;
  }
  EXPECT_TRUE(contains(slurp(folder + "README.md"), "](hysteresis_loops.pdf)"));
  const Finished html = run_sweep(dir, {"plot", "known-loop", "--db", db, "--out", dir.file("out"),
                                        "--format", "pdf", "--html"});
  EXPECT_EQ(html.code, 2);
  EXPECT_TRUE(contains(html.err, "--html")) << html.err;
}

TEST(PlotCommand, BadInputExitsTwo) {
  ScratchDir dir;
  const std::string db = dir.file("synthetic.db");
  testing::write_synthetic_loop_db(db, "known-loop", "not-started");
  Finished f = run_sweep(dir, {"plot", "nope", "--db", db, "--out", dir.file("out")});
  EXPECT_EQ(f.code, 2);
  EXPECT_TRUE(contains(f.err, "no study named 'nope'")) << f.err;
  EXPECT_TRUE(contains(f.err, "known studies: known-loop, not-started")) << f.err;
  EXPECT_FALSE(fs::exists(dir.file("out")));
  f = run_sweep(dir, {"plot", "--db", db});
  EXPECT_EQ(f.code, 2);
  EXPECT_TRUE(contains(f.err, "name one study or give --all")) << f.err;
  f = run_sweep(dir, {"plot", "known-loop", "--db", dir.file("absent.db")});
  EXPECT_EQ(f.code, 2);
  EXPECT_TRUE(contains(f.err, "no such database")) << f.err;
  EXPECT_FALSE(fs::exists(dir.file("absent.db")));
  EXPECT_EQ(run_sweep(dir, {"plot", "known-loop", "--db", db, "--format", "eps"}).code, 2);
}

TEST(PlotCommand, WithoutGnuplotDataAndScriptsAreStillWritten) {
  ScratchDir dir;
  const std::string db = dir.file("synthetic.db");
  testing::write_synthetic_loop_db(db, "known-loop", "not-started");
  const Finished f = run_sweep(dir, {"plot", "known-loop", "--db", db, "--out", dir.file("out")},
                               dir.file("no-such-bin"));
  EXPECT_EQ(f.code, 1) << f.err;
  EXPECT_TRUE(contains(f.err, "apt-get install gnuplot-nox")) << f.err;
  const std::string folder = dir.file("out/known-loop/");
  EXPECT_TRUE(fs::exists(folder + "hysteresis_loops.dat"));
  EXPECT_TRUE(fs::exists(folder + "hysteresis_loops.gp"));
  EXPECT_FALSE(fs::exists(folder + "hysteresis_loops.svg"));
  EXPECT_TRUE(contains(slurp(folder + "README.md"), "Not rendered (gnuplot not found)"));
}

}  // namespace
}  // namespace sweep::results
