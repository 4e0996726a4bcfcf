#pragma once
// `sweep plot STUDY --html`: the study's README (its figures, tables and SQL) as one HTML
// page that opens in a browser without a server: the markdown rendered by cmark-gfm (with
// GitHub's tables), each SVG figure beside it inlined into the page.

#include <string>

namespace sweep::results {

/// The page for `markdown` (a study README) whose images are files in `folder`; an SVG
/// image is inlined (its ids prefixed per figure, so that figures do not share them), any
/// other image or a missing file stays a reference. `title`: the page's title.
std::string html_report(const std::string& markdown, const std::string& title,
                        const std::string& folder);

}  // namespace sweep::results
