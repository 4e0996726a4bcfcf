// `sweep plot STUDY --html`: one self-contained page per study, loaded in headless Chromium
// (Debian chromium) to check that every figure rendered; and `--runs` with an id that is no
// done run of the study is refused before anything is written.

#include "sweep/results/html_report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "quick_study_db.hpp"

namespace sweep::results {
namespace {

using testing::Finished;
using testing::run_sweep;
using testing::ScratchDir;
using testing::slurp;
namespace fs = std::filesystem;

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = text.find(part, at)) != std::string::npos; at += part.size()) ++n;
  return n;
}

std::string chromium() {
  for (const char* name : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(name)) return name;
  return "";
}

// Appended to a copy of the page: how many inline figures the browser laid out with a
// non-zero box and drew content in (getBBox of what gnuplot drew), written into the DOM.
const char* kRenderCheck = R"js(<script>
const svgs = [...document.querySelectorAll('figure.sweep-figure > svg')];
const drawn = svgs.filter(svg => {
  const box = svg.getBoundingClientRect();
  const content = svg.getBBox();
  return box.width > 0 && box.height > 0 && content.width > 0 && content.height > 0;
});
const result = document.createElement('pre');
result.id = 'render-check';
result.textContent = `figures=${svgs.length} drawn=${drawn.length} images=${document.images.length}`;
document.body.appendChild(result);
</script>
)js";

TEST(HtmlReport, EveryFigureIsInlineAndRendersInHeadlessChromium) {
  const std::string db = testing::quick_study_db();
  ScratchDir dir;
  const std::string out = dir.file("out");
  const Finished f =
      run_sweep(dir, {"plot", "tiny-hysteresis", "--db", db, "--out", out, "--html"});
  ASSERT_EQ(f.code, 0) << f.err;
  const std::string page_file = out + "/tiny-hysteresis/report.html";
  const std::string page = slurp(page_file);
  std::size_t svg_files = 0;
  for (const auto& entry : fs::directory_iterator(out + "/tiny-hysteresis"))
    if (entry.path().extension() == ".svg") ++svg_files;
  ASSERT_GE(svg_files, 3u);
  EXPECT_EQ(count(page, "<figure class=\"sweep-figure\""), svg_files);
  EXPECT_EQ(count(page, "<img"), 0u) << "every image inlined";
  EXPECT_EQ(count(page, "<?xml"), 0u);
  EXPECT_GE(count(page, "<table>"), 1u) << "the README's tables";
  EXPECT_GE(count(page, "SELECT"), svg_files) << "each figure's SQL";
  EXPECT_EQ(count(page, "src=\""), 0u) << "nothing loaded from elsewhere";

  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  const std::string check = dir.file("check.html");
  std::ofstream(check) << std::regex_replace(page, std::regex("</body>"),
                                             std::string(kRenderCheck) + "</body>");
  const std::string dom = dir.file("dom.html");
  const std::string command =
      browser + " --headless --no-sandbox --disable-gpu --user-data-dir=" + dir.file("profile") +
      " --dump-dom file://" + check + " > " + dom + " 2> " + dir.file("chromium.log");
  ASSERT_EQ(std::system(command.c_str()), 0) << slurp(dir.file("chromium.log"));
  const std::string dumped = slurp(dom);
  const std::string expected =
      "figures=" + std::to_string(svg_files) + " drawn=" + std::to_string(svg_files) + " images=0";
  EXPECT_NE(dumped.find("<pre id=\"render-check\">" + expected + "</pre>"), std::string::npos)
      << "expected " << expected << " in the DOM Chromium dumped:\n"
      << dumped.substr(
             dumped.find("render-check") == std::string::npos ? 0 : dumped.find("render-check"),
             200);
}

TEST(HtmlReport, IdsOfEachInlineFigureAreItsOwn) {
  ScratchDir dir;
  const std::string svg =
      R"svg(<?xml version="1.0"?><svg width="10" height="10"><defs><g id="gpPt0"/></defs>)svg"
      R"svg(<use xlink:href="#gpPt0"/><path clip-path="url(#gpClip)"/></svg>)svg";
  std::ofstream(dir.file("a.svg")) << svg;
  std::ofstream(dir.file("b.svg")) << svg;
  const std::string page =
      html_report("# T\n\n![A](a.svg)\n\n![B](b.svg)\n\n![C](missing.svg)\n", "t", dir.file(""));
  EXPECT_EQ(count(page, "id=\"figure1-gpPt0\""), 1u) << page;
  EXPECT_EQ(count(page, "id=\"figure2-gpPt0\""), 1u) << page;
  EXPECT_EQ(count(page, "href=\"#figure2-gpPt0\""), 1u) << page;
  EXPECT_EQ(count(page, "url(#figure1-gpClip)"), 1u) << page;
  EXPECT_EQ(count(page, "<img src=\"missing.svg\""), 1u) << "a missing file stays a reference";
  EXPECT_EQ(count(page, "<?xml"), 0u);
}

TEST(PlotRuns, AnIdThatIsNoDoneRunOfTheStudyIsRefusedBeforeDrawing) {
  const std::string db = testing::quick_study_db();
  ScratchDir dir;
  const std::string out = dir.file("out");
  const Finished f =
      run_sweep(dir, {"plot", "tiny-hysteresis", "--db", db, "--out", out, "--runs", "ffffffff"});
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("--runs 'ffffffff': not a done run of tiny-hysteresis"), std::string::npos)
      << f.err;
  EXPECT_FALSE(fs::exists(out));
  const Finished png = run_sweep(
      dir, {"plot", "tiny-hysteresis", "--db", db, "--out", out, "--html", "--format", "png"});
  EXPECT_EQ(png.code, 2);
  EXPECT_NE(png.err.find("--html"), std::string::npos) << png.err;
}

}  // namespace
}  // namespace sweep::results
