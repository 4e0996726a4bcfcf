// What the loop and Binder figures plot: the data columns their gnuplot scripts name, on
// branches with known values (G and Vavg kept apart so that one cannot pass for the other).

#include "sweep/results/hysteresis_figures.hpp"

#include <gtest/gtest.h>

#include <regex>

namespace sweep::results {
namespace {

std::vector<LoopBranch> known_branches() {
  LoopBranch forward{4, 1, "forward", {}}, backward{4, 1, "backward", {}};
  forward.runs = {{0.5, 0.9, 0.01, 0.66, true, "rotary", "a"},
                  {2.0, 0.2, 0.02, 0.40, true, "thermal_like", "b"}};
  backward.runs = {{2.0, 0.25, 0.02, 0.45, true, "thermal_like", "c"},
                   {0.5, 0.85, 0.01, 0.65, true, "rotary", "d"}};
  return {forward, backward};
}

// The 1-based columns `using A:B[:C]` of each "data index i" in a plot command.
std::vector<std::vector<int>> plotted_columns(const std::string& gnuplot) {
  std::vector<std::vector<int>> out;
  const std::regex clause(R"(data index (\d+) using ([0-9:]+))");
  for (auto it = std::sregex_iterator(gnuplot.begin(), gnuplot.end(), clause);
       it != std::sregex_iterator(); ++it) {
    std::vector<int> columns;
    const std::string spec = (*it)[2];
    std::size_t from = 0;
    while (from <= spec.size()) {
      const std::size_t colon = std::min(spec.find(':', from), spec.size());
      columns.push_back(std::stoi(spec.substr(from, colon - from)));
      from = colon + 1;
    }
    out.push_back(columns);
  }
  return out;
}

TEST(HysteresisFigures, BinderFigureMarksShortWindows) {
  std::vector<LoopBranch> branches = known_branches();
  ASSERT_TRUE(binder_cumulant_figure(branches, "s"));
  EXPECT_EQ(binder_cumulant_figure(branches, "s")->gnuplot.find("window < 20 tau"),
            std::string::npos);
  branches.back().runs.front().short_window = true;
  const auto figure = binder_cumulant_figure(branches, "s");
  const std::string& gp = figure->gnuplot;
  EXPECT_NE(gp.find("data index " + std::to_string(branches.size() - 1) +
                    " using 1:($7 > 0 ? $4 : 1/0) with points"),
            std::string::npos)
      << gp;
  EXPECT_EQ(figure->series.back().columns.at(6), "short_window");
  EXPECT_EQ(figure->series.back().rows.front().at(6), 1.0);
  ASSERT_FALSE(figure->notes.empty());
  EXPECT_NE(figure->notes.back().find("1 run(s)"), std::string::npos);
}

TEST(HysteresisFigures, BinderFigurePlotsGAgainstCv) {
  const std::vector<LoopBranch> branches = known_branches();
  const auto figure = binder_cumulant_figure(branches, "s");
  ASSERT_TRUE(figure);
  const auto plotted = plotted_columns(figure->gnuplot);
  ASSERT_EQ(plotted.size(), branches.size()) << figure->gnuplot;
  for (std::size_t b = 0; b < branches.size(); ++b) {
    ASSERT_EQ(plotted[b].size(), 3u);
    const DataSeries& series = figure->series[b];
    const int x = plotted[b][0] - 1, y = plotted[b][1] - 1;
    EXPECT_EQ(series.columns.at(x), "Cv_Pa_s");
    EXPECT_EQ(series.columns.at(y), "G");
    EXPECT_EQ(series.columns.at(plotted[b][2] - 1), "G_err");
    ASSERT_EQ(series.rows.size(), branches[b].runs.size());
    for (std::size_t k = 0; k < series.rows.size(); ++k) {
      EXPECT_EQ(series.rows[k].at(x), branches[b].runs[k].Cv);
      EXPECT_EQ(series.rows[k].at(y), branches[b].runs[k].G) << "row " << k;
    }
  }
}

TEST(HysteresisFigures, LoopFigurePlotsVavgWithItsErrorBars) {
  const std::vector<LoopBranch> branches = known_branches();
  const auto figure = hysteresis_loop_figure(branches, "s");
  ASSERT_TRUE(figure);
  const auto plotted = plotted_columns(figure->gnuplot);
  ASSERT_EQ(plotted.size(), branches.size());
  for (std::size_t b = 0; b < branches.size(); ++b) {
    ASSERT_EQ(plotted[b].size(), 3u);
    const DataSeries& series = figure->series[b];
    EXPECT_EQ(series.columns.at(plotted[b][1] - 1), "Vavg");
    EXPECT_EQ(series.columns.at(plotted[b][2] - 1), "Vavg_err");
    for (std::size_t k = 0; k < series.rows.size(); ++k)
      EXPECT_EQ(series.rows[k].at(plotted[b][1] - 1), branches[b].runs[k].Vavg);
  }
}

TEST(HysteresisFigures, LoopKeyNamesEachSizeAndDirectionOnceOverSeeds) {
  // One seed: each branch in the key.
  const auto one = hysteresis_loop_figure(known_branches(), "s");
  EXPECT_NE(one->gnuplot.find("title 'R/d = 4, forward'"), std::string::npos) << one->gnuplot;
  EXPECT_NE(one->gnuplot.find("title 'R/d = 4, backward'"), std::string::npos);
  EXPECT_EQ(one->gnuplot.find("notitle"), std::string::npos);
  // Three seeds: "R/d = 4, forward, 3 seeds" once per size and direction, the rest untitled;
  // the data blocks still name each seed's branch.
  std::vector<LoopBranch> seeds;
  for (std::int64_t seed = 1; seed <= 3; ++seed)
    for (LoopBranch b : known_branches()) {
      b.seed = seed;
      seeds.push_back(b);
    }
  const auto three = hysteresis_loop_figure(seeds, "s");
  const std::string& gp = three->gnuplot;
  for (const char* title :
       {"title 'R/d = 4, forward, 3 seeds'", "title 'R/d = 4, backward, 3 seeds'"}) {
    const std::size_t at = gp.find(title);
    EXPECT_NE(at, std::string::npos) << gp;
    EXPECT_EQ(gp.find(title, at + 1), std::string::npos) << "once: " << title;
  }
  std::size_t untitled = 0;
  for (std::size_t at = gp.find("notitle"); at != std::string::npos;
       at = gp.find("notitle", at + 1))
    ++untitled;
  EXPECT_EQ(untitled, 4u);
  EXPECT_EQ(three->series[2].title, "R/d = 4, forward, seed 2");
}

// Sizes with a forward and a backward point at Cv = c (R/d)^-1 (times 1 + wobble).
std::vector<SizeCriticalPoints> sizes_on_a_power_law(const std::vector<double>& R_over_d,
                                                     double wobble) {
  std::vector<SizeCriticalPoints> sizes;
  for (std::size_t i = 0; i < R_over_d.size(); ++i) {
    const double Cv = 100 / R_over_d[i] * (1 + (i % 2 ? wobble : -wobble));
    SizeCriticalPoints s;
    s.R_over_d = R_over_d[i];
    s.seed = 1;
    s.forward = CriticalPoint{Cv, Cv - 0.05, Cv + 0.05, 0.05, 0.8, 20};
    s.backward = CriticalPoint{0.7 * Cv, 0.7 * Cv + 0.05, 0.7 * Cv - 0.05, 0.8, 0.05, 20};
    sizes.push_back(s);
  }
  return sizes;
}

std::string all_notes(const Figure& figure) {
  std::string text;
  for (const std::string& note : figure.notes) text += note + "\n";
  return text;
}

TEST(HysteresisFigures, PowerLawIsFittedOnlyThroughThreeSizesOrMore) {
  const std::optional<Figure> two =
      critical_point_figure(analyse_critical_points(sizes_on_a_power_law({10, 20}, 0)), "s");
  ASSERT_TRUE(two);
  // Points only: no fitted curve, no exponent on the figure, and the note says why.
  EXPECT_EQ(two->gnuplot.find("fit_"), std::string::npos) << two->gnuplot;
  EXPECT_EQ(two->gnuplot.find("exponent"), std::string::npos) << two->gnuplot;
  EXPECT_NE(two->gnuplot.find("no power law: points at 2 size(s); a fit needs 3 or more"),
            std::string::npos)
      << two->gnuplot;
  EXPECT_NE(all_notes(*two).find("No power-law fit"), std::string::npos) << all_notes(*two);
  EXPECT_EQ(all_notes(*two).find("r^2 ="), std::string::npos) << all_notes(*two);

  const std::optional<Figure> four = critical_point_figure(
      analyse_critical_points(sizes_on_a_power_law({10, 20, 30, 40}, 0.05)), "s");
  ASSERT_TRUE(four);
  const std::string notes = all_notes(*four);
  EXPECT_NE(notes.find("4 critical points, one per size and seed; exponent +- its standard error"),
            std::string::npos)
      << notes;
  EXPECT_NE(four->gnuplot.find("fit_mean(x) with lines"), std::string::npos) << four->gnuplot;
  // Typeset: the exponent as a superscript with its error.
  const std::regex superscript(R"(\(R/d\)\^\{-[0-9.]+ ± [0-9.e-]+\})");
  EXPECT_TRUE(std::regex_search(four->gnuplot, superscript)) << four->gnuplot;
  EXPECT_NE(four->gnuplot.find("set ylabel 'C_{v,crit} [Pa s]'"), std::string::npos);
}

TEST(HysteresisFigures, CriticalPointAxisIsFittedToThePoints) {
  // Cv_crit 100 / R/d at R/d 20 .. 40: forward 2.5 .. 5, backward 0.7 of that, +- 0.05.
  const std::optional<Figure> figure =
      critical_point_figure(analyse_critical_points(sizes_on_a_power_law({20, 30, 40}, 0)), "s");
  ASSERT_TRUE(figure);
  const std::regex range(R"(set yrange \[([0-9.e+-]+):([0-9.e+-]+)\])");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(figure->gnuplot, m, range)) << figure->gnuplot;
  const double lo = std::stod(m[1]), hi = std::stod(m[2]);
  // From 1.25 below the lowest bar (0.7 * 2.5 - 0.05) to 1.25 above the highest (5.05),
  // not the decades 1 .. 10 around them.
  EXPECT_NEAR(lo, (0.7 * 2.5 - 0.05) / 1.25, 1e-9);
  EXPECT_NEAR(hi, 5.05 * 1.25, 1e-9);
  // Less than a decade: tics at round values inside (a log axis would label none).
  EXPECT_NE(figure->gnuplot.find("set ytics (2, 3, 4, 5, 6)"), std::string::npos)
      << figure->gnuplot;
}

TEST(HysteresisFigures, NamesFromTheDatabaseAreNotTypeset) {
  std::vector<LoopBranch> branches = known_branches();
  const auto figure = hysteresis_loop_figure(branches, "s");
  ASSERT_TRUE(figure);
  EXPECT_EQ(gnuplot_text("a_b^c{d}@e&f~g\\h"), "'a\\_b\\^c\\{d\\}\\@e\\&f\\~g\\\\h'");
  EXPECT_EQ(gnuplot_text("it's"), "'it''s'");
  EXPECT_NE(figure->gnuplot.find("set xlabel 'C_v [Pa s]'"), std::string::npos);
}

}  // namespace
}  // namespace sweep::results
