// FigureWriter: the data file keeps one block per series (placeholders keep the indices),
// the script is self-contained, and quoting survives names with quotes.

#include <gtest/gtest.h>

#include <cmath>

#include "sweep/results/figure.hpp"
#include "sweep/results/results_database.hpp"
#include "sweep_process.hpp"

namespace sweep::results {
namespace {

Figure two_curves() {
  Figure figure;
  figure.name = "curves";
  figure.title = "it's a test";
  figure.add_series({"first", {"x", "y"}, {{1, 2}, {2, NAN}}});
  figure.add_series({"empty", {"x", "y"}, {}});
  figure.gnuplot = "set xlabel 'x axis'\nplot data index 0 using 1:2 with lines title 'first'\n";
  return figure;
}

TEST(FigureWriter, WritesDataAndAScriptThatNamesIt) {
  testing::ScratchDir dir;
  const FigureWriter writer(dir.file("f"), ImageFormat::svg, "");
  const RenderOutcome outcome = writer.write(two_curves());
  EXPECT_FALSE(outcome.rendered);  // no gnuplot given
  const std::string data = testing::slurp(dir.file("f/curves.dat"));
  EXPECT_EQ(data, "# index 0: first\n# x y\n1 2\n2 NaN\n\n\n# index 1: empty\n# x y\nNaN NaN\n");
  const std::string script = testing::slurp(dir.file("f/curves.gp"));
  EXPECT_NE(script.find("set output 'curves.svg'"), std::string::npos);
  EXPECT_NE(script.find("data = 'curves.dat'"), std::string::npos);
  EXPECT_NE(script.find("set title 'it''s a test'"), std::string::npos);
  EXPECT_NE(script.find("plot data index 0"), std::string::npos);
}

TEST(FigureWriter, GnuplotRendersANonEmptySvgWithLabels) {
  const std::string gnuplot = find_gnuplot();
  if (gnuplot.empty()) GTEST_SKIP() << "gnuplot not installed";
  testing::ScratchDir dir;
  const FigureWriter writer(dir.file("f"), ImageFormat::svg, gnuplot);
  const RenderOutcome outcome = writer.write(two_curves());
  ASSERT_TRUE(outcome.rendered) << outcome.message;
  const std::string svg = testing::slurp(dir.file("f/curves.svg"));
  EXPECT_NE(svg.find("x axis"), std::string::npos);
  EXPECT_NE(svg.find(">first<"), std::string::npos);

  Figure broken = two_curves();
  broken.name = "broken";
  broken.gnuplot = "plot data index 0 using 1:2 with no_such_style\n";
  const RenderOutcome failed = writer.write(broken);
  EXPECT_FALSE(failed.rendered);
  EXPECT_FALSE(failed.message.empty());
}

TEST(SqlText, LiteralsForTheReadme) {
  EXPECT_EQ(sql_literal(std::string("it's")), "'it''s'");
  EXPECT_EQ(
      sql_with_literals("WHERE study = ?1 AND seed = ?2", {std::string("a"), std::int64_t{3}}),
      "WHERE study = 'a' AND seed = 3");
}

}  // namespace
}  // namespace sweep::results
