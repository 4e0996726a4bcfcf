#include "sweep/results/html_report.hpp"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm-extension_api.h>
#include <cmark-gfm.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <regex>
#include <stdexcept>

#include "html_escape.hpp"

namespace sweep::results {
namespace {

// Markdown to HTML with GitHub's table extension.
std::string render_markdown(const std::string& markdown) {
  cmark_gfm_core_extensions_ensure_registered();
  std::unique_ptr<cmark_parser, decltype(&cmark_parser_free)> parser(
      cmark_parser_new(CMARK_OPT_DEFAULT), cmark_parser_free);
  if (cmark_syntax_extension* table = cmark_find_syntax_extension("table"))
    cmark_parser_attach_syntax_extension(parser.get(), table);
  cmark_parser_feed(parser.get(), markdown.data(), markdown.size());
  std::unique_ptr<cmark_node, decltype(&cmark_node_free)> document(
      cmark_parser_finish(parser.get()), cmark_node_free);
  char* html = cmark_render_html(document.get(), CMARK_OPT_DEFAULT,
                                 cmark_parser_get_syntax_extensions(parser.get()));
  if (html == nullptr) throw std::runtime_error("cmark-gfm could not render the README");
  std::string text(html);
  std::free(html);
  return text;
}

// The <svg> element of a file gnuplot wrote (no XML prolog or doctype), its ids and the
// references to them prefixed with `prefix`.
std::string inline_svg(const std::string& svg, const std::string& prefix) {
  const std::size_t start = svg.find("<svg");
  if (start == std::string::npos) return "";
  std::string element = svg.substr(start);
  element = std::regex_replace(element, std::regex(R"(\bid=")"), "id=\"" + prefix);
  element = std::regex_replace(element, std::regex(R"(href="#)"), "href=\"#" + prefix);
  element = std::regex_replace(element, std::regex(R"(url\(#)"), "url(#" + prefix);
  return element;
}

const char* kStyle = R"css(
body { font-family: sans-serif; max-width: 60em; margin: 2em auto; padding: 0 1em;
       line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right; }
pre { background: #f4f4f4; padding: 0.6em; overflow-x: auto; }
code { font-size: 0.92em; }
figure.sweep-figure { margin: 1em 0; }
figure.sweep-figure svg { max-width: 100%; height: auto; }
)css";

}  // namespace

std::string html_report(const std::string& markdown, const std::string& title,
                        const std::string& folder) {
  const std::string body = render_markdown(markdown);
  // cmark-gfm writes an image as <img src="NAME.svg" alt="TITLE" />.
  static const std::regex image(R"re(<img src="([^"]+\.svg)" alt="([^"]*)" ?/>)re");
  std::string page;
  std::size_t copied = 0, figures = 0;
  for (auto it = std::sregex_iterator(body.begin(), body.end(), image);
       it != std::sregex_iterator(); ++it) {
    const std::smatch& match = *it;
    page += body.substr(copied, static_cast<std::size_t>(match.position(0)) - copied);
    copied = static_cast<std::size_t>(match.position(0) + match.length(0));
    std::ifstream file(std::filesystem::path(folder) / match[1].str(), std::ios::binary);
    const std::string svg(std::istreambuf_iterator<char>(file), {});
    const std::string element = inline_svg(svg, "figure" + std::to_string(++figures) + "-");
    if (element.empty()) {
      page += match.str(0);  // not an SVG gnuplot wrote: left as the README has it
      continue;
    }
    page +=
        "<figure class=\"sweep-figure\" title=\"" + match[2].str() + "\">" + element + "</figure>";
  }
  page += body.substr(copied);
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         html_escaped(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n" + page +
         "</body>\n</html>\n";
}

}  // namespace sweep::results
